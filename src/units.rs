//! Unit conversions used across vdyn, below every module that computes: g, km/h, degrees.
//!
//! vdyn computes in SI units (m, s, rad, N); these are the only places where a value is
//! turned into the units a vehicle engineer reads (km/h, degrees, deg/g) or back.
//!
//! Two values of g are in use, on purpose, and kept apart by name:
//! - [`G`] = 9.81 m/s², the value of the exercise: the half-car's weights, the lateral
//!   acceleration in g of the handling study (understeer gradient in deg/g) and the virtual
//!   proving ground all use it, so the committed results are computed with it;
//! - [`G_STANDARD`] = 9.80665 m/s², standard gravity (ISO 80000-3): what a data logger means
//!   by a channel recorded "in g", used where vdyn recognises such a channel.
//!
//! The helpers keep the exact floating-point operation of the code they replaced
//! (`v / 3.6`, `v * 3.6`, `x * π / 180`), so results are bit-identical.

/// Gravitational acceleration of the exercise [m/s²] (see the module doc).
pub const G: f64 = 9.81;

/// Standard gravity, 9.80665 m/s² (ISO 80000-3): a channel recorded in g is scaled by this.
pub const G_STANDARD: f64 = 9.80665;

/// km/h per m/s.
pub const KMH_PER_MS: f64 = 3.6;

/// Degrees per radian, 180/π.
pub const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// Radians per degree, π/180.
pub const RAD_PER_DEG: f64 = std::f64::consts::PI / 180.0;

/// Speed in m/s from km/h: `kmh / 3.6`.
pub const fn kmh_to_ms(kmh: f64) -> f64 {
    kmh / KMH_PER_MS
}

/// Speed in km/h from m/s: `ms · 3.6`.
pub const fn ms_to_kmh(ms: f64) -> f64 {
    ms * KMH_PER_MS
}

/// Angle in radians from degrees, computed as `deg · π / 180` (in that order).
pub const fn deg_to_rad(deg: f64) -> f64 {
    deg * std::f64::consts::PI / 180.0
}

/// A gradient in rad/(m/s²) expressed in deg/g: `x · (G in degrees)`, with [`G`].
pub fn deg_per_g(rad_per_ms2: f64) -> f64 {
    rad_per_ms2 * G.to_degrees()
}
