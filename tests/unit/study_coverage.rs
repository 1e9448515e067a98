//! The unit tests of `vdyn::study::coverage` (src/study/coverage.rs).

use vdyn::study::coverage::*;

#[test]
fn the_verdict_turns_at_the_binomial_lower_tail() {
    // Binomial(20, 0.95): P(X ≤ 16) = 0.0159, P(X ≤ 17) = 0.0755 (from the pmf
    // 0.3585, 0.3774, 0.1887, 0.0596 of 20, 19, 18, 17).
    assert_eq!(CoverageVerdict::of(17, 20), CoverageVerdict::Consistent);
    assert_eq!(CoverageVerdict::of(16, 20), CoverageVerdict::TooNarrow);
    assert_eq!(CoverageVerdict::of(20, 20), CoverageVerdict::Consistent);
    // Binomial(50, 0.95): P(X ≤ 44) = 0.0378, P(X ≤ 43) = 0.0118.
    assert_eq!(CoverageVerdict::of(44, 50), CoverageVerdict::Consistent);
    assert_eq!(CoverageVerdict::of(43, 50), CoverageVerdict::TooNarrow);
}

fn row(covers_truth: usize, covers_target: usize, bias_percent: f64) -> CoverageRow {
    CoverageRow {
        case: "c".into(),
        parameter: "Izz".into(),
        mean_half_width_percent: 1.0,
        covers_truth,
        covers_target,
        bias_percent,
    }
}

#[test]
fn the_shortfall_tells_bias_from_narrow_intervals() {
    assert_eq!(
        TruthShortfall::of(&row(17, 20, 2.0), 20),
        TruthShortfall::None
    );
    assert_eq!(
        TruthShortfall::of(&row(16, 17, 1.1), 20),
        TruthShortfall::Bias { percent: 1.1 }
    );
    assert_eq!(
        TruthShortfall::of(&row(5, 16, 1.1), 20),
        TruthShortfall::TooNarrow
    );
}

#[test]
fn the_targets_turn_at_90_percent_and_half_a_percent() {
    // 18 of 20 is 90%: met; 17 is not. |bias| 0.5% is met, 0.51% is not.
    assert!(Targets::of(&row(18, 20, 0.5), 20).met());
    assert!(!Targets::of(&row(17, 20, 0.0), 20).coverage_met);
    let t = Targets::of(&row(20, 20, -0.51), 20);
    assert!(t.coverage_met && !t.bias_met);
}
