//! Sensor zeros from a record's straight lead-in, the test engineer's habit before a
//! manoeuvre is compared with a model: the means of δ_s, a_y and r while the car still runs
//! straight are the sensors' offsets (steering-wheel zero, accelerometer bias, gyro bias),
//! since a car driving straight on a level road has zero steering, lateral acceleration and
//! yaw velocity. A linear model started at rest must see the record without them, or their
//! response is counted as the model's error.

use crate::io::handling::HandlingData;
use crate::signal;
use serde::Serialize;

/// Shortest straight lead-in the sensors are zeroed on [s].
pub const LEAD_IN_MIN: f64 = 0.5;

/// The straight lead-in of a record: the samples before the steering's 0.1 s moving mean
/// first leaves its starting value by 5% of the record's steering range, less one window so
/// that no part of the steering input is included (the mean keeps sensor noise below the
/// threshold). None: shorter than [`LEAD_IN_MIN`].
pub fn lead_in(d: &HandlingData) -> Option<usize> {
    let w = ((0.1 * d.fs).round() as usize).clamp(1, d.len());
    let s0 = signal::mean(&d.delta_s[..w]);
    let range = d.delta_s.iter().fold(0.0f64, |m, v| m.max((v - s0).abs()));
    let mut sum: f64 = d.delta_s[..w].iter().sum();
    let mut end = d.len();
    for i in w..d.len() {
        sum += d.delta_s[i] - d.delta_s[i - w];
        if (sum / w as f64 - s0).abs() > 0.05 * range {
            end = i + 1 - w;
            break;
        }
    }
    let end = end.saturating_sub(w);
    (end as f64 >= LEAD_IN_MIN * d.fs).then_some(end)
}

/// The zeros removed from a record: its lead-in and the channels' means over it.
#[derive(Clone, Copy, Debug, Serialize, PartialEq)]
pub struct Zeros {
    /// Duration of the straight lead-in [s].
    pub lead_in_s: f64,
    /// Steering-wheel zero [rad].
    pub delta_s: f64,
    /// Accelerometer zero [m/s²].
    pub ay: f64,
    /// Gyro zero [rad/s].
    pub r: f64,
}

/// Subtracts from δ_s, a_y and r their means over the first `m` samples.
pub fn subtract(d: &mut HandlingData, m: usize) -> Zeros {
    let mut z = [0.0; 3];
    for (zi, x) in z.iter_mut().zip([&mut d.delta_s, &mut d.ay, &mut d.r]) {
        *zi = signal::mean(&x[..m]);
        x.iter_mut().for_each(|v| *v -= *zi);
    }
    Zeros {
        lead_in_s: m as f64 / d.fs,
        delta_s: z[0],
        ay: z[1],
        r: z[2],
    }
}

/// Zeros δ_s, a_y and r on the record's straight lead-in; None (the record unchanged) when it
/// has none of at least [`LEAD_IN_MIN`].
pub fn zero_on_lead_in(d: &mut HandlingData) -> Option<Zeros> {
    lead_in(d).map(|m| subtract(d, m))
}
