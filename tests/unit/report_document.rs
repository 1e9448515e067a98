//! The unit tests of `vdyn::report::document` (src/report/document/mod.rs).

use vdyn::report::document::*;

#[test]
fn equations_become_mathml() {
    let m = mathml(r"\frac{r}{\delta_s} = \frac{u}{i_s\,(l + \eta u^2)}").unwrap();
    assert!(
        m.starts_with("<math") && m.contains("<mfrac>") && m.contains("δ"),
        "{m}"
    );
}

#[test]
fn bare_parentheses_keep_their_size_and_matrix_brackets_stretch() {
    let m = mathml(r"x = (v, r), \quad A = \begin{bmatrix} 1 & 0 \\ 0 & 1 \end{bmatrix}").unwrap();
    assert!(m.contains(r#"<mo stretchy="false">(</mo>"#), "{m}");
    assert!(!m.contains("<mo>(</mo>"), "{m}");
    assert!(m.contains(r#"stretchy="true""#), "{m}");
}
