//! The unit tests of `vdyn::ident::qp` (src/ident/qp.rs).

use nalgebra::{DMatrix, DVector};
use vdyn::ident::qp::*;

#[test]
fn matches_the_normal_equations_and_respects_bounds() {
    let a = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 1.0, 1.0, 1.0, 2.0, 1.0, 3.0]);
    let y = DVector::from_vec(vec![1.0, 3.0, 5.2, 6.9]);
    let x = bounded_lsq(&a, &y, &[-10.0, -10.0], &[10.0, 10.0]).unwrap();
    let exact = (a.transpose() * &a).try_inverse().unwrap() * a.transpose() * &y;
    assert!((x[0] - exact[0]).abs() < 1e-9 && (x[1] - exact[1]).abs() < 1e-9);
    let xb = bounded_lsq(&a, &y, &[-10.0, -10.0], &[10.0, 1.5]).unwrap();
    assert!((xb[1] - 1.5).abs() < 1e-8, "{xb:?}");
}
