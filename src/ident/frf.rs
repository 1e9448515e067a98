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
//! The nested models are compared by the F-test F = ((S₁ − S₂)/1)/(S₂/(n − 2)) on the
//! weighted residual sums S; a k at its upper bound (σ below a millimetre) means the data
//! carry no measurable tyre lag, and is reported as such.

use crate::error::{Error, Result};
use crate::ident::lsq::{self, FitResult, Problem};
use crate::ident::stats::f_test_p;
use crate::model::single_track::{Params, AY, R};
use crate::signal::FrfEstimate;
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
        }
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
        let ss = if self.relaxation {
            par.state_space_relaxed(self.u, p[1])
        } else {
            par.state_space(self.u)
        };
        let h = ss.freq_response(f);
        (h[(AY, 0)], h[(R, 0)])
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
    /// Warnings.
    pub warnings: Vec<String>,
}

/// Fits Izz, then (Izz, k), to measured FRFs. `base` carries m, a, b, C1, C2, i_s.
pub fn fit(d: &FrfData, base: Params, u: f64, band: Band, what: &str) -> Result<FrfResult> {
    let idx = band_indices(d, &band);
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
    let n = p2.residuals(&rv).len();
    let (s1, s2) = (yaw_metrics.weighted_ssr, relax_metrics.weighted_ssr);
    let fstat = (s1 - s2) / (s2 / (n - 2) as f64);
    let p = f_test_p(fstat, 1, n - 2);
    // Supported: a significant improvement with a physical relaxation length (≥ 1 cm) that
    // did not run to the bound.
    let supported = !relax.estimates[1].at_bound && base.c1 / rv[1] >= 0.01 && p < 0.05;
    let mut warnings: Vec<String> = yaw
        .warnings
        .iter()
        .map(|w| format!("yaw inertia: {w}"))
        .collect();
    warnings.extend(relax.warnings.iter().map(|w| format!("relaxation: {w}")));
    if !supported {
        warnings.push(format!(
            "relaxation not supported by these data: k runs towards its bound (σ1 = {:.4} m) or brings no significant improvement (F-test p = {:.3}); the tyre lag is not measurable",
            base.c1 / rv[1],
            p
        ));
    }
    Ok(FrfResult {
        u,
        izz_rule_of_thumb: rule,
        rule_metrics,
        yaw,
        yaw_metrics,
        sigma: [base.c1 / rv[1], base.c2 / rv[1]],
        relax,
        relax_metrics,
        f_statistic: fstat,
        f_test_p: p,
        relaxation_supported: supported,
        band_f: idx.iter().map(|&i| d.f[i]).collect(),
        warnings,
    })
}
