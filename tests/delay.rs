//! A constant delay between δ_s and a_y, r is found from the FRFs and is not read as tyre
//! relaxation; a relaxation fit that did not converge is never a parameter set for `sim`.
//!
//! Records: the bundled proving ground's random-steer records (true relaxation, no delay)
//! and those `vdyn synth` makes of tests/fixtures/other_car, each also with δ_s shifted 30 ms
//! late against a_y, r (the first samples of a_y, r, vx dropped, the last of δ_s: the record
//! is shortened, no sample invented).

use crate::common;

use common::*;
use vdyn::measurement::HandlingData;
use vdyn::study::dynamics::{self, FrfStudy};
use vdyn::study::relaxation::{Cause, Delay, Relaxation};
use vdyn::study::{cornering, Folder, Test};

/// `d` with δ_s recorded `n` samples late against every other channel.
fn delta_late(d: &HandlingData, n: usize) -> HandlingData {
    let len = d.t.len() - n;
    let late = |x: &[f64]| x[n..].to_vec();
    HandlingData {
        path: d.path.clone(),
        t: d.t[..len].to_vec(),
        vx: late(&d.vx),
        ay: late(&d.ay),
        r: late(&d.r),
        delta_s: d.delta_s[..len].to_vec(),
        beta: d.beta.as_deref().map(late),
        run: d.run.as_deref().map(late),
        roll: d.roll.as_deref().map(late),
        fs: d.fs,
    }
}

/// The records of fixture `car`'s proving ground, its reference vehicle edited by `edit`,
/// in `w/name`.
fn generated_with(
    w: &std::path::Path,
    car: &str,
    name: &str,
    edit: impl Fn(String) -> String,
) -> Folder {
    let data = w.join(name);
    copy_fixture(car, &data);
    let rv = data.join("reference_vehicle.toml");
    std::fs::write(&rv, edit(std::fs::read_to_string(&rv).unwrap())).unwrap();
    vdyn::synth::generate(&data, &data, vdyn::synth::DEFAULT_SEED).unwrap();
    Folder {
        fits_dir: data.join("fits"),
        data_dir: data,
    }
}

/// The FRF study of every case of `folder`, its random-steer record with δ_s `late_s` late.
fn studies(folder: &Folder, late_s: f64) -> Vec<(FrfStudy, f64)> {
    let (vf, cases) = folder.cases(&[], true).unwrap();
    cases
        .iter()
        .map(|c| {
            let cs = cornering::run(folder, &vf, c, Default::default()).unwrap();
            let d = folder.load(&vf, Test::PseudoRandom, &c.case).unwrap();
            let n = (late_s * d.fs).round() as usize;
            let d = delta_late(&d, n);
            let p = cs.params(1.0);
            let (held, _) = dynamics::chain_stiffness(&cs);
            let input =
                vdyn::study::InputFile::of(&folder.test_path(Test::PseudoRandom, &c.case)).unwrap();
            let s = dynamics::frf_study(
                &c.case,
                p,
                held,
                &d,
                vf.roll_given(&c.case, p.m),
                input,
                Default::default(),
            )
            .unwrap();
            (s, n as f64 / d.fs)
        })
        .collect()
}

fn show(s: &FrfStudy) -> String {
    let dc = &s.result.delay;
    format!(
        "{}: delay {:?} relaxation {:?} chosen {:?}; rigid+d {:.4} [{:.4},{:.4}] AIC {:.1} p {:.2e}; relax+d {:.4} [{:.4},{:.4}] AIC {:.1} p {:.2e}; AIC rigid {:.1} relax {:.1} roll {:.1} rr {:.1}; relax conv {} k {:.3e} chi2 {:?}",
        s.case,
        s.delay,
        s.relaxation,
        s.chosen,
        dc.rigid.delay_s.value,
        dc.rigid.delay_s.ci95[0],
        dc.rigid.delay_s.ci95[1],
        dc.rigid.row.aic,
        dc.p_rigid_to_delay,
        dc.relaxation.delay_s.value,
        dc.relaxation.delay_s.ci95[0],
        dc.relaxation.delay_s.ci95[1],
        dc.relaxation.row.aic,
        dc.p_relaxation_to_delay,
        s.comparison.rows[0].aic,
        s.comparison.rows[1].aic,
        s.comparison.rows[2].aic,
        s.comparison.rows[3].aic,
        s.result.relax.converged,
        s.result.relax.values()[1],
        s.result.reduced_chi2,
    )
}

/// δ_s 30 ms late (an integer number of samples, so the truth is exact).
const LATE_S: f64 = 0.03;

/// The delay verdict, the relaxation verdict and the fit file's `[relaxation]` of a delayed
/// record: d within ±3 ms of the shift, "delay" not relaxation, k not the tyres'.
fn assert_delay_found(name: &str, s: &FrfStudy, late: f64) {
    let Delay::Found {
        delay_s, ci95_s, ..
    } = s.delay
    else {
        panic!("{name} {}: no delay found: {}", s.case, show(s));
    };
    assert!(
        (delay_s - late).abs() <= 0.003,
        "{name} {}: {}",
        s.case,
        show(s)
    );
    assert!(ci95_s[0] < delay_s && delay_s < ci95_s[1]);
    // The interval holds the shift and is at most ±3 ms (the tolerance) about d.
    assert_interval_holds(name, s, ci95_s, late);
    assert_eq!(
        s.relaxation,
        Relaxation::NotRelaxation(Cause::Delay),
        "{name}"
    );
    // The verdict is worded once, with the delay and the key of vehicle.toml.
    let w: Vec<String> = s.warnings.iter().map(ToString::to_string).collect();
    let line = w
        .iter()
        .find(|l| l.starts_with("a constant delay of "))
        .unwrap_or_else(|| panic!("{name}: {w:?}"));
    assert!(line.contains("not tyre relaxation"), "{line}");
    let key = format!("`[sensors.delay_s] delta_s = {delay_s:.3}` of vehicle.toml");
    assert!(line.ends_with(&key), "{line}");
    assert!(line.contains(&format!("{:.1} ± ", 1e3 * delay_s)), "{line}");
    // The fit file's [relaxation] says so: not supported, the delay recorded, the sentence
    // among its warnings.
    let sec = s.sections(true);
    let r = sec
        .iter()
        .find_map(|x| match x {
            vdyn::io::fitfile::Section::Relaxation(r) => Some(r),
            _ => None,
        })
        .unwrap();
    assert!(!r.supported);
    assert_eq!(r.delay_s.map(|d| d.value), Some(delay_s));
    assert!(r.warnings.iter().any(|l| l == line));
    // No other warning calls the lag tyre relaxation.
    assert!(
        !w.iter().any(|l| l.contains("structured remainder")),
        "{w:?}"
    );
}

/// The 95% interval `ci` of d holds the true delay `truth` [s], is not narrower than the
/// noise-only one, and reaches at most 3 ms either side of d (module docs of
/// `ident::frf_delay`: noise, frequency band, rigid against relaxation, model form). Measured
/// with δ_s 30 ms late, d − 30 ms and the half-widths: bundled +0.14 / +0.31 ms, 1.6 / 1.4
/// ms; other_car +0.07 / −0.05 / +0.52 ms, 1.4 / 1.5 / 1.7 ms; without relaxation −0.78 /
/// −0.95 / +0.13 ms, 1.1-1.6 ms (the noise-only intervals miss three of these eight).
fn assert_interval_holds(name: &str, s: &FrfStudy, ci: [f64; 2], truth: f64) {
    let b = s.result.delay.best();
    let d = b.delay_s.value;
    assert!(
        ci[0] <= truth && truth <= ci[1],
        "{name} {}: truth {truth} outside {ci:?}: {}",
        s.case,
        show(s)
    );
    assert!(ci[0] <= b.noise_s.ci95[0] && b.noise_s.ci95[1] <= ci[1]);
    assert!(
        d - ci[0] <= 0.003 && ci[1] - d <= 0.003,
        "{name} {}: {ci:?} about {d}",
        s.case
    );
}

fn assert_relaxation_selected(name: &str, s: &FrfStudy) {
    assert_eq!(s.delay, Delay::NotFound, "{name}: {}", show(s));
    assert_eq!(s.relaxation, Relaxation::Supported, "{name}: {}", show(s));
    assert_interval_holds(name, s, s.result.delay.best().delay_s.ci95, 0.0);
}

#[test]
fn on_the_bundled_proving_ground_a_30_ms_late_steering_angle_is_a_delay_not_relaxation() {
    let folder = bundled_folder();
    for (s, _) in studies(&folder, 0.0) {
        assert_relaxation_selected("bundled", &s);
    }
    for (s, late) in studies(&folder, LATE_S) {
        assert_delay_found("bundled", &s, late);
    }
}

#[test]
fn on_the_other_car_a_30_ms_late_steering_angle_is_a_delay_not_relaxation() {
    let folder = generated_folder("other_car");
    for (s, _) in studies(&folder, 0.0) {
        // The cargo case's relaxation leaves a significant d of 0.5 ms (model form), below
        // the smallest delay reported: still relaxation.
        assert_relaxation_selected("other_car", &s);
    }
    for (s, late) in studies(&folder, LATE_S) {
        assert_delay_found("other_car", &s, late);
    }
}

#[test]
fn on_a_car_without_tyre_relaxation_a_30_ms_late_steering_angle_is_a_delay() {
    // other_car with a carcass 8.3 times stiffer: σ about 0.025 m at fz0, near the
    // shortest the proving ground integrates (0.02 m): a tyre lag of σ/u ≈ 1 ms at 100 km/h.
    let w = crate::common::tempdir().unwrap();
    let folder = generated_with(w.path(), "other_car", "no_relaxation", |t| {
        let old = "lateral_stiffness = 300000.0";
        assert!(t.contains(old));
        t.replace(old, "lateral_stiffness = 2500000.0")
    });
    for (s, _) in studies(&folder, 0.0) {
        assert_eq!(s.delay, Delay::NotFound, "{}", show(&s));
        assert_ne!(s.relaxation, Relaxation::Supported, "{}", show(&s));
        // The tyres' short relaxation, read as d = −0.8 to −0.95 ms, lies inside the
        // interval's model-form term.
        let ci = s.result.delay.best().delay_s.ci95;
        assert_interval_holds("no relaxation", &s, ci, 0.0);
    }
    for (s, late) in studies(&folder, LATE_S) {
        assert_delay_found("no relaxation", &s, late);
    }
}

#[test]
fn a_relaxation_fit_that_did_not_converge_is_marked_and_sim_and_eigen_refuse_it() {
    // A forced non-convergence: the study's relaxation fit marked as not converged writes
    // `converged = false` into [relaxation].
    let (mut s, _) = studies(&bundled_folder(), 0.0).remove(0);
    s.result.relax.converged = false;
    let marked = s
        .sections(true)
        .into_iter()
        .any(|x| matches!(x, vdyn::io::fitfile::Section::Relaxation(r) if !r.converged));
    assert!(marked);
    // A fit file so marked is refused by sim and eigen: exit 2, one line naming the file,
    // the table and the fix; with --unconverged they run.
    let w = workspace();
    std::fs::copy(
        data_dir().join("Jturn_loaded.mat"),
        w.path().join("data/Jturn_loaded.mat"),
    )
    .unwrap();
    truth_fit_file(w.path(), "loaded");
    let f = w.path().join("fits/loaded.toml");
    let full = std::fs::read_to_string(&f).unwrap();
    assert!(full.contains("converged = true"), "{full}");
    std::fs::write(&f, full.replace("converged = true", "converged = false")).unwrap();
    for args in [
        &["sim", "jturn", "--case", "loaded", "--no-figures"][..],
        &["eigen", "--case", "loaded", "--no-figures"][..],
    ] {
        let r = vdyn(w.path(), args);
        assert_input_error(&r, "[relaxation] has converged = false");
        assert!(r.stderr.contains("loaded.toml"), "{}", r.stderr);
        assert!(r.stderr.contains("--unconverged"), "{}", r.stderr);
        let mut ok = args.to_vec();
        ok.push("--unconverged");
        let r = vdyn(w.path(), &ok);
        assert_eq!(r.code, 0, "{args:?}: {}", r.stderr);
    }
}
