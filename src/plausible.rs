//! The physical range of every number vdyn takes in, from a file or the command line.
//!
//! A value outside its range is not a vehicle: a mass of 1.7e308 kg, a cornering stiffness
//! typed in kN/rad, a speed of 1e-9 km/h. Such a value would make the numerics spin or
//! allocate without bound, or print NaN, so it is refused where it enters, with one line
//! naming the file (or option), the key, the value and its range:
//!
//! `error: fits/loaded.toml: vehicle.mass = 1e300 kg is outside the plausible range of a
//! vehicle mass [50, 100000] kg — …`
//!
//! The ranges are wide on purpose: they bound what any road vehicle (a light quadricycle to
//! a loaded truck) can be, not what the bundled car is. They are in SI units except where
//! a range says otherwise (speeds on the command line are km/h, slip angles degrees, as
//! the options take them). Every range is inclusive. [`ALL`] lists them;
//! `docs/robustness.md` carries [`markdown_table`] (a test keeps the two equal).
//!
//! Besides single values, [`work_size`] bounds the number of samples or points a command
//! would allocate, computed before anything is allocated.

use crate::error::{Error, Result};

/// The plausible range of one physical quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    /// The quantity, in words ("a vehicle mass").
    pub quantity: &'static str,
    /// Its unit, as printed after the numbers ("kg").
    pub unit: &'static str,
    /// Smallest plausible value.
    pub min: f64,
    /// Largest plausible value.
    pub max: f64,
    /// Where it applies (file keys and options), for the documentation.
    pub applies_to: &'static str,
}

const fn r(
    quantity: &'static str,
    unit: &'static str,
    min: f64,
    max: f64,
    applies_to: &'static str,
) -> Range {
    Range {
        quantity,
        unit,
        min,
        max,
        applies_to,
    }
}

/// Total mass of a vehicle (a quadricycle to a loaded truck).
pub const VEHICLE_MASS: Range = r(
    "a vehicle mass",
    "kg",
    50.0,
    100_000.0,
    "fit files `vehicle.mass`",
);
/// Mass on one axle (scales).
pub const AXLE_MASS: Range = r(
    "an axle mass",
    "kg",
    20.0,
    50_000.0,
    "vehicle.toml `cases.*.front_axle_mass`, `rear_axle_mass`; fit files `vehicle.*_axle_mass`",
);
/// Mass under one wheel of the half car.
pub const CORNER_MASS: Range = r(
    "a corner mass",
    "kg",
    10.0,
    25_000.0,
    "halfcar.toml `corner_mass_*`",
);
/// Unsprung mass of one wheel.
pub const UNSPRUNG_MASS: Range = r(
    "an unsprung mass",
    "kg",
    1.0,
    5_000.0,
    "halfcar.toml `unsprung_mass_*`",
);
/// Sprung mass taking part in roll, as a share of the case's mass.
pub const SPRUNG_SHARE: Range = r(
    "a sprung-mass share",
    "-",
    0.01,
    1.0,
    "vehicle.toml `roll.sprung_mass_share`",
);
/// Wheelbase.
pub const WHEELBASE: Range = r(
    "a wheelbase",
    "m",
    0.5,
    20.0,
    "vehicle.toml, halfcar.toml, fit files `wheelbase`",
);
/// Distance of the CG to an axle.
pub const CG_DISTANCE: Range = r(
    "a CG-to-axle distance",
    "m",
    0.01,
    20.0,
    "fit files `vehicle.a`, `vehicle.b`",
);
/// Steering ratio i_s = δ_s/δ.
pub const STEERING_RATIO: Range = r(
    "a steering ratio",
    "-",
    1.0,
    60.0,
    "vehicle.toml, fit files `steering_ratio`",
);
/// Yaw inertia I_zz of a vehicle.
pub const YAW_INERTIA: Range = r(
    "a yaw inertia",
    "kg m²",
    10.0,
    5.0e6,
    "fit files `yaw_inertia.izz`, `relaxation.izz`, `roll.izz`",
);
/// Pitch inertia of the (half) body.
pub const PITCH_INERTIA: Range = r(
    "a pitch inertia",
    "kg m²",
    1.0,
    5.0e6,
    "halfcar.toml `pitch_inertia`",
);
/// Roll inertia I_xx of the sprung mass.
pub const ROLL_INERTIA: Range = r(
    "a roll inertia",
    "kg m²",
    1.0,
    1.0e6,
    "vehicle.toml `roll.ixx`; fit files `roll.ixx`",
);
/// Height of the sprung CG above the roll axis.
pub const ROLL_ARM: Range = r(
    "a roll arm",
    "m",
    0.001,
    5.0,
    "vehicle.toml `roll.h`; fit files `roll.h`",
);
/// Suspension spring stiffness at the wheel.
pub const SPRING_STIFFNESS: Range = r(
    "a spring stiffness",
    "N/m",
    100.0,
    1.0e7,
    "halfcar.toml `spring_*`",
);
/// Damping coefficient at the wheel.
pub const DAMPING: Range = r(
    "a damping coefficient",
    "N s/m",
    1.0,
    1.0e6,
    "halfcar.toml `damper_*`",
);
/// Vertical stiffness of a tyre.
pub const TYRE_VERTICAL_STIFFNESS: Range = r(
    "a tyre vertical stiffness",
    "N/m",
    1.0e4,
    1.0e8,
    "halfcar.toml `tyre_stiffness`; brush.toml `c_z`",
);
/// Gravitational acceleration on the Earth's surface (9.78 to 9.83 m/s²).
pub const GRAVITY: Range = r(
    "the gravitational acceleration",
    "m/s²",
    9.7,
    9.9,
    "halfcar.toml `gravity`",
);
/// Cornering stiffness of one axle (C typed in kN/rad is below this range).
pub const CORNERING_STIFFNESS: Range = r(
    "an axle cornering stiffness",
    "N/rad",
    1.0e3,
    1.0e7,
    "fit files `cornering.c1`, `c2`, `axle.small_signal_c*`",
);
/// Lateral stiffness of an axle's tyres (relaxation length σ = C/k).
pub const LATERAL_STIFFNESS: Range = r(
    "an axle lateral stiffness",
    "N/m",
    1.0e3,
    1.0e8,
    "fit files `relaxation.k`, `roll.k`",
);
/// Free radius of a tyre.
pub const TYRE_RADIUS: Range = r("a tyre radius", "m", 0.05, 2.0, "brush.toml `r_f`");
/// Tread element stiffness per unit length of the brush model.
pub const TREAD_STIFFNESS: Range = r(
    "a tread stiffness",
    "N/m²",
    1.0e4,
    1.0e10,
    "brush.toml `c_p`; fit files `brush.params.c_p`, `axle.*.parameters.c_p`",
);
/// Friction coefficient of tyre and road.
pub const FRICTION: Range = r(
    "a friction coefficient",
    "-",
    0.01,
    3.0,
    "brush.toml `mu`; fit files `brush.params.mu`, `axle.*.parameters.mu`",
);
/// Scale of the empirical contact-length relation.
pub const CONTACT_SCALE: Range = r(
    "a contact-length scale",
    "-",
    0.05,
    20.0,
    "brush.toml `contact_scale`",
);
/// Magic Formula stiffness factor B of an axle.
pub const MF_B: Range = r(
    "a Magic Formula stiffness factor B",
    "1/rad",
    0.01,
    200.0,
    "fit files `axle.*.parameters.B`",
);
/// Magic Formula shape factor C.
pub const MF_C: Range = r(
    "a Magic Formula shape factor C",
    "-",
    0.05,
    5.0,
    "fit files `axle.*.parameters.C`",
);
/// Magic Formula peak force D of an axle.
pub const MF_D: Range = r(
    "a Magic Formula peak force D",
    "N",
    10.0,
    1.0e6,
    "fit files `axle.*.parameters.D`",
);
/// Magic Formula curvature factor E (E ≤ 1 keeps the curve single-valued).
pub const MF_E: Range = r(
    "a Magic Formula curvature factor E",
    "-",
    -50.0,
    1.0,
    "fit files `axle.*.parameters.E`",
);
/// Vertical load of one tyre.
pub const WHEEL_LOAD: Range = r(
    "a wheel load",
    "N",
    0.0,
    2.0e5,
    "`tyre brush --fz`; fit files `axle.*.fz_tyre`",
);
/// Largest wheel load of the contact-length table.
pub const WHEEL_LOAD_MAX: Range = r(
    "a largest wheel load",
    "N",
    1.0,
    2.0e5,
    "`tyre contact-length --fz-max`, `--step`",
);
/// Longitudinal slip κ (−1: locked wheel).
pub const SLIP_RATIO: Range = r(
    "a longitudinal slip",
    "-",
    -1.0,
    10.0,
    "`tyre brush --kappa`",
);
/// Side-slip angle, as the command line takes it.
pub const SLIP_ANGLE_DEG: Range = r(
    "a side-slip angle",
    "deg",
    -90.0,
    90.0,
    "`tyre brush --alpha` (the brush model's own check)",
);
/// Forward speed, as the command line takes it.
pub const SPEED_KMH: Range = r(
    "a vehicle speed",
    "km/h",
    0.5,
    500.0,
    "`sim --speed`, `eigen --speeds`, `halfcar step`, `road`, `optimise --speed`",
);
/// Duration of a simulation.
pub const DURATION: Range = r(
    "a simulated duration",
    "s",
    0.001,
    600.0,
    "`halfcar flat --duration`",
);
/// Length of a road or a distance along it.
pub const ROAD_LENGTH: Range = r(
    "a road length",
    "m",
    0.01,
    100_000.0,
    "`halfcar road --length`, `halfcar step --at`",
);
/// Height of a road step.
pub const STEP_HEIGHT: Range = r("a step height", "m", 0.0001, 1.0, "`halfcar step --height`");
/// Factor from a channel's stored values to SI units (its magnitude; the sign may flip).
pub const CHANNEL_SCALE: Range = r(
    "a channel scale factor (its magnitude)",
    "-",
    1.0e-9,
    1.0e9,
    "vehicle.toml `channels.*.scale`",
);

/// Height of a sensor above the ground.
pub const SENSOR_HEIGHT: Range = r(
    "a sensor height above the ground",
    "m",
    0.0,
    3.0,
    "vehicle.toml `sensors.*_position_m` z",
);
/// Delay of a measured channel (positive: it arrives late), a bus's or a filter's.
pub const CHANNEL_DELAY: Range = r(
    "a channel delay",
    "s",
    -0.5,
    0.5,
    "vehicle.toml `sensors.delay_s.*`",
);
/// Cut-off of a channel's anti-alias or smoothing filter.
pub const FILTER_CUTOFF: Range = r(
    "a filter cut-off frequency",
    "Hz",
    0.5,
    10_000.0,
    "vehicle.toml `sensors.filter.*.cutoff_hz`",
);
/// Peak body roll angle of a handling record (17°: more than a car rolls before it tips;
/// a roll angle in degrees exceeds it from 0.3° on).
pub const ROLL_ANGLE: Range = r(
    "a peak roll angle",
    "rad",
    0.0,
    0.3,
    "the `roll` channel of a handling file with `[sensors]`",
);
/// Steady roll gradient |φ/a_y| of a road vehicle (0 to 14°/g; soft SUVs and vans on a
/// tall CG reach 8-10°/g): in degrees a gradient is 57 times larger and leaves it from
/// 0.25°/g on.
pub const ROLL_GRADIENT: Range = r(
    "a roll gradient",
    "rad/(m/s²)",
    0.0,
    0.025,
    "the `roll` and `ay` channels of a handling file with `[sensors]`",
);

/// Every range, in the order of the documentation's table.
pub const ALL: &[&Range] = &[
    &VEHICLE_MASS,
    &AXLE_MASS,
    &CORNER_MASS,
    &UNSPRUNG_MASS,
    &SPRUNG_SHARE,
    &WHEELBASE,
    &CG_DISTANCE,
    &STEERING_RATIO,
    &YAW_INERTIA,
    &PITCH_INERTIA,
    &ROLL_INERTIA,
    &ROLL_ARM,
    &SPRING_STIFFNESS,
    &DAMPING,
    &TYRE_VERTICAL_STIFFNESS,
    &GRAVITY,
    &CORNERING_STIFFNESS,
    &LATERAL_STIFFNESS,
    &TYRE_RADIUS,
    &TREAD_STIFFNESS,
    &FRICTION,
    &CONTACT_SCALE,
    &MF_B,
    &MF_C,
    &MF_D,
    &MF_E,
    &WHEEL_LOAD,
    &WHEEL_LOAD_MAX,
    &SLIP_RATIO,
    &SLIP_ANGLE_DEG,
    &SPEED_KMH,
    &DURATION,
    &ROAD_LENGTH,
    &STEP_HEIGHT,
    &CHANNEL_SCALE,
    &SENSOR_HEIGHT,
    &CHANNEL_DELAY,
    &FILTER_CUTOFF,
    &ROLL_ANGLE,
    &ROLL_GRADIENT,
];

/// Largest number of samples (or points) one command allocates for one signal: 20 million
/// (160 MB per f64 signal; a 1 ms simulation of 5.5 hours).
pub const MAX_WORK: u64 = 20_000_000;

impl Range {
    /// True when `v` is finite and within the range.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite() && v >= self.min && v <= self.max
    }

    /// "[50, 100000] kg" ("[1, 60]" for a unitless quantity).
    pub fn text(&self) -> String {
        let unit = if self.unit == "-" {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        format!("[{}, {}]{unit}", num(self.min), num(self.max))
    }

    /// What is wrong with the value `v` ("1e300 kg is outside the plausible range of a
    /// vehicle mass, [50, 100000] kg"), or None when it is plausible.
    pub fn value_fault(&self, v: f64) -> Option<String> {
        if self.contains(v) {
            return None;
        }
        let unit = if self.unit == "-" {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        // "not positive" or "negative" said in words where the range excludes them.
        let not = if v <= 0.0 && self.min > 0.0 {
            "is not positive, "
        } else if v < 0.0 && self.min >= 0.0 {
            "is negative, "
        } else {
            "is "
        };
        Some(format!(
            "{}{unit} {not}outside the plausible range of {}, {}",
            num(v),
            self.quantity,
            self.text()
        ))
    }

    /// What is wrong with `key = v`, or None when it is plausible.
    pub fn fault(&self, key: &str, v: f64) -> Option<String> {
        self.value_fault(v).map(|f| format!("{key} = {f}"))
    }

    /// Checks `key = v` of `source` (a file or an option); the error's hint is `todo`.
    pub fn check_or(&self, source: &str, key: &str, v: f64, todo: &str) -> Result<()> {
        match self.fault(key, v) {
            None => Ok(()),
            Some(what) => Err(Error::input(source, what, todo)),
        }
    }

    /// Checks `key = v` of `source` with the hint to check the value and its unit.
    pub fn check(&self, source: &str, key: &str, v: f64) -> Result<()> {
        self.check_or(source, key, v, CHECK_UNIT)
    }

    /// Checks an option's value: the error names the option.
    pub fn check_option(&self, option: &str, v: f64) -> Result<()> {
        match self.value_fault(v) {
            None => Ok(()),
            Some(what) => Err(Error::input(
                option,
                what,
                format!("give a value in {}", self.text()),
            )),
        }
    }
}

/// The hint of a value out of its range in a user's file.
pub const CHECK_UNIT: &str = "check the value and its unit (vdyn reads SI units: kg, m, N, s, rad)";

/// A number as a user wrote it: plain for ordinary magnitudes, exponent otherwise.
pub fn num(v: f64) -> String {
    if v == 0.0 || (v.is_finite() && (1e-4..1e7).contains(&v.abs())) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// The number of samples of `length / step` (+1), refused past [`MAX_WORK`] before anything
/// is allocated; `what` names the option(s) that set it.
pub fn work_size(what: &str, length: f64, step: f64) -> Result<usize> {
    let n = length / step;
    if n.is_finite() && n >= 0.0 && n < MAX_WORK as f64 {
        return Ok(n as usize + 1);
    }
    Err(Error::input(
        what,
        format!(
            "{} samples would be computed ({} / {}), more than the limit of {}",
            num(n.floor()),
            num(length),
            num(step),
            num(MAX_WORK as f64)
        ),
        "shorten the run or raise the speed",
    ))
}

/// Consistency of two values that must agree: |x − y| ≤ tol, else one line naming both.
pub fn agree(source: &str, what: &str, x: f64, y: f64, tol: f64, todo: &str) -> Result<()> {
    if (x - y).abs() <= tol {
        return Ok(());
    }
    Err(Error::input(
        source,
        format!(
            "{what}: {} ≠ {} (they must agree within {tol:.1e})",
            num(x),
            num(y)
        ),
        todo,
    ))
}

/// The documentation's table of the ranges (a test keeps docs/robustness.md equal to it).
pub fn markdown_table() -> String {
    let mut t = String::from("| quantity | range | where |\n|---|---|---|\n");
    for r in ALL {
        t.push_str(&format!(
            "| {} | {} | {} |\n",
            r.quantity,
            r.text(),
            r.applies_to
        ));
    }
    t.push_str(&format!(
        "| samples or points of one signal | at most {} | every simulation, table and range |\n",
        num(MAX_WORK as f64)
    ));
    t
}
