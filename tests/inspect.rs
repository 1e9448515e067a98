//! `vdyn inspect` and MAT reading: a file the tests write, and every bad input of the data
//! contract, each a one-line error with exit code 2.

use crate::common;

use common::*;
use vdyn::io::mat::{self, MatArray};

#[test]
fn writer_round_trips_through_the_reader() {
    let d = crate::common::tempdir().unwrap();
    let p = d.path().join("rt.mat");
    let m = MatArray::from_columns(
        "mroad",
        &[&[0.0, 0.05, 0.1], &[1e-3, -2e-3, 0.5], &[3.0, 4.0, 5.0]],
    );
    let v = MatArray::column("x", vec![1.5, -2.25, f64::MAX, 1e-300]);
    mat::write(&p, &[m.clone(), v.clone()], "round trip").unwrap();
    let c = mat::read(&p).unwrap();
    assert_eq!(c.get("mroad").unwrap(), &m);
    assert_eq!(c.get("x").unwrap(), &v);
    assert_eq!(c.vars.len(), 2);
    assert_eq!(c.vars[0].dims, vec![3, 3]);
}

#[test]
fn compressed_variables_are_read() {
    let d = crate::common::tempdir().unwrap();
    let p = d.path().join("z.mat");
    let els: Vec<Vec<u8>> = handling_elements(200, "", None)
        .iter()
        .map(|e| compressed(e))
        .collect();
    std::fs::write(&p, file(&els)).unwrap();
    let c = mat::read(&p).unwrap();
    assert_eq!(c.get("ay").unwrap().data.len(), 200);
}

#[test]
fn inspect_lists_and_validates_a_handling_file() {
    let w = ideal_workspace();
    write_mat(&w.path().join("run.mat"), &handling_arrays(500));
    let r = vdyn(w.path(), &["inspect", "run.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("delta_s") && r.stdout.contains("500x1"));
    assert!(r.stdout.contains("sample rate 100.000 Hz"), "{}", r.stdout);
    assert!(r.stdout.contains("duration 4.990 s"));
    let j = vdyn(w.path(), &["--json", "inspect", "run.mat"]);
    let v: serde_json::Value = serde_json::from_str(&j.stdout).unwrap();
    assert_eq!(v["handling"]["samples"], 500);
    assert!((v["handling"]["sample_rate_hz"].as_f64().unwrap() - 100.0).abs() < 1e-9);
    let ay = v["handling"]["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "ay")
        .unwrap()
        .clone();
    assert!((ay["max"].as_f64().unwrap() - 3.0).abs() < 1e-3);
}

#[test]
fn inspect_applies_the_channel_mapping() {
    let w = ideal_workspace();
    let mut arrays = handling_arrays(300);
    // Steering stored in degrees under another name.
    arrays[4] = MatArray::column(
        "SWA_deg",
        arrays[4]
            .data
            .iter()
            .map(|v| v.to_degrees() * 10.0)
            .collect(),
    );
    write_mat(&w.path().join("m.mat"), &arrays);
    let r = vdyn(w.path(), &["inspect", "m.mat"]);
    assert_input_error(&r, "delta_s");
    let vt = w.path().join("data/vehicle.toml");
    let mut s = std::fs::read_to_string(&vt).unwrap();
    s.push_str("\n[channels]\ndelta_s = { name = \"SWA_deg\", scale = 0.017453292519943295 }\n");
    std::fs::write(&vt, s).unwrap();
    let r = vdyn(w.path(), &["--json", "inspect", "m.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let ds = v["handling"]["channels"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "delta_s")
        .unwrap()
        .clone();
    assert!((ds["max"].as_f64().unwrap() - 5.0).abs() < 0.01);
}

fn bad_file(name: &str, bytes: &[u8], needle: &str) {
    let w = ideal_workspace();
    std::fs::write(w.path().join(name), bytes).unwrap();
    let r = vdyn(w.path(), &["inspect", name]);
    assert_input_error(&r, needle);
    assert!(
        r.stderr.contains(name),
        "error names the file: {}",
        r.stderr
    );
}

#[test]
fn missing_file() {
    let w = workspace();
    assert_input_error(&vdyn(w.path(), &["inspect", "nope.mat"]), "file not found");
}

#[test]
fn zero_byte_file() {
    bad_file("empty.mat", b"", "empty file");
}

#[test]
fn text_file_named_mat() {
    bad_file("text.mat", b"t,ay\n0,1\n0.01,2\n", "not a MAT-file Level 5");
}

#[test]
fn hdf5_v73_file() {
    let mut b = b"MATLAB 7.3 MAT-file, Platform: GLNXA64, Created on: HDF5 schema 1.00 .".to_vec();
    b.resize(512, b' ');
    b.extend_from_slice(b"\x89HDF\r\n\x1a\n");
    b.resize(2048, 0);
    // A MAT header and an HDF5 signature with nothing behind them.
    bad_file(
        "v73.mat",
        &b,
        "corrupt or unsupported MATLAB v7.3 (HDF5) file",
    );
}

#[test]
fn truncated_file() {
    let full = file(&handling_elements(400, "", None));
    bad_file("trunc.mat", &full[..full.len() - 1000], "truncated");
}

#[test]
fn truncated_compressed_file() {
    let els: Vec<Vec<u8>> = handling_elements(400, "", None)
        .iter()
        .map(|e| compressed(e))
        .collect();
    let full = file(&els);
    bad_file("ztrunc.mat", &full[..full.len() - 30], "truncated");
}

#[test]
fn struct_of_channels_is_read_and_its_fields_listed() {
    let a = handling_arrays(100);
    let fields: Vec<(&str, Vec<f64>)> = a
        .iter()
        .map(|x| (x.name.as_str(), x.data.clone()))
        .collect();
    let w = ideal_workspace();
    std::fs::write(
        w.path().join("struct.mat"),
        file(&[struct_var("meas", &fields)]),
    )
    .unwrap();
    let r = vdyn(w.path(), &["inspect", "struct.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("meas.ay                   100x1  double"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("handling file (dynamic): valid"),
        "{}",
        r.stdout
    );
    // The same from the headers alone, and compressed.
    let r = vdyn(w.path(), &["inspect", "--headers-only", "struct.mat"]);
    assert!(r.stdout.contains("meas.t"), "{}", r.stdout);
    let z = compressed(&struct_var("meas", &fields));
    std::fs::write(w.path().join("zstruct.mat"), file(&[z])).unwrap();
    let r = vdyn(w.path(), &["inspect", "zstruct.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("meas.delta_s"), "{}", r.stdout);
}

#[test]
fn complex_data() {
    let mut els = handling_elements(100, "ay", None);
    els.push(complex_var("ay", &[1.0; 100], &[0.5; 100]));
    bad_file("complex.mat", &file(&els), "'ay' is complex");
}

#[test]
fn char_variable_in_place_of_a_channel() {
    let mut els = handling_elements(100, "vx", None);
    els.push(char_var("vx", "100 km/h"));
    bad_file("char.mat", &file(&els), "'vx' is a 1x8 char");
}

#[test]
fn missing_ay_lists_what_is_there() {
    bad_file(
        "noay.mat",
        &file(&handling_elements(100, "ay", None)),
        "required variable 'ay'",
    );
}

#[test]
fn nan_in_ay() {
    let mut ay = vec![1.0; 100];
    ay[41] = f64::NAN;
    ay[60] = f64::INFINITY;
    bad_file(
        "nan.mat",
        &file(&handling_elements(100, "", Some(("ay", ay)))),
        "2 NaN/Inf values (first at sample 42",
    );
}

#[test]
fn unequal_lengths() {
    bad_file(
        "len.mat",
        &file(&handling_elements(100, "", Some(("r", vec![0.0; 99])))),
        "'r' has 99 samples but t has 100",
    );
}

#[test]
fn time_running_backwards() {
    let mut t: Vec<f64> = (0..100).map(|i| i as f64 * 0.01).collect();
    t.swap(50, 51);
    bad_file(
        "back.mat",
        &file(&handling_elements(100, "", Some(("t", t)))),
        "not increasing at sample 52",
    );
}

#[test]
fn time_with_a_gap() {
    let t: Vec<f64> = (0..100)
        .map(|i| i as f64 * 0.01 + if i >= 70 { 0.5 } else { 0.0 })
        .collect();
    bad_file(
        "gap.mat",
        &file(&handling_elements(100, "", Some(("t", t)))),
        "not uniformly sampled",
    );
}

#[test]
fn single_sample() {
    bad_file(
        "one.mat",
        &file(&handling_elements(1, "", None)),
        "only 1 samples",
    );
}

#[test]
fn steering_in_degrees() {
    let ds: Vec<f64> = (0..100).map(|i| 60.0 * (i as f64 * 0.05).sin()).collect();
    bad_file(
        "deg.mat",
        &file(&handling_elements(100, "", Some(("delta_s", ds)))),
        "looks like degrees",
    );
}

#[test]
fn random_bytes_never_panic() {
    // Deterministic garbage after a valid header, and bit flips of a valid file.
    let w = workspace();
    let good = file(&handling_elements(64, "", None));
    let mut state = 0x1234_5678u64;
    for i in 0..40 {
        let mut b = good.clone();
        for _ in 0..(1 + i % 7) {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let pos = 128 + (state >> 33) as usize % (b.len() - 128);
            b[pos] ^= (state >> 17) as u8 | 1;
        }
        let name = format!("flip{i}.mat");
        std::fs::write(w.path().join(&name), &b).unwrap();
        let r = vdyn(w.path(), &["inspect", &name]);
        assert!(
            r.code == 0 || r.code == 2,
            "flip {i}: code {} {}",
            r.code,
            r.stderr
        );
        assert!(!r.stderr.contains("panicked"), "{}", r.stderr);
    }
}

#[test]
fn usage_errors_are_clap_s_whole_message_exit_2() {
    let w = workspace();
    let r = vdyn(w.path(), &["frobnicate"]);
    assert_eq!(r.code, 2);
    assert!(r.stderr.starts_with("error: "), "{}", r.stderr);
    assert!(r.stderr.contains("Usage: vdyn"), "{}", r.stderr);
    // Clap's tip survives.
    let r = vdyn(w.path(), &["fit", "cornering", "--cas", "loaded"]);
    assert_eq!(r.code, 2);
    assert!(
        r.stderr.contains("unexpected argument '--cas'"),
        "{}",
        r.stderr
    );
    assert!(
        r.stderr.contains("tip:") && r.stderr.contains("--case"),
        "{}",
        r.stderr
    );
    // With --json the error is one JSON object on stderr, for usage and for input errors.
    for args in [
        &["--json", "fit", "cornering", "--cas", "loaded"][..],
        &["--json", "inspect", "missing.mat"][..],
    ] {
        let r = vdyn(w.path(), args);
        assert_eq!(r.code, 2);
        let v: serde_json::Value = serde_json::from_str(r.stderr.trim())
            .unwrap_or_else(|e| panic!("{args:?}: {e}: {}", r.stderr));
        assert!(v["error"].as_str().is_some_and(|s| !s.is_empty()), "{v}");
        assert!(v["hint"].as_str().is_some_and(|s| !s.is_empty()), "{v}");
    }
    let r = vdyn(w.path(), &["--json", "inspect", "missing.mat"]);
    let v: serde_json::Value = serde_json::from_str(r.stderr.trim()).unwrap();
    assert!(v["file"].as_str().unwrap().contains("missing.mat"), "{v}");
    let h = vdyn(w.path(), &["--help"]);
    assert_eq!(h.code, 0);
    assert!(h.stdout.contains("inspect"));
    let v = vdyn(w.path(), &["--version"]);
    assert_eq!(v.code, 0);
    assert!(v.stdout.contains(env!("CARGO_PKG_VERSION")));
}

#[test]
fn inspect_prints_the_peak_steering_rate_and_warns_when_no_driver_could_steer_so() {
    // Every bundled handling file is within what a driver or robot can do.
    let w = ideal_workspace();
    for e in std::fs::read_dir(data_dir()).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        if !name.ends_with(".mat") || name == "mroad.mat" {
            continue;
        }
        let r = vdyn(w.path(), &["--json", "inspect", p.to_str().unwrap()]);
        assert_eq!(r.code, 0, "{name}: {}", r.stderr);
        let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
        let rate = v["handling"]["peak_steering_rate_deg_s"].as_f64().unwrap();
        assert!(rate <= 800.0, "{name}: {rate} deg/s");
        assert!(v["handling"]["warnings"].as_array().unwrap().is_empty());
        assert!(v["handling"]["peak_ay"].as_f64().unwrap() > 1.0);
    }
    // A steering step of 0.5 rad in one 10 ms sample: 2 865 deg/s.
    let mut a = handling_arrays(500);
    for (i, x) in a[4].data.iter_mut().enumerate() {
        *x = if i < 250 { 0.0 } else { 0.5 };
    }
    write_mat(&w.path().join("step.mat"), &a);
    let r = vdyn(w.path(), &["inspect", "step.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("peak steering-wheel rate 2865 °/s"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout
            .contains("warning: steering rate 2865 °/s exceeds what a driver or robot can do"),
        "{}",
        r.stdout
    );
}

#[test]
fn a_channel_in_a_wrong_unit_is_named_with_the_scale_that_fixes_it() {
    // The kinematics a_y ≈ vx·r of handling_arrays hold in SI; each wrong unit shows as its
    // factor, and the message names the unit and the [channels] scale.
    let w = ideal_workspace();
    let ok = handling_arrays(500);
    write_mat(&w.path().join("si.mat"), &ok);
    let r = vdyn(w.path(), &["inspect", "si.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let with = |name: &str, f: &dyn Fn(f64) -> f64| {
        let mut a = ok.clone();
        for x in a.iter_mut().filter(|x| x.name == name) {
            x.data.iter_mut().for_each(|v| *v = f(*v));
        }
        a
    };
    let deg = 180.0 / std::f64::consts::PI;
    let mut beta_deg = ok.clone();
    beta_deg.push(vdyn::io::mat::MatArray::column("beta", vec![1.5; 500]));
    let mut fast = ok.clone();
    fast[1].data = vec![27.78 * 3.6 * 1.2; 500];
    fast[2].data.iter_mut().for_each(|v| *v = 0.0);
    for (file, arrays, unit, scale) in [
        (
            "r_deg.mat",
            with("r", &|v| v * deg),
            "r looks like deg/s",
            "scale = 0.017453292519943295",
        ),
        (
            "vx_kmh.mat",
            {
                // 20 m/s recorded as 72 (km/h), below the absolute limit: the kinematics tell.
                let mut a = with("vx", &|_| 72.0);
                a[3].data = a[2].data.iter().map(|ay| ay / 20.0).collect();
                a
            },
            "vx looks like km/h",
            "scale = 0.2777777777777778",
        ),
        (
            "ay_g.mat",
            with("ay", &|v| v / 9.80665),
            "ay looks like g",
            "scale = 9.80665",
        ),
        (
            "ay_sign.mat",
            with("ay", &|v| -v),
            "opposite signs",
            "scale = -1.0",
        ),
        (
            "beta_deg.mat",
            beta_deg,
            "it looks like degrees",
            "beta = { name = \"beta\", scale = 0.017453292519943295 }",
        ),
        (
            "fast.mat",
            fast,
            "more than 360 km/h",
            "scale = 0.2777777777777778",
        ),
    ] {
        write_mat(&w.path().join(file), &arrays);
        let r = vdyn(w.path(), &["inspect", file]);
        assert_eq!(r.code, 2, "{file}: {}", r.stdout);
        assert_input_error(&r, unit);
        assert!(r.stderr.contains(scale), "{file}: {}", r.stderr);
    }
}

#[test]
fn a_file_that_fails_the_contract_is_listed_before_its_error() {
    // A NaN in vx: the one-line error and exit 2 as for every command, and the variables
    // listed on stdout first, so that the user sees what the file holds.
    let w = ideal_workspace();
    let mut arrays = handling_arrays(300);
    let vx = arrays.iter_mut().find(|a| a.name == "vx").unwrap();
    vx.data[17] = f64::NAN;
    write_mat(&w.path().join("gap.mat"), &arrays);
    let r = vdyn(w.path(), &["inspect", "gap.mat"]);
    assert_input_error(&r, "NaN");
    assert!(r.stderr.contains("gap.mat"), "{}", r.stderr);
    for name in ["t", "vx", "ay", "r", "delta_s"] {
        assert!(
            r.stdout.lines().any(|l| l.trim_start().starts_with(name)),
            "{name} not listed: {}",
            r.stdout
        );
    }
    assert!(!r.stdout.contains("valid"), "{}", r.stdout);
    // With --json: the listing as JSON on stdout, the error as JSON on stderr.
    let j = vdyn(w.path(), &["--json", "inspect", "gap.mat"]);
    assert_eq!(j.code, 2);
    let v: serde_json::Value = serde_json::from_str(&j.stdout).unwrap();
    assert!(v["handling"].is_null());
    assert_eq!(v["variables"].as_array().unwrap().len(), 5);
    let e: serde_json::Value = serde_json::from_str(j.stderr.trim()).unwrap();
    assert!(e["error"].as_str().unwrap().contains("NaN"));
}
