//! The test programme of the proving ground: steady-state circular runs (ISO 4138, both
//! directions), pseudo-random steering, a J-turn and an ISO 3888-1 double lane change, each
//! simulated with the reference vehicle and recorded at 100 Hz through noisy, offset sensors.
//!
//! The drivers judge each test as on a real proving ground: a steady-state session ends at
//! the first run the car cannot hold ([`steady_state`]), the lane change is repeated slower
//! until it passes ([`lane_change_as_driven`]), and a record in which the car spins is never
//! written ([`lost_control`]); `super::generate` reports each departure.

use super::driver::{Driver, LaneChangeCourse, Path, SpeedCommand};
use super::rng::Rng;
use super::sensors::{self, Fine, Motion};
use super::vehicle::{ix, Input, Sensors, State, Vehicle};
use crate::io::mat::MatArray;

/// Sample rate of every record [Hz].
pub const FS: f64 = 100.0;
/// Integration steps per sample (2 ms steps).
pub const SUBSTEPS: usize = 5;

/// A noise-free record: the true signals at the sample instants.
#[derive(Clone, Debug, Default)]
pub struct Trace {
    /// Time [s].
    pub t: Vec<f64>,
    /// Forward speed [m/s].
    pub vx: Vec<f64>,
    /// Lateral acceleration [m/s²].
    pub ay: Vec<f64>,
    /// Yaw velocity [rad/s].
    pub r: Vec<f64>,
    /// Steering-wheel angle [rad].
    pub delta_s: Vec<f64>,
    /// Side slip at the CG [rad].
    pub beta: Vec<f64>,
    /// Roll angle φ [rad], positive right side down.
    pub roll: Vec<f64>,
    /// Run index (0 = transient).
    pub run: Vec<f64>,
    /// Ground position X [m].
    pub x: Vec<f64>,
    /// Ground position Y [m].
    pub y: Vec<f64>,
    /// The motion at every internal step, for the mounted sensors.
    pub fine: Fine,
}

impl Trace {
    /// Drops every sample from index `n` on.
    fn truncate(&mut self, n: usize) {
        for c in [
            &mut self.t,
            &mut self.vx,
            &mut self.ay,
            &mut self.r,
            &mut self.delta_s,
            &mut self.beta,
            &mut self.roll,
            &mut self.run,
            &mut self.x,
            &mut self.y,
        ] {
            c.truncate(n);
        }
        self.fine.truncate(n);
    }

    /// Whether every recorded signal is finite at sample `i`.
    fn finite_at(&self, i: usize) -> bool {
        [
            self.vx[i],
            self.ay[i],
            self.r[i],
            self.delta_s[i],
            self.beta[i],
            self.roll[i],
            self.x[i],
            self.y[i],
        ]
        .iter()
        .all(|v| v.is_finite())
    }

    fn push(&mut self, t: f64, v: &Vehicle, x: &State, inp: Input, run: f64) {
        let (_, out) = v.deriv(x, inp);
        self.t.push(t);
        self.vx.push(x[ix::U]);
        self.ay.push(out.ay);
        self.r.push(x[ix::R]);
        self.delta_s.push(inp.delta_s);
        self.beta.push(x[ix::V].atan2(x[ix::U]));
        self.roll.push(x[ix::PHI]);
        self.run.push(run);
        self.x.push(x[ix::X]);
        self.y.push(x[ix::Y]);
    }

    /// The record through the sensors: with `mounting` None the ideal sensors (every
    /// channel at the CG, road-parallel, at the sample instant), else the mounted sensors of
    /// [`sensors`] (positions, filters, delays); then white noise and constant offsets, and
    /// the quantisation of δ_s.
    pub fn measured(
        &self,
        s: &Sensors,
        mounting: Option<&sensors::Mounting>,
        rng: &mut Rng,
        with_steady: bool,
    ) -> Vec<MatArray> {
        let mounted = mounting.map(|m| sensors::record(&self.fine, m));
        let truth: [&[f64]; 6] = match &mounted {
            Some(c) => [&c[0], &c[1], &c[2], &c[3], &c[4], &c[5]],
            None => [
                &self.vx,
                &self.ay,
                &self.r,
                &self.delta_s,
                &self.beta,
                &self.roll,
            ],
        };
        let mut noisy = |x: &[f64], sd: f64, off: f64| -> Vec<f64> {
            x.iter().map(|v| v + off + sd * rng.normal()).collect()
        };
        let vx = noisy(truth[0], s.noise_vx, 0.0);
        let ay = noisy(truth[1], s.noise_ay, s.offset_ay);
        let r = noisy(truth[2], s.noise_r, s.offset_r);
        let mut ds = noisy(truth[3], s.noise_delta_s, s.offset_delta_s);
        let beta = noisy(truth[4], s.noise_beta, s.offset_beta);
        // Drawn after every other channel, so that adding the roll channel left them as
        // they were.
        let roll = noisy(truth[5], s.noise_roll, s.offset_roll);
        if let Some(m) = mounting {
            ds = sensors::quantise(&ds, m.quantisation_delta_s);
        }
        let mut out = vec![
            MatArray::column("t", self.t.clone()),
            MatArray::column("vx", vx),
            MatArray::column("ay", ay),
            MatArray::column("r", r),
            MatArray::column("delta_s", ds),
            MatArray::column("beta", beta),
        ];
        if with_steady {
            out.push(MatArray::column("run", self.run.clone()));
        }
        out.push(MatArray::column("roll", roll));
        out
    }
}

/// The motion at state `x` with input `inp`, for the mounted sensors.
fn motion(v: &Vehicle, x: &State, inp: Input) -> Motion {
    let (dx, out) = v.deriv(x, inp);
    Motion {
        u: x[ix::U],
        v: x[ix::V],
        r: x[ix::R],
        r_dot: dx[ix::R],
        ay: out.ay,
        phi: x[ix::PHI],
        phi_dot: x[ix::PHID],
        phi_ddot: dx[ix::PHID],
    }
}

/// Simulates `n` samples from `x0`. The driver and speed controller act at the sample rate,
/// as those of a test car do: `control(t, x, h)` gives the input at each sample (h = 1/FS for
/// their integrators), held over the `substeps` integration steps. An open-loop steering
/// programme `steer(t)` (a steering robot) instead acts continuously: it is evaluated at the
/// middle of every integration step, so the recorded samples describe the input without the
/// half-sample delay a hold would add. `run(t)` gives the run index recorded.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    v: &Vehicle,
    x0: State,
    t0: f64,
    n: usize,
    substeps: usize,
    mut control: impl FnMut(f64, &State, f64) -> Input,
    steer: Option<&dyn Steering>,
    mut run: impl FnMut(f64) -> f64,
    trace: &mut Trace,
) -> State {
    let h = 1.0 / (FS * substeps as f64);
    let mut x = x0;
    // The programme's angle at the sample and at every half step after it: index m is
    // t + m·h/2 (even m: a step's start, odd m: its midpoint, where the step holds it).
    let mut half = vec![0.0; 2 * substeps];
    for k in 0..n {
        let t = t0 + k as f64 / FS;
        let mut inp = control(t, &x, 1.0 / FS);
        if let Some(s) = steer {
            s.half_steps(t, h, &mut half);
            inp.delta_s = half[0];
        }
        trace.push(t, v, &x, inp, run(t));
        trace.fine.h = h;
        trace.fine.per_sample = substeps;
        for j in 0..substeps {
            // The motion at the step's start, for the mounted sensors.
            let at = match steer {
                Some(_) if j > 0 => Input {
                    delta_s: half[2 * j],
                    ..inp
                },
                _ => inp,
            };
            trace.fine.push(motion(v, &x, at), at.delta_s);
            if steer.is_some() {
                inp.delta_s = half[2 * j + 1];
            }
            x = v.step(&x, inp, h);
        }
    }
    x
}

/// A steering-wheel programme δ_s(t) [rad] that [`simulate`] follows.
pub trait Steering {
    /// δ_s at `t + m·h/2` into `out[m]`, m = 0 … out.len() − 1: the sample instant, then the
    /// midpoint and the start of each integration step of length `h` [s].
    fn half_steps(&self, t: f64, h: f64, out: &mut [f64]);
}

/// Any function of time is a programme, evaluated at each instant.
impl<F: Fn(f64) -> f64> Steering for F {
    fn half_steps(&self, t: f64, h: f64, out: &mut [f64]) {
        for (m, o) in out.iter_mut().enumerate() {
            let j = (m / 2) as f64;
            *o = if m % 2 == 0 {
                self(t + j * h)
            } else {
                self(t + (j + 0.5) * h)
            };
        }
    }
}

/// A multisine of harmonics of a base frequency f₀, δ_s(t) = fade(t) · A · Σᵢ sin(2π kᵢ f₀ t
/// + pᵢ), with a 2 s fade in and out over `duration` [s].
///
/// [`Steering::half_steps`] reads the sum from one period of it tabulated at the half step
/// h/2 (an inverse real FFT of the components' phasors, made once for the step of the
/// first call) where a period is a whole number of half steps and every instant asked for
/// lies on that grid, as in [`simulate`] from t = 0; elsewhere it sums the sines
/// ([`Multisine::at`]). The table holds the sum to the FFT's rounding, about 10⁻¹⁵ of the
/// amplitude; the direct sum at t rounds its arguments 2π kᵢ f₀ t to their own ulp, about
/// 10⁻¹² rad at t = 200 s (tested against each other).
pub struct Multisine {
    /// Base frequency f₀ [Hz]: the period of the sum is 1/f₀.
    f0: f64,
    /// Harmonic numbers kᵢ, each below half the table's length.
    harmonics: Vec<usize>,
    /// Phases pᵢ [rad].
    phase: Vec<f64>,
    /// Amplitude of each component A [rad].
    amp: f64,
    /// Length of the programme [s] (the fade out ends there).
    duration: f64,
    /// The half step [s] and the sum over one period at it (empty: no whole number of half
    /// steps in a period, or harmonics too high for it).
    table: std::cell::RefCell<(f64, Vec<f64>)>,
}

impl Multisine {
    /// Components kᵢ f₀ for `harmonics` kᵢ with phases `phases` [rad], each of amplitude
    /// `amp` [rad], faded in over the first and out over the last 2 s of `duration` [s].
    pub fn new(f0: f64, harmonics: &[usize], phases: &[f64], amp: f64, duration: f64) -> Multisine {
        Multisine {
            f0,
            harmonics: harmonics.to_vec(),
            phase: phases.to_vec(),
            amp,
            duration,
            table: std::cell::RefCell::new((f64::NAN, Vec::new())),
        }
    }

    /// The fade: 0 at the ends, rising linearly to 1 over 2 s.
    fn fade(&self, t: f64) -> f64 {
        (t / 2.0).min(1.0).min(((self.duration - t) / 2.0).max(0.0))
    }

    /// Σᵢ sin(2π kᵢ f₀ t + pᵢ), one sine per component.
    fn sum_at(&self, t: f64) -> f64 {
        self.harmonics
            .iter()
            .zip(&self.phase)
            .map(|(&k, p)| (2.0 * std::f64::consts::PI * k as f64 * self.f0 * t + p).sin())
            .sum()
    }

    /// δ_s(t) [rad], one sine per component.
    pub fn at(&self, t: f64) -> f64 {
        self.fade(t) * self.amp * self.sum_at(t)
    }

    /// The sum over one period at step `dt`: y[n] = Σᵢ sin(2π kᵢ n / N + pᵢ), N = 1/(f₀ dt),
    /// the inverse real DFT of the spectrum Sₖᵢ = −i e^{ipᵢ}/2 (realfft's inverse is
    /// unnormalised: y[n] = Σₖ Sₖ e^{2πikn/N} over the whole, Hermitian spectrum). Empty
    /// where N is not a whole number or a harmonic reaches N/2.
    fn tabulate(&self, dt: f64) -> Vec<f64> {
        let periods = 1.0 / (self.f0 * dt);
        let n = periods.round();
        let whole = (2.0..=1e7).contains(&n) && (periods - n).abs() <= 1e-9 * n;
        let n = n as usize;
        if !whole || self.harmonics.iter().any(|&k| 2 * k >= n) {
            return Vec::new();
        }
        let mut planner = realfft::RealFftPlanner::<f64>::new();
        let c2r = planner.plan_fft_inverse(n);
        let mut spectrum = c2r.make_input_vec();
        for (&k, p) in self.harmonics.iter().zip(&self.phase) {
            let (s, c) = p.sin_cos();
            spectrum[k] += num_complex::Complex64::new(0.5 * s, -0.5 * c);
        }
        let mut y = c2r.make_output_vec();
        match c2r.process(&mut spectrum, &mut y) {
            Ok(()) => y,
            Err(_) => Vec::new(),
        }
    }
}

impl Steering for Multisine {
    fn half_steps(&self, t: f64, h: f64, out: &mut [f64]) {
        let dt = 0.5 * h;
        let mut table = self.table.borrow_mut();
        if table.0.to_bits() != dt.to_bits() {
            *table = (dt, self.tabulate(dt));
        }
        let y = &table.1;
        for (m, o) in out.iter_mut().enumerate() {
            let at = t + m as f64 * dt;
            let i = (at / dt).round();
            let sum = if !y.is_empty() && i >= 0.0 && (at / dt - i).abs() <= 1e-6 {
                y[(i as u64 % y.len() as u64) as usize]
            } else {
                self.sum_at(at)
            };
            *o = self.fade(at) * self.amp * sum;
        }
    }
}

/// Lateral-acceleration targets of the steady-state runs: left, then right [m/s²].
pub const STEADY_LEFT: [f64; 7] = [0.5, 1.5, 2.5, 3.5, 4.5, 6.0, 7.5];
/// Right-turn targets [m/s²].
pub const STEADY_RIGHT: [f64; 7] = [1.0, 2.0, 3.0, 4.0, 5.5, 7.0, 8.0];
/// Radius of the circle [m].
pub const CIRCLE_RADIUS: f64 = 40.0;

/// Duration of the slow-down on the left circle before the right-hand session [s].
pub const SESSION_TRANSITION: f64 = 6.0;

/// Largest distance of the CG from the circle a kept steady-state run may show [m]: a test
/// driver holds a marked 40 m circle to well within a lane's width.
pub const CIRCLE_TOLERANCE: f64 = 1.0;
/// Largest deviation of a kept run's mean speed from its target, as a fraction.
pub const SPEED_TOLERANCE: f64 = 0.03;
pub use super::driver::STEERING_LOCK;

/// What ended a steady-state session before its last target.
#[derive(Clone, Debug, PartialEq)]
pub struct SessionLimit {
    /// Direction: +1 left, −1 right.
    pub direction: f64,
    /// The target that was not held [m/s²].
    pub target: f64,
    /// The highest target held [m/s²] (0: none).
    pub held: f64,
    /// Why the run was not kept.
    pub why: String,
}

/// The steady-state programme as driven: the record and where a session ended early.
#[derive(Clone, Debug, Default)]
pub struct SteadyState {
    /// The record (every kept run and the transients between them).
    pub trace: Trace,
    /// The sessions that ended at the car's limit, not at their last target.
    pub limits: Vec<SessionLimit>,
}

/// Whether the recorded part of a steady-state run (samples `from..` with run index `rid`)
/// held the circle of `centre` and `radius` at the target speed `u_t`, as a test driver
/// judges before keeping a run: `None` when it did, else what went wrong.
fn circle_not_held(
    tr: &Trace,
    from: usize,
    rid: f64,
    centre: (f64, f64),
    radius: f64,
    u_t: f64,
) -> Option<String> {
    // Every sample of the run, its ramp and settling included, must be finite.
    if !(from..tr.t.len()).all(|i| tr.finite_at(i)) {
        return Some("the simulation diverged".into());
    }
    let idx: Vec<usize> = (from..tr.t.len()).filter(|&i| tr.run[i] == rid).collect();
    let (mut off, mut lock, mut u_sum) = (0.0f64, 0.0f64, 0.0);
    for &i in &idx {
        off = off.max(((tr.x[i] - centre.0).hypot(tr.y[i] - centre.1) - radius).abs());
        lock = lock.max(tr.delta_s[i].abs());
        u_sum += tr.vx[i];
    }
    let u_mean = u_sum / idx.len().max(1) as f64;
    if lock >= STEERING_LOCK * (1.0 - 1e-9) {
        Some(format!(
            "the steering wheel reached its {:.0}° lock",
            STEERING_LOCK.to_degrees()
        ))
    } else if off > CIRCLE_TOLERANCE {
        Some(format!(
            "the car left the circle by {off:.1} m, more than the {CIRCLE_TOLERANCE} m allowed"
        ))
    } else if (u_mean / u_t - 1.0).abs() > SPEED_TOLERANCE {
        Some(format!(
            "the speed was {:.1} km/h instead of {:.1} km/h",
            crate::units::ms_to_kmh(u_mean),
            crate::units::ms_to_kmh(u_t)
        ))
    } else {
        None
    }
}

/// Steady-state circular test on a 40 m circle: for each direction, constant-speed runs at
/// rising lateral acceleration, each 8 s recorded (run = k) after a 4 s speed ramp and 5 s
/// settling (run = 0). The right-hand session follows the left one without a break in the
/// record: the car slows down on the left circle to the first right-hand speed over
/// [`SESSION_TRANSITION`], then the driver steers onto a right-hand circle tangent to its
/// course (run = 0 throughout), at the driver's own steering rate.
///
/// As on a real proving ground, a session ends at the car's limit: a run whose recorded part
/// leaves the circle by more than [`CIRCLE_TOLERANCE`], misses its speed by more than
/// [`SPEED_TOLERANCE`] or reaches the [`STEERING_LOCK`] is not kept (the record
/// continues from the state before it, without a gap) and the session's higher targets are
/// not driven; [`SteadyState::limits`] says where and why.
pub fn steady_state(v: &Vehicle, substeps: usize) -> SteadyState {
    let mut trace = Trace::default();
    let mut limits = Vec::new();
    let mut t0 = 0.0;
    let mut run_id = 0.0;
    let mut carry: Option<(State, Driver, f64)> = None;
    for (dir, targets) in [(1.0, &STEADY_LEFT[..]), (-1.0, &STEADY_RIGHT[..])] {
        let kappa = dir / CIRCLE_RADIUS;
        let u_first = (targets[0] * CIRCLE_RADIUS).sqrt();
        let (mut x, mut driver, centre) = match carry.take() {
            None => {
                // Start on the circle, heading +X, centre to the side.
                let centre = (0.0, dir * CIRCLE_RADIUS);
                let mut x = v.initial_state(u_first);
                x[ix::R] = u_first * kappa;
                (
                    x,
                    Driver::of(v, Some(Path::Circle { centre, kappa })),
                    centre,
                )
            }
            Some((x, mut driver, u_last)) => {
                // Slow down on the previous circle, then a circle tangent to the course.
                let (ts, n) = (t0, (SESSION_TRANSITION * FS).round() as usize);
                let x = simulate(
                    v,
                    x,
                    t0,
                    n,
                    substeps,
                    |t, s, h| {
                        let tau = ((t - ts) / SESSION_TRANSITION).clamp(0.0, 1.0);
                        let target = u_last + (u_first - u_last) * tau;
                        driver.command(v, s, SpeedCommand::Hold(target), h)
                    },
                    None,
                    |_| 0.0,
                    &mut trace,
                );
                t0 += n as f64 / FS;
                let course = x[ix::PSI] + x[ix::V].atan2(x[ix::U]);
                let centre = (
                    x[ix::X] - dir * CIRCLE_RADIUS * course.sin(),
                    x[ix::Y] + dir * CIRCLE_RADIUS * course.cos(),
                );
                driver.path = Some(Path::Circle { centre, kappa });
                (x, driver, centre)
            }
        };
        driver.set_integral(0.0);
        let mut u_prev = u_first;
        let mut held = 0.0;
        for (i, &ay) in targets.iter().enumerate() {
            let u_t = (ay * CIRCLE_RADIUS).sqrt();
            let ramp = if i == 0 { 0.0 } else { 4.0 };
            let settle = if i == 0 { 8.0 } else { 5.0 };
            let rec = 8.0;
            let (ts, rid, up) = (t0, run_id + 1.0, u_prev);
            let n = ((ramp + settle + rec) * FS).round() as usize;
            let before = (x, driver.clone(), trace.t.len());
            let after = simulate(
                v,
                x,
                t0,
                n,
                substeps,
                |t, s, h| {
                    let tau = ((t - ts) / ramp.max(1e-9)).clamp(0.0, 1.0);
                    let target = up + (u_t - up) * tau;
                    driver.command(v, s, SpeedCommand::Hold(target), h)
                },
                None,
                |t| {
                    if t - ts >= ramp + settle - 1e-9 {
                        rid
                    } else {
                        0.0
                    }
                },
                &mut trace,
            );
            if let Some(why) = circle_not_held(&trace, before.2, rid, centre, CIRCLE_RADIUS, u_t) {
                // Not kept: back to the state before the run, and the session ends here.
                (x, driver) = (before.0, before.1);
                trace.truncate(before.2);
                limits.push(SessionLimit {
                    direction: dir,
                    target: ay,
                    held,
                    why,
                });
                break;
            }
            x = after;
            run_id = rid;
            held = ay;
            t0 += n as f64 / FS;
            u_prev = u_t;
        }
        carry = Some((x, driver, u_prev));
    }
    SteadyState { trace, limits }
}

/// Pseudo-random steering at 100 km/h: a random-phase multisine with a flat spectrum over
/// 0.1-4 Hz (0.01 Hz spacing), RMS steering-wheel angle `rms` [rad], for `duration` s.
pub fn pseudo_random(
    v: &Vehicle,
    rng: &mut Rng,
    duration: f64,
    rms: f64,
    substeps: usize,
) -> Trace {
    let u0 = crate::units::kmh_to_ms(100.0);
    let harmonics: Vec<usize> = (10..=400).collect();
    let phases: Vec<f64> = harmonics
        .iter()
        .map(|_| 2.0 * std::f64::consts::PI * rng.uniform())
        .collect();
    let amp = rms * (2.0 / harmonics.len() as f64).sqrt();
    // Fade in and out over 2 s so the record starts and ends straight.
    let steer = Multisine::new(0.01, &harmonics, &phases, amp, duration);
    let mut driver = Driver::new(None);
    let mut trace = Trace::default();
    let n = (duration * FS).round() as usize;
    simulate(
        v,
        v.initial_state(u0),
        0.0,
        n,
        substeps,
        |_, s, h| Input {
            delta_s: 0.0,
            fx: driver.drive(v, s, SpeedCommand::Hold(u0), h),
        },
        Some(&steer),
        |_| 0.0,
        &mut trace,
    );
    trace
}

/// Duration of the J-turn's linear steering ramp [s]: its 10-90% rise time is 0.8 of it,
/// 0.144 s, within the 0.15 s that ISO 7401 asks of a step-steer input (a steering robot's
/// rate of about 100 °/s at this level).
pub const JTURN_RAMP: f64 = 0.18;

/// J-turn at 100 km/h: straight for 2 s, a steering ramp over [`JTURN_RAMP`] to `level`
/// [rad], held to the end (9 s in all), speed held by the controller.
pub fn jturn(v: &Vehicle, level: f64, substeps: usize) -> Trace {
    let u0 = crate::units::kmh_to_ms(100.0);
    let mut driver = Driver::new(None);
    let mut trace = Trace::default();
    simulate(
        v,
        v.initial_state(u0),
        0.0,
        900,
        substeps,
        |_, s, h| Input {
            delta_s: 0.0,
            fx: driver.drive(v, s, SpeedCommand::Hold(u0), h),
        },
        Some(&|t: f64| level * ((t - 2.0) / JTURN_RAMP).clamp(0.0, 1.0)),
        |_| 0.0,
        &mut trace,
    );
    trace
}

/// The lane-change course used for a vehicle of width `width`.
pub fn course(width: f64) -> LaneChangeCourse {
    LaneChangeCourse { offset: 3.5, width }
}

/// ISO 3888-1 double lane change: approach at `u_entry` from 40 m before the entry lane,
/// then lift off and brake gently (1 m/s² with drag) through the course, following the lanes'
/// centre line with the preview driver; recorded until 30 m past the exit lane.
pub fn lane_change(v: &Vehicle, u_entry: f64, substeps: usize) -> Trace {
    lane_change_with(v, u_entry, substeps, LANE_CHANGE_PREVIEW)
}

/// Preview time of the lane-change driver [s].
pub const LANE_CHANGE_PREVIEW: f64 = 0.3;

/// [`lane_change`] with a given preview time [s].
pub fn lane_change_with(v: &Vehicle, u_entry: f64, substeps: usize, preview: f64) -> Trace {
    let c = course(v.body.width);
    let mut driver = Driver::of(v, Some(Path::LaneChange(c)));
    driver.preview_time = preview;
    driver.ki = 0.0;
    let mut x = v.initial_state(u_entry);
    x[ix::X] = -40.0;
    let mut trace = Trace::default();
    let mut state = x;
    let mut t = 0.0;
    let end = LaneChangeCourse::EXIT.1 + 30.0;
    while state[ix::X] < end && t < 30.0 {
        state = simulate(
            v,
            state,
            t,
            1,
            substeps,
            |_, s, h| {
                let cmd = if s[ix::X] < 0.0 {
                    SpeedCommand::Hold(u_entry)
                } else {
                    SpeedCommand::Decelerate(0.5)
                };
                driver.command(v, s, cmd, h)
            },
            None,
            |_| 0.0,
            &mut trace,
        );
        t += 1.0 / FS;
    }
    trace
}

/// Lowest entry speed the proving ground tries in the lane change [m/s] (50 km/h).
pub const LANE_CHANGE_ENTRY_MIN: f64 = crate::units::kmh_to_ms(50.0);
/// Step by which the entry speed is lowered after an attempt that failed [m/s] (5 km/h).
pub const LANE_CHANGE_ENTRY_STEP: f64 = crate::units::kmh_to_ms(5.0);
/// Side slip beyond which a manoeuvre counts as a loss of control [rad] (10°; a passenger
/// car driven at its limit stays within about 5°).
pub const SPIN_SIDE_SLIP: f64 = crate::units::deg_to_rad(10.0);

/// Why a record is not a controlled manoeuvre: a value that is not finite, or a side slip
/// beyond [`SPIN_SIDE_SLIP`] (with the time it is first reached). `None` for a usable record.
pub fn lost_control(tr: &Trace) -> Option<String> {
    for i in 0..tr.t.len() {
        if !tr.finite_at(i) {
            return Some(format!("the simulation diverged at t = {:.2} s", tr.t[i]));
        }
        if tr.beta[i].abs() > SPIN_SIDE_SLIP {
            return Some(format!(
                "the car spins: its side slip passes {:.0}° at t = {:.2} s",
                SPIN_SIDE_SLIP.to_degrees(),
                tr.t[i]
            ));
        }
    }
    None
}

/// The lane change as driven: the record, its entry speed and the faster attempts that
/// failed (entry speed [m/s], why).
#[derive(Clone, Debug)]
pub struct LaneChange {
    /// The record of the attempt kept.
    pub trace: Trace,
    /// Its entry speed [m/s].
    pub entry: f64,
    /// The attempts that failed before it, fastest first.
    pub failed: Vec<(f64, String)>,
}

/// The lane change as a test driver runs it: first at `u_entry`; an attempt in which the car
/// touches a lane boundary (a cone) or loses control ([`lost_control`]) is repeated
/// [`LANE_CHANGE_ENTRY_STEP`] slower, down to [`LANE_CHANGE_ENTRY_MIN`]. `Err` holds every
/// failed attempt when none passed.
pub fn lane_change_as_driven(
    v: &Vehicle,
    u_entry: f64,
    substeps: usize,
) -> std::result::Result<LaneChange, Vec<(f64, String)>> {
    let c = course(v.body.width);
    let mut failed = Vec::new();
    let mut u = u_entry;
    while u >= LANE_CHANGE_ENTRY_MIN - 1e-9 {
        let trace = lane_change(v, u, substeps);
        let why = lost_control(&trace).or_else(|| {
            let off = lane_change_violation(&trace, &c);
            (off > 0.0).then(|| format!("the car touches a cone ({off:.2} m outside a lane)"))
        });
        match why {
            None => {
                return Ok(LaneChange {
                    trace,
                    entry: u,
                    failed,
                })
            }
            Some(w) => failed.push((u, w)),
        }
        u -= LANE_CHANGE_ENTRY_STEP;
    }
    Err(failed)
}

/// Gate check of a lane-change trace: the largest excursion of the body (CG ± half width,
/// yaw neglected) beyond each lane's boundaries [m] (≤ 0: inside every lane).
pub fn lane_change_violation(tr: &Trace, c: &LaneChangeCourse) -> f64 {
    let mut worst = f64::NEG_INFINITY;
    for (x0, x1, yc, w) in c.lanes() {
        for (x, y) in tr.x.iter().zip(&tr.y) {
            if *x >= x0 && *x <= x1 {
                worst = worst.max((y - yc).abs() + c.width / 2.0 - w / 2.0);
            }
        }
    }
    worst
}
