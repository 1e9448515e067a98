//! The unit tests of `vdyn::study::relaxation` (src/study/relaxation.rs).

use vdyn::ident::frf_roll::FrfModel;
use vdyn::study::relaxation::*;

/// A lag that relaxation explains, no roll.
fn tyre_lag() -> Evidence {
    Evidence {
        p_relaxation: 1e-9,
        relaxation_converged: true,
        relaxation_plausible: true,
        relaxation_explains: true,
        p_roll: 1e-3,
        p_roll_to_roll_relaxation: 1e-6,
        p_relaxation_to_roll_relaxation: 0.4,
        roll_measurable: true,
        roll_relaxation_measurable: false,
        roll_relaxation_k_at_bound: false,
        aic: [500.0, 100.0, 300.0, 101.0],
    }
}

/// A lag that the roll model explains.
fn roll_lag() -> Evidence {
    Evidence {
        p_relaxation: 1e-9,
        relaxation_converged: true,
        relaxation_plausible: true,
        relaxation_explains: false,
        p_roll: 1e-12,
        p_roll_to_roll_relaxation: 0.6,
        p_relaxation_to_roll_relaxation: 1e-9,
        roll_measurable: true,
        roll_relaxation_measurable: true,
        roll_relaxation_k_at_bound: true,
        aic: [900.0, 300.0, 60.0, 62.0],
    }
}

#[test]
fn tyre_relaxation_without_roll_selects_relaxation() {
    let e = tyre_lag();
    assert_eq!(decide(&e), Relaxation::Supported);
    assert_eq!(chosen(&e, decide(&e)), FrfModel::Relaxation);
}

#[test]
fn a_lag_that_roll_explains_is_not_relaxation_and_selects_roll() {
    let e = roll_lag();
    assert_eq!(decide(&e), Relaxation::NotRelaxation(Cause::Roll));
    assert_eq!(chosen(&e, decide(&e)), FrfModel::Roll);
    // Even when the relaxation fit alone would have looked credible.
    let e2 = Evidence {
        relaxation_explains: true,
        ..e
    };
    assert_eq!(decide(&e2), Relaxation::NotRelaxation(Cause::Roll));
}

#[test]
fn thresholds_of_the_roll_verdict() {
    // Adding relaxation to roll significant (just below α) with k inside its bounds:
    // roll does not explain the whole lag, and the relaxation verdict stands.
    let e = Evidence {
        p_roll_to_roll_relaxation: 0.049,
        roll_relaxation_k_at_bound: false,
        relaxation_explains: true,
        ..roll_lag()
    };
    assert_eq!(decide(&e), Relaxation::Supported);
    // At α it does.
    let e = Evidence {
        p_roll_to_roll_relaxation: ALPHA,
        ..e
    };
    assert_eq!(decide(&e), Relaxation::NotRelaxation(Cause::Roll));
    // A roll model with the larger AIC does not explain the lag.
    let mut e = roll_lag();
    e.aic[2] = e.aic[1] + 1e-9;
    assert_eq!(decide(&e), Relaxation::NotRelaxation(Cause::LagShape));
    // Nor one whose K_φ is not measurable.
    let e = Evidence {
        roll_measurable: false,
        ..roll_lag()
    };
    assert_eq!(decide(&e), Relaxation::NotRelaxation(Cause::LagShape));
}

#[test]
fn the_other_causes_and_no_improvement() {
    let base = tyre_lag();
    let e = Evidence {
        relaxation_converged: false,
        ..base
    };
    assert_eq!(decide(&e), Relaxation::NotRelaxation(Cause::NotConverged));
    let e = Evidence {
        relaxation_plausible: false,
        ..base
    };
    assert_eq!(
        decide(&e),
        Relaxation::NotRelaxation(Cause::ImplausibleLengths)
    );
    // p at α: not significant.
    let e = Evidence {
        p_relaxation: ALPHA,
        ..base
    };
    assert_eq!(decide(&e), Relaxation::NoImprovement);
    // Then roll is chosen when it beats the 2-state model, else the 2-state model.
    assert_eq!(chosen(&e, decide(&e)), FrfModel::Roll);
    let e = Evidence { p_roll: 0.2, ..e };
    assert_eq!(chosen(&e, decide(&e)), FrfModel::Rigid);
}

/// A delay of 30 ms the relaxation + delay model finds.
fn late_steering() -> DelayEvidence {
    DelayEvidence {
        aic_delay: [3600.0, 80.0],
        aic_no_delay: 33_000.0,
        p_delay: [1e-40, 1e-100],
        delay_s: [[0.017, 0.016, 0.018], [0.030, 0.0297, 0.0303]],
    }
}

#[test]
fn a_delay_is_found_by_aic_significance_a_nonzero_interval_and_its_size() {
    let e = late_steering();
    assert_eq!(
        decide_delay(&e),
        Delay::Found {
            delay_s: 0.030,
            ci95_s: [0.0297, 0.0303],
            with_relaxation: true
        }
    );
    // It replaces the relaxation verdict, and the 2-state model is the one chosen.
    let v = decide_after(&tyre_lag(), decide_delay(&e));
    assert_eq!(v, Relaxation::NotRelaxation(Cause::Delay));
    assert_eq!(chosen(&tyre_lag(), v), FrfModel::Rigid);
    // Each condition can fail it: AIC not below every model without a delay, the F-test
    // at α, an interval through zero, a delay below the smallest reported.
    let no = |e: DelayEvidence| decide_delay(&e) == Delay::NotFound;
    assert!(no(DelayEvidence {
        aic_no_delay: 80.0,
        ..e
    }));
    assert!(no(DelayEvidence {
        p_delay: [1e-40, ALPHA],
        ..e
    }));
    assert!(no(DelayEvidence {
        delay_s: [e.delay_s[0], [0.030, -0.001, 0.061]],
        ..e
    }));
    assert!(no(DelayEvidence {
        delay_s: [e.delay_s[0], [0.0019, 0.0018, 0.0020]],
        ..e
    }));
    // Without a delay the relaxation verdict is the one without it.
    assert_eq!(
        decide_after(&tyre_lag(), Delay::NotFound),
        Relaxation::Supported
    );
}

#[test]
fn roll_adds_to_relaxation_selects_roll_plus_relaxation() {
    let e = Evidence {
        roll_relaxation_measurable: true,
        p_relaxation_to_roll_relaxation: 1e-4,
        aic: [500.0, 100.0, 300.0, 80.0],
        ..tyre_lag()
    };
    assert_eq!(decide(&e), Relaxation::Supported);
    assert_eq!(chosen(&e, decide(&e)), FrfModel::RollRelaxation);
}
