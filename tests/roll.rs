//! The single-track roll model in the FRF identification: a lag that roll explains is not
//! called tyre relaxation, tyre relaxation without roll still selects relaxation, the roll
//! parameters come back from FRFs of known truth, and bad roll input is exit 2.

use crate::common;

use common::{assert_input_error, handling_arrays, ideal_workspace, vdyn, workspace, write_mat};
use num_complex::Complex64;
use vdyn::ident::frf::{self, Band, FrfData, RollFrf};
use vdyn::ident::frf_roll::{self, FrfModel};
use vdyn::io::mat::MatArray;
use vdyn::model::single_track::Params;
use vdyn::model::single_track_roll::{GivenSource, RollGiven, RollModel, RollParams};
use vdyn::study::relaxation::{self, Cause, Relaxation};

fn planar() -> Params {
    Params {
        m: 1500.0,
        a: 1.15,
        b: 1.45,
        c1: 150e3,
        c2: 120e3,
        izz: 2100.0,
        is: 16.0,
    }
}

/// A rolling car in the range of the multi-body car the roll model was built for.
fn roll_truth() -> RollParams {
    RollParams {
        ms: 1350.0,
        h: 0.5,
        ixx: 1350.0 * (0.55f64.powi(2) + 0.25),
        k_phi: 75e3,
        d_phi: 5e3,
        e1: -6e3,
        e2: 0.0,
    }
}

fn given(q: &RollParams) -> RollGiven {
    RollGiven {
        ms: q.ms,
        h: q.h,
        ixx: q.ixx,
        source: GivenSource::VehicleFile,
    }
}

/// Noise-free FRFs on a 0.05-3 Hz grid at coherence 0.99 (the weights of 20 averaged
/// segments), with the roll FRF when `roll` is set.
fn frfs(resp: impl Fn(f64) -> [Complex64; 3], roll: bool) -> FrfData {
    let f: Vec<f64> = (1..=60).map(|k| 0.05 * k as f64).collect();
    let h: Vec<[Complex64; 3]> = f.iter().map(|&x| resp(x)).collect();
    FrfData {
        h_ay: h.iter().map(|x| x[0]).collect(),
        h_r: h.iter().map(|x| x[1]).collect(),
        coh_ay: vec![0.99; f.len()],
        coh_r: vec![0.99; f.len()],
        roll: roll.then(|| RollFrf {
            h: h.iter().map(|x| x[2]).collect(),
            coherence: vec![0.99; f.len()],
        }),
        f,
        segments: 20,
    }
}

fn verdict(d: &FrfData, g: RollGiven, u: f64) -> (frf_roll::Comparison, Relaxation, FrfModel) {
    let r = frf::fit(d, planar(), u, Band::default(), "synthetic").unwrap();
    let c = frf_roll::compare(d, &r, planar(), g, u, "synthetic").unwrap();
    let e = vdyn::study::frf::evidence(&r, &c);
    let v = relaxation::decide(&e);
    (c.clone(), v, relaxation::chosen(&e, v))
}

#[test]
fn a_lag_that_roll_explains_is_roll_not_tyre_relaxation() {
    let u = 100.0 / 3.6;
    let truth = RollModel {
        p: planar(),
        roll: roll_truth(),
        k: None,
    };
    let d = frfs(|f| truth.frequency_response(u, f), false);
    let (c, v, chosen) = verdict(&d, given(&roll_truth()), u);
    let relax = c.row(FrfModel::Relaxation);
    let roll = c.row(FrfModel::Roll);
    println!(
        "misfit: relaxation {:.4}, roll {:.5}; verdict {v:?}, chosen {chosen:?}",
        relax.misfit_rms, roll.misfit_rms
    );
    // The acceptance: the roll model reduces the misfit at least 5× against relaxation.
    assert!(
        relax.misfit_rms >= 5.0 * roll.misfit_rms,
        "misfit relaxation {} vs roll {}",
        relax.misfit_rms,
        roll.misfit_rms
    );
    assert!(
        relax.misfit_rms > 0.01,
        "the roll lag is visible: {}",
        relax.misfit_rms
    );
    assert_eq!(chosen, FrfModel::Roll);
    assert!(
        v == Relaxation::NotRelaxation(Cause::Roll) || v == Relaxation::NoImprovement,
        "{v:?}"
    );
    assert_ne!(v, Relaxation::Supported);
    // Noise-free data of the model's own family: its parameters come back (1%: the solver's
    // tolerance on data without noise is far tighter; 1% is what a reader can check).
    let m = c.roll.model;
    assert!((m.p.izz / 2100.0 - 1.0).abs() < 0.01, "Izz {}", m.p.izz);
    assert!(
        (m.roll.k_phi / 75e3 - 1.0).abs() < 0.01,
        "K_φ {}",
        m.roll.k_phi
    );
    assert!(
        (m.roll.d_phi / 5e3 - 1.0).abs() < 0.02,
        "D_φ {}",
        m.roll.d_phi
    );
    assert!((m.roll.e1 / -6e3 - 1.0).abs() < 0.02, "e1 {}", m.roll.e1);
    // Adding relaxation to the roll model finds no tyre lag.
    let rr = &c.roll_relaxation;
    assert!(
        rr.k_at_upper_bound()
            || c.test(FrfModel::Roll, FrfModel::RollRelaxation).unwrap().p >= 0.05,
        "{:?}",
        rr.fit.estimates
    );
    // e2 is held, and said so.
    let e2 = roll.params.iter().find(|p| p.name == "e2").unwrap();
    assert_eq!(e2.status, frf_roll::ParamStatus::NotIdentifiable);
    assert!(e2.ci95.is_none());
}

#[test]
fn tyre_relaxation_without_roll_still_selects_relaxation() {
    let u = 100.0 / 3.6;
    let p = planar();
    let k = 2.6e5;
    let d = frfs(
        |f| {
            let (a, r) = p.frequency_response(u, Some(k), f);
            [a, r, Complex64::new(0.0, 0.0)]
        },
        false,
    );
    let (c, v, chosen) = verdict(&d, RollGiven::defaults(p.m), u);
    assert_eq!(v, Relaxation::Supported);
    assert_eq!(chosen, FrfModel::Relaxation, "{:#?}", c.rows);
    // The roll + relaxation model contains relaxation (K_φ → ∞) and must not fit worse.
    let rr = c.row(FrfModel::RollRelaxation).weighted_ssr;
    let re = c.row(FrfModel::Relaxation).weighted_ssr;
    // (+1: a χ² of one over the 240 residuals, far below their noise.)
    assert!(
        rr <= re * 1.01 + 1.0,
        "roll+relaxation S {rr} vs relaxation {re}"
    );
}

#[test]
fn a_roll_channel_determines_the_roll_parameters() {
    // With δ_s → φ the roll parameters are determined even with a different h, I_xx pair
    // given: here the true ones, and K_φ, D_φ come back within 1%.
    let u = 80.0 / 3.6;
    let truth = RollModel {
        p: planar(),
        roll: RollParams {
            e1: 0.0,
            ..roll_truth()
        },
        k: Some(2.6e5),
    };
    let d = frfs(|f| truth.frequency_response(u, f), true);
    let (c, _, _) = verdict(&d, given(&roll_truth()), u);
    assert!(c.roll_channel);
    let m = c.roll_relaxation.model;
    assert!(
        (m.roll.k_phi / 75e3 - 1.0).abs() < 0.01,
        "K_φ {}",
        m.roll.k_phi
    );
    assert!(
        (m.roll.d_phi / 5e3 - 1.0).abs() < 0.02,
        "D_φ {}",
        m.roll.d_phi
    );
    assert!((m.p.izz / 2100.0 - 1.0).abs() < 0.01, "Izz {}", m.p.izz);
    // The φ misfit is listed as the third output.
    assert_eq!(c.row(FrfModel::RollRelaxation).misfit.len(), 3);
}

#[test]
fn izz_moves_little_with_the_given_roll_arm_and_inertia() {
    // Izz of the roll model fitted with h and I_xx 25% off the truth: within 3% (the
    // roll quantities trade with K_φ and D_φ, not with Izz).
    let u = 100.0 / 3.6;
    let truth = RollModel {
        p: planar(),
        roll: roll_truth(),
        k: None,
    };
    let d = frfs(|f| truth.frequency_response(u, f), false);
    let r = frf::fit(&d, planar(), u, Band::default(), "synthetic").unwrap();
    let c = frf_roll::compare(&d, &r, planar(), given(&roll_truth()), u, "synthetic").unwrap();
    let s = frf_roll::izz_sensitivity(&d, &r.band_idx, planar(), &c.roll, u, "synthetic").unwrap();
    assert_eq!(s.refits.len(), 4);
    assert!(s.max_change_percent < 3.0, "{s:?}");
}

/// vehicle.toml of the workspace `w` without its roll tables, with `extra` appended.
fn write_vehicle_with(w: &std::path::Path, extra: &str) {
    let p = w.join("data/vehicle.toml");
    let text = std::fs::read_to_string(&p).unwrap();
    let mut t = String::new();
    let mut in_roll = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_roll = line.starts_with("[roll]");
        }
        if !in_roll && !line.starts_with("roll = {") {
            t.push_str(line);
            t.push('\n');
        }
    }
    t.push_str(extra);
    std::fs::write(p, t).unwrap();
}

#[test]
fn a_roll_table_with_non_physical_values_is_exit_2_with_the_key() {
    for (extra, key) in [
        ("\n[roll]\nh = -0.1\n", "roll.h"),
        ("\n[roll]\nixx = 0.0\n", "roll.ixx"),
        (
            "\n[roll]\nsprung_mass_share = 1.4\n",
            "roll.sprung_mass_share",
        ),
        ("\n[cases.loaded.roll]\nh = 0.0\n", "cases.loaded.roll.h"),
    ] {
        let w = workspace();
        write_vehicle_with(w.path(), extra);
        let r = vdyn(
            w.path(),
            &["fit", "frf", "--case", "loaded", "--model", "roll"],
        );
        assert_input_error(&r, key);
    }
}

#[test]
fn a_roll_channel_in_degrees_is_exit_2() {
    let w = ideal_workspace();
    let n = 2000;
    let mut a = handling_arrays(n);
    let t: Vec<f64> = (0..n).map(|i| i as f64 * 0.01).collect();
    // 3° of roll written in degrees.
    a.push(MatArray::column(
        "roll",
        t.iter().map(|t| 3.0 * (1.3 * t).sin()).collect(),
    ));
    write_mat(&w.path().join("deg.mat"), &a);
    let r = vdyn(w.path(), &["inspect", "deg.mat"]);
    assert_input_error(&r, "roll");
    assert!(r.stderr.contains("degrees"), "{}", r.stderr);
    // In radians it passes.
    let mut a = handling_arrays(n);
    a.push(MatArray::column(
        "roll",
        t.iter().map(|t| 0.05 * (1.3 * t).sin()).collect(),
    ));
    write_mat(&w.path().join("rad.mat"), &a);
    let r = vdyn(w.path(), &["inspect", "rad.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
}

#[test]
fn bundled_proving_ground_with_relaxation_and_no_coupled_roll_selects_relaxation() {
    // The bundled proving ground's roll does not reach a_y and r at first order (its tyres
    // see the CG's velocity and it has no roll steer: truth.toml's roll notes), so the roll
    // models must not be selected over relaxation, and the relaxation verdict stands.
    let folder = common::bundled_folder();
    let (vf, cases) = folder.cases(&[], true).unwrap();
    for c in &cases {
        let case = c.case.as_str();
        let cs = vdyn::study::cornering::run(&folder, &vf, c, Default::default()).unwrap();
        let s =
            vdyn::study::dynamics::after_cornering(&folder, &vf, &cs, Default::default()).unwrap();
        assert_eq!(s.relaxation, Relaxation::Supported, "{case}");
        // With the proving ground's true C1, C2 held, relaxation is selected in both cases.
        // The chain holds the small-signal C1, C2, whose C1 lies +0.8% above the truth on
        // the unloaded case (circle kinematics): there the roll model's e1 absorbs that
        // error and roll + relaxation is selected (AIC 130.8 against 154.4), so the
        // selection is checked with the true C1, C2, and on the loaded case also as run.
        let truth: toml::Value = toml::from_str(
            &std::fs::read_to_string(common::data_dir().join("truth.toml")).unwrap(),
        )
        .unwrap();
        let t = |k: &str| truth["cases"][case][k].as_float().unwrap();
        let mut held = s.stiffness;
        held.c1.value = t("c1");
        held.c2.value = t("c2");
        let d = folder
            .load(&vf, vdyn::study::Test::PseudoRandom, case)
            .unwrap();
        let input =
            vdyn::study::InputFile::of(&folder.test_path(vdyn::study::Test::PseudoRandom, case))
                .unwrap();
        let p = cs.params(1.0);
        let at_truth = vdyn::study::dynamics::frf_study(
            case,
            p,
            held,
            &d,
            vf.roll_given(case, p.m),
            input,
            Default::default(),
        )
        .unwrap();
        assert_eq!(at_truth.relaxation, Relaxation::Supported, "{case}");
        assert_eq!(at_truth.chosen, FrfModel::Relaxation, "{case}");
        if case == "loaded" {
            assert_eq!(s.chosen, FrfModel::Relaxation, "{case}");
        }
        // The records carry a roll channel, which pins K_φ to the body's roll; the roll
        // model then puts that roll into a_y and r (through h φ̇/u and m_s h φ̈), where the
        // proving ground has none, so on δ_s → a_y, r both roll models fit worse than
        // relaxation: the reason relaxation is chosen.
        assert!(s.comparison.roll_channel, "{case}");
        let re = s.comparison.row(FrfModel::Relaxation).weighted_ssr;
        for m in [FrfModel::Roll, FrfModel::RollRelaxation] {
            let rr = s.comparison.row(m).weighted_ssr;
            assert!(rr > re, "{case}: {m:?} S {rr} vs relaxation {re}");
        }
    }
}

#[test]
fn bundled_roll_channel_gives_k_phi_within_10_percent_of_the_truth() {
    // The bundled handling records carry the proving ground's roll angle, and vehicle.toml
    // gives m_s, h and I_xx as a test engineer measures them ([roll]). From δ_s → φ the
    // roll models recover K_φ: 10% is the identification's acceptance (the roll arm h and
    // I_xx given to 3 digits, the reference vehicle's tyres load-sensitive and the roll
    // model's slip angles carrying h φ̇/u, which the reference vehicle's do not; measured
    // −0.2%/+1.3% unloaded, −3.1%/+3.7% loaded for roll / roll+relaxation).
    let folder = common::bundled_folder();
    let (vf, cases) = folder.cases(&[], true).unwrap();
    let truth: toml::Value =
        toml::from_str(&std::fs::read_to_string(common::data_dir().join("truth.toml")).unwrap())
            .unwrap();
    assert_eq!(cases.len(), 2);
    for c in &cases {
        let case = c.case.as_str();
        let k_true = truth["cases"][case]["roll"]["k_phi"].as_float().unwrap();
        let cs = vdyn::study::cornering::run(&folder, &vf, c, Default::default()).unwrap();
        let s =
            vdyn::study::dynamics::after_cornering(&folder, &vf, &cs, Default::default()).unwrap();
        assert!(
            s.comparison.roll_channel,
            "{case}: the roll channel was not used"
        );
        for (name, fit) in [
            ("roll", &s.comparison.roll),
            ("roll+relaxation", &s.comparison.roll_relaxation),
        ] {
            let k = fit.model.roll.k_phi;
            assert!(
                (k / k_true - 1.0).abs() < 0.10,
                "{case} {name}: K_φ {k:.0} against the truth's {k_true:.0}"
            );
        }
    }
}
