//! The words of the study's verdicts and warnings, written once: an exhaustive `match` per
//! type, so that a new variant does not compile until it has its sentence. The CLI and the
//! report print these; the decisions themselves are made in [`super::verdict`] and by the
//! producers of the warnings.

use super::manoeuvres::RunSpeed;
use super::verdict::{CgShift, LaneFit, SpecialSpeed, Steer, TruthCover};
use super::zeroing::{Zeros, LEAD_IN_MIN};
use super::Warning;
use crate::ident::warning::FitWarning;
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

impl SpecialSpeed {
    /// The kind of speed: "characteristic", "critical", or None when there is none.
    pub fn kind_word(self) -> Option<&'static str> {
        match self {
            SpecialSpeed::Characteristic { .. } => Some("characteristic"),
            SpecialSpeed::Critical { .. } => Some("critical"),
            SpecialSpeed::None => None,
        }
    }
}

/// "characteristic speed 71.3 km/h", "critical speed …" or "neutral: no characteristic
/// speed", as the CLI prints it.
impl fmt::Display for SpecialSpeed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            SpecialSpeed::Characteristic { kmh } => write!(f, "characteristic speed {kmh:.1} km/h"),
            SpecialSpeed::Critical { kmh } => write!(f, "critical speed {kmh:.1} km/h"),
            SpecialSpeed::None => f.write_str("neutral: no characteristic speed"),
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
            FitWarning::SolverFailed { plain, line_search } => write!(
                f,
                "the solver failed (Gauss-Newton: {plain}; with line search: {line_search}): the values are the starting point, not an estimate"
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

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Warning::Fit(w) => w.fmt(f),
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
            Warning::NoSaturation { ay_max } => write!(
                f,
                "no saturation is visible up to |a_y| = {ay_max:.2} m/s²: the characteristics are the linear stiffness"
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

/// An ISO 7401 peak: "0.512 s, overshoot 12.3%", "no overshoot", or "-" without a step.
pub fn peak(p: Option<crate::signal::iso7401::Peak>) -> String {
    use crate::signal::iso7401::Peak;
    match p {
        Some(Peak::At {
            time_s,
            overshoot_percent,
        }) => format!("{time_s:.3} s, overshoot {overshoot_percent:.1}%"),
        Some(Peak::NoOvershoot) => "no overshoot".into(),
        None => "-".into(),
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
