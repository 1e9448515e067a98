//! The README's walkthrough stays true: every `vdyn …` line of its indented code blocks runs,
//! in the README's order, in a fresh folder holding a copy of the bundled data and no fit
//! file, and exits 0 (a later command relies only on the fit files the earlier ones wrote).
//! Every output excerpt (an indented block that is not commands, after a paragraph naming
//! `` `vdyn …` ``) must be what that command prints: each excerpt line, split at an
//! abridgement ("…" or "..."), has its pieces in order on one line of the output.

use crate::common;

use common::*;
use std::path::Path;

/// An indented code block of the README, with the last `` `vdyn …` `` its preceding
/// paragraph names.
struct Block {
    lines: Vec<String>,
    named: Option<String>,
}

fn blocks(readme: &str) -> Vec<Block> {
    let mut out: Vec<Block> = Vec::new();
    let (mut named, mut in_block) = (None, false);
    for l in readme.lines() {
        if let Some(code) = l.strip_prefix("    ") {
            if !in_block {
                out.push(Block {
                    lines: Vec::new(),
                    named: named.take(),
                });
                in_block = true;
            }
            out.last_mut().unwrap().lines.push(code.to_string());
        } else if !l.trim().is_empty() {
            in_block = false;
            // `vdyn fit cornering --case loaded` in the sentence introducing an excerpt.
            if let Some(c) = l
                .split('`')
                .skip(1)
                .step_by(2)
                .filter(|c| c.starts_with("vdyn "))
                .last()
            {
                named = Some(c.to_string());
            }
        }
    }
    out
}

/// A command line of a block: `vdyn …` without its trailing `# comment`.
fn command(line: &str) -> Option<String> {
    let c = line.split(" #").next().unwrap().trim();
    c.starts_with("vdyn ").then(|| c.to_string())
}

fn is_commands(b: &Block) -> bool {
    b.lines.iter().all(|l| {
        let t = l.trim();
        t.is_empty() || t.starts_with("vdyn ") || t.starts_with("cargo ") || t.starts_with("alias ")
    })
}

fn copy_data(to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(data_dir()).unwrap() {
        let p = e.unwrap().path();
        std::fs::copy(&p, to.join(p.file_name().unwrap())).unwrap();
    }
}

/// Whether `excerpt` (one line, abridged with "…" or "...") is on a line of `output`.
fn shown(excerpt: &str, output: &str) -> bool {
    let pieces: Vec<&str> = excerpt
        .split(['…'])
        .flat_map(|p| p.split("..."))
        .map(str::trim)
        .filter(|p| !p.is_empty())
        .collect();
    output.lines().any(|l| {
        let mut rest = l;
        pieces.iter().all(|p| match rest.find(p) {
            Some(i) => {
                rest = &rest[i + p.len()..];
                true
            }
            None => false,
        })
    })
}

#[test]
fn the_readme_walkthrough_runs_on_an_empty_fits_folder_and_prints_its_excerpts() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let blocks = blocks(&readme);
    let w = crate::common::tempdir().unwrap();
    copy_data(&w.path().join("data"));
    std::fs::create_dir_all(w.path().join("fits")).unwrap();
    let mut ran: Vec<(String, String)> = Vec::new();
    for b in blocks.iter().filter(|b| is_commands(b)) {
        for c in b.lines.iter().filter_map(|l| command(l)) {
            assert!(
                !c.contains(['"', '\'', '$', '|', '>']),
                "plain arguments only: {c}"
            );
            let args: Vec<&str> = c.split_whitespace().skip(1).collect();
            let r = vdyn(w.path(), &args);
            assert_eq!(r.code, 0, "README command `{c}` failed:\n{}", r.stderr);
            ran.push((c.clone(), r.stdout));
        }
    }
    let must_run = ["vdyn fit frf", "vdyn eigen", "vdyn sim jturn"];
    for m in must_run {
        assert!(
            ran.iter().any(|(c, _)| c.starts_with(m)),
            "the walkthrough lost `{m}`"
        );
    }
    let mut excerpts = 0;
    for b in blocks.iter().filter(|b| !is_commands(b)) {
        let Some(named) = &b.named else { continue };
        let (_, out) = ran.iter().find(|(c, _)| c == named).unwrap_or_else(|| {
            panic!("the README quotes `{named}`, which its walkthrough does not run")
        });
        for l in b.lines.iter().filter(|l| !l.trim().is_empty()) {
            assert!(
                shown(l, out),
                "README excerpt of `{named}` not in its output:\n{l}\n--- output:\n{out}"
            );
        }
        excerpts += 1;
    }
    assert!(excerpts >= 2, "{excerpts} excerpts checked");
}

#[test]
fn an_excerpt_line_matches_only_its_pieces_in_order() {
    let out = "2d  gradient 0.536 [0.500, 0.572] deg/g (x): understeer";
    assert!(shown("2d  gradient 0.536 … (x): understeer", out));
    assert!(shown("2d  gradient 0.536 ... understeer", out));
    assert!(!shown("understeer ... 2d", out));
    assert!(!shown("2d  gradient 0.537", out));
}
