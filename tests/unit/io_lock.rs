//! The unit tests of `vdyn::io::lock` (src/io/lock.rs).

use std::time::{Duration, Instant};
use vdyn::io::lock::*;

#[test]
fn a_symlinked_lock_is_refused_and_not_followed() {
    let d = crate::common::tempdir().unwrap();
    let outside = d.path().join("outside");
    let res = d.path().join("results");
    std::fs::create_dir(&res).unwrap();
    std::os::unix::fs::symlink(&outside, res.join(RESULTS_LOCK)).unwrap();
    let e = results(&res, Duration::from_secs(1)).unwrap_err();
    assert!(e.to_string().contains("symbolic link"), "{e}");
    assert!(!outside.exists());
}

#[test]
fn a_file_as_results_folder_is_refused() {
    let d = crate::common::tempdir().unwrap();
    let f = d.path().join("file");
    std::fs::write(&f, "x").unwrap();
    let e = results(&f, Duration::from_secs(1)).unwrap_err();
    assert!(e.to_string().contains("not a folder"), "{e}");
    assert_eq!(std::fs::read_to_string(&f).unwrap(), "x");
}

#[test]
fn a_second_holder_waits_then_is_refused() {
    let d = crate::common::tempdir().unwrap();
    let _a = results(d.path(), Duration::from_secs(1)).unwrap();
    let t = Instant::now();
    let e = results(d.path(), Duration::from_millis(50)).unwrap_err();
    assert!(e.to_string().contains("another vdyn process"), "{e}");
    assert!(t.elapsed() < Duration::from_secs(5));
}
