//! The files MATLAB and Octave really write (fixtures and the script that made them in
//! tests/fixtures/matlab/): v7.3 (HDF5 behind a MAT header), Octave's -hdf5 layout and a
//! struct of channels read to the same numbers as the plain Level 5 `-v7` twin, bit for
//! bit, and a J-turn fits to the same parameters; ambiguous structs and corrupt HDF5 get one-line
//! errors.

use crate::common;

use common::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use vdyn::io::config::ChannelSpec;
use vdyn::io::handling::{self, FileKind, HandlingData};

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/matlab")
        .join(name)
}

fn load(name: &str, map: &BTreeMap<String, ChannelSpec>) -> HandlingData {
    handling::load(&fixture(name), FileKind::Dynamic, map).unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn v7_3_octave_and_struct_files_read_to_the_v7_twin_s_numbers() {
    let none = BTreeMap::new();
    let twin = load("Jturn_v7.mat", &none);
    assert_eq!(twin.len(), 900);
    for name in [
        "Jturn_v73.mat",
        "Jturn_octave.h5",
        "Jturn_struct_v7.mat",
        "Jturn_struct_v73.mat",
    ] {
        let d = load(name, &none);
        // The same doubles, bit for bit: every writer stores IEEE 754 binary64.
        assert_eq!(d.t, twin.t, "{name}");
        assert_eq!(d.vx, twin.vx, "{name}");
        assert_eq!(d.ay, twin.ay, "{name}");
        assert_eq!(d.r, twin.r, "{name}");
        assert_eq!(d.delta_s, twin.delta_s, "{name}");
        assert_eq!(d.beta, twin.beta, "{name}");
    }
    // And the twin is the bundled record it was made from, to the last bits the proving
    // ground's exact rewritings have changed since (1e-14 of the peak; any other record
    // differs by the order of the peak).
    let bundled = handling::load(
        &data_dir().join("Jturn_unloaded.mat"),
        FileKind::Dynamic,
        &none,
    )
    .unwrap();
    let peak = twin.ay.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    assert_eq!(bundled.ay.len(), twin.ay.len());
    for (b, t) in bundled.ay.iter().zip(&twin.ay) {
        assert!((b - t).abs() <= 1e-14 * peak, "{b} vs {t}");
    }
}

#[test]
fn a_j_turn_in_every_layout_fits_to_the_same_numbers() {
    use vdyn::study::dynamics::CaseModels;
    use vdyn::study::timedomain::{self, Record};
    let fits = Path::new(env!("CARGO_MANIFEST_DIR")).join("fits/unloaded.toml");
    let models = CaseModels::from_fit(&fits, "unloaded").unwrap();
    let none = BTreeMap::new();
    let fit = |name: &str| {
        let d = load(name, &none);
        let rec = Record {
            name: "J-turn".into(),
            speed: 100.0 / 3.6,
            data: d,
        };
        timedomain::fit(&models, &rec, false).unwrap()
    };
    let base = fit("Jturn_v7.mat");
    for name in [
        "Jturn_v73.mat",
        "Jturn_octave.h5",
        "Jturn_struct_v7.mat",
        "Jturn_struct_v73.mat",
    ] {
        let f = fit(name);
        for (a, b) in f
            .parameters()
            .into_iter()
            .zip(base.parameters())
            .map(|(a, b)| (&a.uncertain, &b.uncertain))
        {
            for (x, y) in [
                (a.value, b.value),
                (a.default.ci95[0], b.default.ci95[0]),
                (a.default.ci95[1], b.default.ci95[1]),
            ] {
                assert!(
                    (x / y - 1.0).abs() <= 1e-12,
                    "{name} {}: {x} vs {y}",
                    a.name
                );
            }
        }
    }
}

#[test]
fn channels_of_one_of_several_structs_are_chosen_by_a_dotted_name() {
    let none = BTreeMap::new();
    let e = handling::load(&fixture("Jturn_two_structs.mat"), FileKind::Dynamic, &none)
        .unwrap_err()
        .to_string();
    assert!(e.contains("several structs (left.t, right.t)"), "{e}");
    assert!(e.contains("t = { name = \"left.t\" }"), "{e}");
    let map: BTreeMap<String, ChannelSpec> = ["t", "vx", "ay", "r", "delta_s", "beta"]
        .iter()
        .map(|c| (c.to_string(), ChannelSpec::Name(format!("right.{c}"))))
        .collect();
    let d = load("Jturn_two_structs.mat", &map);
    assert_eq!(d.ay, load("Jturn_v7.mat", &none).ay);
}

#[test]
fn inspect_lists_struct_fields_and_refuses_broken_hdf5_in_one_line() {
    let w = workspace();
    let r = vdyn(
        w.path(),
        &["inspect", fixture("Jturn_struct_v73.mat").to_str().unwrap()],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("meas                        1x1  struct"),
        "{}",
        r.stdout
    );
    assert!(
        r.stdout.contains("meas.ay                   900x1  double"),
        "{}",
        r.stdout
    );
    let r = vdyn(
        w.path(),
        &[
            "inspect",
            fixture("Jturn_v73_truncated.mat").to_str().unwrap(),
        ],
    );
    assert_input_error(&r, "corrupt or unsupported MATLAB v7.3 (HDF5) file");
    // Bytes flipped all over a v7.3 file: a clean result or a clean input error, never a
    // panic or an internal error.
    let good = std::fs::read(fixture("Jturn_v73.mat")).unwrap();
    let dir = crate::common::tempdir().unwrap();
    let p = dir.path().join("x.mat");
    let none = BTreeMap::new();
    for k in 0..300usize {
        let mut b = good.clone();
        let at = 512 + (k * 7919) % (b.len() - 512);
        b[at] ^= 0x5a ^ (k as u8);
        std::fs::write(&p, &b).unwrap();
        let r = std::panic::catch_unwind(|| handling::load(&p, FileKind::Dynamic, &none));
        match r {
            Ok(Ok(_)) => {}
            Ok(Err(e)) => assert!(e.is_input(), "byte {at}: {e}"),
            Err(_) => panic!("byte {at}: panic"),
        }
    }
}
