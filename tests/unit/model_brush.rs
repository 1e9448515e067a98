//! The unit tests of `vdyn::model::brush` (src/model/brush.rs).

use vdyn::model::brush::*;

#[test]
fn exercise_numbers_at_4000_n() {
    let p = exercise_params();
    let a = contact_half_length(4000.0, &p);
    assert!((a - 0.06016).abs() < 5e-6, "a = {a}");
    let c = slip_stiffness(4000.0, &p);
    assert!((c / 1e3 - 65.1).abs() < 0.05, "C = {c}");
    let th = theta(4000.0, &p);
    assert!((th - 4.524).abs() < 5e-4, "theta = {th}");
    let alpha_sl = (1.0 / th).atan().to_degrees();
    assert!((alpha_sl - 12.46).abs() < 5e-3, "{alpha_sl}");
}
