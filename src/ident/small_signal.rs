//! Small-signal axle cornering stiffness from the steady-state circular test, whatever the
//! tyre family (beyond the exercise; the tangent at α = 0 that a small-amplitude FRF sees).
//!
//! Why: a full-range characteristic ([`crate::ident::axle`]) decides the tangent by its own
//! shape. The brush axle's secant falls linearly from α = 0 (an |α|·α term), a smooth odd
//! characteristic (Magic-Formula tyres with load transfer) only quadratically, so on smooth
//! tyres the brush tangent comes out high, and a free slip-angle offset trades against it.
//! Fitting F against a noisy α (errors in the regressor) biases a slope low. This module
//! instead fits the *compliance* near the origin, with the residuals in α, where the noise is.
//!
//! Per axle i and run j, with the run means of the axle force and slip angle (single- or
//! two-track kinematics, below; sensor offsets of the cornering fit removed):
//!
//! ```text
//!   α_j = α0 + F_j / C + p3 F_j³ + e_j          (cubic; the linear form drops p3)
//!   min Σ_j (e_j / σ_j)²                          (weighted linear least squares)
//!   C = 1 / (∂α/∂F at F = 0) = 1 / s,   s the coefficient of F
//! ```
//!
//! α0 absorbs what is left of the slip-angle offsets (and, as α0 − F0/C, an accelerometer
//! bias F0); the characteristic is odd, so there is no even term.
//!
//! **Within-run noise σ_j.** Each sample of run j gives e(t) = α(t) − s0·F(t) with s0 the
//! compliance of the linear-range cornering fit (item 2c); σ_j = sd(e(t))/√n_j. Its
//! variance holds the slip-angle noise and, through s0, the force noise (the effective-
//! variance treatment of errors in both variables); the driver's corrections, which move α
//! and F together along the characteristic, cancel to first order.
//!
//! **Window rule.** The runs are taken in order of |F|. The window starts with the lowest
//! [`MIN_RUNS`] runs and widens run by run while the χ² test of the cubic fit's residuals
//! against σ_j passes: P(χ²_{n−3} > Σ (e_j/σ_j)²) > [`CHI2_P_MIN`], and never beyond the runs
//! with |a_y| ≤ [`WINDOW_AY_MAX`] (the conventional linear range, 0.4 g: beyond it a cubic
//! is no longer a truncation of a tyre curve, and with run means noisy to 1-2% of the lowest
//! run's α the test has too little power to see that). The chosen window is the widest one
//! reached without a failure (a window beyond a failed one is never taken). When the
//! smallest window already fails, it is used, its covariance is scaled by the reduced χ²,
//! and [`SmallSignalFit::rule_held`] is false.
//!
//! **Two-track kinematics ([`TwoTrack`], vehicle.toml's `[geometry]`).** On a circle of
//! radius R = u/r the wheels of one axle do not share a slip angle: with parallel steering
//! the outer front tyre runs at about (β + a/R)·t_f/R more slip than the inner one (≈ l t_f/R²
//! at low speed), and the lateral load transfer makes it the stiffer one too. Single-track
//! kinematics read the product as a stiffer front axle, by ε·(ΔFz/Fz0)·δα/(2ᾱ) ≈
//! ε λ_f h l (β + a/R) C1 / (m_f b g R) (1-2% on a 40 m circle; the rear's δα ∝ β − b/R is
//! nearly zero). With the geometry given, each sample's slips and forces are (ISO 8855: y
//! to the left, r > 0 and a_y > 0 in a left turn, whose inner wheels are the left ones;
//! v = u tan β at the CG; the left wheel steers δ + A t_f δ²/(2l), the right one
//! δ − A t_f δ²/(2l), A the Ackermann fraction):
//!
//! ```text
//!   α_FL,FR = δ ± A t_f δ²/(2l) − atan((v + a r)/(u ∓ r t_f/2))
//!   α_RL,RR = −atan((v − b r)/(u ∓ r t_r/2))
//!   Fz_FL,FR = Fz0_f + m v r h/(2l) ∓ k_f a_y,   Fz_RL,RR = Fz0_r − m v r h/(2l) ∓ k_r a_y
//!   α_i = ½ Σ_w (1 + ε (Fz_w − Fz0_i)/Fz0_i) α_w              (the equivalent axle slip)
//!   F1 = (m_f a_y + (t_f/2l) sin δ (F_FR − F_FL)) / cos δ,  F2 = m_r a_y − (t_f/2l) sin δ (F_FR − F_FL)
//! ```
//!
//! with Fz0_i = m_i g/2 the static tyre load, the per-tyre lateral load transfer k_i a_y [N] ([`TwoTrack::transfer_from_roll`] or
//! [`TwoTrack::transfer_from_share`]), the steady-state deceleration along the body axis
//! a_x = −v r moving load forward, ε = (Fz/C)·∂C/∂Fz the tyres' load sensitivity, F_FR − F_FL =
//! C1·½(w_R α_FR − w_L α_FL) from the linear-range C1 (the front pair's yaw moment), and F1
//! in the wheel frame. Linear in ε·ΔFz: a tyre of stiffness C0(1 + ε ΔFz/Fz0) gives the axle
//! force 2 C0 α_i exactly, so C of the fit is the axle's stiffness at its static load, 2 C0;
//! what is left (the curvature of C(Fz), the yaw moment of the rear pair, the drive force)
//! is of second order in a_y and goes into p3. Without the table the single-track slips
//! α1 = δ − β − a r/u, α2 = −β + b r/u and F1 = m_f a_y, F2 = m_r a_y are used, and
//! the study layer (`study::axle`) states the bias bound and adds it to the model form.
//!
//! **Interval.** The nominal standard error σ_nom is the delta-method one of s,
//! σ_nom(C) = σ(s)/s², with the covariance (XᵀWX)⁻¹ scaled by max(1, χ²/dof). The model-form
//! spread is the RMS deviation from C of the admissible alternatives: the cubic fit on the
//! two adjacent smaller windows (those of at least [`MIN_RUNS`] runs) and the linear form on
//! the widest window (≥ [`MIN_RUNS_LINEAR`] runs) where it passes the same χ² test. The
//! default interval is C ± z·√(σ_nom² + σ_mf²), z = 1.96 (the noise is known from thousands of
//! samples per run, not estimated from the residuals), and
//! [`SmallSignalFit::model_form_share`] = σ_mf²/(σ_nom² + σ_mf²) says how much of it is
//! model form.

use crate::error::{Error, Result};
use crate::ident::Interval;
use crate::measurement::HandlingData;
use crate::units::G;
use nalgebra::{DMatrix, DVector};
use serde::Serialize;
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// Fewest runs of a cubic window (three parameters, three degrees of freedom).
pub const MIN_RUNS: usize = 6;
/// Largest |a_y| of a window's runs [m/s²] (0.4 g).
pub const WINDOW_AY_MAX: f64 = 4.0;
/// Fewest runs of a linear alternative (two parameters).
pub const MIN_RUNS_LINEAR: usize = 4;
/// A window is admissible while its χ² test's p-value exceeds this.
pub const CHI2_P_MIN: f64 = 0.05;
/// Floor of σ_j for noise-free records [rad].
pub const SIGMA_FLOOR: f64 = 1e-9;
/// Normal 97.5% quantile of the default interval.
pub const Z_975: f64 = 1.959_963_985;

/// One run of one axle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Point {
    /// Run index.
    pub run: usize,
    /// Mean lateral acceleration of the run [m/s²] (signed with the turn).
    pub ay: f64,
    /// Mean axle lateral force [N] (Fy > 0 for α > 0).
    pub force: f64,
    /// Mean axle slip angle [rad].
    pub alpha: f64,
    /// Standard deviation of the run's mean α residual from the within-run noise [rad].
    pub sigma: f64,
    /// Covariance of this run's mean α residual with the other axle's [rad²].
    pub cov_other: f64,
}

/// The two-track kinematics and load transfer of [`points`] (vehicle.toml's `[geometry]`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TwoTrack {
    /// Track widths t_f, t_r [m].
    pub track: [f64; 2],
    /// CG height h above the ground [m] (the longitudinal load transfer).
    pub cg_height: f64,
    /// Lateral load transfer per tyre and unit a_y, front and rear, k_f, k_r
    /// [N/(m/s²)]: the outer tyre gains k a_y, the inner loses it.
    pub transfer: [f64; 2],
    /// Ackermann fraction A of the steering [-]: 0 parallel, 1 full Ackermann.
    pub ackermann: f64,
    /// Load sensitivity ε = (Fz/C)·∂C/∂Fz of the tyres' cornering stiffness at the static
    /// load [-].
    pub load_sensitivity: f64,
    /// Standard uncertainty of ε [-] (0 when vehicle.toml gives it).
    pub load_sensitivity_std: f64,
}

impl TwoTrack {
    /// k_f, k_r from the front share λ_f of the total lateral load transfer m a_y h of a
    /// car of mass `m` [kg] with CG height `h` [m] on tracks `track` [m]: k = λ m h / t.
    pub fn transfer_from_share(m: f64, h: f64, share: f64, track: [f64; 2]) -> [f64; 2] {
        [share * m * h / track[0], (1.0 - share) * m * h / track[1]]
    }

    /// k_f, k_r of a car of mass `m` [kg], CG to axles `a`, `b` [m], CG height `h` [m] with
    /// roll stiffnesses `k` [N m/rad] and roll-centre heights `rc` [m] front and rear, all of
    /// the mass sprung: roll arm h' = h − (rc_f b + rc_r a)/l, roll gradient
    /// φ/a_y = m h'/(K_f + K_r − m g h'), and k_i = (K_i φ/a_y + m_i rc_i)/t_i with the axle
    /// masses m_f = m b/l, m_r = m a/l. None when the roll is unstable (K_f + K_r ≤ m g h').
    pub fn transfer_from_roll(
        m: f64,
        ab: [f64; 2],
        h: f64,
        k: [f64; 2],
        rc: [f64; 2],
        track: [f64; 2],
    ) -> Option<[f64; 2]> {
        let [a, b] = ab;
        let l = a + b;
        let arm = h - (rc[0] * b + rc[1] * a) / l;
        let net = k[0] + k[1] - m * G * arm;
        if net <= 0.0 || !net.is_finite() {
            return None;
        }
        let gradient = m * arm / net;
        Some([
            (k[0] * gradient + m * b / l * rc[0]) / track[0],
            (k[1] * gradient + m * a / l * rc[1]) / track[1],
        ])
    }
}

/// Geometry and sensor offsets for [`points`].
#[derive(Clone, Copy, Debug)]
pub struct Geometry {
    /// Mass [kg].
    pub m: f64,
    /// CG to front axle [m].
    pub a: f64,
    /// CG to rear axle [m].
    pub b: f64,
    /// Steering ratio i_s [-].
    pub is: f64,
    /// Steering-wheel offset [rad] and side-slip offset [rad] to remove.
    pub offsets: (f64, f64),
    /// Starting compliances 1/C1, 1/C2 [rad/N] (the linear-range fit's) for σ_j.
    pub compliance0: [f64; 2],
    /// The two-track kinematics, or None for the single-track ones.
    pub two_track: Option<TwoTrack>,
}

/// Axle slip angles α1, α2 [rad] and axle forces F1, F2 [N] of one sample: u [m/s],
/// δ the front wheel angle [rad], β [rad], r [rad/s], a_y [m/s²], offsets removed.
pub fn axle_sample(g: &Geometry, u: f64, delta: f64, beta: f64, r: f64, ay: f64) -> [[f64; 2]; 2] {
    let l = g.a + g.b;
    let (m1, m2) = (g.m * g.b / l, g.m * g.a / l);
    let Some(k) = g.two_track else {
        return [
            [delta - beta - g.a * r / u, -beta + g.b * r / u],
            [m1 * ay, m2 * ay],
        ];
    };
    let [tf, tr] = k.track;
    let v = u * beta.tan();
    let toe = k.ackermann * tf * delta * delta / (2.0 * l);
    // Wheel slips left, right (left is the inner side in a left turn, r > 0).
    let front = [
        delta + toe - ((v + g.a * r) / (u - r * tf / 2.0)).atan(),
        delta - toe - ((v + g.a * r) / (u + r * tf / 2.0)).atan(),
    ];
    let rear = [
        -((v - g.b * r) / (u - r * tr / 2.0)).atan(),
        -((v - g.b * r) / (u + r * tr / 2.0)).atan(),
    ];
    // Static tyre loads and the load changes: longitudinal m (−a_x) h / (2l) with the
    // steady-state a_x = −v r onto the front, lateral k a_y onto the right (outer) side.
    let fz0 = [m1 * G / 2.0, m2 * G / 2.0];
    let long = g.m * v * r * k.cg_height / (2.0 * l);
    let weight = |i: usize, side: f64| {
        let dz = if i == 0 { long } else { -long } + side * k.transfer[i] * ay;
        1.0 + k.load_sensitivity * dz / fz0[i]
    };
    let eq = |i: usize, w: [f64; 2]| {
        let wl = weight(i, -1.0);
        let wr = weight(i, 1.0);
        (0.5 * (wl * w[0] + wr * w[1]), 0.5 * (wr * w[1] - wl * w[0]))
    };
    let (a1, d1) = eq(0, front);
    let (a2, _) = eq(1, rear);
    // The front pair's yaw moment (t_f/2) sin δ (F_L − F_R), F_R − F_L = C1 d1 from the
    // linear-range C1, moves force between the axles; F1 is taken in the wheel frame.
    let mz = tf / (2.0 * l) * delta.sin() * d1 / g.compliance0[0];
    [[a1, a2], [(m1 * ay + mz) / delta.cos(), m2 * ay - mz]]
}

fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

fn cov(x: &[f64], y: &[f64]) -> f64 {
    let (mx, my) = (mean(x), mean(y));
    x.iter()
        .zip(y)
        .map(|(a, b)| (a - mx) * (b - my))
        .sum::<f64>()
        / (x.len() as f64 - 1.0).max(1.0)
}

/// The run points of both axles from the steady-state samples (runs with index ≥ 1 and at
/// least two samples).
pub fn points(d: &HandlingData, g: Geometry) -> Result<[Vec<Point>; 2]> {
    let (run, beta) = match (&d.run, &d.beta) {
        (Some(r), Some(b)) => (r, b),
        _ => {
            return Err(Error::file(
                &d.path,
                "no 'run' or 'beta' channel",
                "the small-signal stiffness needs the steady-state runs and the side slip",
            ))
        }
    };
    let mut ids: Vec<usize> = run
        .iter()
        .filter(|v| **v >= 0.5)
        .map(|v| v.round() as usize)
        .collect();
    ids.sort_unstable();
    ids.dedup();
    let mut out = [Vec::new(), Vec::new()];
    for k in ids {
        let idx: Vec<usize> = (0..d.len())
            .filter(|&i| run[i].round() as usize == k)
            .collect();
        if idx.len() < 2 {
            continue;
        }
        let n = idx.len() as f64;
        let mut al = [Vec::new(), Vec::new()];
        let mut fo = [Vec::new(), Vec::new()];
        for &i in &idx {
            let u = d.vx[i].max(0.5);
            let delta = (d.delta_s[i] - g.offsets.0) / g.is;
            let b = beta[i] - g.offsets.1;
            let [alpha, force] = axle_sample(&g, u, delta, b, d.r[i], d.ay[i]);
            for x in 0..2 {
                al[x].push(alpha[x]);
                fo[x].push(force[x]);
            }
        }
        let e: Vec<Vec<f64>> = (0..2)
            .map(|x| {
                al[x]
                    .iter()
                    .zip(&fo[x])
                    .map(|(a, f)| a - g.compliance0[x] * f)
                    .collect()
            })
            .collect();
        let c12 = cov(&e[0], &e[1]) / n;
        let ay = mean(&idx.iter().map(|&i| d.ay[i]).collect::<Vec<_>>());
        for x in 0..2 {
            out[x].push(Point {
                run: k,
                ay,
                force: mean(&fo[x]),
                alpha: mean(&al[x]),
                sigma: (cov(&e[x], &e[x]) / n).sqrt().max(SIGMA_FLOOR),
                cov_other: c12,
            });
        }
    }
    Ok(out)
}

/// One weighted least-squares fit of α(F) over a window.
#[derive(Clone, Debug, Serialize)]
pub struct WindowFit {
    /// Runs in the window (the lowest |F| first).
    pub runs: usize,
    /// Largest |a_y| of the window [m/s²].
    pub max_abs_ay: f64,
    /// With the cubic term.
    pub cubic: bool,
    /// α0 [rad].
    pub alpha0: f64,
    /// Tangent stiffness C = 1/s [N/rad].
    pub tangent: f64,
    /// p3 [rad/N³] (0 for the linear form).
    pub p3: f64,
    /// Nominal standard error of C [N/rad] (delta method, scaled by max(1, χ²/dof)).
    pub std_err: f64,
    /// Σ (e_j/σ_j)².
    pub chi2: f64,
    /// Degrees of freedom n − parameters.
    pub dof: usize,
    /// P(χ²_dof > chi2).
    pub p_value: f64,
    /// Run index and gain ∂s/∂α_j of the slope (for the covariance of the two axles).
    #[serde(skip)]
    pub gains: Vec<(usize, f64)>,
}

impl WindowFit {
    /// True when the χ² test passes ([`CHI2_P_MIN`]).
    pub fn admissible(&self) -> bool {
        self.p_value > CHI2_P_MIN
    }
}

/// Upper tail P(χ²_dof > x).
pub fn chi2_sf(x: f64, dof: usize) -> f64 {
    if dof == 0 || !x.is_finite() {
        return f64::NAN;
    }
    ChiSquared::new(dof as f64)
        .map(|d| d.sf(x.max(0.0)))
        .unwrap_or(f64::NAN)
}

/// Weighted least squares of α = α0 + s F (+ p3 F³) over `pts` (None: too few points, a
/// singular design or a non-positive slope).
pub fn fit_window(pts: &[Point], cubic: bool) -> Option<WindowFit> {
    let np = if cubic { 3 } else { 2 };
    let n = pts.len();
    if n <= np {
        return None;
    }
    // Scaled regressor x = F/F_ref keeps the design well conditioned.
    let fref = pts.iter().map(|p| p.force.abs()).fold(0.0, f64::max);
    if fref <= 0.0 || pts.iter().any(|p| p.sigma <= 0.0 || !p.sigma.is_finite()) {
        return None;
    }
    let mut x = DMatrix::zeros(n, np);
    let mut y = DVector::zeros(n);
    for (j, p) in pts.iter().enumerate() {
        let w = 1.0 / p.sigma;
        let xi = p.force / fref;
        x[(j, 0)] = w;
        x[(j, 1)] = w * xi;
        if cubic {
            x[(j, 2)] = w * xi.powi(3);
        }
        y[j] = w * p.alpha;
    }
    let xtx = x.transpose() * &x;
    let inv = xtx.try_inverse()?;
    let h = &inv * x.transpose();
    let beta = &h * &y;
    let r = &y - &x * &beta;
    let chi2 = r.norm_squared();
    let dof = n - np;
    let scale = (chi2 / dof as f64).max(1.0);
    let s = beta[1] / fref;
    if s <= 0.0 || !s.is_finite() {
        return None;
    }
    let var_s = inv[(1, 1)] * scale / (fref * fref);
    let gains = pts
        .iter()
        .enumerate()
        .map(|(j, p)| (p.run, h[(1, j)] / p.sigma / fref))
        .collect();
    Some(WindowFit {
        runs: n,
        max_abs_ay: pts.iter().map(|p| p.ay.abs()).fold(0.0, f64::max),
        cubic,
        alpha0: beta[0],
        tangent: 1.0 / s,
        p3: if cubic { beta[2] / fref.powi(3) } else { 0.0 },
        std_err: var_s.sqrt() / (s * s),
        chi2,
        dof,
        p_value: chi2_sf(chi2, dof),
        gains,
    })
}

/// What an alternative of the model-form spread is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AlternativeKind {
    /// The cubic form on an adjacent smaller admissible window.
    SmallerWindow,
    /// The linear form on the widest window where it passes the χ² test.
    Linear,
}

/// One alternative estimate of the tangent.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Alternative {
    /// Which.
    pub kind: AlternativeKind,
    /// Runs of its window.
    pub runs: usize,
    /// Its tangent [N/rad].
    pub tangent: f64,
}

/// The small-signal stiffness of one axle.
#[derive(Clone, Debug, Serialize)]
pub struct SmallSignalFit {
    /// C [N/rad] with the default 95% interval (nominal and model form).
    pub stiffness: Interval,
    /// Whether that interval determines C ([`crate::stats::Determination`]'s one rule).
    pub determination: crate::stats::Determination,
    /// The chosen window's cubic fit.
    pub chosen: WindowFit,
    /// Every cubic window tried, from [`MIN_RUNS`] runs up to the first that fails (or all).
    pub windows: Vec<WindowFit>,
    /// The alternatives of the model-form spread.
    pub alternatives: Vec<Alternative>,
    /// Nominal standard error σ_nom [N/rad].
    pub nominal_std: f64,
    /// Model-form standard deviation σ_mf [N/rad].
    pub model_form_std: f64,
    /// σ_mf² / (σ_nom² + σ_mf²): the share of the interval's variance that is model form.
    pub model_form_share: f64,
    /// False when even the smallest window fails the χ² test (the within-run noise
    /// understates the scatter between runs; the covariance was scaled by the reduced χ²).
    pub rule_held: bool,
}

impl SmallSignalFit {
    /// Adds a further model-form standard deviation `extra` [N/rad], independent of the
    /// alternatives' spread, to σ_mf, the interval and the model-form share.
    pub fn add_model_form(&mut self, extra: f64) {
        self.model_form_std = self.model_form_std.hypot(extra);
        let total = self.nominal_std.hypot(self.model_form_std);
        let c = self.stiffness.value;
        self.stiffness.ci95 = crate::stats::log_scale_ci(c, Z_975 * total);
        self.model_form_share = if total > 0.0 {
            (self.model_form_std / total).powi(2)
        } else {
            0.0
        };
    }
}

/// The window rule over points sorted by |F|: the index of the chosen window in the
/// returned list of cubic fits (every window from [`MIN_RUNS`] runs on until the first
/// failure, the failing one included, or up to |a_y| = [`WINDOW_AY_MAX`]).
pub fn window_rule(sorted: &[Point]) -> (Vec<WindowFit>, Option<usize>) {
    let sorted = &sorted[..widest(sorted)];
    let mut fits = Vec::new();
    let mut chosen = None;
    for k in MIN_RUNS..=sorted.len() {
        let Some(f) = fit_window(&sorted[..k], true) else {
            continue;
        };
        let ok = f.admissible();
        fits.push(f);
        if ok {
            chosen = Some(fits.len() - 1);
        } else {
            break;
        }
    }
    (fits, chosen)
}

/// Runs a window may hold: those with |a_y| ≤ [`WINDOW_AY_MAX`], at least [`MIN_RUNS`].
fn widest(sorted: &[Point]) -> usize {
    sorted
        .iter()
        .filter(|p| p.ay.abs() <= WINDOW_AY_MAX + 1e-9)
        .count()
        .max(MIN_RUNS)
        .min(sorted.len())
}

/// The small-signal stiffness of one axle from its run points (`what` names the file).
pub fn estimate(pts: &[Point], what: &str) -> Result<SmallSignalFit> {
    let mut sorted = pts.to_vec();
    sorted.sort_by(|x, y| x.force.abs().total_cmp(&y.force.abs()));
    let (windows, chosen) = window_rule(&sorted);
    let (idx, rule_held) = match chosen {
        Some(i) => (i, true),
        None if !windows.is_empty() => (0, false),
        None => {
            return Err(Error::input(
                what,
                format!(
                    "the small-signal stiffness needs at least {MIN_RUNS} steady-state runs with a rising characteristic ({} given)",
                    pts.len()
                ),
                "add steady-state runs at low lateral acceleration",
            ))
        }
    };
    let best = windows[idx].clone();
    let mut alternatives: Vec<Alternative> = windows[idx.saturating_sub(2)..idx]
        .iter()
        .map(|w| Alternative {
            kind: AlternativeKind::SmallerWindow,
            runs: w.runs,
            tangent: w.tangent,
        })
        .collect();
    let mut linear = None;
    for k in MIN_RUNS_LINEAR..=widest(&sorted) {
        match fit_window(&sorted[..k], false) {
            Some(f) if f.admissible() => linear = Some(f),
            _ => break,
        }
    }
    if let Some(f) = linear {
        alternatives.push(Alternative {
            kind: AlternativeKind::Linear,
            runs: f.runs,
            tangent: f.tangent,
        });
    }
    let c = best.tangent;
    let mf = if alternatives.is_empty() {
        0.0
    } else {
        (alternatives
            .iter()
            .map(|a| (a.tangent - c).powi(2))
            .sum::<f64>()
            / alternatives.len() as f64)
            .sqrt()
    };
    let total = best.std_err.hypot(mf);
    let stiffness = Interval {
        value: c,
        ci95: crate::stats::log_scale_ci(c, Z_975 * total),
    };
    Ok(SmallSignalFit {
        determination: crate::stats::Determination::of(&stiffness),
        stiffness,
        nominal_std: best.std_err,
        model_form_std: mf,
        model_form_share: if total > 0.0 {
            (mf / total).powi(2)
        } else {
            0.0
        },
        chosen: best,
        windows,
        alternatives,
        rule_held,
    })
}

/// Covariance of the two axles' small-signal stiffnesses [(N/rad)²] through the runs they
/// share (both slip angles carry the same β): Σ_j g1_j g2_j cov_j / (s1² s2²), scaled like
/// the nominal errors. The model-form spreads are taken as independent.
pub fn cross_covariance(front: &SmallSignalFit, rear: &SmallSignalFit, pts: &[Point]) -> f64 {
    let scale = |w: &WindowFit| (w.chi2 / w.dof as f64).max(1.0).sqrt();
    let mut v = 0.0;
    for (run, g1) in &front.chosen.gains {
        if let (Some((_, g2)), Some(p)) = (
            rear.chosen.gains.iter().find(|(r, _)| r == run),
            pts.iter().find(|p| p.run == *run),
        ) {
            v += g1 * g2 * p.cov_other;
        }
    }
    let (c1, c2) = (front.chosen.tangent, rear.chosen.tangent);
    v * c1 * c1 * c2 * c2 * scale(&front.chosen) * scale(&rear.chosen)
}
