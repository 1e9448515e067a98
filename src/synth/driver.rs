//! The test driver: a preview path follower and a speed controller.
//!
//! Steering (front-wheel angle δ, times i_s for the steering wheel):
//!
//! ```text
//!   δ = l κ_ref(P) + (2 l / L_p²) e_p + K_i ∫ e_p dt
//! ```
//!
//! where P is the point L_p = max(L_min, u T_p) ahead of the CG along the velocity, e_p its
//! lateral distance to the path (positive when the path lies to the left), κ_ref the path
//! curvature there. The proportional gain is the small-angle pure-pursuit gain; the integral
//! removes the steady error an understeering car leaves on a circle.
//!
//! The command then reaches the steering wheel as a person's hands and a steering system
//! deliver it: through a first-order lag τ dδ_f/dt = δ_cmd − δ_f with τ = [`STEERING_LAG`]
//! (10 ms by default, a steering system's actuator lag; `[driver]` of
//! reference_vehicle.toml sets it), and a steering-
//! wheel rate limit of [`STEERING_RATE_LIMIT`] (500 °/s, inside the 400-800 °/s usually
//! given as the limit of human steering; lane-change peaks of real drivers are typically
//! 200-400 °/s), up to the [`STEERING_LOCK`]. With the corner-free paths below, the steering is continuous with a bounded,
//! continuous rate except where the rate limit holds it.
//!
//! A longer, neuromuscular lag (0.1 s in McRuer's driver models, and already 20 ms for the
//! loaded car) made this preview driver lose the car in the lane change at 80 km/h: a real
//! driver compensates for such a lag with lead, which this driver does not model, so only a
//! short steering-system lag is kept.
//!
//! Speed: F_x = m (K_v (u_ref − u) + K_vi ∫ (u_ref − u) dt) + F_res(u), with the rolling and
//! aerodynamic resistance fed forward, or a commanded deceleration.

use super::vehicle::{ix, Input, State, Vehicle, G};

/// Lag of the steering between the driver's command and the wheel [s].
pub const STEERING_LAG: f64 = 0.01;
/// Largest steering-wheel rate of the driver [rad/s] (500 °/s).
pub const STEERING_RATE_LIMIT: f64 = crate::units::deg_to_rad(500.0);

/// Steering-wheel lock [rad] (540°, 1.5 turns each way, that of a passenger car's rack):
/// the hands cannot turn the wheel further.
pub const STEERING_LOCK: f64 = 3.0 * std::f64::consts::PI;

/// A path in the ground plane.
#[derive(Clone, Debug)]
pub enum Path {
    /// A circle of signed curvature (> 0: left turn) around `centre`.
    Circle {
        /// Centre (X, Y) [m].
        centre: (f64, f64),
        /// Signed curvature [1/m].
        kappa: f64,
    },
    /// The ISO 3888-1 double lane change centre line, y_ref(X).
    LaneChange(LaneChangeCourse),
}

/// ISO 3888-1 double lane change geometry (lanes' centre lines; X = 0 at the entry lane).
#[derive(Clone, Copy, Debug)]
pub struct LaneChangeCourse {
    /// Lateral offset of the offset lane's centre line [m].
    pub offset: f64,
    /// Vehicle width [m], sets the lane widths.
    pub width: f64,
}

impl LaneChangeCourse {
    /// Entry lane: X 0-15 m, width 1.1 w + 0.25.
    pub const ENTRY: (f64, f64) = (0.0, 15.0);
    /// Offset lane: X 45-70 m, width 1.2 w + 0.25.
    pub const OFFSET: (f64, f64) = (45.0, 70.0);
    /// Exit lane: X 95-110 m, width 1.3 w + 0.25.
    pub const EXIT: (f64, f64) = (95.0, 110.0);
    /// Straight run the reference line keeps after a lane and before the next [m].
    pub const TRANSITION_MARGIN: f64 = 0.0;

    /// Lanes as (X start, X end, centre y, width).
    pub fn lanes(&self) -> [(f64, f64, f64, f64); 3] {
        let w = self.width;
        [
            (Self::ENTRY.0, Self::ENTRY.1, 0.0, 1.1 * w + 0.25),
            (Self::OFFSET.0, Self::OFFSET.1, self.offset, 1.2 * w + 0.25),
            (Self::EXIT.0, Self::EXIT.1, 0.0, 1.3 * w + 0.25),
        ]
    }

    /// Reference line: straight in the lanes and, across the gaps, a quintic (minimum-jerk)
    /// transition y = h·(10s³ − 15s⁴ + 6s⁵), s ∈ [0, 1], whose slope and curvature vanish at
    /// both ends: the path has no corners and no curvature steps, so the driver's feed-forward
    /// steering l·κ is continuous (the cosine transitions used before had curvature steps at
    /// their ends, which made the steering jump). Each transition spans the whole gap between
    /// two lanes (`TRANSITION_MARGIN` = 0). Returns (y, dy/dX, d²y/dX²).
    pub fn reference(&self, x: f64) -> (f64, f64, f64) {
        let h = self.offset;
        let m = Self::TRANSITION_MARGIN;
        let tr = |x0: f64, x1: f64, up: bool| {
            let len = x1 - x0 - 2.0 * m;
            let s = ((x - x0 - m) / len).clamp(0.0, 1.0);
            let p = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
            let dp = 30.0 * s.powi(2) - 60.0 * s.powi(3) + 30.0 * s.powi(4);
            let ddp = 60.0 * s - 180.0 * s.powi(2) + 120.0 * s.powi(3);
            let sign = if up { 1.0 } else { -1.0 };
            let base = if up { 0.0 } else { h };
            (
                base + sign * h * p,
                sign * h * dp / len,
                sign * h * ddp / (len * len),
            )
        };
        if x < Self::ENTRY.1 {
            (0.0, 0.0, 0.0)
        } else if x < Self::OFFSET.0 {
            tr(Self::ENTRY.1, Self::OFFSET.0, true)
        } else if x < Self::OFFSET.1 {
            (h, 0.0, 0.0)
        } else if x < Self::EXIT.0 {
            tr(Self::OFFSET.1, Self::EXIT.0, false)
        } else {
            (0.0, 0.0, 0.0)
        }
    }
}

impl Path {
    /// Lateral error (path to the left positive) and path curvature at point (x, y), for a
    /// vehicle moving in direction `course` [rad].
    fn error(&self, x: f64, y: f64, look: f64) -> (f64, f64) {
        match self {
            Path::Circle { centre, kappa } => {
                let r = 1.0 / kappa.abs();
                let d = ((x - centre.0).powi(2) + (y - centre.1).powi(2)).sqrt();
                // On the circle with the velocity tangent, P lies sqrt(R² + L²) from the centre.
                let target = (r * r + look * look).sqrt();
                (kappa.signum() * (d - target), *kappa)
            }
            Path::LaneChange(c) => {
                let (yr, d1, d2) = c.reference(x);
                (yr - y, d2 / (1.0 + d1 * d1).powf(1.5))
            }
        }
    }
}

/// Driver and speed-controller state.
#[derive(Clone, Debug)]
pub struct Driver {
    /// Path to follow (`None`: steering from `open_loop`).
    pub path: Option<Path>,
    /// Preview time T_p [s].
    pub preview_time: f64,
    /// Shortest preview distance [m].
    pub preview_min: f64,
    /// Integral gain on the preview error [rad/(m s)].
    pub ki: f64,
    integral: f64,
    /// Speed-controller gains.
    pub kv: f64,
    /// Integral gain of the speed controller.
    pub kvi: f64,
    vintegral: f64,
    /// Steering lag [s] (0: none).
    pub lag: f64,
    /// Steering-wheel rate limit [rad/s].
    pub rate_limit: f64,
    /// Lagged command and the steering-wheel angle the hands deliver [rad]; `None` before
    /// the first step (they start at the first command).
    hands: Option<(f64, f64)>,
}

/// What the speed controller is asked for.
#[derive(Clone, Copy, Debug)]
pub enum SpeedCommand {
    /// Hold a speed [m/s].
    Hold(f64),
    /// Decelerate at this rate [m/s²] (brake and drag together).
    Decelerate(f64),
}

impl Driver {
    /// A driver of `v` following `path`, with the vehicle's `[driver]` steering.
    pub fn of(v: &Vehicle, path: Option<Path>) -> Self {
        let mut d = Self::new(path);
        d.lag = v.driver.steering_lag;
        d.rate_limit = v.driver.steering_rate_limit_deg_s.to_radians();
        d
    }

    /// A driver following `path`.
    pub fn new(path: Option<Path>) -> Self {
        Driver {
            path,
            preview_time: 0.6,
            preview_min: 5.0,
            ki: 0.004,
            integral: 0.0,
            kv: 1.5,
            kvi: 0.3,
            vintegral: 0.0,
            lag: STEERING_LAG,
            rate_limit: STEERING_RATE_LIMIT,
            hands: None,
        }
    }

    /// Resets the integrators (e.g. at a new speed target).
    pub fn set_integral(&mut self, steer: f64) {
        self.integral = steer;
    }

    /// Steering-wheel angle from the path follower, updating its integrator over `h`.
    pub fn steer(&mut self, v: &Vehicle, x: &State, h: f64) -> f64 {
        let Some(path) = &self.path else {
            return 0.0;
        };
        let u = x[ix::U];
        let course = x[ix::PSI] + x[ix::V].atan2(u);
        let look = (u * self.preview_time).max(self.preview_min);
        let px = x[ix::X] + look * course.cos();
        let py = x[ix::Y] + look * course.sin();
        let (e, kappa) = path.error(px, py, look);
        let l = v.l();
        self.integral += self.ki * e * h;
        let delta = l * kappa + 2.0 * l / (look * look) * e + self.integral;
        self.hands(v.is * delta, h)
    }

    /// The neuromuscular lag and the rate limit acting on a steering-wheel command over `h`.
    fn hands(&mut self, cmd: f64, h: f64) -> f64 {
        let (mut f, mut out) = self.hands.unwrap_or((cmd, cmd));
        f += if self.lag > 0.0 {
            (cmd - f) * (1.0 - (-h / self.lag).exp())
        } else {
            cmd - f
        };
        let step = self.rate_limit * h;
        out = (out + (f - out).clamp(-step, step)).clamp(-STEERING_LOCK, STEERING_LOCK);
        self.hands = Some((f, out));
        out
    }

    /// Drive/brake force for a speed command, updating the integrator over `h`.
    pub fn drive(&mut self, v: &Vehicle, x: &State, cmd: SpeedCommand, h: f64) -> f64 {
        let u = x[ix::U];
        let res =
            v.body.rolling_resistance * v.m * G + 0.5 * v.body.air_density * v.body.cd_a * u * u;
        match cmd {
            SpeedCommand::Hold(target) => {
                let e = target - u;
                self.vintegral += self.kvi * e * h;
                v.m * (self.kv * e + self.vintegral) + res
            }
            SpeedCommand::Decelerate(d) => -v.m * d + res,
        }
    }

    /// Both commands.
    pub fn command(&mut self, v: &Vehicle, x: &State, cmd: SpeedCommand, h: f64) -> Input {
        Input {
            delta_s: self.steer(v, x, h),
            fx: self.drive(v, x, cmd, h),
        }
    }
}
