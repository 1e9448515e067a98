//! The life of a fit file and of a command's outputs, through the `vdyn` binary: a file vdyn
//! cannot fully read or that was edited since vdyn wrote it is never rewritten; schema 4 is
//! migrated with every section kept; stale inputs are named; a failed command changes no fit
//! file; write targets keep their mode and are never a device, a missing folder or a
//! followed symlink; temp files of dead processes go; kill -9 at any moment leaves every
//! fit file old or new; SIGTERM leaves nothing behind; two reports into one folder give one
//! coherent set.
//!
//! Each refusal is checked as the acceptance asks: exit 2, one `error:` line naming the file
//! and key, within 10 s, and nothing written (the fit file byte for byte as it was, no
//! figure or document in the results folder).

use crate::common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A workspace with the bundled data and the repository's fit files.
fn full_workspace() -> crate::common::TempDir {
    let w = crate::common::tempdir().unwrap();
    copy_dir(&data_dir(), &w.path().join("data"));
    copy_dir(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("fits"),
        &w.path().join("fits"),
    );
    w
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap();
        if e.file_type().unwrap().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// The schema 4 fit files an older vdyn wrote (the bundled fits before schema 5).
fn schema4(case: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(format!("tests/fixtures/fitfile_schema4/{case}.toml"))
}

/// Runs vdyn and checks the time bound of the acceptance.
fn timed(dir: &Path, args: &[&str]) -> Run {
    let t = Instant::now();
    let r = vdyn(dir, args);
    assert!(
        t.elapsed() < Duration::from_secs(10),
        "{args:?} took {:?}",
        t.elapsed()
    );
    r
}

/// Every file below `dir` whose name ends in `.tmp`.
fn temps(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let Ok(rd) = std::fs::read_dir(dir) else {
        return out;
    };
    for e in rd.flatten() {
        let p = e.path();
        if e.file_type().unwrap().is_dir() {
            out.extend(temps(&p));
        } else if p.to_string_lossy().ends_with(".tmp") {
            out.push(p);
        }
    }
    out
}

/// The files of the results folder other than its lock.
fn results_written(w: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    fn walk(d: &Path, out: &mut Vec<PathBuf>) {
        if let Ok(rd) = std::fs::read_dir(d) {
            for e in rd.flatten() {
                if e.file_type().unwrap().is_dir() {
                    walk(&e.path(), out);
                } else if e.file_name() != ".vdyn.lock" {
                    out.push(e.path());
                }
            }
        }
    }
    walk(&w.join("results"), &mut out);
    out
}

fn read(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap()
}

#[test]
fn a_fit_file_vdyn_cannot_fully_read_is_refused_and_kept() {
    let w = full_workspace();
    let f = w.path().join("fits/loaded.toml");
    let good = std::fs::read_to_string(&f).unwrap();
    let without_meta: String = {
        // [meta] and [meta.inputs] removed.
        let mut out = String::new();
        let mut skip = false;
        for l in good.lines() {
            if l.starts_with('[') {
                skip = l.starts_with("[meta");
            }
            if !skip {
                out.push_str(l);
                out.push('\n');
            }
        }
        out
    };
    let cases: Vec<(String, &str)> = vec![
        (
            good.replace("schema_version = 6", "schema_version = 7"),
            "schema_version = 7: written by a newer vdyn",
        ),
        (without_meta, "no [meta] table"),
        (
            format!("{good}\n[damper]\nc_n_s_per_m = 1500.0\n"),
            "unknown section [damper]",
        ),
        (
            good.replace("[vehicle]\n", "[vehicle]\nmass = 1649.5\n"),
            "unknown field `mass`",
        ),
        (good.replace("mass_kg = ", "mass_kg = = "), "mass_kg"),
    ];
    for (text, needle) in cases {
        std::fs::write(&f, &text).unwrap();
        for args in [
            &["fit", "cornering", "--case", "loaded"][..],
            &["report", "--quiet"][..],
        ] {
            let r = timed(w.path(), args);
            assert_input_error(&r, needle);
            assert!(r.stderr.contains("fits/loaded.toml"), "{}", r.stderr);
            assert_eq!(read(&f), text.as_bytes(), "{args:?} rewrote the file");
            assert!(results_written(w.path()).is_empty(), "{args:?}");
        }
    }
}

#[test]
fn schema_4_files_are_migrated_with_every_section_kept() {
    let w = full_workspace();
    for case in ["loaded", "unloaded"] {
        std::fs::copy(schema4(case), w.path().join(format!("fits/{case}.toml"))).unwrap();
    }
    // Read for use as they are.
    let r = timed(
        w.path(),
        &["sim", "jturn", "--case", "loaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    // Rewritten by a fit of one section: every other section kept, its values unchanged.
    let r = timed(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let old: toml::Table =
        toml::from_str(&std::fs::read_to_string(schema4("loaded")).unwrap()).unwrap();
    let new: toml::Table =
        toml::from_str(&std::fs::read_to_string(w.path().join("fits/loaded.toml")).unwrap())
            .unwrap();
    assert_eq!(new["meta"]["schema_version"].as_integer(), Some(6));
    let sections = |t: &toml::Table| t.keys().cloned().collect::<Vec<_>>();
    assert_eq!(sections(&old), sections(&new));
    for s in [
        "meta",
        "vehicle",
        "cornering",
        "yaw_inertia",
        "relaxation",
        "axle",
        "roll",
    ] {
        assert!(new.contains_key(s), "section {s} lost");
    }
    let v = |t: &toml::Table, s: &str, k: &str| t[s][k]["value"].as_float().unwrap();
    // Sections the cornering fit does not write: the same numbers under the new keys.
    assert_eq!(
        v(&old, "yaw_inertia", "izz"),
        v(&new, "yaw_inertia", "izz_kgm2")
    );
    assert_eq!(
        v(&old, "relaxation", "k"),
        v(&new, "relaxation", "k_n_per_m")
    );
    assert_eq!(
        v(&old, "relaxation", "izz"),
        v(&new, "relaxation", "izz_kgm2")
    );
    assert_eq!(
        v(&old, "roll", "k_phi"),
        v(&new, "roll", "k_phi_nm_per_rad")
    );
    assert_eq!(
        v(&old, "axle", "small_signal_c1"),
        v(&new, "axle", "small_signal_c1_n_per_rad")
    );
    assert_eq!(
        old["axle"]["front"]["parameters"],
        new["axle"]["front"]["parameters"]
    );
    // σ is stored once: as k, with σ1 = C1/k, which is what schema 4 wrote as sigma1.
    assert!(new["relaxation"].get("sigma1").is_none());
    let sigma1 = v(&old, "cornering", "c1") / v(&old, "relaxation", "k");
    assert!((sigma1 / v(&old, "relaxation", "sigma1") - 1.0).abs() < 1e-12);
    // The rewritten file is one vdyn wrote: a second fit rewrites it without a word.
    let r = timed(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn schema_4_migration_keeps_every_value_of_every_section() {
    use vdyn::io::fitfile::FitFile;
    use vdyn::io::fitfile_migrate::{DROPPED, RENAMES, RENAMES_6, VALUES_6};
    for case in ["loaded", "unloaded"] {
        let old: toml::Table =
            toml::from_str(&std::fs::read_to_string(schema4(case)).unwrap()).unwrap();
        let f = FitFile::load(&schema4(case)).unwrap();
        let new: toml::Table = toml::from_str(&f.to_toml().unwrap()).unwrap();
        // Every leaf of the old file is in the new one, under its new name, or dropped.
        fn leaves(prefix: &str, t: &toml::Table, out: &mut Vec<(String, toml::Value)>) {
            for (k, v) in t {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                match v {
                    toml::Value::Table(inner) => leaves(&key, inner, out),
                    other => out.push((key, other.clone())),
                }
            }
        }
        let (mut o, mut n) = (Vec::new(), Vec::new());
        leaves("", &old, &mut o);
        leaves("", &new, &mut n);
        let renamed = |key: &str| -> Option<String> {
            for (table, from, to) in RENAMES.iter().chain(RENAMES_6) {
                for tail in ["", ".value", ".ci95"] {
                    if key == format!("{table}.{from}{tail}") {
                        return Some(format!("{table}.{to}{tail}"));
                    }
                }
            }
            for (table, k) in DROPPED {
                if key.starts_with(&format!("{table}.{k}")) {
                    return None;
                }
            }
            Some(key.to_string())
        };
        let mut kept = 0;
        for (k, v) in &o {
            if k == "meta.schema_version" {
                continue;
            }
            let Some(nk) = renamed(k) else { continue };
            // Compared as text, so that nan equals nan; a value schema 6 spells anew in its
            // new spelling, a value written to three significant digits at that precision.
            let got = n.iter().find(|(key, _)| key == &nk);
            let want = VALUES_6
                .iter()
                .find(|(t, key, old, _)| k == &format!("{t}.{key}") && v.as_str() == Some(*old))
                .map_or(v.clone(), |x| toml::Value::String(x.3.into()));
            let three = |x: &toml::Value| format!("{:.2e}", x.as_float().unwrap_or(f64::NAN));
            if vdyn::io::fitfile::SHORT_KEYS.iter().any(|s| k.ends_with(s)) {
                assert_eq!(got.map(|g| three(&g.1)), Some(three(&want)), "{case}: {k}");
                kept += 1;
                continue;
            }
            assert_eq!(
                got.map(|g| g.1.to_string()),
                Some(want.to_string()),
                "{case}: {k} → {nk}"
            );
            kept += 1;
        }
        assert!(kept > 100, "{case}: {kept} values compared");
    }
}

#[test]
fn a_hand_edited_fit_file_is_not_overwritten_by_fit_or_report() {
    let w = full_workspace();
    let f = w.path().join("fits/loaded.toml");
    let text = std::fs::read_to_string(&f).unwrap();
    // Izz of the relaxation fit doubled by hand.
    let t: toml::Table = toml::from_str(&text).unwrap();
    let izz = t["relaxation"]["izz_kgm2"]["value"].as_float().unwrap();
    let edited = text.replacen(
        &format!("value = {izz:?}"),
        &format!("value = {:?}", 2.0 * izz),
        1,
    );
    assert_ne!(edited, text);
    std::fs::write(&f, &edited).unwrap();
    // Used as edited.
    let r = timed(
        w.path(),
        &["--json", "sim", "jturn", "--case", "loaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(
        j["params"]["izz_relaxation_kg_m2"].as_f64(),
        Some(2.0 * izz)
    );
    // Never overwritten.
    for args in [
        &["fit", "cornering", "--case", "loaded"][..],
        &["fit", "frf", "--case", "loaded", "--relaxation"][..],
        &["report", "--quiet"][..],
    ] {
        let r = timed(w.path(), args);
        assert_input_error(&r, "fits/loaded.toml: edited since vdyn wrote it");
        assert!(r.stderr.contains("content_sha256"), "{}", r.stderr);
        assert_eq!(read(&f), edited.as_bytes(), "{args:?}");
        assert!(results_written(w.path()).is_empty(), "{args:?}");
    }
}

#[test]
fn a_stale_fit_is_named_with_its_input_and_the_command_that_refreshes_it() {
    let w = full_workspace();
    let uses: [&[&str]; 3] = [
        &["sim", "jturn", "--case", "loaded", "--no-figures"],
        &["eigen", "--speeds", "50,100", "--no-figures"],
        &[
            "fit",
            "frf",
            "--case",
            "loaded",
            "--relaxation",
            "--no-figures",
        ],
    ];
    // Fresh: no warning.
    let r = timed(w.path(), uses[0]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(!r.stderr.contains("stale"), "{}", r.stderr);
    // The random-steer record replaced (by the other case's).
    std::fs::copy(
        data_dir().join("pseudo_random_unloaded.mat"),
        w.path().join("data/pseudo_random_loaded.mat"),
    )
    .unwrap();
    let fits_before = read(&w.path().join("fits/loaded.toml"));
    for args in &uses[..2] {
        let r = timed(w.path(), args);
        assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
        assert!(
            r.stderr.contains("warning: fits/loaded.toml is stale: pseudo_random_loaded.mat changed since the fit")
                && r.stderr.contains("`vdyn fit frf --case loaded --relaxation`"),
            "{args:?}: {}",
            r.stderr
        );
        let mut strict = vec!["--strict"];
        strict.extend_from_slice(args);
        let r = timed(w.path(), &strict);
        assert_input_error(
            &r,
            "fits/loaded.toml: stale fit: pseudo_random_loaded.mat changed",
        );
    }
    assert_eq!(read(&w.path().join("fits/loaded.toml")), fits_before);
    // `fit frf` refits the replaced record: no warning about it, even with --strict.
    let mut refit = vec!["--strict"];
    refit.extend_from_slice(uses[2]);
    let r = timed(w.path(), &refit);
    assert!(!r.stderr.contains("stale"), "{}", r.stderr);
    std::fs::write(w.path().join("fits/loaded.toml"), &fits_before).unwrap();
    std::fs::copy(
        data_dir().join("pseudo_random_loaded.mat"),
        w.path().join("data/pseudo_random_loaded.mat"),
    )
    .unwrap();
    // An axle mass of vehicle.toml changed: the fit fitted from the old one is stale.
    let vt = w.path().join("data/vehicle.toml");
    let v = std::fs::read_to_string(&vt).unwrap();
    let t: toml::Table = toml::from_str(&v).unwrap();
    let m = t["cases"]["loaded"]["front_axle_mass"].as_float().unwrap();
    std::fs::write(
        &vt,
        v.replace(
            &format!("front_axle_mass = {m:?}"),
            &format!("front_axle_mass = {:?}", m + 10.0),
        ),
    )
    .unwrap();
    let r = timed(
        w.path(),
        &["--strict", "fit", "frf", "--case", "loaded", "--relaxation"],
    );
    assert_input_error(&r, "vehicle.toml front_axle_mass of case loaded");
    assert!(
        r.stderr.contains("`vdyn fit cornering --case loaded`"),
        "{}",
        r.stderr
    );
    assert_eq!(read(&w.path().join("fits/loaded.toml")), fits_before);
    assert!(results_written(w.path()).is_empty());
    // Refreshed by the command named: fresh again.
    let r = timed(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = timed(
        w.path(),
        &[
            "--strict",
            "sim",
            "jturn",
            "--case",
            "loaded",
            "--no-figures",
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn a_failed_command_changes_no_fit_file() {
    let w = full_workspace();
    let fits: Vec<PathBuf> = ["loaded", "unloaded"]
        .iter()
        .map(|c| w.path().join(format!("fits/{c}.toml")))
        .collect();
    // Schema 4 files, so that any rewrite would change their bytes.
    for (p, c) in fits.iter().zip(["loaded", "unloaded"]) {
        std::fs::copy(schema4(c), p).unwrap();
    }
    let before: Vec<Vec<u8>> = fits.iter().map(|p| read(p)).collect();
    let file = w.path().join("a_file");
    std::fs::write(&file, "not a folder").unwrap();
    // The results folder a file; its figure folder a file; its documents' folder a file.
    std::fs::create_dir_all(w.path().join("r2")).unwrap();
    std::fs::write(w.path().join("r2/cornering"), "x").unwrap();
    std::fs::create_dir_all(w.path().join("r3")).unwrap();
    std::fs::write(w.path().join("r3/figures"), "x").unwrap();
    let runs: [(&[&str], &str); 4] = [
        (
            &["--results-dir", "a_file", "fit", "cornering", "--all"],
            "a_file",
        ),
        (
            &["--results-dir", "r2", "fit", "cornering", "--all"],
            "r2/cornering",
        ),
        (&["--results-dir", "a_file", "report", "--quiet"], "a_file"),
        (&["--results-dir", "r3", "report", "--quiet"], "r3/figures"),
    ];
    for (args, needle) in runs {
        let r = timed(w.path(), args);
        assert_input_error(&r, needle);
        for (p, b) in fits.iter().zip(&before) {
            assert_eq!(&read(p), b, "{args:?} changed {}", p.display());
        }
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "not a folder");
}

#[test]
fn write_targets_keep_their_mode_and_are_never_a_device_a_missing_folder_or_a_followed_link() {
    use std::os::unix::fs::{FileTypeExt, PermissionsExt};
    let w = full_workspace();
    let f = w.path().join("fits/loaded.toml");
    std::fs::set_permissions(&f, std::fs::Permissions::from_mode(0o600)).unwrap();
    let r = timed(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--no-figures"],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(
        std::fs::metadata(&f).unwrap().permissions().mode() & 0o777,
        0o600
    );
    // A symlinked lock is refused, and its target not created.
    let lock = w.path().join("fits/loaded.toml.lock");
    let _ = std::fs::remove_file(&lock);
    std::os::unix::fs::symlink(w.path().join("outside.lock"), &lock).unwrap();
    let r = timed(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--no-figures"],
    );
    assert_input_error(&r, "symbolic link");
    assert!(!w.path().join("outside.lock").exists());
    std::fs::remove_file(&lock).unwrap();
    // --export: a device is refused (and stays a device), a missing folder is not created.
    let sim = |target: &str| {
        timed(
            w.path(),
            &[
                "sim",
                "jturn",
                "--case",
                "loaded",
                "--no-figures",
                "--export",
                target,
            ],
        )
    };
    assert_input_error(
        &sim("/dev/full"),
        "/dev/full: is a device, not a regular file",
    );
    assert!(std::fs::metadata("/dev/full")
        .unwrap()
        .file_type()
        .is_char_device());
    assert_input_error(&sim("nowhere/x.mat"), "folder nowhere does not exist");
    assert!(!w.path().join("nowhere").exists());
    let r = sim("x.mat");
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(w.path().join("x.mat").is_file());
}

#[test]
fn temp_files_of_dead_processes_are_removed_and_a_file_size_limit_is_an_error() {
    let w = full_workspace();
    // pid 2147483000 never runs (Linux pids stay below 2^22).
    let dead = [
        w.path().join("fits/.loaded.toml.2147483000-0-0000beef.tmp"),
        w.path()
            .join("results/cornering/.fig.svg.2147483000-3-0000beef.tmp"),
    ];
    let mine = w.path().join("fits/notes.tmp");
    for d in dead.iter().chain([&mine]) {
        std::fs::create_dir_all(d.parent().unwrap()).unwrap();
        std::fs::write(d, "partial").unwrap();
    }
    let r = timed(w.path(), &["fit", "cornering", "--case", "loaded"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    for d in &dead {
        assert!(!d.exists(), "{} left", d.display());
    }
    assert!(mine.exists(), "a file vdyn did not write was removed");
    std::fs::remove_file(&mine).unwrap();
    // ulimit -f: the write fails with an error line instead of killing vdyn, and no partial
    // temp file stays.
    let out = Command::new("sh")
        .arg("-c")
        .arg("ulimit -f 8 && exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_vdyn"))
        .args(["report", "--quiet"])
        .current_dir(w.path())
        .output()
        .unwrap();
    let r = Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into(),
        stderr: String::from_utf8_lossy(&out.stderr).into(),
    };
    assert_input_error(&r, "cannot write file");
    assert!(temps(w.path()).is_empty(), "{:?}", temps(w.path()));
}

/// A small deterministic generator of delays.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self, max: u64) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) % max.max(1)
    }
}

fn spawn(dir: &Path, args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_vdyn"))
        .args(args)
        .current_dir(dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

#[test]
fn kill_9_at_random_moments_leaves_every_fit_file_old_or_new() {
    let w = full_workspace();
    let f = w.path().join("fits/loaded.toml");
    let old = read(&schema4("loaded"));
    let args = ["fit", "cornering", "--all"];
    // The new file, from one run to the end, and the run's duration.
    std::fs::write(&f, &old).unwrap();
    let t = Instant::now();
    let r = vdyn(w.path(), &args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let span = t.elapsed().as_micros() as u64;
    let new = read(&f);
    assert_ne!(old, new);
    let mut rng = Lcg(26);
    let mut finished = 0;
    for round in 0..60 {
        std::fs::write(&f, &old).unwrap();
        let mut ch = spawn(w.path(), &args);
        std::thread::sleep(Duration::from_micros(rng.next(span + span / 4)));
        let _ = ch.kill();
        let status = ch.wait().unwrap();
        finished += status.success() as usize;
        let now = read(&f);
        assert!(
            now == old || now == new,
            "round {round}: a partial fit file"
        );
    }
    assert!(finished < 60, "no run was killed");
    // The next run removes what the killed ones left.
    let r = vdyn(w.path(), &args);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert_eq!(read(&f), new);
    assert!(temps(w.path()).is_empty(), "{:?}", temps(w.path()));
}

#[test]
fn sigterm_and_sigint_leave_no_temp_file_behind() {
    let w = full_workspace();
    let args = ["report", "--quiet"];
    let t = Instant::now();
    assert_eq!(vdyn(w.path(), &args).code, 0);
    let span = t.elapsed().as_micros() as u64;
    let mut rng = Lcg(7401);
    for round in 0..16 {
        let ch = spawn(w.path(), &args);
        std::thread::sleep(Duration::from_micros(rng.next(span)));
        let sig = if round % 2 == 0 {
            libc::SIGTERM
        } else {
            libc::SIGINT
        };
        // SAFETY: a signal to our own child.
        unsafe { libc::kill(ch.id() as i32, sig) };
        let out = ch.wait_with_output().unwrap();
        let code = out.status.code();
        // Before main installs the handlers (no file written yet) the signal kills it.
        use std::os::unix::process::ExitStatusExt;
        assert!(
            code == Some(0) || code == Some(128 + sig) || out.status.signal() == Some(sig),
            "round {round}: {:?}",
            out.status
        );
        assert!(
            temps(w.path()).is_empty(),
            "round {round}: {:?}",
            temps(w.path())
        );
    }
}

#[test]
fn two_concurrent_reports_into_one_folder_give_one_coherent_set() {
    let w = full_workspace();
    // A second data folder whose report differs: the loaded case only.
    let mut b = std::fs::read_to_string(w.path().join("data/vehicle.toml")).unwrap();
    let start = b.find("[cases.unloaded]").unwrap();
    let end = b[start..].find("[cases.loaded]").unwrap() + start;
    b.replace_range(start..end, "");
    copy_dir(&w.path().join("data"), &w.path().join("data_b"));
    std::fs::write(w.path().join("data_b/vehicle.toml"), b).unwrap();
    std::fs::create_dir_all(w.path().join("fits_b")).unwrap();
    let runs = [
        vec!["--data-dir", "data", "report", "--quiet"],
        vec![
            "--data-dir",
            "data_b",
            "--fits-dir",
            "fits_b",
            "report",
            "--quiet",
        ],
    ];
    for round in 0..3 {
        let children: Vec<_> = runs.iter().map(|a| spawn(w.path(), a)).collect();
        for c in children {
            assert!(
                c.wait_with_output().unwrap().status.success(),
                "round {round}"
            );
        }
        let res = w.path().join("results");
        let summary: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(res.join("summary.json")).unwrap())
                .unwrap();
        let n = summary["cases"].as_array().unwrap().len();
        let says = format!("{n} cases in the order of vehicle.toml");
        for doc in ["report.md", "index.html"] {
            let text = std::fs::read_to_string(res.join(doc)).unwrap();
            assert!(
                text.contains(&says),
                "round {round}: {doc} is of the other run"
            );
        }
        assert!(temps(w.path()).is_empty());
    }
}
