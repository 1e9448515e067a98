//! A constant delay between the steering input δ_s and the responses a_y, r, estimated from
//! the random-steer FRFs, beside tyre relaxation (adequacy check of items 2f-2h).
//!
//! A channel recorded d seconds late, x_rec(t) = x(t − d), has the spectrum X·e^{−iωd}
//! (ω = 2πf). With δ_s late by d_δ and a_y, r late by d_y, the measured FRFs are the
//! vehicle's times a pure delay term of unit magnitude:
//!
//! ```text
//!   H_meas(f) = H(f; p) · e^{+iωd},   d = d_δ − d_y   [s]
//! ```
//!
//! so d > 0 means δ_s arrives late against a_y, r (a steering angle from the car's bus, the
//! usual case), d < 0 that a_y and r arrive late against δ_s. The phase error it leaves in
//! a model without it, ωd, grows linearly with frequency for ever; the lag of tyre
//! relaxation (σ_i = C_i/k, [`crate::model::single_track`]) saturates above the frequency
//! u/σ, and changes the magnitude too. The two are told apart by fitting both:
//!
//! - rigid + delay: p = (Izz, d), H of the 2-state model;
//! - relaxation + delay: p = (Izz, k, d), H of the relaxation model;
//!
//! on the residuals of [`crate::ident::frf`] (weighted [Re, Im] of H_meas − H_model on the
//! band, both outputs), so that they compare with the rigid, relaxation and roll fits on the
//! same S: by AIC ([`crate::ident::frf_roll::aic`]) and by the nested F-tests
//! ([`crate::ident::frf_roll::nested`]) of each delay model against the model without the
//! delay. The interval of d is the Jacobian covariance scaled by the reduced χ², widened by
//! √(ENBW) for the correlation of neighbouring bins of the Hann window, with Student's t at
//! n_eff − n_p degrees of freedom, as the FRF fits' noise-only intervals.
//! d is bounded to ±[`DELAY_BOUND_S`]. A delay below [`DELAY_MIN_S`] is not reported however
//! significant: it adds less than 2.2° of phase at 3 Hz, the size of the model-form misfit
//! the relaxation model leaves on the proving ground's tyres (other_car's cargo case, no
//! delay: d = 0.5 ms, significant).

use crate::error::Result;
use crate::ident::frf::{FrfData, FrfProblem, IZZ_BOUNDS, K_BOUNDS};
use crate::ident::frf_roll::{aic, nested, FrfModel, ModelRow};
use crate::ident::lsq::{self, FitResult, Problem};
use crate::ident::Interval;
use crate::model::single_track::Params;
use num_complex::Complex64;
use serde::Serialize;

/// Largest delay fitted [s]: a quarter of a second is far beyond any recording chain's.
pub const DELAY_BOUND_S: f64 = 0.25;

/// Smallest delay reported [s] (module docs).
pub const DELAY_MIN_S: f64 = 0.002;

/// The FRF residuals of a model with a delay d on its output (module docs).
pub struct DelayProblem<'a> {
    /// The FRF problem without the delay (rigid or relaxation).
    pub inner: FrfProblem<'a>,
}

impl DelayProblem<'_> {
    /// Model FRFs (a_y, r) with the delay at frequency `f` [Hz]; `p` = (Izz[, k], d).
    pub fn model(&self, p: &[f64], f: f64) -> (Complex64, Complex64) {
        let n = p.len() - 1;
        let mut par = self.inner.base;
        par.izz = p[0];
        let k = self.inner.relaxation.then(|| p[1]);
        let (a, r) = par.frequency_response(self.inner.u, k, f);
        let e = Complex64::from_polar(1.0, 2.0 * std::f64::consts::PI * f * p[n]);
        (a * e, r * e)
    }
}

impl Problem for DelayProblem<'_> {
    fn names(&self) -> Vec<String> {
        let mut v = self.inner.names();
        v.push("d".into());
        v
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        let d = self.inner.data;
        let mut out = Vec::with_capacity(4 * self.inner.idx.len());
        for &i in &self.inner.idx {
            let (ma, mr) = self.model(p, d.f[i]);
            for (meas, model, coh) in [(d.h_ay[i], ma, d.coh_ay[i]), (d.h_r[i], mr, d.coh_r[i])] {
                let s = sigma(meas, coh, d.segments);
                let e = (meas - model) / s;
                out.push(e.re);
                out.push(e.im);
            }
        }
        out
    }
}

/// The random error of H1 ([`crate::ident::frf`]).
fn sigma(h: Complex64, coh: f64, segments: usize) -> f64 {
    let g = coh.min(0.999);
    h.norm() * ((1.0 - g) / (2.0 * segments as f64 * g)).sqrt()
}

/// One delay model's fit.
#[derive(Clone, Debug, Serialize)]
pub struct DelayFit {
    /// With relaxation (Izz, k, d), else (Izz, d).
    pub relaxation: bool,
    /// The least-squares fit.
    pub fit: FitResult,
    /// The delay d of δ_s against a_y, r [s] (> 0: δ_s late), with its 95% interval.
    pub delay_s: Interval,
    /// The comparison row (same S as the other FRF models').
    pub row: ModelRow,
}

/// The delay models and their tests against the models without a delay.
#[derive(Clone, Debug, Serialize)]
pub struct DelayComparison {
    /// Rigid + delay.
    pub rigid: DelayFit,
    /// Relaxation + delay.
    pub relaxation: DelayFit,
    /// F-test p of rigid → rigid + delay.
    pub p_rigid_to_delay: f64,
    /// F-test p of relaxation → relaxation + delay.
    pub p_relaxation_to_delay: f64,
    /// F-test p of rigid + delay → relaxation + delay (relaxation beyond the delay).
    pub p_delay_to_relaxation_delay: f64,
}

impl DelayComparison {
    /// The delay model with the smaller AIC.
    pub fn best(&self) -> &DelayFit {
        if self.relaxation.row.aic < self.rigid.row.aic {
            &self.relaxation
        } else {
            &self.rigid
        }
    }
}

fn fit_one(
    d: &FrfData,
    idx: &[usize],
    base: Params,
    u: f64,
    start: &[f64],
    n_eff: f64,
    what: &str,
) -> Result<DelayFit> {
    let relaxation = start.len() == 3;
    let prob = DelayProblem {
        inner: FrfProblem {
            data: d,
            idx: idx.to_vec(),
            base,
            u,
            relaxation,
        },
    };
    let mut bounds = vec![IZZ_BOUNDS];
    if relaxation {
        bounds.push(K_BOUNDS);
    }
    bounds.push((-DELAY_BOUND_S, DELAY_BOUND_S));
    let fit = lsq::solve(&prob, start, &bounds, what)?;
    let np = start.len();
    let e = &fit.estimates[np - 1];
    let se = e.std_err * crate::signal::HANN_ENBW_BINS.sqrt();
    let dof = ((n_eff - np as f64).floor() as usize).max(1);
    let t = crate::stats::t_quantile_975(dof);
    let model = if relaxation {
        FrfModel::Relaxation
    } else {
        FrfModel::Rigid
    };
    let row = row_of(&fit, model, 4 * idx.len());
    Ok(DelayFit {
        relaxation,
        delay_s: Interval {
            value: e.value,
            ci95: [e.value - t * se, e.value + t * se],
        },
        fit,
        row,
    })
}

/// The comparison row of a fit (only what [`nested`] and the AIC use).
fn row_of(fit: &FitResult, model: FrfModel, n: usize) -> ModelRow {
    let np = fit.estimates.len();
    ModelRow {
        model,
        n_params: np,
        weighted_ssr: fit.ssr,
        reduced_chi2: fit.ssr / (n - np) as f64,
        aic: aic(fit.ssr, np),
        misfit: Vec::new(),
        misfit_rms: f64::NAN,
        converged: fit.converged,
        params: Vec::new(),
    }
}

/// Fits both delay models on band `idx`, from the fits without a delay, `no_delay` = (rigid,
/// relaxation), with d = 0, and tests each against the model it extends.
pub fn compare(
    d: &FrfData,
    idx: &[usize],
    base: Params,
    u: f64,
    no_delay: [&FitResult; 2],
    what: &str,
) -> Result<DelayComparison> {
    let n = 4 * idx.len();
    let n_eff = n as f64 / crate::signal::HANN_ENBW_BINS;
    let (y, r) = (no_delay[0].values(), no_delay[1].values());
    let rigid = fit_one(d, idx, base, u, &[y[0], 0.0], n_eff, what)?;
    // Relaxation + delay from two starts, the better kept: the relaxation fit's (Izz, k)
    // with no delay, and the rigid + delay fit's (Izz, d) with a relaxation length of
    // 0.4 m on the front axle. With a large delay the relaxation fit alone runs k to its
    // upper bound (the delay's phase is a lead it cannot give), where the first start stays.
    let rd = rigid.fit.values();
    let first = fit_one(d, idx, base, u, &[r[0], r[1], 0.0], n_eff, what)?;
    let second = fit_one(d, idx, base, u, &[rd[0], base.c1 / 0.4, rd[1]], n_eff, what)?;
    let relaxation = if second.fit.ssr < first.fit.ssr {
        second
    } else {
        first
    };
    let p_rigid_to_delay = nested(&row_of(no_delay[0], FrfModel::Rigid, n), &rigid.row, n).p;
    let p_relaxation_to_delay = nested(
        &row_of(no_delay[1], FrfModel::Relaxation, n),
        &relaxation.row,
        n,
    )
    .p;
    let p_delay_to_relaxation_delay = nested(&rigid.row, &relaxation.row, n).p;
    Ok(DelayComparison {
        rigid,
        relaxation,
        p_rigid_to_delay,
        p_relaxation_to_delay,
        p_delay_to_relaxation_delay,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Noise-free FRFs of the 2-state model of a generic car (not the bundled one's values)
    /// times e^{iωd}: the fit returns d and Izz exactly.
    #[test]
    fn a_pure_delay_on_noise_free_frfs_is_recovered() {
        let base = Params {
            m: 1500.0,
            a: 1.2,
            b: 1.5,
            c1: 9e4,
            c2: 1.1e5,
            izz: 2400.0,
            is: 16.0,
        };
        let u = 25.0;
        let f: Vec<f64> = (1..=60).map(|i| 0.05 * i as f64).collect();
        let dly = 0.03;
        let (h_ay, h_r): (Vec<_>, Vec<_>) = f
            .iter()
            .map(|&f| {
                let (a, r) = base.frequency_response(u, None, f);
                let e = Complex64::from_polar(1.0, 2.0 * std::f64::consts::PI * f * dly);
                (a * e, r * e)
            })
            .unzip();
        let data = FrfData {
            coh_ay: vec![0.99; f.len()],
            coh_r: vec![0.99; f.len()],
            f,
            h_ay,
            h_r,
            segments: 20,
            roll: None,
        };
        let idx: Vec<usize> = (0..data.f.len()).collect();
        let n_eff = 4.0 * idx.len() as f64 / crate::signal::HANN_ENBW_BINS;
        let r = fit_one(&data, &idx, base, u, &[2000.0, 0.0], n_eff, "test").unwrap();
        assert!((r.delay_s.value - dly).abs() < 1e-7, "{:?}", r.delay_s);
        assert!((r.fit.values()[0] / 2400.0 - 1.0).abs() < 1e-6);
    }
}
