//! The argument grammar: conflicts, closed choices, value parsers and units are checked by
//! clap before any file is read, its whole message (with tips) is kept, and completions are
//! generated.

use crate::common;

use common::*;

#[test]
fn conflicts_and_requirements_are_usage_errors_before_any_file_is_read() {
    // An empty folder: had a file been read first, the error would name a missing file.
    let w = tempfile::tempdir().unwrap();
    for args in [
        &["fit", "cornering", "--case", "unloaded", "--all"][..],
        &["fit", "frf", "--case", "unloaded", "--all"][..],
        &["fit", "axle", "--case", "unloaded", "--all"][..],
        &["fit", "cornering"][..],
        &["fit", "frf", "--case", "unloaded", "--overlap", "1.2"][..],
        &["fit", "frf", "--case", "unloaded", "--window", "4"][..],
        &["fit", "frf", "--case", "unloaded", "--coherence", "1"][..],
        &["fit", "tyre"][..],
        &["fit", "tyre", "--model", "magic", "--lateral", "x.csv"][..],
        &["--json", "tyre", "brush", "--csv"][..],
        &["tyre", "brush", "--alpha", "1:x:3"][..],
        &["tyre", "brush", "--fz", "4000:-1:5000"][..],
        &["sim", "jturn", "--case", "unloaded", "--model", "quadratic"][..],
        &["sim", "jturn", "--case", "unloaded", "--speed", "fast"][..],
    ] {
        let r = vdyn(w.path(), args);
        assert_eq!(r.code, 2, "{args:?}: {}", r.stderr);
        assert!(
            !r.stderr.contains("not found") && !r.stderr.contains("cannot read"),
            "{args:?} read a file first: {}",
            r.stderr
        );
        assert!(
            r.stderr.contains("Usage:")
                || r.stderr.contains("invalid value")
                || r.stderr.contains("cannot be used with"),
            "{args:?}: {}",
            r.stderr
        );
        assert!(
            std::fs::read_dir(w.path()).unwrap().next().is_none(),
            "{args:?} wrote"
        );
    }
}

#[test]
fn completions_for_the_usual_shells() {
    let w = tempfile::tempdir().unwrap();
    for (shell, marker) in [
        ("bash", "_vdyn()"),
        ("zsh", "#compdef vdyn"),
        ("fish", "__fish_vdyn"),
    ] {
        let r = vdyn(w.path(), &["completions", shell]);
        assert_eq!(r.code, 0, "{shell}: {}", r.stderr);
        assert!(r.stdout.contains(marker), "{shell}");
        assert!(
            r.stdout.contains("cornering") && r.stdout.contains("case"),
            "{shell}"
        );
    }
}

#[test]
fn halfcar_step_takes_km_h_like_every_other_command() {
    // 36 km/h = 10 m/s: the step 20 m ahead reaches the front tyre after exactly 2 s, the
    // rear one a wheelbase later; given explicitly, a note says the unit changed.
    let w = workspace();
    let r = vdyn(w.path(), &["--json", "halfcar", "step"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["options"]["speed_kmh"].as_f64(), Some(36.0));
    let t = v["arrival_expected_s"][0].as_f64().unwrap();
    assert!((t - 2.0).abs() < 1e-9, "{t}");
    let r = vdyn(w.path(), &["--json", "halfcar", "step", "--speed", "72"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stderr.contains("km/h since vdyn 0.2"), "{}", r.stderr);
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let t = v["arrival_expected_s"][0].as_f64().unwrap();
    assert!((t - 1.0).abs() < 1e-9, "{t}");
    for cmd in [
        &["halfcar", "step", "--help"][..],
        &["halfcar", "road", "--help"][..],
        &["sim", "jturn", "--help"][..],
        &["eigen", "--help"][..],
    ] {
        let h = vdyn(w.path(), cmd);
        assert!(h.stdout.contains("km/h"), "{cmd:?}: {}", h.stdout);
        assert!(!h.stdout.contains("[m/s]"), "{cmd:?}: {}", h.stdout);
    }
}

#[test]
fn report_timings_name_every_case_s_stages() {
    // What --timings prints (no time is asserted: timings belong in benchmarks).
    let w = workspace();
    for e in std::fs::read_dir(data_dir()).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "mat") {
            std::fs::copy(&p, w.path().join("data").join(p.file_name().unwrap())).unwrap();
        }
    }
    let r = vdyn(w.path(), &["report", "--quiet", "--timings"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for case in ["unloaded", "loaded"] {
        for stage in [
            "steady-state cornering",
            "FRFs, yaw inertia, relaxation",
            "J-turn, lane change",
        ] {
            assert!(
                r.stdout.contains(&format!("ms  {case}: {stage}")),
                "{case} {stage}: {}",
                r.stdout
            );
        }
    }
    assert!(
        r.stdout.contains("ms  part 1: half car") && r.stdout.contains("ms  total"),
        "{}",
        r.stdout
    );
}
