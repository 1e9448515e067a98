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
/// intervals, and the amplitude model-form shift that widens the relaxation fit's.
pub fn uncertainties(
    r: &FrfResult,
    seg: &crate::signal::SegmentSpectra,
    base: Params,
    c_cov: [[f64; 2]; 2],
    u: f64,
    what: &str,
) -> Result<(Uncertain, Uncertain, Uncertain, AmplitudeShift)> {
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
    let named = |mut u: Uncertain| {
        u.default_kind.push_str(" + amplitude model form");
        u
    };
    Ok((
        Uncertain::new(
            "Izz",
            y0[0],
            r.yaw.estimates[0].std_err * enbw,
            dof(1),
            &jy,
            prop(0),
        )
        .positive(),
        named(
            Uncertain::new(
                "Izz (relaxation)",
                r0[0],
                r.relax.estimates[0].std_err * enbw,
                dof(2),
                &jri,
                with_shift(1, (shift.izz_ratio - 1.0) * r0[0]),
            )
            .positive(),
        ),
        named(
            Uncertain::new(
                "k",
                r0[1],
                r.relax.estimates[1].std_err * enbw,
                dof(2),
                &jrk,
                with_shift(2, (shift.k_ratio - 1.0) * r0[1]),
            )
            .positive(),
        ),
        shift,
    ))
}

/// Izz (and, with relaxation, k) of the roll-model fit `fit` with the intervals of the other
/// FRF models: the noise-only one (Jacobian covariance, widened for the Hann window's bin
/// correlation) and the covariance `c_cov` of the held C1, C2 propagated by central-difference
/// refits of the roll model at C ± h (step 1e-3 of each), started from its estimate.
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
) -> Result<(Uncertain, Option<Uncertain>)> {
    let relax = fit.relaxation;
    let est = &fit.fit.estimates;
    let (izz0, k0) = (est[0].value, if relax { est[1].value } else { 1.0 });
    let nested = [izz0, k0];
    let g = c_sensitivity(base, |b| {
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
        let v = &f.fit.estimates;
        Ok([v[0].value, if relax { v[1].value } else { 0.0 }])
    })?;
    let prop = |q: usize| propagated_std(g[q], c_cov);
    let enbw = crate::signal::HANN_ENBW_BINS.sqrt();
    let dof = ((r.n_eff - est.len() as f64).floor() as usize).max(1);
    let one = |q: usize, name: &str| {
        Uncertain::new(name, est[q].value, est[q].std_err * enbw, dof, &[], prop(q)).positive()
    };
    Ok((
        one(0, "Izz (roll model)"),
        relax.then(|| one(1, "k (roll model)")),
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
