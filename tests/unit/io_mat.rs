//! The unit tests of `vdyn::io::mat` (src/io/mat.rs).

use std::path::Path;
use vdyn::io::mat::*;
use vdyn_mat::Error as E;
use vdyn_mat::Format;

fn line(e: E) -> String {
    let e = error(Path::new("f.mat"), e);
    assert!(e.is_input());
    e.to_string()
}

#[test]
fn the_readers_errors_become_vdyns_lines_with_the_options_and_tables_that_fix_them() {
    let not_found = std::io::Error::from(std::io::ErrorKind::NotFound).into();
    assert_eq!(line(not_found), "f.mat: file not found — check the path (or --data-dir); `vdyn synth` regenerates the sample data");
    let denied = std::io::Error::other("denied").into();
    assert_eq!(
        line(denied),
        "f.mat: cannot read file (denied) — check its permissions"
    );
    let big = E::FileTooLarge {
        bytes: 2 << 30,
        limit: 1 << 30,
    };
    assert_eq!(line(big), "f.mat: the file holds 2 GiB (limit 1 GiB) — raise it with --max-input or [limits] in vehicle.toml if the file is trusted");
    let t = E::Truncated {
        after: Some("t".into()),
        offset: 256,
    };
    assert_eq!(
        line(t),
        format!("f.mat: truncated or corrupt MAT file after variable 't' — {RESAVE}")
    );
    let h = E::Hdf5 {
        message: "bad".into(),
    };
    assert_eq!(
        line(h),
        format!("f.mat: corrupt or unsupported MATLAB v7.3 (HDF5) file (bad) — {RESAVE_HDF5}")
    );
    let n5 = E::TooManyElements {
        name: "t".into(),
        elements: 9,
        limit: 5,
        format: Format::Level5,
    };
    assert!(line(n5).ends_with(
        "— raise it with --max-samples or [limits] in vehicle.toml if the file is trusted"
    ));
    let n73 = E::TooManyElements {
        name: "t".into(),
        elements: 9,
        limit: 5,
        format: Format::Hdf5,
    };
    assert!(line(n73).ends_with("— raise it with --max-samples N or [limits] max_samples in vehicle.toml if the file is trusted"));
    let b73 = E::VariableTooLarge {
        name: "t".into(),
        bytes: 9,
        limit: 5,
        format: Format::Hdf5,
    };
    assert!(line(b73).ends_with("— raise it with --max-input or [limits] max_input_bytes in vehicle.toml if the file is trusted"));
    let amb = E::Ambiguous {
        name: "t".into(),
        holders: vec!["a.t".into(), "b.t".into()],
    };
    assert_eq!(line(amb), "f.mat: 't' is a field of several structs (a.t, b.t) — choose one in the [channels] table of vehicle.toml, e.g. t = { name = \"a.t\" }");
    let missing = E::Missing {
        name: "r".into(),
        available: Vec::new(),
    };
    assert!(line(missing).ends_with(
        "— add it, or map another variable to it in the [channels] table of vehicle.toml"
    ));
}

#[test]
fn the_header_says_vdyn_wrote_the_file() {
    let b = encode(&[MatArray::column("t", vec![0.0])], "test");
    assert!(b.starts_with(b"MATLAB 5.0 MAT-file, written by vdyn: test"));
}
