//! The study's conclusions as typed verdicts, each decided once here by an `of(...)` from the
//! numbers of a result, with its threshold next to it. Results carry them as fields (they
//! serialise to summary.json in a stable snake_case form); the CLI and the report only word
//! them, with an exhaustive `match` per verdict (see [`super::wording`] and `report/`).
//!
//! | verdict | item | decided from |
//! |---|---|---|
//! | [`Steer`] | 2d | η [deg/g] against ±[`NEUTRAL_TOLERANCE_DEG_PER_G`] |
//! | [`SpecialSpeed`] | 2d-2e | η's 95% interval [rad/(m/s²)] against 0, wheelbase [m] |
//! | [`CrestFactor`] | 1g | peak/RMS range of the signals against a Gaussian response's |
//! | [`Notch`] | 1h | spectrum level at a cancellation frequency against [`NOTCH_DEPTH_MAX`] |
//! | [`DamperLimit`] | 1+ | optimum against baseline dampers, tyre-load RMS against [`DAMPER_LIMIT_ACTIVE`] × limit |
//! | [`RelaxEffect`], [`RelaxVerdict`] | 2j-2k | fit % and response-time error, rigid → relaxation model |
//! | [`LaneVsJturn`] | 2k | the four fit pairs and the lane change's [`Reason`]s |
//! | [`BestWorst`] | 2m | the smallest and largest of a named score |
//! | [`LaneFit`], [`LaneGapSides`] | 2k+ | sign of the J-turn − lane-change a_y fit gap |
//! | [`TruthCover`] | 2+ | the truth against an identified value's 95% interval |
//! | [`CgShift`] | 2d | sign of the change of a between two loading cases |
//! | [`Waviness`] | 1f | road slope and its 95% interval against −2 ± [`WAVINESS_TOLERANCE`] |

use serde::Serialize;

/// |η| up to this is called neutral steer [deg/g].
pub const NEUTRAL_TOLERANCE_DEG_PER_G: f64 = 0.1;

/// Steering behaviour from the understeer gradient η at the front wheel [deg/g]: understeer
/// above +[`NEUTRAL_TOLERANCE_DEG_PER_G`], oversteer below its negative, neutral between
/// (bounds included).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Steer {
    /// η > +tolerance.
    Understeer,
    /// |η| ≤ tolerance.
    Neutral,
    /// η < −tolerance.
    Oversteer,
}

impl Steer {
    /// The verdict of an understeer gradient in deg/g.
    pub fn of(eta_deg_per_g: f64) -> Self {
        if eta_deg_per_g > NEUTRAL_TOLERANCE_DEG_PER_G {
            Steer::Understeer
        } else if eta_deg_per_g < -NEUTRAL_TOLERANCE_DEG_PER_G {
            Steer::Oversteer
        } else {
            Steer::Neutral
        }
    }
}

/// The characteristic or critical speed of a case, as far as η's 95% interval determines it.
///
/// The speed v = √(l/|η|) is monotone in η on each side of η = 0, so its interval is v at
/// the ends of η's interval ([`super::derived::end_points`]). When η's interval contains 0 the
/// car may be under- or oversteering: only lower bounds are known.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SpecialSpeed {
    /// η's interval lies above 0: the speed of the largest yaw-velocity gain √(l/η).
    Characteristic {
        /// At the estimate [km/h].
        kmh: f64,
        /// 95% interval [km/h].
        ci95_kmh: [f64; 2],
    },
    /// η's interval lies below 0: the speed where the car becomes unstable √(−l/η).
    Critical {
        /// At the estimate [km/h].
        kmh: f64,
        /// 95% interval [km/h].
        ci95_kmh: [f64; 2],
    },
    /// η's interval contains 0: not determined by the data. The characteristic speed, if the
    /// car understeers, lies above the first bound; the critical speed, if it oversteers,
    /// above the second. A bound is None where η's interval does not reach that side (an
    /// interval [0, 0], or a non-finite η, gives neither).
    Undetermined {
        /// √(l/η_high) [km/h], when η_high > 0.
        characteristic_above_kmh: Option<f64>,
        /// √(−l/η_low) [km/h], when η_low < 0.
        critical_above_kmh: Option<f64>,
    },
}

impl SpecialSpeed {
    /// From η [rad/(m/s²)] with its 95% interval and the wheelbase l [m].
    pub fn of(eta: &crate::stats::Interval, wheelbase: f64) -> Self {
        let speed = |e: f64| crate::units::ms_to_kmh((wheelbase / e.abs()).sqrt());
        let [lo, hi] = eta.ci95;
        let finite = eta.value.is_finite() && lo.is_finite() && hi.is_finite();
        let map = || super::derived::end_points(eta, speed, Some(0.0));
        match map() {
            Some(d) if finite && lo > 0.0 => SpecialSpeed::Characteristic {
                kmh: d.value,
                ci95_kmh: d.ci95,
            },
            Some(d) if finite && hi < 0.0 => SpecialSpeed::Critical {
                kmh: d.value,
                ci95_kmh: d.ci95,
            },
            _ => SpecialSpeed::Undetermined {
                characteristic_above_kmh: (finite && hi > 0.0).then(|| speed(hi)),
                critical_above_kmh: (finite && lo < 0.0).then(|| speed(lo)),
            },
        }
    }

    /// The speed a table sorts by [km/h]: the estimate, else the lowest known bound.
    pub fn sort_key_kmh(self) -> Option<f64> {
        match self {
            SpecialSpeed::Undetermined {
                characteristic_above_kmh: a,
                critical_above_kmh: b,
            } => match (a, b) {
                (Some(x), Some(y)) => Some(x.min(y)),
                (x, y) => x.or(y),
            },
            s => s.kmh(),
        }
    }

    /// The speed at the estimate [km/h], when the data determine it.
    pub fn kmh(self) -> Option<f64> {
        match self {
            SpecialSpeed::Characteristic { kmh, .. } | SpecialSpeed::Critical { kmh, .. } => {
                Some(kmh)
            }
            SpecialSpeed::Undetermined { .. } => None,
        }
    }
}

/// The peak/RMS ratios of the ride signals against the range of a Gaussian random response.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CrestFactor {
    /// Every ratio lies inside the Gaussian range (bounds included).
    Gaussian,
    /// Some ratio lies above it: isolated events of the road.
    IsolatedPeaks,
    /// None above, some below it: the record holds no isolated peaks.
    NoPeaks,
}

impl CrestFactor {
    /// From the smallest and largest peak/RMS ratio and the Gaussian range (low, high).
    pub fn of(range: [f64; 2], gaussian: (f64, f64)) -> Self {
        let ([c0, c1], (g0, g1)) = (range, gaussian);
        if c0 >= g0 && c1 <= g1 {
            CrestFactor::Gaussian
        } else if c1 > g1 {
            CrestFactor::IsolatedPeaks
        } else {
            CrestFactor::NoPeaks
        }
    }
}

/// Spectrum level at a cancellation frequency, relative to its level 15% to either side,
/// below which the cancellation is called a notch.
pub const NOTCH_DEPTH_MAX: f64 = 0.5;

/// What a spectrum shows at the first frequency where the wheelbase filter cancels its input.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Notch {
    /// The spectrum does not reach the frequency (the depth is NaN).
    NotReached,
    /// A clear notch: depth < [`NOTCH_DEPTH_MAX`].
    Clear {
        /// Level relative to 15% to either side [-].
        depth: f64,
    },
    /// No clear notch (depth ≥ [`NOTCH_DEPTH_MAX`]): the other input reaches it.
    Coupled {
        /// Level relative to 15% to either side [-].
        depth: f64,
    },
}

impl Notch {
    /// From the relative depth (NaN: not reached).
    pub fn of(depth: f64) -> Self {
        if depth.is_nan() {
            Notch::NotReached
        } else if depth < NOTCH_DEPTH_MAX {
            Notch::Clear { depth }
        } else {
            Notch::Coupled { depth }
        }
    }
}

/// Share of the tyre-load limit from which the damper optimum counts as stopped by it: the
/// quadratic penalty lets the optimum sit just below or above the limit when it binds.
pub const DAMPER_LIMIT_ACTIVE: f64 = 0.98;

/// Front or rear axle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axle {
    /// Front.
    Front,
    /// Rear.
    Rear,
}

/// Front/rear dampers and the tyre-load RMS (share of static load) of one damper setting.
#[derive(Clone, Copy, Debug)]
pub struct DamperSetting {
    /// Front, rear damping [N s/m].
    pub damper: [f64; 2],
    /// Front, rear dynamic tyre-load RMS / static load [-].
    pub tyre_load: [f64; 2],
}

/// What stops the comfort-optimal dampers.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DamperLimit {
    /// Both axles softer, and the axle's tyre-load RMS at ≥ [`DAMPER_LIMIT_ACTIVE`] × limit.
    TyreLoad {
        /// The axle with the larger tyre-load RMS (front when equal).
        axle: Axle,
    },
    /// Both axles softer, inside the limit: comfort itself has its minimum there.
    Comfort {
        /// The larger tyre-load RMS / static load [-].
        worst: f64,
    },
    /// Both axles firmer.
    Firmer,
    /// One axle softer, the other firmer (or unchanged).
    Mixed,
}

impl DamperLimit {
    /// From the optimum, the baseline and the tyre-load limit (share of static load).
    pub fn of(best: DamperSetting, baseline: DamperSetting, limit: f64) -> Self {
        let [f, r] = best.damper;
        let [f0, r0] = baseline.damper;
        let [lf, lr] = best.tyre_load;
        if f < f0 && r < r0 {
            let worst = lf.max(lr);
            if worst >= DAMPER_LIMIT_ACTIVE * limit {
                let axle = if lf >= lr { Axle::Front } else { Axle::Rear };
                DamperLimit::TyreLoad { axle }
            } else {
                DamperLimit::Comfort { worst }
            }
        } else if f > f0 && r > r0 {
            DamperLimit::Firmer
        } else {
            DamperLimit::Mixed
        }
    }
}

/// Rounds to `decimals` decimals, so that a comparison agrees with the numbers printed.
fn round(x: f64, decimals: i32) -> f64 {
    let k = 10f64.powi(decimals);
    (x * k).round() / k
}

/// Decimals of a fit % as printed: its changes are compared at 0.1 point.
pub const FIT_DECIMALS: i32 = 1;
/// Decimals of a response time [s] as printed: compared at 1 ms.
pub const RESPONSE_TIME_DECIMALS: i32 = 3;

/// How a number changes from the rigid to the relaxation model, at the precision it is
/// printed with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RelaxEffect {
    /// It grows.
    Raises,
    /// It falls.
    Lowers,
    /// The same once rounded.
    Same,
}

impl RelaxEffect {
    /// From `from` to `to`, compared after rounding both to `decimals`.
    pub fn of(from: f64, to: f64, decimals: i32) -> Self {
        let d = round(to, decimals) - round(from, decimals);
        if d > 0.0 {
            RelaxEffect::Raises
        } else if d < 0.0 {
            RelaxEffect::Lowers
        } else {
            RelaxEffect::Same
        }
    }
}

/// Whether the relaxation model predicts a manoeuvre better, from the effects on the a_y and
/// r fits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RelaxVerdict {
    /// Both fits rise.
    Improves,
    /// Neither rises, one falls.
    DoesNotImprove,
    /// Both the same at 0.1 point.
    Unchanged,
    /// One rises, the other does not.
    Mixed,
}

impl RelaxVerdict {
    /// From the effects on the a_y and r fits.
    pub fn of(ay: RelaxEffect, r: RelaxEffect) -> Self {
        use RelaxEffect::*;
        match (ay, r) {
            (Raises, Raises) => RelaxVerdict::Improves,
            (Same, Same) => RelaxVerdict::Unchanged,
            (Raises, _) | (_, Raises) => RelaxVerdict::Mixed,
            _ => RelaxVerdict::DoesNotImprove,
        }
    }
}

/// One number that makes the lane change harder to predict than the J-turn (or could have).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Reason {
    /// The lane change's peak |a_y| lies beyond the linear range C1 and C2 were fitted in.
    BeyondLinearRange {
        /// Peak |a_y| of the lane change [m/s²].
        peak_ay: f64,
        /// Upper end of the linear range [m/s²].
        linear_range: f64,
        /// Peak |a_y| of the J-turn [m/s²].
        jturn_peak_ay: f64,
    },
    /// It stays inside: non-linearity explains little.
    InsideLinearRange {
        /// Peak |a_y| of the lane change [m/s²].
        peak_ay: f64,
        /// Upper end of the linear range [m/s²].
        linear_range: f64,
    },
    /// Its speed varies while the model runs at one speed.
    SpeedVaries {
        /// Speed variation of the lane change [%].
        lane_percent: f64,
        /// Speed variation of the J-turn [%].
        jturn_percent: f64,
    },
    /// The frequency below which 90% of its steering power lies.
    SteerBandwidth {
        /// Lane change [Hz].
        lane_hz: f64,
        /// J-turn [Hz].
        jturn_hz: f64,
        /// The lane change's is the higher: it reaches the model's phase errors.
        higher: bool,
    },
}

/// The lane change against the J-turn: in how many of the 4 model/output pairs it is
/// predicted less accurately, and the numbers that explain it.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LaneVsJturn {
    /// Pairs (rigid, relaxation) × (a_y, r) with a lower fit on the lane change, 0-4.
    pub worse: usize,
    /// The reasons, in the order they are worded.
    pub reasons: Vec<Reason>,
}

/// The numbers of the two manoeuvres that [`LaneVsJturn::of`] decides from: index 0 the
/// J-turn, 1 the lane change.
#[derive(Clone, Copy, Debug)]
pub struct LaneVsJturnInputs {
    /// Fit % [a_y, r] of the rigid and the relaxation model on the J-turn.
    pub jturn_fits: [[f64; 2]; 2],
    /// The same on the lane change.
    pub lane_fits: [[f64; 2]; 2],
    /// Peak |a_y| [m/s²].
    pub peak_ay: [f64; 2],
    /// Upper end of the linear range [m/s²].
    pub linear_range: f64,
    /// Speed variation [%].
    pub speed_variation_percent: [f64; 2],
    /// 90% steering-power frequency [Hz].
    pub steer_f90_hz: [f64; 2],
}

impl LaneVsJturn {
    /// The count of worse pairs and the reasons, in their fixed order.
    pub fn of(x: &LaneVsJturnInputs) -> Self {
        let worse = (0..2)
            .flat_map(|m| (0..2).map(move |o| (m, o)))
            .filter(|&(m, o)| x.lane_fits[m][o] < x.jturn_fits[m][o])
            .count();
        let range = if x.peak_ay[1] > x.linear_range {
            Reason::BeyondLinearRange {
                peak_ay: x.peak_ay[1],
                linear_range: x.linear_range,
                jturn_peak_ay: x.peak_ay[0],
            }
        } else {
            Reason::InsideLinearRange {
                peak_ay: x.peak_ay[1],
                linear_range: x.linear_range,
            }
        };
        let reasons = vec![
            range,
            Reason::SpeedVaries {
                lane_percent: x.speed_variation_percent[1],
                jturn_percent: x.speed_variation_percent[0],
            },
            Reason::SteerBandwidth {
                lane_hz: x.steer_f90_hz[1],
                jturn_hz: x.steer_f90_hz[0],
                higher: x.steer_f90_hz[1] > x.steer_f90_hz[0],
            },
        ];
        LaneVsJturn { worse, reasons }
    }
}

/// The best and the worst of named candidates by a score.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BestWorst {
    /// Name of the best.
    pub best: String,
    /// Its score.
    pub best_score: f64,
    /// Name of the worst.
    pub worst: String,
    /// Its score.
    pub worst_score: f64,
}

/// Whether a larger or a smaller score is better.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Better {
    /// Larger is better (a fit %).
    Larger,
    /// Smaller is better (an interval's half-width).
    Smaller,
}

impl BestWorst {
    /// The best and worst of the candidates with a finite score; None when there is none. On
    /// ties the smallest score goes to its first candidate and the largest to its last (the
    /// order of `Iterator::min_by` and `max_by`).
    pub fn of<'a>(
        candidates: impl IntoIterator<Item = (&'a str, f64)>,
        better: Better,
    ) -> Option<Self> {
        let v: Vec<(&str, f64)> = candidates
            .into_iter()
            .filter(|(_, s)| s.is_finite())
            .collect();
        let lo = v.iter().min_by(|a, b| a.1.total_cmp(&b.1))?;
        let hi = v.iter().max_by(|a, b| a.1.total_cmp(&b.1))?;
        let (b, w) = match better {
            Better::Smaller => (lo, hi),
            Better::Larger => (hi, lo),
        };
        Some(BestWorst {
            best: b.0.to_string(),
            best_score: b.1,
            worst: w.0.to_string(),
            worst_score: w.1,
        })
    }
}

/// Where the lane change's a_y fit lies against the J-turn's, from their gap
/// J-turn fit − lane-change fit [fit % points]: a gap ≥ 0 (zero included) puts the lane
/// change lower, a negative gap higher.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum LaneFit {
    /// gap ≥ 0: the lane change fits no better than the J-turn.
    Lower,
    /// gap < 0: the lane change fits better than the J-turn.
    Higher,
}

impl LaneFit {
    /// The side of a J-turn − lane-change fit gap [fit % points].
    pub fn of(jturn_minus_lane: f64) -> Self {
        if jturn_minus_lane >= 0.0 {
            LaneFit::Lower
        } else {
            LaneFit::Higher
        }
    }
}

/// The sides of the lane change's a_y fit, for the linear model and for the nonlinear model
/// at the measured speed (item 2k, beyond the exercise).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct LaneGapSides {
    /// Linear model.
    pub linear: LaneFit,
    /// Nonlinear model at the measured speed.
    pub remaining: LaneFit,
}

impl LaneGapSides {
    /// From the linear and the remaining gap [fit % points].
    pub fn of(linear_gap: f64, remaining_gap: f64) -> Self {
        LaneGapSides {
            linear: LaneFit::of(linear_gap),
            remaining: LaneFit::of(remaining_gap),
        }
    }
}

/// Whether a synthetic case's truth lies in an identified value's 95% interval (bounds
/// included).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TruthCover {
    /// lower ≤ truth ≤ upper.
    Inside,
    /// Outside the interval (or not comparable: NaN).
    Outside,
}

impl TruthCover {
    /// From the interval [lower, upper] and the truth, in the same unit.
    pub fn of(ci95: [f64; 2], truth: f64) -> Self {
        if ci95[0] <= truth && truth <= ci95[1] {
            TruthCover::Inside
        } else {
            TruthCover::Outside
        }
    }
}

/// The direction and distance the CG moves from one loading case to another, from the
/// change Δa of a (the distance front axle → CG) [m]: Δa ≥ 0 (zero included) is rearwards.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "direction", rename_all = "snake_case")]
pub enum CgShift {
    /// Δa ≥ 0, by `m` = Δa [m].
    Rearwards {
        /// [m], ≥ 0.
        m: f64,
    },
    /// Δa < 0, by `m` = −Δa [m].
    Forwards {
        /// [m], > 0.
        m: f64,
    },
}

impl CgShift {
    /// From the change of a [m].
    pub fn of(delta_a_m: f64) -> Self {
        match delta_a_m >= 0.0 {
            true => CgShift::Rearwards { m: delta_a_m },
            false => CgShift::Forwards { m: -delta_a_m },
        }
    }
    /// The distance moved [m], ≥ 0.
    pub fn distance_m(self) -> f64 {
        match self {
            CgShift::Rearwards { m } | CgShift::Forwards { m } => m,
        }
    }
}

/// Smallest half-width around −2 within which a road spectrum's log-log slope is said to
/// show the ISO 8608 waviness w = 2 [-]: slopes are estimated to about ±0.05 from 500 m of
/// profile, and ISO 8608 itself treats w = 2 as a fit to roads whose w spreads by more.
pub const WAVINESS_TOLERANCE: f64 = crate::signal::road::SLOPE_TOLERANCE;

/// Does a road spectrum show ISO 8608's −2 slope? The slope s ± h (95%) shows it when
/// |s + 2| ≤ max(h, [`WAVINESS_TOLERANCE`]): within its interval, or, when the interval is
/// narrower than the tolerance, within the tolerance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Waviness {
    /// −2 lies within the slope's 95% interval.
    WithinInterval,
    /// −2 lies outside the 95% interval but within ±tolerance of the slope.
    WithinTolerance,
    /// −2 lies outside both: the slope departs from −2.
    Departs,
}

impl Waviness {
    /// The verdict of a slope with the half-width of its 95% interval.
    pub fn of(slope: f64, ci95: f64) -> Self {
        let d = (slope + 2.0).abs();
        if d <= ci95 {
            Waviness::WithinInterval
        } else if d <= WAVINESS_TOLERANCE {
            Waviness::WithinTolerance
        } else {
            Waviness::Departs
        }
    }
    /// True unless the slope departs from −2.
    pub fn shows(self) -> bool {
        self != Waviness::Departs
    }
}
