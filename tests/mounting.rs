//! The correction of measured channels to the CG and the road frame ([sensors] of
//! vehicle.toml), checked against records built by this test's own forward model of the
//! mounted sensors (independent of the correction's code path):
//!
//! - a steady circle at known a_y, r, φ read by a body-fixed IMU at ρ and a slip sensor
//!   ahead of the CG: recovered to 2e-3 m/s² (steady: every derivative is zero; what is left is
//!   the neglected r² ρz sin φ of the lever arm turned with the body);
//! - a sinusoidal manoeuvre at 1 Hz (r, φ, a_y sinusoids): the forward model turns the
//!   lever arm with the body (ρ rotated by φ) and differentiates in closed form; the
//!   correction's neglected φ ρ ṙ terms and its derivative's gain loss bound the error to 1%
//!   of the a_y amplitude;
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
    // ṗ is the derivative of p, each over ±ROLL_HALF_WINDOW_S; the first and last M samples
    // of each hold the nearest full window's value, so 2M samples at each end are not the
    // interior's.
    let ends = 2 * (vdyn::signal::mounting::ROLL_HALF_WINDOW_S * 100.0).round() as usize;
    for k in ends..n - ends {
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

fn vehicle_with(sensors: &str) -> crate::common::TempDir {
    let w = workspace();
    let p = w.path().join("data/vehicle.toml");
    strip_sensors(&p);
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

/// The number just before `unit` in `line`, searched after `after`.
fn number_before(line: &str, after: &str, unit: &str) -> f64 {
    let rest = &line[line
        .find(after)
        .unwrap_or_else(|| panic!("no '{after}' in {line}"))
        + after.len()..];
    let end = rest
        .find(unit)
        .unwrap_or_else(|| panic!("no '{unit}' in {rest}"));
    let head = rest[..end].trim_end();
    let start = head
        .rfind(|c: char| !(c.is_ascii_digit() || c == '.' || c == '-' || c == '+'))
        .map_or(0, |i| i + 1);
    head[start..]
        .parse()
        .unwrap_or_else(|_| panic!("no number before '{unit}' in {line}"))
}

/// Removes every `[sensors…]` table from the vehicle.toml at `path`.
fn strip_sensors(path: &std::path::Path) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut stripped = String::new();
    let mut inside = false;
    for l in text.lines() {
        if l.trim_start().starts_with('[') {
            inside = l.trim_start().starts_with("[sensors");
        }
        if !inside {
            stripped.push_str(l);
            stripped.push('\n');
        }
    }
    assert_ne!(stripped.len(), text.len(), "{path:?} has no [sensors]");
    std::fs::write(path, stripped).unwrap();
}

/// Section 2s of the markdown report `vdyn report` writes for the data folder of `w`: the
/// bundled records, or (`ideal`) the same programme recorded through ideal sensors.
fn section_2s(w: &std::path::Path, ideal: bool) -> String {
    for e in std::fs::read_dir(data_dir()).unwrap() {
        let e = e.unwrap();
        let n = e.file_name().to_string_lossy().to_string();
        if n.ends_with(".mat") || n == "truth.toml" || n == "reference_vehicle.toml" {
            std::fs::copy(e.path(), w.join("data").join(&n)).unwrap();
        }
    }
    if ideal {
        let r = vdyn(w, &["synth", "--ideal-sensors"]);
        assert_eq!(r.code, 0, "{}", r.stderr);
    }
    let r = vdyn(w, &["report", "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let md = std::fs::read_to_string(w.join("results/report.md")).unwrap();
    let start = md.find("## 2s ").expect("no section 2s");
    let end = md[start..].find("\n## 2a ").expect("2a after 2s") + start;
    md[start..end].to_string()
}

/// The report's section 2s states, per handling record, what `[sensors]` corrected and by
/// how much (the bundled data and their table), or what was left uncorrected with its size
/// (ideal-sensor records of the same programme without the table): every row checked
/// against what the table and the axle masses give independently.
#[test]
fn the_report_shows_the_corrections_and_without_the_table_the_uncorrected_effects() {
    let records = [
        "steady_state_circular",
        "pseudo_random",
        "Jturn",
        "lane_change",
    ];
    let w = workspace();
    let s = section_2s(w.path(), false);
    assert!(
        s.contains("Table 2s.1: corrections applied to each handling record"),
        "{s}"
    );
    // The filters' group delay √2/(2π f_c) of a 2nd-order Butterworth at 25 and 20 Hz.
    let tau = |fc: f64| 1e3 * 2f64.sqrt() / (2.0 * PI * fc);
    let vt: toml::Value =
        toml::from_str(&std::fs::read_to_string(data_dir().join("vehicle.toml")).unwrap()).unwrap();
    let l = vt["vehicle"]["wheelbase"].as_float().unwrap();
    for case in ["unloaded", "loaded"] {
        let c = &vt["cases"][case];
        let (mf, mr) = (
            c["front_axle_mass"].as_float().unwrap(),
            c["rear_axle_mass"].as_float().unwrap(),
        );
        let a = l * mr / (mf + mr);
        let h = c
            .get("geometry")
            .and_then(|g| g.get("cg_height"))
            .or_else(|| vt["geometry"].get("cg_height"))
            .and_then(|v| v.as_float())
            .unwrap();
        let imu = vt["sensors"]["imu_position_m"].as_array().unwrap();
        let x = imu[0].as_float().unwrap();
        let z = imu[2].as_float().unwrap();
        let lever = format!("IMU {:+.2} m, +0.00 m, {:+.2} m from the CG", x + a, z - h);
        let slip = vt["sensors"]["slip_sensor_position_m"].as_array().unwrap()[0]
            .as_float()
            .unwrap()
            + a;
        for rec in records {
            let rows: Vec<&str> = s
                .lines()
                .filter(|l| l.starts_with(&format!("| {case} | {}", rec.replace('_', "\\_"))))
                .collect();
            let has = |needle: &str| {
                assert!(
                    rows.iter().any(|r| r.contains(needle)),
                    "{case} {rec}: no '{needle}' in {rows:#?}"
                )
            };
            has("delta\\_s: 20.0 ms delay removed, 2 samples dropped");
            has(&format!(
                "ay: {:.1} ms delay removed (the filter's group delay)",
                tau(25.0)
            ));
            has(&format!(
                "beta: {:.1} ms delay removed (the filter's group delay)",
                tau(20.0)
            ));
            has(&lever);
            has("roll channel)");
            has(&format!("β: slip sensor {slip:.2} m ahead of the CG"));
            // The steady runs: corrected a_y agrees with u r (the other records have no
            // steady stretch of 0.5 s, or one that agrees).
            if rec == "steady_state_circular" {
                has(": they agree");
            }
            assert!(!rows.iter().any(|r| r.contains("disagree")), "{rows:#?}");
            assert!(
                !rows.iter().any(|r| r.contains("not corrected")),
                "{rows:#?}"
            );
        }
    }

    // Without the table: the bundled records are refused by the small-signal fit (the slip
    // sensor ahead bends β(a_y); tests/mounted_records.rs), so the report is made of the
    // same programme recorded through ideal sensors, where every effect is sized from its
    // record.
    let w = workspace();
    strip_sensors(&w.path().join("data/vehicle.toml"));
    let s = section_2s(w.path(), true);
    assert!(
        s.contains("Table 2s.1: effects left uncorrected in each handling record"),
        "{s}"
    );
    assert!(s.contains("vehicle.toml has no \\[sensors\\] table"), "{s}");
    for case in ["unloaded", "loaded"] {
        for rec in records {
            let rows: Vec<&str> = s
                .lines()
                .filter(|l| l.starts_with(&format!("| {case} | {}", rec.replace('_', "\\_"))))
                .collect();
            // The steady circle places its slip sensor (ideal: at the CG, the interval
            // holds 0); the dynamic records size it per metre.
            let slip = if rec == "steady_state_circular" {
                let row = rows
                    .iter()
                    .find(|r| r.contains("β consistent with a slip sensor at the CG ("));
                let row =
                    row.unwrap_or_else(|| panic!("{case} {rec}: no slip estimate in {rows:#?}"));
                let (_, lo, hi) = estimate(row, "ahead of it");
                assert!(lo <= 0.0 && 0.0 <= hi, "{row}");
                "| not corrected | β consistent with a slip sensor at the CG ("
            } else {
                "| not corrected | β taken as at the CG: a slip sensor 1 m ahead of it reads"
            };
            for needle in [
                "| not corrected | a\\_y not corrected for roll: if the IMU is body-fixed it reads",
                slip,
                "| not corrected | no channel delay removed: ",
            ] {
                let row = rows.iter().find(|r| r.contains(needle));
                let row = row.unwrap_or_else(|| panic!("{case} {rec}: no '{needle}' in {rows:#?}"));
                assert!(row.chars().any(|c| c.is_ascii_digit()), "{row}");
            }
            assert!(
                !rows.iter().any(|r| r.contains("| corrected |")),
                "{rows:#?}"
            );
        }
    }
}

#[test]
fn without_sensors_inspect_names_the_uncorrected_effects_with_their_sizes() {
    // The bundled records are taken through a body-fixed IMU, a slip sensor ahead of the CG
    // and a late steering angle; read with data/vehicle.toml stripped of its [sensors]
    // tables, inspect must name each effect with its size, checked against the truth.
    let w = workspace();
    strip_sensors(&w.path().join("data/vehicle.toml"));
    let src = data_dir().join("steady_state_circular_loaded.mat");
    let r = vdyn(
        w.path(),
        &["--data-dir", "data", "inspect", src.to_str().unwrap()],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = &r.stdout;
    assert!(
        out.contains("mounting: none: channels taken as at the CG, road frame, simultaneous"),
        "{out}"
    );
    let line = |needle: &str| {
        out.lines()
            .find(|l| l.contains(needle))
            .unwrap_or_else(|| panic!("no '{needle}' in {out}"))
            .to_string()
    };
    // Roll: the contamination g sin φ at the largest measured |a_y| = a_s, sized from the
    // record's roll channel; the truth's roll gradient K (over the true a_y) gives
    // g K a_s/(1 + g K). 3%: the roll channel's noise and offset and the nonlinear roll at
    // 0.9 g move the record's own gradient by about 1%.
    let truth: toml::Value =
        toml::from_str(&std::fs::read_to_string(data_dir().join("truth.toml")).unwrap()).unwrap();
    let k = truth["cases"]["loaded"]["roll"]["roll_gradient"]
        .as_float()
        .unwrap();
    let roll = line("uncorrected: a_y not corrected for roll: if the IMU is body-fixed it reads");
    assert!(roll.contains("(the record's roll gradient)"), "{roll}");
    let size = number_before(&roll, "reads", "m/s²");
    let a_s = number_before(&roll, "high at", "m/s²");
    let want = G * k * a_s / (1.0 + G * k);
    assert!((size / want - 1.0).abs() < 0.03, "{size} vs {want}: {roll}");
    // The steady runs' a_y reads g K above u r, as the body-fixed IMU's roll explains
    // (the lever arm adds nothing on a steady circle).
    let kin = line("steady a_y reads");
    assert!(
        kin.contains("as a body-fixed IMU's roll contamination would"),
        "{kin}"
    );
    let q = number_before(&kin, "reads", "±");
    assert!(
        (q / (100.0 * G * k) - 1.0).abs() < 0.03,
        "{q}% vs g K {}%",
        100.0 * G * k
    );
    // The slip sensor's position from the runs below the linear range's 4 m/s²: its 95%
    // interval must hold the truth's lever arm (ahead of this case's CG) and exclude 0.
    let truth_x = truth["cases"]["loaded"]["sensors"]["slip_sensor_lever_arm_m"][0]
        .as_float()
        .unwrap();
    let slip = line("uncorrected: β reads as a slip sensor");
    let (x, lo, hi) = estimate(&slip, "ahead of the CG");
    assert!(
        lo <= truth_x && truth_x <= hi && lo > 0.0,
        "{truth_x}: {slip}"
    );
    assert!((x - truth_x).abs() < 0.1, "{x} vs {truth_x}: {slip}");
    assert!(
        slip.contains("give [sensors] slip_sensor_position_m"),
        "{slip}"
    );
    // The delay: sized by the FRF fit, whose fit file (none in this workspace) is named; the
    // scale 10 ms lags by 360° · 2 Hz · 0.01 s = 7.2°.
    let delay = line("uncorrected: no channel delay removed:");
    assert!(
        delay.contains("estimated by `vdyn fit frf --relaxation` (its delay test)"),
        "{delay}"
    );
    assert!(
        delay.contains("there is no fit file fits/loaded.toml yet"),
        "{delay}"
    );
    assert!(
        delay.contains("each 10 ms of delay lags the responses 7.2° at 2 Hz"),
        "{delay}"
    );

    // A dynamic record: no runs to place the slip sensor; r/u at the record's largest |r/u|,
    // computed here from its channels, sizes it per metre.
    let src = data_dir().join("pseudo_random_loaded.mat");
    let r = vdyn(
        w.path(),
        &["--data-dir", "data", "inspect", src.to_str().unwrap()],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let out = &r.stdout;
    let f = vdyn::io::mat::read(&src).unwrap();
    let (rr, u) = (&f.get("r").unwrap().data, &f.get("vx").unwrap().data);
    let per_metre = rr
        .iter()
        .zip(u)
        .filter(|(_, u)| **u >= 1.0)
        .fold(0.0f64, |m, (r, u)| m.max((r / u).abs()));
    let slip = out
        .lines()
        .find(|l| {
            l.contains("uncorrected: β taken as at the CG: a slip sensor 1 m ahead of it reads")
        })
        .unwrap_or_else(|| panic!("no per-metre slip line in {out}"));
    let printed = number_before(slip, "reads", "rad more");
    assert!(
        (printed - per_metre).abs() <= 5e-5,
        "{printed} vs {per_metre}"
    );

    // After the relaxation fit, the delay its delay test found is the fit file's.
    for f in [
        "steady_state_circular_loaded.mat",
        "pseudo_random_loaded.mat",
    ] {
        std::fs::copy(data_dir().join(f), w.path().join("data").join(f)).unwrap();
    }
    for args in [
        ["fit", "cornering", "--case", "loaded"].as_slice(),
        ["fit", "frf", "--relaxation", "--case", "loaded"].as_slice(),
    ] {
        let mut a = vec!["--data-dir", "data"];
        a.extend_from_slice(args);
        let r = vdyn(w.path(), &a);
        assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    }
    let fit: toml::Value =
        toml::from_str(&std::fs::read_to_string(w.path().join("fits/loaded.toml")).unwrap())
            .unwrap();
    let d = &fit["relaxation"]["delay_s"];
    let ci = d["ci95"].as_array().unwrap();
    let want = format!(
        "the relaxation fit in fits/loaded.toml found δ_s {:.1} ms late [{:.1}, {:.1}] (95%)",
        1e3 * d["value"].as_float().unwrap(),
        1e3 * ci[0].as_float().unwrap(),
        1e3 * ci[1].as_float().unwrap()
    );
    let r = vdyn(
        w.path(),
        &["--data-dir", "data", "inspect", src.to_str().unwrap()],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains(&want), "no '{want}' in {}", r.stdout);
}

/// The slip-sensor estimate "X [lo, hi] m" of a line, before `after`'s text.
/// (Markdown's escapes removed.)
fn estimate(line: &str, after: &str) -> (f64, f64, f64) {
    let line = line.replace('\\', "");
    let head = &line[..line
        .find(after)
        .unwrap_or_else(|| panic!("no '{after}' in {line}"))];
    let x = number_before(head, "slip sensor", "[");
    let inside = &head[head.find('[').unwrap() + 1..head.find(']').unwrap()];
    let mut it = inside.split(',').map(|v| v.trim().parse::<f64>().unwrap());
    (x, it.next().unwrap(), it.next().unwrap())
}
