//! The bundled records, taken through realistic sensors at the proving ground (a body-fixed
//! IMU off the CG, a slip sensor at the front bumper, anti-alias filters, δ_s late on the
//! bus and quantised), fitted by vdyn with the `[sensors]` table of data/vehicle.toml (what
//! a test engineer writes for that installation) against their truth.toml; and the same
//! records without the table, where the output must name what it did not correct.

use crate::common;

use common::{data_dir, vdyn};
use std::path::Path;

/// vehicle.toml's text split into the file without its `[sensors]` tables and those tables
/// (every table whose header starts with `[sensors`, up to the next other header).
fn split_sensors(text: &str) -> (String, String) {
    let (mut rest, mut sensors) = (String::new(), String::new());
    let mut inside = false;
    for l in text.lines() {
        let t = l.trim_start();
        if t.starts_with('[') {
            inside = t.starts_with("[sensors");
        }
        let to = if inside { &mut sensors } else { &mut rest };
        to.push_str(l);
        to.push('\n');
    }
    (rest, sensors)
}

/// A data folder with the bundled records (recorded through the mounted sensors of
/// reference_vehicle.toml), their truth.toml, and data/vehicle.toml without its `[sensors]`
/// tables; returns the folder and those tables.
fn realistic_records() -> (crate::common::TempDir, String) {
    let d = crate::common::tempdir().unwrap();
    for e in std::fs::read_dir(data_dir()).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().to_string();
        if name.ends_with(".mat") || name.ends_with(".toml") {
            std::fs::copy(e.path(), d.path().join(&name)).unwrap();
        }
    }
    let reference = std::fs::read_to_string(data_dir().join("reference_vehicle.toml")).unwrap();
    assert!(
        !reference.contains("\nrecording ="),
        "the bundled records are not recorded through the mounted sensors"
    );
    let text = std::fs::read_to_string(data_dir().join("vehicle.toml")).unwrap();
    let (rest, sensors) = split_sensors(&text);
    assert!(
        sensors.contains("imu_position_m"),
        "data/vehicle.toml has no [sensors] table"
    );
    std::fs::write(d.path().join("vehicle.toml"), rest).unwrap();
    (d, sensors)
}

fn toml_at(path: &Path) -> toml::Value {
    toml::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn number(v: &toml::Value, keys: &[&str]) -> f64 {
    let mut x = v;
    for k in keys {
        x = x.get(k).unwrap_or_else(|| panic!("{keys:?}: no {k}"));
    }
    x.as_float()
        .unwrap_or_else(|| panic!("{keys:?} not a number"))
}

fn fit(dir: &Path, args: &[&str]) -> common::Run {
    let mut a = vec!["fit"];
    a.extend_from_slice(args);
    a.extend_from_slice(&[
        "--data-dir",
        ".",
        "--fits-dir",
        "fits",
        "--results-dir",
        "results",
        "--case",
        "unloaded",
    ]);
    vdyn(dir, &a)
}

/// With `[sensors]`: the small-signal C1, C2 and the FRF's Izz and k with relaxation come
/// back near the truth. The ideal records give C1, C2 within ~1% and Izz, k within ~1-2%
/// (tests/chain.rs, tests/small_signal.rs); these realistic records, corrected, were
/// measured at C1 +0.13%, C2 −0.52%, Izz −0.19%, k −0.07% (unloaded; the committed records,
/// so the same numbers on every run). Held to 1.5% (the ideal data's tolerance with the
/// margin of the records' own noise draw; k was held to 3% while the lever arm's derivative
/// lost 7% at 4 Hz and k came out +2.0%, see src/signal/mounting.rs), and C1, C2 to their
/// own 95% interval. The small-angle slip-sensor correction this replaced gave
/// C1 −2.0%, C2 −2.5%, Izz −1.4%. Uncorrected, the same records give no small-signal
/// stiffness at all (the slip sensor 1.85 m ahead bends β(a_y)).
#[test]
fn corrected_realistic_records_recover_the_truth_and_uncorrected_ones_name_their_effects() {
    let (d, sensors) = realistic_records();
    let dir = d.path();
    let truth = toml_at(&dir.join("truth.toml"));
    let t = |k: &str| number(&truth, &["cases", "unloaded", k]);

    // Without [sensors]: inspect names each uncorrected effect with its size.
    for file in [
        "steady_state_circular_unloaded.mat",
        "pseudo_random_unloaded.mat",
    ] {
        let r = vdyn(dir, &["inspect", "--data-dir", ".", file]);
        assert_eq!(r.code, 0, "{}", r.stderr);
        let out = format!("{}{}", r.stdout, r.stderr);
        for needle in [
            "uncorrected: a_y not corrected for roll",
            // The steady circle places the slip sensor, the dynamic record sizes it per metre.
            if file.starts_with("steady") {
                "uncorrected: β reads as a slip sensor"
            } else {
                "uncorrected: β taken as at the CG"
            },
            "uncorrected: no channel delay removed",
        ] {
            let line = out.lines().find(|l| l.contains(needle));
            let line = line.unwrap_or_else(|| panic!("{file}: no '{needle}' in {out}"));
            assert!(
                line.chars().any(|c| c.is_ascii_digit()),
                "{file}: no size in '{line}'"
            );
        }
    }
    let raw = fit(dir, &["axle"]);
    assert_eq!(
        raw.code, 2,
        "uncorrected small-signal fit: {}{}",
        raw.stdout, raw.stderr
    );

    // With [sensors].
    let mut vehicle = std::fs::read_to_string(dir.join("vehicle.toml")).unwrap();
    vehicle.push_str(&sensors);
    std::fs::write(dir.join("vehicle.toml"), vehicle).unwrap();
    let r = vdyn(
        dir,
        &[
            "inspect",
            "--data-dir",
            ".",
            "steady_state_circular_unloaded.mat",
        ],
    );
    let out = format!("{}{}", r.stdout, r.stderr);
    assert!(out.contains("corrected: a_y: roll contamination"), "{out}");
    assert!(
        out.contains("corrected: β: slip sensor 1.85 m ahead of the CG"),
        "{out}"
    );
    for args in [&["cornering"][..], &["axle"], &["frf", "--relaxation"]] {
        let r = fit(dir, args);
        assert_eq!(r.code, 0, "fit {args:?}: {}", r.stderr);
    }
    let f = toml_at(&dir.join("fits/unloaded.toml"));
    for (name, keys, truth, tol) in [
        ("C1", ["axle", "small_signal_c1_n_per_rad"], t("c1"), 0.015),
        ("C2", ["axle", "small_signal_c2_n_per_rad"], t("c2"), 0.015),
        ("Izz", ["relaxation", "izz_kgm2"], t("izz"), 0.015),
        ("k", ["relaxation", "k_n_per_m"], t("k"), 0.015),
    ] {
        let v = number(&f, &[keys[0], keys[1], "value"]);
        let err = v / truth - 1.0;
        assert!(
            err.abs() < tol,
            "{name} = {v:.1}, truth {truth:.1}: {:+.2}%",
            100.0 * err
        );
        if name.starts_with('C') {
            let ci = f[keys[0]][keys[1]]["ci95"].as_array().unwrap();
            let (lo, hi) = (ci[0].as_float().unwrap(), ci[1].as_float().unwrap());
            assert!(
                lo <= truth && truth <= hi,
                "{name}: truth {truth:.1} not in [{lo:.1}, {hi:.1}]"
            );
        }
    }
}
