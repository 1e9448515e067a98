//! Ride analysis with the half-car model (exercise 1d-1h): the flat-road and step tests, the
//! ride over a measured road, its peak/RMS table and spectra, modes, and the damper
//! optimisation. Pure functions of (model, inputs); the commands in `cli/halfcar.rs` print
//! and plot them.
//!
//! Linear runs use the exact discretisation of [`HalfCar::state_space`] (zero-order hold for
//! the step, whose jump falls on a sample; first-order hold for the measured road). The
//! unilateral-contact step (tyres cannot pull the road, F_t ≥ 0) is integrated with
//! fourth-order Runge-Kutta at a tenth of the output step, checked against a finer step in a
//! test.

use crate::error::{Error, Result};
use crate::lti::{modes_of, rk4, Hold};
use crate::model::halfcar::{out, HalfCar, NX, OUTPUTS};
use crate::signal::{self, iso2631, Welch};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

/// A simulated record: time and every output of [`OUTPUTS`].
#[derive(Clone, Debug)]
pub struct Trace {
    /// Time [s].
    pub t: Vec<f64>,
    /// Outputs, one vector per channel of [`OUTPUTS`].
    pub y: Vec<Vec<f64>>,
    /// Road heights under the front and rear tyre [m].
    pub road: [Vec<f64>; 2],
}

impl Trace {
    /// Output channel `o`.
    pub fn ch(&self, o: usize) -> &[f64] {
        &self.y[o]
    }
    fn from_rows(t: Vec<f64>, rows: Vec<Vec<f64>>, road: [Vec<f64>; 2]) -> Self {
        let no = OUTPUTS.len();
        let y = (0..no)
            .map(|o| rows.iter().map(|r| r[o]).collect())
            .collect();
        Trace { t, y, road }
    }
}

/// Equilibrium state for constant road heights `zr`.
pub fn equilibrium(car: &HalfCar, zr: [f64; 2]) -> DVector<f64> {
    let ss = car.state_space();
    let u = DVector::from_vec(vec![zr[0], zr[1], 1.0]);
    let rhs = -(&ss.b * u);
    ss.a.clone()
        .lu()
        .solve(&rhs)
        .unwrap_or_else(|| DVector::zeros(NX))
}

/// Linear simulation from `x0` with road heights per sample.
pub fn simulate_linear(
    car: &HalfCar,
    x0: &DVector<f64>,
    dt: f64,
    road: [Vec<f64>; 2],
    hold: Hold,
) -> Trace {
    let ss = car.state_space();
    let d = ss.discretise(dt, hold);
    let u: Vec<Vec<f64>> = road[0]
        .iter()
        .zip(&road[1])
        .map(|(a, b)| vec![*a, *b, 1.0])
        .collect();
    let r = d.simulate(x0, &u);
    let t = (0..u.len()).map(|k| k as f64 * dt).collect();
    Trace::from_rows(t, r.y, road)
}

/// Item 1d: flat road for `t_end` s from the undeflected geometry.
pub fn flat(car: &HalfCar, t_end: f64, dt: f64) -> Trace {
    let n = (t_end / dt).round() as usize + 1;
    simulate_linear(
        car,
        &DVector::zeros(NX),
        dt,
        [vec![0.0; n], vec![0.0; n]],
        Hold::Zero,
    )
}

/// A step test's settings (item 1e).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct StepTest {
    /// Step height [m].
    pub height: f64,
    /// Distance of the step from the front wheel's start [m].
    pub at: f64,
    /// Forward speed [m/s].
    pub speed: f64,
    /// Duration [s].
    pub duration: f64,
    /// Output step [s].
    pub dt: f64,
}

impl StepTest {
    /// Time the front (0) or rear (1) wheel reaches the step [s].
    pub fn arrival(&self, wheel: usize, wheelbase: f64) -> f64 {
        (self.at + wheel as f64 * wheelbase) / self.speed
    }
}

/// An interval of lost tyre contact.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct LiftOff {
    /// 0 front, 1 rear.
    pub wheel: usize,
    /// Start [s].
    pub from: f64,
    /// End [s].
    pub to: f64,
}

fn step_road(s: &StepTest, wheelbase: f64, t: f64) -> [f64; 2] {
    let x = s.speed * t;
    let h = |xx: f64| if xx >= s.at - 1e-12 { s.height } else { 0.0 };
    [h(x), h(x - wheelbase)]
}

/// Item 1e: the road step, linear (exact discretisation) or with unilateral tyre contact
/// (RK4 with `substeps` steps per output step). The car starts in static equilibrium.
pub fn step(
    car: &HalfCar,
    s: &StepTest,
    unilateral: bool,
    substeps: usize,
) -> (Trace, Vec<LiftOff>) {
    let l = car.p.wheelbase;
    let n = (s.duration / s.dt).round() as usize + 1;
    let times: Vec<f64> = (0..n).map(|k| k as f64 * s.dt).collect();
    let road: [Vec<f64>; 2] = [
        times.iter().map(|t| step_road(s, l, *t)[0]).collect(),
        times.iter().map(|t| step_road(s, l, *t)[1]).collect(),
    ];
    let x0 = equilibrium(car, [0.0, 0.0]);
    if !unilateral {
        return (
            simulate_linear(car, &x0, s.dt, road, Hold::Zero),
            Vec::new(),
        );
    }
    let ss = car.state_space();
    let h = s.dt / substeps as f64;
    let mut x: Vec<f64> = x0.as_slice().to_vec();
    let mut rows = Vec::with_capacity(n);
    let u_of = |zr: [f64; 2]| DVector::from_vec(vec![zr[0], zr[1], 1.0]);
    for (k, &t) in times.iter().enumerate() {
        let zr = step_road(s, l, t);
        let (_, f) = car.deriv_unilateral(&ss, &x, zr);
        let xv = DVector::from_column_slice(&x);
        let mut y: Vec<f64> = (&ss.c * &xv + &ss.d * u_of(zr)).as_slice().to_vec();
        // Contact forces clipped; accelerations of the unsprung masses follow the clipped force.
        let (dx, _) = car.deriv_unilateral(&ss, &x, zr);
        y[out::FT1] = f[0];
        y[out::FT2] = f[1];
        y[out::ACC_U1] = dx[6];
        y[out::ACC_U2] = dx[7];
        rows.push(y);
        if k + 1 < n {
            for j in 0..substeps {
                let tj = t + j as f64 * h;
                let zr = step_road(s, l, tj + 0.5 * h);
                let next = rk4(|_, xx| car.deriv_unilateral(&ss, xx, zr).0, &x, h, 1);
                x = next[1].clone();
            }
        }
    }
    let tr = Trace::from_rows(times, rows, road);
    let mut lift = Vec::new();
    for (w, o) in [(0, out::FT1), (1, out::FT2)] {
        let f = tr.ch(o);
        let mut start = None;
        for (k, v) in f.iter().enumerate() {
            if *v <= 0.0 && start.is_none() {
                start = Some(tr.t[k]);
            }
            if *v > 0.0 {
                if let Some(s0) = start.take() {
                    lift.push(LiftOff {
                        wheel: w,
                        from: s0,
                        to: tr.t[k],
                    });
                }
            }
        }
        if let Some(s0) = start {
            lift.push(LiftOff {
                wheel: w,
                from: s0,
                to: *tr.t.last().unwrap_or(&s0),
            });
        }
    }
    (tr, lift)
}

/// Linear interpolation of a profile (x ascending, uniformly spaced) at `xq`.
pub fn interp(x: &[f64], z: &[f64], xq: f64) -> f64 {
    let n = x.len();
    let dx = (x[n - 1] - x[0]) / (n - 1) as f64;
    let f = ((xq - x[0]) / dx).clamp(0.0, (n - 1) as f64);
    let i = (f.floor() as usize).min(n - 2);
    let w = f - i as f64;
    z[i] * (1.0 - w) + z[i + 1] * w
}

/// Item 1g: the ride over a measured track `z(x)` at `speed` for `length` m with output step
/// `dt`; the rear wheel starts at the profile's first point. The car starts in equilibrium
/// on the road heights under its wheels.
pub fn road_ride(
    car: &HalfCar,
    x: &[f64],
    z: &[f64],
    speed: f64,
    length: f64,
    dt: f64,
    what: &str,
) -> Result<Trace> {
    let l = car.p.wheelbase;
    let x0 = x[0] + l;
    let avail = x[x.len() - 1] - x0;
    if !(speed > 0.0 && length > 0.0 && dt > 0.0) {
        return Err(Error::input(
            what,
            "speed, length and output step must be positive",
            "check --speed and --length",
        ));
    }
    if length > avail + 1e-9 {
        return Err(Error::input(
            what,
            format!("the profile holds {avail:.1} m after the wheelbase lead-in, less than the {length} m asked for"),
            "use a shorter --length or a longer profile",
        ));
    }
    let n = (length / speed / dt).round() as usize + 1;
    let road: [Vec<f64>; 2] = [
        (0..n)
            .map(|k| interp(x, z, x0 + speed * k as f64 * dt))
            .collect(),
        (0..n)
            .map(|k| interp(x, z, x0 - l + speed * k as f64 * dt))
            .collect(),
    ];
    let xe = equilibrium(car, [road[0][0], road[1][0]]);
    Ok(simulate_linear(car, &xe, dt, road, Hold::First))
}

/// One row of the item 1g table.
#[derive(Clone, Debug, Serialize)]
pub struct StatRow {
    /// Signal.
    pub signal: String,
    /// Unit.
    pub unit: String,
    /// Peak |x| (of the dynamic part, static value removed).
    pub peak: f64,
    /// RMS.
    pub rms: f64,
    /// Peak / RMS.
    pub crest: f64,
}

/// Item 1g: peak, RMS and peak/RMS of the dynamic part of each requested signal, plus the
/// ISO 2631-1 Wk-weighted RMS of the body acceleration.
pub fn ride_table(car: &HalfCar, tr: &Trace) -> (Vec<StatRow>, f64) {
    let st = car.statics();
    let dt = tr.t[1] - tr.t[0];
    let rows = [
        (out::ACC_CG, "body CG vertical acceleration", "m/s²", 0.0),
        (out::ACC_PITCH, "body pitch acceleration", "rad/s²", 0.0),
        (out::ACC_U1, "front unsprung acceleration", "m/s²", 0.0),
        (out::ACC_U2, "rear unsprung acceleration", "m/s²", 0.0),
        (out::DEF_S1, "front suspension deflection", "m", 0.0),
        (out::DEF_S2, "rear suspension deflection", "m", 0.0),
        (
            out::FT1,
            "front dynamic tyre force",
            "N",
            st.tyre_preload_front,
        ),
        (
            out::FT2,
            "rear dynamic tyre force",
            "N",
            st.tyre_preload_rear,
        ),
    ];
    let mut table = Vec::new();
    for (o, name, unit, stat) in rows {
        let x: Vec<f64> = tr.ch(o).iter().map(|v| v - stat).collect();
        let s = signal::stats(&x);
        table.push(StatRow {
            signal: name.into(),
            unit: unit.into(),
            peak: s.peak,
            rms: s.rms,
            crest: s.crest,
        });
    }
    let aw = iso2631::weighted_rms(tr.ch(out::ACC_CG), dt);
    (table, aw)
}

/// A mode of the half car.
#[derive(Clone, Debug, Serialize)]
pub struct HalfCarMode {
    /// Name from the dominant motion.
    pub name: String,
    /// Undamped natural frequency [Hz].
    pub undamped_hz: f64,
    /// Damped natural frequency [Hz].
    pub damped_hz: f64,
    /// Damping ratio.
    pub damping_ratio: f64,
    /// Undamped mode shape (z_s [m], θ [rad], z_u1 [m], z_u2 [m]), largest entry 1.
    pub shape: [f64; 4],
}

/// Modes: undamped from M⁻¹K (symmetrised), damped from the eigenvalues of A, matched by
/// frequency.
pub fn modes(car: &HalfCar) -> Vec<HalfCarMode> {
    let ss = car.state_space();
    let a = &ss.a;
    // −M⁻¹K is the lower-left block; M is diagonal.
    let st = car.statics();
    let m = [
        st.m_s,
        car.p.pitch_inertia,
        car.p.unsprung_mass_front,
        car.p.unsprung_mass_rear,
    ];
    let mut k = DMatrix::zeros(4, 4);
    for i in 0..4 {
        for j in 0..4 {
            k[(i, j)] = -a[(4 + i, j)] * m[i];
        }
    }
    let mut s = DMatrix::zeros(4, 4);
    for i in 0..4 {
        for j in 0..4 {
            s[(i, j)] = 0.5 * (k[(i, j)] + k[(j, i)]) / (m[i] * m[j]).sqrt();
        }
    }
    let eig = s.symmetric_eigen();
    let mut und: Vec<(f64, [f64; 4])> = (0..4)
        .map(|c| {
            let w2 = eig.eigenvalues[c].max(0.0);
            let mut phi = [0.0; 4];
            for i in 0..4 {
                phi[i] = eig.eigenvectors[(i, c)] / m[i].sqrt();
            }
            // Normalise: z-like entries relative; pitch scaled by the wheelbase for naming.
            let big = phi.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
            let sign = if phi
                .iter()
                .cloned()
                .fold(0.0, |acc: f64, v| if v.abs() > acc.abs() { v } else { acc })
                < 0.0
            {
                -1.0
            } else {
                1.0
            };
            for v in &mut phi {
                *v *= sign / big;
            }
            (w2.sqrt() / (2.0 * std::f64::consts::PI), phi)
        })
        .collect();
    und.sort_by(|x, y| x.0.total_cmp(&y.0));
    let damped = modes_of(a);
    und.iter()
        .enumerate()
        .map(|(i, (f, phi))| {
            let l = car.p.wheelbase;
            let w = [
                phi[0].abs(),
                phi[1].abs() * l / 2.0,
                phi[2].abs(),
                phi[3].abs(),
            ];
            let dom = (0..4).max_by(|x, y| w[*x].total_cmp(&w[*y])).unwrap_or(0);
            let name = [
                "body bounce",
                "body pitch",
                "front wheel hop",
                "rear wheel hop",
            ][dom]
                .to_string();
            let d = damped.get(i);
            HalfCarMode {
                name,
                undamped_hz: *f,
                damped_hz: d.map_or(f64::NAN, |d| d.damped_frequency_hz),
                damping_ratio: d.map_or(f64::NAN, |d| d.damping_ratio),
                shape: *phi,
            }
        })
        .collect()
}

/// Wheelbase-filtering frequencies up to `f_max` [Hz]: heave input cancels at
/// (2k+1)·V/(2L), pitch input at k·V/L (k ≥ 1).
pub fn wheelbase_filter(speed: f64, wheelbase: f64, f_max: f64) -> (Vec<f64>, Vec<f64>) {
    let base = speed / wheelbase;
    let heave = (0..)
        .map(|k| (2 * k + 1) as f64 * base / 2.0)
        .take_while(|f| *f <= f_max)
        .collect();
    let pitch = (1..)
        .map(|k| k as f64 * base)
        .take_while(|f| *f <= f_max)
        .collect();
    (heave, pitch)
}

/// Item 1h: PSDs of CG, pitch and unsprung accelerations (Welch, Hann, 50% overlap).
pub fn spectra(tr: &Trace, nperseg: usize) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let dt = tr.t[1] - tr.t[0];
    let w = Welch::new(1.0 / dt, nperseg);
    let mut ps = Vec::new();
    let mut f = Vec::new();
    for o in [out::ACC_CG, out::ACC_PITCH, out::ACC_U1, out::ACC_U2] {
        let (ff, p) = w.psd(tr.ch(o), "half-car ride")?;
        f = ff;
        ps.push(p);
    }
    Ok((f, ps))
}

/// Comfort and road-holding of one damper setting on a road.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct DamperPoint {
    /// Front damping [N s/m].
    pub damper_front: f64,
    /// Rear damping [N s/m].
    pub damper_rear: f64,
    /// Wk-weighted RMS body acceleration [m/s²].
    pub comfort_aw: f64,
    /// Dynamic tyre-load RMS over static load, front.
    pub tyre_load_front: f64,
    /// Rear.
    pub tyre_load_rear: f64,
}

/// Evaluates a damper setting on a track.
pub fn damper_point(
    car: &HalfCar,
    d: (f64, f64),
    x: &[f64],
    z: &[f64],
    speed: f64,
    length: f64,
    dt: f64,
) -> Result<DamperPoint> {
    let mut c = car.clone();
    c.p.damper_front = d.0;
    c.p.damper_rear = d.1;
    let tr = road_ride(&c, x, z, speed, length, dt, "road")?;
    let st = c.statics();
    let rms_dyn = |o: usize, s: f64| {
        let v: Vec<f64> = tr.ch(o).iter().map(|f| f - s).collect();
        signal::stats(&v).rms / s
    };
    Ok(DamperPoint {
        damper_front: d.0,
        damper_rear: d.1,
        comfort_aw: iso2631::weighted_rms(tr.ch(out::ACC_CG), dt),
        tyre_load_front: rms_dyn(out::FT1, st.tyre_preload_front),
        tyre_load_rear: rms_dyn(out::FT2, st.tyre_preload_rear),
    })
}

/// Result of the damper optimisation.
#[derive(Clone, Debug, Serialize)]
pub struct DamperOptimum {
    /// The optimum.
    pub best: DamperPoint,
    /// The setting of halfcar.toml, for comparison.
    pub baseline: DamperPoint,
    /// Trade-off curve: both dampers scaled by 0.25-4 × the baseline.
    pub tradeoff: Vec<DamperPoint>,
    /// Cost evaluations.
    pub evaluations: u64,
    /// Tyre-load limit (dynamic RMS / static load).
    pub limit: f64,
}

struct DamperCost<'a> {
    car: &'a HalfCar,
    x: &'a [f64],
    z: &'a [f64],
    speed: f64,
    length: f64,
    dt: f64,
    limit: f64,
}

impl argmin::core::CostFunction for DamperCost<'_> {
    type Param = DVector<f64>;
    type Output = f64;
    fn cost(&self, th: &DVector<f64>) -> std::result::Result<f64, argmin::core::Error> {
        let d = (th[0].exp(), th[1].exp());
        let p = damper_point(
            self.car,
            d,
            self.x,
            self.z,
            self.speed,
            self.length,
            self.dt,
        )
        .map_err(|e| argmin::core::Error::msg(e.to_string()))?;
        let viol = (p.tyre_load_front - self.limit).max(0.0).powi(2)
            + (p.tyre_load_rear - self.limit).max(0.0).powi(2);
        Ok(p.comfort_aw + 1e3 * viol)
    }
}

/// Front/rear damping minimising the Wk-weighted body acceleration on a track, subject to
/// dynamic tyre-load RMS ≤ `limit` × static load (a quadratic penalty), by argmin's
/// Nelder-Mead in log-damping; plus the trade-off curve of scaled baseline dampers.
pub fn optimise_dampers(
    car: &HalfCar,
    x: &[f64],
    z: &[f64],
    speed: f64,
    length: f64,
    dt: f64,
    limit: f64,
) -> Result<DamperOptimum> {
    use argmin::core::{Executor, State};
    use argmin::solver::neldermead::NelderMead;
    let (c1, c2) = (car.p.damper_front, car.p.damper_rear);
    let cost = DamperCost {
        car,
        x,
        z,
        speed,
        length,
        dt,
        limit,
    };
    let simplex = vec![
        DVector::from_vec(vec![c1.ln(), c2.ln()]),
        DVector::from_vec(vec![(c1 * 1.5).ln(), c2.ln()]),
        DVector::from_vec(vec![c1.ln(), (c2 * 1.5).ln()]),
    ];
    let solver = NelderMead::new(simplex)
        .with_sd_tolerance(1e-4)
        .map_err(|e| Error::Internal(format!("argmin: {e}")))?;
    let res = Executor::new(cost, solver)
        .configure(|s| s.max_iters(80))
        .run()
        .map_err(|e| Error::Internal(format!("damper optimisation: {e}")))?;
    let th = res
        .state()
        .get_best_param()
        .cloned()
        .unwrap_or_else(|| DVector::from_vec(vec![c1.ln(), c2.ln()]));
    let evaluations = res.state().get_iter();
    let best = damper_point(car, (th[0].exp(), th[1].exp()), x, z, speed, length, dt)?;
    let baseline = damper_point(car, (c1, c2), x, z, speed, length, dt)?;
    let tradeoff = [0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0]
        .iter()
        .map(|s| damper_point(car, (c1 * s, c2 * s), x, z, speed, length, dt))
        .collect::<Result<Vec<_>>>()?;
    Ok(DamperOptimum {
        best,
        baseline,
        tradeoff,
        evaluations,
        limit,
    })
}
