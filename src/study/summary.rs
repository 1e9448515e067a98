//! One row per case: the handling numbers a test campaign is compared on, side by side
//! (the report's sortable table and, in a campaign, all that is kept of a case once its own
//! page is written).
//!
//! Every value is taken from the case's typed results; the intervals are the same 95%
//! intervals the case's items report.

use super::all::CaseStudy;
use super::verdict::Steer;
use crate::ident::Interval;
use serde::Serialize;

/// The side-by-side numbers of one case.
#[derive(Clone, Debug, Serialize, PartialEq)]
pub struct CaseRow {
    /// Case name.
    pub case: String,
    /// Front / rear axle mass [kg].
    pub axle_masses: [f64; 2],
    /// CG to front axle a [m].
    pub a: f64,
    /// Front axle cornering stiffness C1 [N/rad] (2c, linear range).
    pub c1: Interval,
    /// Rear axle cornering stiffness C2 [N/rad].
    pub c2: Interval,
    /// Understeer gradient [deg/g].
    pub understeer_gradient_deg_per_g: Interval,
    /// 2d's verdict from η and its tolerance.
    pub verdict: Steer,
    /// Characteristic (understeer) or critical (oversteer) speed with its interval, or the
    /// bounds that are known (typed, 2d).
    pub special_speed: super::verdict::SpecialSpeed,
    /// Yaw inertia of the relaxation model [kg m²] (2h).
    pub izz: Interval,
    /// Tyre lateral stiffness k [N/m] (2h).
    pub k: Interval,
    /// The yaw/side-slip mode of the relaxation model at [`ROW_SPEED_KMH`] with its
    /// intervals (2i); None when the model has no oscillatory mode there.
    pub yaw_mode: Option<YawMode>,
    /// J-turn: a_y fit % of the relaxation model (2j).
    pub jturn_ay_fit_percent: f64,
    /// Lane change: a_y fit % of the linear relaxation model and of the nonlinear model at
    /// the measured speed (2k and beyond).
    pub lane_ay_fit_percent: [f64; 2],
    /// Peak |a_y| of the lane change [m/s²].
    pub lane_peak_ay: f64,
}

/// The speed of the side-by-side yaw mode [km/h].
pub const ROW_SPEED_KMH: f64 = 100.0;

/// A mode's natural frequency and damping ratio with their 95% intervals (sampled, 2i).
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct YawMode {
    /// Natural frequency [Hz].
    pub natural_frequency_hz: Interval,
    /// Damping ratio [-].
    pub damping_ratio: Interval,
}

impl YawMode {
    /// The slowest mode of the relaxation model of `m` at [`ROW_SPEED_KMH`], if oscillatory.
    pub fn of(m: &super::dynamics::CaseModels) -> Option<Self> {
        let u = crate::units::kmh_to_ms(ROW_SPEED_KMH);
        let modes = m.relaxed.state_space_relaxed(u, m.k).modes();
        let j = (0..modes.len()).min_by(|a, b| {
            modes[*a]
                .natural_frequency_hz
                .total_cmp(&modes[*b].natural_frequency_hz)
        })?;
        let y = &modes[j];
        let b = super::eigen::mode_intervals(m, true, ROW_SPEED_KMH)
            .get(j)
            .copied()?;
        y.oscillatory.then_some(YawMode {
            natural_frequency_hz: Interval {
                value: y.natural_frequency_hz,
                ci95: b.natural_frequency_hz,
            },
            damping_ratio: Interval {
                value: y.damping_ratio,
                ci95: b.damping_ratio,
            },
        })
    }
}

impl CaseRow {
    /// The row of a finished case.
    pub fn of(c: &CaseStudy) -> Self {
        let ch = c.cornering.chosen();
        CaseRow {
            case: c.cornering.case.clone(),
            axle_masses: [
                c.cornering.vehicle.front_axle_mass,
                c.cornering.vehicle.rear_axle_mass,
            ],
            a: c.cornering.result.a,
            c1: ch.c1,
            c2: ch.c2,
            understeer_gradient_deg_per_g: ch.understeer_gradient_deg_per_g,
            verdict: c.cornering.verdict,
            special_speed: c.cornering.special_speed,
            izz: c.frf.izz_relaxed(),
            k: c.frf.k(),
            yaw_mode: YawMode::of(&c.models),
            jturn_ay_fit_percent: c.jturn.relaxed.ay.fit_percent,
            lane_ay_fit_percent: [c.lane_nonlinear.ay_fit[0], c.lane_nonlinear.ay_fit[2]],
            lane_peak_ay: c.lane_change.peak_ay,
        }
    }
}
