//! The relaxation verdict of item 2h and the FRF model the data support, decided once from
//! the four FRF fits ([`crate::ident::frf`], [`crate::ident::frf_roll`]).
//!
//! Evidence, all from the fits:
//! - *relaxation significant*: the F-test of relaxation against the 2-state model, p < 0.05;
//! - *relaxation credible*: converged, k inside its bounds, σ_i in the tyre range, and the
//!   relaxation model explains the lag ([`crate::ident::frf::FrfResult::relaxation_explains`]);
//! - *roll explains the lag*: the roll model converged with K_φ inside its bounds and a
//!   finite interval narrower than K_φ, beats the 2-state model (F-test p < 0.05), has a
//!   smaller AIC than the relaxation model, and adding relaxation to it is not significant
//!   (F-test p ≥ 0.05) or drives k to its upper bound ("no lag left").
//!
//! The verdict, in this precedence: a significant lag that roll explains is
//! `NotRelaxation(Roll)`; else relaxation that is significant and credible is `Supported`;
//! else a significant improvement that is not credible is `NotRelaxation` with its cause;
//! else `NoImprovement`. The chosen model follows: `Supported` → relaxation, or roll +
//! relaxation when roll adds significantly to it with a smaller AIC; `NotRelaxation(Roll)` →
//! roll; otherwise roll when it beats the 2-state model significantly with a smaller AIC and
//! a measurable K_φ, else the 2-state model.
//!
//! Before all of these, a constant delay of δ_s against a_y, r ([`crate::ident::frf_delay`],
//! [`decide_delay`]): the delay model with the smaller AIC (rigid + delay or relaxation +
//! delay) is a [`Delay::Found`] when it beats every model without a delay by AIC (rigid,
//! relaxation, and the roll models whose K_φ is measurable), its F-test against the model it
//! extends is significant (p < [`ALPHA`]), its 95% interval of d excludes zero, and |d| is
//! at least [`crate::ident::frf_delay::DELAY_MIN_S`]. Then the
//! lag is `NotRelaxation(Delay)`: k is not the tyres' until the delay is given in the
//! `[sensors.delay_s]` table of vehicle.toml and removed, and the chosen model is the 2-state
//! one (none of the four has the delay).

use crate::ident::frf_roll::FrfModel;
use serde::Serialize;

/// Significance level of the F-tests.
pub const ALPHA: f64 = 0.05;

/// Whether the data support tyre relaxation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Relaxation {
    /// Tyre relaxation: significant, plausible lengths, explains the lag.
    Supported,
    /// The fit improves significantly, but the lag is not tyre relaxation.
    NotRelaxation(Cause),
    /// Relaxation does not improve the fit significantly.
    NoImprovement,
}

/// Why a significant lag is not tyre relaxation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Cause {
    /// The roll model explains it (see the module docs).
    Roll,
    /// The relaxation fit did not converge.
    NotConverged,
    /// The relaxation model leaves too much structured misfit: the lag has another shape.
    LagShape,
    /// σ1, σ2 outside a passenger-car tyre's range, or k at a bound.
    ImplausibleLengths,
    /// A constant delay of δ_s against a_y, r explains it ([`Delay::Found`]).
    Delay,
}

/// Whether the FRFs carry a constant delay of δ_s against a_y, r (module docs).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Delay {
    /// A delay d [s] (> 0: δ_s late against a_y, r) with its 95% interval.
    Found {
        /// d [s].
        delay_s: f64,
        /// Its 95% interval [s].
        ci95_s: [f64; 2],
        /// Found with the relaxation model (relaxation + delay had the smaller AIC).
        with_relaxation: bool,
    },
    /// No delay the data support.
    NotFound,
}

/// The evidence of the delay verdict.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DelayEvidence {
    /// AIC of rigid + delay and relaxation + delay.
    pub aic_delay: [f64; 2],
    /// Smallest AIC of the models without a delay (roll models only when K_φ is measurable).
    pub aic_no_delay: f64,
    /// F-test p of rigid → rigid + delay and relaxation → relaxation + delay.
    pub p_delay: [f64; 2],
    /// d of both delay models [s], with their 95% intervals.
    pub delay_s: [[f64; 3]; 2],
}

/// The delay verdict (module docs).
pub fn decide_delay(e: &DelayEvidence) -> Delay {
    let w = usize::from(e.aic_delay[1] < e.aic_delay[0]);
    let [d, lo, hi] = e.delay_s[w];
    if e.aic_delay[w] < e.aic_no_delay
        && e.p_delay[w] < ALPHA
        && (lo > 0.0 || hi < 0.0)
        && d.abs() >= crate::ident::frf_delay::DELAY_MIN_S
    {
        Delay::Found {
            delay_s: d,
            ci95_s: [lo, hi],
            with_relaxation: w == 1,
        }
    } else {
        Delay::NotFound
    }
}

/// The relaxation verdict with the delay verdict first (module docs).
pub fn decide_after(e: &Evidence, delay: Delay) -> Relaxation {
    if matches!(delay, Delay::Found { .. }) {
        Relaxation::NotRelaxation(Cause::Delay)
    } else {
        decide(e)
    }
}

/// The evidence the verdict is decided from.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Evidence {
    /// F-test p of relaxation against the 2-state model.
    pub p_relaxation: f64,
    /// The relaxation fit converged.
    pub relaxation_converged: bool,
    /// k inside its bounds and σ_i in the tyre range.
    pub relaxation_plausible: bool,
    /// The relaxation model explains the lag (within the noise or leaving little).
    pub relaxation_explains: bool,
    /// F-test p of roll against the 2-state model.
    pub p_roll: f64,
    /// F-test p of roll + relaxation against roll.
    pub p_roll_to_roll_relaxation: f64,
    /// F-test p of roll + relaxation against relaxation.
    pub p_relaxation_to_roll_relaxation: f64,
    /// K_φ of the roll fit measurable (converged, inside its bounds, interval narrower
    /// than K_φ).
    pub roll_measurable: bool,
    /// K_φ of the roll + relaxation fit measurable.
    pub roll_relaxation_measurable: bool,
    /// k of the roll + relaxation fit at its upper bound.
    pub roll_relaxation_k_at_bound: bool,
    /// AIC of the four models, in [`FrfModel::ALL`] order.
    pub aic: [f64; 4],
}

impl Evidence {
    fn aic_of(&self, m: FrfModel) -> f64 {
        self.aic[FrfModel::ALL.iter().position(|x| *x == m).unwrap_or(0)]
    }

    /// Roll explains the lag (module docs).
    pub fn roll_explains(&self) -> bool {
        self.roll_measurable
            && self.p_roll < ALPHA
            && self.aic_of(FrfModel::Roll) < self.aic_of(FrfModel::Relaxation)
            && (self.p_roll_to_roll_relaxation >= ALPHA || self.roll_relaxation_k_at_bound)
    }
}

/// The verdict (module docs).
pub fn decide(e: &Evidence) -> Relaxation {
    let significant = e.p_relaxation < ALPHA;
    if significant && e.roll_explains() {
        Relaxation::NotRelaxation(Cause::Roll)
    } else if significant
        && e.relaxation_converged
        && e.relaxation_plausible
        && e.relaxation_explains
    {
        Relaxation::Supported
    } else if significant {
        Relaxation::NotRelaxation(if !e.relaxation_converged {
            Cause::NotConverged
        } else if !e.relaxation_explains {
            Cause::LagShape
        } else {
            Cause::ImplausibleLengths
        })
    } else {
        Relaxation::NoImprovement
    }
}

/// The model the data support, given the verdict (module docs).
pub fn chosen(e: &Evidence, v: Relaxation) -> FrfModel {
    match v {
        Relaxation::Supported => {
            if e.roll_relaxation_measurable
                && !e.roll_relaxation_k_at_bound
                && e.p_relaxation_to_roll_relaxation < ALPHA
                && e.aic_of(FrfModel::RollRelaxation) < e.aic_of(FrfModel::Relaxation)
            {
                FrfModel::RollRelaxation
            } else {
                FrfModel::Relaxation
            }
        }
        Relaxation::NotRelaxation(Cause::Roll) => FrfModel::Roll,
        // None of the four models has the delay: the 2-state model, which the delay model
        // extends (its Izz is biased by the delay until it is removed).
        Relaxation::NotRelaxation(Cause::Delay) => FrfModel::Rigid,
        Relaxation::NotRelaxation(_) | Relaxation::NoImprovement => {
            if e.roll_measurable
                && e.p_roll < ALPHA
                && e.aic_of(FrfModel::Roll) < e.aic_of(FrfModel::Rigid)
            {
                FrfModel::Roll
            } else {
                FrfModel::Rigid
            }
        }
    }
}
