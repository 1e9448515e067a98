//! The correction of measured channels to the CG and the road frame ([sensors] of
//! vehicle.toml), checked against records built by this test's own forward model of the
//! mounted sensors (independent of the correction's code path):
//!
//! - a steady circle at known a_y, r, φ read by a body-fixed IMU at ρ and a slip sensor
//!   ahead of the CG: recovered to 2e-3 m/s² (steady: every derivative is zero; what is left is
//!   the neglected r² ρz sin φ of the lever arm turned with the body);
//! - a sinusoidal manoeuvre at 1 Hz (r, φ, a_y sinusoids): the forward model turns the
//!   lever arm with the body (ρ rotated by φ) and differentiates in closed form; the
//!   correction's neglected φ ρ ṙ terms and its derivative's 1.8% gain loss at 2 Hz bound
//!   the error to 1% of the a_y amplitude;
//! - known delays: an integer-sample delay is removed exactly and the record shortened;
//! - the command line: a roll channel in degrees and an IMU beyond the car are refused
//!   (exit 2, key and range); without [sensors] inspect names the uncorrected effects with
//!   their sizes.

// The forward model indexes several channels by sample.
#![allow(clippy::needless_range_loop)]

use crate::common;

use common::*;
use std::f64::consts::PI;
use std::path::PathBuf;
use vdyn::io::mat::MatArray;
use vdyn::measurement::HandlingData;
use vdyn::signal::mounting::{correct, Mounting, RollSource};

const G: f64 = vdyn::units::G;

fn record(
    t: Vec<f64>,
    vx: Vec<f64>,
    ay: Vec<f64>,
    r: Vec<f64>,
    beta: Vec<f64>,
    roll: Vec<f64>,
) -> HandlingData {
    let n = t.len();
    HandlingData {
        path: PathBuf::from("forward.mat"),
        t,
        vx,
        ay,
        r,
        delta_s: vec![0.0; n],
        beta: Some(beta),
        run: None,
        roll: Some(roll),
        fs: 100.0,
    }
}

/// The forward model: what a body-fixed accelerometer at ρ (body axes, from the CG) reads
/// when the CG accelerates at a_cg (road-parallel y) with roll φ, roll rate p, roll
/// acceleration ṗ, yaw rate r and yaw acceleration ṙ. The lever arm is turned with the body
/// (ρ_w = R_x(φ) ρ), the rigid-body terms α × ρ_w + ω × (ω × ρ_w) with ω = (p, 0, r), and
/// the specific force (a − g) projected on the body's y axis (0, cos φ, sin φ).
fn imu_reads(rho: [f64; 3], a_cg: f64, phi: f64, p: f64, p_dot: f64, r: f64, r_dot: f64) -> f64 {
    let (s, c) = phi.sin_cos();
    let rw = [rho[0], c * rho[1] - s * rho[2], s * rho[1] + c * rho[2]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let w = [p, 0.0, r];
    let alpha = [p_dot, 0.0, r_dot];
    let t1 = cross(alpha, rw);
    let t2 = cross(w, cross(w, rw));
    let ay = a_cg + t1[1] + t2[1];
    let az = t1[2] + t2[2] + G;
    c * ay + s * az
}

/// The slip sensor at ρ_s, fixed to the body rolled by φ, reads atan of its lateral (in the
/// body's y axis) over its forward velocity.
fn slip_reads(rho: [f64; 3], u: f64, beta: f64, p: f64, r: f64, phi: f64) -> f64 {
    let v = u * beta.tan();
    ((v + r * rho[0] - p * rho[2]) * phi.cos() / (u - r * rho[1])).atan()
}

#[test]
fn a_steady_circle_read_by_a_body_fixed_imu_off_the_cg_and_a_slip_sensor_ahead_is_recovered() {
    let (u, r, beta, k) = (20.0, 0.35, -0.01, 0.0075);
    let a = u * r; // 7 m/s²
    let phi = k * a;
    let rho = [0.45, -0.3, -0.25];
    let slip = [1.8, 0.0, 0.1];
    let n = 200;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / 100.0).collect();
    let ay_s = imu_reads(rho, a, phi, 0.0, 0.0, r, 0.0);
    // The gyro turns with the body: it reads r cos φ.
    let mut d = record(
        t,
        vec![u; n],
        vec![ay_s; n],
        vec![r * phi.cos(); n],
        vec![slip_reads(slip, u, beta, 0.0, r, phi); n],
        vec![phi; n],
    );
    let m = Mounting {
        imu: Some((rho, true)),
        slip: Some(slip),
        g: G,
        ..Default::default()
    };
    let e = correct(&mut d, &m);
    assert_eq!(e.roll, RollSource::Channel);
    for k in 0..n {
        // The correction keeps ρ in body axes: the forward model's r² ρz sin φ (0.0016 m/s²
        // here) is the neglected term of order φ.
        assert!((d.ay[k] - a).abs() < 2e-3, "a_y {} against {a}", d.ay[k]);
        assert!((d.r[k] - r).abs() < 1e-12);
        // The correction keeps the tangents and the roll: exact on a steady circle (p = 0).
        assert!((d.beta.as_ref().unwrap()[k] - beta).abs() < 1e-9);
    }
    // The contamination removed at 7 m/s²: g sin φ (cos φ ≈ 1) ≈ 0.51 m/s², and the lever arm
    // r² ρy = −0.037 m/s².
    // (plus a_y (1/cos φ − 1) = 0.0097 m/s²).
    assert!((e.frame + G * phi.sin()).abs() < 0.012, "{e:?}");
    // (with the gyro's r cos φ: r² ρy sin²φ = 1e-4 m/s² less).
    assert!((e.lever - r * r * rho[1]).abs() < 2e-4, "{e:?}");
    // The slip sensor 1.8 m ahead read ρx r/u = 0.0315 rad more.
    let (_, _, db) = e.beta.unwrap();
    assert!((db + slip[0] * r / u).abs() < 1e-4, "{db}");
}

#[test]
fn a_sinusoidal_manoeuvre_is_recovered_to_one_percent_of_its_lateral_acceleration() {
    let (u, f) = (25.0, 1.0);
    let w = 2.0 * PI * f;
    let (r0, phi0, lag) = (0.25, 0.04, 0.3);
    let rho = [0.5, 0.2, -0.3];
    let n = 1000;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / 100.0).collect();
    let r: Vec<f64> = t.iter().map(|t| r0 * (w * t).sin()).collect();
    let r_dot: Vec<f64> = t.iter().map(|t| r0 * w * (w * t).cos()).collect();
    let phi: Vec<f64> = t.iter().map(|t| phi0 * (w * t - lag).sin()).collect();
    let p: Vec<f64> = t.iter().map(|t| phi0 * w * (w * t - lag).cos()).collect();
    let p_dot: Vec<f64> = t
        .iter()
        .map(|t| -phi0 * w * w * (w * t - lag).sin())
        .collect();
    // a_y = u (β̇ + r) with a small β in phase lag.
    let a: Vec<f64> = t
        .iter()
        .map(|t| u * r0 * (w * t).sin() + 0.4 * (w * t - 0.2).cos())
        .collect();
    let ay_s: Vec<f64> = (0..n)
        .map(|k| imu_reads(rho, a[k], phi[k], p[k], p_dot[k], r[k], r_dot[k]))
        .collect();
    let r_s: Vec<f64> = (0..n).map(|k| r[k] * phi[k].cos()).collect();
    let mut d = record(t, vec![u; n], ay_s.clone(), r_s, vec![0.0; n], phi.clone());
    let m = Mounting {
        imu: Some((rho, true)),
        g: G,
        ..Default::default()
    };
    correct(&mut d, &m);
    let amp = u * r0;
    let (mut worst, mut raw) = (0.0f64, 0.0f64);
    for k in 10..n - 10 {
        worst = worst.max((d.ay[k] - a[k]).abs());
        raw = raw.max((ay_s[k] - a[k]).abs());
    }
    // Uncorrected, the sensor is off by g φ0 ≈ 0.39 m/s² (6%); corrected within 1%.
    assert!(raw > 0.05 * amp, "{raw}");
    assert!(worst < 0.01 * amp, "worst error {worst} m/s² against {amp}");
}

#[test]
fn a_known_delay_is_removed_exactly_and_shortens_the_record() {
    let n = 300;
    let t: Vec<f64> = (0..n).map(|i| i as f64 / 100.0).collect();
    let truth: Vec<f64> = t.iter().map(|t| (2.0 * PI * 0.7 * t).sin()).collect();
    // δ_s 20 ms late: recorded δ(t) = δ_true(t − 0.02).
    let late: Vec<f64> = t
        .iter()
        .map(|t| (2.0 * PI * 0.7 * (t - 0.02)).sin())
        .collect();
    let mut d = record(
        t.clone(),
        vec![20.0; n],
        truth.clone(),
        truth.clone(),
        vec![0.0; n],
        vec![0.0; n],
    );
    d.delta_s = late;
    let m = Mounting {
        delays: [0.02, 0.0, 0.0, 0.0, 0.0, 0.0],
        g: G,
        ..Default::default()
    };
    let e = correct(&mut d, &m);
    assert_eq!(e.trimmed, (0, 2));
    assert_eq!(d.t.len(), 298);
    for k in 0..298 {
        assert!((d.delta_s[k] - truth[k]).abs() < 1e-12);
        assert_eq!(d.ay[k], truth[k]);
    }
}

fn vehicle_with(sensors: &str) -> tempfile::TempDir {
    let w = workspace();
    let p = w.path().join("data/vehicle.toml");
    let mut text = std::fs::read_to_string(&p).unwrap();
    text.push_str(sensors);
    std::fs::write(&p, text).unwrap();
    w
}

#[test]
fn an_imu_beyond_the_car_and_a_roll_channel_in_degrees_are_refused_with_key_and_range() {
    let w = vehicle_with("\n[sensors]\nimu_position_m = [-7.0, 0.0, 0.3]\n");
    let src = data_dir().join("Jturn_loaded.mat");
    let r = vdyn(w.path(), &["inspect", src.to_str().unwrap()]);
    assert_input_error(
        &r,
        "sensors.imu_position_m x = -7 m is outside the car, [-4.010, 1.500] m",
    );

    let w = vehicle_with("\n[sensors]\nimu_position_m = [-1.0, 0.0, 0.3]\n");
    let mut a = handling_arrays(600);
    let ay = a[2].data.clone();
    a.push(MatArray::column(
        "roll",
        ay.iter().map(|v| (0.0006 * v).to_degrees()).collect(),
    ));
    let p = w.path().join("data/Jturn_loaded.mat");
    write_mat(&p, &a);
    let r = vdyn(w.path(), &["inspect", p.to_str().unwrap()]);
    assert_input_error(&r, "roll / ay (roll gradient) = ");
    assert!(r.stderr.contains("[0, 0.025] rad/(m/s²)"), "{}", r.stderr);
}

#[test]
fn without_sensors_inspect_names_the_uncorrected_effects_with_their_sizes() {
    let w = workspace();
    let src = data_dir().join("steady_state_circular_loaded.mat");
    let r = vdyn(
        w.path(),
        &["--data-dir", "data", "inspect", src.to_str().unwrap()],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout
            .contains("mounting: none: channels taken as at the CG, road frame, simultaneous"),
        "{}",
        r.stdout
    );
    // The bundled records carry a roll channel: its gradient sizes the contamination of a
    // body-fixed IMU.
    assert!(
        r.stdout
            .contains("uncorrected: a_y not corrected for roll: if the IMU is body-fixed it reads"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("(the record's roll gradient)"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout
            .contains("uncorrected: β taken as at the CG: a slip sensor 1 m ahead of it reads"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("uncorrected: no channel delay removed: 10 ms between δ_s and the responses lags them 7.2° at 2 Hz"), "{}", r.stdout);
}
