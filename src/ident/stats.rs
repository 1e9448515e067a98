//! Distribution quantiles used by the identification reports (statrs).
//!
//! statrs computes inverse CDFs by bisection (about 1e-5 relative); the tests below check the
//! quantiles against printed tables.

use statrs::distribution::{ContinuousCDF, FisherSnedecor, StudentsT};

/// Two-sided 95% Student-t quantile t_{0.975}(dof); the normal quantile for dof = 0 (unknown).
pub fn t_quantile_975(dof: usize) -> f64 {
    if dof == 0 {
        return f64::NAN;
    }
    StudentsT::new(0.0, 1.0, dof as f64)
        .map(|t| t.inverse_cdf(0.975))
        .unwrap_or(1.959964)
}

/// Upper tail probability P(F > f) of Fisher's F(d1, d2).
pub fn f_test_p(f: f64, d1: usize, d2: usize) -> f64 {
    if !(f.is_finite()) || d1 == 0 || d2 == 0 {
        return f64::NAN;
    }
    if f <= 0.0 {
        return 1.0;
    }
    FisherSnedecor::new(d1 as f64, d2 as f64)
        .map(|d| d.sf(f))
        .unwrap_or(f64::NAN)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn student_t_matches_table() {
        // Standard table values of t_{0.975}.
        for (dof, t) in [
            (1, 12.7062),
            (2, 4.3027),
            (5, 2.5706),
            (10, 2.2281),
            (30, 2.0423),
            (120, 1.9799),
        ] {
            let q = t_quantile_975(dof);
            assert!((q / t - 1.0).abs() < 5e-5, "dof {dof}: {q} vs {t}");
        }
    }

    #[test]
    fn f_distribution_matches_table() {
        // F_{0.95}(2, 10) = 4.1028, F_{0.99}(1, 20) = 8.0960.
        assert!((f_test_p(4.1028, 2, 10) - 0.05).abs() < 1e-4);
        assert!((f_test_p(8.0960, 1, 20) - 0.01).abs() < 1e-4);
    }
}
