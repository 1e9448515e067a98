//! The unit tests of `vdyn::study::cornering` (src/study/cornering.rs).

use vdyn::study::cornering::*;

#[test]
fn interval_kind_names_one_kind_once() {
    let u = |name: &str, kind: &str| {
        let mut x = vdyn::ident::Uncertain::new(name, 1.0, 0.1, 10, &[], 0.0);
        x.default_kind = kind.into();
        x
    };
    let same = [
        u("C1", "jackknife"),
        u("C2", "jackknife"),
        u("η", "jackknife"),
    ];
    assert_eq!(interval_kind(&same), "jackknife");
    let mixed = [u("C1", "jackknife"), u("C2", "noise")];
    assert_eq!(interval_kind(&mixed), "C1: jackknife; C2: noise");
}
