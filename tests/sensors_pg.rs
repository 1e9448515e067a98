//! The proving ground's mounted sensors: the transforms against closed forms, the filters
//! against the bilinear Butterworth magnitude, delays and quantisation on the records, the
//! ideal variant bit-identical to the former ideal records, and bad `[sensors]` keys exit 2.

use crate::common;

use common::{assert_input_error, data_dir, vdyn, workspace};
use vdyn::synth::sensors::{self, Butterworth, Motion};
use vdyn::units::G;

/// A steady left circle: a_y = u r, no roll rate or acceleration, roll angle `phi`.
fn circle(u: f64, ay: f64, phi: f64) -> Motion {
    Motion {
        u,
        v: -0.01 * u,
        r: ay / u,
        ay,
        phi,
        ..Default::default()
    }
}

#[test]
fn body_fixed_accelerometer_on_a_steady_circle_reads_ay_cos_phi_plus_g_sin_phi() {
    // At 0.8 g with 4° of roll, as on a real car; the lever arm along x reads no extra
    // acceleration on a steady circle (ṙ = 0), so the reading is the tilt alone.
    let (ay, phi) = (0.8 * G, 4f64.to_radians());
    let m = circle(20.0, ay, phi);
    let rho = [0.4, 0.0, 0.0];
    let body = sensors::accelerometer_y(&m, rho, true);
    let closed = ay * phi.cos() + G * phi.sin();
    assert!((body - closed).abs() < 1e-12, "{body} vs {closed}");
    // g sin φ is 0.68 m/s², 9% of the signal, as the issue states.
    assert!((G * phi.sin() / ay - 0.087).abs() < 0.002);
    // Levelled: a_y itself.
    assert!((sensors::accelerometer_y(&m, rho, false) - ay).abs() < 1e-12);
    // A sensor y to the left of the CG: the centripetal term −r² y.
    let left = sensors::accelerometer_y(&circle(20.0, ay, 0.0), [0.0, 0.5, 0.0], false);
    assert!((left - (ay - (ay / 20.0).powi(2) * 0.5)).abs() < 1e-12);
    // Yaw acceleration ahead of the CG: + ṙ x.
    let mut m = circle(20.0, ay, 0.0);
    m.r_dot = 0.3;
    let ahead = sensors::accelerometer_y(&m, [1.5, 0.0, 0.0], false);
    assert!((ahead - (ay + 0.3 * 1.5)).abs() < 1e-12);
    // Roll acceleration below the CG (z < 0) adds − φ̈ z.
    let mut m = circle(20.0, 0.0, 0.0);
    m.phi_ddot = 2.0;
    let below = sensors::accelerometer_y(&m, [0.0, 0.0, -0.2], false);
    assert!((below - 0.4).abs() < 1e-12);
}

#[test]
fn accelerometer_at_the_truths_steady_roll_angle() {
    // truth.toml's roll gradient gives the steady roll at a_y = 4 m/s²; through a
    // body-fixed IMU the bundled car's a_y reads a_y cos φ + g sin φ, 4.2% above a_y
    // unloaded (the g sin φ of 0.043 rad of roll).
    let truth: toml::Value =
        toml::from_str(&std::fs::read_to_string(data_dir().join("truth.toml")).unwrap()).unwrap();
    for case in ["unloaded", "loaded"] {
        let k = truth["cases"][case]["roll"]["roll_gradient"]
            .as_float()
            .unwrap();
        let ay = 4.0;
        let phi = k * ay;
        let m = circle(100.0 / 3.6, ay, phi);
        let read = sensors::accelerometer_y(&m, [0.3, 0.0, -0.2], true);
        // The height term: −r² ρ'_y with ρ'_y = −ρz sin φ, tiny but exact.
        let r = ay / (100.0 / 3.6);
        let closed = (ay - r * r * 0.2 * phi.sin()) * phi.cos() + G * phi.sin();
        assert!((read - closed).abs() < 1e-12, "{case}: {read} vs {closed}");
        assert!(read / ay - 1.0 > 0.03, "{case}: {read}");
    }
}

#[test]
fn slip_sensor_ahead_of_the_cg_reads_beta_plus_x_r_over_u() {
    let m = circle(20.0, 4.0, 0.0);
    let beta = m.v.atan2(m.u);
    let (vx, bs) = sensors::slip_sensor(&m, [1.85, 0.0, 0.0]);
    // Exact: tan β_s = (v + r x)/u; to first order β_s − β = x r/u (here within 1e-5 rad,
    // the cubic terms of atan at β ≈ 0.03 rad).
    assert!((bs - ((m.v + m.r * 1.85) / m.u).atan()).abs() < 1e-14);
    assert!((bs - beta - 1.85 * m.r / m.u).abs() < 1e-5);
    assert!((vx - m.u).abs() < 1e-14);
    // A slip sensor to the left reads a lower speed: u − r y.
    let (vx, _) = sensors::slip_sensor(&m, [0.0, 0.8, 0.0]);
    assert!((vx - (m.u - m.r * 0.8)).abs() < 1e-12);
    // Roll rate with the sensor above the CG: − φ̇ z in the lateral velocity.
    let mut m = circle(20.0, 0.0, 0.0);
    m.v = 0.0;
    m.phi_dot = 0.1;
    let (_, bs) = sensors::slip_sensor(&m, [0.0, 0.0, 0.3]);
    assert!((bs - (-0.03f64 / 20.0).atan()).abs() < 1e-14);
}

#[test]
fn body_fixed_gyro_reads_r_cos_phi() {
    let m = circle(20.0, 6.0, 0.07);
    assert!((sensors::gyro_r(&m, true) - m.r * 0.07f64.cos()).abs() < 1e-15);
    assert_eq!(sensors::gyro_r(&m, false), m.r);
}

#[test]
fn butterworth_has_the_bilinear_butterworth_magnitude_and_unit_dc_gain() {
    // |H| = 1/sqrt(1 + (tan(ωh/2)/tan(ω_c h/2))^(2n)): the bilinear map of the analogue
    // Butterworth magnitude; −3 dB at the cut-off exactly (pre-warped).
    let h = 0.002;
    for order in 1..=6 {
        let fc = 25.0;
        let b = Butterworth::new(order, fc, h);
        for f in [0.0, 1.0, 10.0, 25.0, 60.0, 200.0] {
            let q = (std::f64::consts::PI * f * h).tan() / (std::f64::consts::PI * fc * h).tan();
            let want = 1.0 / (1.0 + q.powi(2 * order as i32)).sqrt();
            let got = b.gain(f, h).norm();
            assert!(
                (got - want).abs() < 1e-10,
                "n {order} f {f}: {got} vs {want}"
            );
        }
        // A constant input passes unchanged from the first sample (steady start).
        let y = b.apply(&[0.7; 50]);
        assert!(y.iter().all(|v| (v - 0.7).abs() < 1e-12), "n {order}");
        // A sine at the cut-off, after the transient, has 1/√2 of its amplitude.
        let x: Vec<f64> = (0..5000)
            .map(|k| (2.0 * std::f64::consts::PI * fc * k as f64 * h).sin())
            .collect();
        let y = b.apply(&x);
        let peak = y[4000..].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        // 20 samples per period: the sampled peak lies within cos(π/20) of the true one.
        assert!(
            peak <= 0.5f64.sqrt() + 1e-6 && peak > 0.5f64.sqrt() * 0.987,
            "n {order}: {peak}"
        );
    }
}

#[test]
fn delay_shifts_by_whole_and_fractional_steps() {
    let x: Vec<f64> = (0..100).map(|k| (0.37 * k as f64).sin()).collect();
    let y = sensors::delay(&x, 0.02, 0.002);
    // 10 steps exactly, the first value held before the start.
    for (k, v) in y.iter().enumerate() {
        assert_eq!(*v, x[k.saturating_sub(10)], "{k}");
    }
    // A ramp delayed by 2.5 steps is the ramp 2.5 lower (linear interpolation is exact).
    let ramp: Vec<f64> = (0..50).map(|k| 3.0 * k as f64).collect();
    let y = sensors::delay(&ramp, 0.005, 0.002);
    for (k, v) in y.iter().enumerate().skip(3) {
        assert!((v - 3.0 * (k as f64 - 2.5)).abs() < 1e-9, "{k}: {v}");
    }
}

#[test]
fn quantised_values_are_multiples_of_the_step() {
    let q = 0.1f64.to_radians();
    let x: Vec<f64> = (0..200).map(|k| 0.3 * (0.05 * k as f64).sin()).collect();
    let y = sensors::quantise(&x, q);
    for (a, b) in x.iter().zip(&y) {
        assert!((b / q - (b / q).round()).abs() < 1e-9);
        assert!((a - b).abs() <= q / 2.0 + 1e-15);
    }
}

/// A workspace with the data folder's configuration and the reference vehicle whose
/// `[sensors]` is `sensors` (the bundled one's noise-free, offsets and mounting replaced).
fn workspace_with_sensors(sensors: &str) -> crate::common::TempDir {
    let w = workspace();
    let text = std::fs::read_to_string(data_dir().join("reference_vehicle.toml")).unwrap();
    let start = text.find("[sensors]").unwrap();
    let end = text.find("[driver]").unwrap();
    let new = format!("{}{sensors}\n{}", &text[..start], &text[end..]);
    std::fs::write(w.path().join("data/reference_vehicle.toml"), new).unwrap();
    w
}

const QUIET: &str = "[sensors]\nnoise_ay = 0.0\nnoise_r = 0.0\nnoise_beta = 0.0\nnoise_delta_s = 0.0\nnoise_vx = 0.0\noffset_ay = 0.0\noffset_r = 0.0\noffset_beta = 0.0\noffset_delta_s = 0.0\n";

fn column(path: &std::path::Path, name: &str) -> Vec<f64> {
    let f = vdyn::io::mat::read(path).unwrap();
    f.get(name).unwrap().data.clone()
}

#[test]
fn a_delayed_channel_is_the_ideal_one_shifted_and_the_ideal_variant_is_todays() {
    // δ_s 20 ms late on the 100 Hz record: the ideal record shifted by two samples, bit for
    // bit; every other channel, with no mounting given for it, as recorded ideally.
    let w = workspace_with_sensors(&format!("{QUIET}[sensors.delay_s]\ndelta_s = 0.02\n"));
    let r = vdyn(w.path(), &["synth", "--out", "late"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = vdyn(w.path(), &["synth", "--out", "ideal", "--ideal-sensors"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let late = w.path().join("late/pseudo_random_unloaded.mat");
    let ideal = w.path().join("ideal/pseudo_random_unloaded.mat");
    let (dl, di) = (column(&late, "delta_s"), column(&ideal, "delta_s"));
    assert_eq!(dl.len(), di.len());
    for k in 2..dl.len() {
        assert_eq!(dl[k].to_bits(), di[k - 2].to_bits(), "sample {k}");
    }
    for c in ["ay", "r", "vx", "roll"] {
        assert!(column(&late, c) == column(&ideal, c), "{c} differs");
    }
    // The slip sensor, body-fixed even at the CG, reads the lateral velocity in its rolled
    // axes: tan β_s = v cos φ / u, within 1 − cos φ of the CG's β.
    let phi_max = column(&ideal, "roll")
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    for (bl, bi) in column(&late, "beta").iter().zip(column(&ideal, "beta")) {
        assert!(
            (bl - bi).abs() <= bi.abs() * (1.0 - phi_max.cos()) * 1.01 + 1e-15,
            "beta {bl} vs {bi}"
        );
    }
    let truth = std::fs::read_to_string(w.path().join("late/truth.toml")).unwrap();
    assert!(truth.contains("recording = \"mounted\""), "{truth}");
    let truth = std::fs::read_to_string(w.path().join("ideal/truth.toml")).unwrap();
    assert!(truth.contains("recording = \"ideal\""), "{truth}");
}

/// SHA-256 of the handling records the bundled proving ground writes through ideal sensors:
/// the ideal variant must stay that recording, bit for bit. They are the records written
/// before the mounted sensors were switched on, but for the proving ground's exact
/// rewritings since (the multisine read from its tabulated period, sin(2 atan x) as
/// 2x/(1 + x²) in the tyre's cornering stiffness): every channel within 2.5·10⁻¹³ of its
/// peak of those.
const IDEAL_RECORDS: [(&str, &str); 8] = [
    (
        "Jturn_loaded.mat",
        "9048a5d08a65fcb2b9f0f2b0d511b9c9e6aa3b894e3bf64924e1818fc55f4793",
    ),
    (
        "Jturn_unloaded.mat",
        "210700d3160f5bbc6ebb7e2b635eceb57ab8be170949da0482589148272291ed",
    ),
    (
        "lane_change_loaded.mat",
        "6c21abcb7c85b1a71b32ad97daad3fa3e8c1b8d5a9a8e1dbd7a3a77f3727be2e",
    ),
    (
        "lane_change_unloaded.mat",
        "94d486cebee50082836238fc19abf3f8e566cb07a1db02fb0dd194e5a141281b",
    ),
    (
        "pseudo_random_loaded.mat",
        "eea7c9f3fae0ba480e28c542073a0f0806453f7f28771598335826abdd8c21e8",
    ),
    (
        "pseudo_random_unloaded.mat",
        "991073e678adc1c10bf6298a87128edce1e808071407147c5aec0f92207994c4",
    ),
    (
        "steady_state_circular_loaded.mat",
        "b7a1a945db65c77c69f740421874307c62de972ff4e066c45d1ee8445085a42c",
    ),
    (
        "steady_state_circular_unloaded.mat",
        "6cbac3a51bf8b975b8f0cc95699e7f091e70cd202db1fccd4335803e200e20f4",
    ),
];

#[test]
fn ideal_sensors_give_the_former_ideal_records_and_the_bundled_ones_are_mounted() {
    // The bundled reference vehicle records through its mounted sensors; `--ideal-sensors`
    // and `recording = "ideal"` both give the ideal recording, byte for byte the records
    // committed before the mounting was switched on (their SHA-256 above). The road file
    // does not depend on the sensors and is the committed one.
    let w = workspace();
    let text = std::fs::read_to_string(data_dir().join("reference_vehicle.toml")).unwrap();
    assert!(
        !text.contains("\nrecording ="),
        "the bundled data are recorded ideally"
    );
    std::fs::copy(
        data_dir().join("reference_vehicle.toml"),
        w.path().join("data/reference_vehicle.toml"),
    )
    .unwrap();
    let r = vdyn(w.path(), &["synth", "--out", "flag", "--ideal-sensors"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let keyed = text.replace("[sensors]\n", "[sensors]\nrecording = \"ideal\"\n");
    std::fs::write(w.path().join("data/reference_vehicle.toml"), keyed).unwrap();
    let r = vdyn(w.path(), &["synth", "--out", "key"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for (name, sha) in IDEAL_RECORDS {
        for dir in ["flag", "key"] {
            let p = w.path().join(dir).join(name);
            assert_eq!(vdyn::io::fitfile::sha256(&p).unwrap(), sha, "{dir}/{name}");
        }
        let committed = std::fs::read(data_dir().join(name)).unwrap();
        assert!(
            committed != std::fs::read(w.path().join("flag").join(name)).unwrap(),
            "{name}: the committed record is the ideal one"
        );
    }
    let road = std::fs::read(data_dir().join("mroad.mat")).unwrap();
    assert!(road == std::fs::read(w.path().join("flag/mroad.mat")).unwrap());
}

#[test]
fn bad_sensor_keys_are_exit_2_with_the_key_and_its_range() {
    for (extra, key, range) in [
        (
            "imu_position_m = [-0.7, 0.0, 3.1]\n",
            "sensors.imu_position_m",
            "above the ground",
        ),
        (
            "imu_position_m = [-0.7, 1.2, 0.3]\n",
            "sensors.imu_position_m",
            "half the width",
        ),
        (
            "slip_sensor_position_m = [2.5, 0.0, 0.3]\n",
            "sensors.slip_sensor_position_m",
            "outside the car",
        ),
        (
            "[sensors.delay_s]\ndelta_s = -0.02\n",
            "sensors.delay_s.delta_s",
            "0 to 1 s",
        ),
        (
            "[sensors.delay_s]\nsteer = 0.02\n",
            "sensors.delay_s.steer",
            "no such channel",
        ),
        (
            "[sensors.filter.ay]\norder = 2\ncutoff_hz = 300.0\n",
            "sensors.filter.ay.cutoff_hz",
            "Nyquist",
        ),
        (
            "[sensors.filter.ay]\norder = 0\ncutoff_hz = 20.0\n",
            "sensors.filter.ay.order",
            "1 to 8",
        ),
        (
            "quantisation_delta_s = 0.1\n",
            "sensors.quantisation_delta_s",
            "1°",
        ),
    ] {
        let w = workspace_with_sensors(&format!("{QUIET}{extra}"));
        let r = vdyn(w.path(), &["synth", "--out", "x"]);
        assert_input_error(&r, key);
        assert!(r.stderr.contains(range), "{key}: {}", r.stderr);
        assert!(!w.path().join("x/truth.toml").exists());
    }
}
