//! Untrusted input: names from a data folder that would become paths, decompression bombs,
//! declared dimensions that overflow, oversized configuration files and files with very many
//! variables. Each gets a one-line error (exit 2) or a bounded, correct result, with nothing
//! written outside the output folders.

use crate::common;

use common::*;
use std::io::Write;
use std::path::Path;
use std::time::{Duration, Instant};

/// Every file under `dir`, relative.
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).into_iter().flatten().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push(p.strip_prefix(dir).unwrap().display().to_string());
            }
        }
    }
    out.sort();
    out
}

#[test]
fn case_names_that_would_leave_the_folders_are_refused_and_nothing_is_written() {
    for bad in ["../evil", "sub/evil", "..", "evil\\\\x"] {
        let w = workspace();
        let vt = w.path().join("data/vehicle.toml");
        let text = std::fs::read_to_string(&vt)
            .unwrap()
            .replace("[cases.loaded]", &format!("[cases.\"{bad}\"]"));
        std::fs::write(&vt, text).unwrap();
        let before = files(w.path());
        for args in [
            vec!["fit", "cornering", "--case", bad],
            vec!["fit", "cornering", "--all"],
            vec!["report", "--quiet"],
            vec!["sim", "jturn", "--case", bad],
        ] {
            let r = vdyn(w.path(), &args);
            assert_input_error(&r, "is not a valid name");
            assert!(r.stderr.contains("vehicle.toml"), "{}", r.stderr);
        }
        assert_eq!(files(w.path()), before, "{bad}: something was written");
        assert!(!w.path().parent().unwrap().join("evil.toml").exists());
    }
    // An unknown name given on the command line is checked before anything is looked up.
    let w = workspace();
    assert_input_error(
        &vdyn(w.path(), &["fit", "cornering", "--case", "../x"]),
        "--case: case '../x' is not a valid name",
    );
}

#[test]
fn a_channel_map_entry_and_a_fit_file_case_must_be_valid_names() {
    let w = workspace();
    let vt = w.path().join("data/vehicle.toml");
    let mut text = std::fs::read_to_string(&vt).unwrap();
    text.push_str("\n[channels]\nay = \"../ay\"\n");
    std::fs::write(&vt, text).unwrap();
    assert_input_error(
        &vdyn(w.path(), &["fit", "cornering", "--case", "loaded"]),
        "channels.ay: variable '../ay' is not a valid name",
    );
    let w = workspace();
    copy_data(w.path(), &["Jturn_loaded.mat"]);
    truth_fit_file(w.path(), "loaded");
    let f = w.path().join("fits/loaded.toml");
    let t = std::fs::read_to_string(&f)
        .unwrap()
        .replace("case = \"loaded\"", "case = \"../loaded\"");
    let p = w.path().join("other.toml");
    std::fs::write(&p, t).unwrap();
    assert_input_error(
        &vdyn(
            w.path(),
            &["sim", "jturn", "--case", "loaded", "--params", "other.toml"],
        ),
        "[meta] case '../loaded' is not a valid name",
    );
}

fn copy_data(w: &Path, names: &[&str]) {
    for n in names {
        std::fs::copy(data_dir().join(n), w.join("data").join(n)).unwrap();
    }
}

#[test]
fn a_declared_bomb_is_refused_at_once_with_its_size() {
    let w = workspace();
    // Two 200-million-sample columns, as the scipy bomb of the report holds them.
    let bytes = file(&[
        declared_bomb("t", 200_000_000),
        declared_bomb("ay", 200_000_000),
    ]);
    assert!(bytes.len() < 10_000);
    std::fs::write(w.path().join("data/Jturn_loaded.mat"), &bytes).unwrap();
    let t0 = Instant::now();
    let r = vdyn(w.path(), &["inspect", "data/Jturn_loaded.mat"]);
    assert!(
        t0.elapsed() < Duration::from_secs(1),
        "took {:?}",
        t0.elapsed()
    );
    assert_input_error(
        &r,
        "variable 't' declares 200000000 elements (limit 50000000 elements)",
    );
    assert!(r.stderr.contains("--max-samples"));
    // With the samples limit raised, the byte limit refuses it, still before inflating.
    let t0 = Instant::now();
    let r = vdyn(
        w.path(),
        &[
            "--max-samples",
            "1000000000",
            "--max-input",
            "512MiB",
            "inspect",
            "data/Jturn_loaded.mat",
        ],
    );
    assert!(t0.elapsed() < Duration::from_secs(2));
    assert_input_error(&r, "variable 't' would inflate to 1.6 GB (limit 512 MiB)");
    assert!(r.stderr.contains("--max-input"));
    // The same limit from vehicle.toml.
    let vt = w.path().join("data/vehicle.toml");
    let mut text = std::fs::read_to_string(&vt).unwrap();
    text.push_str("\n[limits]\nmax_samples = 10\n");
    std::fs::write(&vt, text).unwrap();
    std::fs::write(
        w.path().join("small.mat"),
        file(&[double_var("x", &[1.0; 100])]),
    )
    .unwrap();
    assert_input_error(
        &vdyn(w.path(), &["inspect", "small.mat"]),
        "declares 100 elements (limit 10 elements)",
    );
}

#[test]
fn a_real_compressed_stream_never_inflates_past_the_limit() {
    let w = workspace();
    // 4 million zeros compress to a few kilobytes.
    let n = 4_000_000usize;
    let el = double_var("x", &vec![0.0; n]);
    let bytes = file(&[compressed(&el)]);
    assert!(bytes.len() < 100_000, "{}", bytes.len());
    std::fs::write(w.path().join("z.mat"), &bytes).unwrap();
    let r = vdyn(w.path(), &["--json", "inspect", "z.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = vdyn(w.path(), &["--max-input", "8MB", "inspect", "z.mat"]);
    assert_input_error(&r, "would inflate to 32.0 MB (limit 8.0 MB)");
    // A file larger than the limit is refused before it is read.
    let r = vdyn(w.path(), &["--max-input", "1kB", "inspect", "z.mat"]);
    assert_input_error(&r, "the file holds");
}

#[test]
fn dimensions_whose_product_overflows_are_an_error() {
    let w = workspace();
    let mut body = matrix_header(6, false, &[i32::MAX, i32::MAX, i32::MAX], "x");
    body.extend(element(9, &[0u8; 8]));
    let bytes = file(&[element(14, &body)]);
    std::fs::write(w.path().join("o.mat"), &bytes).unwrap();
    assert_input_error(
        &vdyn(w.path(), &["inspect", "o.mat"]),
        "whose product overflows",
    );
    let bytes = file(&[compressed(&element(14, &body))]);
    std::fs::write(w.path().join("o.mat"), &bytes).unwrap();
    assert_input_error(
        &vdyn(w.path(), &["inspect", "--headers-only", "o.mat"]),
        "whose product overflows",
    );
}

#[test]
fn a_huge_configuration_file_is_refused_without_reading_it() {
    let w = workspace();
    let vt = w.path().join("data/vehicle.toml");
    let mut f = std::fs::File::create(&vt).unwrap();
    let line = "# padding padding padding padding padding padding padding padding\n";
    for _ in 0..(100 << 20) / line.len() {
        f.write_all(line.as_bytes()).unwrap();
    }
    drop(f);
    let t0 = Instant::now();
    let r = vdyn(w.path(), &["fit", "cornering", "--all"]);
    assert!(t0.elapsed() < Duration::from_secs(2));
    assert_input_error(&r, "is too large for a configuration file");
}

#[test]
fn ten_thousand_variables_are_listed_and_a_handling_file_among_them_validates() {
    let w = workspace();
    let mut els: Vec<Vec<u8>> = (0..10_000)
        .map(|i| double_var(&format!("v{i}"), &[i as f64]))
        .collect();
    els.extend(handling_elements(500, "", None));
    std::fs::write(w.path().join("many.mat"), file(&els)).unwrap();
    let t0 = Instant::now();
    let r = vdyn(w.path(), &["--json", "inspect", "many.mat"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    assert!(t0.elapsed() < Duration::from_secs(5));
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(j["variables"].as_array().unwrap().len(), 10_005);
    assert_eq!(j["handling"]["samples"], 500);
    let r = vdyn(
        w.path(),
        &["--json", "inspect", "--headers-only", "many.mat"],
    );
    let j: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert!(j["handling"].is_null());
    assert_eq!(j["variables"][9999]["size_text"], "1x1");
}

#[test]
fn the_input_hash_of_a_fit_file_is_read_in_blocks_and_equals_the_hash_of_the_whole_file() {
    use sha2::{Digest, Sha256};
    let d = crate::common::tempdir().unwrap();
    // Not a whole number of the 64 KiB blocks, and more than one of them.
    let bytes: Vec<u8> = (0..200_003u32).map(|i| (i * 7919 % 251) as u8).collect();
    let p = d.path().join("steady_state_circular_x.mat");
    std::fs::write(&p, &bytes).unwrap();
    let whole = format!("{:x}", Sha256::digest(&bytes));
    assert_eq!(vdyn::io::fitfile::sha256(&p).unwrap(), whole);
    for f in [
        "steady_state_circular_unloaded.mat",
        "pseudo_random_loaded.mat",
    ] {
        let q = data_dir().join(f);
        let whole = format!("{:x}", Sha256::digest(std::fs::read(&q).unwrap()));
        assert_eq!(vdyn::io::fitfile::sha256(&q).unwrap(), whole, "{f}");
    }
    let e = vdyn::io::fitfile::sha256(d.path()).unwrap_err().to_string();
    assert!(e.contains("not a regular file"), "{e}");
}
