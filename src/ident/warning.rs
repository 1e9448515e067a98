//! What an identification found questionable, as data: one variant per kind of warning,
//! carrying its numbers. The words are written in one place, `study::wording` (its
//! `Display`); results serialise the variants (snake_case `kind` plus their fields).

use serde::Serialize;

/// A warning of an identification (least squares, the steady-state cornering fit).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FitWarning {
    /// The solver failed; the values are its starting point.
    SolverFailed {
        /// Gauss-Newton's error.
        plain: String,
        /// Gauss-Newton with line search's error.
        line_search: String,
        /// The damped (Levenberg-Marquardt) step's error.
        damped: String,
    },
    /// The damped solver reached its step cap without meeting a stopping criterion.
    StepCap {
        /// Steps taken.
        steps: u64,
    },
    /// The Jacobian is rank-deficient: no covariance.
    RankDeficient {
        /// Condition number of the scaled JᵀJ (∞: a zero column).
        condition: f64,
    },
    /// The scaled JᵀJ is ill-conditioned (10⁸ to 10¹²).
    IllConditioned {
        /// Its condition number.
        condition: f64,
    },
    /// An estimate sits at a bound.
    AtBound {
        /// Parameter name.
        name: String,
        /// Its value.
        value: f64,
    },
    /// The 95% interval of a magnitude is wider than the estimate.
    WideInterval {
        /// Parameter name.
        name: String,
    },
    /// The QP (clarabel) and argmin solutions of the cornering fit differ.
    QpArgminDiffer {
        /// Largest relative difference.
        difference: f64,
        /// Its tolerance.
        tolerance: f64,
    },
    /// The 95% interval of η is wider than its value: its sign is not established.
    EtaSignUnknown {
        /// η [deg/g].
        value: f64,
        /// Half-width of its default interval [deg/g].
        half_width: f64,
    },
    /// The corner radius differs between runs by more than the warning threshold.
    RadiusSpread {
        /// max/min − 1 [%].
        percent: f64,
        /// Smallest radius [m].
        min: f64,
        /// Largest radius [m].
        max: f64,
    },
    /// A warning of one formulation of the cornering fit.
    Intercepts {
        /// "free" or "fixed".
        formulation: String,
        /// The formulation's warning.
        warning: Box<FitWarning>,
    },
    /// The fixed and free intercepts give C1, C2 whose intervals are disjoint.
    InterceptsDisagree {
        /// C1 fixed, free [N/rad].
        c1: [f64; 2],
        /// C2 fixed, free [N/rad].
        c2: [f64; 2],
        /// Free steering offset [rad].
        steer_offset: f64,
        /// Free side-slip offset [rad].
        beta_offset: f64,
    },
    /// An axle characteristic could not be fitted (the others may still be).
    CurveNotFitted {
        /// "front" or "rear".
        axle: String,
        /// The characteristic's name.
        curve: String,
        /// Why.
        error: String,
    },
}

/// A warning of the FRF fit of Izz and the tyre relaxation ([`crate::ident::frf`]).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FrfWarning {
    /// A least-squares warning of the fit without relaxation (Izz alone).
    YawInertia {
        /// The solver's warning.
        warning: FitWarning,
    },
    /// A least-squares warning of the fit with relaxation (Izz, k).
    Relaxation {
        /// The solver's warning.
        warning: FitWarning,
    },
    /// The lag the F-test finds is not tyre relaxation.
    NotRelaxation {
        /// Why the relaxation model is not credited with it.
        reason: NotRelaxationReason,
    },
    /// Relaxation explains the lag, leaving a structured remainder within the allowed share.
    Remainder {
        /// Share of the misfit beyond the noise left by relaxation [-].
        lag_share_left: f64,
        /// Reduced χ² without and with relaxation.
        reduced_chi2: [f64; 2],
    },
    /// The data do not support relaxation: the tyre lag is not measurable.
    NotSupported {
        /// Front relaxation length σ1 [m].
        sigma1: f64,
        /// Whether k sits at its bound.
        k_at_bound: bool,
        /// The F-test's p-value.
        p: f64,
    },
    /// A model does not explain the data within their noise (reduced χ² too large).
    ChiSquareTooLarge {
        /// Whether it is the model with relaxation.
        relaxation: bool,
        /// Its reduced χ².
        reduced_chi2: f64,
    },
    /// A model's residuals are structured over frequency (runs test).
    StructuredResiduals {
        /// Whether it is the model with relaxation.
        relaxation: bool,
        /// The runs test's p-value.
        runs_p: f64,
    },
}

/// Why the lag of an FRF record is not credited to tyre relaxation.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NotRelaxationReason {
    /// The relaxation fit did not converge.
    NotConverged,
    /// The relaxation model leaves too much structured misfit.
    Unexplained {
        /// Its reduced χ².
        reduced_chi2: f64,
        /// Share of the misfit beyond the noise it leaves [-].
        lag_share_left: f64,
        /// The share tyre relaxation may leave [-].
        lag_share_max: f64,
    },
    /// The relaxation lengths are not a passenger-car tyre's.
    ImplausibleSigma {
        /// σ1, σ2 [m].
        sigma: [f64; 2],
        /// Whether k sits at its bound.
        k_at_bound: bool,
        /// The plausible range [m].
        plausible: [f64; 2],
    },
}
