//! Items 2f-2h: the random-steer FRFs, the yaw inertia Izz and the tyre lateral stiffness k
//! fitted to them (σ_i = C_i/k), and the state-space matrices with relaxation.
//!
//! Which C1, C2 the fits hold ([`chain_stiffness`], [`CSource`]): the small-signal tangent
//! of the steady-state runs ([`super::axle::small_signal`]), with its covariance propagated
//! into the intervals of Izz and k ([`uncertainties`]). A small-amplitude random steer at
//! 100 km/h stays well inside the small-signal range, where the FRF's gains are set by the
//! tangent; the secant of 2c lies 1-2% below it, and Izz and k absorbed that bias. C is held
//! rather than fitted jointly with Izz and k: at one speed the FRFs' information on C1, C2
//! is strongly correlated with Izz (both set the yaw natural frequency and damping), so a
//! joint fit with the steady-state prior would return mostly the prior, and any model-form
//! misfit of the FRFs (roll, a lag) would leak into C; holding the steady-state value keeps
//! one source per parameter, and the propagation of its covariance (refits at C ± h) gives
//! what a prior would add to the intervals. Only when the small-signal estimate cannot be
//! made (too few runs) do the fits hold the secant of 2c, with a warning; the source is
//! recorded with every result and in the fit file. The models the FRFs give (2-state,
//! relaxation, roll) hold the same C1, C2, and so do the manoeuvres, the time-domain fits,
//! `sim` and `eigen` that run them.
//!
//! Whether relaxation improves the model is decided per case from the numbers: the
//! weighted residual must fall, the F-test must be significant, k must not run to its bound,
//! the relaxation lengths must be a tyre's, and the relaxation model must explain the lag:
//! within the noise, or leaving at most [`frf::LAG_SHARE_MAX`] of the misfit beyond it, with
//! the structured remainder named ([`FrfResult::relaxation_supported`],
//! [`FrfResult::remainder`]).

use super::relaxation::{Cause, Delay, DelayEvidence, Evidence, Relaxation};
use super::{Folder, InputFile, Test, Warning};
use crate::error::{Error, Result};
use crate::ident::frf::{self, Band, FrfData, FrfProblem, FrfResult};
use crate::ident::frf_roll::{self, Comparison, FrfModel, IzzSensitivity, ParamStatus, RollFit};
use crate::ident::frf_uncertainty::{roll_uncertainties, uncertainties, Joint};
pub use crate::ident::frf_uncertainty::{AmplitudeShift, CSource, HeldStiffness};
use crate::ident::warning::FrfWarning;
use crate::ident::{Interval, Uncertain};
use crate::io::config::VehicleFile;
use crate::io::fitfile::{FitFile, RelaxationSection, RollSection, Section, YawInertiaSection};
use crate::io::handling::HandlingData;
use crate::model::single_track::{Params, VehicleCase};
use crate::model::single_track_roll::RollGiven;
use crate::signal::{self, Welch};
use crate::units::ms_to_kmh;
use num_complex::Complex64;
use serde::Serialize;

pub use super::case_models::base_params;
pub use super::case_models::CaseModels;

/// Largest speed variation of a random-steer test before a warning [share of the mean].
pub const SPEED_SPREAD_WARNING: f64 = 0.05;

/// Options of the FRF estimate and fit.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct FrfOptions {
    /// Welch window length [samples] (Hann).
    pub window: usize,
    /// Window overlap (fraction).
    pub overlap: f64,
    /// Fit band.
    pub band: Band,
}

impl Default for FrfOptions {
    fn default() -> Self {
        FrfOptions {
            window: 1024,
            overlap: 0.5,
            band: Band::default(),
        }
    }
}

impl FrfOptions {
    /// Checks the options before any file is read.
    pub fn check(&self) -> Result<()> {
        if !(0.0..0.95).contains(&self.overlap) {
            return Err(Error::input(
                "--overlap",
                format!("{} must be in [0, 0.95)", self.overlap),
                "e.g. --overlap 0.5",
            ));
        }
        if self.window < 8 {
            return Err(Error::input(
                "--window",
                format!("{} samples is too short", self.window),
                "e.g. --window 1024",
            ));
        }
        let b = &self.band;
        if !(b.f_min >= 0.0 && b.f_max > b.f_min && (0.0..1.0).contains(&b.coherence)) {
            return Err(Error::input(
                "--f-min/--f-max/--coherence",
                format!(
                    "band {}-{} Hz with coherence ≥ {} is empty or invalid",
                    b.f_min, b.f_max, b.coherence
                ),
                "choose 0 ≤ f-min < f-max and a coherence in [0, 1)",
            ));
        }
        Ok(())
    }
}

/// The A, B, C, D matrices of a model, row by row.
#[derive(Clone, Debug, Serialize)]
pub struct Matrices {
    /// Speed [m/s].
    pub speed_ms: f64,
    /// State names.
    pub states: Vec<String>,
    /// A.
    pub a: Vec<Vec<f64>>,
    /// B.
    pub b: Vec<Vec<f64>>,
    /// C.
    pub c: Vec<Vec<f64>>,
    /// D.
    pub d: Vec<Vec<f64>>,
}

fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|k| m[(i, k)]).collect())
        .collect()
}

/// Model curves on the FRF grid, for the Bode figures.
#[derive(Clone, Debug, Default)]
pub struct FrfCurves {
    /// Rule of thumb Izz: (a_y, r).
    pub rule: (Vec<Complex64>, Vec<Complex64>),
    /// Fitted Izz, no relaxation.
    pub fitted: (Vec<Complex64>, Vec<Complex64>),
    /// With relaxation.
    pub relaxed: (Vec<Complex64>, Vec<Complex64>),
    /// The roll model (a_y, r, φ).
    pub roll: Vec<[Complex64; 3]>,
    /// The roll + relaxation model (a_y, r, φ).
    pub roll_relaxed: Vec<[Complex64; 3]>,
    /// Indices of the band.
    pub band_idx: Vec<usize>,
}

/// Items 2f-2h of one case.
#[derive(Clone, Debug, Serialize)]
pub struct FrfStudy {
    /// Case.
    pub case: String,
    /// The measurement file.
    pub input: InputFile,
    /// The options.
    pub options: FrfOptions,
    /// Mean speed [m/s].
    pub speed_ms: f64,
    /// Speed standard deviation, minimum and maximum [m/s].
    pub speed_std_ms: f64,
    /// Smallest speed [m/s].
    pub speed_min_ms: f64,
    /// Largest speed [m/s].
    pub speed_max_ms: f64,
    /// Segments averaged.
    pub segments: usize,
    /// The model parameters with C1, C2 (Izz replaced by the fits).
    pub base: Params,
    /// Both fits and their comparison.
    pub result: FrfResult,
    /// Izz of the 2-state fit, with every interval.
    pub izz_u: Uncertain,
    /// Izz of the relaxation fit, with every interval.
    pub izz_relaxed_u: Uncertain,
    /// k of the relaxation fit, with every interval.
    pub k_u: Uncertain,
    /// The relaxation fit with C1, C2 free beside it: the equivalent-linear C1, C2 at the
    /// test's steering amplitude and the shifts of Izz, k that widen their default intervals.
    pub amplitude: AmplitudeShift,
    /// Izz of the roll model that goes with the data's choice ([`FrfStudy::roll_model_for`]),
    /// with the noise-only and propagated intervals.
    pub roll_izz_u: Uncertain,
    /// Its k, when it has relaxation.
    pub roll_k_u: Option<Uncertain>,
    /// Covariance of (C1, C2) propagated into Izz and k [(N/rad)²].
    pub c_covariance: [[f64; 2]; 2],
    /// The joint distribution of C1, C2 and the 2-state fit's Izz.
    pub joint_rigid: Joint,
    /// The joint distribution of C1, C2 and the relaxation fit's Izz, k.
    pub joint_relaxed: Joint,
    /// The joint distribution of C1, C2 and the free parameters of the roll model that goes
    /// with the data's choice ([`FrfStudy::roll_model_for`]).
    pub roll_joint: Joint,
    /// The C1, C2 every FRF model held, and their source.
    pub stiffness: HeldStiffness,
    /// How the default intervals were made.
    pub interval_method: String,
    /// m_s, h and I_xx the roll models hold.
    pub roll_given: RollGiven,
    /// The four FRF models compared (2-state and relaxation from `result`).
    pub comparison: Comparison,
    /// The evidence of the relaxation verdict.
    pub evidence: Evidence,
    /// Whether the FRFs carry a constant delay of δ_s against a_y, r ([`super::relaxation`]).
    pub delay: Delay,
    /// Whether the data support tyre relaxation, decided with the delay and the roll model
    /// in the comparison ([`super::relaxation`]).
    pub relaxation: Relaxation,
    /// The model the data support.
    pub chosen: FrfModel,
    /// How much Izz of the roll model (with relaxation when that is chosen) moves when the
    /// given h and I_xx change.
    pub izz_sensitivity: IzzSensitivity,
    /// Relaxation lengths with the intervals that follow from k's [m].
    pub sigma1: Interval,
    /// Rear.
    pub sigma2: Interval,
    /// Weighted residual change from no relaxation to relaxation [%] (< 0: better).
    pub relaxation_ssr_change_percent: f64,
    /// True when the verdict is [`Relaxation::Supported`] and relaxation lowers the weighted
    /// residual.
    pub relaxation_improves: bool,
    /// The relaxation model's matrices at the test speed (item 2g).
    pub matrices: Matrices,
    /// Warnings: the FRF fit's, with the speed spread and the roll verdict's.
    pub warnings: Vec<Warning>,
    /// The measured FRFs.
    #[serde(skip)]
    pub data: FrfData,
    /// Model curves for the figures.
    #[serde(skip)]
    pub curves: FrfCurves,
}

impl FrfStudy {
    /// Izz of the 2-state fit, default interval.
    pub fn izz(&self) -> Interval {
        self.izz_u.default
    }
    /// Izz of the relaxation fit, default interval.
    pub fn izz_relaxed(&self) -> Interval {
        self.izz_relaxed_u.default
    }
    /// k of the relaxation fit [N/m], default interval.
    pub fn k(&self) -> Interval {
        self.k_u.default
    }

    /// Izz and (where the model has it) k of the model the data support ([`FrfStudy::chosen`]),
    /// with its default intervals: those of [`FrfStudy::izz`], [`FrfStudy::izz_relaxed`] and
    /// [`FrfStudy::k`] for the 2-state and relaxation models, the fit's (noise-only) ones for
    /// the roll models with the propagated C1, C2 covariance ([`FrfStudy::roll_izz_u`]).
    pub fn chosen_izz_k(&self) -> (Interval, Option<Interval>) {
        match self.chosen {
            FrfModel::Rigid => (self.izz(), None),
            FrfModel::Relaxation => (self.izz_relaxed(), Some(self.k())),
            FrfModel::Roll | FrfModel::RollRelaxation => (
                self.roll_izz_u.default,
                self.roll_k_u.as_ref().map(|k| k.default),
            ),
        }
    }

    /// The `[yaw_inertia]` and (with `relaxation`) `[relaxation]` sections.
    pub fn sections(&self, relaxation: bool) -> Vec<Section> {
        let r = &self.result;
        let mut v = vec![Section::YawInertia(YawInertiaSection {
            izz: self.izz(),
            izz_noise_only: self.izz_u.noise,
            interval_kind: self.izz_u.default_kind.clone(),
            izz_rule_of_thumb: r.izz_rule_of_thumb,
            dynamic_index: self.izz().value / r.izz_rule_of_thumb,
            speed_ms: self.speed_ms,
            band_hz: [self.options.band.f_min, self.options.band.f_max],
            coherence_min: self.options.band.coherence,
            band_points: r.band_f.len(),
            window: self.options.window,
            overlap: self.options.overlap,
            weighted_ssr: r.yaw_metrics.weighted_ssr,
            s2: r.yaw.s2,
            dof: r.yaw.dof,
            stiffness: Some(self.stiffness),
            joint: Some(self.joint_rigid.clone()),
            warnings: super::wording::lines(&r.yaw.warnings),
        })];
        if relaxation {
            v.push(Section::Relaxation(RelaxationSection {
                k: self.k(),
                k_noise_only: self.k_u.noise,
                izz: self.izz_relaxed(),
                izz_noise_only: self.izz_relaxed_u.noise,
                interval_kind: self.k_u.default_kind.clone(),
                reduced_chi2: r.reduced_chi2[1],
                runs_test_p: r.runs_test_p[1],
                correlation_izz_k: r.relax.correlation[0][1],
                speed_ms: self.speed_ms,
                weighted_ssr_no_relaxation: r.yaw_metrics.weighted_ssr,
                weighted_ssr_relaxation: r.relax_metrics.weighted_ssr,
                f_statistic: r.f_statistic,
                f_test_p: r.f_test_p,
                supported: r.relaxation_supported && !matches!(self.delay, Delay::Found { .. }),
                converged: r.relax.converged,
                delay_s: match self.delay {
                    Delay::Found {
                        delay_s, ci95_s, ..
                    } => Some(Interval {
                        value: delay_s,
                        ci95: ci95_s,
                    }),
                    Delay::NotFound => None,
                },
                s2: r.relax.s2,
                dof: r.relax.dof,
                stiffness: Some(self.stiffness),
                joint: Some(self.joint_relaxed.clone()),
                warnings: super::wording::lines(&self.warnings),
            }));
        }
        v
    }

    /// The fit of roll model `m` (roll or roll + relaxation; `None` for the others).
    pub fn roll_fit(&self, m: FrfModel) -> Option<&RollFit> {
        match m {
            FrfModel::Roll => Some(&self.comparison.roll),
            FrfModel::RollRelaxation => Some(&self.comparison.roll_relaxation),
            FrfModel::Rigid | FrfModel::Relaxation => None,
        }
    }

    /// The roll model that goes with model `m`: `m` itself when it has roll, else the one
    /// the data's choice nests in (roll + relaxation when relaxation or roll + relaxation is
    /// chosen, else roll).
    pub fn roll_model_for(&self, m: FrfModel) -> FrfModel {
        match (m, self.chosen) {
            (FrfModel::Roll | FrfModel::RollRelaxation, _) => m,
            (_, FrfModel::Relaxation | FrfModel::RollRelaxation) => FrfModel::RollRelaxation,
            (_, FrfModel::Rigid | FrfModel::Roll) => FrfModel::Roll,
        }
    }

    /// The `[roll]` section of the roll model of `m` ([`FrfStudy::roll_model_for`]).
    pub fn roll_section(&self, m: FrfModel) -> Section {
        let which = self.roll_model_for(m);
        let rf = self.roll_fit(which).unwrap_or(&self.comparison.roll);
        let est = |name: &str| {
            rf.fit
                .estimates
                .iter()
                .find(|e| e.name == name)
                .map(|e| Interval {
                    value: e.value,
                    ci95: if frf_roll::unmeasurable(e) {
                        [f64::NAN; 2]
                    } else {
                        e.ci95
                    },
                })
        };
        let zero = Interval {
            value: 0.0,
            ci95: [0.0, 0.0],
        };
        let q = rf.model.roll;
        let row = self.comparison.row(which);
        Section::Roll(Box::new(RollSection {
            model: which,
            chosen_by_data: self.chosen,
            izz: est("Izz").unwrap_or(zero),
            k: est("k"),
            k_phi: est("K_phi").unwrap_or(zero),
            d_phi: est("D_phi").unwrap_or(zero),
            e1: est("e1").unwrap_or(zero),
            e2: q.e2,
            sprung_mass: q.ms,
            h: q.h,
            ixx: q.ixx,
            given_source: self.roll_given.source,
            not_identifiable: row
                .params
                .iter()
                .filter(|p| {
                    matches!(
                        p.status,
                        ParamStatus::NotIdentifiable | ParamStatus::NotMeasurable
                    )
                })
                .map(|p| p.name.clone())
                .collect(),
            speed_ms: self.speed_ms,
            reduced_chi2: row.reduced_chi2,
            aic: row.aic,
            aic_relaxation: self.comparison.row(FrfModel::Relaxation).aic,
            izz_change_percent: self.izz_sensitivity.max_change_percent,
            joint: (which == self.roll_model_for(self.chosen)).then(|| self.roll_joint.clone()),
        }))
    }

    /// The fitted models of this case (2-state and relaxation), with `linear_range` the
    /// upper end of the steady-state fit [m/s²].
    pub fn models(&self, linear_range: f64) -> CaseModels {
        let mut rigid = self.base;
        rigid.izz = self.izz().value;
        let mut relaxed = self.base;
        relaxed.izz = self.izz_relaxed().value;
        CaseModels {
            case: self.case.clone(),
            rigid,
            relaxed,
            k: self.k().value,
            linear_range,
            c_cov: self.c_covariance,
            c_source: self.stiffness.source,
            roll: self
                .roll_fit(self.roll_model_for(self.chosen))
                .map(|r| r.model),
            roll_chosen: self.chosen.roll(),
            spread: super::case_models::Spread::of(&self.izz(), &self.izz_relaxed(), &self.k()),
            joint_rigid: Some(self.joint_rigid.clone()),
            joint_relaxed: Some(self.joint_relaxed.clone()),
            roll_joint: Some(self.roll_joint.clone()),
        }
    }
}

/// Items 2f-2h from a random-steer measurement, with the geometry of `base` (from the
/// cornering fit) and the C1, C2 of `held`, which replace `base`'s.
pub fn frf_study(
    case: &str,
    base: Params,
    held: HeldStiffness,
    d: &HandlingData,
    given: RollGiven,
    input: InputFile,
    o: FrfOptions,
) -> Result<FrfStudy> {
    o.check()?;
    let base = held.apply(base);
    let c_cov = held.covariance_c1_c2;
    let welch = Welch {
        fs: d.fs,
        nperseg: o.window,
        noverlap: (o.window as f64 * o.overlap).round() as usize,
    };
    let what = d.path.display().to_string();
    let mut outputs: Vec<&[f64]> = vec![&d.ay, &d.r];
    if let Some(phi) = &d.roll {
        outputs.push(phi);
    }
    let seg = welch.segments(&d.delta_s, &outputs, &what)?;
    let est = seg.h1(None);
    let data = FrfData::from_all(&est);
    let u = signal::mean(&d.vx);
    let sd = signal::std_dev(&d.vx);
    let vmin = d.vx.iter().copied().fold(f64::INFINITY, f64::min);
    let vmax = d.vx.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if u.is_nan() || u <= 1.0 {
        return Err(Error::file(
            &d.path,
            format!("mean speed {u:.3} m/s: the single-track model needs forward motion"),
            "check the vx channel",
        ));
    }
    let result = frf::fit(&data, base, u, o.band, &what)?;
    let fu = uncertainties(&result, &seg, base, c_cov, u, &what)?;
    let (izz_u, izz_relaxed_u, k_u, amplitude) = (fu.izz, fu.izz_relaxed, fu.k, fu.amplitude);
    let comparison = frf_roll::compare(&data, &result, base, given, u, &what)?;
    let evidence = evidence(&result, &comparison);
    let delay = super::relaxation::decide_delay(&delay_evidence(&result, &comparison));
    let relaxation = super::relaxation::decide_after(&evidence, delay);
    let chosen = super::relaxation::chosen(&evidence, relaxation);
    let sens_fit = if chosen == FrfModel::RollRelaxation {
        &comparison.roll_relaxation
    } else {
        &comparison.roll
    };
    let roll_for_choice = if matches!(chosen, FrfModel::Relaxation | FrfModel::RollRelaxation) {
        &comparison.roll_relaxation
    } else {
        &comparison.roll
    };
    let (roll_izz_u, roll_k_u, roll_joint) = roll_uncertainties(
        &data,
        &result,
        roll_for_choice,
        base,
        given,
        c_cov,
        u,
        &what,
    )?;
    let izz_sensitivity =
        frf_roll::izz_sensitivity(&data, &result.band_idx, base, sens_fit, u, &what)?;
    let mut warnings = lag_warnings(&result, &comparison, delay, relaxation);
    if (vmax - vmin) / u > SPEED_SPREAD_WARNING {
        warnings.push(Warning::SpeedSpread {
            percent: 100.0 * (vmax - vmin) / u,
            min_kmh: ms_to_kmh(vmin),
            max_kmh: ms_to_kmh(vmax),
        });
    }
    let k = k_u.default;
    let sig = |c: f64| Interval {
        value: c / k.value,
        ci95: [c / k.ci95[1], c / k.ci95[0].max(1.0)],
    };
    let mut p4 = base;
    p4.izz = result.relax.estimates[0].value;
    let ss = p4.state_space_relaxed(u, k.value);
    let interval_method = interval_method(seg.segments());
    let curves = model_curves(&data, &result, &comparison, base, u);
    let s1 = result.yaw_metrics.weighted_ssr;
    let s2 = result.relax_metrics.weighted_ssr;
    Ok(FrfStudy {
        case: case.into(),
        input,
        options: o,
        speed_ms: u,
        speed_std_ms: sd,
        speed_min_ms: vmin,
        speed_max_ms: vmax,
        segments: data.segments,
        base,
        sigma1: sig(base.c1),
        sigma2: sig(base.c2),
        relaxation_ssr_change_percent: super::percent_change(s1, s2),
        relaxation_improves: relaxation == Relaxation::Supported && s2 < s1,
        roll_given: given,
        comparison,
        evidence,
        delay,
        relaxation,
        chosen,
        izz_sensitivity,
        matrices: Matrices {
            speed_ms: u,
            states: ["v", "r", "Fy1", "Fy2"].map(String::from).to_vec(),
            a: rows(&ss.a),
            b: rows(&ss.b),
            c: rows(&ss.c),
            d: rows(&ss.d),
        },
        warnings,
        result,
        izz_u,
        izz_relaxed_u,
        k_u,
        amplitude,
        roll_izz_u,
        roll_k_u,
        c_covariance: c_cov,
        joint_rigid: fu.joint_rigid,
        joint_relaxed: fu.joint_relaxed,
        roll_joint,
        stiffness: held,
        interval_method,
        data,
        curves,
    })
}

/// The secant C1, C2 of a steady-state study (2c) with their covariance.
pub fn secant_stiffness(cs: &super::cornering::CorneringStudy) -> HeldStiffness {
    let f = cs.chosen();
    HeldStiffness {
        source: CSource::Secant,
        c1: f.c1,
        c2: f.c2,
        covariance_c1_c2: f.covariance_c1_c2,
    }
}

/// The C1, C2 the dynamic chain holds: the small-signal estimate of the steady-state runs
/// with its covariance, or, when it cannot be made, the secant of 2c and the warning that
/// says why.
pub fn chain_stiffness(cs: &super::cornering::CorneringStudy) -> (HeldStiffness, Option<Warning>) {
    match super::axle::small_signal(cs) {
        Ok(s) => (
            HeldStiffness {
                source: CSource::SmallSignal,
                c1: s.c1,
                c2: s.c2,
                covariance_c1_c2: s.covariance_c1_c2,
            },
            None,
        ),
        Err(e) => (
            secant_stiffness(cs),
            Some(Warning::SecantStiffness {
                reason: e.to_string(),
            }),
        ),
    }
}

/// The model curves of the figures: the rule of thumb, both fits and both roll models at
/// every frequency of the data.
fn model_curves(
    data: &FrfData,
    result: &FrfResult,
    comparison: &Comparison,
    base: Params,
    u: f64,
) -> FrfCurves {
    let band_idx: Vec<usize> = (0..data.f.len())
        .filter(|&i| result.band_f.contains(&data.f[i]))
        .collect();
    let mk = |relax: bool| FrfProblem {
        data,
        idx: band_idx.clone(),
        base,
        u,
        relaxation: relax,
    };
    let roll_curves = |m: &crate::model::single_track_roll::RollModel| {
        data.f.iter().map(|&f| m.frequency_response(u, f)).collect()
    };
    FrfCurves {
        rule: mk(false).curves(&[result.izz_rule_of_thumb]),
        fitted: mk(false).curves(&result.yaw.values()),
        relaxed: mk(true).curves(&result.relax.values()),
        roll: roll_curves(&comparison.roll.model),
        roll_relaxed: roll_curves(&comparison.roll_relaxation.model),
        band_idx,
    }
}

/// Runs [`frf_study`] on the random-steer file of the case of a steady-state study held in
/// memory, with the C1, C2 of [`chain_stiffness`] (the fit file is not read).
pub fn after_cornering(
    folder: &Folder,
    vf: &VehicleFile,
    cs: &super::cornering::CorneringStudy,
    o: FrfOptions,
) -> Result<FrfStudy> {
    let path = folder.test_path(Test::PseudoRandom, &cs.case);
    let d = folder.load(vf, Test::PseudoRandom, &cs.case)?;
    let p = cs.params(1.0);
    let (held, warning) = chain_stiffness(cs);
    let mut s = frf_study(
        &cs.case,
        p,
        held,
        &d,
        vf.roll_given(&cs.case, p.m),
        InputFile::of(&path)?,
        o,
    )?;
    s.warnings.extend(warning);
    Ok(s)
}

/// `vdyn fit frf` for one case: [`run`], then writes the sections of `model` (`[yaw_inertia]`,
/// `[relaxation]` with relaxation, `[roll]` with roll) to the case's fit file, the other
/// sections kept.
pub fn fit(
    folder: &Folder,
    vf: &VehicleFile,
    veh: &VehicleCase,
    o: FrfOptions,
    model: FrfModel,
) -> Result<FrfStudy> {
    let s = run(folder, vf, veh, o)?;
    let mut sections = s.sections(model.relaxation());
    if model.roll() {
        sections.push(s.roll_section(model));
    }
    crate::io::fitfile::update(
        &folder.fit_path(&veh.case),
        &veh.case,
        &[s.input.pair()],
        sections,
    )?;
    Ok(s)
}

/// Reads the fit file's `[vehicle]` and `[cornering]` and the random-steer file of a case,
/// and runs [`frf_study`].
///
/// C1, C2 are the small-signal values of `[axle]` with the covariance of
/// `[axle.small_signal]` when the fit file has them (`vdyn fit axle`); else they are
/// estimated here from the steady-state file by the same call `vdyn fit axle` makes
/// ([`chain_stiffness`]), so that `vdyn fit frf` needs only `vdyn fit cornering` before it.
pub fn run(
    folder: &Folder,
    vf: &VehicleFile,
    veh: &VehicleCase,
    o: FrfOptions,
) -> Result<FrfStudy> {
    o.check()?;
    let fit_path = folder.fit_path(&veh.case);
    let base = base_params(&fit_path, &veh.case)?;
    let fit = FitFile::load(&fit_path)?;
    let from_axle = fit.axle.as_ref().and_then(|ax| {
        ax.small_signal.as_ref().map(|s| HeldStiffness {
            source: CSource::SmallSignal,
            c1: ax.small_signal_c1,
            c2: ax.small_signal_c2,
            covariance_c1_c2: s.covariance_c1_c2,
        })
    });
    // The random-steer record first: its errors are this command's own.
    let path = folder.test_path(Test::PseudoRandom, &veh.case);
    let d = folder.load(vf, Test::PseudoRandom, &veh.case)?;
    let (held, warning) = match from_axle {
        Some(h) => (h, None),
        None => {
            let opts = crate::ident::cornering::Options::default();
            let cs = super::cornering::run(folder, vf, veh, opts)?;
            chain_stiffness(&cs)
        }
    };
    let given = vf.roll_given(&veh.case, base.m);
    let mut s = frf_study(&veh.case, base, held, &d, given, InputFile::of(&path)?, o)?;
    s.warnings.extend(warning);
    Ok(s)
}

/// The evidence of the relaxation verdict from the fits.
pub fn evidence(r: &FrfResult, c: &Comparison) -> Evidence {
    let p = |a, b| c.test(a, b).map_or(1.0, |t| t.p);
    let mut aic = [0.0; 4];
    for (slot, m) in aic.iter_mut().zip(FrfModel::ALL) {
        *slot = c.row(m).aic;
    }
    Evidence {
        p_relaxation: r.f_test_p,
        relaxation_converged: r.relax.converged,
        relaxation_plausible: r.relaxation_plausible,
        relaxation_explains: r.relaxation_explains,
        p_roll: p(FrfModel::Rigid, FrfModel::Roll),
        p_roll_to_roll_relaxation: p(FrfModel::Roll, FrfModel::RollRelaxation),
        p_relaxation_to_roll_relaxation: p(FrfModel::Relaxation, FrfModel::RollRelaxation),
        roll_measurable: c.roll.roll_measurable(),
        roll_relaxation_measurable: c.roll_relaxation.roll_measurable(),
        roll_relaxation_k_at_bound: c.roll_relaxation.k_at_upper_bound(),
        aic,
    }
}

/// The evidence of the delay verdict from the fits.
pub fn delay_evidence(r: &FrfResult, c: &Comparison) -> DelayEvidence {
    let dc = &r.delay;
    let mut aic_no_delay = c
        .row(FrfModel::Rigid)
        .aic
        .min(c.row(FrfModel::Relaxation).aic);
    if c.roll.roll_measurable() {
        aic_no_delay = aic_no_delay.min(c.row(FrfModel::Roll).aic);
    }
    if c.roll_relaxation.roll_measurable() {
        aic_no_delay = aic_no_delay.min(c.row(FrfModel::RollRelaxation).aic);
    }
    let d = |f: &crate::ident::frf_delay::DelayFit| {
        [f.delay_s.value, f.delay_s.ci95[0], f.delay_s.ci95[1]]
    };
    DelayEvidence {
        aic_delay: [dc.rigid.row.aic, dc.relaxation.row.aic],
        aic_no_delay,
        p_delay: [dc.p_rigid_to_delay, dc.p_relaxation_to_delay],
        delay_s: [d(&dc.rigid), d(&dc.relaxation)],
    }
}

/// The FRF fit's warnings as the verdicts word them: the roll or delay verdict in place of
/// the fit's own verdict on the lag.
fn lag_warnings(
    result: &FrfResult,
    comparison: &Comparison,
    delay: Delay,
    relaxation: Relaxation,
) -> Vec<Warning> {
    let lag_is_roll = relaxation == Relaxation::NotRelaxation(Cause::Roll);
    let mut warnings: Vec<Warning> = result
        .warnings
        .iter()
        .filter(|w| {
            // A delay replaces the FRF fit's own verdict on the lag.
            !(matches!(delay, Delay::Found { .. })
                && matches!(
                    w,
                    FrfWarning::NotRelaxation { .. }
                        | FrfWarning::NotSupported { .. }
                        | FrfWarning::Remainder { .. }
                ))
        })
        .map(|w| match w {
            FrfWarning::NotRelaxation { .. } if lag_is_roll => Warning::LagIsRoll {
                aic_roll: comparison.row(FrfModel::Roll).aic,
                aic_relaxation: comparison.row(FrfModel::Relaxation).aic,
            },
            _ => Warning::Frf(w.clone()),
        })
        .collect();
    if let Delay::Found {
        delay_s, ci95_s, ..
    } = delay
    {
        let de = delay_evidence(result, comparison);
        warnings.insert(
            0,
            Warning::LagIsDelay {
                delay_s,
                ci95_s,
                aic_delay: de.aic_delay[0].min(de.aic_delay[1]),
                aic_no_delay: de.aic_no_delay,
            },
        );
    }
    warnings
}

/// How the default intervals of Izz and k are made, with `segments` Welch segments.
fn interval_method(segments: usize) -> String {
    format!(
        "default intervals: the wider of the noise-only interval (Jacobian covariance scaled by the reduced χ², bins correlated over the Hann window's {} bins) and a jackknife over the {segments} Welch segments, with the covariance of C1, C2 propagated by refits; {}",
        crate::signal::HANN_ENBW_BINS,
        "for the relaxation fit also the shift of Izz and k when C1, C2 are fitted too (amplitude model form)",
    )
}
