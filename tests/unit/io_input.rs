//! The unit tests of `vdyn::io::input` (src/io/input.rs).

use vdyn::io::input::*;

#[test]
fn a_regular_file_is_read_up_to_its_limit_and_no_further() {
    let d = crate::common::tempdir().unwrap();
    let p = d.path().join("f.toml");
    std::fs::write(&p, b"0123456789").unwrap();
    assert_eq!(read_bounded(&p, 10).unwrap(), b"0123456789");
    // One byte over the limit: refused, having read limit + 1 bytes.
    assert!(matches!(
        read_bounded(&p, 9),
        Err(ReadError::TooLarge { at_least: 10 })
    ));
}

#[test]
fn devices_fifos_and_directories_are_refused_without_blocking() {
    let d = crate::common::tempdir().unwrap();
    // /dev/zero never ends; through a symlink it is still a device.
    let link = d.path().join("zero.toml");
    std::os::unix::fs::symlink("/dev/zero", &link).unwrap();
    assert!(matches!(
        read_bounded(&link, 1 << 20),
        Err(ReadError::NotRegular("a character device"))
    ));
    assert!(matches!(
        read_bounded(d.path(), 1 << 20),
        Err(ReadError::NotRegular("a directory"))
    ));
    let fifo = d.path().join("fifo.mat");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    assert!(made.unwrap().success());
    assert!(matches!(
        read_bounded(&fifo, 1 << 20),
        Err(ReadError::NotRegular("a FIFO"))
    ));
    assert_eq!(not_regular_text("a FIFO"), "is a FIFO, not a regular file");
}
