//! The unit tests of `vdyn::io::fitfile_migrate` (src/io/fitfile_migrate.rs).

use std::path::Path;
use vdyn::io::fitfile_migrate::*;

fn table(text: &str) -> toml::Table {
    toml::from_str(text).unwrap()
}

#[test]
fn keys_are_renamed_sigma_dropped_and_a_mixed_file_refused() {
    let mut t = table(
            "[meta]\nschema_version = 4\ncase = \"x\"\nvdyn_version = \"0\"\n[vehicle]\nmass = 1.0\n\
             [relaxation.k]\nvalue = 2.0\nci95 = [1.0, 3.0]\n[relaxation.sigma1]\nvalue = 0.4\nci95 = [0.3, 0.5]\n",
        );
    migrate(Path::new("f.toml"), &mut t, 4).unwrap();
    assert_eq!(t["vehicle"]["mass_kg"].as_float(), Some(1.0));
    assert!(t["vehicle"].get("mass").is_none());
    assert_eq!(t["relaxation"]["k_n_per_m"]["value"].as_float(), Some(2.0));
    assert!(t["relaxation"].get("sigma1").is_none());
    assert_eq!(t["meta"]["schema_version"].as_integer(), Some(6));
    let mut mixed = table("[vehicle]\nmass = 1.0\nmass_kg = 2.0\n");
    let e = migrate(Path::new("f.toml"), &mut mixed, 4).unwrap_err();
    assert!(
        e.to_string().contains("both mass (schema 4) and mass_kg"),
        "{e}"
    );
}

#[test]
fn every_rename_keeps_its_name_and_adds_a_unit() {
    // That every target is a key of the typed schema 5 is tested on the bundled schema 4
    // files (tests/lifecycle.rs): an unknown key would fail their typed parse.
    for (_, from, to) in RENAMES {
        assert!(
            to.len() > from.len() && to.starts_with(&format!("{from}_")),
            "{from} → {to}"
        );
    }
}
