//! The adversarial suite: every input vdyn reads, fed what a careful tester would try —
//! FIFOs and devices in place of files, absurd numbers in every file and option, typos,
//! hand edits that break a fit file's relations. Each case must end, within
//! [`TIME_LIMIT`], with exit 2 and one line `error: …` naming the file, key or option (and
//! the value and its range where there is one), and must write nothing: the folder's files
//! are the same bytes afterwards.
//!
//! The property test at the end puts random absurd values (±1e308, 0, −1, 1e-300, NaN,
//! ±inf, a "NaN" string) into random keys of each input file and asks the same.

use crate::common;

use common::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How long one refused command may take (a debug binary on a loaded machine; each of
/// these takes well under a second when the input is refused where it enters).
const TIME_LIMIT: Duration = Duration::from_secs(10);

/// A work folder: data/ with the configuration files (the MAT files as symlinks to the
/// bundled ones, which are regular files), and fits/ with the bundled fit files.
fn folder() -> crate::common::TempDir {
    let w = workspace();
    for f in std::fs::read_dir(data_dir()).unwrap() {
        let f = f.unwrap().path();
        if f.extension().is_some_and(|e| e == "mat") {
            std::os::unix::fs::symlink(&f, w.path().join("data").join(f.file_name().unwrap()))
                .unwrap();
        }
    }
    let fits = w.path().join("fits");
    std::fs::create_dir_all(&fits).unwrap();
    for case in ["loaded", "unloaded"] {
        let src = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("fits/{case}.toml"));
        std::fs::copy(src, fits.join(format!("{case}.toml"))).unwrap();
    }
    w
}

/// Every file under `dir` (symlinks not followed) with its bytes, or its link target.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            let m = std::fs::symlink_metadata(&p).unwrap();
            if m.is_dir() {
                stack.push(p);
            } else if m.file_type().is_symlink() {
                let t = std::fs::read_link(&p).unwrap();
                out.insert(p, t.into_os_string().into_encoded_bytes());
            } else if m.is_file() {
                out.insert(p.clone(), std::fs::read(&p).unwrap());
            } else {
                out.insert(p, b"(special file)".to_vec());
            }
        }
    }
    out
}

/// Runs vdyn in `dir` with a time limit; the output goes to files outside `dir`.
fn run_bounded(dir: &Path, args: &[&str]) -> (Run, Duration) {
    let logs = crate::common::tempdir().unwrap();
    let (o, e) = (logs.path().join("out"), logs.path().join("err"));
    let t0 = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&o).unwrap())
        .stderr(std::fs::File::create(&e).unwrap())
        .spawn()
        .unwrap();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if t0.elapsed() > TIME_LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("vdyn {args:?} did not end within {TIME_LIMIT:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let run = Run {
        code: status.code().unwrap_or(-1),
        stdout: std::fs::read_to_string(&o).unwrap_or_default(),
        stderr: std::fs::read_to_string(&e).unwrap_or_default(),
    };
    (run, t0.elapsed())
}

/// Runs vdyn and asserts a refusal: exit 2 within the time limit, one `error:` line that
/// contains `needle`, and nothing written to the folder.
fn refused(dir: &Path, args: &[&str], needle: &str) -> String {
    let before = snapshot(dir);
    let (r, took) = run_bounded(dir, args);
    assert_input_error(&r, needle);
    assert!(took < TIME_LIMIT, "{args:?} took {took:?}");
    let after = snapshot(dir);
    assert!(
        before == after,
        "{args:?} wrote to the folder: {:?}",
        after
            .keys()
            .filter(|k| before.get(*k) != after.get(*k))
            .collect::<Vec<_>>()
    );
    r.stderr.lines().next().unwrap_or_default().to_string()
}

/// `text` with the value of `key` in table `table` ("" for the first match anywhere)
/// replaced by `f(old value)`.
fn edit(text: &str, table: &str, key: &str, f: impl Fn(&str) -> String) -> String {
    let start = if table.is_empty() {
        0
    } else {
        text.find(&format!("\n[{table}]"))
            .unwrap_or_else(|| panic!("no [{table}]"))
    };
    let at = start
        + text[start..]
            .find(&format!("\n{key} = "))
            .unwrap_or_else(|| panic!("no {key} in [{table}]"))
        + 1;
    let value_at = at + key.len() + 3;
    let end = text[value_at..]
        .find('\n')
        .map_or(text.len(), |i| value_at + i);
    format!(
        "{}{}{}",
        &text[..value_at],
        f(&text[value_at..end]),
        &text[end..]
    )
}

/// A change of a value's text.
type Edit = Box<dyn Fn(&str) -> String>;

/// An input file, the command that reads it, and its numeric keys (table, key).
type Input = (
    &'static str,
    &'static [&'static str],
    Vec<(&'static str, &'static str)>,
);

fn number(v: &str) -> f64 {
    v.trim().parse().unwrap()
}

fn edit_file(path: &Path, table: &str, key: &str, f: impl Fn(&str) -> String) {
    let t = std::fs::read_to_string(path).unwrap();
    std::fs::write(path, edit(&t, table, key, f)).unwrap();
}

fn mkfifo(p: &Path) {
    assert!(Command::new("mkfifo").arg(p).status().unwrap().success());
}

const SIM: [&str; 5] = ["sim", "jturn", "--case", "loaded", "--no-figures"];

#[test]
fn fifos_and_devices_are_refused_instead_of_hanging() {
    let w = folder();
    let d = w.path();
    // A FIFO as vehicle.toml: every command that needs it refuses it; halfcar modes, which
    // does not, still runs.
    let vt = d.join("data/vehicle.toml");
    std::fs::remove_file(&vt).unwrap();
    mkfifo(&vt);
    let (r, took) = run_bounded(d, &["halfcar", "modes"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(took < TIME_LIMIT);
    let l = refused(
        d,
        &["fit", "cornering", "--case", "loaded"],
        "data/vehicle.toml",
    );
    assert!(l.ends_with("is a FIFO, not a regular file — give the path of a regular file (a FIFO or device is never read: it could hang or never end)"), "{l}");
    std::fs::remove_file(&vt).unwrap();
    std::fs::copy(data_dir().join("vehicle.toml"), &vt).unwrap();
    // A FIFO as a MAT file.
    let fifo = d.join("data/f.mat");
    mkfifo(&fifo);
    refused(
        d,
        &["inspect", "data/f.mat"],
        "data/f.mat: is a FIFO, not a regular file",
    );
    // /dev/zero through a symlinked fit file, and given to inspect under a small limit.
    let fit = d.join("fits/loaded.toml");
    std::fs::remove_file(&fit).unwrap();
    std::os::unix::fs::symlink("/dev/zero", &fit).unwrap();
    refused(
        d,
        &SIM,
        "fits/loaded.toml: is a character device, not a regular file",
    );
    refused(
        d,
        &["--max-input", "1MiB", "inspect", "/dev/zero"],
        "/dev/zero: is a character device, not a regular file",
    );
}

#[test]
fn implausible_or_inconsistent_fit_files_are_refused_with_key_value_and_range() {
    let cases: Vec<(&str, &str, Edit, &str)> = vec![
        // The mass ten times the scales' sum.
        (
            "vehicle",
            "mass_kg",
            Box::new(|v| format!("{}", 10.0 * number(v))),
            "vehicle.mass_kg = front_axle_mass_kg + rear_axle_mass_kg: ",
        ),
        // a moved by half a metre: a + b ≠ l.
        (
            "vehicle",
            "a_m",
            Box::new(|v| format!("{}", number(v) + 0.5)),
            "vehicle.a_m + vehicle.b_m = wheelbase_m: ",
        ),
        // An axle mass changed (unused by the models, yet it no longer sums to the mass).
        (
            "vehicle",
            "front_axle_mass_kg",
            Box::new(|v| format!("{}", number(v) + 100.0)),
            "vehicle.mass_kg = front_axle_mass_kg + rear_axle_mass_kg: ",
        ),
        // C1 typed in kN/rad.
        (
            "cornering.c1_n_per_rad",
            "value",
            Box::new(|v| format!("{}", number(v) / 1000.0)),
            "outside the plausible range of an axle cornering stiffness, [1000, 1e7] N/rad",
        ),
        // The C2 the relaxation fit held set far below C1 (an unstable car): it no longer
        // agrees with the small-signal C2 it was copied from. (σ is stored once, as k, so it
        // cannot be edited apart from C and k.)
        (
            "relaxation.stiffness.c2_n_per_rad",
            "value",
            Box::new(|_| "2318.6".into()),
            "relaxation.stiffness.c2_n_per_rad = axle.small_signal_c2_n_per_rad: ",
        ),
        (
            "axle.front.parameters",
            "B",
            Box::new(|_| "nan".into()),
            "axle.front.parameters.B = NaN 1/rad is outside the plausible range",
        ),
        (
            "axle.front.parameters",
            "D",
            Box::new(|v| format!("{}", -number(v))),
            "is not positive, outside the plausible range of a Magic Formula peak force D",
        ),
        (
            "meta",
            "case",
            Box::new(|_| "\"unloaded\"".into()),
            "[meta] case = \"unloaded\", but it is read for case 'loaded'",
        ),
        (
            "cornering.c1_n_per_rad",
            "value",
            Box::new(|_| "1e300".into()),
            "cornering.c1_n_per_rad.value = 1e300 N/rad is outside",
        ),
        (
            "vehicle",
            "mass_kg",
            Box::new(|_| "1e300".into()),
            "vehicle.mass_kg = 1e300 kg is outside",
        ),
        (
            "vehicle",
            "steering_ratio",
            Box::new(|_| "1e-300".into()),
            "vehicle.steering_ratio = 1e-300 is outside",
        ),
    ];
    let w = folder();
    let fit = w.path().join("fits/loaded.toml");
    let good = std::fs::read(&fit).unwrap();
    for (table, key, f, needle) in &cases {
        edit_file(&fit, table, key, f);
        if *table == "meta" {
            // A file of another case is also stale against this case's vehicle.toml values;
            // the warnings come first, the refusal is the last line.
            let r = vdyn(w.path(), &SIM);
            assert_eq!(r.code, 2, "{}", r.stderr);
            let last = r.stderr.lines().last().unwrap_or_default();
            assert!(
                last.starts_with("error: fits/loaded.toml: ") && last.contains(needle),
                "{}",
                r.stderr
            );
            std::fs::write(&fit, &good).unwrap();
            continue;
        }
        let l = refused(w.path(), &SIM, needle);
        assert!(l.starts_with("error: fits/loaded.toml: "), "{l}");
        // The fits that start from the file refuse it too, before the line search.
        if *key == "value" && *table == "cornering.c1_n_per_rad" {
            refused(w.path(), &["fit", "frf", "--case", "loaded"], needle);
        }
        std::fs::write(&fit, &good).unwrap();
    }
}

#[test]
fn absurd_configuration_values_and_channel_typos_are_refused() {
    let w = folder();
    let d = w.path();
    let vt = d.join("data/vehicle.toml");
    let hc = d.join("data/halfcar.toml");
    let fit = ["fit", "cornering", "--case", "loaded"];
    let good_vt = std::fs::read(&vt).unwrap();
    for (table, key, value, needle) in [
        ("cases.loaded", "front_axle_mass", "1.7e308", "cases.loaded.front_axle_mass = 1.7e308 kg is outside the plausible range of an axle mass, [20, 50000] kg"),
        ("vehicle", "steering_ratio", "1e300", "vehicle.steering_ratio = 1e300 is outside the plausible range of a steering ratio, [1, 60]"),
        ("vehicle", "wheelbase", "1e300", "vehicle.wheelbase = 1e300 m is outside the plausible range of a wheelbase, [0.5, 20] m"),
    ] {
        edit_file(&vt, table, key, |_| value.into());
        refused(d, &fit, needle);
        std::fs::write(&vt, &good_vt).unwrap();
    }
    // A typo inside a [channels] entry: `scal` for `scale`.
    let mut t = String::from_utf8(good_vt.clone()).unwrap();
    t.push_str("\n[channels]\nay = { name = \"ay\", scal = 9.80665 }\n");
    std::fs::write(&vt, t).unwrap();
    refused(
        d,
        &fit,
        "unknown key `scal` in a [channels] entry: its keys are `name` and `scale`",
    );
    std::fs::write(&vt, &good_vt).unwrap();
    let good_hc = std::fs::read(&hc).unwrap();
    for (key, value, needle) in [
        (
            "corner_mass_front",
            "1.7e308",
            "halfcar.corner_mass_front = 1.7e308 kg is outside",
        ),
        (
            "wheelbase",
            "1e300",
            "halfcar.wheelbase = 1e300 m is outside",
        ),
    ] {
        edit_file(&hc, "halfcar", key, |_| value.into());
        refused(d, &["halfcar", "modes"], needle);
        std::fs::write(&hc, &good_hc).unwrap();
    }
}

#[test]
fn absurd_arguments_are_refused_before_any_work_is_allocated() {
    let w = folder();
    let d = w.path();
    for (args, needle) in [
        (&["halfcar", "flat", "--duration", "1e12"][..], "--duration: 1e12 s is outside the plausible range of a simulated duration, [0.001, 600] s"),
        (&["halfcar", "flat", "--duration", "2e4"][..], "--duration: 20000 s is outside"),
        (&["halfcar", "step", "--speed", "1e-9"][..], "--speed: 1e-9 km/h is outside the plausible range of a vehicle speed, [0.5, 500] km/h"),
        (&["halfcar", "road", "--speed", "1e-6"][..], "--speed: 1e-6 km/h is outside"),
        (&["halfcar", "optimise", "--speed", "1e-6"][..], "--speed: 1e-6 km/h is outside"),
        (&["tyre", "brush", "--alpha=-1e308:1e308:1e308"][..], "range '-1e308:1e308:1e308' has inf points (at most 1e6)"),
        (&["tyre", "brush", "--fz", "1e308"][..], "--fz: 1e308 N is outside the plausible range of a wheel load"),
        (&["tyre", "brush", "--kappa", "1e308"][..], "--kappa: 1e308 is outside the plausible range of a longitudinal slip, [-1, 10]"),
        (&["tyre", "contact-length", "--fz-max", "1e308"][..], "--fz-max: 1e308 N is outside"),
        (&["sim", "jturn", "--case", "loaded", "--speed", "1e308"][..], "1e308 km/h is outside the plausible range of a vehicle speed"),
        (&["sim", "jturn", "--case", "loaded", "--speed", "1e-300"][..], "1e-300 km/h is outside"),
        (&["eigen", "--speeds", "1e308"][..], "1e308 km/h is outside the plausible range of a vehicle speed"),
    ] {
        refused(d, args, needle);
    }
}

/// Values no physical quantity of an input file can take.
const ABSURD: [&str; 9] = [
    "1e308", "-1e308", "-1.0", "0.0", "1e-300", "nan", "inf", "-inf", "\"NaN\"",
];

/// Each input file, the command that reads it, and its numeric keys.
fn inputs() -> Vec<Input> {
    let halfcar = [
        "wheelbase",
        "corner_mass_front",
        "corner_mass_rear",
        "pitch_inertia",
        "unsprung_mass_front",
        "unsprung_mass_rear",
        "spring_front",
        "spring_rear",
        "damper_front",
        "damper_rear",
        "tyre_stiffness",
        "gravity",
    ];
    vec![
        (
            "data/vehicle.toml",
            &["fit", "cornering", "--case", "loaded"][..],
            vec![
                ("vehicle", "wheelbase"),
                ("vehicle", "steering_ratio"),
                ("cases.loaded", "front_axle_mass"),
                ("cases.loaded", "rear_axle_mass"),
            ],
        ),
        (
            "data/halfcar.toml",
            &["halfcar", "modes"][..],
            halfcar.iter().map(|k| ("halfcar", *k)).collect(),
        ),
        (
            "data/brush.toml",
            &["tyre", "brush"][..],
            ["r_f", "c_z", "c_p", "mu"]
                .iter()
                .map(|k| ("brush", *k))
                .collect(),
        ),
        (
            "fits/loaded.toml",
            &SIM[..],
            vec![
                ("vehicle", "mass_kg"),
                ("vehicle", "a_m"),
                ("vehicle", "b_m"),
                ("vehicle", "wheelbase_m"),
                ("vehicle", "steering_ratio"),
                ("vehicle", "rear_axle_mass_kg"),
                ("cornering.c1_n_per_rad", "value"),
                ("cornering.c2_n_per_rad", "value"),
                ("yaw_inertia.izz_kgm2", "value"),
                ("relaxation.k_n_per_m", "value"),
                ("relaxation.izz_kgm2", "value"),
                ("axle.rear.parameters", "C"),
                ("axle.rear.parameters", "D"),
            ],
        ),
    ]
}

/// 12 random (file, key, absurd value) cases.
#[test]
fn random_absurd_numbers_in_any_input_file_give_exit_2_within_the_time_limit() {
    let files = inputs();
    for_cases(12, |rng| {
        let w = folder();
        let (path, args, keys) = &files[index_below(rng, files.len())];
        let (table, k) = keys[index_below(rng, keys.len())];
        let value = ABSURD[index_below(rng, ABSURD.len())];
        edit_file(&w.path().join(path), table, k, |_| value.into());
        // The file and the key are named; for a number, the value too.
        let l = refused(w.path(), args, path);
        assert!(l.contains(k), "{path} {table}.{k} = {value}: {l}");
    });
}

#[test]
fn a_consistent_fit_file_of_an_unstable_car_is_simulated_with_a_warning() {
    // C2 of every copy set to 30 kN/rad (C1 stays about 113 kN/rad): η < 0, a critical speed
    // near 40 km/h, far below the J-turn's 100 km/h. The file is consistent, so it is used;
    // the output says the models are unstable instead of printing a fit % alone.
    let w = folder();
    let fit = w.path().join("fits/loaded.toml");
    for table in [
        "axle.small_signal_c2_n_per_rad",
        "yaw_inertia.stiffness.c2_n_per_rad",
        "relaxation.stiffness.c2_n_per_rad",
    ] {
        edit_file(&fit, table, "value", |_| "30000.0".into());
    }
    let r = vdyn(w.path(), &SIM);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for model in ["model without relaxation", "relaxation model"] {
        assert!(
            r.stdout.contains(&format!(
                "warning: the {model} is unstable at 100.0 km/h, above its critical speed"
            )),
            "{}",
            r.stdout
        );
    }
}
