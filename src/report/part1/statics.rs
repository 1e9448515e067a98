//! 1a: the half car's sprung mass, centre of gravity and preloads.

use crate::report::document::Section;
use crate::report::text::f;
use crate::study::all::Part1;

/// Section 1a.
pub fn mass_cg(p1: &Part1) -> Section {
    let hp = &p1.statics.params;
    let st = &p1.statics.statics;
    let mut s1a = Section::new("1a", "Sprung mass and centre of gravity");
    s1a.eq(
        "m_s = (m_FL − m_a1) + (m_RL − m_a2),   a = L·(m_RL − m_a2)/m_s,   b = L − a",
        r"m_s = (m_{FL} - m_{a1}) + (m_{RL} - m_{a2}), \quad a = \frac{L\,(m_{RL} - m_{a2})}{m_s}, \quad b = L - a",
    );
    s1a.table(
        "Table 1a.1: half-car statics",
        &["quantity", "value"],
        vec![
            vec!["wheelbase L [m]".into(), f(hp.wheelbase, 3)],
            vec!["sprung mass m_s [kg]".into(), f(st.m_s, 1)],
            vec!["a (CG to front axle) [m]".into(), f(st.a, 4)],
            vec!["b (CG to rear axle) [m]".into(), f(st.b, 4)],
            vec![
                "spring preload front / rear [N]".into(),
                format!(
                    "{} / {}",
                    f(st.spring_preload_front, 1),
                    f(st.spring_preload_rear, 1)
                ),
            ],
            vec![
                "tyre preload front / rear [N]".into(),
                format!(
                    "{} / {}",
                    f(st.tyre_preload_front, 1),
                    f(st.tyre_preload_rear, 1)
                ),
            ],
        ],
    );
    s1a
}
