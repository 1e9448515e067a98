//! 1b and 1c: the half car's equations of motion with gravity and its block diagram.

use crate::model::halfcar::SIGNAL_FLOW;
use crate::report::document::Section;
use crate::report::text::fill;

/// Section 1b.
pub fn equations() -> Section {
    let mut s1b = Section::new("1b", "Equations of motion with gravity");
    s1b.p(fill(include_str!("states.md"), &[]));
    s1b.eq(
        "m_s z̈_s = F_s1 + F_s2 − m_s g",
        r"m_s \ddot{z}_s = F_{s1} + F_{s2} - m_s g",
    );
    s1b.eq(
        "I_y θ̈ = −a F_s1 + b F_s2",
        r"I_y \ddot{\theta} = -a F_{s1} + b F_{s2}",
    );
    s1b.eq(
        "m_a1 z̈_u1 = F_t1 − F_s1 − m_a1 g",
        r"m_{a1} \ddot{z}_{u1} = F_{t1} - F_{s1} - m_{a1} g",
    );
    s1b.eq(
        "m_a2 z̈_u2 = F_t2 − F_s2 − m_a2 g",
        r"m_{a2} \ddot{z}_{u2} = F_{t2} - F_{s2} - m_{a2} g",
    );
    s1b.p("In state-space form ẋ = A x + B (z_r1, z_r2, 1): the third input carries gravity and the preloads, so one exact discretisation covers every test (src/model/halfcar).");
    s1b
}

/// Section 1c.
pub fn block_diagram() -> Section {
    let mut s1c = Section::new("1c", "Block diagram");
    s1c.p("Signal flow of the model, laid out like the car: front on the left, rear on the right, body on top, road at the bottom.");
    s1c.pre(SIGNAL_FLOW);
    s1c
}
