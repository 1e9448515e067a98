//! 2a and 2b: the centre of gravity from the axle loads and the corner radius of the
//! steady-state test.

use super::{row, Part2};
use crate::error::Result;
use crate::plot;
use crate::report::document::{fig, Section};
use crate::report::text::{f, fill};

/// Section 2a.
pub fn cg(s: &Part2, head: &[&str]) -> Section {
    let cases = s.cases;
    let mut s2a = Section::new("2a", "Centre of gravity from the axle loads");
    let wheelbases: Vec<f64> = cases
        .iter()
        .map(|c| c.cornering.vehicle.wheelbase)
        .collect();
    let same_l = wheelbases.windows(2).all(|w| w[0] == w[1]);
    let (text, tex) = if same_l {
        (
            format!(
                "a = l·m_rear/m,   b = l·m_front/m,   l = {} m",
                wheelbases[0]
            ),
            format!(
                r"a = \frac{{l\, m_{{rear}}}}{{m}}, \quad b = \frac{{l\, m_{{front}}}}{{m}}, \quad l = {}\ \text{{m}}",
                wheelbases[0]
            ),
        )
    } else {
        (
            "a = l·m_rear/m,   b = l·m_front/m".into(),
            r"a = \frac{l\, m_{rear}}{m}, \quad b = \frac{l\, m_{front}}{m}".to_string(),
        )
    };
    s2a.eq(text, tex);
    s2a.table(
        "Table 2a.1: CG location of every case",
        head,
        vec![
            row("front / rear axle mass [kg]", cases, |c| {
                format!(
                    "{} / {}",
                    c.cornering.vehicle.front_axle_mass, c.cornering.vehicle.rear_axle_mass
                )
            }),
            row("mass [kg]", cases, |c| f(c.cornering.result.mass, 1)),
            row("a [m]", cases, |c| f(c.cornering.result.a, 4)),
            row("b [m]", cases, |c| f(c.cornering.result.b, 4)),
        ],
    );
    s2a
}

/// Section 2b.
pub fn radius(s: &Part2, head: &[&str]) -> Result<Section> {
    let cases = s.cases;
    let mut s2b = Section::new("2b", "Corner radius");
    s2b.p(fill(include_str!("radius_method.md"), &[]));
    s2b.table(
        "Table 2b.1: average radius",
        head,
        vec![
            row("average R [m]", cases, |c| {
                f(c.cornering.result.radius.average, 2)
            }),
            row("per-run spread (std) [m]", cases, |c| {
                f(c.cornering.result.radius.spread, 2)
            }),
            row("range [m]", cases, |c| {
                let r = &c.cornering.result.radius;
                format!("{}-{}", f(r.min, 2), f(r.max, 2))
            }),
        ],
    );
    for c in cases {
        fig(
            &mut s2b,
            plot::cornering::radius(&c.cornering, &format!("Figure 2b.1 ({})", c.cornering.case)),
        )?;
    }
    Ok(s2b)
}
