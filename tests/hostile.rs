//! Hostile input for every command that reads it: each gives exit code 2 and one line
//! `error: <file>: <what> — <what to do>`, no panic, and nothing written to fits/ or
//! results/. Also: a 5-million-sample file, hand-edited TOML, and eight fits at once.

use crate::common;

use common::*;
use std::path::Path;

/// The channels of a steady-state file (so every reader meets the intended fault first).
fn elems(n: usize, skip: &str, replace: Option<(&str, Vec<f64>)>) -> Vec<Vec<u8>> {
    let mut v = handling_elements(n, skip, replace);
    for (name, x) in [("beta", vec![0.01; n]), ("run", vec![1.0; n])] {
        if name != skip {
            v.push(double_var(name, &x));
        }
    }
    v
}

fn hostile_files() -> Vec<(&'static str, Vec<u8>, &'static str)> {
    let full = file(&elems(400, "", None));
    let mut nan = vec![1.0; 400];
    nan[17] = f64::NAN;
    let mut back: Vec<f64> = (0..400).map(|i| i as f64 * 0.01).collect();
    back.swap(100, 101);
    let a = handling_arrays(100);
    // A struct of channels that lacks a_y (a struct of channels is read; a missing one
    // is still an error, which lists the struct's fields).
    let fields: Vec<(&str, Vec<f64>)> = a
        .iter()
        .filter(|x| x.name != "ay")
        .map(|x| (x.name.as_str(), x.data.clone()))
        .collect();
    let mut cplx = elems(400, "ay", None);
    cplx.push(complex_var("ay", &[1.0; 400], &[0.1; 400]));
    let mut v73 = b"MATLAB 7.3 MAT-file, Platform: GLNXA64".to_vec();
    v73.resize(512, b' ');
    v73.extend_from_slice(b"\x89HDF\r\n\x1a\n");
    v73.resize(1024, 0);
    let deg: Vec<f64> = (0..400).map(|i| 40.0 * (i as f64 * 0.02).sin()).collect();
    vec![
        ("zero-byte", Vec::new(), "empty file"),
        (
            "text",
            b"this is not a MAT file\n".to_vec(),
            "not a MAT-file",
        ),
        ("truncated", full[..full.len() / 2].to_vec(), "truncated"),
        ("hdf5", v73, "v7.3"),
        ("struct", file(&[struct_var("data", &fields)]), "'ay'"),
        ("complex", file(&cplx), "complex"),
        ("missing-ay", file(&elems(400, "ay", None)), "'ay'"),
        (
            "nan-ay",
            file(&elems(400, "", Some(("ay", nan)))),
            "NaN/Inf",
        ),
        (
            "unequal",
            file(&elems(400, "", Some(("r", vec![0.0; 399])))),
            "samples but t has",
        ),
        (
            "backwards",
            file(&elems(400, "", Some(("t", back)))),
            "not increasing",
        ),
        ("single-sample", file(&elems(1, "", None)), "only 1 samples"),
        (
            "degrees",
            file(&elems(400, "", Some(("delta_s", deg)))),
            "degrees",
        ),
        (
            "bomb",
            file(&[declared_bomb("t", 200_000_000)]),
            "declares 200000000 elements",
        ),
        (
            "overflow",
            {
                let mut body = matrix_header(6, false, &[i32::MAX, i32::MAX, i32::MAX], "t");
                body.extend(element(9, &[0u8; 8]));
                file(&[element(14, &body)])
            },
            "product overflows",
        ),
    ]
}

/// Valid fit files from the truth, so that the simulations reach their data files.
fn truth_fits(w: &Path) {
    for case in ["unloaded", "loaded"] {
        truth_fit_file(w, case);
    }
}

fn snapshot(w: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v = Vec::new();
    for d in ["fits", "results"] {
        if let Ok(rd) = std::fs::read_dir(w.join(d)) {
            for e in rd.flatten() {
                v.push((
                    e.path().display().to_string(),
                    std::fs::read(e.path()).unwrap_or_default(),
                ));
            }
        }
    }
    v.sort();
    v
}

#[test]
fn every_hostile_file_for_every_command_that_reads_it() {
    let commands: [(&str, &[&str]); 5] = [
        (
            "steady_state_circular_loaded.mat",
            &["fit", "cornering", "--case", "loaded"],
        ),
        (
            "pseudo_random_loaded.mat",
            &["fit", "frf", "--case", "loaded", "--relaxation"],
        ),
        ("Jturn_loaded.mat", &["sim", "jturn", "--case", "loaded"]),
        (
            "lane_change_loaded.mat",
            &["sim", "lane-change", "--case", "loaded"],
        ),
        ("any.mat", &["inspect", "data/any.mat"]),
    ];
    for (name, bytes, needle) in hostile_files() {
        for (target, args) in commands {
            let w = workspace();
            truth_fits(w.path());
            std::fs::write(w.path().join("data").join(target), &bytes).unwrap();
            let before = snapshot(w.path());
            let r = vdyn(w.path(), args);
            // A file whose only fault is a missing channel the command does not need is fine.
            if r.code == 0 {
                panic!("{name} with {args:?}: accepted");
            }
            assert_input_error(&r, needle);
            assert!(
                r.stderr.contains(target),
                "{name} {args:?}: error names the file: {}",
                r.stderr
            );
            assert_eq!(
                snapshot(w.path()),
                before,
                "{name} {args:?}: something was written"
            );
        }
    }
}

#[test]
fn road_commands_refuse_hostile_road_files() {
    for (name, bytes, _) in hostile_files() {
        for args in [&["road", "psd"][..], &["halfcar", "road"][..]] {
            let w = workspace();
            std::fs::write(w.path().join("data/mroad.mat"), &bytes).unwrap();
            let r = vdyn(w.path(), args);
            assert_eq!(r.code, 2, "{name} {args:?}: {}", r.stderr);
            assert_eq!(r.stderr.lines().count(), 1, "{name}: {}", r.stderr);
            assert!(r.stderr.contains("mroad.mat"));
            assert!(
                !w.path().join("results").exists(),
                "{name}: results written"
            );
        }
    }
}

#[test]
fn a_five_million_sample_file_is_read() {
    let w = ideal_workspace();
    let n = 5_000_000;
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    let z = vec![0.1; n];
    let arrays = vec![
        vdyn::io::mat::MatArray::column("t", t),
        vdyn::io::mat::MatArray::column("vx", vec![27.0; n]),
        vdyn::io::mat::MatArray::column("ay", z.clone()),
        vdyn::io::mat::MatArray::column("r", z.clone()),
        vdyn::io::mat::MatArray::column("delta_s", z),
    ];
    write_mat(&w.path().join("big.mat"), &arrays);
    let r = vdyn(w.path(), &["inspect", "big.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("samples 5000000"), "{}", r.stdout);
}

#[test]
fn hand_edited_toml_is_refused_by_the_commands() {
    let cases: [(&str, &str, &str, &[&str], &str); 5] = [
        (
            "vehicle.toml",
            "wheelbase = 2.51",
            "wheelbase = 2.51\ntrack = 1.5",
            &["fit", "cornering", "--case", "loaded"],
            "unknown field `track`",
        ),
        (
            "vehicle.toml",
            "front_axle_mass = 809.5",
            "front_axle_mass = -809.5",
            &["fit", "cornering", "--case", "loaded"],
            "positive",
        ),
        (
            "vehicle.toml",
            "[cases.loaded]",
            "[cases.full]",
            &["fit", "cornering", "--case", "loaded"],
            "unknown case 'loaded'",
        ),
        (
            "halfcar.toml",
            "spring_front = 24000.0",
            "spring_front = -24000.0",
            &["halfcar", "params"],
            "halfcar.spring_front",
        ),
        (
            "brush.toml",
            "mu = 1.2",
            "mu = 1.2\nmu_slide = 1.0",
            &["tyre", "brush"],
            "mu_slide",
        ),
    ];
    for (f, from, to, args, needle) in cases {
        let w = workspace();
        let p = w.path().join("data").join(f);
        let text = std::fs::read_to_string(&p).unwrap();
        assert!(text.contains(from));
        std::fs::write(&p, text.replacen(from, to, 1)).unwrap();
        let r = vdyn(w.path(), args);
        assert_input_error(&r, needle);
        assert!(r.stderr.contains(f));
    }
}

#[test]
fn eight_fits_at_once_leave_a_valid_fit_file_with_every_section() {
    let w = workspace();
    for f in [
        "steady_state_circular_loaded.mat",
        "pseudo_random_loaded.mat",
    ] {
        std::fs::copy(data_dir().join(f), w.path().join("data").join(f)).unwrap();
    }
    assert_eq!(
        vdyn(
            w.path(),
            &["fit", "cornering", "--case", "loaded", "--no-figures"]
        )
        .code,
        0
    );
    for _ in 0..2 {
        let spawn = |args: &[&str]| {
            std::process::Command::new(env!("CARGO_BIN_EXE_vdyn"))
                .args(args)
                .current_dir(w.path())
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        };
        // Eight processes, four sections' commands twice each, on one case.
        let cmds: [&[&str]; 4] = [
            &["fit", "cornering", "--case", "loaded", "--no-figures"],
            &["fit", "frf", "--case", "loaded", "--no-figures"],
            &[
                "fit",
                "frf",
                "--case",
                "loaded",
                "--relaxation",
                "--no-figures",
            ],
            &["fit", "axle", "--case", "loaded", "--no-figures"],
        ];
        let children: Vec<_> = cmds.iter().chain(cmds.iter()).map(|c| spawn(c)).collect();
        for (ch, c) in children.into_iter().zip(cmds.iter().chain(cmds.iter())) {
            let o = ch.wait_with_output().unwrap();
            assert!(
                o.status.success(),
                "{c:?}: {}",
                String::from_utf8_lossy(&o.stderr)
            );
        }
        let t: toml::Table =
            toml::from_str(&std::fs::read_to_string(w.path().join("fits/loaded.toml")).unwrap())
                .unwrap();
        for s in [
            "meta",
            "vehicle",
            "cornering",
            "yaw_inertia",
            "relaxation",
            "axle",
        ] {
            assert!(t.contains_key(s), "section {s} lost");
        }
        // No temporary file is left behind.
        let left: Vec<_> = std::fs::read_dir(w.path().join("fits"))
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().ends_with(".tmp"))
            .collect();
        assert!(left.is_empty(), "{left:?}");
    }
}

#[test]
fn eight_writers_of_different_sections_lose_none_twenty_times_over() {
    // The read-modify-write of fitfile::update under File::lock, from 8 threads at once
    // (flock locks are per open file, so threads contend as processes do), 20 rounds.
    use vdyn::io::fitfile::{self, FitFile, Section};
    let full =
        FitFile::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/unloaded.toml")).unwrap();
    let sections = || -> Vec<Section> {
        vec![
            Section::Vehicle(full.vehicle.clone().unwrap()),
            Section::Cornering(Box::new(full.cornering.clone().unwrap())),
            Section::YawInertia(full.yaw_inertia.clone().unwrap()),
            Section::Relaxation(full.relaxation.clone().unwrap()),
            Section::Axle(Box::new(full.axle.clone().unwrap())),
            Section::Vehicle(full.vehicle.clone().unwrap()),
            Section::YawInertia(full.yaw_inertia.clone().unwrap()),
            Section::Cornering(Box::new(full.cornering.clone().unwrap())),
        ]
    };
    let dir = crate::common::tempdir().unwrap();
    for round in 0..20 {
        let path = dir.path().join(format!("round{round}.toml"));
        std::thread::scope(|s| {
            for sec in sections() {
                let path = &path;
                s.spawn(move || {
                    fitfile::update(path, "unloaded", &[], vec![sec]).unwrap();
                });
            }
        });
        let f = FitFile::load(&path).unwrap();
        assert!(
            f.vehicle.is_some()
                && f.cornering.is_some()
                && f.yaw_inertia.is_some()
                && f.relaxation.is_some()
                && f.axle.is_some(),
            "round {round}: a section was lost"
        );
    }
}
