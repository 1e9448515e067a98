//! Items 2f-2i: the random-steer FRFs, the yaw inertia Izz and the tyre lateral stiffness k
//! fitted to them (σ_i = C_i/k), the state-space matrices with relaxation, and the
//! eigenvalues of both models against speed.
//!
//! The FRF study takes C1, C2 and the geometry from `[vehicle]` and `[cornering]` of the fit
//! file ([`CaseModels`] for the simulations). Whether relaxation improves the model is
//! decided per case from the numbers: the weighted residual must fall, the F-test must be
//! significant, k must not run to its bound, the relaxation lengths must be a tyre's, and
//! the relaxation model must explain the lag: within the noise, or leaving at most
//! [`frf::LAG_SHARE_MAX`] of the misfit beyond it, with the structured remainder named
//! ([`FrfResult::relaxation_supported`], [`FrfResult::remainder`]).

use super::{Folder, InputFile, Test};
use crate::error::{Error, Result};
use crate::ident::frf::{self, Band, FrfData, FrfProblem, FrfResult};
use crate::ident::{Interval, Uncertain};
use crate::io::config::VehicleFile;
use crate::io::fitfile::{FitFile, RelaxationSection, Section, YawInertiaSection};
use crate::io::handling::HandlingData;
use crate::lti::Mode;
use crate::model::single_track::{Model, Params, VehicleCase};
use crate::signal::{self, Welch};
use num_complex::Complex64;
use serde::Serialize;
use std::path::Path;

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
    /// Covariance of (C1, C2) propagated into Izz and k [(N/rad)²].
    pub c_covariance: [[f64; 2]; 2],
    /// How the default intervals were made.
    pub interval_method: String,
    /// Relaxation lengths with the intervals that follow from k's [m].
    pub sigma1: Interval,
    /// Rear.
    pub sigma2: Interval,
    /// Weighted residual change from no relaxation to relaxation [%] (< 0: better).
    pub relaxation_ssr_change_percent: f64,
    /// True when relaxation is supported and lowers the weighted residual.
    pub relaxation_improves: bool,
    /// The relaxation model's matrices at the test speed (item 2g).
    pub matrices: Matrices,
    /// Warnings.
    pub warnings: Vec<String>,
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
                sigma1: self.sigma1,
                sigma2: self.sigma2,
                correlation_izz_k: r.relax.correlation[0][1],
                speed_ms: self.speed_ms,
                weighted_ssr_no_relaxation: r.yaw_metrics.weighted_ssr,
                weighted_ssr_relaxation: r.relax_metrics.weighted_ssr,
                f_statistic: r.f_statistic,
                f_test_p: r.f_test_p,
                supported: r.relaxation_supported,
                s2: r.relax.s2,
                dof: r.relax.dof,
                warnings: self.warnings.clone(),
            }));
        }
        v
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
        }
    }
}

/// Items 2f-2h from a random-steer measurement, with `base` from the cornering fit.
pub fn frf_study(
    case: &str,
    base: Params,
    c_cov: [[f64; 2]; 2],
    d: &HandlingData,
    input: InputFile,
    o: FrfOptions,
) -> Result<FrfStudy> {
    o.check()?;
    let welch = Welch {
        fs: d.fs,
        nperseg: o.window,
        noverlap: (o.window as f64 * o.overlap).round() as usize,
    };
    let what = d.path.display().to_string();
    let seg = welch.segments(&d.delta_s, &[&d.ay, &d.r], &what)?;
    let est = seg.h1(None);
    let data = FrfData::from_estimates(&est[0], &est[1]);
    let u = signal::mean(&d.vx);
    let sd = signal::std_dev(&d.vx);
    let (vmin, vmax) =
        d.vx.iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
    if u.is_nan() || u <= 1.0 {
        return Err(Error::file(
            &d.path,
            format!("mean speed {u:.3} m/s: the single-track model needs forward motion"),
            "check the vx channel",
        ));
    }
    let mut result = frf::fit(&data, base, u, o.band, &what)?;
    if (vmax - vmin) / u > SPEED_SPREAD_WARNING {
        result.warnings.push(format!(
            "the speed varies by {:.1}% ({:.1} to {:.1} km/h): the FRFs mix speeds",
            100.0 * (vmax - vmin) / u,
            vmin * 3.6,
            vmax * 3.6
        ));
    }
    let (izz_u, izz_relaxed_u, k_u) = uncertainties(&result, &seg, base, c_cov, u, &what)?;
    let k = k_u.default;
    let sig = |c: f64| Interval {
        value: c / k.value,
        ci95: [c / k.ci95[1], c / k.ci95[0].max(1.0)],
    };
    let mut p4 = base;
    p4.izz = result.relax.estimates[0].value;
    let ss = p4.state_space_relaxed(u, k.value);
    let interval_method = format!(
        "default intervals: the wider of the noise-only interval (Jacobian covariance scaled by the reduced χ², bins correlated over the Hann window's {} bins) and a jackknife over the {} Welch segments, with the covariance of C1, C2 propagated by refits",
        crate::signal::HANN_ENBW_BINS,
        seg.segments()
    );
    let band_idx: Vec<usize> = (0..data.f.len())
        .filter(|&i| result.band_f.contains(&data.f[i]))
        .collect();
    let mk = |relax: bool| FrfProblem {
        data: &data,
        idx: band_idx.clone(),
        base,
        u,
        relaxation: relax,
    };
    let curves = FrfCurves {
        rule: mk(false).curves(&[result.izz_rule_of_thumb]),
        fitted: mk(false).curves(&result.yaw.values()),
        relaxed: mk(true).curves(&result.relax.values()),
        band_idx,
    };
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
        relaxation_improves: result.relaxation_supported && s2 < s1,
        matrices: Matrices {
            speed_ms: u,
            states: ["v", "r", "Fy1", "Fy2"].map(String::from).to_vec(),
            a: rows(&ss.a),
            b: rows(&ss.b),
            c: rows(&ss.c),
            d: rows(&ss.d),
        },
        warnings: result.warnings.clone(),
        result,
        izz_u,
        izz_relaxed_u,
        k_u,
        c_covariance: c_cov,
        interval_method,
        data,
        curves,
    })
}

/// Izz (2-state), Izz and k (relaxation) with their noise-only, jackknife and propagated
/// intervals.
fn uncertainties(
    r: &FrfResult,
    seg: &crate::signal::SegmentSpectra,
    base: Params,
    c_cov: [[f64; 2]; 2],
    u: f64,
    what: &str,
) -> Result<(Uncertain, Uncertain, Uncertain)> {
    let idx = &r.band_idx;
    let (y0, r0) = (r.yaw.values(), r.relax.values());
    // Leave one Welch segment out, re-estimate H1, refit.
    let mut jy = Vec::new();
    let mut jri = Vec::new();
    let mut jrk = Vec::new();
    for j in 0..seg.segments() {
        let e = seg.h1(Some(j));
        let dj = FrfData::from_estimates(&e[0], &e[1]);
        jy.push(frf::refit(&dj, base, u, idx, &y0, false, what)?[0]);
        let v = frf::refit(&dj, base, u, idx, &r0, true, what)?;
        jri.push(v[0]);
        jrk.push(v[1]);
    }
    // d(Izz, k)/d(C1, C2) by central differences of refits on the same data.
    let data = {
        let e = seg.h1(None);
        FrfData::from_estimates(&e[0], &e[1])
    };
    let mut g = [[0.0; 2]; 3];
    for c in 0..2 {
        let h = 1e-3 * if c == 0 { base.c1 } else { base.c2 };
        let at = |sign: f64| {
            let mut b = base;
            if c == 0 {
                b.c1 += sign * h;
            } else {
                b.c2 += sign * h;
            }
            let y = frf::refit(&data, b, u, idx, &y0, false, what)?;
            let v = frf::refit(&data, b, u, idx, &r0, true, what)?;
            Ok::<_, crate::error::Error>([y[0], v[0], v[1]])
        };
        let (p, m) = (at(1.0)?, at(-1.0)?);
        for (q, row) in g.iter_mut().enumerate() {
            row[c] = (p[q] - m[q]) / (2.0 * h);
        }
    }
    let prop = |q: usize| {
        let mut v = 0.0;
        for a in 0..2 {
            for b in 0..2 {
                v += g[q][a] * c_cov[a][b] * g[q][b];
            }
        }
        v.max(0.0).sqrt()
    };
    // Noise-only: the Jacobian covariance, widened for the window's bin correlation.
    let enbw = crate::signal::HANN_ENBW_BINS.sqrt();
    let dof = |np: usize| ((r.n_eff - np as f64).floor() as usize).max(1);
    Ok((
        Uncertain::new(
            "Izz",
            y0[0],
            r.yaw.estimates[0].std_err * enbw,
            dof(1),
            &jy,
            prop(0),
        ),
        Uncertain::new(
            "Izz (relaxation)",
            r0[0],
            r.relax.estimates[0].std_err * enbw,
            dof(2),
            &jri,
            prop(1),
        ),
        Uncertain::new(
            "k",
            r0[1],
            r.relax.estimates[1].std_err * enbw,
            dof(2),
            &jrk,
            prop(2),
        ),
    ))
}

/// Runs [`frf_study`] on the random-steer file of the case of a steady-state study held in
/// memory (its C1, C2 and their covariance; the fit file is not read).
pub fn after_cornering(
    folder: &Folder,
    vf: &VehicleFile,
    cs: &super::cornering::CorneringStudy,
    o: FrfOptions,
) -> Result<FrfStudy> {
    let path = folder.test_path(Test::PseudoRandom, &cs.case);
    let d = folder.load(vf, Test::PseudoRandom, &cs.case)?;
    frf_study(
        &cs.case,
        cs.params(1.0),
        cs.chosen().covariance_c1_c2,
        &d,
        InputFile::of(&path)?,
        o,
    )
}

/// Reads the fit file's `[vehicle]` and `[cornering]` and the random-steer file of a case,
/// and runs [`frf_study`].
pub fn run(
    folder: &Folder,
    vf: &VehicleFile,
    veh: &VehicleCase,
    o: FrfOptions,
) -> Result<FrfStudy> {
    o.check()?;
    let fit_path = folder.fit_path(&veh.case);
    let base = base_params(&fit_path, &veh.case)?;
    let c_cov = FitFile::load(&fit_path)?
        .cornering(&fit_path)?
        .covariance_c1_c2;
    let path = folder.test_path(Test::PseudoRandom, &veh.case);
    let d = folder.load(vf, Test::PseudoRandom, &veh.case)?;
    frf_study(&veh.case, base, c_cov, &d, InputFile::of(&path)?, o)
}

fn fit_file(path: &Path, case: &str) -> Result<FitFile> {
    if !path.exists() {
        return Err(Error::file(
            path,
            "fit file not found",
            format!("run `vdyn fit cornering --case {case}` first"),
        ));
    }
    FitFile::load(path)
}

/// Single-track parameters (Izz = 1) from `[vehicle]` and `[cornering]` of a fit file.
pub fn base_params(path: &Path, case: &str) -> Result<Params> {
    let f = fit_file(path, case)?;
    let v = f.vehicle(path)?;
    let c = f.cornering(path)?;
    Ok(Params {
        m: v.mass,
        a: v.a,
        b: v.b,
        c1: c.c1.value,
        c2: c.c2.value,
        izz: 1.0,
        is: v.steering_ratio,
    })
}

/// The fitted models of a case: 2-state (Izz of `[yaw_inertia]`) and with relaxation (Izz
/// and k of `[relaxation]`).
#[derive(Clone, Debug, Serialize)]
pub struct CaseModels {
    /// Case.
    pub case: String,
    /// 2-state model.
    pub rigid: Params,
    /// 4-state model's parameters.
    pub relaxed: Params,
    /// Tyre lateral stiffness k [N/m].
    pub k: f64,
    /// Upper end of the steady-state fit's a_y range [m/s²].
    pub linear_range: f64,
    /// Covariance of C1, C2 of the steady-state fit [(N/rad)²], for what their uncertainty
    /// adds to fits that hold them fixed.
    pub c_cov: [[f64; 2]; 2],
}

impl CaseModels {
    /// Both models from a fit file; a missing section names the `vdyn fit` command that
    /// writes it.
    pub fn from_fit(path: &Path, case: &str) -> Result<Self> {
        if !path.exists() {
            return Err(Error::file(path, "fit file not found", format!("run `vdyn fit cornering --case {case}` and `vdyn fit frf --case {case} --relaxation` first, or give --params FILE")));
        }
        let f = FitFile::load(path)?;
        let base = base_params(path, case)?;
        let y = f.yaw_inertia(path)?;
        let r = f.relaxation(path)?;
        let c = f.cornering(path)?;
        let mut rigid = base;
        rigid.izz = y.izz.value;
        let mut relaxed = base;
        relaxed.izz = r.izz.value;
        Ok(CaseModels {
            case: case.into(),
            rigid,
            relaxed,
            k: r.k.value,
            linear_range: c.ay_range[1],
            c_cov: c.covariance_c1_c2,
        })
    }

    /// The 2-state model.
    pub fn rigid_model(&self) -> Model {
        Model::Rigid(self.rigid)
    }
    /// The relaxation model.
    pub fn relaxed_model(&self) -> Model {
        Model::Relaxed(self.relaxed, self.k)
    }
}

/// One row of the eigenvalue table.
#[derive(Clone, Debug, Serialize)]
pub struct EigenRow {
    /// Case.
    pub case: String,
    /// With relaxation.
    pub relaxation: bool,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// Modes.
    pub modes: Vec<Mode>,
}

/// The yaw/side-slip mode of one model against speed.
#[derive(Clone, Debug, Serialize)]
pub struct EigenCurve {
    /// Case.
    pub case: String,
    /// With relaxation.
    pub relaxation: bool,
    /// Speeds [km/h].
    pub speeds_kmh: Vec<f64>,
    /// The yaw mode at each speed.
    pub yaw_mode: Vec<Mode>,
    /// Critical speed within the sweep: the first speed with an unstable mode [km/h].
    pub critical_kmh: Option<f64>,
}

/// The sweep of item 2i [km/h]: from, to, step.
pub const SWEEP_KMH: (f64, f64, f64) = (20.0, 200.0, 5.0);

/// Item 2i.
#[derive(Clone, Debug, Serialize)]
pub struct EigenStudy {
    /// Speeds of the table [km/h].
    pub speeds_kmh: Vec<f64>,
    /// Sweep of the figure [km/h]: from, to, step.
    pub sweep_kmh: (f64, f64, f64),
    /// Table rows.
    pub rows: Vec<EigenRow>,
    /// Yaw mode against speed, per case and model.
    pub curves: Vec<EigenCurve>,
}

/// The yaw/side-slip mode: the slowest mode (smallest |λ|).
pub fn yaw_mode(ms: &[Mode]) -> Option<Mode> {
    ms.iter()
        .min_by(|a, b| a.natural_frequency_hz.total_cmp(&b.natural_frequency_hz))
        .cloned()
}

/// Item 2i for the models of every case.
pub fn eigen(models: &[CaseModels], speeds_kmh: &[f64]) -> Result<EigenStudy> {
    if speeds_kmh.is_empty() || speeds_kmh.iter().any(|s| !(s.is_finite() && *s > 0.0)) {
        return Err(Error::input(
            "--speeds",
            "speeds must be positive",
            "e.g. --speeds 50,100,150",
        ));
    }
    let (s0, s1, ds) = SWEEP_KMH;
    let n = ((s1 - s0) / ds).round() as usize;
    let sweep: Vec<f64> = (0..=n).map(|i| s0 + i as f64 * ds).collect();
    let mut rows = Vec::new();
    let mut curves = Vec::new();
    for m in models {
        for relax in [false, true] {
            let modes_at = |kmh: f64| {
                let u = kmh / 3.6;
                if relax {
                    m.relaxed.state_space_relaxed(u, m.k).modes()
                } else {
                    m.rigid.state_space(u).modes()
                }
            };
            for &s in speeds_kmh {
                rows.push(EigenRow {
                    case: m.case.clone(),
                    relaxation: relax,
                    speed_kmh: s,
                    modes: modes_at(s),
                });
            }
            let all: Vec<Vec<Mode>> = sweep.iter().map(|s| modes_at(*s)).collect();
            let critical_kmh = all
                .iter()
                .position(|ms| ms.iter().any(|x| x.re > 0.0))
                .map(|i| sweep[i]);
            curves.push(EigenCurve {
                case: m.case.clone(),
                relaxation: relax,
                speeds_kmh: sweep.clone(),
                yaw_mode: all.iter().filter_map(|ms| yaw_mode(ms)).collect(),
                critical_kmh,
            });
        }
    }
    Ok(EigenStudy {
        speeds_kmh: speeds_kmh.to_vec(),
        sweep_kmh: SWEEP_KMH,
        rows,
        curves,
    })
}

/// The yaw mode of a table row.
pub fn row_yaw_mode(r: &EigenRow) -> Option<Mode> {
    yaw_mode(&r.modes)
}
