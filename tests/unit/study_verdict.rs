//! The unit tests of `vdyn::study::verdict` (src/study/verdict.rs).

use vdyn::study::verdict::*;

#[test]
fn lane_fit_at_a_zero_gap() {
    assert_eq!(LaneFit::of(1e-9), LaneFit::Lower);
    assert_eq!(LaneFit::of(0.0), LaneFit::Lower);
    assert_eq!(LaneFit::of(-1e-9), LaneFit::Higher);
    let s = LaneGapSides::of(2.0, -0.5);
    assert_eq!((s.linear, s.remaining), (LaneFit::Lower, LaneFit::Higher));
}

#[test]
fn truth_cover_at_the_interval_bounds() {
    let iv = [1.0, 2.0];
    assert_eq!(TruthCover::of(iv, 1.0), TruthCover::Inside);
    assert_eq!(TruthCover::of(iv, 2.0), TruthCover::Inside);
    assert_eq!(TruthCover::of(iv, 1.5), TruthCover::Inside);
    assert_eq!(TruthCover::of(iv, 1.0 - 1e-12), TruthCover::Outside);
    assert_eq!(TruthCover::of(iv, 2.0 + 1e-12), TruthCover::Outside);
    assert_eq!(TruthCover::of(iv, f64::NAN), TruthCover::Outside);
    assert_eq!(TruthCover::of([3.0, 3.0], 3.0), TruthCover::Inside);
}

#[test]
fn cg_shift_at_no_change() {
    assert_eq!(CgShift::of(1e-12), CgShift::Rearwards { m: 1e-12 });
    assert_eq!(CgShift::of(0.0), CgShift::Rearwards { m: 0.0 });
    assert_eq!(CgShift::of(-1e-12), CgShift::Forwards { m: 1e-12 });
    assert_eq!(CgShift::of(-0.05).distance_m(), 0.05);
}

#[test]
fn steer_at_its_tolerance() {
    let t = NEUTRAL_TOLERANCE_DEG_PER_G;
    assert_eq!(Steer::of(t + 1e-9), Steer::Understeer);
    assert_eq!(Steer::of(t), Steer::Neutral);
    assert_eq!(Steer::of(t - 1e-9), Steer::Neutral);
    assert_eq!(Steer::of(0.0), Steer::Neutral);
    assert_eq!(Steer::of(-t), Steer::Neutral);
    assert_eq!(Steer::of(-t - 1e-9), Steer::Oversteer);
}

#[test]
fn special_speed_closed_form_sign_and_interval() {
    let iv = |value: f64, lo: f64, hi: f64| vdyn::stats::Interval {
        value,
        ci95: [lo, hi],
    };
    // l = 2.5 m, η = 0.01 [0.008, 0.0125] rad/(m/s²): √(2.5/η) m/s, the larger η the
    // lower speed.
    let v = |e: f64| (2.5f64 / e).sqrt() * 3.6;
    match SpecialSpeed::of(&iv(0.01, 0.008, 0.0125), 2.5) {
        SpecialSpeed::Characteristic { kmh, ci95_kmh } => {
            assert!((kmh - v(0.01)).abs() < 1e-12);
            assert!((ci95_kmh[0] - v(0.0125)).abs() < 1e-9);
            assert!((ci95_kmh[1] - v(0.008)).abs() < 1e-9);
        }
        s => panic!("{s:?}"),
    }
    match SpecialSpeed::of(&iv(-0.01, -0.0125, -0.008), 2.5) {
        SpecialSpeed::Critical { kmh, ci95_kmh } => {
            assert!((kmh - v(0.01)).abs() < 1e-12);
            assert!(ci95_kmh[0] < kmh && kmh < ci95_kmh[1]);
        }
        s => panic!("{s:?}"),
    }
    // The van of a near-neutral test: η = 0.007 [−0.019, 0.033] in some unit; only lower
    // bounds are known, the characteristic one from the upper end of η.
    match SpecialSpeed::of(&iv(0.007, -0.019, 0.033), 2.5) {
        SpecialSpeed::Undetermined {
            characteristic_above_kmh: Some(c),
            critical_above_kmh: Some(k),
        } => {
            assert!((c - v(0.033)).abs() < 1e-9);
            assert!((k - v(0.019)).abs() < 1e-9);
        }
        s => panic!("{s:?}"),
    }
    let none = SpecialSpeed::Undetermined {
        characteristic_above_kmh: None,
        critical_above_kmh: None,
    };
    assert_eq!(SpecialSpeed::of(&iv(0.0, 0.0, 0.0), 2.5), none);
    assert_eq!(SpecialSpeed::of(&iv(f64::NAN, 0.0, 1.0), 2.5), none);
    // An interval touching 0 is not bounded above.
    assert!(matches!(
        SpecialSpeed::of(&iv(0.01, 0.0, 0.02), 2.5),
        SpecialSpeed::Undetermined {
            critical_above_kmh: None,
            ..
        }
    ));
}

#[test]
fn crest_factor_at_the_gaussian_bounds() {
    let g = (3.0, 4.0);
    assert_eq!(CrestFactor::of([3.0, 4.0], g), CrestFactor::Gaussian);
    assert_eq!(CrestFactor::of([3.5, 3.5], g), CrestFactor::Gaussian);
    assert_eq!(
        CrestFactor::of([3.0, 4.0001], g),
        CrestFactor::IsolatedPeaks
    );
    assert_eq!(
        CrestFactor::of([2.0, 4.0001], g),
        CrestFactor::IsolatedPeaks
    );
    assert_eq!(CrestFactor::of([2.9999, 4.0], g), CrestFactor::NoPeaks);
}

#[test]
fn notch_at_its_depth() {
    let m = NOTCH_DEPTH_MAX;
    assert_eq!(Notch::of(f64::NAN), Notch::NotReached);
    assert_eq!(Notch::of(m - 1e-9), Notch::Clear { depth: m - 1e-9 });
    assert_eq!(Notch::of(m), Notch::Coupled { depth: m });
    assert_eq!(Notch::of(m + 1e-9), Notch::Coupled { depth: m + 1e-9 });
}

#[test]
fn damper_limit_at_the_active_share() {
    let base = DamperSetting {
        damper: [2000.0, 2000.0],
        tyre_load: [0.1, 0.1],
    };
    let p = |d: [f64; 2], t: [f64; 2]| DamperSetting {
        damper: d,
        tyre_load: t,
    };
    let limit = 0.3;
    let at = DAMPER_LIMIT_ACTIVE * limit;
    let soft = [1500.0, 1600.0];
    assert_eq!(
        DamperLimit::of(p(soft, [at, 0.1]), base, limit),
        DamperLimit::TyreLoad { axle: Axle::Front }
    );
    assert_eq!(
        DamperLimit::of(p(soft, [0.1, at + 1e-9]), base, limit),
        DamperLimit::TyreLoad { axle: Axle::Rear }
    );
    let below = at - 1e-9;
    assert_eq!(
        DamperLimit::of(p(soft, [below, 0.1]), base, limit),
        DamperLimit::Comfort { worst: below }
    );
    assert_eq!(
        DamperLimit::of(p([2500.0, 2100.0], [0.1, 0.1]), base, limit),
        DamperLimit::Firmer
    );
    for d in [[1500.0, 2100.0], [2000.0, 1500.0], [2000.0, 2000.0]] {
        assert_eq!(
            DamperLimit::of(p(d, [0.1, 0.1]), base, limit),
            DamperLimit::Mixed
        );
    }
}

#[test]
fn relax_effect_at_the_printed_precision() {
    assert_eq!(RelaxEffect::of(80.0, 80.04, 1), RelaxEffect::Same);
    assert_eq!(RelaxEffect::of(80.0, 80.06, 1), RelaxEffect::Raises);
    assert_eq!(RelaxEffect::of(80.0, 79.94, 1), RelaxEffect::Lowers);
    assert_eq!(RelaxEffect::of(0.1234, 0.1231, 3), RelaxEffect::Same);
    assert_eq!(RelaxEffect::of(0.1234, 0.1224, 3), RelaxEffect::Lowers);
    use RelaxEffect::*;
    assert_eq!(RelaxVerdict::of(Raises, Raises), RelaxVerdict::Improves);
    assert_eq!(RelaxVerdict::of(Same, Same), RelaxVerdict::Unchanged);
    assert_eq!(RelaxVerdict::of(Raises, Lowers), RelaxVerdict::Mixed);
    assert_eq!(RelaxVerdict::of(Same, Raises), RelaxVerdict::Mixed);
    assert_eq!(RelaxVerdict::of(Lowers, Same), RelaxVerdict::DoesNotImprove);
    assert_eq!(
        RelaxVerdict::of(Lowers, Lowers),
        RelaxVerdict::DoesNotImprove
    );
}

fn lane(lane_fits: [[f64; 2]; 2], peak: f64, f90: f64) -> LaneVsJturn {
    LaneVsJturn::of(&LaneVsJturnInputs {
        jturn_fits: [[90.0, 90.0], [90.0, 90.0]],
        lane_fits,
        peak_ay: [4.0, peak],
        linear_range: 4.0,
        speed_variation_percent: [1.0, 3.0],
        steer_f90_hz: [0.5, f90],
    })
}

#[test]
fn lane_vs_jturn_counts_and_reasons_at_their_bounds() {
    assert_eq!(lane([[90.0, 90.0], [90.0, 90.0]], 4.0, 0.5).worse, 0);
    assert_eq!(lane([[89.9, 90.0], [90.0, 90.0]], 4.0, 0.5).worse, 1);
    assert_eq!(lane([[89.0, 89.0], [89.0, 89.0]], 4.0, 0.5).worse, 4);
    let at = lane([[90.0; 2]; 2], 4.0, 0.5);
    assert!(matches!(at.reasons[0], Reason::InsideLinearRange { .. }));
    assert!(matches!(
        at.reasons[2],
        Reason::SteerBandwidth { higher: false, .. }
    ));
    let above = lane([[90.0; 2]; 2], 4.0 + 1e-9, 0.5 + 1e-9);
    assert!(matches!(above.reasons[0], Reason::BeyondLinearRange { .. }));
    assert!(matches!(
        above.reasons[2],
        Reason::SteerBandwidth { higher: true, .. }
    ));
    assert!(matches!(
        above.reasons[1],
        Reason::SpeedVaries {
            lane_percent: 3.0,
            jturn_percent: 1.0
        }
    ));
}

#[test]
fn best_worst_by_direction_and_ties() {
    let c = [("a", 2.0), ("b", f64::NAN), ("c", 1.0), ("d", 3.0)];
    let s = BestWorst::of(c, Better::Smaller).unwrap();
    assert_eq!((s.best.as_str(), s.worst.as_str()), ("c", "d"));
    let l = BestWorst::of(c, Better::Larger).unwrap();
    assert_eq!((l.best.as_str(), l.worst.as_str()), ("d", "c"));
    assert_eq!(BestWorst::of([("x", f64::NAN)], Better::Larger), None);
    let tie = BestWorst::of([("p", 1.0), ("q", 1.0)], Better::Larger).unwrap();
    // max_by keeps the last of equal elements, min_by the first.
    assert_eq!((tie.best.as_str(), tie.worst.as_str()), ("q", "p"));
}

#[test]
fn waviness_at_its_bounds() {
    // The bundled road's left track: −1.946 ± 0.038 excludes −2, but lies within 0.1.
    assert_eq!(Waviness::of(-1.946, 0.038), Waviness::WithinTolerance);
    assert_eq!(Waviness::of(-1.97, 0.038), Waviness::WithinInterval);
    assert_eq!(
        Waviness::of(-2.0 + 0.999 * WAVINESS_TOLERANCE, 0.01),
        Waviness::WithinTolerance
    );
    assert_eq!(Waviness::of(-1.85, 0.038), Waviness::Departs);
    assert_eq!(Waviness::of(-1.7, 0.35), Waviness::WithinInterval);
    assert_eq!(Waviness::of(-2.2, 0.05), Waviness::Departs);
    assert!(!Waviness::Departs.shows() && Waviness::WithinTolerance.shows());
}
