//! The walls between vdyn's top-level modules: every `crate::X` reference in `src/` goes
//! down the layer order of ARCHITECTURE.md, never up or sideways.
//!
//!     cli → report → plot → study → synth → io → ident → model | signal → measurement
//!         → stats | units | plausible → lti;  error and parallel are leaves anyone may use.
//!
//! Modules on one layer (model, signal; stats, units) do not use each other. The measurement
//! records sit below signal, whose mounting corrections transform them.
//! Code under `#[cfg(test)] mod … { }` may reach anywhere (tests build fixtures with synth)
//! and is skipped, as are comments and string literals (doc links name higher modules).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The layers, lowest first.
const LAYERS: &[&[&str]] = &[
    &["lti"],
    &["stats", "units", "plausible"],
    &["measurement"],
    &["model", "signal"],
    &["ident"],
    &["io"],
    &["synth"],
    &["study"],
    &["plot"],
    &["report"],
    &["cli"],
];

/// Leaves: used from anywhere, using nothing of the crate.
const LEAVES: &[&str] = &["error", "parallel"];

/// Where a top-level module sits: its layer, or None for a leaf.
fn layer(module: &str) -> Result<Option<usize>, String> {
    if LEAVES.contains(&module) {
        return Ok(None);
    }
    LAYERS
        .iter()
        .position(|l| l.contains(&module))
        .map(Some)
        .ok_or_else(|| {
            format!("module `{module}` has no place in the layer order of tests/architecture.rs")
        })
}

/// The source with comments, string and char literals blanked out (lengths kept).
fn strip(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = b.to_vec();
    let mut i = 0;
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    while i < b.len() {
        let rest = &b[i..];
        if rest.starts_with(b"//") {
            let end = rest
                .iter()
                .position(|&c| c == b'\n')
                .map_or(b.len(), |p| i + p);
            blank(&mut out, i, end);
            i = end;
        } else if rest.starts_with(b"/*") {
            let (mut depth, mut j) = (0usize, i);
            while j < b.len() {
                if b[j..].starts_with(b"/*") {
                    depth += 1;
                    j += 2;
                } else if b[j..].starts_with(b"*/") {
                    depth -= 1;
                    j += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    j += 1;
                }
            }
            blank(&mut out, i, j);
            i = j;
        } else if (rest.starts_with(b"r\"") || rest.starts_with(b"r#"))
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'))
        {
            let hashes = rest[1..].iter().take_while(|&&c| c == b'#').count();
            if rest.get(1 + hashes) != Some(&b'"') {
                i += 1;
                continue;
            }
            let close: Vec<u8> = std::iter::once(b'"')
                .chain(std::iter::repeat_n(b'#', hashes))
                .collect();
            let body = i + 2 + hashes;
            let end = b[body..]
                .windows(close.len())
                .position(|w| w == close.as_slice())
                .map_or(b.len(), |p| body + p + close.len());
            blank(&mut out, i, end);
            i = end;
        } else if b[i] == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            let end = (j + 1).min(b.len());
            blank(&mut out, i, end);
            i = end;
        } else if b[i] == b'\'' {
            // A char literal ('x', '\n', '\u{..}', multi-byte 'é'), else a lifetime.
            let end = if rest.get(1) == Some(&b'\\') {
                rest[2..]
                    .iter()
                    .position(|&c| c == b'\'')
                    .map(|p| i + 3 + p)
            } else {
                let ch = src[i + 1..].chars().next().map_or(1, char::len_utf8);
                (rest.get(1 + ch) == Some(&b'\'')).then_some(i + 2 + ch)
            };
            match end {
                Some(e) => {
                    blank(&mut out, i, e);
                    i = e;
                }
                None => i += 1,
            }
        } else {
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The stripped source with its `#[cfg(test)] mod name { … }` blocks blanked (lines kept).
fn without_test_modules(code: &str) -> String {
    let mut out = String::new();
    let mut rest = code;
    while let Some(p) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..p]);
        let tag = &rest[p..p + "#[cfg(test)]".len()];
        let after = &rest[p + "#[cfg(test)]".len()..];
        let item = after.trim_start();
        let is_mod = item.starts_with("mod ") || item.starts_with("pub mod ");
        match (is_mod, item.find(['{', ';'])) {
            (true, Some(q)) if item.as_bytes()[q] == b'{' => {
                let start = after.len() - item.len() + q;
                let mut depth = 0usize;
                let mut end = after.len();
                for (k, c) in after[start..].char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                end = start + k + 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                out.push_str(&" ".repeat(tag.len()));
                out.extend(
                    after[..end]
                        .chars()
                        .map(|c| if c == '\n' { '\n' } else { ' ' }),
                );
                rest = &after[end..];
            }
            _ => {
                out.push_str(tag);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// The top-level modules named by `crate::X` and `crate::{X, Y::…}` in stripped code, with
/// the line of each reference.
fn references(code: &str) -> Vec<(String, usize)> {
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let line_of = |pos: usize| code[..pos].matches('\n').count() + 1;
    let mut out = Vec::new();
    for (p, _) in code.match_indices("crate::") {
        if p > 0 && code[..p].ends_with(|c: char| c.is_alphanumeric() || c == '_') {
            continue; // e.g. `mycrate::`
        }
        let after = &code[p + "crate::".len()..];
        if let Some(group) = after.strip_prefix('{') {
            // Top level of the group: names before `::`, `,` or `}` at depth 0.
            let (mut depth, mut expect) = (0usize, true);
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => expect = true,
                    c if expect && depth == 0 && (c.is_alphabetic() || c == '_') => {
                        out.push((ident(&group[k..]), line_of(p)));
                        expect = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.push((ident(after), line_of(p)));
        }
    }
    out
}

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The violations in one file of top-level module `from`.
fn violations(from: &str, file: &str, src: &str) -> Vec<String> {
    let code = without_test_modules(&strip(src));
    let mut bad = Vec::new();
    let here = match layer(from) {
        Ok(l) => l,
        Err(e) => return vec![format!("{file}: {e}")],
    };
    for (to, line) in references(&code) {
        if to == from || to == "self" || to == "super" {
            continue;
        }
        let allowed = match (LEAVES.contains(&from), layer(&to)) {
            (_, Err(e)) => {
                bad.push(format!("{file}:{line}: {e}"));
                continue;
            }
            (true, _) => false,
            (false, Ok(None)) => true,
            (false, Ok(Some(there))) => here.is_some_and(|h| there < h),
        };
        if !allowed {
            bad.push(format!(
                "{file}:{line}: `{from}` uses `crate::{to}`, which is not below it"
            ));
        }
    }
    bad
}

#[test]
fn no_module_uses_a_module_above_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    let mut bad = Vec::new();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for f in &files {
        let rel = f.strip_prefix(&src).unwrap();
        let top = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy()
            .into_owned();
        let module = top.trim_end_matches(".rs").to_string();
        if module == "main" || module == "lib" {
            continue; // the roots: declare modules, call cli
        }
        let text = std::fs::read_to_string(f).unwrap();
        *seen.entry(module.clone()).or_default() += 1;
        bad.extend(violations(
            &module,
            &format!("src/{}", rel.display()),
            &text,
        ));
    }
    assert!(
        bad.is_empty(),
        "imports against the layer order:\n{}",
        bad.join("\n")
    );
    // The scan saw the tree: every layer's modules exist (a renamed module must be placed).
    for m in LAYERS.iter().flat_map(|l| l.iter()).chain(LEAVES) {
        assert!(
            seen.contains_key(*m),
            "no source for module `{m}` under src/"
        );
    }
}

#[test]
fn the_scan_finds_upward_references_and_skips_tests_comments_and_strings() {
    let src = r#"
//! See [`crate::cli`] for the command.
use crate::{lti::StateSpace, study::Folder};
use crate::error::Result;
fn f() -> &'static str { let c = '"'; "crate::report" }
/* crate::plot */
pub fn g() { crate::units::kmh_to_ms(1.0); }
#[cfg(test)]
mod tests {
    use crate::synth::rng::Rng;
    fn h() { let _ = crate::study::x; }
}
fn k() { crate::synth::x(); }
"#;
    let v = violations("signal", "x.rs", src);
    assert_eq!(v.len(), 2, "{v:?}");
    assert!(
        v[0].contains("x.rs:3:") && v[0].contains("crate::study"),
        "{v:?}"
    );
    assert!(
        v[1].contains("x.rs:13:") && v[1].contains("crate::synth"),
        "{v:?}"
    );
    // Same layer is sideways, leaves use nothing, unknown modules must be placed.
    assert_eq!(
        violations("model", "m.rs", "use crate::signal::x;").len(),
        1
    );
    assert_eq!(violations("error", "e.rs", "use crate::lti::x;").len(), 1);
    assert_eq!(violations("io", "i.rs", "use crate::newthing::x;").len(), 1);
    assert!(violations(
        "cli",
        "c.rs",
        "use crate::{study, report::run, error::Error};"
    )
    .is_empty());
}

/// Every `mod NAME;` that a Rust source declares on a line of its own (a commented-out
/// declaration, or a module with a body, declares no file).
fn declared_modules(src: &str) -> Vec<String> {
    src.lines()
        .filter_map(|l| {
            let l = l.trim();
            let l = l.strip_prefix("pub ").unwrap_or(l);
            let name = l.strip_prefix("mod ")?.strip_suffix(';')?.trim();
            let ident = !name.is_empty() && name.chars().all(|c| c.is_alphanumeric() || c == '_');
            ident.then(|| name.to_string())
        })
        .collect()
}

/// The files of `tests/` (given as `tests/NAME.rs`) that no test target compiles. With
/// `autotests = false` in `[package]`, cargo tests only the roots of `[[test]]` targets
/// (`path`, default `tests/NAME.rs`) and the modules they declare (`mod x;` in a root at
/// `tests/R.rs` is `tests/x.rs`). `read` gives a file's text by its manifest-relative path.
fn uncollected(
    manifest: &str,
    files: &[String],
    read: &dyn Fn(&str) -> Option<String>,
) -> Result<Vec<String>, String> {
    let m: toml::Table = toml::from_str(manifest).map_err(|e| format!("Cargo.toml: {e}"))?;
    let auto = m
        .get("package")
        .and_then(|p| p.get("autotests"))
        .and_then(|v| v.as_bool());
    if auto != Some(false) {
        return Ok(Vec::new()); // cargo makes every tests/*.rs a target of its own
    }
    let mut collected = std::collections::BTreeSet::new();
    for t in m
        .get("test")
        .and_then(|t| t.as_array())
        .into_iter()
        .flatten()
    {
        let name = t.get("name").and_then(|v| v.as_str()).unwrap_or("?");
        let root = match t.get("path").and_then(|v| v.as_str()) {
            Some(p) => p.to_string(),
            None => format!("tests/{name}.rs"),
        };
        let text = read(&root).ok_or_else(|| {
            format!("Cargo.toml: [[test]] `{name}` has path `{root}`, which does not exist")
        })?;
        let dir = root.rsplit_once('/').map_or("", |(d, _)| d);
        for module in declared_modules(&text) {
            collected.insert(format!("{dir}/{module}.rs"));
        }
        collected.insert(root);
    }
    Ok(files
        .iter()
        .filter(|f| !collected.contains(*f))
        .cloned()
        .collect())
}

#[test]
fn every_file_of_tests_is_compiled_by_a_test_target() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    let mut files: Vec<String> = std::fs::read_dir(root.join("tests"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "rs"))
        .map(|p| format!("tests/{}", p.file_name().unwrap().to_string_lossy()))
        .collect();
    files.sort();
    assert!(
        files.len() > 10,
        "the scan found too few test files: {files:?}"
    );
    let read = |p: &str| std::fs::read_to_string(root.join(p)).ok();
    let missing = uncollected(&manifest, &files, &read).unwrap();
    assert!(
        missing.is_empty(),
        "compiled by no test target (declare each as `mod NAME;` in tests/main.rs): {missing:?}"
    );
}

#[test]
fn the_collection_check_finds_a_file_no_target_declares() {
    let files: Vec<String> = ["tests/main.rs", "tests/a.rs", "tests/b.rs", "tests/c.rs"]
        .map(String::from)
        .to_vec();
    let root = "//! root\nmod common;\npub mod a;\n// mod b;\nmod inline {\n}\n";
    let read = |p: &str| (p == "tests/main.rs").then(|| root.to_string());
    let off = "[package]\nname = \"x\"\nautotests = false\n";
    let manifest = format!("{off}[[test]]\nname = \"all\"\npath = \"tests/main.rs\"\n");
    assert_eq!(
        uncollected(&manifest, &files, &read).unwrap(),
        ["tests/b.rs", "tests/c.rs"]
    );
    // A target without a path is tests/NAME.rs; cargo's automatic targets collect everything.
    let by_name = format!("{off}[[test]]\nname = \"main\"\n");
    assert_eq!(
        uncollected(&by_name, &files, &read).unwrap(),
        ["tests/b.rs", "tests/c.rs"]
    );
    assert!(uncollected("[package]\nname = \"x\"\n", &files, &read)
        .unwrap()
        .is_empty());
    let gone = format!("{off}[[test]]\nname = \"gone\"\n");
    assert!(uncollected(&gone, &files, &read)
        .unwrap_err()
        .contains("tests/gone.rs"));
}
