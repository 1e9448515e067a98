//! `vdyn report`: every exercise item present with its figures, the committed report up to
//! date, the page self-contained and clean in a headless browser, and, on a second vehicle
//! made by `vdyn synth` (tests/fixtures/other_car), a report whose every statement is true
//! for that vehicle.

use crate::common;

use common::*;
use serde_json::Value;
use std::path::Path;

fn full_workspace() -> crate::common::TempDir {
    let w = workspace();
    // The committed fit files, as a fresh clone has them: `vdyn report` must update them.
    let fits = Path::new(env!("CARGO_MANIFEST_DIR")).join("fits");
    std::fs::create_dir_all(w.path().join("fits")).unwrap();
    for e in std::fs::read_dir(&fits).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), w.path().join("fits").join(e.file_name())).unwrap();
    }
    for e in std::fs::read_dir(data_dir()).unwrap() {
        let e = e.unwrap();
        let n = e.file_name();
        if n.to_string_lossy().ends_with(".mat")
            || n == "reference_vehicle.toml"
            || n == "truth.toml"
            || n == "coverage.toml"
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

const ITEMS: [&str; 24] = [
    "1a", "1b", "1c", "1d", "1e", "1f", "1g", "1h", "2a", "2b", "2c", "2d", "2e", "2f", "2g", "2h",
    "2i", "2j", "2k", "2l", "3a", "3b", "3c", "3d",
];
const WITH_FIGURES: [&str; 17] = [
    "1d", "1e", "1f", "1g", "1h", "2b", "2c", "2e", "2f", "2h", "2i", "2j", "2k", "2l", "3a", "3c",
    "3d",
];

/// Every item is present, figures are inline SVG, and the page names no other file.
fn check_page(res: &Path) {
    let html = std::fs::read_to_string(res.join("index.html")).unwrap();
    for id in ITEMS {
        let start = html
            .find(&format!("<section id=\"s{id}\">"))
            .unwrap_or_else(|| panic!("section {id} missing"));
        let end = html[start..].find("</section>").unwrap() + start;
        let body = &html[start..end];
        if WITH_FIGURES.contains(&id) {
            assert!(body.contains("<svg"), "section {id} has no inline figure");
        }
        assert!(
            html.contains(&format!("<a href=\"#s{id}\">{id} ")),
            "navigation names item {id}"
        );
    }
    // Every equation is MathML converted from its LaTeX (none fell back to plain text), and
    // no paragraph shows Markdown backticks.
    let eqs = html.matches("class=\"eq\"").count();
    assert!(eqs >= 18, "{eqs} equations");
    assert_eq!(html.matches("class=\"eq\"><math").count(), eqs);
    assert!(!html.contains("eqtext"));
    for p in html.split("<p>").skip(1) {
        let p = &p[..p.find("</p>").unwrap_or(p.len())];
        assert!(!p.contains('`'), "a backtick in: {p}");
    }
    // Self-contained: no image element, no source or link to another file.
    assert!(!html.contains("<img"), "an <img> element");
    assert!(!html.contains(" src="), "a src attribute");
    for (i, _) in html.match_indices("href=\"") {
        assert!(
            html[i + 6..].starts_with('#'),
            "link to another file: {}",
            &html[i..(i + 60).min(html.len())]
        );
    }
    assert!(!html.contains("url("), "a url() in the page");
    assert!(
        html.contains("pub fn forces("),
        "3b lists the brush function"
    );
    let md = std::fs::read_to_string(res.join("report.md")).unwrap();
    assert!(md.contains("## 3d"));
    for line in md.lines().filter(|l| l.starts_with('|')) {
        // A row's cells are separated by unescaped bars only: every row of a table has as
        // many cells as its header (an `|a_y|` in a cell would add two).
        let cells = line.replace("\\|", "").matches('|').count();
        assert!(cells >= 3, "{line}");
    }
    for l in md.lines().filter(|l| l.starts_with("![")) {
        let p = &l[l.find("](").unwrap() + 2..l.len() - 1];
        assert!(res.join(p).exists(), "report.md figure {p} missing");
    }
}

/// Every figure of the report on the data folder of `w`: its title fits its frame at a
/// readable size, and no title repeats the case name of its number.
fn check_titles(w: &Path) {
    let folder = vdyn::study::Folder {
        data_dir: w.join("data"),
        fits_dir: w.join("fits-titles"),
    };
    let study = vdyn::study::all::run(
        &folder,
        &vdyn::study::all::StudyOptions::default(),
        &mut |_, _| {},
    )
    .unwrap();
    let doc = vdyn::report::document(&study).unwrap();
    let figs = doc.figures();
    assert!(figs.len() > 20);
    for f in figs {
        let fig = &f.figure;
        // The caption under the figure keeps its number and says how to read it; the title
        // is drawn in the figure and not repeated.
        assert!(
            f.caption.starts_with(&format!("{}: ", fig.number)) && !f.caption.contains(&fig.title),
            "{}: the caption repeats the title or lost its number: {}",
            fig.stem,
            f.caption
        );
        assert!(
            fig.title_fits() && fig.title_font_size() >= 14,
            "{}: '{}' is {} px wide at {} px in a {} px frame",
            fig.stem,
            fig.caption(),
            fig.title_width(fig.title_font_size()),
            fig.title_font_size(),
            fig.size.0
        );
        for case in study.case_names() {
            if fig.number.contains(&format!("({case})")) {
                assert!(
                    !fig.title.contains(&case),
                    "{}: the title repeats the case: {}",
                    fig.stem,
                    fig.caption()
                );
            }
        }
    }
}

/// Numbers in e-notation ("2.379e5", "1.0e-3") in a text: a digit, optionally a fraction,
/// then `e`, an optional sign and a digit.
fn e_notation(text: &str) -> Vec<String> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    for i in 0..b.len() {
        if !b[i].is_ascii_digit()
            || (i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'.'))
        {
            continue;
        }
        let mut j = i;
        while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.') {
            j += 1;
        }
        let mut k = j + 1;
        if j < b.len() && b[j] == b'e' {
            if k < b.len() && (b[k] == b'-' || b[k] == b'+') {
                k += 1;
            }
            if k < b.len() && b[k].is_ascii_digit() {
                out.push(text[i..(k + 1).min(b.len())].to_string());
            }
        }
    }
    out
}

/// The page's tables, its matrices (preformatted blocks) and its figure captions print no
/// number in e-notation; the figures' own SVG text (log-axis ticks) is not checked.
fn check_plain_numbers(res: &Path) {
    let html = std::fs::read_to_string(res.join("index.html")).unwrap();
    let mut found = Vec::new();
    for (open, close) in [
        ("<table", "</table>"),
        ("<pre>", "</pre>"),
        ("<figcaption>", "</figcaption>"),
    ] {
        for (i, _) in html.match_indices(open) {
            let end = html[i..].find(close).map_or(html.len(), |e| i + e);
            for n in e_notation(&html[i..end]) {
                let at = &html[i..end];
                let cap = at
                    .find("<caption>")
                    .map_or("", |c| &at[c..(c + 60).min(at.len())]);
                found.push(format!("{n} in {open} {cap}"));
            }
        }
    }
    assert!(found.is_empty(), "e-notation on the page: {found:?}");
    assert_eq!(
        e_notation("k 2.379e5 [2.3e-3, 1e+2] text e1 x2e3 v0.5e"),
        ["2.379e5", "2.3e-3", "1e+2"]
    );
}

/// No sentence of report.md (paragraphs, warnings, answers: [`sentences`]) prints a number
/// in e-notation: p values read "p < 0.001" or with three decimals, round-off "zero to
/// machine precision".
fn check_plain_sentences(res: &Path) {
    let md = std::fs::read_to_string(res.join("report.md")).unwrap();
    let found: Vec<String> = sentences(&md)
        .iter()
        .flat_map(|s| {
            e_notation(s)
                .into_iter()
                .map(move |n| format!("{n} in: {}", s.chars().take(120).collect::<String>()))
        })
        .collect();
    assert!(found.is_empty(), "e-notation in sentences: {found:#?}");
}

#[test]
fn report_has_every_item_is_up_to_date_and_passes_the_browser_check() {
    let w = full_workspace();
    let r = vdyn(w.path(), &["report", "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let res = w.path().join("results");
    // The page in a browser (checked at the end) while the rest is checked here.
    let browser = browser_check_started(&res);
    check_page(&res);
    check_plain_numbers(&res);
    check_plain_sentences(&res);
    check_titles(w.path());
    // No PNG unless asked for.
    assert!(!std::fs::read_dir(res.join("figures")).unwrap().any(|e| e
        .unwrap()
        .path()
        .extension()
        .is_some_and(|x| x == "png")));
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
    let md = std::fs::read_to_string(res.join("report.md")).unwrap();
    assert!(
        md.contains("are synthetic"),
        "bundled data declare themselves synthetic"
    );
    let Some(text) = browser.join().unwrap() else {
        return;
    };
    // The screenshot (with the rendered equations) stays as the test's artefact.
    assert!(res.join("screenshot.png").exists());
    assert!(text.contains("zero-size= "), "{text}");
    // Every table fits the page's column, and both side-by-side tables list the cases in
    // the order of vehicle.toml.
    assert!(text.contains(" wide= "), "{text}");
    let vt: toml::Table =
        toml::from_str(&std::fs::read_to_string(data_dir().join("vehicle.toml")).unwrap()).unwrap();
    let order: Vec<&str> = vt["cases"]
        .as_table()
        .unwrap()
        .keys()
        .map(|k| k.as_str())
        .collect();
    let order = format!("{} |", order.join(" "));
    assert!(
        text.contains(&format!("as written after load: {order} {order}\n")),
        "{text}"
    );
}

fn numbers(v: &Value, out: &mut Vec<f64>) {
    match v {
        Value::Number(n) => out.push(n.as_f64().unwrap()),
        Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
        Value::Object(o) => o.values().for_each(|x| numbers(x, out)),
        _ => {}
    }
}

/// The plain sentences of report.md: paragraphs, not tables, equations, code or captions.
fn sentences(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut code = false;
    for l in md.lines() {
        if l.starts_with("```") {
            code = !code;
            continue;
        }
        if code
            || l.is_empty()
            || l.starts_with('|')
            || l.starts_with("    ")
            || l.starts_with('#')
            || l.starts_with("![")
            || l.starts_with('*')
        {
            continue;
        }
        out.push(l.replace('\\', ""));
    }
    out
}

/// Decimal numbers of a text (tokens with a decimal point, optionally with an exponent),
/// with the half-unit of their last printed digit.
fn decimals(text: &str) -> Vec<(String, f64, f64)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let start = i;
        let neg = b[i] == b'-' && i + 1 < b.len() && b[i + 1].is_ascii_digit();
        if neg || b[i].is_ascii_digit() {
            if i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_') {
                i += 1;
                continue;
            }
            i += usize::from(neg);
            while i < b.len() && b[i].is_ascii_digit() {
                i += 1;
            }
            if i + 1 < b.len() && b[i] == b'.' && b[i + 1].is_ascii_digit() {
                i += 1;
                let d0 = i;
                while i < b.len() && b[i].is_ascii_digit() {
                    i += 1;
                }
                let digits = i - d0;
                let mut exp = 0i32;
                if i + 1 < b.len() && b[i] == b'e' {
                    let e0 = i + 1;
                    let mut j = e0;
                    if j < b.len() && b[j] == b'-' {
                        j += 1;
                    }
                    while j < b.len() && b[j].is_ascii_digit() {
                        j += 1;
                    }
                    if j > e0 {
                        exp = text[e0..j].parse().unwrap_or(0);
                        i = j;
                    }
                }
                let tok = &text[start..i];
                if let Ok(v) = tok.parse::<f64>() {
                    out.push((
                        tok.to_string(),
                        v,
                        0.5 * 10f64.powi(exp - digits as i32) * 1.0001,
                    ));
                }
            }
        } else {
            i += 1;
        }
    }
    out
}

#[test]
fn report_of_another_vehicle_is_true_for_that_vehicle() {
    let w = workspace();
    let fx = vehicle_fixture("other_car");
    for f in [
        "vehicle.toml",
        "reference_vehicle.toml",
        "halfcar.toml",
        "brush.toml",
    ] {
        std::fs::copy(fx.join(f), w.path().join("data").join(f)).unwrap();
    }
    let r = vdyn(w.path(), &["synth", "--seed", "7"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let r = vdyn(w.path(), &["report", "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let res = w.path().join("results");
    check_page(&res);
    check_plain_numbers(&res);
    check_plain_sentences(&res);
    check_titles(w.path());
    let md = std::fs::read_to_string(res.join("report.md")).unwrap();
    let summary: Value =
        serde_json::from_str(&std::fs::read_to_string(res.join("summary.json")).unwrap()).unwrap();

    // Cases appear in the order of vehicle.toml, not alphabetically.
    let names: Vec<&str> = summary["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["cornering"]["case"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["solo", "family", "cargo"]);
    assert!(md.contains("Cases in the order of vehicle.toml: solo, family and cargo."));

    // (a) Every decimal number a sentence quotes is a number of summary.json, in its own unit
    // or a display unit (mm, km/h, %, deg, kN, 1e-6 m³).
    let mut all = Vec::new();
    numbers(&summary, &mut all);
    let scales = [
        1.0,
        1e3,
        1e-3,
        3.6,
        100.0,
        180.0 / std::f64::consts::PI,
        1e6,
    ];
    let mut missing = Vec::new();
    let mut checked = 0;
    for s in sentences(&md) {
        for (tok, v, tol) in decimals(&s) {
            checked += 1;
            let found = all.iter().any(|x| {
                scales
                    .iter()
                    .any(|k| ((x * k) - v).abs() <= tol || ((x * k).abs() - v.abs()).abs() <= tol)
            });
            if !found {
                missing.push(format!("{tok} in: {}", &s[..s.len().min(120)]));
            }
        }
    }
    assert!(
        checked > 150,
        "only {checked} numbers found in the sentences"
    );
    assert!(
        missing.is_empty(),
        "numbers not in summary.json: {missing:#?}"
    );

    // (b) The typed verdicts of summary.json agree with the numbers they are decided from,
    // recomputed here from the same summary: the steer verdict from η (chosen formulation:
    // the free intercepts) and its stated band, the special speed from √(l/|η|) in closed
    // form (to 1e-9 relative: the same arithmetic), the side-by-side row from the case's own
    // verdict, the lane change's count of worse pairs from the four fit pairs. The report
    // then names each case with the word of its typed verdict.
    let mut verdicts = Vec::new();
    for (c, row) in summary["cases"]
        .as_array()
        .unwrap()
        .iter()
        .zip(summary["rows"].as_array().unwrap())
    {
        let cs = &c["cornering"];
        let name = cs["case"].as_str().unwrap();
        let eta = &cs["result"]["free"];
        let eta_deg = eta["understeer_gradient_deg_per_g"]["value"]
            .as_f64()
            .unwrap();
        let eta_si = eta["understeer_gradient"]["value"].as_f64().unwrap();
        let tol = cs["neutral_tolerance_deg_per_g"].as_f64().unwrap();
        let (verdict, adjective) = if eta_deg > tol {
            ("understeer", "understeered")
        } else if eta_deg < -tol {
            ("oversteer", "oversteered")
        } else {
            ("neutral", "neutral")
        };
        assert_eq!(cs["verdict"], verdict, "{name}: η = {eta_deg} deg/g");
        assert_eq!(row["verdict"], verdict, "{name}: the side-by-side row");
        let l = cs["vehicle"]["wheelbase"].as_f64().unwrap();
        let sp = &cs["special_speed"];
        let kind = if eta_si > 0.0 {
            "characteristic"
        } else {
            "critical"
        };
        assert_eq!(sp["kind"], kind, "{name}");
        let kmh = (l / eta_si.abs()).sqrt() * 3.6;
        assert!(
            (sp["kmh"].as_f64().unwrap() / kmh - 1.0).abs() < 1e-9,
            "{name}: {sp} vs {kmh} km/h"
        );
        let k = &c["comparison"];
        let fits = |key: &str| -> Vec<f64> {
            k[key]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        };
        let (jr, jx, lr, lx) = (
            fits("jturn_rigid"),
            fits("jturn_relaxed"),
            fits("lane_rigid"),
            fits("lane_relaxed"),
        );
        let worse =
            (0..2).filter(|&i| lr[i] < jr[i]).count() + (0..2).filter(|&i| lx[i] < jx[i]).count();
        assert_eq!(
            k["verdict"]["worse"], worse,
            "{name}: lane change vs J-turn"
        );
        // The lane change's side of the J-turn fit, from the sign of each gap (0 is lower).
        let side = |v: &Value| {
            if v.as_f64().unwrap() >= 0.0 {
                "lower"
            } else {
                "higher"
            }
        };
        let (gap, sides) = (&c["lane_gap"], &c["lane_gap_sides"]);
        assert_eq!(sides["linear"], side(&gap["linear_gap"]), "{name}");
        assert_eq!(sides["remaining"], side(&gap["remaining_gap"]), "{name}");
        assert!(
            md.contains(&format!("{name} is {adjective} (")),
            "{name}: the report words its verdict {verdict} as '{adjective}'"
        );
        verdicts.push(verdict);
    }
    assert_eq!(
        verdicts,
        ["understeer", "neutral", "oversteer"],
        "the fixture's intent"
    );
    assert!(!md.contains("Every case is understeered"));
    // The CG shift of every case against the first: direction from the sign of Δa (0 is
    // rearwards), distance |Δa| exactly (the same number).
    for ch in summary["case_changes"].as_array().unwrap() {
        let da = ch["cg_shift_rearwards_m"].as_f64().unwrap();
        let dir = if da >= 0.0 { "rearwards" } else { "forwards" };
        assert_eq!(ch["cg_shift"]["direction"], dir, "{ch}");
        assert_eq!(ch["cg_shift"]["m"].as_f64().unwrap(), da.abs(), "{ch}");
    }

    // (c) No parameter value of the bundled vehicle, half car or tyre appears: the vehicle's
    // anywhere, the half car's in part 1 and the tyre's in part 3, where they would mean
    // something (elsewhere a value such as an interval's rounded end may equal one by chance).
    let tokens = |text: &str| -> Vec<String> {
        text.split(|c: char| !(c.is_ascii_digit() || c == '.'))
            .filter(|t| !t.is_empty())
            .map(str::to_string)
            .collect()
    };
    let part = |from: &str, to: Option<&str>| {
        let a = md.find(from).unwrap_or(0);
        let b = to.and_then(|t| md.find(t)).unwrap_or(md.len());
        md[a..b].to_string()
    };
    for (text, bundled) in [
        (
            md.clone(),
            &[
                "2.51", "784.0", "522.5", "809.5", "840.0", "1306.5", "1649.5", "3139.2", "1962.0",
                "520.0", "0.3",
            ][..],
        ),
        (
            part("", Some("## 2a ")),
            &["24000", "21500", "1800", "1500", "200000"][..],
        ),
        (part("## 3a ", None), &["250000"][..]),
    ] {
        let tokens = tokens(&text);
        for b in bundled {
            assert!(
                !tokens.iter().any(|t| t == b),
                "the bundled value {b} appears in the other car's report"
            );
        }
    }
    // The synthetic banner is there because this folder declares itself synthetic.
    assert!(md.contains("are synthetic"));
}

#[test]
fn report_of_undeclared_data_has_no_synthetic_banner() {
    let w = full_workspace();
    std::fs::remove_file(w.path().join("data/truth.toml")).unwrap();
    let r = vdyn(w.path(), &["report", "--quiet"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let md = std::fs::read_to_string(w.path().join("results/report.md")).unwrap();
    assert!(!md.contains("synthetic"), "banner on undeclared data");
    assert!(!md.contains("## 2+"), "truth table on undeclared data");
    assert!(md.contains("from the measurement files of the data folder"));
}

#[test]
fn parallel_and_serial_reports_are_byte_identical() {
    // --jobs 2 shares three tasks (part 1, two cases) and 37 figures over two threads;
    // --jobs 5 gives every task its own thread.
    let serial = full_workspace();
    assert_eq!(
        vdyn(serial.path(), &["report", "--quiet", "--jobs", "1"]).code,
        0
    );
    for jobs in ["2", "5"] {
        let b = full_workspace();
        assert_eq!(
            vdyn(b.path(), &["report", "--quiet", "--jobs", jobs]).code,
            0
        );
        for f in ["index.html", "report.md", "summary.json"] {
            let x = std::fs::read(serial.path().join("results").join(f)).unwrap();
            let y = std::fs::read(b.path().join("results").join(f)).unwrap();
            assert!(x == y, "{f} differs between --jobs 1 and --jobs {jobs}");
        }
        for f in ["unloaded.toml", "loaded.toml"] {
            let x = std::fs::read(serial.path().join("fits").join(f)).unwrap();
            let y = std::fs::read(b.path().join("fits").join(f)).unwrap();
            assert!(x == y, "fits/{f} differs with --jobs {jobs}");
        }
        let figs = |p: &std::path::Path| {
            let mut v: Vec<_> = std::fs::read_dir(p.join("results/figures"))
                .unwrap()
                .map(|e| e.unwrap().path())
                .collect();
            v.sort();
            v.iter()
                .map(|f| std::fs::read(f).unwrap())
                .collect::<Vec<_>>()
        };
        assert!(
            figs(serial.path()) == figs(b.path()),
            "figures differ with --jobs {jobs}"
        );
    }
}
