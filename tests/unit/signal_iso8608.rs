//! The unit tests of `vdyn::signal::iso8608` (src/signal/iso8608.rs).

use vdyn::signal::iso8608::*;

#[test]
fn class_bounds() {
    assert_eq!(classify(10e-6), 'A');
    assert_eq!(classify(64e-6), 'B');
    assert_eq!(classify(256e-6), 'C');
    assert_eq!(classify(1000e-6), 'D');
    assert_eq!(classify(4096e-6), 'E');
    assert_eq!(classify(1.0), 'H');
    for (i, c) in CLASSES.iter().enumerate() {
        assert_eq!(classify(class_mean(i)), *c);
    }
}
