//! Simulation drivers of the half car for the exercise's tests (items 1d, 1e, 1g): the flat
//! road, the road step and the ride over a measured track. Pure functions of (model, road);
//! they sit beside the model rather than in `lti` because they build its road inputs (the
//! rear wheel sees the front wheel's road one wheelbase later) and its unilateral tyre
//! contact, which no other model has.
//!
//! Linear runs use the exact discretisation of [`HalfCar::state_space`] (zero-order hold for
//! the step, whose jump falls on a sample; first-order hold for the measured road). The
//! unilateral-contact step (tyres cannot pull the road, F_t ≥ 0) is integrated with
//! fourth-order Runge-Kutta at a tenth of the output step, checked against a finer step in a
//! test.

use super::{out, HalfCar, NX, OUTPUTS};
use crate::error::{Error, Result};
use crate::lti::{rk4, Block, Hold};
use nalgebra::DVector;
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
    let mut u = Vec::new();
    let mut out = Block::new();
    run_linear(car, x0.as_slice(), dt, &road, hold, &mut u, &mut out);
    let t = (0..road[0].len()).map(|k| k as f64 * dt).collect();
    let y = (0..OUTPUTS.len()).map(|o| out.ch(o).to_vec()).collect();
    Trace { t, y, road }
}

/// The exact discretisation driven by `road`, into the preallocated inputs `u` and outputs.
fn run_linear(
    car: &HalfCar,
    x0: &[f64],
    dt: f64,
    road: &[Vec<f64>; 2],
    hold: Hold,
    u: &mut Vec<f64>,
    out: &mut Block,
) {
    let d = car.state_space().discretise(dt, hold);
    u.clear();
    u.extend(
        road[0]
            .iter()
            .zip(&road[1])
            .flat_map(|(a, b)| [*a, *b, 1.0]),
    );
    d.simulate_block(x0, u, out);
}

/// Storage of [`road_ride_into`], kept between rides: the road heights under both tyres,
/// the inputs and the outputs ([`RideBuffers::ch`]).
#[derive(Clone, Debug, Default)]
pub struct RideBuffers {
    /// Road heights under the front and rear tyre [m].
    pub road: [Vec<f64>; 2],
    u: Vec<f64>,
    out: Block,
}

impl RideBuffers {
    /// Empty buffers (storage comes with the first ride).
    pub fn new() -> Self {
        RideBuffers::default()
    }
    /// Output channel `o` of [`OUTPUTS`] of the last ride.
    pub fn ch(&self, o: usize) -> &[f64] {
        self.out.ch(o)
    }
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
    interp_uniform(x[0], dx, z, xq)
}

/// [`interp`] with the grid's start `x0` and spacing `dx` given.
#[inline]
fn interp_uniform(x0: f64, dx: f64, z: &[f64], xq: f64) -> f64 {
    let n = z.len();
    let f = ((xq - x0) / dx).clamp(0.0, (n - 1) as f64);
    // f ≥ 0, so truncation is the floor (and no libm call on targets without SSE4.1).
    let i = (f as usize).min(n - 2);
    let w = f - i as f64;
    z[i] * (1.0 - w) + z[i + 1] * w
}

/// A ride over a measured track (item 1g): the profile `z` [m] over the uniformly spaced
/// distances `x` [m], driven at `speed` [m/s] for `length` [m], with output step `dt` [s].
#[derive(Clone, Copy, Debug)]
pub struct Track<'a> {
    /// Distance along the track [m], uniformly spaced.
    pub x: &'a [f64],
    /// Road height [m].
    pub z: &'a [f64],
    /// Forward speed [m/s].
    pub speed: f64,
    /// Length driven [m].
    pub length: f64,
    /// Output step [s].
    pub dt: f64,
}

/// Item 1g: the ride over a measured track; the rear wheel starts at the profile's first
/// point. The car starts in equilibrium on the road heights under its wheels. `what` names
/// the track in errors.
pub fn road_ride(car: &HalfCar, track: &Track, what: &str) -> Result<Trace> {
    let road = road_inputs(car, track, what)?;
    let xe = equilibrium(car, [road[0][0], road[1][0]]);
    Ok(simulate_linear(car, &xe, track.dt, road, Hold::First))
}

/// [`road_ride`] into buffers kept by the caller: the road is interpolated into them and
/// the outputs written into them, so that repeated rides (a parameter sweep, a benchmark)
/// allocate nothing once the buffers have grown. Output channel `o` is `buf.ch(o)`.
pub fn road_ride_into(
    car: &HalfCar,
    track: &Track,
    what: &str,
    buf: &mut RideBuffers,
) -> Result<()> {
    fill_road(car, track, what, &mut buf.road)?;
    let xe = equilibrium(car, [buf.road[0][0], buf.road[1][0]]);
    run_linear(
        car,
        xe.as_slice(),
        track.dt,
        &buf.road,
        Hold::First,
        &mut buf.u,
        &mut buf.out,
    );
    Ok(())
}

/// The road heights under the front and rear tyre for [`road_ride`], checked.
pub fn road_inputs(car: &HalfCar, track: &Track, what: &str) -> Result<[Vec<f64>; 2]> {
    let mut road = [Vec::new(), Vec::new()];
    fill_road(car, track, what, &mut road)?;
    Ok(road)
}

fn fill_road(car: &HalfCar, track: &Track, what: &str, road: &mut [Vec<f64>; 2]) -> Result<()> {
    let Track {
        x,
        z,
        speed,
        length,
        dt,
    } = *track;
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
    let np = x.len();
    let dx = (x[np - 1] - x[0]) / (np - 1) as f64;
    for (w, r) in road.iter_mut().enumerate() {
        let start = x0 - w as f64 * l;
        r.clear();
        r.extend((0..n).map(|k| interp_uniform(x[0], dx, z, start + speed * k as f64 * dt)));
    }
    Ok(())
}
