//! The unit tests of `vdyn::report::part3::tyre` (src/report/part3/tyre.rs).

use vdyn::report::document::Document;
use vdyn::report::part3::tyre::*;
use vdyn::report::text::f;

#[test]
fn part3_renders_its_four_items_with_every_placeholder_filled() {
    let p = vdyn::model::brush::exercise_params();
    let t = vdyn::study::tyre::study(&p, Default::default()).unwrap();
    let mut doc = Document {
        title: String::new(),
        intro: Vec::new(),
        sections: Vec::new(),
    };
    part3(&t, &mut doc).unwrap();
    let ids: Vec<&str> = doc.sections.iter().map(|s| s.id.as_str()).collect();
    assert_eq!(ids, ["3a", "3b", "3c", "3d"]);
    let figs: Vec<&str> = doc.figures().iter().map(|f| f.stem.as_str()).collect();
    assert_eq!(figs[0], "fig_3a_contact_length", "{figs:?}");
    assert!(
        figs[1..4].iter().all(|s| s.starts_with("fig_3c_")),
        "{figs:?}"
    );
    assert!(
        figs[4..].iter().all(|s| s.starts_with("fig_3d_")),
        "{figs:?}"
    );
    for s in &doc.sections {
        for b in &s.blocks {
            if let vdyn::report::Block::Para(p) = b {
                assert!(!p.contains('{') && !p.contains('}'), "{}: {p}", s.id);
            }
        }
    }
    // The lock paragraph carries the study's numbers, as the study computed them.
    let md = doc.to_markdown();
    assert!(md.contains(&format!("Fx = {} N", f(t.lock.fx, 0))), "{md}");
}

#[test]
fn the_listing_is_the_whole_forces_function() {
    let l = brush_listing();
    assert!(l.starts_with("/// Fx, Fy, Mz of the brush model"), "{l}");
    assert!(l.contains("\npub fn forces(kappa: f64, alpha: f64, fz: f64, p: &BrushParams)"));
    assert!(
        l.ends_with("AtLoad::new(fz, p).forces(kappa, alpha)\n}"),
        "{l}"
    );
    assert_eq!(l.matches("\n}").count(), 1, "one item only: {l}");
}
