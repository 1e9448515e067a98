//! Unit mistakes and malformed run indices in handling files are refused in one line (exit
//! 2) that names the likely unit and the `[channels]` scale that fixes it, while the bundled
//! records and both test vehicles of the proving ground (tall_car, other_car) pass.
//!
//! Each case starts from a bundled record, changes one channel as a logger or a user would
//! (t in ms, a_y in int16 counts of mm/s² or in ft/s², a 5 Hz record, a factor no unit
//! explains), and checks the message; then applies the suggested scale and checks that the
//! record reads back to the original numbers (to rounding: 1e-12 relative, or the int16
//! quantisation of 1 mm/s² for the counts).

use crate::common;

use common::*;
use std::collections::BTreeMap;
use std::path::Path;
use vdyn::io::config::ChannelSpec;
use vdyn::io::handling::{self, FileKind, HandlingData};
use vdyn::io::mat::MatArray;

fn bundled(name: &str) -> HandlingData {
    handling::load(&data_dir().join(name), FileKind::Dynamic, &BTreeMap::new()).unwrap()
}

fn arrays(d: &HandlingData) -> Vec<MatArray> {
    let mut v = vec![
        MatArray::column("t", d.t.clone()),
        MatArray::column("vx", d.vx.clone()),
        MatArray::column("ay", d.ay.clone()),
        MatArray::column("r", d.r.clone()),
        MatArray::column("delta_s", d.delta_s.clone()),
    ];
    if let Some(b) = &d.beta {
        v.push(MatArray::column("beta", b.clone()));
    }
    if let Some(r) = &d.run {
        v.push(MatArray::column("run", r.clone()));
    }
    v
}

fn with(d: &HandlingData, name: &str, f: impl Fn(f64) -> f64) -> Vec<MatArray> {
    edit(arrays(d), name, f)
}

fn edit(a: Vec<MatArray>, name: &str, f: impl Fn(f64) -> f64) -> Vec<MatArray> {
    a.into_iter()
        .map(|mut a| {
            if a.name == name {
                a.data.iter_mut().for_each(|x| *x = f(*x));
            }
            a
        })
        .collect()
}

/// Writes `arrays` to `dir/name` and runs `vdyn inspect` on it in workspace `w`.
fn inspect(w: &Path, name: &str, arrays: &[MatArray]) -> Run {
    let p = w.join(name);
    write_mat(&p, arrays);
    vdyn(w, &["inspect", p.to_str().unwrap()])
}

fn scaled(channel: &str, scale: f64) -> BTreeMap<String, ChannelSpec> {
    let text = format!("[channels]\n{channel} = {{ name = \"{channel}\", scale = {scale} }}\n");
    #[derive(serde::Deserialize)]
    struct C {
        channels: BTreeMap<String, ChannelSpec>,
    }
    toml::from_str::<C>(&text).unwrap().channels
}

#[test]
fn t_in_ms_a_y_in_mm_or_ft_and_a_low_rate_are_refused_naming_unit_and_scale() {
    let w = ideal_workspace();
    let d = bundled("Jturn_unloaded.mat");
    let cases: Vec<(&str, Vec<MatArray>, &str, &str, f64)> = vec![
        (
            "ms.mat",
            with(&d, "t", |t| t * 1000.0),
            "t looks like milliseconds",
            "t",
            0.001,
        ),
        // int16 counts of mm/s², as a logger stores them.
        (
            "mm.mat",
            with(&d, "ay", |a| (a * 1000.0).round()),
            "ay looks like mm/s²",
            "ay",
            0.001,
        ),
        (
            "ft.mat",
            with(&d, "ay", |a| a / 0.3048),
            "ay looks like ft/s²",
            "ay",
            0.3048,
        ),
    ];
    for (file, a, needle, channel, scale) in cases {
        let r = inspect(w.path(), file, &a);
        assert_input_error(&r, needle);
        let fix = format!("[channels] {channel} = {{ name = \"{channel}\", scale = {scale} }}");
        assert!(r.stderr.contains(&fix), "{file}: {}", r.stderr);
        // The suggested scale gives the record back.
        let p = w.path().join(file);
        let back = handling::load(&p, FileKind::Dynamic, &scaled(channel, scale)).unwrap();
        let tol = if file == "mm.mat" { 5e-4 } else { 1e-12 * 30.0 };
        for (x, y) in back.ay.iter().zip(&d.ay).chain(back.t.iter().zip(&d.t)) {
            assert!((x - y).abs() <= tol, "{file}: {x} vs {y}");
        }
    }
    // A 5 Hz record: every 20th sample of the 100 Hz one.
    let slow: Vec<MatArray> = arrays(&d)
        .into_iter()
        .map(|a| MatArray::column(&a.name, a.data.iter().step_by(20).copied().collect()))
        .collect();
    let r = inspect(w.path(), "slow.mat", &slow);
    assert_input_error(
        &r,
        "sample rate 5.000 Hz, below the 10 Hz the handling fits need",
    );
    // A factor between r·vx and a_y that no unit explains (2.3) is refused too, with the
    // scale that would make them agree.
    // The bundled record's IMU is body-fixed: its raw a_y reads g sin φ more than r·vx in the
    // corners, so the factor is 2.3 over that (about 9%), and the suggested scale is the
    // one that makes the file pass.
    let r = inspect(w.path(), "odd.mat", &with(&d, "ay", |a| a / 2.3));
    assert_input_error(&r, "a factor no common unit mistake explains");
    let scale: f64 = r
        .stderr
        .split("scale = ")
        .nth(1)
        .and_then(|s| s.split([' ', '}']).next())
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| panic!("no scale in: {}", r.stderr));
    assert!((1.9..2.3).contains(&scale), "{}", r.stderr);
    let odd = w.path().join("odd.mat");
    assert!(handling::load(&odd, FileKind::Dynamic, &scaled("ay", scale)).is_ok());
    // A peak |a_y| above 3 g where the kinematics say nothing (r zero: no cornering seen).
    let flat = edit(with(&d, "ay", |a| a * 1000.0), "r", |_| 0.0);
    let r = inspect(w.path(), "flat.mat", &flat);
    assert_input_error(&r, "it looks like mm/s²");
}

#[test]
fn run_indices_must_be_whole_non_negative_and_mark_a_run() {
    let w = workspace();
    let d = handling::load(
        &data_dir().join("steady_state_circular_unloaded.mat"),
        FileKind::SteadyState,
        &BTreeMap::new(),
    )
    .unwrap();
    for (file, f, needle) in [
        (
            "zero.mat",
            Box::new(|_: f64| 0.0) as Box<dyn Fn(f64) -> f64>,
            "run is 0 everywhere",
        ),
        (
            "neg.mat",
            Box::new(|r: f64| -r),
            "run holds negative values",
        ),
        (
            "half.mat",
            Box::new(|r: f64| r + 0.5),
            "run holds non-integer values (first at sample 1: 0.5)",
        ),
    ] {
        let r = inspect(w.path(), &format!("steady_{file}"), &with(&d, "run", f));
        assert_input_error(&r, needle);
    }
    // Distinct runs are counted, not the largest index: runs 1..14 with the last one
    // renumbered 300 are 14 runs.
    let r = inspect(
        w.path(),
        "steady_renumbered.mat",
        &with(&d, "run", |r| if r == 14.0 { 300.0 } else { r }),
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(r.stdout.contains("  runs: 14\n"), "{}", r.stdout);
}

#[test]
fn names_in_another_case_and_unmapped_files_are_pointed_out() {
    let w = ideal_workspace();
    let d = bundled("Jturn_unloaded.mat");
    let upper: Vec<MatArray> = arrays(&d)
        .into_iter()
        .map(|mut a| {
            if a.name == "ay" {
                a.name = "AY".into();
            }
            a
        })
        .collect();
    let r = inspect(w.path(), "upper.mat", &upper);
    assert_input_error(
        &r,
        "did you mean 'AY'? Map it in vehicle.toml: [channels] ay = { name = \"AY\" }",
    );
    // A 900x1x2 array is named with all its dimensions.
    let mut a = arrays(&d);
    let n = d.len();
    a[2] = MatArray {
        name: "ay".into(),
        dims: vec![n, 1, 2],
        data: [d.ay.clone(), d.ay.clone()].concat(),
    };
    let r = inspect(w.path(), "three.mat", &a);
    assert_input_error(&r, &format!("variable 'ay' is {n}x1x2, not a vector"));
    assert!(r.stdout.contains(&format!("{n}x1x2")), "{}", r.stdout);
    // A file none of whose variables is a channel: listed, with a note that says so.
    let r = inspect(
        w.path(),
        "other.mat",
        &[MatArray::column("speed", d.vx.clone())],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("note: not validated as a handling file"),
        "{}",
        r.stdout
    );
    // A [channels] mapping that names a variable the file lacks is named.
    let toml = w.path().join("data/vehicle.toml");
    let mut text = std::fs::read_to_string(&toml).unwrap();
    text.push_str("\n[channels]\nay = \"AccY\"\n");
    std::fs::write(&toml, text).unwrap();
    let r = inspect(
        w.path(),
        "other.mat",
        &[MatArray::column("speed", d.vx.clone())],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout
            .contains("note: [channels] ay = 'AccY' does not resolve"),
        "{}",
        r.stdout
    );
}

#[test]
fn the_bundled_records_and_both_test_vehicles_pass_the_unit_checks() {
    let none = BTreeMap::new();
    let check = |dir: &Path| {
        let mut n = 0;
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().to_string();
            if !name.ends_with(".mat") || name == "mroad.mat" {
                continue;
            }
            let kind = if name.starts_with("steady") {
                FileKind::SteadyState
            } else {
                FileKind::Dynamic
            };
            handling::load(&p, kind, &none).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
        n
    };
    assert_eq!(check(&data_dir()), 8);
    for car in ["tall_car", "other_car"] {
        assert!(check(&generated_car(car)) >= 8, "{car}");
    }
}
