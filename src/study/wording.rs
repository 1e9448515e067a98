//! The words of the study's verdicts and warnings, written once: an exhaustive `match` per
//! type, so that a new variant does not compile until it has its sentence. The CLI and the
//! report print these; the decisions themselves are made in [`super::verdict`] and by the
//! producers of the warnings.

use super::manoeuvres::RunSpeed;
use super::verdict::{CgShift, LaneFit, SpecialSpeed, Steer, TruthCover};
use super::zeroing::{Zeros, LEAD_IN_MIN};
use super::Warning;
use crate::ident::warning::{FitWarning, FrfWarning, NotRelaxationReason};
use std::fmt;

impl Steer {
    /// The noun: "understeer", "neutral" or "oversteer".
    pub fn word(self) -> &'static str {
        match self {
            Steer::Understeer => "understeer",
            Steer::Neutral => "neutral",
            Steer::Oversteer => "oversteer",
        }
    }
    /// The predicate of "the car is …": "understeered", "neutral" or "oversteered".
    pub fn adjective(self) -> &'static str {
        match self {
            Steer::Understeer => "understeered",
            Steer::Neutral => "neutral",
            Steer::Oversteer => "oversteered",
        }
    }
}

impl fmt::Display for Steer {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.word())
    }
}

impl fmt::Display for super::derived::Determination {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            super::derived::Determination::Determined => "determined",
            super::derived::Determination::NotDetermined => "not determined by this test",
        })
    }
}

/// The note after a positive parameter's interval: ", not determined by this test" when
/// its [`super::derived::Determination`] says so (none for a determined parameter or one
/// without the flag).
pub fn undetermined_note(d: Option<super::derived::Determination>) -> String {
    match d {
        Some(x @ super::derived::Determination::NotDetermined) => format!(", {x}"),
        _ => String::new(),
    }
}

impl SpecialSpeed {
    /// The speed with its interval, rounded to two significant digits of the interval's
    /// half-width: "168 [160, 177] km/h".
    fn determined(kmh: f64, ci: [f64; 2]) -> String {
        let d = super::derived::decimals(0.5 * (ci[1] - ci[0]), 0).max(-3);
        let r = |x| super::derived::rounded(x, d);
        format!("{} [{}, {}] km/h", r(kmh), r(ci[0]), r(ci[1]))
    }

    /// A lower bound, to three significant digits (it is a bound, not an estimate).
    fn bound(kmh: f64) -> String {
        let d = (2 - kmh.abs().log10().floor() as i32).min(1);
        super::derived::rounded(kmh, d)
    }

    /// The known bounds of an undetermined speed: "characteristic speed above 739 km/h, or
    /// critical speed above 974 km/h".
    fn bounds(characteristic: Option<f64>, critical: Option<f64>) -> String {
        let parts: Vec<String> = [
            characteristic.map(|v| format!("characteristic speed above {} km/h", Self::bound(v))),
            critical.map(|v| format!("critical speed above {} km/h", Self::bound(v))),
        ]
        .into_iter()
        .flatten()
        .collect();
        if parts.is_empty() {
            "no characteristic or critical speed".into()
        } else {
            parts.join(", or ")
        }
    }

    /// A table cell under a "[km/h]" heading: "characteristic 168 [160, 177]", or the bounds.
    pub fn cell(self) -> String {
        let bare = |kmh, ci| Self::determined(kmh, ci).replace(" km/h", "");
        match self {
            SpecialSpeed::Characteristic { kmh, ci95_kmh } => {
                format!("characteristic {}", bare(kmh, ci95_kmh))
            }
            SpecialSpeed::Critical { kmh, ci95_kmh } => {
                format!("critical {}", bare(kmh, ci95_kmh))
            }
            SpecialSpeed::Undetermined {
                characteristic_above_kmh,
                critical_above_kmh,
            } => format!(
                "not determined: {}",
                Self::bounds(characteristic_above_kmh, critical_above_kmh)
            ),
        }
    }

    /// The end of 2e's sentence on how the yaw-velocity gain grows with speed.
    pub fn gain_trend(self) -> String {
        match self {
            SpecialSpeed::Characteristic { kmh, ci95_kmh } => format!(
                "the gain rises less than linearly with speed and peaks at the characteristic speed {}",
                Self::determined(kmh, ci95_kmh)
            ),
            SpecialSpeed::Critical { kmh, ci95_kmh } => format!(
                "the gain rises faster than linearly and grows without bound towards the critical speed {}",
                Self::determined(kmh, ci95_kmh)
            ),
            SpecialSpeed::Undetermined {
                characteristic_above_kmh: None,
                critical_above_kmh: None,
            } => "the gain rises linearly with speed".into(),
            SpecialSpeed::Undetermined {
                characteristic_above_kmh,
                critical_above_kmh,
            } => format!(
                "η's interval contains 0, so whether the gain peaks or grows without bound is not determined by these data: {}",
                Self::bounds(characteristic_above_kmh, critical_above_kmh)
            ),
        }
    }
}

/// "characteristic speed 168 [160, 177] km/h", "critical speed …", or, when η's interval
/// contains 0, "characteristic or critical speed not determined by these data: …", as the
/// CLI prints it.
impl fmt::Display for SpecialSpeed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SpecialSpeed::Characteristic { kmh, ci95_kmh } => {
                write!(f, "characteristic speed {}", Self::determined(kmh, ci95_kmh))
            }
            SpecialSpeed::Critical { kmh, ci95_kmh } => {
                write!(f, "critical speed {}", Self::determined(kmh, ci95_kmh))
            }
            SpecialSpeed::Undetermined {
                characteristic_above_kmh,
                critical_above_kmh,
            } => write!(
                f,
                "characteristic or critical speed not determined by these data (η's interval contains 0): {}",
                Self::bounds(characteristic_above_kmh, critical_above_kmh)
            ),
        }
    }
}

impl LaneFit {
    /// "lower" or "higher": the lane change's fit against the J-turn's.
    pub fn word(self) -> &'static str {
        match self {
            LaneFit::Lower => "lower",
            LaneFit::Higher => "higher",
        }
    }
}

impl crate::ident::frf_uncertainty::CSource {
    /// The stiffness in words: "the small-signal C1, C2" or "the secant C1, C2 of 2c".
    pub fn word(self) -> &'static str {
        use crate::ident::frf_uncertainty::CSource;
        match self {
            CSource::SmallSignal => "the small-signal C1, C2",
            CSource::Secant => "the secant C1, C2 of 2c",
        }
    }
    /// The short form of tables and command output: "small-signal" or "2c secant".
    pub fn short(self) -> &'static str {
        use crate::ident::frf_uncertainty::CSource;
        match self {
            CSource::SmallSignal => "small-signal",
            CSource::Secant => "2c secant",
        }
    }
}

impl fmt::Display for crate::ident::frf_uncertainty::CSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.word())
    }
}

impl TruthCover {
    /// "yes" or "no", the truth table's "truth inside" column.
    pub fn word(self) -> &'static str {
        match self {
            TruthCover::Inside => "yes",
            TruthCover::Outside => "no",
        }
    }
}

impl CgShift {
    /// "rearwards" or "forwards".
    pub fn word(self) -> &'static str {
        match self {
            CgShift::Rearwards { .. } => "rearwards",
            CgShift::Forwards { .. } => "forwards",
        }
    }
}

/// "100 km/h", "measured mean 99.87 km/h" or "measured vx, sample by sample".
impl fmt::Display for RunSpeed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            RunSpeed::Constant { kmh } => write!(f, "{kmh} km/h"),
            RunSpeed::MeasuredMean { kmh } => write!(f, "measured mean {kmh:.2} km/h"),
            RunSpeed::MeasuredVarying => f.write_str("measured vx, sample by sample"),
        }
    }
}

impl fmt::Display for FitWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FitWarning::SolverFailed {
                plain,
                line_search,
                damped,
            } => write!(
                f,
                "the solver failed (Gauss-Newton: {plain}; with line search: {line_search}; damped: {damped}): the values are the starting point, not an estimate"
            ),
            FitWarning::StepCap { steps } => write!(
                f,
                "the damped solver stopped at its cap of {steps} steps without converging: the values are not an estimate"
            ),
            FitWarning::RankDeficient { condition } => write!(
                f,
                "rank-deficient Jacobian (condition number {condition:.2e}): the parameters are not identifiable from these data"
            ),
            FitWarning::IllConditioned { condition } => write!(
                f,
                "ill-conditioned fit (condition number of the scaled JᵀJ {condition:.2e})"
            ),
            FitWarning::AtBound { name, value } => write!(f, "{name} is at its bound {value:.4e}"),
            FitWarning::WideInterval { name } => write!(
                f,
                "the 95% interval of {name} is wider than the estimate itself"
            ),
            FitWarning::QpArgminDiffer {
                difference,
                tolerance,
            } => write!(
                f,
                "the QP (clarabel) and argmin solutions differ by {difference:.1e}, more than {tolerance:.0e}"
            ),
            FitWarning::EtaSignUnknown { value, half_width } => write!(
                f,
                "the 95% interval of the understeer gradient ({value:.3} ± {half_width:.3} deg/g) is wider than its value: its sign is not established"
            ),
            FitWarning::RadiusSpread { percent, min, max } => write!(
                f,
                "the corner radius varies by {percent:.0}% between runs ({min:.1} to {max:.1} m): not one circle; consider --radius per-run"
            ),
            FitWarning::Intercepts {
                formulation,
                warning,
            } => write!(f, "{formulation} intercepts: {warning}"),
            FitWarning::InterceptsDisagree {
                c1,
                c2,
                steer_offset,
                beta_offset,
            } => write!(
                f,
                "fixed and free intercepts disagree beyond their intervals (C1 {:.0} vs {:.0}, C2 {:.0} vs {:.0} N/rad): sensor offsets of {steer_offset:.4} rad steering and {beta_offset:.4} rad side slip bias the fixed formulation",
                c1[0], c1[1], c2[0], c2[1]
            ),
            FitWarning::CurveNotFitted { axle, curve, error } => {
                write!(f, "{axle} axle, {curve}: {error}")
            }
        }
    }
}

/// The message for a lag that tyre relaxation does not explain.
pub const NOT_RELAXATION: &str = "the lag in these data is not tyre relaxation (likely roll or suspension compliance, which the model does not contain)";
/// The message for a lag that tyre relaxation explains, with a structured remainder.
pub const REMAINDER: &str = "tyre relaxation explains the lag, with a structured remainder that the model does not contain (roll, suspension compliance or tyre non-linearity), which k may partly absorb";

fn k_bound(at_bound: bool) -> &'static str {
    if at_bound {
        " (k at its bound)"
    } else {
        ""
    }
}

fn model_name(relaxation: bool) -> &'static str {
    if relaxation {
        "with relaxation"
    } else {
        "without relaxation"
    }
}

impl fmt::Display for NotRelaxationReason {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NotRelaxationReason::NotConverged => {
                f.write_str("the relaxation fit did not converge")
            }
            NotRelaxationReason::Unexplained {
                reduced_chi2,
                lag_share_left,
                lag_share_max,
            } => write!(
                f,
                "the relaxation model leaves structured residuals with a reduced χ² of {:.1}, {:.0}% of the misfit beyond the noise without relaxation (tyre relaxation leaves at most {:.0}%)",
                reduced_chi2,
                100.0 * lag_share_left,
                100.0 * lag_share_max
            ),
            NotRelaxationReason::ImplausibleSigma {
                sigma,
                k_at_bound,
                plausible,
            } => write!(
                f,
                "σ1 = {:.3} m, σ2 = {:.3} m{} lie outside the {}-{} m of a passenger-car tyre",
                sigma[0],
                sigma[1],
                k_bound(*k_at_bound),
                plausible[0],
                plausible[1]
            ),
        }
    }
}

impl fmt::Display for FrfWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            FrfWarning::YawInertia { warning } => write!(f, "yaw inertia: {warning}"),
            FrfWarning::Relaxation { warning } => write!(f, "relaxation: {warning}"),
            FrfWarning::NotRelaxation { reason } => write!(f, "{NOT_RELAXATION}: {reason}"),
            FrfWarning::Remainder {
                lag_share_left,
                reduced_chi2,
            } => write!(
                f,
                "{REMAINDER}: relaxation leaves {:.1}% of the misfit beyond the noise without it (reduced χ² {:.1} → {:.1}), in structured residuals",
                100.0 * lag_share_left,
                reduced_chi2[0],
                reduced_chi2[1]
            ),
            FrfWarning::NotSupported {
                sigma1,
                k_at_bound,
                p,
            } => write!(
                f,
                "relaxation not supported by these data: σ1 = {:.4} m{}, F-test p = {:.3}; the tyre lag is not measurable",
                sigma1,
                k_bound(*k_at_bound),
                p
            ),
            FrfWarning::ChiSquareTooLarge {
                relaxation,
                reduced_chi2,
            } => write!(
                f,
                "the model {} does not explain the data within their noise: reduced χ² = {reduced_chi2:.1} (the intervals are widened by √χ² = {:.1})",
                model_name(*relaxation),
                reduced_chi2.sqrt()
            ),
            FrfWarning::StructuredResiduals { relaxation, runs_p } => write!(
                f,
                "the residuals {} are structured over frequency (runs test {})",
                model_name(*relaxation),
                p_is(*runs_p)
            ),
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::Fit(w) => w.fmt(f),
            Warning::Frf(w) => w.fmt(f),
            Warning::SpeedSpread {
                percent,
                min_kmh,
                max_kmh,
            } => write!(
                f,
                "the speed varies by {percent:.1}% ({min_kmh:.1} to {max_kmh:.1} km/h): the FRFs mix speeds"
            ),
            Warning::LagIsRoll {
                aic_roll,
                aic_relaxation,
            } => write!(
                f,
                "the lag in these data is roll: the roll model explains it (AIC {aic_roll:.1} against {aic_relaxation:.1} with relaxation), and adding relaxation to it is not supported"
            ),
            Warning::LagIsDelay {
                delay_s,
                ci95_s,
                aic_delay,
                aic_no_delay,
            } => {
                let half = 0.5e3 * (ci95_s[1] - ci95_s[0]);
                let ms = 1e3 * delay_s.abs();
                let (late, key) = if *delay_s > 0.0 {
                    ("δ_s late", format!("delta_s = {:.3}", delay_s.abs()))
                } else {
                    ("a_y, r late", format!("ay = {0:.3} and r = {0:.3}", delay_s.abs()))
                };
                write!(
                    f,
                    "a constant delay of {ms:.1} ± {half:.1} ms between δ_s and a_y, r ({late}) — not tyre relaxation, so k and σ of the relaxation fit are not the tyres' (AIC {aic_delay:.1} with the delay against {aic_no_delay:.1} without); give it in `[sensors.delay_s] {key}` of vehicle.toml"
                )
            }
            Warning::SteeringRate {
                deg_s,
                plausible_deg_s,
            } => write!(
                f,
                "steering rate {deg_s:.0} °/s exceeds what a driver or robot can do ({plausible_deg_s:.0} °/s): check the time base or the sampling"
            ),
            Warning::TyreLoadLimit { worst, limit } => write!(
                f,
                "the optimum's dynamic tyre load {:.1}% exceeds the {:.0}% limit",
                100.0 * worst,
                100.0 * limit
            ),
            Warning::SandwichSingular { record } => write!(
                f,
                "{record}: the sandwich covariance is singular; the intervals are noise-only and too narrow"
            ),
            Warning::SecantStiffness { reason } => write!(
                f,
                "the small-signal C1, C2 could not be estimated ({reason}): the dynamic fits hold the secant C1, C2 of 2c"
            ),
            Warning::NoSaturation { ay_max } => write!(
                f,
                "no saturation is visible up to |a_y| = {ay_max:.2} m/s²: the characteristics are the linear stiffness"
            ),
            Warning::UnstableModel {
                model,
                speed_kmh,
                critical_kmh,
            } => write!(
                f,
                "the {model} is unstable at {speed_kmh:.1} km/h, above its critical speed {critical_kmh:.1} km/h: its a_y and r grow without bound, so its fit says nothing of the car (check C1, C2 of the fit file)"
            ),
            Warning::SpeedFarFromRecord {
                speed_kmh,
                measured_kmh,
                limit_percent,
            } => write!(
                f,
                "the simulation runs at {speed_kmh:.1} km/h, {:+.0}% from the record's mean {measured_kmh:.1} km/h (more than {limit_percent:.0}% apart): the fit compares a manoeuvre that was not driven",
                100.0 * (speed_kmh / measured_kmh - 1.0)
            ),
        }
    }
}

/// Warnings as the text lines of a fit file's `warnings`.
pub fn lines<W: fmt::Display>(warnings: &[W]) -> Vec<String> {
    warnings.iter().map(ToString::to_string).collect()
}

/// "zeroed on its 1.85 s straight lead-in (δ_s 0.111°, a_y 0.031 m/s², r 0.0011 rad/s
/// removed)".
impl fmt::Display for Zeros {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "zeroed on its {:.2} s straight lead-in (δ_s {:.3}°, a_y {:.3} m/s², r {:.4} rad/s removed)",
            self.lead_in_s,
            self.delta_s.to_degrees(),
            self.ay,
            self.r
        )
    }
}

/// How a record was compared: zeroed on its lead-in ([`Zeros`]' text), or as measured.
pub fn zeroing(z: Option<&Zeros>) -> String {
    z.map_or_else(
        || format!("compared as measured (no straight lead-in of {LEAD_IN_MIN} s to zero the sensors on)"),
        ToString::to_string,
    )
}

/// An ISO 7401 peak: "0.512 [0.49, 0.53] s, overshoot 12.3 [10.1, 14.4]%", "no overshoot", or
/// "-" without a step; with its 95% interval where there is one. `draws`: of a model, how many
/// of its draws overshoot (fewer than all: no interval, and the text says how many).
pub fn peak(
    p: Option<crate::signal::iso7401::Peak>,
    ci: Option<super::manoeuvres::PeakInterval>,
    draws: Option<usize>,
) -> String {
    use super::derived::with_interval;
    use crate::signal::iso7401::Peak;
    match (p, ci) {
        (
            Some(Peak::At {
                time_s,
                overshoot_percent,
            }),
            Some(ci),
        ) => format!(
            "{} s, overshoot {}%",
            with_interval(time_s, ci.time_s, 3),
            with_interval(overshoot_percent, ci.overshoot_percent, 1)
        ),
        (
            Some(Peak::At {
                time_s,
                overshoot_percent,
            }),
            None,
        ) => match draws {
            Some(n) => format!(
                "{time_s:.3} s, overshoot {overshoot_percent:.1}% (the model overshoots in {n} of its {} draws of C1, C2, Izz, k: no interval, which needs a peak in every draw)",
                super::manoeuvres::RESPONSE_DRAWS
            ),
            None => format!("{time_s:.3} s, overshoot {overshoot_percent:.1}%"),
        },
        (Some(Peak::NoOvershoot), _) => "no overshoot".into(),
        (None, _) => "-".into(),
    }
}

impl super::verdict::Waviness {
    /// How the slope stands against −2: "shows the −2 slope (−2 within its 95% interval)".
    pub fn phrase(self) -> String {
        use super::verdict::{Waviness, WAVINESS_TOLERANCE};
        match self {
            Waviness::WithinInterval => "shows the −2 slope (−2 within its 95% interval)".into(),
            Waviness::WithinTolerance => format!("shows the −2 slope (−2 outside its 95% interval but within the ±{WAVINESS_TOLERANCE} tolerance)"),
            Waviness::Departs => format!("departs from the −2 slope (−2 outside its 95% interval and the ±{WAVINESS_TOLERANCE} tolerance)"),
        }
    }
    /// The rule, one sentence.
    pub fn rule() -> String {
        format!("A slope shows the −2 of ISO 8608 when −2 lies within its 95% interval or within ±{} of it.", super::verdict::WAVINESS_TOLERANCE)
    }
}

impl crate::ident::axle::CurveKind {
    /// "Magic Formula", "brush axle" or "straight line".
    pub fn label(self) -> &'static str {
        use crate::ident::axle::CurveKind;
        match self {
            CurveKind::MagicFormula => "Magic Formula",
            CurveKind::Brush => "brush axle",
            CurveKind::Linear => "straight line",
        }
    }
}

/// A value with its 95% interval, both rounded to two significant digits of the interval's
/// half-width: "0.283 [0.280, 0.286]"; "0.2831 [unbounded above]" without an interval.
pub fn with_interval(value: f64, ci95: Option<[f64; 2]>, fallback_decimals: i32) -> String {
    match ci95 {
        Some([lo, hi]) => {
            let d = super::derived::decimals(0.5 * (hi - lo), fallback_decimals);
            let r = |x| super::derived::rounded(x, d);
            format!("{} [{}, {}]", r(value), r(lo), r(hi))
        }
        None => format!(
            "{} [unbounded above]",
            super::derived::rounded(value, fallback_decimals)
        ),
    }
}

/// A p value as an engineer reads it, "p < 0.001" or "p = 0.015" (three decimals, as the
/// tables' p columns).
pub fn p_is(p: f64) -> String {
    if p < 0.001 {
        "p < 0.001".into()
    } else {
        format!("p = {p:.3}")
    }
}

/// Below this largest |acceleration| [m/s²] the preloaded half car is at rest to machine
/// precision: its forces (10³-10⁴ N) balance to f64 round-off, about 2·10⁻¹⁶ of them, which
/// on the lightest mass (a wheel, tens of kg) is of order 10⁻¹⁴ m/s²; 10⁻¹² leaves a factor
/// of about 100.
pub const MACHINE_ZERO_ACCELERATION: f64 = 1e-12;

/// The largest acceleration of the preloaded drop, with its unit, as an engineer reads it:
/// zero to machine precision below [`MACHINE_ZERO_ACCELERATION`], else its value.
pub fn largest_acceleration(a: f64) -> String {
    if a < MACHINE_ZERO_ACCELERATION {
        "zero to machine precision (below 10⁻¹² m/s²)".into()
    } else if a < 1e-3 {
        format!("{} m/s², not zero to machine precision", sci(a, 2))
    } else {
        format!("{a:.3} m/s², not zero to machine precision")
    }
}

/// A number in scientific notation as printed text writes it: "5.3 × 10⁻¹⁵" with `n`
/// significant digits (no "e" notation in sentences).
pub fn sci(x: f64, n: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return if x == 0.0 { "0".into() } else { x.to_string() };
    }
    let e = format!("{:.*e}", n.saturating_sub(1), x);
    let (mantissa, exp) = e.split_once('e').unwrap_or((&e, "0"));
    format!(
        "{mantissa} × {}",
        power_of_ten(exp.parse().unwrap_or_default())
    )
}

/// 10 to the power `e` with a superscript exponent: "10⁻⁵", "10⁷".
pub fn power_of_ten(e: i32) -> String {
    let sup: String = e
        .to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹']
                [d.to_digit(10).unwrap_or(0) as usize],
        })
        .collect();
    format!("10{sup}")
}
