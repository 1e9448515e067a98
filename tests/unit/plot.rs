//! The unit tests of `vdyn::plot` (src/plot/mod.rs).

use vdyn::plot::*;

#[test]
fn legend_goes_to_the_corner_the_data_leave_free() {
    // A 400 x 200 px plotting area (y grows downwards): a step that fills the lower
    // left and the upper right (like a J-turn) and a line across the upper left: only
    // the lower right corner is free.
    let step: Vec<(i32, i32)> = (0..400)
        .map(|x| (x, if x < 150 { 190 } else { 10 }))
        .collect();
    let upper_left = vec![(0, 30), (140, 30)];
    let area = (0..400, 0..200);
    let c = legend_corner(
        &[step.clone(), upper_left],
        &["measured", "model"],
        area.clone(),
        false,
    );
    assert_eq!(c, Corner::LowerRight);
    // Without the line the upper left is free too, and an upper corner wins the tie.
    let c = legend_corner(&[step], &["measured", "model"], area.clone(), false);
    assert_eq!(c, Corner::UpperLeft);
    // With no data the preferred corner wins the tie.
    assert_eq!(
        legend_corner(&[], &["a"], area.clone(), true),
        Corner::UpperLeft
    );
    assert_eq!(legend_corner(&[], &["a"], area, false), Corner::UpperRight);
}

#[test]
fn figure_renders_svg_with_labels_and_png() {
    let mut p = Panel::new("time t [s]", "acceleration [m/s²]");
    p.line("measured", vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 0.5]);
    p.line("model", vec![0.0, 1.0, 2.0], vec![0.1, 0.9, 0.6]);
    let mut q = Panel::new("frequency [Hz]", "PSD [m²/s⁴/Hz]").loglog();
    q.line("psd", vec![0.1, 1.0, 10.0], vec![1e-3, 1e-1, 1e-4]);
    let f = Figure::new("t", "Figure 0.1", "test", vec![p, q]);
    let svg = f.to_svg().unwrap();
    assert!(svg.contains("Figure 0.1: test"));
    assert!(svg.contains("time t [s]"));
    assert!(svg.contains("measured") && svg.contains("model"));
    assert!(svg.contains("stroke-dasharray") || svg.matches("<polyline").count() > 2);
    let png = f.to_png().unwrap();
    assert_eq!(&png[1..4], b"PNG");
}
