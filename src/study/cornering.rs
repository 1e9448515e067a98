//! Items 2a-2e: CG from the axle loads, the corner radius, the cornering stiffnesses C1, C2
//! from the steady-state circular test, the understeer gradient with its verdict, and the
//! yaw-velocity gain; and the comparison of the cases in the order of vehicle.toml.
//!
//! The verdict uses η at the front wheel in deg/g: understeer above
//! +[`NEUTRAL_TOLERANCE_DEG_PER_G`], oversteer below its negative, neutral between. The
//! characteristic speed √(l/η) of an understeering car and the critical speed √(−l/η) of an
//! oversteering one use the case's own wheelbase.

use super::verdict::CgShift;
use super::{percent_change, Folder, InputFile, Test, Warning};
use crate::error::Result;
use crate::ident::cornering::{self, CorneringResult, Formulation, Options, RadiusMode};
use crate::io::config::VehicleFile;
use crate::io::fitfile::{CorneringSection, FormulationSection, Section, VehicleSection};
use crate::io::handling::HandlingData;
use crate::model::single_track::{Params, VehicleCase};
use serde::Serialize;

pub use super::verdict::{SpecialSpeed, Steer, NEUTRAL_TOLERANCE_DEG_PER_G};

/// How the runs beyond the fitted a_y range depart from the linear model.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Departure {
    /// Largest |steering-wheel residual| of the runs inside the range [deg].
    pub inside_max_deg: f64,
    /// The run beyond the range with the largest |residual|: its |a_y| [m/s²].
    pub ay: f64,
    /// Its steering-wheel residual, measured − model [deg] (> 0: more steering than the
    /// linear model, the understeer grows).
    pub residual_deg: f64,
    /// The highest |a_y| of all runs [m/s²].
    pub ay_max_measured: f64,
}

/// Items 2a-2e of one case.
#[derive(Clone, Debug, Serialize)]
pub struct CorneringStudy {
    /// Case name.
    pub case: String,
    /// The vehicle case (axle masses, wheelbase, steering ratio).
    pub vehicle: VehicleCase,
    /// The measurement file.
    pub input: InputFile,
    /// The identification (both formulations).
    pub result: CorneringResult,
    /// Verdict of the chosen formulation.
    pub verdict: Steer,
    /// The verdicts at the two ends of η's default 95% interval ([Oversteer, Understeer]:
    /// the interval spans both).
    pub verdict_range: [Steer; 2],
    /// Neutral band [deg/g].
    pub neutral_tolerance_deg_per_g: f64,
    /// Characteristic or critical speed.
    pub special_speed: SpecialSpeed,
    /// Yaw-velocity gain r/δ_s at 50 and 100 km/h [1/s].
    pub yaw_gain_50_100: [f64; 2],
    /// Their 95% intervals [1/s], by end points of η's interval (the gain u/(i_s (l + η u²))
    /// is monotone in η); None where η's interval reaches the speed's instability
    /// η = −l/u², so that the gain is unbounded.
    pub yaw_gain_ci95_50_100: [Option<[f64; 2]>; 2],
    /// The runs beyond the fitted range, if any.
    pub departure: Option<Departure>,
    /// Warnings.
    pub warnings: Vec<Warning>,
    /// The measurement.
    #[serde(skip)]
    pub data: HandlingData,
    /// vehicle.toml's two-track geometry of the case, for the small-signal stiffness.
    #[serde(skip)]
    pub two_track: Option<crate::ident::small_signal::TwoTrack>,
    /// The series of figures 2b, 2c and 2e (not in the JSON: drawn from the numbers above).
    #[serde(skip)]
    pub series: super::cornering_series::CorneringSeries,
}

impl CorneringStudy {
    /// The chosen formulation.
    pub fn chosen(&self) -> &Formulation {
        self.result.chosen()
    }

    /// Single-track parameters with the fitted C1, C2 and a given Izz.
    pub fn params(&self, izz: f64) -> Params {
        self.result.params(self.vehicle.steering_ratio, izz)
    }

    /// The `[vehicle]` and `[cornering]` sections of the fit file.
    pub fn sections(&self) -> Vec<Section> {
        let r = &self.result;
        let f = r.chosen();
        let form = |f: &Formulation| FormulationSection {
            c1: f.c1,
            c2: f.c2,
            correlation_c1_c2: f.correlation_c1_c2,
            understeer_gradient: f.understeer_gradient,
            understeer_gradient_deg_per_g: f.understeer_gradient_deg_per_g,
            steer_offset_rad: f.steer_offset,
            beta_offset_rad: f.beta_offset,
            r2_steer: f.r2_steer,
            r2_beta: f.r2_beta,
            n: f.fit.n,
            dof: f.fit.dof,
            s2: f.fit.s2,
            qp_argmin_difference: f.qp_argmin_difference,
        };
        vec![
            Section::Vehicle(VehicleSection {
                mass: r.mass,
                a: r.a,
                b: r.b,
                wheelbase: self.vehicle.wheelbase,
                steering_ratio: self.vehicle.steering_ratio,
                front_axle_mass: self.vehicle.front_axle_mass,
                rear_axle_mass: self.vehicle.rear_axle_mass,
            }),
            Section::Cornering(Box::new(CorneringSection {
                formulation: f.name.clone(),
                c1: f.c1,
                c2: f.c2,
                understeer_gradient_deg_per_g: f.understeer_gradient_deg_per_g,
                covariance_c1_c2: f.covariance_c1_c2,
                interval_kind: interval_kind(&f.uncertainty),
                verdict: self.verdict.word().into(),
                neutral_tolerance_deg_per_g: NEUTRAL_TOLERANCE_DEG_PER_G,
                characteristic_speed_kmh: self.special_speed.kmh(),
                radius_m: r.radius.average,
                radius_mode: match r.options.radius {
                    RadiusMode::Average => "average".into(),
                    RadiusMode::PerRun => "per-run".into(),
                },
                ay_range: [r.options.ay_min, r.options.ay_max],
                runs_used: r.runs_used.clone(),
                points: if r.options.samples {
                    "samples".into()
                } else {
                    "run means".into()
                },
                free: form(&r.free),
                fixed: form(&r.fixed),
                warnings: super::wording::lines(&self.warnings),
            })),
        ]
    }
}

/// Items 2a-2e from a steady-state measurement.
pub fn study(
    veh: &VehicleCase,
    data: HandlingData,
    input: InputFile,
    opts: Options,
) -> Result<CorneringStudy> {
    let result = cornering::fit(&data, veh, opts)?;
    let f = result.chosen();
    let p = result.params(veh.steering_ratio, 1.0);
    let departure = departure(&result, veh.steering_ratio);
    let series = super::cornering_series::of(&result, &data, veh.steering_ratio);
    Ok(CorneringStudy {
        case: veh.case.clone(),
        vehicle: veh.clone(),
        input,
        verdict: Steer::of(f.understeer_gradient_deg_per_g.value),
        verdict_range: f.understeer_gradient_deg_per_g.ci95.map(Steer::of),
        neutral_tolerance_deg_per_g: NEUTRAL_TOLERANCE_DEG_PER_G,
        special_speed: SpecialSpeed::of(&f.understeer_gradient, veh.wheelbase),
        yaw_gain_50_100: [
            p.yaw_gain(crate::units::kmh_to_ms(50.0)),
            p.yaw_gain(crate::units::kmh_to_ms(100.0)),
        ],
        yaw_gain_ci95_50_100: [50.0, 100.0].map(|kmh| {
            yaw_gain_interval(
                &f.understeer_gradient,
                veh.wheelbase,
                veh.steering_ratio,
                kmh,
            )
        }),
        departure,
        warnings: super::fit_warnings(&result.warnings),
        result,
        data,
        two_track: None,
        series,
    })
}

/// Reads the case's steady-state file and runs [`study`].
pub fn run(
    folder: &Folder,
    vf: &VehicleFile,
    veh: &VehicleCase,
    opts: Options,
) -> Result<CorneringStudy> {
    let path = folder.test_path(Test::SteadyState, &veh.case);
    let data = folder.load(vf, Test::SteadyState, &veh.case)?;
    let mut s = study(veh, data, InputFile::of(&path)?, opts)?;
    s.two_track = vf.two_track(&folder.vehicle_path(), &veh.case)?;
    Ok(s)
}

/// `vdyn fit cornering` for one case: [`run`], then writes `[vehicle]` and `[cornering]` of
/// the case's fit file (the other sections kept).
pub fn fit(
    folder: &Folder,
    vf: &VehicleFile,
    veh: &VehicleCase,
    opts: Options,
) -> Result<CorneringStudy> {
    let s = run(folder, vf, veh, opts)?;
    crate::io::fitfile::update(
        &folder.fit_path(&veh.case),
        &veh.case,
        &[s.input.pair()],
        s.sections(),
    )?;
    Ok(s)
}

/// The 95% interval of the yaw-velocity gain r/δ_s = u/(i_s (l + η u²)) [1/s] at `kmh`, from
/// η's interval [rad/(m/s²)] by end points; None when it reaches η = −l/u².
pub fn yaw_gain_interval(
    eta: &crate::stats::Interval,
    l: f64,
    is: f64,
    kmh: f64,
) -> Option<[f64; 2]> {
    let u = crate::units::kmh_to_ms(kmh);
    let gain = |e: f64| u / (is * (l + e * u * u));
    super::derived::end_points(eta, gain, Some(-l / (u * u))).map(|d| d.ci95)
}

fn departure(r: &CorneringResult, is: f64) -> Option<Departure> {
    let f = r.chosen();
    let eta = f.understeer_gradient.value;
    let l = r.a + r.b;
    let cd = f.steer_offset.map_or(0.0, |o| o.value / is);
    let resid = |m: &cornering::RunMean| {
        let kappa = m.direction() / r.radius.average;
        let model = is * (l * kappa + cd + eta * m.ay);
        // Signed so that > 0 means more steering towards the turn than the model.
        (m.delta_s - model).to_degrees() * m.direction()
    };
    let inside: Vec<f64> = r
        .runs
        .iter()
        .filter(|m| r.runs_used.contains(&m.run))
        .map(|m| resid(m).abs())
        .collect();
    let beyond = r
        .runs
        .iter()
        .filter(|m| m.ay.abs() > r.options.ay_max)
        .max_by(|a, b| resid(a).abs().total_cmp(&resid(b).abs()))?;
    Some(Departure {
        inside_max_deg: inside.iter().cloned().fold(0.0, f64::max),
        ay: beyond.ay.abs(),
        residual_deg: resid(beyond),
        ay_max_measured: r.runs.iter().map(|m| m.ay.abs()).fold(0.0, f64::max),
    })
}

/// How a case differs from the first case of vehicle.toml.
#[derive(Clone, Debug, Serialize)]
pub struct CaseChange {
    /// The reference case (the first of vehicle.toml).
    pub from: String,
    /// The case compared with it.
    pub to: String,
    /// Change of a, positive when the CG moves rearwards [m].
    pub cg_shift_rearwards_m: f64,
    /// The direction of that shift.
    pub cg_shift: CgShift,
    /// Change of the rear axle load [%].
    pub rear_axle_load_change_percent: f64,
    /// Change of the front axle load [%].
    pub front_axle_load_change_percent: f64,
    /// Change of C1 [%].
    pub c1_change_percent: f64,
    /// Change of C2 [%].
    pub c2_change_percent: f64,
    /// Change of η [deg/g].
    pub eta_change_deg_per_g: f64,
    /// Half-width of the 95% interval of the change of η [deg/g]: the cases are independent
    /// tests, so √(h₁² + h₂²) of their default intervals' half-widths.
    pub eta_change_half_width_deg_per_g: f64,
    /// The case whose |η| is smaller (closer to neutral), or None when the two |η| differ
    /// by less than [`Self::eta_change_half_width_deg_per_g`]: the data do not tell.
    pub closer_to_neutral: Option<String>,
}

/// The changes of every case against the first one.
pub fn changes(cases: &[CorneringStudy]) -> Vec<CaseChange> {
    let Some(first) = cases.first() else {
        return Vec::new();
    };
    let e = |c: &CorneringStudy| c.chosen().understeer_gradient_deg_per_g.value;
    let half = |c: &CorneringStudy| {
        let i = c.chosen().understeer_gradient_deg_per_g.ci95;
        0.5 * (i[1] - i[0])
    };
    cases[1..]
        .iter()
        .map(|c| {
            let h = half(c).hypot(half(first));
            let d = e(c).abs() - e(first).abs();
            CaseChange {
                from: first.case.clone(),
                to: c.case.clone(),
                cg_shift_rearwards_m: c.result.a - first.result.a,
                cg_shift: CgShift::of(c.result.a - first.result.a),
                rear_axle_load_change_percent: percent_change(
                    first.vehicle.rear_axle_mass,
                    c.vehicle.rear_axle_mass,
                ),
                front_axle_load_change_percent: percent_change(
                    first.vehicle.front_axle_mass,
                    c.vehicle.front_axle_mass,
                ),
                c1_change_percent: percent_change(first.chosen().c1.value, c.chosen().c1.value),
                c2_change_percent: percent_change(first.chosen().c2.value, c.chosen().c2.value),
                eta_change_deg_per_g: e(c) - e(first),
                eta_change_half_width_deg_per_g: h,
                closer_to_neutral: if d.abs() <= h {
                    None
                } else if d < 0.0 {
                    Some(c.case.clone())
                } else {
                    Some(first.case.clone())
                },
            }
        })
        .collect()
}

/// What the default intervals of a formulation are made of, for the fit file: one kind when
/// all agree ("jackknife"), else each named ("C1: jackknife; C2: noise; …").
pub fn interval_kind(u: &[crate::ident::Uncertain]) -> String {
    match u.first() {
        Some(first) if u.iter().all(|x| x.default_kind == first.default_kind) => {
            first.default_kind.clone()
        }
        _ => u
            .iter()
            .map(|x| format!("{}: {}", x.name, x.default_kind))
            .collect::<Vec<_>>()
            .join("; "),
    }
}
