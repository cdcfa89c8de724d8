//! Random and mutated scripts: parsing, resolving, placing and rendering never panic and always
//! finish, and every diagnostic points inside its file.
//!
//! `cargo test` runs a small number of cases; set `SCRIPT_FUZZ_CASES` for a long run, e.g.
//! `SCRIPT_FUZZ_CASES=1000000 cargo test --release --lib script::fuzz_tests`.

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

use super::*;
use crate::choreo::style::{StyleCatalog, StyleRegistry};

const DANCE_SEED: &str = include_str!("../../tests/fixtures/scripts/fig5_2.dance");
const ROUTINE_SEED: &str = include_str!("../../tests/fixtures/scripts/warriorsRight_1.txt");
const TROUPE_SEED: &str = include_str!("../../tests/fixtures/scripts/fig5_1.troupe");
const GROOVE_SEED: &str = include_str!("../../tests/fixtures/scripts/fig4_2.groove");

/// Pieces scripts are made of, plus noise.
const VOCABULARY: &[&str] = &[
    "START",
    "CHARACTER",
    "MAPPING",
    "LEFTLEG",
    "DYNAMICS",
    "STYLE",
    "OFFSET",
    "on",
    "off",
    "HOP",
    "WAIT",
    "STAMP",
    "TURN",
    "Left",
    "Right",
    "LeftLeg",
    "Front",
    "SHUFFLEHOPBACK",
    "CLICKZIGZAG",
    "TURNPIVOT",
    "R",
    "a",
    "DUALCUT",
    "STRONG_BEAT",
    "WEAK_BEAT",
    "RANDOM",
    "DRUM",
    "THROW",
    "DRUM_NAME",
    "DRUM_TYPE",
    "same",
    "alternate",
    "HEADBOB",
    ":",
    ";",
    ",",
    "(",
    ")",
    "^",
    "#",
    "\n",
    " ",
    "\t",
    "0",
    "1",
    "7",
    "24",
    "999999999999",
    "2.5",
    "é",
    "\u{0}",
    "\u{202e}",
    "💃",
    "::",
    "ns:Ctrl",
    "CHARACTER 1: a",
    "R: r",
];

fn cases() -> u32 {
    std::env::var("SCRIPT_FUZZ_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(800)
}

fn assert_inside(diags: &[Diagnostic], sources: &std::collections::BTreeMap<String, String>) {
    for d in diags {
        let lines = sources.get(&d.file).map_or(1, |t| t.split('\n').count()) as u32;
        assert!(d.line >= 1 && d.line <= lines && d.column >= 1 && d.length >= 1, "{d:?}");
        let _ = d.render(sources.get(&d.file).map_or("", String::as_str));
        let _ = d.to_string();
    }
}

/// Everything a script can go through, on one input used as each kind of file.
fn exercise(text: &str) {
    let celtic = StyleCatalog::celtic();
    let hiphop = StyleCatalog::hiphop();
    let registry = StyleRegistry::builtin();
    let options = ResolveOptions { max_moves: 20_000 };

    let dance = resolve_dance("t.dance", text, &celtic, options);
    assert_inside(&dance.diagnostics, &dance.sources);
    let map = crate::analysis::BeatMap::constant_tempo(120.0, 60.0, 0.0, 4);
    let (placed, warnings) = place_segments(&dance.value, &StartGrid { map: &map, fps: 24.0, snap: true, warn: true });
    assert_inside(&warnings, &dance.sources);
    let spans = line_spans(&dance.value, &placed);
    let _ = sync_report(&[spans.clone(), spans]);

    let groove = resolve_groove("t.groove", text, &hiphop);
    assert_inside(&groove.diagnostics, &groove.sources);

    // The input as the master script, and as the dance and routine files of a fixed one.
    let files = MemorySource::new().with("a.dance", text).with("r.dance", text).with("s.txt", "R 2; HOP;");
    let troupe = resolve_troupe("t.troupe", text, &files, &registry, options);
    assert_inside(&troupe.diagnostics, &troupe.sources);
    let master =
        "CHARACTER 1 LEFTLEG: l, OFFSET: 2;\nCHARACTER 2;\nMAPPING CHARACTER 1: a, CHARACTER 2: s, R: r, S: s;";
    let troupe = resolve_troupe("t.troupe", master, &files, &registry, options);
    assert_inside(&troupe.diagnostics, &troupe.sources);
    let _ = troupe.render_diagnostics();
}

fn vocabulary_text() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(VOCABULARY), 0..60).prop_map(|parts| parts.concat())
}

/// A seed script with a few edits: deletions, insertions of script pieces or any character,
/// and duplicated ranges.
fn mutated_text() -> impl Strategy<Value = String> {
    let seed = prop::sample::select(&[DANCE_SEED, ROUTINE_SEED, TROUPE_SEED, GROOVE_SEED][..]);
    let edit = (
        0usize..4,
        any::<prop::sample::Index>(),
        any::<prop::sample::Index>(),
        prop::sample::select(VOCABULARY),
        any::<char>(),
    );
    (seed, prop::collection::vec(edit, 1..8)).prop_map(|(seed, edits)| {
        let mut chars: Vec<char> = seed.chars().collect();
        for (kind, at, len, piece, c) in edits {
            let i = at.index(chars.len() + 1);
            let n = len.index(chars.len() - i + 1).min(12);
            match kind {
                0 => {
                    chars.drain(i..i + n);
                }
                1 => {
                    chars.splice(i..i, piece.chars());
                }
                2 => chars.insert(i, c),
                _ => {
                    let copy: Vec<char> = chars[i..i + n].to_vec();
                    chars.splice(i..i, copy);
                }
            }
        }
        chars.into_iter().collect()
    })
}

fn run(strategy: impl Strategy<Value = String>) {
    let mut runner = TestRunner::new(Config { cases: cases(), failure_persistence: None, ..Config::default() });
    let result = runner.run(&strategy, |text| {
        exercise(&text);
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

#[test]
fn random_scripts_never_panic() {
    run(vocabulary_text());
}

#[test]
fn mutated_thesis_scripts_never_panic() {
    run(mutated_text());
}

#[test]
fn arbitrary_strings_never_panic() {
    run(any::<String>());
}
