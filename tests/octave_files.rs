//! Files written by GNU Octave itself (tests/fixtures/octave, made by make_fixtures.m there):
//! `-hdf5` variables are read by their Octave `type` (plain channels, a struct of channels,
//! a nested struct, a range t, int16/single/logical channels) to the numbers of their `-v7`
//! twins, bit for bit, so that `fit cornering` gives the same C1 (to 1e-9 relative; it is
//! the same arithmetic on the same doubles, so in fact equal); the classes and formats vdyn
//! does not read are refused in one line that names them.

use crate::common;

use common::*;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use vdyn::io::handling::{self, FileKind, HandlingData};
use vdyn::io::mat::MatClass;

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/octave")
        .join(name)
}

fn load(name: &str) -> HandlingData {
    handling::load(&fixture(name), FileKind::SteadyState, &BTreeMap::new())
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// C1 [N/rad] of the steady-state fit of `fit cornering` for the unloaded case.
fn c1(d: &HandlingData) -> f64 {
    let dir = data_dir();
    let vf = vdyn::io::config::VehicleFile::load(&dir.join("vehicle.toml")).unwrap();
    let case = vf.case(&dir.join("vehicle.toml"), "unloaded").unwrap();
    let fit = vdyn::ident::cornering::fit(d, &case, Default::default()).unwrap();
    fit.chosen().c1.value
}

fn same(a: &HandlingData, b: &HandlingData, what: &str) {
    assert_eq!(a.t, b.t, "{what}: t");
    assert_eq!(a.vx, b.vx, "{what}: vx");
    assert_eq!(a.ay, b.ay, "{what}: ay");
    assert_eq!(a.r, b.r, "{what}: r");
    assert_eq!(a.delta_s, b.delta_s, "{what}: delta_s");
    assert_eq!(a.beta, b.beta, "{what}: beta");
    assert_eq!(a.run, b.run, "{what}: run");
}

#[test]
fn octave_hdf5_files_read_to_their_v7_twins_numbers_and_fit_the_same_c1() {
    let twin = load("ss_v7.mat");
    assert_eq!(twin.len(), 300);
    let c1_twin = c1(&twin);
    assert!(c1_twin > 0.0 && c1_twin.is_finite());
    // Plain channels, a struct of channels (found as meas.t), a struct in a struct
    // (data.meas.t), in -hdf5, and the nested struct in -v7.
    for name in [
        "ss_hdf5.h5",
        "ss_struct.h5",
        "ss_nested.h5",
        "ss_nested_v7.mat",
    ] {
        let d = load(name);
        same(&d, &twin, name);
        assert!((c1(&d) / c1_twin - 1.0).abs() <= 1e-9, "{name}");
    }
    // A range t = 0:0.01:T against the same range saved by Octave as -v7 (expanded by
    // Octave): the same doubles; and against the plain t of the twin within rounding.
    let (range, range_twin) = (load("ss_range.h5"), load("ss_range_v7.mat"));
    same(&range, &range_twin, "range");
    for (a, b) in range.t.iter().zip(&twin.t) {
        assert!((a - b).abs() <= 1e-12, "{a} vs {b}");
    }
    assert!((c1(&range) / c1(&range_twin) - 1.0).abs() <= 1e-9);
    // int16 run, single beta (and a logical and a uint32 variable beside them).
    let (types, types_twin) = (load("ss_types.h5"), load("ss_types_v7.mat"));
    same(&types, &types_twin, "types");
    assert_eq!(types.run, twin.run);
    assert!((c1(&types) / c1(&types_twin) - 1.0).abs() <= 1e-9);
    // The single beta is the double one rounded to single precision.
    let beta = types.beta.as_ref().unwrap();
    for (s, d) in beta.iter().zip(twin.beta.as_ref().unwrap()) {
        assert_eq!(*s, *d as f32 as f64);
    }
}

#[test]
fn the_listing_names_each_octave_class() {
    let l = vdyn::io::mat::list(&fixture("ss_types.h5")).unwrap();
    let class = |n: &str| {
        l.iter()
            .find(|v| v.name == n)
            .map(|v| (v.class, v.size_string()))
    };
    assert_eq!(class("beta"), Some((MatClass::Single, "300x1".into())));
    assert_eq!(class("run"), Some((MatClass::Int16, "300x1".into())));
    assert_eq!(class("valid"), Some((MatClass::Logical, "300x1".into())));
    assert_eq!(class("count"), Some((MatClass::UInt32, "1x1".into())));
    // The -v7 twin lists the same classes (Level 5's logical flag).
    let l7 = vdyn::io::mat::list(&fixture("ss_types_v7.mat")).unwrap();
    for v in &l {
        let w = l7.iter().find(|w| w.name == v.name).unwrap();
        assert_eq!((v.class, &v.dims), (w.class, &w.dims), "{}", v.name);
    }
    let one = |f: &str, n: &str| {
        let l = vdyn::io::mat::list(&fixture(f)).unwrap();
        l.into_iter()
            .find(|v| v.name == n)
            .map(|v| (v.class, v.size_string()))
    };
    assert_eq!(
        one("ss_range.h5", "t"),
        Some((MatClass::Double, "1x300".into()))
    );
    assert_eq!(
        one("ss_char.h5", "ay"),
        Some((MatClass::Char, "300x8".into()))
    );
    assert_eq!(
        one("ss_cell.h5", "ay"),
        Some((MatClass::Cell, "1x1".into()))
    );
    assert_eq!(
        one("ss_sparse.h5", "run"),
        Some((MatClass::Sparse, "300x1".into()))
    );
    assert_eq!(
        one("ss_empty.h5", "beta"),
        Some((MatClass::Double, "0x0".into()))
    );
    assert_eq!(
        one("ss_struct_array.h5", "meas"),
        Some((MatClass::Struct, "1x2".into()))
    );
    assert_eq!(
        one("ss_nested.h5", "data.note"),
        Some((MatClass::Char, "1x19".into()))
    );
    assert_eq!(
        one("ss_nested.h5", "data.meas"),
        Some((MatClass::Struct, "1x1".into()))
    );
}

#[test]
fn classes_and_formats_vdyn_does_not_read_are_refused_naming_them() {
    let w = workspace();
    for (name, needle) in [
        (
            "ss_char.h5",
            "variable 'ay' is a 300x8 char — vdyn reads numbers, not text",
        ),
        (
            "ss_cell.h5",
            "variable 'ay' is a 1x1 cell — save the vector itself",
        ),
        (
            "ss_sparse.h5",
            "variable 'run' is a 300x1 sparse — save it as a full matrix",
        ),
        ("ss_empty.h5", "variable 'beta' is empty (0x0)"),
        (
            "ss_struct_array.h5",
            "variable 'meas' is a 1x2 struct array",
        ),
        (
            "ss_struct_array_v7.mat",
            "variable 'meas' is a 1x2 struct array",
        ),
        ("ss.txt", "Octave's text format ('# Created by Octave'"),
        ("ss.bin", "Octave's binary format (save -binary)"),
        ("ss_v4.mat", "a MAT-file Level 4 (save -v4)"),
    ] {
        let p = fixture(name);
        let r = vdyn(w.path(), &["inspect", p.to_str().unwrap()]);
        assert_input_error(&r, needle);
        let e = handling::load(&p, FileKind::SteadyState, &BTreeMap::new()).unwrap_err();
        assert!(
            e.is_input() && e.to_string().contains(needle),
            "{name}: {e}"
        );
    }
}

#[test]
fn the_listing_s_columns_line_up_for_long_dotted_names() {
    let w = workspace();
    let r = vdyn(
        w.path(),
        &["inspect", fixture("ss_nested.h5").to_str().unwrap()],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(
        r.stdout.contains("handling file (steady-state): valid"),
        "{}",
        r.stdout
    );
    let rows: Vec<&str> = r
        .stdout
        .lines()
        .skip(1)
        .take_while(|l| !l.starts_with("handling"))
        .collect();
    assert_eq!(rows.len(), 11, "{}", r.stdout);
    // The class column starts at the same character on every row.
    let at = |l: &str| l.rfind("  ").unwrap();
    assert!(rows.iter().all(|l| at(l) == at(rows[0])), "{}", r.stdout);
    assert!(rows.iter().any(|l| l.contains("data.meas.delta_s")));
}

#[test]
fn listing_from_disk_gives_what_scanning_the_whole_file_gives() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut n = 0;
    for dir in ["data", "tests/fixtures/octave", "tests/fixtures/matlab"] {
        for e in std::fs::read_dir(root.join(dir)).unwrap() {
            let p = e.unwrap().path();
            if p.extension()
                .is_some_and(|x| x == "txt" || x == "md" || x == "toml" || x == "py" || x == "m")
            {
                continue;
            }
            let bytes = vdyn::io::mat::read_bytes(&p).unwrap();
            let whole = vdyn::io::mat::scan(&p, &bytes).map_err(|e| e.to_string());
            let disk = vdyn::io::mat::list(&p).map_err(|e| e.to_string());
            assert_eq!(disk, whole, "{}", p.display());
            n += 1;
        }
    }
    assert!(n >= 30, "{n}");
}
