//! Yaw inertia and tyre relaxation from random-steer frequency responses (exercise 2f-2h).
//!
//! Data: the H1 estimates of δ_s → a_y and δ_s → r with their coherences γ². Residual
//! generator: the single-track model's frequency responses ([`crate::model::single_track`])
//! at the measured speed, with C1, C2 from the steady-state fit:
//!
//! ```text
//!   r = [Re, Im]( (H_meas(f) − H_model(f; p)) / σ_H(f) )   for both outputs, f in the band
//!   σ_H = |H_meas| · sqrt((1 − γ²) / (2 n_d γ²))            (random error of H1, Bendat & Piersol)
//! ```
//!
//! with n_d the number of averaged segments, γ² capped at 0.999 so that a noise-free record
//! keeps finite weights. p = Izz (2-state model) or (Izz, k) (with relaxation, σ_i = C_i/k).
//! The band is where the coherence of both outputs is at least the threshold (0.8) within
//! 0.1-3 Hz by default.
//!
//! Beside them, the same models with a constant delay of δ_s against a_y, r are fitted
//! ([`crate::ident::frf_delay`]), so that a delay is not read as tyre relaxation.
//!
//! The nested models are compared by the F-test F = ((S₁ − S₂)/1)/(S₂/(n − 2)) on the
//! weighted residual sums S; a k at its upper bound (σ below a millimetre) means the data
//! carry no measurable tyre lag, and is reported as such.

use crate::error::{Error, Result};
use crate::ident::lsq::{self, FitResult, Problem};
use crate::ident::warning::{FrfWarning, NotRelaxationReason};
use crate::model::single_track::Params;
use crate::signal::FrfEstimate;
use crate::stats::f_test_p;
use num_complex::Complex64;
use serde::Serialize;

/// Bounds of Izz [kg m²].
pub const IZZ_BOUNDS: (f64, f64) = (50.0, 50_000.0);
/// Bounds of the axle lateral stiffness k [N/m]; the upper one means σ < 1 mm for C ≈ 1e5.
pub const K_BOUNDS: (f64, f64) = (1e4, 1e8);

/// Measured FRFs on a frequency grid.
#[derive(Clone, Debug, Serialize)]
pub struct FrfData {
    /// Frequencies [Hz].
    pub f: Vec<f64>,
    /// δ_s → a_y [(m/s²)/rad].
    #[serde(skip)]
    pub h_ay: Vec<Complex64>,
    /// δ_s → r [(rad/s)/rad].
    #[serde(skip)]
    pub h_r: Vec<Complex64>,
    /// Coherence of δ_s → a_y.
    pub coh_ay: Vec<f64>,
    /// Coherence of δ_s → r.
    pub coh_r: Vec<f64>,
    /// Segments averaged.
    pub segments: usize,
    /// δ_s → φ, when the record has a `roll` channel.
    #[serde(skip)]
    pub roll: Option<RollFrf>,
}

/// The measured δ_s → φ FRF [rad/rad] with its coherence, on the grid of [`FrfData`].
#[derive(Clone, Debug)]
pub struct RollFrf {
    /// H1 estimate.
    pub h: Vec<Complex64>,
    /// Coherence.
    pub coherence: Vec<f64>,
}

impl FrfData {
    /// From two H1 estimates on the same grid.
    pub fn from_estimates(ay: &FrfEstimate, r: &FrfEstimate) -> Self {
        FrfData {
            f: ay.f.clone(),
            h_ay: ay.h.clone(),
            h_r: r.h.clone(),
            coh_ay: ay.coherence.clone(),
            coh_r: r.coherence.clone(),
            segments: ay.segments,
            roll: None,
        }
    }

    /// From the H1 estimates of a_y, r and, when given, φ on the same grid.
    pub fn from_all(est: &[FrfEstimate]) -> Self {
        let mut d = Self::from_estimates(&est[0], &est[1]);
        d.roll = est.get(2).map(|e| RollFrf {
            h: e.h.clone(),
            coherence: e.coherence.clone(),
        });
        d
    }
}

/// Band selection.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Band {
    /// Lowest frequency [Hz].
    pub f_min: f64,
    /// Highest frequency [Hz].
    pub f_max: f64,
    /// Coherence threshold.
    pub coherence: f64,
}

impl Default for Band {
    fn default() -> Self {
        Band {
            f_min: 0.1,
            f_max: 3.0,
            coherence: 0.8,
        }
    }
}

/// Indices of the band.
pub fn band_indices(d: &FrfData, b: &Band) -> Vec<usize> {
    (0..d.f.len())
        .filter(|&i| {
            d.f[i] >= b.f_min
                && d.f[i] <= b.f_max
                && d.coh_ay[i] >= b.coherence
                && d.coh_r[i] >= b.coherence
        })
        .collect()
}

/// The FRF residual generator.
pub struct FrfProblem<'a> {
    /// Data.
    pub data: &'a FrfData,
    /// Indices used.
    pub idx: Vec<usize>,
    /// Model parameters (Izz replaced by the estimate).
    pub base: Params,
    /// Speed [m/s].
    pub u: f64,
    /// Fit k too (relaxation model).
    pub relaxation: bool,
}

impl FrfProblem<'_> {
    fn model(&self, p: &[f64], f: f64) -> (Complex64, Complex64) {
        let mut par = self.base;
        par.izz = p[0];
        par.frequency_response(self.u, self.relaxation.then(|| p[1]), f)
    }

    fn sigma(&self, h: Complex64, coh: f64) -> f64 {
        let g = coh.min(0.999);
        h.norm() * ((1.0 - g) / (2.0 * self.data.segments as f64 * g)).sqrt()
    }

    /// Model FRFs at every frequency of the data.
    pub fn curves(&self, p: &[f64]) -> (Vec<Complex64>, Vec<Complex64>) {
        self.data.f.iter().map(|&f| self.model(p, f)).unzip()
    }
}

impl Problem for FrfProblem<'_> {
    fn names(&self) -> Vec<String> {
        if self.relaxation {
            vec!["Izz".into(), "k".into()]
        } else {
            vec!["Izz".into()]
        }
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        let mut r = Vec::with_capacity(4 * self.idx.len());
        for &i in &self.idx {
            let (ma, mr) = self.model(p, self.data.f[i]);
            for (meas, model, coh) in [
                (self.data.h_ay[i], ma, self.data.coh_ay[i]),
                (self.data.h_r[i], mr, self.data.coh_r[i]),
            ] {
                let s = self.sigma(meas, coh);
                let d = (meas - model) / s;
                r.push(d.re);
                r.push(d.im);
            }
        }
        r
    }
}

/// The relaxation model's FRF residuals with C1, C2 fitted beside Izz and k:
/// p = (Izz, k, C1, C2). The C1, C2 it finds are the equivalent-linear (describing-function)
/// stiffnesses at the test's steering amplitude, which lie below the small-signal tangent
/// where the tyre characteristic bends from α = 0 (smooth Magic-Formula tyres, lateral load
/// transfer): the model-form check of [`crate::ident::frf_uncertainty`].
pub struct JointProblem<'a> {
    /// The relaxation problem whose `base` C1, C2 are replaced by p[2], p[3].
    pub inner: FrfProblem<'a>,
}

impl Problem for JointProblem<'_> {
    fn names(&self) -> Vec<String> {
        ["Izz", "k", "C1", "C2"].map(String::from).to_vec()
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        let q = FrfProblem {
            data: self.inner.data,
            idx: self.inner.idx.clone(),
            base: Params {
                c1: p[2],
                c2: p[3],
                ..self.inner.base
            },
            u: self.inner.u,
            relaxation: true,
        };
        q.residuals(&p[..2])
    }
}

/// (Izz, k, C1, C2) of the relaxation model with C1, C2 free ([`JointProblem`]), started from
/// `start` = (Izz, k) and the C1, C2 of `base`.
pub fn joint_fit(
    d: &FrfData,
    base: Params,
    u: f64,
    idx: &[usize],
    start: [f64; 2],
    what: &str,
) -> Result<[f64; 4]> {
    let prob = JointProblem {
        inner: FrfProblem {
            data: d,
            idx: idx.to_vec(),
            base,
            u,
            relaxation: true,
        },
    };
    // C1, C2 within a factor of two of the held values.
    let bounds = [
        IZZ_BOUNDS,
        K_BOUNDS,
        (0.5 * base.c1, 2.0 * base.c1),
        (0.5 * base.c2, 2.0 * base.c2),
    ];
    let v = lsq::solve(
        &prob,
        &[start[0], start[1], base.c1, base.c2],
        &bounds,
        what,
    )?
    .values();
    Ok([v[0], v[1], v[2], v[3]])
}

/// Agreement of a model with the measured FRFs over the band.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct FrfMetrics {
    /// Weighted residual sum of squares.
    pub weighted_ssr: f64,
    /// Mean |magnitude error| of δ_s → a_y [dB].
    pub mag_err_db_ay: f64,
    /// Mean |phase error| of δ_s → a_y [deg].
    pub phase_err_deg_ay: f64,
    /// Mean |magnitude error| of δ_s → r [dB].
    pub mag_err_db_r: f64,
    /// Mean |phase error| of δ_s → r [deg].
    pub phase_err_deg_r: f64,
}

/// Metrics of parameters `p` on a problem.
pub fn metrics(prob: &FrfProblem, p: &[f64]) -> FrfMetrics {
    let ssr: f64 = prob.residuals(p).iter().map(|v| v * v).sum();
    let (mut ma, mut pa, mut mr, mut pr) = (0.0, 0.0, 0.0, 0.0);
    for &i in &prob.idx {
        let (ha, hr) = prob.model(p, prob.data.f[i]);
        let db = |m: Complex64, h: Complex64| (20.0 * (m.norm() / h.norm()).log10()).abs();
        let ph = |m: Complex64, h: Complex64| (m / h).arg().to_degrees().abs();
        ma += db(prob.data.h_ay[i], ha);
        pa += ph(prob.data.h_ay[i], ha);
        mr += db(prob.data.h_r[i], hr);
        pr += ph(prob.data.h_r[i], hr);
    }
    let n = prob.idx.len().max(1) as f64;
    FrfMetrics {
        weighted_ssr: ssr,
        mag_err_db_ay: ma / n,
        phase_err_deg_ay: pa / n,
        mag_err_db_r: mr / n,
        phase_err_deg_r: pr / n,
    }
}

/// Result of both FRF fits.
#[derive(Clone, Debug, Serialize)]
pub struct FrfResult {
    /// Test speed [m/s].
    pub u: f64,
    /// Rule-of-thumb Izz = m a b [kg m²].
    pub izz_rule_of_thumb: f64,
    /// Metrics with the rule-of-thumb Izz.
    pub rule_metrics: FrfMetrics,
    /// Izz fit without relaxation.
    pub yaw: FitResult,
    /// Metrics of the Izz fit.
    pub yaw_metrics: FrfMetrics,
    /// (Izz, k) fit with relaxation.
    pub relax: FitResult,
    /// Metrics with relaxation.
    pub relax_metrics: FrfMetrics,
    /// F statistic of the nested comparison.
    pub f_statistic: f64,
    /// p-value of the F-test (small: relaxation is supported).
    pub f_test_p: f64,
    /// Relaxation lengths σ1, σ2 = C1/k, C2/k [m].
    pub sigma: [f64; 2],
    /// False when k ran to its bound: no measurable tyre lag.
    pub relaxation_supported: bool,
    /// Band used: frequencies [Hz].
    pub band_f: Vec<f64>,
    /// Indices of the band in the data's grid.
    pub band_idx: Vec<usize>,
    /// Effectively independent frequency points: the band's points over the Hann window's
    /// equivalent noise bandwidth (neighbouring bins are correlated).
    pub n_eff: f64,
    /// Reduced χ² (weighted residual over its degrees of freedom) without and with
    /// relaxation: about 1 when the model explains the data within their noise.
    pub reduced_chi2: [f64; 2],
    /// Runs test over frequency of the residual signs (smallest p of the four residual
    /// components), without and with relaxation: a small p means structured residuals.
    pub runs_test_p: [f64; 2],
    /// True when σ1 and σ2 lie in the plausible range of a passenger-car tyre and k is not at
    /// a bound.
    pub relaxation_plausible: bool,
    /// Share of the misfit beyond the noise that the relaxation model leaves of the model
    /// without it, (χ²₁ − 1)/(χ²₀ − 1) with the reduced χ² of both (0: relaxation explains
    /// the whole lag; NaN when the model without relaxation already fits within the noise).
    pub lag_share_left: f64,
    /// True when relaxation is supported but leaves structured residuals with a reduced χ²
    /// above [`CHI2_TOO_LARGE`]: a further effect adds to the tyre lag.
    pub remainder: bool,
    /// True when relaxation improves the fit significantly but the lag is not tyre
    /// relaxation: implausible relaxation lengths, k at a bound, no convergence, or a
    /// residual misfit beyond [`LAG_SHARE_MAX`] (the [`FrfWarning::NotRelaxation`] warning says which).
    pub not_relaxation: bool,
    /// True when the relaxation model explains the lag: within the noise (reduced χ² at
    /// most [`CHI2_TOO_LARGE`] or unstructured residuals), or leaving at most
    /// [`LAG_SHARE_MAX`] of the misfit beyond it.
    pub relaxation_explains: bool,
    /// The rigid and relaxation models with a constant delay of δ_s against a_y, r
    /// ([`crate::ident::frf_delay`]): the adequacy check that tells a delay from a tyre lag.
    pub delay: crate::ident::frf_delay::DelayComparison,
    /// Warnings, worded in `study::wording`.
    pub warnings: Vec<FrfWarning>,
}

/// Plausible relaxation lengths of a passenger-car tyre [m]: a few tenths of a metre up to
/// about a metre.
pub const SIGMA_PLAUSIBLE: (f64, f64) = (0.1, 1.0);
/// Reduced χ² above which a fit is said not to explain the data within their noise.
pub const CHI2_TOO_LARGE: f64 = 2.0;
/// Runs-test p below which the residuals are said to be structured.
pub const RUNS_P_STRUCTURED: f64 = 0.01;
/// Largest share of the misfit beyond the noise that relaxation may leave
/// ([`FrfResult::lag_share_left`]) and still be credited with a lag whose residuals stay
/// structured. Lags of another shape leave far more: on noise-free FRFs of the linear model
/// times a first-order lag (10-80 ms) or a second-order lag (1-8 Hz, ζ 0.3-0.7), the best
/// relaxation fit leaves 7-100% (tests/identification.rs; 7.2% for the 1 Hz second-order lag), while tyre relaxation with a
/// further small effect leaves 1-3% (a 30 Hz lag in that test; a tall car on the proving
/// ground, 1.1-1.4%).
pub const LAG_SHARE_MAX: f64 = 0.05;

/// Smallest runs-test p of the four residual components (a_y and r, real and imaginary)
/// along the band.
fn runs_p(r: &[f64]) -> f64 {
    (0..4)
        .map(|c| {
            let s: Vec<f64> = r.iter().skip(c).step_by(4).copied().collect();
            crate::stats::runs_test_p(&s)
        })
        .fold(1.0, f64::min)
}

/// Refits Izz (or Izz and k with `relaxation`) on other data of the same grid and band,
/// from `start`: the resampling and propagation refits.
pub fn refit(
    d: &FrfData,
    base: Params,
    u: f64,
    idx: &[usize],
    start: &[f64],
    relaxation: bool,
    what: &str,
) -> Result<Vec<f64>> {
    let p = FrfProblem {
        data: d,
        idx: idx.to_vec(),
        base,
        u,
        relaxation,
    };
    let bounds: Vec<(f64, f64)> = if relaxation {
        vec![IZZ_BOUNDS, K_BOUNDS]
    } else {
        vec![IZZ_BOUNDS]
    };
    Ok(lsq::solve(&p, start, &bounds, what)?.values())
}

/// Fits Izz, then (Izz, k), to measured FRFs. `base` carries m, a, b, C1, C2, i_s.
/// The indices of the fit band whose coherence passes, or an error naming the best
/// coherence found when fewer than three frequencies are left.
fn band_checked(d: &FrfData, band: &Band, what: &str) -> Result<Vec<usize>> {
    let idx = band_indices(d, band);
    if idx.len() < 3 {
        let best =
            d.f.iter()
                .zip(d.coh_ay.iter().zip(&d.coh_r))
                .filter(|(f, _)| **f >= band.f_min && **f <= band.f_max)
                .map(|(_, (a, r))| a.min(*r))
                .fold(0.0, f64::max);
        return Err(Error::input(
            what,
            format!(
                "only {} frequencies in {}-{} Hz have coherence ≥ {} (best {:.3})",
                idx.len(),
                band.f_min,
                band.f_max,
                band.coherence,
                best
            ),
            "lower --coherence, widen --f-min/--f-max, or use a longer window",
        ));
    }
    Ok(idx)
}

pub fn fit(d: &FrfData, base: Params, u: f64, band: Band, what: &str) -> Result<FrfResult> {
    let idx = band_checked(d, &band, what)?;
    let rule = base.m * base.a * base.b;
    let p1 = FrfProblem {
        data: d,
        idx: idx.clone(),
        base,
        u,
        relaxation: false,
    };
    let rule_metrics = metrics(&p1, &[rule]);
    let yaw = lsq::solve(&p1, &[rule], &[IZZ_BOUNDS], what)?;
    let yaw_metrics = metrics(&p1, &yaw.values());
    let p2 = FrfProblem {
        data: d,
        idx: idx.clone(),
        base,
        u,
        relaxation: true,
    };
    // Start k at a relaxation length of 0.4 m on the front axle.
    let k0 = base.c1 / 0.4;
    let relax = lsq::solve(&p2, &[yaw.values()[0], k0], &[IZZ_BOUNDS, K_BOUNDS], what)?;
    let rv = relax.values();
    let relax_metrics = metrics(&p2, &rv);
    let delay = crate::ident::frf_delay::compare(d, &idx, base, u, [&yaw, &relax], what)?;
    let r1 = p1.residuals(&yaw.values());
    let r2 = p2.residuals(&rv);
    let n = r2.len();
    let (s1, s2) = (yaw_metrics.weighted_ssr, relax_metrics.weighted_ssr);
    // Four residuals per frequency point; neighbouring points are correlated by the window.
    let n_eff = n as f64 / crate::signal::HANN_ENBW_BINS;
    let d2 = ((n_eff - 2.0).floor() as usize).max(1);
    let fstat = (s1 - s2) / (s2 / (n - 2) as f64) / crate::signal::HANN_ENBW_BINS;
    let p = f_test_p(fstat, 1, d2);
    let sigma = [base.c1 / rv[1], base.c2 / rv[1]];
    let runs = [runs_p(&r1), runs_p(&r2)];
    let chi2 = [yaw.s2, relax.s2];
    let plausible = relax.converged
        && !relax.estimates[1].at_bound
        && sigma
            .iter()
            .all(|s| (SIGMA_PLAUSIBLE.0..=SIGMA_PLAUSIBLE.1).contains(s));
    // The relaxation model must also explain what it is credited with. Within the noise
    // (reduced χ² at most 2 or unstructured residuals) it does; beyond, it must still remove
    // nearly all of the misfit of the model without relaxation, or the lag has another shape.
    let within_noise = !(chi2[1] > CHI2_TOO_LARGE && runs[1] < RUNS_P_STRUCTURED);
    let lag_share_left = if chi2[0] > 1.0 {
        ((chi2[1] - 1.0) / (chi2[0] - 1.0)).max(0.0)
    } else {
        f64::NAN
    };
    let explains = within_noise || lag_share_left <= LAG_SHARE_MAX;
    // Supported: a significant improvement with plausible relaxation lengths by a model that
    // explains the lag.
    let supported = plausible && explains && p < 0.05;
    let remainder = supported && !within_noise;
    let not_relaxation = p < 0.05 && !(plausible && explains);
    let mut warnings: Vec<FrfWarning> = yaw
        .warnings
        .iter()
        .map(|w| FrfWarning::YawInertia { warning: w.clone() })
        .collect();
    warnings.extend(
        relax
            .warnings
            .iter()
            .map(|w| FrfWarning::Relaxation { warning: w.clone() }),
    );
    let k_at_bound = relax.estimates[1].at_bound;
    if not_relaxation {
        let reason = if !relax.converged {
            NotRelaxationReason::NotConverged
        } else if !explains {
            NotRelaxationReason::Unexplained {
                reduced_chi2: chi2[1],
                lag_share_left,
                lag_share_max: LAG_SHARE_MAX,
            }
        } else {
            NotRelaxationReason::ImplausibleSigma {
                sigma,
                k_at_bound,
                plausible: [SIGMA_PLAUSIBLE.0, SIGMA_PLAUSIBLE.1],
            }
        };
        warnings.push(FrfWarning::NotRelaxation { reason });
    } else if remainder {
        warnings.push(FrfWarning::Remainder {
            lag_share_left,
            reduced_chi2: chi2,
        });
    } else if !supported {
        warnings.push(FrfWarning::NotSupported {
            sigma1: sigma[0],
            k_at_bound,
            p,
        });
    }
    for (relaxation, c, rp) in [(false, chi2[0], runs[0]), (true, chi2[1], runs[1])] {
        if c > CHI2_TOO_LARGE {
            warnings.push(FrfWarning::ChiSquareTooLarge {
                relaxation,
                reduced_chi2: c,
            });
        }
        if rp < RUNS_P_STRUCTURED {
            warnings.push(FrfWarning::StructuredResiduals {
                relaxation,
                runs_p: rp,
            });
        }
    }
    Ok(FrfResult {
        u,
        izz_rule_of_thumb: rule,
        rule_metrics,
        yaw,
        yaw_metrics,
        sigma,
        relax,
        relax_metrics,
        f_statistic: fstat,
        f_test_p: p,
        relaxation_supported: supported,
        band_f: idx.iter().map(|&i| d.f[i]).collect(),
        band_idx: idx.clone(),
        n_eff,
        reduced_chi2: chi2,
        runs_test_p: runs,
        relaxation_plausible: plausible,
        lag_share_left,
        remainder,
        not_relaxation,
        relaxation_explains: explains,
        delay,
        warnings,
    })
}
