//! Beyond the exercise: the axle characteristics from the steady-state test, the
//! small-signal cornering stiffnesses, and the nonlinear single-track model that uses them
//! for the manoeuvres ([`crate::ident::axle`], [`crate::model::axle`]).
//!
//! The small-signal C1, C2 come from [`crate::ident::small_signal`] (α = α0 + F/C + p3 F³
//! with the residuals in α on a χ²-tested window of the lowest runs), whatever the tyre
//! family: the full characteristics (Magic Formula, brush, line) stay for the handling
//! diagram and the nonlinear model, and their tangents are reported beside the estimate, but
//! they no longer decide it. [`small_signal`] is the call the dynamic fits make for the
//! small-signal C1, C2 with their covariance ([`SmallSignal::params`]).
//!
//! Which stiffness the other items use: the items that follow 2c by the exercise take the
//! linear-range secant C1, C2 of 2c unless they are given [`SmallSignal`]; the nonlinear
//! model uses the whole characteristics.

use super::cornering::CorneringStudy;
use super::dynamics::FrfStudy;
use super::manoeuvres::{ManoeuvreStudy, ModelMetrics};
use super::Warning;
use crate::error::Result;
use crate::ident::axle::{self, AxleFit};
use crate::ident::small_signal::{self as ss, Geometry, Point, SmallSignalFit, TwoTrack};
use crate::ident::Interval;
use crate::io::fitfile::{AxleCurveSection, AxleSection, Section, SmallSignalSection};
use crate::model::axle::{AxleCurve, Nonlinear};
use crate::model::brush::BrushParams;
use crate::signal::compare;
use serde::Serialize;

/// The small-signal estimator in words (fit file, output).
pub const METHOD: &str = "alpha = alpha0 + F/C + p3 F^3, residuals in alpha weighted by the within-run noise, on the lowest runs while the chi-squared test passes (p > 0.05); interval: nominal and model-form spread (adjacent windows, linear form), 1.96 sigma";

/// Gravity used for the static axle loads [m/s²] (the exercise's value, [`crate::units::G`]).
pub use crate::units::G;

/// One point of the handling diagram.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DiagramPoint {
    /// |a_y| [m/s²].
    pub ay: f64,
    /// δ − l/R [deg] (front wheel, turn direction positive).
    pub value_deg: f64,
}

/// The axle study of one case.
#[derive(Clone, Debug, Serialize)]
pub struct AxleStudy {
    /// Case.
    pub case: String,
    /// Front and rear.
    pub axles: [AxleFit; 2],
    /// Small-signal C1, C2 [N/rad] of [`crate::ident::small_signal`] (also in `detail`).
    pub small_signal: [Interval; 2],
    /// The small-signal estimate in full: windows, alternatives, model-form share.
    pub detail: SmallSignal,
    /// The chosen full characteristic's tangent against the small-signal C [%] per axle.
    pub characteristic_vs_small_signal_percent: [f64; 2],
    /// Linear-range secant C1, C2 of item 2c [N/rad].
    pub secant: [Interval; 2],
    /// Tangent against secant [%].
    pub tangent_vs_secant_percent: [f64; 2],
    /// True when neither axle shows saturation.
    pub no_saturation: bool,
    /// Handling diagram: measured runs.
    pub diagram_measured: Vec<DiagramPoint>,
    /// Handling diagram of the linear model.
    pub diagram_linear: Vec<DiagramPoint>,
    /// Handling diagram of the nonlinear characteristics (up to the front or rear peak).
    pub diagram_nonlinear: Vec<DiagramPoint>,
    /// Warnings.
    pub warnings: Vec<Warning>,
    /// The series of Figure 2l.2, front and rear (drawn by `plot::cornering::axle_curves`).
    #[serde(skip)]
    pub curves: [AxleCurveSeries; 2],
}

/// One axle's panel of Figure 2l.2: the fitted characteristics over a slip-angle grid to 1.3
/// times the largest run's |α|, and the tangent at α = 0 over half of it.
#[derive(Clone, Debug, Default)]
pub struct AxleCurveSeries {
    /// The grid [deg].
    pub alpha_deg: Vec<f64>,
    /// Each fitted full characteristic: its label ("(chosen)" appended for the chosen one)
    /// and Fy over the grid [kN].
    pub characteristics: Vec<(String, Vec<f64>)>,
    /// The tangent line's two ends: α [deg] and Fy [kN].
    pub tangent: ([f64; 2], [f64; 2]),
}

impl AxleCurveSeries {
    /// The series of one axle's fit.
    pub fn of(ax: &AxleFit) -> Self {
        let top = ax.points.iter().map(|q| q.alpha.abs()).fold(0.0, f64::max) * 1.3;
        let grid: Vec<f64> = (-60..=60).map(|i| top * i as f64 / 60.0).collect();
        let mut characteristics = Vec::new();
        for (label, c) in [
            ("Magic Formula", ax.magic_formula.as_ref()),
            ("brush axle", ax.brush.as_ref()),
        ] {
            let Some(c) = c else { continue };
            let chosen = if c.kind == ax.chosen { " (chosen)" } else { "" };
            characteristics.push((
                format!("{label}{chosen}"),
                grid.iter().map(|a| c.curve.force(*a) / 1e3).collect(),
            ));
        }
        let t = ax.best().tangent.value;
        AxleCurveSeries {
            alpha_deg: grid.iter().map(|a| a.to_degrees()).collect(),
            characteristics,
            tangent: (
                [-top.to_degrees() * 0.5, top.to_degrees() * 0.5],
                [-t * top * 0.5 / 1e3, t * top * 0.5 / 1e3],
            ),
        }
    }
}

impl AxleStudy {
    /// The `[axle]` section.
    pub fn section(&self) -> Section {
        let curve = |f: &AxleFit| {
            let b = f.best();
            AxleCurveSection {
                chosen: match f.chosen {
                    crate::ident::axle::CurveKind::MagicFormula => "magic_formula",
                    crate::ident::axle::CurveKind::Brush => "brush",
                    crate::ident::axle::CurveKind::Linear => "linear",
                }
                .into(),
                parameters: b
                    .fit
                    .estimates
                    .iter()
                    .map(|e| (e.name.clone(), e.value))
                    .collect(),
                fz_tyre: match b.curve {
                    AxleCurve::Brush { fz_tyre, .. } => Some(fz_tyre),
                    _ => None,
                },
                tangent: b.tangent.default,
                aic_magic_formula: f.aic(crate::ident::axle::CurveKind::MagicFormula),
                aic_brush: f.aic(crate::ident::axle::CurveKind::Brush),
                r2: b.r2,
                rms_n: b.rms_n,
                saturation_visible: f.saturation_visible,
            }
        };
        Section::Axle(Box::new(AxleSection {
            front: curve(&self.axles[0]),
            rear: curve(&self.axles[1]),
            small_signal_c1: self.small_signal[0],
            small_signal_c2: self.small_signal[1],
            small_signal: Some(self.detail.section()),
            warnings: super::wording::lines(&self.warnings),
        }))
    }

    /// The nonlinear model with the chosen characteristics, Izz of the relaxation fit and,
    /// with `relaxation`, its relaxation lengths.
    pub fn model(&self, frf: &FrfStudy, relaxation: bool) -> Nonlinear {
        let mut p = frf.base;
        p.izz = frf.izz_relaxed().value;
        Nonlinear {
            p,
            front: self.axles[0].best().curve,
            rear: self.axles[1].best().curve,
            sigma: relaxation.then_some([frf.sigma1.value, frf.sigma2.value]),
        }
    }
}

/// `vdyn fit axle` for one case: the cornering study of 2a-2d, [`study`], then writes `[axle]`
/// of the case's fit file (the other sections kept).
pub fn fit(
    folder: &super::Folder,
    vf: &crate::io::config::VehicleFile,
    veh: &crate::model::single_track::VehicleCase,
    tyre: &BrushParams,
) -> Result<(CorneringStudy, AxleStudy)> {
    let cs = super::cornering::run(folder, vf, veh, crate::ident::cornering::Options::default())?;
    let s = study(&cs, tyre)?;
    crate::io::fitfile::update(
        &folder.fit_path(&veh.case),
        &veh.case,
        &[cs.input.pair()],
        vec![s.section()],
    )?;
    Ok((cs, s))
}

/// The axle characteristics of a case from its cornering study.
pub fn study(cs: &CorneringStudy, tyre: &BrushParams) -> Result<AxleStudy> {
    let r = &cs.result;
    let f = r.chosen();
    let is = cs.vehicle.steering_ratio;
    let offsets = (
        f.steer_offset.map_or(0.0, |o| o.value),
        f.beta_offset.map_or(0.0, |o| o.value),
    );
    let pts = axle::points(&r.runs, r.mass, r.a, r.b, is, offsets);
    let loads = [
        cs.vehicle.front_axle_mass * G,
        cs.vehicle.rear_axle_mass * G,
    ];
    let what = cs.input.name.clone();
    let axles = axle::fit(pts, loads, *tyre, &what)?;
    let detail = small_signal(cs)?;
    let small = [detail.c1, detail.c2];
    let secant = [f.c1, f.c2];
    let mut warnings: Vec<Warning> = axles
        .iter()
        .flat_map(|a| super::fit_warnings(&a.warnings))
        .collect();
    let no_saturation = !axles.iter().any(|a| a.saturation_visible);
    if no_saturation {
        warnings.push(Warning::NoSaturation {
            ay_max: r.runs.iter().map(|m| m.ay.abs()).fold(0.0, f64::max),
        });
    }
    // Handling diagram δ − l/R against a_y (turn direction positive), front wheel.
    let l = r.a + r.b;
    let measured = r
        .runs
        .iter()
        .map(|m| {
            let dir = m.direction();
            DiagramPoint {
                ay: m.ay.abs(),
                value_deg: ((m.delta_s - offsets.0) / is * dir - l / r.radius.average).to_degrees(),
            }
        })
        .collect();
    let top = r.runs.iter().map(|m| m.ay.abs()).fold(0.0, f64::max);
    let eta = f.understeer_gradient.value;
    let grid: Vec<f64> = (0..=60).map(|i| top * i as f64 / 60.0).collect();
    let linear = grid
        .iter()
        .map(|&ay| DiagramPoint {
            ay,
            value_deg: (eta * ay).to_degrees(),
        })
        .collect();
    let nonlinear = grid
        .iter()
        .map_while(|&ay| {
            let (f1, f2) = (r.mass * ay * r.b / l, r.mass * ay * r.a / l);
            let a1 = axles[0].best().curve.slip_for(f1)?;
            let a2 = axles[1].best().curve.slip_for(f2)?;
            Some(DiagramPoint {
                ay,
                value_deg: (a1 - a2).to_degrees(),
            })
        })
        .collect();
    Ok(AxleStudy {
        case: cs.case.clone(),
        tangent_vs_secant_percent: [
            super::percent_change(secant[0].value, small[0].value),
            super::percent_change(secant[1].value, small[1].value),
        ],
        characteristic_vs_small_signal_percent: [
            super::percent_change(small[0].value, axles[0].best().tangent.value),
            super::percent_change(small[1].value, axles[1].best().tangent.value),
        ],
        small_signal: small,
        detail,
        secant,
        no_saturation,
        diagram_measured: measured,
        diagram_linear: linear,
        diagram_nonlinear: nonlinear,
        curves: [
            AxleCurveSeries::of(&axles[0]),
            AxleCurveSeries::of(&axles[1]),
        ],
        axles,
        warnings,
    })
}

/// The small-signal C1, C2 of a case with their intervals and covariance: what the dynamic
/// fits take instead of the secant C1, C2 of 2c.
#[derive(Clone, Debug, Serialize)]
pub struct SmallSignal {
    /// Small-signal C1 [N/rad] with its default 95% interval.
    pub c1: Interval,
    /// Small-signal C2 [N/rad] with its default 95% interval.
    pub c2: Interval,
    /// Covariance of (C1, C2) behind the intervals [(N/rad)²]: each variance is the nominal
    /// one plus the model-form spread's; the covariance is the nominal one through the
    /// shared runs.
    pub covariance_c1_c2: [[f64; 2]; 2],
    /// The front axle's estimate.
    pub front: SmallSignalFit,
    /// The rear axle's estimate.
    pub rear: SmallSignalFit,
    /// The run points of the front and rear axle.
    pub points: [Vec<Point>; 2],
    /// Which kinematics, and the correction or the bound.
    pub kinematics: Kinematics,
}

impl SmallSignal {
    /// `[axle.small_signal]`.
    pub fn section(&self) -> SmallSignalSection {
        let both = |f: &dyn Fn(&SmallSignalFit) -> f64| [f(&self.front), f(&self.rear)];
        SmallSignalSection {
            method: format!("{METHOD}; {}", self.kinematics.text()),
            window_runs: [self.front.chosen.runs, self.rear.chosen.runs],
            window_max_abs_ay: both(&|e| e.chosen.max_abs_ay),
            chi2_p: both(&|e| e.chosen.p_value),
            nominal_std: both(&|e| e.nominal_std),
            model_form_std: both(&|e| e.model_form_std),
            model_form_share: both(&|e| e.model_form_share),
            covariance_c1_c2: self.covariance_c1_c2,
        }
    }

    /// The cornering study's single-track parameters with the small-signal C1, C2 and `izz`.
    pub fn params(&self, cs: &CorneringStudy, izz: f64) -> crate::model::single_track::Params {
        let mut p = cs.params(izz);
        p.c1 = self.c1.value;
        p.c2 = self.c2.value;
        p
    }
}

/// Without vehicle.toml's `[geometry]`, the bound of the two-track bias is the estimate's
/// change under the kinematics of a car at the upper end of passenger cars and SUVs: CG
/// height [`BOUND_CG_HEIGHT_PER_WHEELBASE`]·l, [`BOUND_LOAD_TRANSFER_SHARE`] of the lateral
/// load transfer on the axle in question, load sensitivity [`BOUND_LOAD_SENSITIVITY`],
/// parallel steering (the track width cancels to first order: the slip difference grows
/// with it, the load transfer falls with it; [`BOUND_TRACK_PER_WHEELBASE`]·l is taken).
pub const BOUND_CG_HEIGHT_PER_WHEELBASE: f64 = 0.25;
/// See [`BOUND_CG_HEIGHT_PER_WHEELBASE`] [-].
pub const BOUND_LOAD_TRANSFER_SHARE: f64 = 0.75;
/// See [`BOUND_CG_HEIGHT_PER_WHEELBASE`] [-].
pub const BOUND_LOAD_SENSITIVITY: f64 = 1.0;
/// See [`BOUND_CG_HEIGHT_PER_WHEELBASE`] [-].
pub const BOUND_TRACK_PER_WHEELBASE: f64 = 0.6;

/// Which kinematics the small-signal C1, C2 used (worded once, by [`Kinematics::text`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum Kinematics {
    /// vehicle.toml's `[geometry]`: per-wheel slip angles, lateral and longitudinal load
    /// transfer with the tyres' load sensitivity ([`crate::ident::small_signal`]).
    TwoTrack {
        /// The correction against the single-track estimate, C1 and C2 [%].
        correction_percent: [f64; 2],
        /// The load sensitivity ε used [-].
        load_sensitivity: f64,
        /// True when vehicle.toml gives ε; false for the default, whose uncertainty is
        /// added to the model form.
        load_sensitivity_given: bool,
        /// The model-form standard deviation from ε's uncertainty, C1 and C2 [N/rad].
        load_sensitivity_std: [f64; 2],
    },
    /// No `[geometry]`: single-track kinematics, biased high on a circle by the outer
    /// tyres' larger slip and load; the bound is added to the model form as a uniform
    /// distribution (σ = bound/√3).
    SingleTrack {
        /// Bound of |bias| of C1 and C2 [%].
        bound_percent: [f64; 2],
    },
}

impl Kinematics {
    /// The correction in words (`fit axle`, the fit file's method).
    pub fn text(&self) -> String {
        match self {
            Kinematics::TwoTrack {
                correction_percent: c,
                load_sensitivity: e,
                load_sensitivity_given: given,
                ..
            } => format!(
                "two-track kinematics and load transfer of vehicle.toml's [geometry] applied: C1 {:+.2}%, C2 {:+.2}% against single-track kinematics; tyre load sensitivity {e:.2} ({})",
                c[0],
                c[1],
                if *given {
                    "from vehicle.toml".to_string()
                } else {
                    format!(
                        "default, ±{:.2} in the model form",
                        crate::io::geometry::DEFAULT_LOAD_SENSITIVITY_STD
                    )
                }
            ),
            Kinematics::SingleTrack { bound_percent: b } => format!(
                "single-track kinematics (no [geometry] in vehicle.toml): the circle's two-track bias, up to {:.1}% on C1 and {:.1}% on C2, is in the model form",
                b[0],
                b[1]
            ),
        }
    }
}

/// The small-signal C1, C2 of a case from the steady-state samples of its cornering study
/// (the sensor offsets and the linear-range compliances of its chosen formulation), with the
/// two-track kinematics of [`CorneringStudy::two_track`] when vehicle.toml gives them.
pub fn small_signal(cs: &CorneringStudy) -> Result<SmallSignal> {
    let r = &cs.result;
    let f = r.chosen();
    let g = Geometry {
        m: r.mass,
        a: r.a,
        b: r.b,
        is: cs.vehicle.steering_ratio,
        offsets: (
            f.steer_offset.map_or(0.0, |o| o.value),
            f.beta_offset.map_or(0.0, |o| o.value),
        ),
        compliance0: [1.0 / f.c1.value, 1.0 / f.c2.value],
        two_track: None,
    };
    let what = cs.input.name.clone();
    let both = |two_track: Option<TwoTrack>| -> Result<([SmallSignalFit; 2], [Vec<Point>; 2])> {
        let points = ss::points(&cs.data, Geometry { two_track, ..g })?;
        let front = ss::estimate(&points[0], &what)?;
        let rear = ss::estimate(&points[1], &what)?;
        Ok(([front, rear], points))
    };
    let tangents = |f: &[SmallSignalFit; 2]| [f[0].stiffness.value, f[1].stiffness.value];
    let (single, single_points) = both(None)?;
    let c0 = tangents(&single);
    let ([mut front, mut rear], points, kinematics) = match cs.two_track {
        Some(k) => {
            let (fits, points) = both(Some(k))?;
            let c = tangents(&fits);
            let mut spread = [0.0; 2];
            if k.load_sensitivity_std > 0.0 {
                let at = |e: f64| -> Result<[f64; 2]> {
                    let (f, _) = both(Some(TwoTrack {
                        load_sensitivity: e,
                        ..k
                    }))?;
                    Ok(tangents(&f))
                };
                let hi = at(k.load_sensitivity + k.load_sensitivity_std)?;
                let lo = at(k.load_sensitivity - k.load_sensitivity_std)?;
                spread = [0.5 * (hi[0] - lo[0]).abs(), 0.5 * (hi[1] - lo[1]).abs()];
            }
            let kin = Kinematics::TwoTrack {
                correction_percent: [
                    super::percent_change(c0[0], c[0]),
                    super::percent_change(c0[1], c[1]),
                ],
                load_sensitivity: k.load_sensitivity,
                load_sensitivity_given: k.load_sensitivity_std == 0.0,
                load_sensitivity_std: spread,
            };
            (fits, points, kin)
        }
        None => {
            let l = r.a + r.b;
            let track = [BOUND_TRACK_PER_WHEELBASE * l; 2];
            let h = BOUND_CG_HEIGHT_PER_WHEELBASE * l;
            // Each axle's bound is its larger change of the two cars with the larger
            // share on the front or on the rear (the front pair's yaw moment moves force
            // from the rear axle, so the rear's change also grows with the front's share).
            let mut bound = [0.0f64; 2];
            for share in [BOUND_LOAD_TRANSFER_SHARE, 1.0 - BOUND_LOAD_TRANSFER_SHARE] {
                let worst = TwoTrack {
                    track,
                    cg_height: h,
                    transfer: TwoTrack::transfer_from_share(r.mass, h, share, track),
                    ackermann: 0.0,
                    load_sensitivity: BOUND_LOAD_SENSITIVITY,
                    load_sensitivity_std: 0.0,
                };
                let (f, _) = both(Some(worst))?;
                for i in 0..2 {
                    bound[i] =
                        bound[i].max(super::percent_change(f[i].stiffness.value, c0[i]).abs());
                }
            }
            (
                single,
                single_points,
                Kinematics::SingleTrack {
                    bound_percent: bound,
                },
            )
        }
    };
    match kinematics {
        Kinematics::TwoTrack {
            load_sensitivity_std: s,
            ..
        } => {
            front.add_model_form(s[0]);
            rear.add_model_form(s[1]);
        }
        Kinematics::SingleTrack { bound_percent: b } => {
            let third = 3f64.sqrt();
            front.add_model_form(b[0] / 100.0 * front.stiffness.value / third);
            rear.add_model_form(b[1] / 100.0 * rear.stiffness.value / third);
        }
    }
    // The variance behind the (log-scale) interval: nominal and model-form parts.
    let var = |s: &SmallSignalFit| s.nominal_std.hypot(s.model_form_std).powi(2);
    let c12 = ss::cross_covariance(&front, &rear, &points[0]);
    Ok(SmallSignal {
        c1: front.stiffness,
        c2: rear.stiffness,
        covariance_c1_c2: [[var(&front), c12], [c12, var(&rear)]],
        front,
        rear,
        points,
        kinematics,
    })
}

/// The nonlinear model on one manoeuvre, at the linear runs' speed and on the measured
/// speed, against the linear models' fits.
#[derive(Clone, Debug, Serialize)]
pub struct NonlinearRun {
    /// Nonlinear with relaxation, at the manoeuvre's constant speed.
    pub constant_speed: ModelMetrics,
    /// Nonlinear with relaxation, scheduled on the measured speed.
    pub varying_speed: ModelMetrics,
    /// a_y fit % of the linear relaxation model, the nonlinear one at constant speed and the
    /// nonlinear one at the measured speed.
    pub ay_fit: [f64; 3],
    /// The same for r.
    pub r_fit: [f64; 3],
    /// Simulated a_y, r of the nonlinear model at the measured speed.
    #[serde(skip)]
    pub sims: [Vec<f64>; 2],
}

/// Runs the nonlinear model (with relaxation) on a manoeuvre.
pub fn nonlinear_run(nl: &Nonlinear, m: &ManoeuvreStudy) -> NonlinearRun {
    let d = &m.data;
    let dt = d.dt();
    let constant = match m.speed_choice {
        super::manoeuvres::SpeedChoice::Kmh(v) => crate::units::kmh_to_ms(v),
        super::manoeuvres::SpeedChoice::Default
            if m.manoeuvre == super::manoeuvres::Manoeuvre::Jturn =>
        {
            crate::units::kmh_to_ms(super::manoeuvres::JTURN_SPEED_KMH)
        }
        _ => m.speed_mean,
    };
    let (ay1, r1) = nl.simulate(&d.delta_s, dt, &[constant]);
    let (ay2, r2) = nl.simulate(&d.delta_s, dt, &d.vx);
    let c = ModelMetrics {
        ay: compare::metrics(&d.ay, &ay1, dt),
        r: compare::metrics(&d.r, &r1, dt),
    };
    let v = ModelMetrics {
        ay: compare::metrics(&d.ay, &ay2, dt),
        r: compare::metrics(&d.r, &r2, dt),
    };
    NonlinearRun {
        ay_fit: [m.relaxed.ay.fit_percent, c.ay.fit_percent, v.ay.fit_percent],
        r_fit: [m.relaxed.r.fit_percent, c.r.fit_percent, v.r.fit_percent],
        constant_speed: c,
        varying_speed: v,
        sims: [ay2, r2],
    }
}

/// How much of the lane change's poorer a_y fit the non-linearity and the speed variation
/// explain [fit % points].
#[derive(Clone, Copy, Debug, Serialize)]
pub struct GapExplanation {
    /// Linear model: J-turn fit − lane-change fit.
    pub linear_gap: f64,
    /// Lane change: nonlinear at constant speed − linear.
    pub from_nonlinearity: f64,
    /// Lane change: nonlinear at measured speed − nonlinear at constant speed.
    pub from_speed_variation: f64,
    /// Nonlinear at measured speed: J-turn fit − lane-change fit.
    pub remaining_gap: f64,
}

/// The gap explanation of one case from its two nonlinear runs.
pub fn gap(j: &NonlinearRun, l: &NonlinearRun) -> GapExplanation {
    GapExplanation {
        linear_gap: j.ay_fit[0] - l.ay_fit[0],
        from_nonlinearity: l.ay_fit[1] - l.ay_fit[0],
        from_speed_variation: l.ay_fit[2] - l.ay_fit[1],
        remaining_gap: j.ay_fit[2] - l.ay_fit[2],
    }
}

/// The nonlinear model of a case from its fit file: `[axle]` for the characteristics,
/// `[relaxation]` for Izz and σ1, σ2, `[vehicle]` for the rest; a missing section names the
/// command that writes it. `tyre` gives r_f and c_z of a brush axle.
pub fn model_from_fit(path: &std::path::Path, case: &str, tyre: &BrushParams) -> Result<Nonlinear> {
    use crate::error::Error;
    let f = crate::io::fitfile::FitFile::load(path)?;
    let ax = f.axle.as_ref().ok_or_else(|| {
        Error::file(
            path,
            "no [axle] section",
            format!("run `vdyn fit axle --case {case}` first"),
        )
    })?;
    let rel = f.relaxation(path)?;
    let v = f.vehicle(path)?;
    let curve = |c: &AxleCurveSection| -> Result<AxleCurve> {
        let p = |k: &str| {
            c.parameters.get(k).copied().ok_or_else(|| {
                Error::file(
                    path,
                    format!("[axle] has no parameter '{k}'"),
                    format!("re-run `vdyn fit axle --case {case}`"),
                )
            })
        };
        Ok(match c.chosen.as_str() {
            "magic_formula" => AxleCurve::MagicFormula {
                b: p("B")?,
                c: p("C")?,
                d: p("D")?,
                e: p("E")?,
            },
            "linear" => AxleCurve::Linear { c: p("C")? },
            "brush" => AxleCurve::Brush {
                tyre: BrushParams {
                    c_p: p("c_p")?,
                    mu: p("mu")?,
                    ..*tyre
                },
                fz_tyre: c.fz_tyre.unwrap_or(0.0),
            },
            other => {
                return Err(Error::file(
                    path,
                    format!("[axle] chosen = '{other}' is not a characteristic"),
                    format!("re-run `vdyn fit axle --case {case}`"),
                ))
            }
        })
    };
    Ok(Nonlinear {
        p: crate::model::single_track::Params {
            m: v.mass,
            a: v.a,
            b: v.b,
            c1: ax.small_signal_c1.value,
            c2: ax.small_signal_c2.value,
            izz: rel.izz.value,
            is: v.steering_ratio,
        },
        front: curve(&ax.front)?,
        rear: curve(&ax.rear)?,
        sigma: Some(f.relaxation_lengths(path)?),
    })
}
