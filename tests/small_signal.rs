//! The small-signal cornering stiffness (vdyn::ident::small_signal) against independent
//! references: the proving ground's truth on the bundled data and on further cars generated
//! by `vdyn synth`, and a smooth-tyre characteristic with known tangent on which the brush
//! axle's tangent is biased.

use crate::common;

use common::*;
use vdyn::ident::axle::{self as axle_fit, AxlePoint, CurveKind};
use vdyn::ident::small_signal::{self, Point};
use vdyn::model::axle::AxleCurve;
use vdyn::study::{axle, cornering, Folder};

fn truth_of(dir: &std::path::Path, case: &str, key: &str) -> f64 {
    let t: toml::Value =
        toml::from_str(&std::fs::read_to_string(dir.join("truth.toml")).unwrap()).unwrap();
    t["cases"][case][key].as_float().unwrap()
}

/// Deviations of the small-signal C1, C2 from the truth of every case of a folder, and how
/// many of the case × axle intervals contain it.
fn deviations(folder: &Folder) -> (Vec<(String, f64)>, usize) {
    let (vf, cases) = folder.cases(&[], true).unwrap();
    let mut out = Vec::new();
    let mut inside = 0;
    for c in &cases {
        let cs = cornering::run(folder, &vf, c, Default::default()).unwrap();
        let s = axle::small_signal(&cs).unwrap();
        for (iv, key) in [(s.c1, "c1"), (s.c2, "c2")] {
            let t = truth_of(&folder.data_dir, &c.case, key);
            inside += usize::from(iv.ci95[0] <= t && t <= iv.ci95[1]);
            out.push((format!("{} {key}", c.case), iv.value / t - 1.0));
        }
    }
    (out, inside)
}

#[test]
fn on_the_bundled_data_the_small_signal_stiffness_is_within_1_5_percent_of_the_truth() {
    let (dev, inside) = deviations(&bundled_folder());
    for (what, d) in &dev {
        assert!(d.abs() < 0.015, "{what}: {d:+.4}");
    }
    // Four case × axle pairs; 95% intervals may miss one.
    assert!(inside >= 3, "{inside} of 4: {dev:?}");
}

#[test]
fn on_the_tall_car_the_other_car_and_the_smooth_car_it_is_within_2_percent() {
    for car in ["tall_car", "other_car", "smooth_car"] {
        let folder = generated_folder(car);
        let (dev, _) = deviations(&folder);
        for (what, d) in &dev {
            assert!(d.abs() < 0.02, "{car} {what}: {d:+.4}");
        }
        if car == "smooth_car" {
            // The fixture's purpose: Akaike's criterion picks the brush axle somewhere, and
            // its tangent lies more than 5% above the truth.
            let (vf, cases) = folder.cases(&[], true).unwrap();
            let tyre = folder.brush().unwrap();
            let mut biased = 0;
            for c in &cases {
                let cs = cornering::run(&folder, &vf, c, Default::default()).unwrap();
                let ax = axle::study(&cs, &tyre).unwrap();
                for (i, key) in ["c1", "c2"].iter().enumerate() {
                    let t = truth_of(&folder.data_dir, &c.case, key);
                    let a = &ax.axles[i];
                    if a.chosen == CurveKind::Brush && a.best().tangent.value / t - 1.0 > 0.05 {
                        biased += 1;
                    }
                }
            }
            assert!(biased >= 1, "{biased}");
        }
    }
}

/// Runs of a smooth odd characteristic: a Magic-Formula axle with E > 0 (bending from
/// α = 0), sampled at the proving ground's a_y levels, with a slip-angle noise pattern of
/// ±σ and σ stated.
fn smooth_runs(curve: AxleCurve, sigma: f64) -> (Vec<AxlePoint>, Vec<Point>) {
    let levels = [
        0.5, -1.0, 1.5, -2.0, 2.5, -3.0, 3.5, -4.0, 4.5, -5.5, 6.0, -7.0, 7.5, -8.0,
    ];
    let peak = (1..=350)
        .map(|i| curve.force(i as f64 * 1e-3))
        .fold(0.0, f64::max);
    let mut ap = Vec::new();
    let mut sp = Vec::new();
    for (j, ay) in levels.iter().enumerate() {
        let force = 0.8 * peak * ay / 8.0;
        let alpha = curve.slip_for(force).unwrap() + sigma * [1.0, -1.0, -1.0, 1.0][j % 4] * 0.5;
        ap.push(AxlePoint {
            run: j + 1,
            ay: *ay,
            alpha,
            force,
        });
        sp.push(Point {
            run: j + 1,
            ay: *ay,
            force,
            alpha,
            sigma,
            cov_other: 0.0,
        });
    }
    (ap, sp)
}

#[test]
fn on_a_smooth_characteristic_the_brush_tangent_is_biased_and_the_small_signal_one_is_not() {
    // Tangent B·C·D = 110 kN/rad; E = 0.5 bends the curve from the origin.
    let curve = AxleCurve::MagicFormula {
        b: 110e3 / (1.3 * 6000.0),
        c: 1.3,
        d: 6000.0,
        e: 0.5,
    };
    let truth = curve.tangent();
    let (ap, sp) = smooth_runs(curve, 2e-5);
    let tyre = vdyn::model::brush::exercise_params();
    let fits = axle_fit::fit([ap.clone(), ap], [6000.0, 6000.0], tyre, "smooth").unwrap();
    let brush = fits[0].brush.as_ref().unwrap().tangent.value / truth - 1.0;
    let s = small_signal::estimate(&sp, "smooth").unwrap();
    let small = s.stiffness.value / truth - 1.0;
    // The brush axle's secant falls linearly from α = 0: its tangent lies > 3% high.
    assert!(brush > 0.03, "brush {brush:+.4}");
    assert!(fits[0].aic(CurveKind::Brush).is_finite());
    // Within 0.5% (the noise pattern is ±σ/2 of 2e-5 rad, 0.5% of the lowest run's α), and
    // inside its interval.
    assert!(small.abs() < 0.005, "small-signal {small:+.4}");
    assert!(s.stiffness.ci95[0] <= truth && truth <= s.stiffness.ci95[1]);
    // The window stopped before the runs near the peak.
    assert!(s.chosen.runs < sp.len(), "{}", s.chosen.runs);
}

/// The noise-free twin of the bundled data (perfect sensors, the same vehicle): the
/// two-track estimate against the tyre truth, and the single-track one without the table.
#[test]
fn on_noise_free_data_the_two_track_kinematics_remove_the_circle_bias() {
    let w = crate::common::tempdir().unwrap();
    // Zero seeds: only the noise-free target against the truth (coverage's bias column).
    let t = vdyn::study::coverage::run_small_signal(&data_dir(), 0, w.path()).unwrap();
    let small: Vec<_> = t
        .rows
        .iter()
        .filter(|r| r.parameter.contains("small-signal"))
        .collect();
    assert_eq!(small.len(), 4);
    for r in small {
        // Measured +0.05 … +0.23%; ±0.5% is the target (what is left: the curvature of
        // C(Fz) and the drive force, of second order).
        assert!(
            r.bias_percent.abs() < 0.5,
            "{} {}: {:+.3}%",
            r.case,
            r.parameter,
            r.bias_percent
        );
    }
    let clean = w.path().join("clean");
    let folder = Folder {
        fits_dir: clean.join("fits"),
        data_dir: clean.clone(),
    };
    let (vf, cases) = folder.cases(&[], true).unwrap();
    for c in &cases {
        let mut cs = cornering::run(&folder, &vf, c, Default::default()).unwrap();
        let two = axle::small_signal(&cs).unwrap();
        let truth = [
            truth_of(&clean, &c.case, "c1"),
            truth_of(&clean, &c.case, "c2"),
        ];
        let axle::Kinematics::TwoTrack {
            correction_percent,
            load_sensitivity_given,
            load_sensitivity_std,
            ..
        } = two.kinematics
        else {
            panic!("{:?}", two.kinematics)
        };
        // The correction is what single-track kinematics overstate: 1-2% on C1 (the first-
        // order estimate ε λ_f h l (β + a/R) C1/(m_f b g R) is about 1.1% here), a few
        // tenths on C2; ε is the default, whose uncertainty widens the interval.
        assert!(
            (-2.5..-0.7).contains(&correction_percent[0]),
            "{correction_percent:?}"
        );
        assert!(correction_percent[1].abs() < 0.6, "{correction_percent:?}");
        assert!(!load_sensitivity_given && load_sensitivity_std[0] > 0.0);
        // Without the table: today's estimator, its bias stated as a bound that covers it,
        // and the interval widened by it contains the truth.
        cs.two_track = None;
        let one = axle::small_signal(&cs).unwrap();
        let axle::Kinematics::SingleTrack { bound_percent } = one.kinematics else {
            panic!("{:?}", one.kinematics)
        };
        for (i, iv) in [one.c1, one.c2].iter().enumerate() {
            // The bound covers the two-track correction (the kinematic bias), and on C1
            // the whole deviation from the truth.
            let dev = 100.0 * (iv.value / truth[i] - 1.0);
            let covered = if i == 0 { dev } else { correction_percent[1] };
            assert!(
                bound_percent[i] >= covered.abs(),
                "{i}: bound {bound_percent:?}, deviation {dev:+.2}%, correction {correction_percent:?}"
            );
            assert!(
                iv.ci95[0] <= truth[i] && truth[i] <= iv.ci95[1],
                "{i}: {iv:?} {}",
                truth[i]
            );
        }
        let dev1 = 100.0 * (one.c1.value / truth[0] - 1.0);
        assert!(dev1 > 0.8, "single-track C1 {dev1:+.2}%");
        assert!(one.front.model_form_std > two.front.model_form_std);
    }
}

/// vehicle.toml with `[geometry]` lines replaced: `from` → `to`.
fn vehicle_with(from: &str, to: &str) -> crate::common::TempDir {
    let w = workspace();
    let p = w.path().join("data/vehicle.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    assert!(text.contains(from), "{from}");
    std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
    w
}

#[test]
fn a_non_physical_geometry_table_is_one_line_with_exit_2() {
    for (from, to, needle) in [
        (
            "cg_height = 0.55 ",
            "cg_height = -0.55 ",
            "geometry.cg_height = -0.55",
        ),
        (
            "track_front = 1.48 ",
            "track_front = 1480.0 ",
            "geometry.track_front = 1480",
        ),
        (
            "cg_height = 0.565",
            "cg_height = 0.0",
            "cases.loaded.geometry.cg_height = 0",
        ),
        (
            "ackermann = 0.0",
            "ackermann = 60.0",
            "geometry.ackermann = 60",
        ),
        (
            "ackermann = 0.0",
            "load_sensitivity = -0.2",
            "geometry.load_sensitivity = -0.2",
        ),
        ("track_rear = 1.46 ", "", "has no track_rear"),
        (
            "ackermann = 0.0",
            "front_load_transfer_share = 0.6",
            "gives the load transfer twice",
        ),
        (
            "roll_centre_rear = 0.12",
            "roll_centre_rear = 0.7",
            "at or above the CG height",
        ),
        // Roll stiffnesses per degree instead of per radian cannot hold the body up.
        (
            "roll_stiffness_front = 38000.0  # N m/rad\nroll_stiffness_rear = 25000.0",
            "roll_stiffness_front = 663.0\nroll_stiffness_rear = 436.0",
            "the roll is unstable",
        ),
        (
            "ackermann = 0.0",
            "ackerman = 0.0",
            "unknown field `ackerman`",
        ),
    ] {
        let w = vehicle_with(from, to);
        let r = vdyn(w.path(), &["fit", "axle", "--all", "--no-figures"]);
        assert_input_error(&r, needle);
    }
}

#[test]
fn fit_axle_says_which_kinematics_it_used() {
    let w = workspace();
    let f = "steady_state_circular_unloaded.mat";
    std::fs::copy(data_dir().join(f), w.path().join("data").join(f)).unwrap();
    let r = vdyn(
        w.path(),
        &["fit", "axle", "--case", "unloaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("kinematics: two-track kinematics and load transfer of vehicle.toml's [geometry] applied: C1 -"),
        "{}",
        r.stdout
    );
    let fit = std::fs::read_to_string(w.path().join("fits/unloaded.toml")).unwrap();
    assert!(fit.contains("two-track kinematics"), "{fit}");
    // Without the table it says so, and names the bound.
    let w = vehicle_with("[geometry]", "[ignored]");
    let p = w.path().join("data/vehicle.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    let cut: String = text.split("\n[ignored]").next().unwrap().replace(
        "geometry = { cg_height = 0.565 }   # CG height [m], from tilting the car on the scales\n",
        "",
    );
    std::fs::write(&p, cut).unwrap();
    // The bundled records' mounted sensors need [geometry]'s CG height to be corrected, so
    // this half reads the same programme recorded through ideal sensors.
    for g in ["reference_vehicle.toml", "truth.toml"] {
        std::fs::copy(data_dir().join(g), w.path().join("data").join(g)).unwrap();
    }
    let r = vdyn(w.path(), &["synth", "--ideal-sensors"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = vdyn(
        w.path(),
        &["fit", "axle", "--case", "unloaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("kinematics: single-track kinematics (no [geometry] in vehicle.toml): the circle's two-track bias, up to"),
        "{}",
        r.stdout
    );
}
