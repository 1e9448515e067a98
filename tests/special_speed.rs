//! Special speeds carry the uncertainty of the understeer gradient they are made of: a van
//! (tests/fixtures/van, other_car's chassis) whose middle case is near neutral, beside a
//! clearly understeering and a clearly oversteering case, on the proving ground.

use crate::common;

use common::*;
use vdyn::study::cornering::{self, SpecialSpeed};

#[test]
fn a_near_neutral_case_gets_bounds_and_the_others_an_interval_that_holds_the_truth() {
    let folder = generated_folder("van");
    let w = crate::common::tempdir().unwrap();
    let (data, fits) = (folder.data_dir.to_str().unwrap(), w.path().join("fits"));
    let truth: toml::Value =
        toml::from_str(&std::fs::read_to_string(folder.data_dir.join("truth.toml")).unwrap())
            .unwrap();
    let (vf, cases) = folder.cases(&[], true).unwrap();
    let mut kinds = Vec::new();
    for c in &cases {
        let cs = cornering::run(&folder, &vf, c, Default::default()).unwrap();
        let eta = cs.chosen().understeer_gradient;
        let l = c.wheelbase;
        let speed = |e: f64| (l / e.abs()).sqrt() * 3.6;
        let t = &truth["cases"][c.case.as_str()];
        let eta_true = t["understeer_gradient"].as_float().unwrap();
        let json: serde_json::Value = serde_json::to_value(&cs).unwrap();
        let text = vdyn(
            w.path(),
            &[
                "--data-dir",
                data,
                "--fits-dir",
                fits.to_str().unwrap(),
                "fit",
                "cornering",
                "--case",
                &c.case,
            ],
        );
        assert_eq!(text.code, 0, "{}", text.stderr);
        match cs.special_speed {
            SpecialSpeed::Undetermined {
                characteristic_above_kmh: Some(up),
                critical_above_kmh: Some(down),
            } => {
                assert!(eta.ci95[0] < 0.0 && eta.ci95[1] > 0.0, "{eta:?}");
                assert!((up - speed(eta.ci95[1])).abs() < 1e-9);
                assert!((down - speed(eta.ci95[0])).abs() < 1e-9);
                // The truth lies beyond the bound on its own side.
                assert!(speed(eta_true) > if eta_true > 0.0 { up } else { down });
                assert_eq!(json["special_speed"]["kind"], "undetermined");
                assert!(json["special_speed"].get("kmh").is_none(), "{json}");
                // No single number: the CLI names the bounds only.
                assert!(
                    text.stdout.contains("not determined by these data"),
                    "{}",
                    text.stdout
                );
                assert!(!text.stdout.contains(" km/h ["), "{}", text.stdout);
                kinds.push("undetermined");
            }
            SpecialSpeed::Characteristic { kmh, ci95_kmh }
            | SpecialSpeed::Critical { kmh, ci95_kmh } => {
                assert!(ci95_kmh[0] < kmh && kmh < ci95_kmh[1]);
                let v = speed(eta_true);
                assert!(
                    ci95_kmh[0] <= v && v <= ci95_kmh[1],
                    "{}: truth {v} km/h outside {ci95_kmh:?}",
                    c.case
                );
                assert_eq!(eta.value > 0.0, eta_true > 0.0);
                let kind = if eta.value > 0.0 {
                    "characteristic"
                } else {
                    "critical"
                };
                assert_eq!(json["special_speed"]["kind"], kind);
                assert!(
                    text.stdout.contains(&format!("{kind} speed")),
                    "{}",
                    text.stdout
                );
                kinds.push(kind);
            }
            s => panic!("{}: {s:?}", c.case),
        }
    }
    // The fixture's purpose: one case of each kind.
    kinds.sort();
    assert_eq!(kinds, ["characteristic", "critical", "undetermined"]);
}
