//! The argument grammar: conflicts, closed choices, value parsers and units are checked by
//! clap before any file is read, its whole message (with tips) is kept, and completions are
//! generated.

use crate::common;

use common::*;

#[test]
fn conflicts_and_requirements_are_usage_errors_before_any_file_is_read() {
    // An empty folder: had a file been read first, the error would name a missing file.
    let w = crate::common::tempdir().unwrap();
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
    let w = crate::common::tempdir().unwrap();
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

/// `text` without the temporary folder's path (whose random name may hold "1e5").
fn without(text: &str, dir: &std::path::Path) -> String {
    text.replace(dir.to_str().unwrap(), "<dir>")
}

/// The e-notation numbers of `text`: a digit, `e` or `E`, an optional sign and a digit.
fn e_notation(text: &str) -> Vec<String> {
    let b = text.as_bytes();
    let mut hits = Vec::new();
    for i in 1..b.len() {
        if !(b[i] == b'e' || b[i] == b'E') || !b[i - 1].is_ascii_digit() {
            continue;
        }
        let j = if matches!(b.get(i + 1), Some(b'+' | b'-')) {
            i + 2
        } else {
            i + 1
        };
        if b.get(j).is_some_and(u8::is_ascii_digit) {
            let from = text[..i].rfind(char::is_whitespace).map_or(0, |k| k + 1);
            let to = text[i..]
                .find(char::is_whitespace)
                .map_or(text.len(), |k| i + k);
            hits.push(text[from..to].to_string());
        }
    }
    hits
}

/// Runs the usual commands on `data` with a fits folder that starts from `fits` (or empty),
/// and returns each command with the e-notation numbers it printed.
fn e_notation_of_commands(
    data: &std::path::Path,
    fits: Option<&std::path::Path>,
    cases: &[&str],
) -> Vec<String> {
    let w = crate::common::tempdir().unwrap();
    let fd = w.path().join("fits");
    std::fs::create_dir_all(&fd).unwrap();
    if let Some(f) = fits {
        for e in std::fs::read_dir(f).unwrap() {
            let e = e.unwrap().path();
            std::fs::copy(&e, fd.join(e.file_name().unwrap())).unwrap();
        }
    }
    let (d, f, r) = (
        data.to_str().unwrap().to_string(),
        fd.to_str().unwrap().to_string(),
        w.path().join("results").to_str().unwrap().to_string(),
    );
    let mut commands: Vec<Vec<&str>> = Vec::new();
    for &case in cases {
        commands.extend([
            vec!["fit", "cornering", "--case", case],
            vec!["fit", "axle", "--case", case],
            vec!["fit", "frf", "--case", case, "--show-matrices"],
            vec!["fit", "frf", "--case", case, "--relaxation"],
            vec!["fit", "frf", "--case", case, "--model", "roll+relaxation"],
            vec!["fit", "timedomain", "--case", case, "--test", "jturn"],
            vec!["sim", "jturn", "--case", case, "--model", "all"],
            vec!["sim", "lane-change", "--case", case, "--model", "all"],
        ]);
    }
    commands.extend([
        vec!["eigen"],
        vec!["road", "psd"],
        vec!["halfcar", "params"],
        vec!["halfcar", "flat"],
        vec!["halfcar", "flat", "--no-preload"],
        vec!["halfcar", "step"],
        vec!["halfcar", "road"],
        vec!["halfcar", "modes"],
        vec!["halfcar", "optimise"],
        vec!["tyre", "contact-length"],
        vec![
            "tyre", "brush", "--kappa", "0.05", "--alpha", "2", "--fz", "4000",
        ],
        vec!["tyre", "plots"],
        vec!["inspect", "pseudo_random"],
    ]);
    let mut found = Vec::new();
    for c in &commands {
        let mut args = vec!["--data-dir", &d, "--fits-dir", &f, "--results-dir", &r];
        let file;
        if c[0] == "inspect" {
            file = data
                .join(format!("{}_{}.mat", c[1], cases[0]))
                .to_str()
                .unwrap()
                .to_string();
            args.extend(["inspect", file.as_str()]);
        } else {
            args.extend(c);
        }
        let run = vdyn(w.path(), &args);
        assert_eq!(run.code, 0, "{c:?}: {}", run.stderr);
        let hits = e_notation(&without(&run.stdout, w.path()));
        if !hits.is_empty() {
            found.push(format!("{c:?}: {hits:?}"));
        }
    }
    found
}

#[test]
fn the_usual_commands_print_no_e_notation_on_the_bundled_data() {
    assert_eq!(
        e_notation("p 9.9e-7, 1E5 and 2e3; the 3e"),
        ["9.9e-7,", "1E5", "2e3;"]
    );
    assert!(e_notation("release 0.2e, stored").is_empty());
    let fits = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fits");
    let found = e_notation_of_commands(&data_dir(), Some(&fits), &["loaded", "unloaded"]);
    assert!(found.is_empty(), "{found:#?}");
}

#[test]
fn the_usual_commands_print_no_e_notation_on_another_car() {
    let data = generated_car("other_car");
    let found = e_notation_of_commands(&data, None, &["solo", "family", "cargo"]);
    assert!(found.is_empty(), "{found:#?}");
}

#[test]
fn an_estimate_and_its_interval_bounds_have_the_same_decimals() {
    use vdyn::study::derived::with_interval;
    let decimals = |s: &str| -> Vec<usize> {
        s.split([' ', '[', ']', ','])
            .filter(|w| !w.is_empty())
            .map(|w| w.split_once('.').map_or(0, |(_, d)| d.len()))
            .collect()
    };
    for (v, ci, want) in [
        // Asymmetric: the finer end (0.07 from the value: three decimals) sets all three.
        (0.680, [0.610, 0.79], "0.680 [0.610, 0.790]"),
        (54.0, [41.0, 64.0], "54 [41, 64]"),
        (3.251, [2.593, 3.327], "3.251 [2.593, 3.327]"),
        (4.22, [4.08, 4.36], "4.22 [4.08, 4.36]"),
        (7.1, [4.3, 9.9], "7.1 [4.3, 9.9]"),
    ] {
        let s = with_interval(v, ci, 3);
        assert_eq!(s, want);
        let d = decimals(&s);
        assert!(d.iter().all(|x| *x == d[0]), "{s}");
    }
    // An interval spanning decades (the lower end needs more decimals than the distances)
    // keeps each end at its own precision rather than seven decimals on 31000.
    assert_eq!(
        with_interval(0.37, [5.2e-6, 31000.0], 9),
        "0.37 [0.0000052, 31000]"
    );
    // The report's formatter is the same rule.
    let iv = vdyn::stats::Interval {
        value: 0.680,
        ci95: [0.610, 0.79],
    };
    assert_eq!(vdyn::report::text::ivr(&iv, 1.0), "0.680 [0.610, 0.790]");
}

#[test]
fn eigen_takes_speeds_by_commas_spaces_or_several_values_and_gives_real_roots_a_time_constant() {
    let w = crate::common::tempdir().unwrap();
    let fits = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fits");
    let (d, f) = (
        data_dir().to_str().unwrap().to_string(),
        fits.to_str().unwrap().to_string(),
    );
    let run = |speeds: &[&str]| {
        let mut a = vec![
            "--data-dir",
            &d,
            "--fits-dir",
            &f,
            "eigen",
            "--no-figures",
            "--speeds",
        ];
        a.extend(speeds);
        let r = vdyn(w.path(), &a);
        assert_eq!(r.code, 0, "{speeds:?}: {}", r.stderr);
        r.stdout
    };
    let commas = run(&["50,100"]);
    assert_eq!(run(&["50 100"]), commas);
    assert_eq!(run(&["50", "100"]), commas);
    // Two cases at two speeds.
    assert_eq!(commas.matches(" no relaxation ").count(), 4, "{commas}");
    assert_input_error(
        &vdyn(w.path(), &["eigen", "--speeds", "50 fast"]),
        "'fast' is not a speed in km/h",
    );
    let help = vdyn(w.path(), &["eigen", "--help"]).stdout;
    assert!(help.contains("[default: 50,100,150]"), "{help}");
    // Every real root: τ = −1/λ of its eigenvalue, a dash for ζ, no natural frequency.
    let mut real = 0;
    for l in commas
        .lines()
        .filter(|l| l.contains(" τ ") && l.trim_end().ends_with('-'))
    {
        let cells: Vec<&str> = l.split_whitespace().collect();
        let i = cells.iter().position(|c| *c == "τ").unwrap();
        let lambda: f64 = cells[i - 1].parse().unwrap();
        let tau: f64 = cells[i + 1].parse().unwrap();
        let printed = cells[i + 1].split_once('.').map_or(0, |(_, d)| d.len());
        assert!(
            (tau + 1.0 / lambda).abs() <= 0.5 * 10f64.powi(-(printed as i32)) + 1e-12,
            "{l}"
        );
        assert_eq!(cells.last(), Some(&"-"), "{l}");
        real += 1;
    }
    assert!(
        real > 0,
        "the relaxation model at 100 km/h has real roots: {commas}"
    );
}

/// A temporary folder with fits/ a copy of the repository's.
fn with_fits() -> crate::common::TempDir {
    let w = crate::common::tempdir().unwrap();
    let to = w.path().join("fits");
    std::fs::create_dir_all(&to).unwrap();
    let from = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fits");
    for e in std::fs::read_dir(from).unwrap() {
        let e = e.unwrap().path();
        std::fs::copy(&e, to.join(e.file_name().unwrap())).unwrap();
    }
    w
}

/// Runs vdyn in `w` on the bundled data with `w`'s fits and results folders.
fn bundled(w: &std::path::Path, args: &[&str]) -> Run {
    let d = data_dir().to_str().unwrap().to_string();
    let mut a = vec![
        "--data-dir",
        d.as_str(),
        "--fits-dir",
        "fits",
        "--results-dir",
        "results",
    ];
    a.extend(args);
    let r = vdyn(w, &a);
    assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    r
}

#[test]
fn fit_frf_names_the_model_without_relaxation_once_and_explains_its_terms_once() {
    let w = with_fits();
    let help = bundled(w.path(), &["fit", "frf", "--help"]).stdout;
    assert!(!help.contains("2-state"), "{help}");
    assert!(
        help.contains("rigid:") && help.contains("No relaxation"),
        "{help}"
    );
    let t = bundled(
        w.path(),
        &[
            "fit",
            "frf",
            "--case",
            "loaded",
            "--relaxation",
            "--no-figures",
        ],
    )
    .stdout;
    for old in ["2-state", "rigid"] {
        assert!(!t.contains(old), "{old}: {t}");
    }
    // S is explained once and used on every fit's line; each F-test is printed once.
    assert_eq!(t.matches("Σ|H − Ĥ|²/σ_H²").count(), 1, "{t}");
    assert!(t.matches(": S ").count() >= 3, "{t}");
    assert_eq!(
        t.matches("F-test no relaxation → relaxation").count(),
        1,
        "{t}"
    );
    assert!(!t.contains("F-test relaxation vs none"), "{t}");
    // e1, e2 are explained where the roll parameters are printed.
    assert_eq!(
        t.matches("e1, e2: the front and rear axle side force per radian of roll angle")
            .count(),
        1
    );
    let c = bundled(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--no-figures"],
    )
    .stdout;
    assert!(!c.contains("Solver converged"), "{c}");
    assert!(
        c.contains("iterations (converged: ‖r‖ changed by less than 10⁻¹²"),
        "{c}"
    );
}

#[test]
fn sim_says_what_the_nonlinear_model_holds_and_what_the_overshooting_draws_are() {
    let w = with_fits();
    let help = bundled(w.path(), &["sim", "lane-change", "--help"]).stdout;
    assert!(!help.contains("all:       Both"), "{help}");
    assert!(
        help.contains("the roll model when the fit file has [roll]"),
        "{help}"
    );
    let t = bundled(
        w.path(),
        &[
            "sim",
            "jturn",
            "--case",
            "loaded",
            "--model",
            "nonlinear",
            "--no-figures",
        ],
    )
    .stdout;
    let fit: toml::Table =
        toml::from_str(&std::fs::read_to_string(w.path().join("fits/loaded.toml")).unwrap())
            .unwrap();
    let v = |s: &str, k: &str| fit[s][k]["value"].as_float().unwrap();
    let line = t
        .lines()
        .find(|l| l.contains("nonlinear model: axle characteristics of [axle]"))
        .expect(&t);
    let izz = format!("Izz {:.0} kg m²", v("relaxation", "izz_kgm2"));
    let k = format!("k {:.0} N/m ([relaxation])", v("relaxation", "k_n_per_m"));
    assert!(
        line.contains(&izz) && line.contains(&k),
        "{izz}, {k}: {line}"
    );
    // A peak without an interval says of what the draws are and why.
    let s = vdyn::study::wording::peak(
        Some(vdyn::signal::iso7401::Peak::At {
            time_s: 0.59,
            overshoot_percent: 1.5,
        }),
        None,
        Some(178),
    );
    assert!(s.contains("in 178 of its 200 draws of C1, C2, Izz, k: no interval, which needs a peak in every draw"), "{s}");
}

#[test]
fn halfcar_prints_forces_with_sensible_digits_and_optimise_names_its_coarser_step() {
    let w = with_fits();
    let road = bundled(w.path(), &["halfcar", "road"]).stdout;
    let force = road
        .lines()
        .find(|l| l.contains("front dynamic tyre force"))
        .unwrap();
    // Four significant digits: no decimals on a force of 1000 N and more.
    let peak = force.split_whitespace().nth(4).unwrap();
    assert!(peak.len() <= 5, "{force}");
    let aw = |t: &str, key: &str| -> String {
        let l = t.lines().find(|l| l.contains(key)).expect(t);
        let i = l.find(key).unwrap() + key.len();
        l[i..].split_whitespace().next().unwrap().to_string()
    };
    let ride_aw = aw(&road, "a_w = ");
    let opt = bundled(w.path(), &["halfcar", "optimise"]).stdout;
    // The note's 1 ms a_w is the one `halfcar road` prints for the same dampers.
    assert!(
        opt.contains("ms steps: at the 1 ms step of `vdyn halfcar road`"),
        "{opt}"
    );
    assert_eq!(
        aw(&opt, "the dampers of halfcar.toml give a_w "),
        ride_aw,
        "{opt}"
    );
}

#[test]
fn fit_files_spell_units_and_names_for_hand_editing_and_older_files_still_read() {
    let w = with_fits();
    bundled(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--no-figures"],
    );
    bundled(
        w.path(),
        &["fit", "axle", "--case", "loaded", "--no-figures"],
    );
    bundled(
        w.path(),
        &[
            "fit",
            "frf",
            "--case",
            "loaded",
            "--relaxation",
            "--no-figures",
        ],
    );
    let path = w.path().join("fits/loaded.toml");
    let text = std::fs::read_to_string(&path).unwrap();
    let qp = text
        .lines()
        .find(|l| l.starts_with("qp_argmin_difference = "))
        .unwrap();
    let value = qp.trim_start_matches("qp_argmin_difference = ");
    assert!(value.len() <= 9 && value.parse::<f64>().is_ok(), "{qp}");
    assert!(text.contains("qp_argmin_difference is the largest relative difference"));
    assert!(text.contains("F0 [N]") && text.contains("_m_per_s (m/s)"));
    assert!(text.contains("speed_m_per_s = ") && !text.contains("speed_ms"));
    assert!(!text.contains("\"magicformula\""));
    let t: toml::Table = toml::from_str(&text).unwrap();
    for axle in ["front", "rear"] {
        let c = t["axle"][axle]["chosen"].as_str().unwrap();
        assert!(["magic_formula", "brush", "linear"].contains(&c), "{c}");
    }
    // The same file as schema 5 wrote it: read, and migrated when a fit rewrites it.
    let old = text
        .replace("schema_version = 6", "schema_version = 5")
        .replace("speed_m_per_s = ", "speed_ms = ")
        .replace("\"magic_formula\"", "\"magicformula\"");
    let start = old.find("content_sha256 = \"").unwrap() + 18;
    let h = vdyn::io::fitfile::content_hash(&old).unwrap();
    std::fs::write(&path, old.replacen(&old[start..start + 64], &h, 1)).unwrap();
    let sim = bundled(
        w.path(),
        &["sim", "jturn", "--case", "loaded", "--no-figures"],
    );
    assert!(sim.stdout.contains("2j  J-turn loaded"), "{}", sim.stdout);
    bundled(
        w.path(),
        &["fit", "cornering", "--case", "loaded", "--no-figures"],
    );
    let new = std::fs::read_to_string(&path).unwrap();
    assert!(
        new.contains("schema_version = 6") && new.contains("speed_m_per_s = "),
        "{new}"
    );
}

#[test]
fn log_axis_ticks_are_powers_of_ten_with_superscripts() {
    let w = with_fits();
    bundled(w.path(), &["road", "psd"]);
    bundled(w.path(), &["halfcar", "road"]);
    for f in ["fig_1f_road_psd.svg", "fig_1h_spectra.svg"] {
        let svg = std::fs::read_to_string(w.path().join("results/halfcar").join(f)).unwrap();
        // The text between the tags: tick labels, titles, legends (not attributes).
        let text: Vec<&str> = svg
            .split('<')
            .filter_map(|p| p.split_once('>').map(|x| x.1))
            .collect();
        let ticks: Vec<String> = e_notation(&text.join(" "));
        assert!(ticks.is_empty(), "{f}: {ticks:?}");
        assert!(svg.contains("10⁻"), "{f} has no 10⁻ⁿ tick");
    }
}
