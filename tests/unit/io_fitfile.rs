//! The unit tests of `vdyn::io::fitfile` (src/io/fitfile.rs).

use std::path::Path;
use vdyn::io::fitfile::*;

#[test]
fn the_content_hash_covers_every_byte_but_its_own_value() {
    let text = FitFile::new("loaded").to_toml().unwrap();
    let t: toml::Table = toml::from_str(&text).unwrap();
    let h = declared_hash(&t).unwrap();
    assert_eq!(content_hash(&text).as_deref(), Some(h));
    assert_eq!(h.len(), 64);
    // A changed byte anywhere else changes it.
    let edited = text.replace("case = \"loaded\"", "case = \"loaded \"");
    assert_ne!(content_hash(&edited).as_deref(), Some(h));
    let (_, p) = parse_with_origin(Path::new("f.toml"), &text).unwrap();
    assert_eq!(p, TextOrigin::AsWritten);
    let comment = format!("{text}# a note\n");
    let (_, p) = parse_with_origin(Path::new("f.toml"), &comment).unwrap();
    assert_eq!(p, TextOrigin::Edited);
    assert_eq!(content_hash("no hash here"), None);
}
