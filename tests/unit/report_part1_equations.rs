//! The unit tests of `vdyn::report::part1::equations` (src/report/part1/equations.rs).

use vdyn::model::halfcar::SIGNAL_FLOW;
use vdyn::report::part1::equations::*;
use vdyn::report::Block;

#[test]
fn equations_are_the_four_of_the_half_car_between_two_paragraphs() {
    let s = equations();
    assert_eq!(s.id, "1b");
    let kinds: Vec<char> = s
        .blocks
        .iter()
        .map(|b| match b {
            Block::Para(_) => 'p',
            Block::Eq(_) => 'e',
            _ => '?',
        })
        .collect();
    assert_eq!(kinds, ['p', 'e', 'e', 'e', 'e', 'p']);
    let Block::Para(states) = &s.blocks[0] else {
        unreachable!()
    };
    assert!(
        states.starts_with("States: body CG heave z_s (up)")
            && states.ends_with("zero without preload).")
    );
    assert!(!states.contains('{') && !states.ends_with('\n'));
    for b in &s.blocks {
        if let Block::Eq(e) = b {
            assert!(vdyn::report::mathml(&e.tex).is_some(), "{}", e.tex);
        }
    }
}

#[test]
fn block_diagram_is_the_model_signal_flow() {
    let s = block_diagram();
    assert!(matches!(&s.blocks[1], Block::Pre(t) if t == SIGNAL_FLOW));
}
