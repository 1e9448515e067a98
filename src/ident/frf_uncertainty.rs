//! The intervals of the FRF fits' Izz and k beyond the noise-only one: a jackknife over the
//! Welch segments (leave one segment out, re-estimate H1, refit) and the propagation of the
//! covariance of the held C1, C2 by central-difference refits (step 1e-3 of each), combined
//! by [`Uncertain::new`].
//!
//! **Model form: the steering amplitude.** The relaxation fit holds the small-signal C1, C2,
//! the tangent at α = 0. A random-steer test drives the tyres over a range of α where a
//! characteristic that bends from the start (smooth Magic-Formula tyres, lateral load
//! transfer) has an equivalent-linear stiffness below the tangent, and the held tangent then
//! pushes Izz up and k down (on the proving ground's smooth_car, noise-free: Izz +1.4% /
//! +1.8%, k −2.0% / −0.7%; docs/frf_bias.md). The same fit with C1, C2 free
//! ([`frf::joint_fit`]) finds that equivalent-linear C_i,eq, an Izz without the shift, and
//! relaxation lengths σ_i = C_i,eq/k_eq; the tangent's k follows as
//! k_t = k_eq (C1 + C2)/(C1,eq + C2,eq). The shifts Δ = Izz_eq − Izz and k_t − k
//! ([`AmplitudeShift`], as ratios) enter the default intervals as one more standard deviation,
//! √(s² + s_C² + Δ²), named "amplitude model form": it is an uncertainty of which C1, C2
//! the fit should hold, so [`Uncertain::propagated_std`] carries it beside s_C.
//!
//! The roll models' Izz and k get the same noise-only and propagated intervals
//! ([`roll_uncertainties`]; no jackknife: each roll refit takes several starts).
//!
//! The C1, C2 a dynamic fit holds travel with it as [`HeldStiffness`]: their values, their
//! covariance (what the propagation takes) and where they came from ([`CSource`]).
//!
//! **Joint distribution** ([`Joint`]): what the numbers derived from a fit (eigenvalues,
//! response times) draw from. The held C1, C2 and the fitted parameters θ share one
//! covariance: with Σ_C the covariance of C1, C2 and g_i = ∂θ_i/∂(C1, C2) the sensitivity
//! of the refits,
//! - cov(θ_i, C) = g_i Σ_C (a fit that holds C moves θ with it to keep the measured response);
//! - cov(θ_i, θ_j) = B_ij + g_i Σ_C g_jᵀ, with B the covariance of the parameters' own
//!   interval (noise-only Jacobian covariance widened for the window's bin correlation, or
//!   the jackknife's where that is wider, as [`Uncertain::new`] chooses);
//! - the C1, C2 of the data behind θ are independent of the steady-state runs behind C.
//!
//! It is written as standard deviations and a correlation matrix, the form a fit file keeps.

use crate::error::Result;
use crate::ident::frf::{self, FrfData, FrfResult};
use crate::ident::{Interval, Uncertain};
use crate::model::single_track::Params;
use serde::{Deserialize, Serialize};

/// Which axle cornering stiffnesses C1, C2 a dynamic fit (FRF, time domain) and the models
/// it feeds hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CSource {
    /// The small-signal tangent of the steady-state runs ([`crate::ident::small_signal`]).
    SmallSignal,
    /// The linear-range secant of the steady-state fit (exercise 2c).
    Secant,
}

/// The C1, C2 [N/rad] a dynamic fit holds, with their default 95% intervals, their
/// covariance [(N/rad)²] (propagated into the fitted parameters) and their source.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeldStiffness {
    /// Where C1, C2 come from.
    pub source: CSource,
    /// Front axle C1 [N/rad].
    #[serde(rename = "c1_n_per_rad")]
    pub c1: Interval,
    /// Rear axle C2 [N/rad].
    #[serde(rename = "c2_n_per_rad")]
    pub c2: Interval,
    /// Covariance of (C1, C2) [(N/rad)²].
    #[serde(rename = "covariance_c1_c2_n2_per_rad2")]
    pub covariance_c1_c2: [[f64; 2]; 2],
}

impl HeldStiffness {
    /// `p` with these C1, C2.
    pub fn apply(&self, mut p: Params) -> Params {
        p.c1 = self.c1.value;
        p.c2 = self.c2.value;
        p
    }
}

/// The key names of the held C1, C2 in a [`Joint`] (those of [`HeldStiffness`]).
pub const JOINT_C: [&str; 2] = ["c1_n_per_rad", "c2_n_per_rad"];

/// The joint distribution of the held C1, C2 and a fit's parameters (see the module doc),
/// for the draws of what is derived from them. A parameter the joint does not list is held
/// at its estimate by the draws.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Joint {
    /// The parameters, named by their keys in the fit file: [`JOINT_C`], then the fitted
    /// ones (e.g. "izz_kgm2", "k_n_per_m", "k_phi_nm_per_rad").
    pub parameters: Vec<String>,
    /// Standard deviation of each parameter, in the unit of its key: for a fitted parameter
    /// the half-width of its 95% interval over 1.96 (so that normal draws reproduce the
    /// interval, its Student-t quantile included); a positive fitted parameter is drawn
    /// log-normal with log-scale standard deviation std_dev/value.
    pub std_dev: Vec<f64>,
    /// Correlation matrix in the order of `parameters` (symmetric, unit diagonal).
    pub correlation: Vec<Vec<f64>>,
}

/// Two-sided 95% normal quantile.
const Z_975: f64 = 1.959_963_984_540_054;

impl Joint {
    /// From the covariance `cov` of `parameters`, with each standard deviation multiplied by
    /// `widen[i]` ≥ 1 (the Student-t quantile over 1.96 of the parameter's interval; 1 for C)
    /// and the covariances kept: the correlation is cov_ij/(s_i s_j) of the widened s, so
    /// that draws reproduce the covariances (the widening enlarges each parameter's own
    /// variance only, which keeps the matrix positive semi-definite).
    pub fn from_covariance(parameters: &[&str], cov: &[Vec<f64>], widen: &[f64]) -> Joint {
        let sd: Vec<f64> = (0..cov.len())
            .map(|i| cov[i][i].max(0.0).sqrt() * widen[i].max(1.0))
            .collect();
        let correlation = (0..cov.len())
            .map(|i| {
                (0..cov.len())
                    .map(|j| {
                        if i == j {
                            1.0
                        } else if sd[i] > 0.0 && sd[j] > 0.0 {
                            (cov[i][j] / (sd[i] * sd[j])).clamp(-1.0, 1.0)
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        Joint {
            parameters: parameters.iter().map(|s| s.to_string()).collect(),
            std_dev: sd,
            correlation,
        }
    }

    /// The covariance the draws reproduce: s_i s_j ρ_ij.
    pub fn covariance(&self) -> Vec<Vec<f64>> {
        let s = &self.std_dev;
        (0..s.len())
            .map(|i| {
                (0..s.len())
                    .map(|j| s[i] * s[j] * self.correlation[i][j])
                    .collect()
            })
            .collect()
    }

    /// The index of parameter `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.parameters.iter().position(|p| p == name)
    }

    /// The correlation of parameters `a` and `b` (0 when either is not listed).
    pub fn rho(&self, a: &str, b: &str) -> f64 {
        match (self.index(a), self.index(b)) {
            (Some(i), Some(j)) => self.correlation[i][j],
            _ => 0.0,
        }
    }

    /// The lower Cholesky factor L (L Lᵀ = correlation) of a positive semi-definite
    /// correlation matrix; a column whose pivot is ≤ 1e-12 (a parameter the others fix)
    /// is zero below its diagonal. `None` when the matrix is not positive semi-definite
    /// (a pivot below −1e-9).
    pub fn cholesky(&self) -> Option<Vec<Vec<f64>>> {
        let c = &self.correlation;
        let n = c.len();
        let mut l = vec![vec![0.0; n]; n];
        for j in 0..n {
            let d = c[j][j] - (0..j).map(|k| l[j][k] * l[j][k]).sum::<f64>();
            if d < -1e-9 {
                return None;
            }
            let ljj = d.max(0.0).sqrt();
            l[j][j] = ljj;
            for i in j + 1..n {
                let s = c[i][j] - (0..j).map(|k| l[i][k] * l[j][k]).sum::<f64>();
                l[i][j] = if ljj > 1e-6 { s / ljj } else { 0.0 };
            }
        }
        Some(l)
    }

    /// A problem with the joint read from key `key` of `src`, for the error message: sizes,
    /// names (each once, from `allowed`), finite non-negative standard deviations, a
    /// symmetric correlation matrix with unit diagonal and entries in [−1, 1], positive
    /// semi-definite. `None` when it is sound.
    pub fn problem(&self, allowed: &[&str]) -> Option<String> {
        let n = self.parameters.len();
        if self.std_dev.len() != n || self.correlation.len() != n {
            return Some(format!(
                "{n} parameters but {} std_dev and {} correlation rows",
                self.std_dev.len(),
                self.correlation.len()
            ));
        }
        for (i, p) in self.parameters.iter().enumerate() {
            if !allowed.contains(&p.as_str()) {
                return Some(format!("parameter \"{p}\" is none of {allowed:?}"));
            }
            if self.parameters[..i].contains(p) {
                return Some(format!("parameter \"{p}\" is listed twice"));
            }
        }
        if let Some(s) = self.std_dev.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
            return Some(format!("std_dev {s} must be a finite number ≥ 0"));
        }
        for i in 0..n {
            if self.correlation[i].len() != n {
                return Some(format!(
                    "correlation row {} has {} entries, not {n}",
                    i + 1,
                    self.correlation[i].len()
                ));
            }
            for j in 0..n {
                let (a, b) = (self.correlation[i][j], self.correlation[j][i]);
                let diag = i == j && (a - 1.0).abs() > 1e-9;
                if !(a.is_finite() && a.abs() <= 1.0 + 1e-12) || (a - b).abs() > 1e-9 || diag {
                    return Some(format!(
                        "correlation[{i}][{j}] = {a} (a correlation matrix is symmetric, 1 on the diagonal, within [-1, 1])"
                    ));
                }
            }
        }
        self.cholesky()
            .is_none()
            .then(|| "the correlation matrix is not positive semi-definite".to_string())
    }
}

/// The covariance of the held C1, C2 (covariance `c_cov`) and fitted parameters with
/// sensitivities `g` to C1, C2 and own covariance `own` (see the module doc), C1, C2 first.
pub fn joint_covariance(c_cov: [[f64; 2]; 2], g: &[[f64; 2]], own: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = 2 + g.len();
    let mut cov = vec![vec![0.0; n]; n];
    let gs = |gi: [f64; 2], b: usize| gi[0] * c_cov[0][b] + gi[1] * c_cov[1][b];
    for (row, c) in cov.iter_mut().zip(c_cov) {
        row[..2].copy_from_slice(&c);
    }
    for (i, gi) in g.iter().enumerate() {
        let with_c = [gs(*gi, 0), gs(*gi, 1)];
        cov[2 + i][..2].copy_from_slice(&with_c);
        for (b, w) in with_c.iter().enumerate() {
            cov[b][2 + i] = *w;
        }
        for (j, gj) in g.iter().enumerate() {
            cov[2 + i][2 + j] = own[i][j] + gs(*gi, 0) * gj[0] + gs(*gi, 1) * gj[1];
        }
    }
    cov
}

/// The widening of a standard deviation so that ±1.96 of it spans the 95% interval `iv`
/// (log scale, [`Uncertain::positive`]) of a parameter with raw total standard deviation
/// `sd`: 1 when either is not positive.
fn widen_to(iv: &Interval, sd: f64) -> f64 {
    let h = iv.value * (iv.ci95[1] / iv.value).ln() / Z_975;
    if h.is_finite() && h > 0.0 && sd > 0.0 {
        h / sd
    } else {
        1.0
    }
}

/// The intervals of the FRF fits' Izz and k ([`uncertainties`]) and their joint
/// distributions with the held C1, C2.
#[derive(Clone, Debug)]
pub struct FrfUncertainties {
    /// Izz of the 2-state fit.
    pub izz: Uncertain,
    /// Izz of the relaxation fit.
    pub izz_relaxed: Uncertain,
    /// k of the relaxation fit.
    pub k: Uncertain,
    /// C1, C2, Izz of the 2-state fit.
    pub joint_rigid: Joint,
    /// C1, C2, Izz, k of the relaxation fit.
    pub joint_relaxed: Joint,
    /// The amplitude model-form shift that widens the relaxation fit's Izz and k.
    pub amplitude: AmplitudeShift,
}

/// The model-form check of the steering amplitude (module docs): the relaxation fit with
/// C1, C2 free beside the one holding them.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AmplitudeShift {
    /// Equivalent-linear C1, C2 at the test's amplitude over the held ones [-].
    pub c_ratio: [f64; 2],
    /// Izz of the fit with C1, C2 free over the held fit's [-].
    pub izz_ratio: f64,
    /// The tangent's k from that fit, k_eq (C1 + C2)/(C1,eq + C2,eq), over the held fit's
    /// [-].
    pub k_ratio: f64,
}

impl std::fmt::Display for AmplitudeShift {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "with C1, C2 fitted too, they come out {:.3} and {:.3} of the held values (the equivalent-linear stiffness at this test's steering amplitude), Izz {:+.2}% and k {:+.2}%; this model-form shift is part of the default intervals of Izz and k",
            self.c_ratio[0],
            self.c_ratio[1],
            100.0 * (self.izz_ratio - 1.0),
            100.0 * (self.k_ratio - 1.0)
        )
    }
}

impl AmplitudeShift {
    /// Fits C1, C2 free from the held fit's (Izz, k) `r0` and compares.
    fn of(
        d: &FrfData,
        base: Params,
        u: f64,
        idx: &[usize],
        r0: &[f64],
        what: &str,
    ) -> Result<Self> {
        let j = frf::joint_fit(d, base, u, idx, [r0[0], r0[1]], what)?;
        let k_t = j[1] * (base.c1 + base.c2) / (j[2] + j[3]);
        Ok(AmplitudeShift {
            c_ratio: [j[2] / base.c1, j[3] / base.c2],
            izz_ratio: j[0] / r0[0],
            k_ratio: k_t / r0[1],
        })
    }
}

/// Izz (2-state), Izz and k (relaxation) with their noise-only, jackknife and propagated
/// intervals (the relaxation fit's widened by the amplitude model-form shift), and their
/// joint distributions with the held C1, C2.
pub fn uncertainties(
    r: &FrfResult,
    seg: &crate::signal::SegmentSpectra,
    base: Params,
    c_cov: [[f64; 2]; 2],
    u: f64,
    what: &str,
) -> Result<FrfUncertainties> {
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
    let g = c_sensitivity(base, |b| {
        let y = frf::refit(&data, b, u, idx, &y0, false, what)?;
        let v = frf::refit(&data, b, u, idx, &r0, true, what)?;
        Ok([y[0], v[0], v[1]])
    })?;
    let prop = |q: usize| propagated_std(g[q], c_cov);
    let shift = AmplitudeShift::of(&data, base, u, idx, &r0, what)?;
    let with_shift = |q: usize, d: f64| prop(q).hypot(d);
    // Noise-only: the Jacobian covariance, widened for the window's bin correlation.
    let enbw = crate::signal::HANN_ENBW_BINS.sqrt();
    let dof = |np: usize| ((r.n_eff - np as f64).floor() as usize).max(1);
    let noise = |fit: &crate::ident::lsq::FitResult, q: usize| fit.estimates[q].std_err * enbw;
    let izz = Uncertain::new("Izz", y0[0], noise(&r.yaw, 0), dof(1), &jy, prop(0)).positive();
    let named = |mut u: Uncertain| {
        u.default_kind.push_str(" + amplitude model form");
        u
    };
    let izz_relaxed = named(
        Uncertain::new(
            "Izz (relaxation)",
            r0[0],
            noise(&r.relax, 0),
            dof(2),
            &jri,
            with_shift(1, (shift.izz_ratio - 1.0) * r0[0]),
        )
        .positive(),
    );
    let k = named(
        Uncertain::new(
            "k",
            r0[1],
            noise(&r.relax, 1),
            dof(2),
            &jrk,
            with_shift(2, (shift.k_ratio - 1.0) * r0[1]),
        )
        .positive(),
    );
    // The own (not propagated) standard deviations, as Uncertain::new takes them, and the
    // correlation of Izz and k from the source that gives k's.
    let own_sd = |n: f64, jack: &[f64]| n.max(crate::ident::jackknife_std(jack));
    let (si, sk) = (
        own_sd(noise(&r.relax, 0), &jri),
        own_sd(noise(&r.relax, 1), &jrk),
    );
    let rho = if crate::ident::jackknife_std(&jrk) > noise(&r.relax, 1) {
        jackknife_correlation(&jri, &jrk)
    } else {
        r.relax.correlation[0][1]
    };
    let sy = own_sd(noise(&r.yaw, 0), &jy);
    let cov_r = joint_covariance(c_cov, &g[..1], &[vec![sy * sy]]);
    let cov_x = joint_covariance(
        c_cov,
        &g[1..],
        &[vec![si * si, rho * si * sk], vec![rho * si * sk, sk * sk]],
    );
    let w = |iv: &Uncertain, cov: &Vec<Vec<f64>>, i: usize| {
        widen_to(&iv.default, cov[i][i].max(0.0).sqrt())
    };
    let joint_rigid = Joint::from_covariance(
        &[JOINT_C[0], JOINT_C[1], "izz_kgm2"],
        &cov_r,
        &[1.0, 1.0, w(&izz, &cov_r, 2)],
    );
    let joint_relaxed = Joint::from_covariance(
        &[JOINT_C[0], JOINT_C[1], "izz_kgm2", "k_n_per_m"],
        &cov_x,
        &[1.0, 1.0, w(&izz_relaxed, &cov_x, 2), w(&k, &cov_x, 3)],
    );
    Ok(FrfUncertainties {
        izz,
        izz_relaxed,
        k,
        joint_rigid,
        joint_relaxed,
        amplitude: shift,
    })
}

/// The correlation of two jackknife series (leave-one-out estimates of two parameters);
/// 0 when either does not vary.
fn jackknife_correlation(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    if n < 2 {
        return 0.0;
    }
    let (ma, mb) = (
        a[..n].iter().sum::<f64>() / n as f64,
        b[..n].iter().sum::<f64>() / n as f64,
    );
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for i in 0..n {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma).powi(2);
        sbb += (b[i] - mb).powi(2);
    }
    let d = (saa * sbb).sqrt();
    if d > 0.0 {
        (sab / d).clamp(-1.0, 1.0)
    } else {
        0.0
    }
}

/// The fit-file keys of the roll fits' parameters, by their names in the fit.
pub const ROLL_KEYS: [(&str, &str); 5] = [
    ("Izz", "izz_kgm2"),
    ("k", "k_n_per_m"),
    ("K_phi", "k_phi_nm_per_rad"),
    ("D_phi", "d_phi_nms_per_rad"),
    ("e1", "e1_n_per_rad"),
];

/// Izz (and, with relaxation, k) of the roll-model fit `fit` with the intervals of the other
/// FRF models: the noise-only one (Jacobian covariance, widened for the Hann window's bin
/// correlation) and the covariance `c_cov` of the held C1, C2 propagated by central-difference
/// refits of the roll model at C ± h (step 1e-3 of each), started from its estimate; and the
/// joint distribution of C1, C2 with every free parameter of the fit (Izz, k, K_φ, D_φ, e1),
/// from the same refits.
#[allow(clippy::too_many_arguments)]
pub fn roll_uncertainties(
    d: &FrfData,
    r: &FrfResult,
    fit: &crate::ident::frf_roll::RollFit,
    base: Params,
    given: crate::model::single_track_roll::RollGiven,
    c_cov: [[f64; 2]; 2],
    u: f64,
    what: &str,
) -> Result<(Uncertain, Option<Uncertain>, Joint)> {
    let relax = fit.relaxation;
    let est = &fit.fit.estimates;
    let (izz0, k0) = (est[0].value, if relax { est[1].value } else { 1.0 });
    let nested = [izz0, k0];
    let g5 = c_sensitivity(base, |b| {
        let f = crate::ident::frf_roll::fit_roll(
            d,
            &r.band_idx,
            b,
            given,
            u,
            relax,
            crate::ident::frf_roll::WarmStart {
                nested: &nested[..if relax { 2 } else { 1 }],
                roll: Some(fit),
            },
            what,
        )?;
        // By name: a refit that fixes e1 where this fit frees it moves nothing.
        let mut v = [0.0; 5];
        for (q, e) in est.iter().enumerate().take(5) {
            let refit = f.fit.estimates.iter().find(|x| x.name == e.name);
            v[q] = refit.map_or(e.value, |x| x.value);
        }
        Ok(v)
    })?;
    let np = est.len().min(5);
    let g = &g5[..np];
    let prop = |q: usize| propagated_std(g[q], c_cov);
    let enbw2 = crate::signal::HANN_ENBW_BINS;
    let enbw = enbw2.sqrt();
    let dof = ((r.n_eff - est.len() as f64).floor() as usize).max(1);
    let one = |q: usize, name: &str| {
        Uncertain::new(name, est[q].value, est[q].std_err * enbw, dof, &[], prop(q)).positive()
    };
    let own: Vec<Vec<f64>> = (0..np)
        .map(|i| (0..np).map(|j| fit.fit.covariance[i][j] * enbw2).collect())
        .collect();
    let names: Vec<&str> = JOINT_C
        .iter()
        .copied()
        .chain(est.iter().take(np).map(|e| {
            ROLL_KEYS
                .iter()
                .find(|(n, _)| *n == e.name)
                .map_or("unknown", |(_, k)| *k)
        }))
        .collect();
    let t = crate::stats::t_quantile_975(dof) / Z_975;
    let widen: Vec<f64> = (0..2 + np).map(|i| if i < 2 { 1.0 } else { t }).collect();
    let joint = Joint::from_covariance(&names, &joint_covariance(c_cov, g, &own), &widen);
    Ok((
        one(0, "Izz (roll model)"),
        relax.then(|| one(1, "k (roll model)")),
        joint,
    ))
}

/// d(p)/d(C1, C2) of the parameters `refit` returns, by central differences (steps of 1e-3 of
/// C1 and C2) of refits on the same data.
fn c_sensitivity<const N: usize>(
    base: Params,
    refit: impl Fn(Params) -> Result<[f64; N]>,
) -> Result<[[f64; 2]; N]> {
    let mut g = [[0.0; 2]; N];
    for c in 0..2 {
        let h = 1e-3 * if c == 0 { base.c1 } else { base.c2 };
        let at = |sign: f64| {
            let mut b = base;
            if c == 0 {
                b.c1 += sign * h;
            } else {
                b.c2 += sign * h;
            }
            refit(b)
        };
        let (p, m) = (at(1.0)?, at(-1.0)?);
        for (q, row) in g.iter_mut().enumerate() {
            row[c] = (p[q] - m[q]) / (2.0 * h);
        }
    }
    Ok(g)
}

/// The standard deviation a parameter with sensitivity `g` = dp/d(C1, C2) inherits from the
/// C1, C2 covariance: √(gᵀ Σ g).
fn propagated_std(g: [f64; 2], c_cov: [[f64; 2]; 2]) -> f64 {
    let mut v = 0.0;
    for a in 0..2 {
        for b in 0..2 {
            v += g[a] * c_cov[a][b] * g[b];
        }
    }
    v.max(0.0).sqrt()
}
