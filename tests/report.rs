//! `vdyn report`: every exercise item present with its figures, the committed report up to
//! date, and the page clean in a headless browser.

mod common;

use common::*;
use serde_json::Value;
use std::path::Path;

fn full_workspace() -> tempfile::TempDir {
    let w = workspace();
    for e in std::fs::read_dir(data_dir()).unwrap() {
        let e = e.unwrap();
        let n = e.file_name();
        if n.to_string_lossy().ends_with(".mat")
            || n == "reference_vehicle.toml"
            || n == "truth.toml"
        {
            std::fs::copy(e.path(), w.path().join("data").join(&n)).unwrap();
        }
    }
    w
}

fn same(a: &Value, b: &Value, path: &str, diffs: &mut Vec<String>) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            if (x - y).abs() > 1e-9 * x.abs().max(y.abs()).max(1.0) {
                diffs.push(format!("{path}: {x} vs {y}"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            for k in x.keys().chain(y.keys()) {
                match (x.get(k), y.get(k)) {
                    (Some(p), Some(q)) => same(p, q, &format!("{path}.{k}"), diffs),
                    _ => diffs.push(format!("{path}.{k}: only in one")),
                }
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            if x.len() != y.len() {
                diffs.push(format!("{path}: length {} vs {}", x.len(), y.len()));
            }
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                same(p, q, &format!("{path}[{i}]"), diffs);
            }
        }
        _ => {
            if a != b {
                diffs.push(format!("{path}: {a} vs {b}"));
            }
        }
    }
}

#[test]
fn report_has_every_item_is_up_to_date_and_passes_the_browser_check() {
    let w = full_workspace();
    let r = vdyn(w.path(), &["report", "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let res = w.path().join("results");
    let html = std::fs::read_to_string(res.join("index.html")).unwrap();
    let items = [
        "1a", "1b", "1c", "1d", "1e", "1f", "1g", "1h", "2a", "2b", "2c", "2d", "2e", "2f", "2g",
        "2h", "2i", "2j", "2k", "3a", "3b", "3c", "3d",
    ];
    let with_figures = [
        "1d", "1e", "1f", "1g", "1h", "2b", "2c", "2e", "2f", "2h", "2i", "2j", "2k", "3a", "3c",
        "3d",
    ];
    for id in items {
        let start = html
            .find(&format!("<section id=\"s{id}\">"))
            .unwrap_or_else(|| panic!("section {id} missing"));
        let end = html[start..].find("</section>").unwrap() + start;
        let body = &html[start..end];
        if with_figures.contains(&id) {
            assert!(body.contains("<img src="), "section {id} has no figure");
            for src in body.split("<img src=\"").skip(1) {
                let p = &src[..src.find('"').unwrap()];
                assert!(res.join(p).exists(), "{id}: figure {p} missing");
            }
        }
    }
    assert!(
        html.contains("pub fn forces("),
        "3b lists the brush function"
    );
    assert!(std::fs::read_to_string(res.join("report.md"))
        .unwrap()
        .contains("## 3d"));
    // Determinism and the committed report: summary.json matches results/summary.json.
    let fresh: Value =
        serde_json::from_str(&std::fs::read_to_string(res.join("summary.json")).unwrap()).unwrap();
    let committed_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("results/summary.json");
    let committed: Value =
        serde_json::from_str(&std::fs::read_to_string(committed_path).unwrap()).unwrap();
    let mut diffs = Vec::new();
    same(&fresh, &committed, "summary", &mut diffs);
    assert!(
        diffs.is_empty(),
        "results/summary.json is stale (run `cargo run --release -- report`): {:?}",
        &diffs[..diffs.len().min(5)]
    );
    // Browser check: required in CI (which installs Chromium), skipped with a note elsewhere.
    let chromium = ["chromium", "chromium-browser"].iter().any(|b| {
        std::process::Command::new("sh")
            .arg("-c")
            .arg(format!("command -v {b}"))
            .output()
            .map(|o| o.status.success())
            .unwrap_or(false)
    });
    if !chromium && std::env::var("CI").is_err() {
        eprintln!("browser check skipped: chromium not installed (CI installs it)");
        return;
    }
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/browser_check.sh");
    let out = std::process::Command::new("bash")
        .arg(script)
        .arg(&res)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "browser check failed: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(res.join("screenshot.png").exists());
}
