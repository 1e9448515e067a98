//! Item 2i: the eigenvalues of the fitted models against speed.
//!
//! The table lists every mode at a few speeds. The sweep follows each mode by continuity
//! over speed ([`crate::lti::track`]: the eigenvalues at each speed are assigned to the
//! previous speed's so that the squared distances in the complex plane are smallest), so a
//! curve stays on one mode where modes cross or a pair turns real. A real eigenvalue σ is
//! listed as real: f_n = |σ|/2π and no damping ratio (the [`Mode`] convention ζ = ±1 is
//! kept in the numbers, and the figure draws real stretches apart). The yaw/side-slip mode
//! is the branch that is the slowest oscillatory mode at the top of the sweep, followed
//! down to the lowest speed. The roll model's modes are listed when the FRF comparison
//! selected a roll model, with the roll mode the branch nearest in natural frequency to
//! √((K_φ − m_s g h)/I_xx)/2π at the top of the sweep.
//!
//! Every mode of the table's 2-state and relaxation models carries a 95% interval of its
//! natural frequency, damping ratio and real part, by sampling ([`mode_intervals`]): the
//! held C1, C2 and the fitted Izz, k drawn jointly from the fit file's `[yaw_inertia.joint]`
//! and `[relaxation.joint]` ([`CaseModels::drawn`]: C1, C2 normal, Izz, k log-normal; the
//! covariance of Izz, k with C1, C2 is the propagation of C's interval through the fit,
//! [`crate::ident::frf_uncertainty`]). A fit file of an older vdyn without them draws Izz, k
//! independent of C1, C2 ([`EigenStudy::drawn_independently`] names those cases). The roll
//! model's rows get intervals the same way ([`roll_mode_intervals`]), from `[roll.joint]`
//! (C1, C2, Izz, k, K_φ, D_φ, e1 jointly, [`CaseModels::drawn_roll`]); without it, none.

use super::case_models::CaseModels;
use crate::error::{Error, Result};
use crate::ident::frf_roll::FrfModel;
use crate::lti::track::{self, Point};
use crate::lti::{Mode, StateSpace};
use crate::units::kmh_to_ms;
use num_complex::Complex64;
use serde::Serialize;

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
    /// The 95% intervals of each mode of `modes`, in the same order ([`mode_intervals`]).
    pub intervals: Vec<ModeInterval>,
}

/// Draws of the parameters behind the modes' intervals. With 1000 draws the 2.5% and 97.5%
/// sample quantiles scatter by about 4% of the interval's half-width (√(p(1−p)/N)/φ(1.96)
/// standard deviations of a normal variable).
pub const DRAWS: usize = 1000;

/// The seed of the draws: the intervals regenerate bit for bit.
pub const SEED: u64 = 0x005e_ed0f_e16e;

/// A mode's 95% intervals (percentiles of [`DRAWS`] draws of the parameters).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModeInterval {
    /// Natural frequency |λ|/2π [Hz].
    pub natural_frequency_hz: [f64; 2],
    /// Damping ratio −Re λ/|λ| [-]; a draw in which the mode is real counts with the real
    /// root's convention ζ = ±1.
    pub damping_ratio: [f64; 2],
    /// Real part of the eigenvalue [1/s].
    pub re: [f64; 2],
    /// Imaginary part of the eigenvalue, ≥ 0 [rad/s].
    pub im: [f64; 2],
    /// Share of the draws in which the mode is a complex pair [-].
    pub oscillatory_share: f64,
}

/// The 95% intervals of the modes `at` of a model, from draws `draws` of the same model's
/// modes: each draw's mode nearest in the complex plane (Im λ ≥ 0) to each mode of `at`.
fn intervals_of(at: &[Mode], draws: &[Vec<Mode>]) -> Vec<ModeInterval> {
    at.iter()
        .map(|m| {
            let mut fs = Vec::with_capacity(draws.len());
            let mut zs = Vec::with_capacity(draws.len());
            let mut res = Vec::with_capacity(draws.len());
            let mut ims = Vec::with_capacity(draws.len());
            let mut osc = 0usize;
            for d in draws {
                let dist = |x: &Mode| (x.re - m.re).hypot(x.im - m.im);
                if let Some(x) = d.iter().min_by(|a, b| dist(a).total_cmp(&dist(b))) {
                    fs.push(x.natural_frequency_hz);
                    zs.push(x.damping_ratio);
                    res.push(x.re);
                    ims.push(x.im);
                    osc += usize::from(x.oscillatory);
                }
            }
            let band = |v: &mut Vec<f64>| super::derived::percentiles95(v);
            ModeInterval {
                natural_frequency_hz: band(&mut fs),
                damping_ratio: band(&mut zs),
                re: band(&mut res),
                im: band(&mut ims),
                oscillatory_share: osc as f64 / fs.len().max(1) as f64,
            }
        })
        .collect()
}

/// The 95% intervals of the modes of case `m`'s 2-state (`relax` false) or relaxation model
/// at `kmh`, by sampling the parameters ([`CaseModels::drawn`]): percentiles of each mode's natural
/// frequency, damping ratio and real part over the draws.
///
/// Sampling rather than the delta method: near the speed where the yaw pair of an
/// understeering car turns into two real roots, f_n and ζ are not differentiable in the
/// parameters (ζ is capped at 1, a pair splits), and the draws carry that switch into the
/// interval; where both apply they agree (tests/derived.rs). The sampling costs about
/// [`DRAWS`] eigenvalue decompositions of a 2×2 or 4×4 matrix per row.
pub fn mode_intervals(m: &CaseModels, relax: bool, kmh: f64) -> Vec<ModeInterval> {
    mode_intervals_with(
        m,
        relax,
        kmh,
        &super::derived::standard_normals(DRAWS, SEED),
    )
}

fn mode_intervals_with(
    m: &CaseModels,
    relax: bool,
    kmh: f64,
    draws: &[[f64; 4]],
) -> Vec<ModeInterval> {
    let u = kmh_to_ms(kmh);
    let at = if relax {
        m.relaxed.state_space_relaxed(u, m.k).modes()
    } else {
        m.rigid.state_space(u).modes()
    };
    let sampled: Vec<Vec<Mode>> = draws
        .iter()
        .map(|z| {
            let d = m.drawn(&z[..]);
            if relax {
                d.relaxed.state_space_relaxed(u, d.k).modes()
            } else {
                d.rigid.state_space(u).modes()
            }
        })
        .collect();
    intervals_of(&at, &sampled)
}

/// The modes of one model against speed, each followed by continuity.
#[derive(Clone, Debug, Serialize)]
pub struct EigenCurve {
    /// Case.
    pub case: String,
    /// Which model: rigid, relaxation, roll or roll+relaxation.
    pub model: FrfModel,
    /// With relaxation.
    pub relaxation: bool,
    /// Speeds [km/h].
    pub speeds_kmh: Vec<f64>,
    /// The yaw/side-slip mode at each speed, on one tracked branch.
    pub yaw_mode: Vec<Mode>,
    /// The roll mode at each speed, on one tracked branch (roll models only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roll_mode: Option<Vec<Mode>>,
    /// Every tracked branch: one mode per speed, `None` where the branch holds the
    /// conjugate of another branch's pair (each pair is listed once).
    pub branches: Vec<Vec<Option<Mode>>>,
    /// Critical speed within the sweep: the first speed with an unstable mode [km/h].
    pub critical_kmh: Option<f64>,
}

/// The [`Mode`] of a tracked point with Im λ ≥ 0 (the conjugate's mode for Im λ < 0).
pub fn mode_of(p: &Point) -> Mode {
    let l = match *p {
        Point::Real(s) => Complex64::new(s, 0.0),
        Point::Oscillatory { lambda, .. } => Complex64::new(lambda.re, lambda.im.abs()),
    };
    let wn = l.norm();
    let oscillatory = matches!(p, Point::Oscillatory { .. });
    Mode {
        re: l.re,
        im: l.im,
        natural_frequency_hz: wn / (2.0 * std::f64::consts::PI),
        damping_ratio: if wn > 0.0 { -l.re / wn } else { 0.0 },
        damped_frequency_hz: l.im / (2.0 * std::f64::consts::PI),
        oscillatory,
    }
}

/// Every eigenvalue of `ss` (both members of each pair).
fn eigenvalues(ss: &StateSpace) -> Vec<Complex64> {
    ss.a.complex_eigenvalues().iter().copied().collect()
}

/// The modes of the systems `ss` (one per speed of `speeds_kmh`) tracked by continuity:
/// every branch, the yaw/side-slip branch, the branch nearest `f_roll_hz` at the top speed
/// (when given) and the critical speed.
fn tracked(
    case: &str,
    model: FrfModel,
    speeds_kmh: &[f64],
    ss: &[StateSpace],
    f_roll_hz: Option<f64>,
) -> EigenCurve {
    let eig: Vec<Vec<Complex64>> = ss.iter().map(eigenvalues).collect();
    let critical_kmh = eig
        .iter()
        .position(|e| e.iter().any(|l| l.re > 0.0))
        .map(|i| speeds_kmh[i]);
    let branches = track::track(&eig).unwrap_or_default();
    let last = speeds_kmh.len().saturating_sub(1);
    let shown = |p: &Point| match p {
        Point::Real(_) => true,
        Point::Oscillatory { lambda, .. } => lambda.im > 0.0,
    };
    let f_at_top = |b: &Vec<Point>| mode_of(&b[last]).natural_frequency_hz;
    // Yaw: the slowest branch oscillatory at the top speed (else the slowest).
    let yaw = branches.iter().filter(|b| shown(&b[last])).min_by(|a, b| {
        let key = |x: &Vec<Point>| (!matches!(x[last], Point::Oscillatory { .. }), f_at_top(x));
        key(a)
            .partial_cmp(&key(b))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let roll = f_roll_hz.and_then(|fr| {
        branches.iter().filter(|b| shown(&b[last])).min_by(|a, b| {
            (f_at_top(a) - fr)
                .abs()
                .total_cmp(&(f_at_top(b) - fr).abs())
        })
    });
    let along = |b: &Vec<Point>| b.iter().map(mode_of).collect::<Vec<Mode>>();
    EigenCurve {
        case: case.to_string(),
        model,
        relaxation: model.relaxation(),
        speeds_kmh: speeds_kmh.to_vec(),
        yaw_mode: yaw.map(along).unwrap_or_default(),
        roll_mode: roll.map(along),
        branches: branches
            .iter()
            .map(|b| {
                b.iter()
                    .map(|p| shown(p).then(|| mode_of(p)))
                    .collect::<Vec<_>>()
            })
            .filter(|b| b.iter().any(Option::is_some))
            .collect(),
        critical_kmh,
    }
}

/// The sweep of item 2i [km/h]: from, to, step. 2.5 km/h: at 20-40 km/h the relaxation
/// model's two pairs near 3 Hz change their damping by about 0.02 per km/h (0.1 per 5 km/h
/// on the bundled car), so the step keeps neighbouring points of one mode well apart from a
/// switch between modes.
pub const SWEEP_KMH: (f64, f64, f64) = (20.0, 200.0, 2.5);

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
    /// The roll models of the cases whose fit file has `[roll]`, at the table's speeds.
    pub roll_rows: Vec<RollEigenRow>,
    /// How the rows' intervals were obtained (sampling, [`mode_intervals`]).
    pub interval_method: super::derived::Method,
    /// The cases whose fit file keeps no joint distribution of Izz, k with C1, C2 (older
    /// vdyn): their draws take Izz, k independent of C1, C2.
    pub drawn_independently: Vec<String>,
    /// Draws behind them.
    pub draws: usize,
}

/// One row of the roll model's eigenvalue table.
#[derive(Clone, Debug, Serialize)]
pub struct RollEigenRow {
    /// Case.
    pub case: String,
    /// With tyre relaxation.
    pub relaxation: bool,
    /// Speed [km/h].
    pub speed_kmh: f64,
    /// Modes.
    pub modes: Vec<Mode>,
    /// The roll mode: the mode nearest the roll frequency √((K_φ − m_s g h)/I_xx)/2π.
    pub roll_mode: Option<Mode>,
    /// The 95% intervals of each mode of `modes`, in the same order ([`roll_mode_intervals`]);
    /// empty when the fit file keeps no `[roll.joint]`.
    pub intervals: Vec<ModeInterval>,
}

/// Standard normal deviates per draw of the roll model: C1, C2, Izz, k, K_φ, D_φ, e1.
pub const ROLL_DEVIATES: usize = 7;

/// The 95% intervals of the modes of case `m`'s roll model at `kmh`, from draws of its
/// parameters ([`CaseModels::drawn_roll`]); empty without a roll model or a joint.
pub fn roll_mode_intervals(m: &CaseModels, kmh: f64) -> Vec<ModeInterval> {
    roll_intervals_with(
        m,
        kmh,
        &super::derived::standard_normals::<ROLL_DEVIATES>(DRAWS, SEED),
    )
}

fn roll_intervals_with(
    m: &CaseModels,
    kmh: f64,
    draws: &[[f64; ROLL_DEVIATES]],
) -> Vec<ModeInterval> {
    let (Some(rm), Some(_)) = (m.roll.as_ref(), m.roll_joint.as_ref()) else {
        return Vec::new();
    };
    let u = kmh_to_ms(kmh);
    let sampled: Vec<Vec<Mode>> = draws
        .iter()
        .filter_map(|z| m.drawn_roll(z))
        .map(|d| d.state_space(u).modes())
        .collect();
    intervals_of(&rm.state_space(u).modes(), &sampled)
}

/// The roll mode of `ms`: nearest in natural frequency to `f_roll_hz`.
pub fn roll_mode(ms: &[Mode], f_roll_hz: f64) -> Option<Mode> {
    ms.iter()
        .min_by(|a, b| {
            (a.natural_frequency_hz - f_roll_hz)
                .abs()
                .total_cmp(&(b.natural_frequency_hz - f_roll_hz).abs())
        })
        .cloned()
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
    let sample = super::derived::standard_normals(DRAWS, SEED);
    for m in models {
        for (model, relax) in [(FrfModel::Rigid, false), (FrfModel::Relaxation, true)] {
            let system = |kmh: f64| {
                let u = kmh_to_ms(kmh);
                if relax {
                    m.relaxed.state_space_relaxed(u, m.k)
                } else {
                    m.rigid.state_space(u)
                }
            };
            for &s in speeds_kmh {
                rows.push(EigenRow {
                    case: m.case.clone(),
                    relaxation: relax,
                    speed_kmh: s,
                    modes: system(s).modes(),
                    intervals: mode_intervals_with(m, relax, s, &sample),
                });
            }
            let ss: Vec<StateSpace> = sweep.iter().map(|s| system(*s)).collect();
            curves.push(tracked(&m.case, model, &sweep, &ss, None));
        }
    }
    let mut roll_rows = Vec::new();
    let roll_sample = super::derived::standard_normals::<ROLL_DEVIATES>(DRAWS, SEED);
    for m in models {
        let Some(rm) = m.roll.as_ref().filter(|_| m.roll_chosen) else {
            continue;
        };
        let f_roll = rm.roll.roll_frequency_hz();
        for &s in speeds_kmh {
            let modes = rm.state_space(kmh_to_ms(s)).modes();
            roll_rows.push(RollEigenRow {
                case: m.case.clone(),
                relaxation: rm.k.is_some(),
                speed_kmh: s,
                roll_mode: roll_mode(&modes, f_roll),
                modes,
                intervals: roll_intervals_with(m, s, &roll_sample),
            });
        }
        let model = if rm.k.is_some() {
            FrfModel::RollRelaxation
        } else {
            FrfModel::Roll
        };
        let ss: Vec<StateSpace> = sweep
            .iter()
            .map(|s| rm.state_space(kmh_to_ms(*s)))
            .collect();
        curves.push(tracked(&m.case, model, &sweep, &ss, Some(f_roll)));
    }
    Ok(EigenStudy {
        speeds_kmh: speeds_kmh.to_vec(),
        sweep_kmh: SWEEP_KMH,
        rows,
        curves,
        roll_rows,
        interval_method: super::derived::Method::Sampling,
        drawn_independently: models
            .iter()
            .filter(|m| m.joint_rigid.is_none() || m.joint_relaxed.is_none())
            .map(|m| m.case.clone())
            .collect(),
        draws: DRAWS,
    })
}

/// The yaw mode of a table row.
pub fn row_yaw_mode(r: &EigenRow) -> Option<Mode> {
    yaw_mode(&r.modes)
}
