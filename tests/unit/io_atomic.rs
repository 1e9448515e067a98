//! The unit tests of `vdyn::io::atomic` (src/io/atomic.rs).

use std::path::Path;
use vdyn::io::atomic::*;

#[test]
fn temp_names_of_dead_and_live_processes() {
    let me = std::process::id();
    assert!(!is_dead_temp(&format!(".a.toml.{me}-0-0000abcd.tmp")));
    // pid 1 always runs.
    assert!(!is_dead_temp(".a.toml.1-3-0000abcd.tmp"));
    assert!(!is_dead_temp("a.toml"));
    assert!(!is_dead_temp(".a.toml.x-3-00ab.tmp"));
    assert!(!is_dead_temp(".user.tmp"));
    // The largest pid Linux hands out is below 2^22.
    assert!(is_dead_temp(".index.html.2147483000-7-0a0b0c0d.tmp"));
}

#[test]
fn mode_is_kept_and_dead_temps_removed() {
    use std::os::unix::fs::PermissionsExt;
    let d = crate::common::tempdir().unwrap();
    let p = d.path().join("f.toml");
    std::fs::write(&p, "a").unwrap();
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o600)).unwrap();
    let dead = d.path().join(".f.toml.2147483000-1-00000001.tmp");
    std::fs::write(&dead, "partial").unwrap();
    write_fast_str(&p, "b").unwrap();
    assert_eq!(std::fs::read_to_string(&p).unwrap(), "b");
    let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode, 0o600);
    assert!(!dead.exists());
}

#[test]
fn export_needs_its_folder_and_a_regular_file() {
    let d = crate::common::tempdir().unwrap();
    let e = write_export(&d.path().join("no/x.mat"), b"x").unwrap_err();
    assert!(e.to_string().contains("does not exist"), "{e}");
    assert!(!d.path().join("no").exists());
    let e = write_export(Path::new("/dev/null"), b"x").unwrap_err();
    assert!(e.to_string().contains("a device"), "{e}");
    write_export(&d.path().join("x.mat"), b"x").unwrap();
}
