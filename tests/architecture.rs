//! The walls between vdyn's top-level modules: every `crate::X` reference in `src/` goes
//! down the layer order of ARCHITECTURE.md, never up or sideways.
//!
//!     cli → report → plot → study → synth → io → ident → model | signal → measurement
//!         → stats | units | plausible → lti;  error and parallel are leaves anyone may use.
//!
//! Modules on one layer (model, signal; stats, units) do not use each other. The measurement
//! records sit below signal, whose mounting corrections transform them. Comments and string
//! literals are skipped (doc links name higher modules).
//!
//! `src/` holds no tests: the library is built without a test harness (`[lib] test = false`
//! in Cargo.toml), so a `#[test]` or `#[cfg(test)]` there would never be compiled or run;
//! its unit tests are in `tests/unit/`. Every file of `tests/` is compiled by a test target.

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
    let code = strip(src);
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
fn the_scan_finds_upward_references_and_skips_comments_and_strings() {
    let src = r#"
//! See [`crate::cli`] for the command.
use crate::{lti::StateSpace, study::Folder};
use crate::error::Result;
fn f() -> &'static str { let c = '"'; "crate::report" }
/* crate::plot */
pub fn g() { crate::units::kmh_to_ms(1.0); }
fn k() { crate::synth::x(); }
"#;
    let v = violations("signal", "x.rs", src);
    assert_eq!(v.len(), 2, "{v:?}");
    assert!(
        v[0].contains("x.rs:3:") && v[0].contains("crate::study"),
        "{v:?}"
    );
    assert!(
        v[1].contains("x.rs:8:") && v[1].contains("crate::synth"),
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

/// The lines (1-based) of stripped code that hold a test: a `#[test]` attribute, or a `cfg`
/// or `cfg_attr` predicate (`cfg(test)`, `cfg(all(test, unix))`, `cfg!(test)`, …) that names
/// `test`. Whitespace inside an attribute does not hide it; an attribute split over lines
/// is not looked for (rustfmt keeps these on one line).
fn test_lines(code: &str) -> Vec<usize> {
    let is_ident = |c: char| c.is_alphanumeric() || c == '_';
    let mut out = Vec::new();
    for (n, line) in code.lines().enumerate() {
        let l: String = line.chars().filter(|c| !c.is_whitespace()).collect();
        let mut hit = l.contains("#[test]");
        for key in ["cfg(", "cfg!(", "cfg_attr("] {
            for (p, _) in l.match_indices(key) {
                if p > 0 && l[..p].ends_with(is_ident) {
                    continue; // e.g. `mycfg(`
                }
                let args = &l[p + key.len()..];
                let mut depth = 1usize;
                let end = args
                    .char_indices()
                    .find(|&(_, c)| {
                        match c {
                            '(' => depth += 1,
                            ')' => depth -= 1,
                            _ => {}
                        }
                        depth == 0
                    })
                    .map_or(args.len(), |(k, _)| k);
                hit |= args[..end]
                    .split(|c: char| !is_ident(c))
                    .any(|w| w == "test");
            }
        }
        if hit {
            out.push(n + 1);
        }
    }
    out
}

#[test]
fn no_source_file_holds_a_test() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files.sort();
    assert!(
        files.len() > 50,
        "the scan found too few sources: {files:?}"
    );
    let mut bad = Vec::new();
    for f in &files {
        let code = strip(&std::fs::read_to_string(f).unwrap());
        let rel = f.strip_prefix(&src).unwrap().display().to_string();
        bad.extend(test_lines(&code).iter().map(|n| format!("src/{rel}:{n}")));
    }
    assert!(
        bad.is_empty(),
        "tests in src/, which `cargo test` never builds ([lib] test = false in Cargo.toml): \
         move each to tests/unit/<module>.rs (a `mod` of tests/unit/mod.rs) and call the \
         library through `vdyn::…`, or to a file of tests/:\n{}",
        bad.join("\n")
    );
}

#[test]
fn the_test_scan_finds_tests_and_skips_comments_strings_and_names() {
    let src = r##"
//! #[test] and #[cfg(test)] in a doc comment.
fn a() -> &'static str { "#[cfg(test)]" }
#[ test ]
fn b() {}
#[cfg(all(unix, test))]
mod c {}
fn d() -> bool { cfg!(test) }
#[cfg_attr(test, derive(Debug))]
struct E;
#[cfg(feature = "test-data")]
#[cfg(not(testing))]
fn f() { let _ = mycfg(test); }
#[cfg(test)]
"##;
    assert_eq!(test_lines(&strip(src)), [4, 6, 8, 9, 14]);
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

/// The files of `tests/` (given by manifest-relative path, `tests/NAME.rs`,
/// `tests/unit/NAME.rs`) that no test target compiles. With `autotests = false` in
/// `[package]`, cargo tests only the roots of `[[test]]` targets (`path`, default
/// `tests/NAME.rs`) and the modules they declare, recursively, found as rustc finds them:
/// `mod x;` in a root or a `mod.rs` in directory D is `D/x.rs` or `D/x/mod.rs`, in any other
/// file `D/f.rs` it is `D/f/x.rs` or `D/f/x/mod.rs`. `read` gives a file's text by its
/// manifest-relative path.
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
        let mut todo = vec![(root, text, true)];
        while let Some((file, text, mod_rs)) = todo.pop() {
            let stem = file.strip_suffix(".rs").unwrap_or(&file);
            let dir = match (mod_rs, file.rsplit_once('/')) {
                (false, _) => stem.to_string(),
                (true, Some((d, _))) => d.to_string(),
                (true, None) => String::new(),
            };
            for module in declared_modules(&text) {
                for (path, is_mod_rs) in [
                    (format!("{dir}/{module}.rs"), false),
                    (format!("{dir}/{module}/mod.rs"), true),
                ] {
                    if collected.contains(&path) {
                        continue;
                    }
                    if let Some(t) = read(&path) {
                        todo.push((path, t, is_mod_rs));
                        break;
                    }
                }
            }
            collected.insert(file);
        }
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
    let mut paths = Vec::new();
    rust_files(&root.join("tests"), &mut paths);
    let mut files: Vec<String> = paths
        .iter()
        .map(|p| {
            let rel = p.strip_prefix(root).unwrap().to_string_lossy();
            rel.replace(std::path::MAIN_SEPARATOR, "/")
        })
        .collect();
    files.sort();
    assert!(
        files.len() > 10 && files.iter().any(|f| f.starts_with("tests/unit/")),
        "the scan found too few test files: {files:?}"
    );
    let read = |p: &str| std::fs::read_to_string(root.join(p)).ok();
    let missing = uncollected(&manifest, &files, &read).unwrap();
    assert!(
        missing.is_empty(),
        "compiled by no test target (declare each as `mod NAME;` in tests/main.rs, or in tests/unit/mod.rs for tests/unit/NAME.rs): {missing:?}"
    );
}

#[test]
fn the_collection_check_finds_a_file_no_target_declares() {
    let files: Vec<String> = [
        "tests/main.rs",
        "tests/a.rs",
        "tests/b.rs",
        "tests/c.rs",
        "tests/u/mod.rs",
        "tests/u/x.rs",
        "tests/u/y.rs",
        "tests/u/x/z.rs",
        "tests/u/x/w.rs",
    ]
    .map(String::from)
    .to_vec();
    let root = "//! root\nmod common;\npub mod a;\n// mod b;\nmod inline {\n}\nmod u;\n";
    let read = |p: &str| {
        let text = match p {
            "tests/main.rs" => root,
            "tests/a.rs" | "tests/u/y.rs" | "tests/u/x/z.rs" | "tests/u/x/w.rs" => "",
            "tests/u/mod.rs" => "mod x;\n",
            "tests/u/x.rs" => "mod z;\n",
            _ => return None,
        };
        Some(text.to_string())
    };
    let off = "[package]\nname = \"x\"\nautotests = false\n";
    let manifest = format!("{off}[[test]]\nname = \"all\"\npath = \"tests/main.rs\"\n");
    // u/y.rs is declared nowhere, u/x/w.rs not in u/x.rs.
    let expected = ["tests/b.rs", "tests/c.rs", "tests/u/y.rs", "tests/u/x/w.rs"];
    assert_eq!(uncollected(&manifest, &files, &read).unwrap(), expected);
    // A target without a path is tests/NAME.rs; cargo's automatic targets collect everything.
    let by_name = format!("{off}[[test]]\nname = \"main\"\n");
    assert_eq!(uncollected(&by_name, &files, &read).unwrap(), expected);
    assert!(uncollected("[package]\nname = \"x\"\n", &files, &read)
        .unwrap()
        .is_empty());
    let gone = format!("{off}[[test]]\nname = \"gone\"\n");
    assert!(uncollected(&gone, &files, &read)
        .unwrap_err()
        .contains("tests/gone.rs"));
}
