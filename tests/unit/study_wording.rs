//! The unit tests of `vdyn::study::wording` (src/study/wording.rs).

use vdyn::ident::warning::{FitWarning, FrfWarning, NotRelaxationReason};
use vdyn::study::verdict::Steer;
use vdyn::study::wording::*;
use vdyn::study::Warning;

#[test]
fn the_largest_acceleration_reads_without_e_notation() {
    assert_eq!(
        largest_acceleration(5.3e-15),
        "zero to machine precision (below 10⁻¹² m/s²)"
    );
    assert_eq!(
        largest_acceleration(3.2e-6),
        "3.2 × 10⁻⁶ m/s², not zero to machine precision"
    );
    assert_eq!(
        largest_acceleration(0.25),
        "0.250 m/s², not zero to machine precision"
    );
}

#[test]
fn p_values_read_as_an_engineer_reads_them() {
    for (p, w) in [
        (2.7e-103, "p < 0.001"),
        (9.99e-4, "p < 0.001"),
        (0.0013, "p = 0.001"),
        (0.015, "p = 0.015"),
        (0.5, "p = 0.500"),
    ] {
        assert_eq!(p_is(p), w);
    }
}

#[test]
fn every_steer_has_its_words() {
    for (s, w, a) in [
        (Steer::Understeer, "understeer", "understeered"),
        (Steer::Neutral, "neutral", "neutral"),
        (Steer::Oversteer, "oversteer", "oversteered"),
    ] {
        assert_eq!((s.word(), s.adjective(), s.to_string().as_str()), (w, a, w));
    }
}

#[test]
fn warnings_carry_their_numbers_into_the_text() {
    let w = Warning::Fit(FitWarning::Intercepts {
        formulation: "free".into(),
        warning: Box::new(FitWarning::AtBound {
            name: "C1".into(),
            value: 1e3,
        }),
    });
    assert_eq!(
        w.to_string(),
        "free intercepts: C1 is at its bound 1.0000e3"
    );
    let t = Warning::TyreLoadLimit {
        worst: 0.3456,
        limit: 0.3,
    };
    assert_eq!(
        t.to_string(),
        "the optimum's dynamic tyre load 34.6% exceeds the 30% limit"
    );
}

#[test]
fn frf_warnings_keep_their_sentences() {
    let not = |reason| FrfWarning::NotRelaxation { reason }.to_string();
    assert_eq!(
            not(NotRelaxationReason::ImplausibleSigma {
                sigma: [0.0012, 0.0034],
                k_at_bound: true,
                plausible: [0.1, 1.0],
            }),
            format!("{NOT_RELAXATION}: σ1 = 0.001 m, σ2 = 0.003 m (k at its bound) lie outside the 0.1-1 m of a passenger-car tyre")
        );
    assert_eq!(
            not(NotRelaxationReason::Unexplained {
                reduced_chi2: 7.26,
                lag_share_left: 0.2,
                lag_share_max: 0.05,
            }),
            format!("{NOT_RELAXATION}: the relaxation model leaves structured residuals with a reduced χ² of 7.3, 20% of the misfit beyond the noise without relaxation (tyre relaxation leaves at most 5%)")
        );
    let cases = [
            (
                FrfWarning::NotSupported {
                    sigma1: 0.00051,
                    k_at_bound: false,
                    p: 0.5,
                },
                "relaxation not supported by these data: σ1 = 0.0005 m, F-test p = 0.500; the tyre lag is not measurable".to_string(),
            ),
            (
                FrfWarning::ChiSquareTooLarge {
                    relaxation: true,
                    reduced_chi2: 4.0,
                },
                "the model with relaxation does not explain the data within their noise: reduced χ² = 4.0 (the intervals are widened by √χ² = 2.0)".to_string(),
            ),
            (
                FrfWarning::StructuredResiduals {
                    relaxation: false,
                    runs_p: 1.5e-5,
                },
                "the residuals without relaxation are structured over frequency (runs test p < 0.001)".to_string(),
            ),
            (
                FrfWarning::Remainder {
                    lag_share_left: 0.0123,
                    reduced_chi2: [30.0, 2.5],
                },
                format!("{REMAINDER}: relaxation leaves 1.2% of the misfit beyond the noise without it (reduced χ² 30.0 → 2.5), in structured residuals"),
            ),
        ];
    for (w, text) in cases {
        assert_eq!(w.to_string(), text);
    }
    let roll = Warning::LagIsRoll {
        aic_roll: -12.34,
        aic_relaxation: 5.0,
    };
    assert_eq!(roll.to_string(), "the lag in these data is roll: the roll model explains it (AIC -12.3 against 5.0 with relaxation), and adding relaxation to it is not supported");
    let speed = Warning::SpeedSpread {
        percent: 6.26,
        min_kmh: 70.04,
        max_kmh: 75.0,
    };
    assert_eq!(
        speed.to_string(),
        "the speed varies by 6.3% (70.0 to 75.0 km/h): the FRFs mix speeds"
    );
}
