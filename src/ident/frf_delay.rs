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
//! delay.
//!
//! The 95% interval of d has three stated terms:
//!
//! 1. *noise*: the Jacobian covariance scaled by the reduced χ², widened by √(ENBW) for the
//!    correlation of neighbouring bins of the Hann window, with Student's t at n_eff − n_p
//!    degrees of freedom (half-width h_n), as the FRF fits' noise-only intervals;
//! 2. *frequency band*: the same model refitted on the lower and on the upper half of the
//!    band gives d_lo and d_hi; a constant delay is the same in both, so half their
//!    difference, h_b = |d_lo − d_hi|/2, is the part of d that a lag of another shape
//!    (model form within the band, the anti-alias and sampling effects that grow faster than
//!    linearly with f) moves. It is added in quadrature, h = √(h_n² + h_b²) (it holds
//!    noise too, so this errs wide);
//! 3. *model form, rigid against relaxation*: a tyre lag τ ≈ σ/u is, over a band far below
//!    u/(2πσ), nearly a delay of the other sign, so the rigid + delay model reads
//!    d − τ. The profile interval of d in the relaxation + delay model (Izz and k refitted
//!    at every fixed d, k within its bounds) takes that trade in: the d where the weighted
//!    residual rises by t²·s²·ENBW above its minimum (s² its reduced χ²; for a linear model
//!    exactly the noise-only interval);
//! 4. *model form beyond the fitted models*: a lag that none of the FRF models holds
//!    (tyres whose relaxation is shorter than the relaxation + delay fit resolves, roll, the
//!    proving ground's own tyre dynamics) is read as part of d. On records without a delay
//!    the chosen model's d lies up to 0.95 ms from zero (other_car with a carcass stiff
//!    enough for σ ≈ 0.025 m: −0.8 to −0.95 ms, about σ/u), outside its noise-only
//!    interval. The term is [`MODEL_FORM_S`], half of [`DELAY_MIN_S`] (the delay below which
//!    none is reported, for the same reason), added to the half-width as a bias bound:
//!    h = √(h_n² + h_b²) + [`MODEL_FORM_S`].
//!
//! The interval is the union of the model's own d ± h and the profile interval (term 3),
//! for both delay models.
//!
//! The quantisation of δ_s adds white noise (in the noise term) and the sampling interval
//! does not limit d (the phase slope is continuous in d); a delay that is not an integer
//! number of samples is as well determined as one that is.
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

/// The model-form term of d's interval [s] (module docs, term 4): a lag of about 1.1° at
/// 3 Hz that no fitted model holds.
pub const MODEL_FORM_S: f64 = 0.5 * DELAY_MIN_S;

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
    /// The delay d of δ_s against a_y, r [s] (> 0: δ_s late), with its 95% interval: the
    /// three terms of the module docs.
    pub delay_s: Interval,
    /// The noise-only interval of d [s] (term 1).
    pub noise_s: Interval,
    /// The frequency-band term h_b [s] (term 2).
    pub band_term_s: f64,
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

/// One delay model fitted to the bins `idx` of `d` at speed `u` [m/s], from `start`:
/// p = (Izz [kg m²], d [s]) for the rigid model, p = (Izz, k [N/rad], d) with relaxation
/// (`start.len() == 3`), the other parameters from `base`; the delay's interval from
/// `n_eff` independent bins (module docs). `what` names the fit in its errors.
pub fn fit_one(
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
    let t = t_975(n_eff, np);
    let model = if relaxation {
        FrfModel::Relaxation
    } else {
        FrfModel::Rigid
    };
    let row = row_of(&fit, model, 4 * idx.len());
    // Term 2: the same model on each half of the band, from this fit's estimate.
    let band_term_s = if idx.len() >= 2 * (np + 1) {
        let half = |ix: &[usize]| -> Result<f64> {
            let p = DelayProblem {
                inner: FrfProblem {
                    data: d,
                    idx: ix.to_vec(),
                    base,
                    u,
                    relaxation,
                },
            };
            Ok(*lsq::solve(&p, &fit.values(), &bounds, what)?
                .values()
                .last()
                .unwrap_or(&e.value))
        };
        let h = idx.len() / 2;
        0.5 * (half(&idx[..h])? - half(&idx[h..])?).abs()
    } else {
        0.0
    };
    let hw = (t * se).hypot(band_term_s) + MODEL_FORM_S;
    Ok(DelayFit {
        relaxation,
        delay_s: Interval {
            value: e.value,
            ci95: [e.value - hw, e.value + hw],
        },
        noise_s: Interval {
            value: e.value,
            ci95: [e.value - t * se, e.value + t * se],
        },
        band_term_s,
        fit,
        row,
    })
}

/// Student's t (97.5%) at n_eff − n_p degrees of freedom.
fn t_975(n_eff: f64, np: usize) -> f64 {
    crate::stats::t_quantile_975(((n_eff - np as f64).floor() as usize).max(1))
}

/// The relaxation + delay model with d held: p = (Izz, k).
struct HeldDelay<'a> {
    model: &'a DelayProblem<'a>,
    d: f64,
}

impl Problem for HeldDelay<'_> {
    fn names(&self) -> Vec<String> {
        self.model.inner.names()
    }
    fn residuals(&self, p: &[f64]) -> Vec<f64> {
        self.model.residuals(&[p[0], p[1], self.d])
    }
}

/// Term 3 (module docs): the profile interval of d in the relaxation + delay model around
/// its fit `relax`: Izz and k refitted at each held d, the ends where the weighted residual
/// exceeds its minimum by t²·s²·ENBW; stepped out from the estimate by its noise-only
/// half-width, then bisected. An end is clipped to ±[`DELAY_BOUND_S`].
fn profile_interval(
    prob: &DelayProblem,
    relax: &DelayFit,
    n_eff: f64,
    what: &str,
) -> Result<[f64; 2]> {
    let bounds = [IZZ_BOUNDS, K_BOUNDS];
    let v = relax.fit.values();
    let n = 4 * prob.inner.idx.len();
    let s2 = relax.fit.ssr / (n - 3) as f64;
    let crit = relax.fit.ssr + t_975(n_eff, 3).powi(2) * s2 * crate::signal::HANN_ENBW_BINS;
    let step0 = (relax.noise_s.ci95[1] - relax.noise_s.value).max(1e-5);
    let mut ends = [0.0; 2];
    for (end, sign) in ends.iter_mut().zip([-1.0, 1.0]) {
        let mut start = vec![v[0], v[1]];
        let ssr_at = |d: f64, start: &mut Vec<f64>| -> Result<f64> {
            let r = lsq::solve(&HeldDelay { model: prob, d }, start, &bounds, what)?;
            if r.ssr < crit {
                *start = r.values();
            }
            Ok(r.ssr)
        };
        // Step out until the residual passes the criterion.
        let (mut inside, mut outside) = (v[2], None);
        for m in 1..=64 {
            let d = (v[2] + sign * step0 * m as f64).clamp(-DELAY_BOUND_S, DELAY_BOUND_S);
            if ssr_at(d, &mut start)? > crit {
                outside = Some(d);
                break;
            }
            inside = d;
            if d.abs() >= DELAY_BOUND_S {
                break;
            }
        }
        *end = match outside {
            None => inside,
            Some(mut out) => {
                for _ in 0..12 {
                    let mid = 0.5 * (inside + out);
                    if ssr_at(mid, &mut start)? > crit {
                        out = mid;
                    } else {
                        inside = mid;
                    }
                }
                0.5 * (inside + out)
            }
        };
    }
    Ok(ends)
}

/// The union of `fit`'s own interval with the profile interval `[lo, hi]` (term 3).
fn widen(fit: &mut DelayFit, [lo, hi]: [f64; 2]) {
    let c = &mut fit.delay_s.ci95;
    *c = [c[0].min(lo), c[1].max(hi)];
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
    let mut relaxation = if second.fit.ssr < first.fit.ssr {
        second
    } else {
        first
    };
    let mut rigid = rigid;
    let model = DelayProblem {
        inner: FrfProblem {
            data: d,
            idx: idx.to_vec(),
            base,
            u,
            relaxation: true,
        },
    };
    let profile = profile_interval(&model, &relaxation, n_eff, what)?;
    widen(&mut rigid, profile);
    widen(&mut relaxation, profile);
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
