//! A tall, heavy car (tests/fixtures/tall_car) on the proving ground and through the study: the
//! standard programme exceeds its limits, so the proving ground ends the steady-state sessions
//! and lowers the lane-change speed as a test driver would, and writes only controlled,
//! finite records; the identification credits its lag to the tyres (relaxation in the model
//! the data select).

use crate::common;

use common::*;
use vdyn::io::handling::{self, FileKind};
use vdyn::synth::manoeuvres::STEERING_LOCK;

#[test]
fn a_tall_car_is_driven_to_its_limits_and_its_tyre_lag_is_credited_to_relaxation() {
    let w = crate::common::tempdir().unwrap();
    let data = w.path().join("data");
    copy_fixture("tall_car", &data);
    // The CLI prints each departure; the typed result (of the same generation, shared with
    // the other tests of the tall car) says what they are. The CLI wrote the same files.
    let r = vdyn(w.path(), &["synth"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let shared = car("tall_car");
    let made = &shared.made;
    for f in &made.files {
        let name = f.file_name().unwrap();
        let same = std::fs::read(f).unwrap() == std::fs::read(data.join(name)).unwrap();
        assert!(
            same,
            "{name:?}: the CLI and the library wrote different files"
        );
    }
    let truth: toml::Value =
        toml::from_str(&std::fs::read_to_string(data.join("truth.toml")).unwrap()).unwrap();
    assert_eq!(made.programmes.len(), 2);
    for (case, p) in &made.programmes {
        let case = case.as_str();
        // Where the programme departed from the standard one is said, and recorded in the truth.
        assert!(!p.departures.is_empty(), "{case}: {p:?}");
        for d in &p.departures {
            assert!(
                r.stdout.contains(&format!("case {case}: {d}")),
                "{}",
                r.stdout
            );
        }
        assert!(
            p.steady_state_held.iter().any(|h| *h < 7.5),
            "{case}: {p:?}"
        );
        assert!(p.lane_change_entry < 80.0, "{case}: {p:?}");
        let tp = &truth["cases"][case]["programme"];
        assert_eq!(
            tp["lane_change_entry"].as_float(),
            Some(p.lane_change_entry)
        );
        // Every record passes the data contract: finite, within the steering lock.
        for (file, kind) in [
            (
                format!("steady_state_circular_{case}.mat"),
                FileKind::SteadyState,
            ),
            (format!("lane_change_{case}.mat"), FileKind::Dynamic),
            (format!("Jturn_{case}.mat"), FileKind::Dynamic),
            (format!("pseudo_random_{case}.mat"), FileKind::Dynamic),
        ] {
            let d = handling::load(&data.join(&file), kind, &Default::default())
                .unwrap_or_else(|e| panic!("{file}: {e}"));
            // The recorded angle adds the sensor's noise and offset to the wheel's.
            assert!(
                d.delta_s.iter().all(|v| v.abs() <= STEERING_LOCK + 0.05),
                "{file}"
            );
        }
        // The steady-state runs kept are the ones the truth counts.
        let d = handling::load(
            &data.join(format!("steady_state_circular_{case}.mat")),
            FileKind::SteadyState,
            &Default::default(),
        )
        .unwrap();
        let runs = d.run.unwrap().iter().fold(0.0f64, |m, v| m.max(*v)) as i64;
        assert_eq!(Some(runs), tp["steady_state_runs"].as_integer());
    }

    // The study: relaxation supported with a structured remainder, k near the truth.
    let folder = vdyn::study::Folder {
        data_dir: data.clone(),
        fits_dir: w.path().join("fits"),
    };
    let study = vdyn::study::all::run(
        &folder,
        &vdyn::study::all::StudyOptions::default(),
        &mut |_, _| {},
    )
    .unwrap();
    for c in &study.cases {
        let r = &c.frf.result;
        let case = &c.frf.case;
        // The study's verdict: tyre relaxation, in the model the data select. With the
        // small-signal C1, C2 held (C1 +1.4% from the truth here, circle kinematics) the
        // roll model's e1 absorbs part of the C1 error and roll + relaxation is selected;
        // the relaxation fit's own adequacy flag (lag within the noise or a named
        // remainder) no longer holds on these data, which the 2h table shows as plain
        // "tyre relaxation" without a remainder.
        assert_eq!(
            c.frf.relaxation,
            vdyn::study::relaxation::Relaxation::Supported,
            "{case}: {:?}",
            r.warnings
        );
        assert!(c.frf.chosen.relaxation(), "{case}: {:?}", c.frf.chosen);
        if r.relaxation_supported {
            assert!(r.lag_share_left <= vdyn::ident::frf::LAG_SHARE_MAX);
        }
        assert!(!r
            .warnings
            .iter()
            .any(|w| matches!(w, vdyn::ident::warning::FrfWarning::NotRelaxation { .. })));
        // k within 5% of the truth (the remainder and the linear model's C1, C2 bias it by
        // 2-3% here).
        let k_true = truth["cases"][case.as_str()]["k"].as_float().unwrap();
        let k = c.frf.k_u.value;
        assert!((k / k_true - 1.0).abs() < 0.05, "{case}: k {k} vs {k_true}");
    }
    let md = vdyn::report::document(&study).unwrap().to_markdown();
    assert!(md.contains("| adequacy | tyre relaxation | tyre relaxation |"));
    assert!(md.contains("Has the model become more accurate? Yes, for every case."));
}

/// A data folder with the tall car's files, `key = value` of reference_vehicle.toml replaced.
fn tall_car_with(key: &str, value: &str) -> crate::common::TempDir {
    let w = crate::common::tempdir().unwrap();
    let data = w.path().join("data");
    std::fs::create_dir_all(&data).unwrap();
    for f in std::fs::read_dir(vehicle_fixture("tall_car")).unwrap() {
        let f = f.unwrap().path();
        let name = f.file_name().unwrap();
        let mut text = std::fs::read_to_string(&f).unwrap();
        if name == "reference_vehicle.toml" {
            let line = text
                .lines()
                .find(|l| l.starts_with(&format!("{key} ")))
                .unwrap()
                .to_string();
            text = text.replace(&line, &format!("{key} = {value}"));
        }
        std::fs::write(data.join(name), text).unwrap();
    }
    w
}

#[test]
fn a_car_without_the_grip_for_the_programme_or_with_impossible_parameters_is_refused() {
    for (key, value, needle) in [
        // On ice the car holds the circle only at the lowest targets.
        ("mu0", "0.25", "fewer than the 3 runs per direction"),
        ("mu0", "-1.0", "tyre.mu0 = -1 is outside its physical range"),
        (
            "izz_unloaded",
            "nan",
            "body.izz_unloaded = NaN is outside its physical range",
        ),
        (
            "curvature_e",
            "1.5",
            "tyre.curvature_e = 1.5 is outside its physical range",
        ),
        // A relaxation length of 0.05 mm: the lag would be far beyond the integrator's step.
        ("lateral_stiffness", "1.0e9", "relaxation length"),
    ] {
        let w = tall_car_with(key, value);
        let r = vdyn(w.path(), &["synth"]);
        assert_input_error(&r, needle);
        assert!(r.stderr.contains("reference_vehicle.toml"), "{}", r.stderr);
        // Nothing was written.
        let mats = std::fs::read_dir(w.path().join("data"))
            .unwrap()
            .filter(|e| {
                let n = e.as_ref().unwrap().file_name();
                let n = n.to_string_lossy();
                n.ends_with(".mat") || n == "truth.toml"
            })
            .count();
        assert_eq!(mats, 0, "{key} = {value}");
    }
}
