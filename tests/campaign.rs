//! Test campaigns: `vdyn synth --campaign N` from another car's data folder, and the report
//! on it, which writes a page per case and keeps one sortable row per case in index.html.
//! The identified stiffnesses are checked against the campaign's own truth; the variants
//! the campaign declares (payloads, a softer front tyre set) must show in the numbers; the
//! page's side-by-side tables fit its column in a browser and keep the campaign's order.

use crate::common;

use common::*;

#[test]
fn a_campaign_report_has_a_page_and_a_row_per_case_true_to_its_truth() {
    let w = crate::common::tempdir().unwrap();
    let camp = w.path().join("camp");
    let src = vehicle_fixture("other_car");
    let r = vdyn(
        w.path(),
        &[
            "--data-dir",
            src.to_str().unwrap(),
            "synth",
            "--campaign",
            "6",
            "--out",
            camp.to_str().unwrap(),
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let vt = std::fs::read_to_string(camp.join("vehicle.toml")).unwrap();
    let names: Vec<String> = (1..=6).map(|i| format!("c{i:02}")).collect();
    for n in &names {
        assert!(vt.contains(&format!("[cases.{n}]")), "{n} missing:\n{vt}");
    }
    // The campaign keeps the source car's geometry (other_car: wheelbase 2.9 m, ratio 15).
    assert!(vt.contains("wheelbase = 2.9") && vt.contains("steering_ratio = 15.0"));
    let truth: toml::Table =
        toml::from_str(&std::fs::read_to_string(camp.join("truth.toml")).unwrap()).unwrap();
    let tc = |c: &str, k: &str| truth["cases"][c][k].as_float().unwrap();
    // Case 1 is the source car's first case unchanged: its axle masses.
    let src_vt: toml::Table =
        toml::from_str(&std::fs::read_to_string(src.join("vehicle.toml")).unwrap()).unwrap();
    let (first, axles) = src_vt["cases"].as_table().unwrap().iter().next().unwrap();
    let m_first =
        axles["front_axle_mass"].as_float().unwrap() + axles["rear_axle_mass"].as_float().unwrap();
    assert!(
        (tc("c01", "m") - m_first).abs() < 1e-9,
        "c01 is not {first}"
    );
    // The payload rises with the case number.
    assert!(tc("c06", "m") > tc("c03", "m") && tc("c03", "m") > tc("c01", "m"));
    // The soft-front set (cases 4-6) lowers the front stiffness per unit load by its 0.88.
    let per_load = |c: &str| tc(c, "c1") / (tc(c, "m") * tc(c, "b"));
    assert!(per_load("c04") < 0.92 * per_load("c01"));

    // `vdyn report` on the campaign into <w>/results<tag>, fits into <w>/fits<tag>.
    let report = |tag: &str, extra: &[&str]| {
        let (fits, results) = (
            w.path().join(format!("fits{tag}")),
            w.path().join(format!("results{tag}")),
        );
        let mut args = vec![
            "--data-dir",
            camp.to_str().unwrap(),
            "--fits-dir",
            fits.to_str().unwrap(),
            "--results-dir",
            results.to_str().unwrap(),
            "report",
            "--quiet",
        ];
        args.extend(extra);
        let r = vdyn(w.path(), &args);
        assert_eq!(r.code, 0, "{}", r.stderr);
        r
    };
    let r = report("", &[]);
    assert!(r.stdout.contains("wrote 6 case pages"), "{}", r.stdout);
    let res = w.path().join("results");
    // The page in a browser (checked at the end) while the rest is checked here.
    let browser = browser_check_started(&res);
    let index = std::fs::read_to_string(res.join("index.html")).unwrap();
    assert!(index.contains("Table 2all.1") && index.contains("class=\"sortable\""));
    // Part 2's items live on the case pages, not in the index.
    assert!(!index.contains("id=\"s2c\""), "2c in the campaign index");
    for n in &names {
        assert!(index.contains(&format!("<a href=\"cases/{n}.html\">{n}</a>")));
        let page = std::fs::read_to_string(res.join(format!("cases/{n}.html"))).unwrap();
        assert!(
            page.contains("id=\"s2c\"") && page.contains("id=\"s2k\""),
            "{n}"
        );
        assert!(res.join(format!("cases/{n}.md")).exists());
        assert!(w.path().join(format!("fits/{n}.toml")).exists());
        assert!(
            std::fs::metadata(res.join(format!("cases/{n}.json")))
                .unwrap()
                .len()
                > 0
        );
    }
    // The typed results of the same study, in process with a sink that keeps nothing: one
    // row per case and no full case kept. The linear-range C1, C2 of every row lie within 3%
    // of the truth (the secant of the linear range sits up to 1.7% below the small-signal
    // truth, plus noise), and the page shows each row's numbers.
    let folder = vdyn::study::Folder {
        data_dir: camp.clone(),
        fits_dir: w.path().join("fits2"),
    };
    let keep_nothing = |_: &vdyn::study::all::CaseStudy| Ok(());
    let study = vdyn::study::all::run_streaming(
        &folder,
        &Default::default(),
        &mut |_, _| {},
        Some(&keep_nothing),
    )
    .unwrap();
    let rows = &study.rows;
    assert_eq!(rows.len(), 6);
    assert!(study.cases.is_empty());
    for (row, n) in rows.iter().zip(&names) {
        assert_eq!(&row.case, n);
        for (got, key) in [(&row.c1, "c1"), (&row.c2, "c2")] {
            let want = tc(n, key);
            assert!(
                (got.value / want - 1.0).abs() < 0.03,
                "{n} {key}: {} vs {want}",
                got.value
            );
            // Table 2all.1 prints C1, C2 in kN/rad, rounded at the interval (two
            // significant digits of each side's distance from the value).
            let (x, lo, hi) = (1e-3 * got.value, 1e-3 * got.ci95[0], 1e-3 * got.ci95[1]);
            let [dv, dl, dh] = vdyn::study::derived::interval_places(x, [lo, hi], 3);
            let r = vdyn::study::derived::rounded;
            let cell = format!(">{} [{}, {}]</td>", r(x, dv), r(lo, dl), r(hi, dh));
            assert!(index.contains(&cell), "{n} {key}: {cell} not in the page");
        }
    }
    // Streaming changes nothing with the threads: --jobs 1 writes the same files.
    report("1", &["--jobs", "1"]);
    let mut files = vec![
        "index.html".to_string(),
        "report.md".into(),
        "summary.json".into(),
    ];
    for n in &names {
        for ext in ["html", "md", "json"] {
            files.push(format!("cases/{n}.{ext}"));
        }
    }
    for f in &files {
        let a = std::fs::read(res.join(f)).unwrap();
        let b = std::fs::read(w.path().join("results1").join(f)).unwrap();
        assert!(a == b, "{f} differs between --jobs 1 and the default");
    }
    // Every row is counted by its verdict in the section's sentence.
    let n_under = rows
        .iter()
        .filter(|r| r.verdict == vdyn::study::verdict::Steer::Understeer)
        .count();
    assert!(index.contains(&format!(
        "6 cases in the order of vehicle.toml: {n_under} understeer"
    )));

    // The side-by-side tables grow in rows, not in width: two sortable tables of six rows,
    // each unit under its name; in a browser they fit the page's column and keep the
    // campaign's order c01 … c06 after a plain load and after the page's sort check.
    let tables: Vec<&str> = index.split("<table class=\"sortable\">").skip(1).collect();
    assert_eq!(tables.len(), 2);
    for t in &tables {
        let t = &t[..t.find("</table>").unwrap()];
        assert_eq!(t.matches("<tr><td").count(), 6);
        assert!(t.contains("<br><span class=\"unit\">[kN/"), "{t}");
    }
    let Some(text) = browser.join().unwrap() else {
        return;
    };
    assert!(
        text.contains(" wide= ") && text.contains(" sorted=ok "),
        "{text}"
    );
    let order = format!("{} |", names.join(" "));
    assert!(
        text.contains(&format!("as written after load: {order} {order}\n")),
        "{text}"
    );
}

#[test]
fn a_single_page_report_has_the_side_by_side_table_too() {
    // The bundled two cases stay on one page, with the sortable table after part 2.
    let md = std::fs::read_to_string(data_dir().join("../results/report.md")).unwrap();
    let t = md.find("## 2all").expect("2all section");
    assert!(md[..t].contains("## 2k") && md[t..].contains("## 3a"));
    assert!(md[t..].contains("| unloaded |") && md[t..].contains("| loaded |"));
}

#[test]
fn campaign_arguments_are_checked() {
    let w = workspace();
    let d = w.path().join("data");
    let dd = d.to_str().unwrap();
    assert_input_error(
        &vdyn(
            w.path(),
            &["--data-dir", dd, "synth", "--campaign", "0", "--out", "x"],
        ),
        "--campaign",
    );
    let r = vdyn(w.path(), &["--data-dir", dd, "synth", "--campaign", "3"]);
    assert!(
        r.code == 2 && r.stderr.contains("--out <OUT>"),
        "{}",
        r.stderr
    );
    assert_input_error(
        &vdyn(
            w.path(),
            &["--data-dir", dd, "synth", "--campaign", "3", "--out", dd],
        ),
        "overwrite",
    );
    assert!(!w.path().join("x").exists());
}

#[test]
fn a_campaign_of_the_bundled_car_carries_its_instruments_and_is_identified() {
    // The bundled proving ground records through mounted sensors; the campaign's
    // vehicle.toml must carry the data folder's [sensors] (and [geometry], [roll]) so that
    // the report corrects the records, and each case's CG height (the lever arms follow
    // from it). Without them every case's cornering fit was undetermined and the
    // small-signal fit refused c01. C1, C2 of each row within 3% of the truth (as above).
    let w = crate::common::tempdir().unwrap();
    let camp = w.path().join("camp");
    let r = vdyn(
        w.path(),
        &[
            "--data-dir",
            data_dir().to_str().unwrap(),
            "synth",
            "--campaign",
            "2",
            "--out",
            camp.to_str().unwrap(),
        ],
    );
    assert_eq!(r.code, 0, "{}", r.stderr);
    let load = |p: &std::path::Path| vdyn::io::config::VehicleFile::load(p).unwrap();
    let (src, vf) = (
        load(&data_dir().join("vehicle.toml")),
        load(&camp.join("vehicle.toml")),
    );
    assert!(src.sensors.is_some());
    assert_eq!(vf.sensors, src.sensors);
    assert_eq!(vf.geometry, src.geometry);
    assert_eq!(vf.roll, src.roll);
    let truth: toml::Table =
        toml::from_str(&std::fs::read_to_string(camp.join("truth.toml")).unwrap()).unwrap();
    for (name, case) in &vf.cases {
        let h = case.geometry.as_ref().and_then(|g| g.cg_height).unwrap();
        let want = truth["cases"][name]["h_cg"].as_float().unwrap();
        assert!((h - want).abs() <= 5e-4 + 1e-12, "{name}: {h} vs {want}");
    }
    let folder = vdyn::study::Folder {
        data_dir: camp.clone(),
        fits_dir: w.path().join("fits"),
    };
    let study = vdyn::study::all::run_streaming(&folder, &Default::default(), &mut |_, _| {}, None)
        .unwrap();
    assert_eq!(study.rows.len(), 2);
    for row in &study.rows {
        for (got, key) in [(&row.c1, "c1"), (&row.c2, "c2")] {
            let want = truth["cases"][&row.case][key].as_float().unwrap();
            assert!(
                (got.value / want - 1.0).abs() < 0.03,
                "{} {key}: {} vs {want}",
                row.case,
                got.value
            );
        }
    }
}
