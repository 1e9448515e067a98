//! The unit tests of `vdyn::report::part2::cases` (src/report/part2/cases.rs).

use vdyn::ident::Interval;
use vdyn::report::part2::cases::*;
use vdyn::report::Block;
use vdyn::study::summary::CaseRow;
use vdyn::study::verdict::Steer;

fn row(case: &str, verdict: Steer) -> CaseRow {
    let i = |v: f64| Interval {
        value: v,
        ci95: [0.9 * v, 1.1 * v],
    };
    CaseRow {
        case: case.into(),
        axle_masses: [800.0, 700.0],
        a: 1.25,
        c1: i(1e5),
        c2: i(1.2e5),
        understeer_gradient_deg_per_g: i(1.5),
        verdict,
        special_speed: vdyn::study::verdict::SpecialSpeed::Undetermined {
            characteristic_above_kmh: None,
            critical_above_kmh: None,
        },
        izz: i(2500.0),
        k: i(2e5),
        yaw_mode: None,
        jturn_ay_fit_percent: 90.0,
        lane_ay_fit_percent: [80.0, 85.0],
        lane_peak_ay: 4.0,
    }
}

#[test]
fn counts_the_verdicts_and_links_only_with_case_pages() {
    let rows = vec![
        row("a", Steer::Understeer),
        row("b", Steer::Understeer),
        row("c", Steer::Oversteer),
    ];
    let plain = case_table(&rows, &[None, None, None]);
    let Block::Para(p) = &plain.blocks[0] else {
        unreachable!()
    };
    assert!(
        p.starts_with("3 cases in the order of vehicle.toml: 2 understeer, 0 neutral, 1 oversteer"),
        "{p}"
    );
    assert!(!p.contains("links to the page"), "{p}");
    let links: Vec<Option<String>> = rows
        .iter()
        .map(|r| Some(format!("cases/{}.html", r.case)))
        .collect();
    let linked = case_table(&rows, &links);
    let (Block::Para(p), Block::Sortable(t)) = (&linked.blocks[0], &linked.blocks[1]) else {
        unreachable!()
    };
    assert!(
        p.ends_with("(2a-2k and the items beyond the exercise)."),
        "{p}"
    );
    assert_eq!(t.rows.len(), 3);
    assert_eq!(t.rows[0].len(), t.head.len());
    assert_eq!(t.rows[2][6], "oversteer");
    // C1 = 100 kN/rad ± 10%: plain kN/rad, rounded where two significant digits of the
    // half-width (10 kN/rad) end; k likewise in kN/m.
    assert_eq!(t.rows[0][3], "100 [90, 110]");
    let Block::Sortable(dynamics) = &linked.blocks[2] else {
        unreachable!()
    };
    assert_eq!(dynamics.rows[0][2], "200 [180, 220]");
    let e_notation = |c: &str| {
        c.as_bytes()
            .windows(2)
            .any(|w| w[0].is_ascii_digit() && w[1] == b'e')
    };
    assert!(!t.rows.iter().flatten().any(|c| e_notation(c)));
    assert_eq!(
        t.rows[0][7],
        "not determined: no characteristic or critical speed"
    );
    // Numeric cells sort by their value, not by the text "100 [90, 110]".
    assert_eq!(t.values[0][3], Some(1e5));
    assert_eq!(t.values[0][7], None);
    assert_eq!(t.values[0].len(), t.head.len());
}
