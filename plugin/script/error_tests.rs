//! Every error and warning class, with the line, column and message it is reported at.

use super::*;
use crate::analysis::BeatMap;
use crate::choreo::style::{StyleCatalog, StyleRegistry};

/// The diagnostics of a sequence script resolved on its own (Celtic).
fn dance(text: &str) -> Vec<Diagnostic> {
    resolve_dance("t.dance", text, &StyleCatalog::celtic(), ResolveOptions::default()).diagnostics
}

fn groove(text: &str) -> Vec<Diagnostic> {
    resolve_groove("t.groove", text, &StyleCatalog::hiphop()).diagnostics
}

/// A master script `t.troupe` with the given files beside it.
fn troupe(text: &str, files: &[(&str, &str)]) -> Vec<Diagnostic> {
    let mut mem = MemorySource::new();
    for (path, body) in files {
        mem = mem.with(*path, *body);
    }
    resolve_troupe("t.troupe", text, &mem, &StyleRegistry::builtin(), ResolveOptions::default()).diagnostics
}

/// Exactly one diagnostic, of this severity, at this line and column, with this message.
#[track_caller]
fn only(diags: &[Diagnostic], severity: Severity, line: u32, column: u32, message: &str) -> Diagnostic {
    assert_eq!(diags.len(), 1, "{diags:#?}");
    let d = &diags[0];
    assert_eq!((d.severity, d.line, d.column, d.message.as_str()), (severity, line, column, message), "{d:#?}");
    d.clone()
}

use Severity::{Error, Warning};

#[test]
fn syntax_errors_in_sequence_scripts() {
    only(&dance("HOP;\n: HOP;"), Error, 2, 1, "expected a move, `(` or START, found `:`");
    only(&dance("^;"), Error, 1, 2, "expected a move name, found `;`");
    only(&dance("STAMP: ;"), Error, 1, 8, "expected a body part after `:`, found `;`");
    only(&dance("(HOP;"), Error, 1, 5, "expected `)` to close the sub-movement, found `;`");
    only(&dance("HOP\nWAIT;"), Error, 1, 4, "missing `;` at the end of the statement");
    only(&dance("HOP HOP;"), Error, 1, 5, "expected `;`, found `HOP`");
    only(&dance("HOP 99999999999;"), Error, 1, 5, "99999999999 is too large (at most 1000000000)");
    let huge = "9".repeat(30);
    only(&dance(&format!("HOP {huge};")), Error, 1, 5, &format!("{huge} is too large (at most 1000000000)"));
    only(&dance("HOP 2.5;"), Error, 1, 5, "expected a whole number, found `2.5`");
    only(&dance("START\nWAIT;"), Error, 2, 1, "expected a frame number, BEAT or BAR after START, found `WAIT`");
    only(&dance("@HOP;"), Error, 1, 1, "expected a move, `(` or START, found the character `@`");
}

#[test]
fn several_errors_in_one_file_are_all_reported() {
    let diags = dance("HOP;\nSHUFLEHOP;\nSTAMP: RightLg;\nWAIT 3;\nXYZZY 2;");
    let at: Vec<_> = diags.iter().map(|d| (d.line, d.column)).collect();
    assert_eq!(at, vec![(2, 1), (3, 8), (5, 1)]);
}

#[test]
fn unknown_names_get_the_nearest_valid_one() {
    let d = only(&dance("SHUFLEHOP 2;"), Error, 1, 1, "unknown move SHUFLEHOP");
    assert_eq!(d.suggestion.as_deref(), Some("SHUFFLEHOPBACK"));
    assert_eq!(d.expected.as_deref(), Some("a primitive or routine name"));
    assert!(
        d.to_string()
            .ends_with("unknown move SHUFLEHOP (expected a primitive or routine name) — did you mean SHUFFLEHOPBACK?")
    );
    let d = only(&dance("STAMP: RightLg;"), Error, 1, 8, "unknown body part RightLg");
    assert_eq!(d.suggestion.as_deref(), Some("RightLeg"));
    let d = only(&dance("TURN: Lfet 2;"), Error, 1, 7, "TURN needs a direction: `TURN: Left 1` or `TURN: Right 2`");
    assert_eq!(d.suggestion.as_deref(), Some("Left"));
    only(&dance("TURN 2;"), Error, 1, 1, "TURN needs a direction: `TURN: Left 1` or `TURN: Right 2`");
}

#[test]
fn style_errors() {
    let registry = StyleRegistry::builtin();
    let celtic = StyleCatalog::celtic();
    let mut resolver = DanceResolver::new(&celtic, Some(&registry), Vec::new(), ResolveOptions::default());
    resolver.resolve("t.dance", "HOP;\n  HEADBOB;");
    only(&resolver.diagnostics, Error, 2, 3, "HEADBOB is a hiphop move; this dance uses the celtic style");
    only(&dance("TURNPIVOT;"), Error, 1, 1, "TURNPIVOT is part of a built-in routine and cannot be named in a script");
}

#[test]
fn user_routine_cycles_show_the_cycle() {
    let files = [("a.dance", "DUAL;"), ("dual.dance", "CUT; LOOPY;"), ("loopy.txt", "HOP; DUAL;")];
    let diags = troupe("CHARACTER 1;\nMAPPING CHARACTER 1: a, DUAL: dual, LOOPY: loopy;", &files);
    let d = only(&diags, Error, 1, 6, "routine DUAL uses itself: DUAL → LOOPY → DUAL");
    assert_eq!(d.file, "loopy.txt");
}

#[test]
fn the_move_limit_stops_huge_expansions() {
    let r = resolve_dance("t.dance", "HOP 2000;", &StyleCatalog::celtic(), ResolveOptions { max_moves: 1000 });
    only(
        &r.diagnostics,
        Error,
        1,
        1,
        "this movement expands to more moves than the limit of one resolution; it is left out",
    );
    let files =
        [("a.dance", "R3 1000000000;"), ("r1.dance", "HOP 1000;"), ("r2.dance", "R1 1000;"), ("r3.dance", "R2 1000;")];
    let diags = troupe("CHARACTER 1;\nMAPPING CHARACTER 1: a, R1: r1, R2: r2, R3: r3;", &files);
    assert!(diags.iter().any(|d| d.message.contains("limit")), "{diags:?}");
}

#[test]
fn warnings_for_suspicious_sequence_scripts() {
    only(&dance("HOP 0;"), Warning, 1, 1, "repeat count 0: this movement is left out");
    only(
        &dance("(HOP);"),
        Warning,
        1,
        1,
        "sub-movement with no main movement before it: it starts here and takes no time",
    );
    let many = format!("LIFTLEG: LeftLeg;\n{}", "(HOP);\n".repeat(21));
    only(&dance(&many), Warning, 22, 1, "more than 20 sub-movements for one main movement");
    only(&dance("STAMP;"), Warning, 1, 1, "STAMP needs a body part (`STAMP: RightLeg`); it has none");
    only(
        &dance("HOP: LeftLeg;"),
        Warning,
        1,
        6,
        "HOP takes no body part (it moves the whole body): `LeftLeg` is ignored",
    );
    only(
        &dance("SIDESTEP: LeftLeg;"),
        Warning,
        1,
        11,
        "SIDESTEP takes no body part (a built-in routine chooses its own legs): `LeftLeg` is ignored",
    );
    only(&dance("^^^^^HOP;"), Warning, 1, 1, "the rests leave no time for the movement");
    only(&dance("START 0\nHOP;"), Warning, 1, 1, "frames count from 1: START 0 is read as START 1");
    only(&dance("START 1\nSTART 30\nHOP;"), Warning, 1, 1, "START with no movements after it");
    only(&dance("TURN: Left 0;"), Warning, 1, 1, "TURN of 0 quarter turns does not turn");
    only(&dance("# nothing\n;"), Warning, 1, 1, "this dance has no movements");
    only(&dance(""), Warning, 1, 1, "this dance has no movements");
}

#[test]
fn a_start_before_the_previous_segment_ends_cuts_it() {
    let r = resolve_dance(
        "t.dance",
        "START 1\nSIDESTEP 8;\nSTART 49\nHOP;",
        &StyleCatalog::celtic(),
        ResolveOptions::default(),
    );
    assert!(r.diagnostics.is_empty());
    // 24 fps at 120 BPM: frame 49 is 2 s = beat 4, inside SIDESTEP 8.
    let map = BeatMap::constant_tempo(120.0, 60.0, 0.0, 4);
    let (placed, warnings) = place_segments(&r.value, &StartGrid { map: &map, fps: 24.0, snap: true, warn: true });
    only(
        &warnings,
        Warning,
        3,
        1,
        "this START begins at beat 4.000, before the previous segment ends at beat 8.000: the START wins and the previous segment is cut there",
    );
    assert_eq!((placed[0].end, placed[0].cut, placed[1].start), (4.0, true, 4.0));
    let spans = line_spans(&r.value, &placed);
    assert_eq!(spans.iter().map(|s| (s.line, s.end)).collect::<Vec<_>>(), vec![(2, 4.0), (4, 4.5)]);
}

/// The reel's grid: 118 BPM from 0.5 s, a tempo change to 124 BPM at bar 27 (beat 105).
fn reel_like_grid() -> BeatMap {
    let mut time = 0.5;
    let listed: Vec<crate::analysis::ListedBeat> = (0..137u32)
        .map(|i| {
            let beat = crate::analysis::ListedBeat { time, in_bar: Some((i % 4) as u8 + 1) };
            time += if i < 104 { 60.0 / 118.0 } else { 60.0 / 124.0 };
            beat
        })
        .collect();
    BeatMap::from_listed_beats(&listed, 71.0)
}

#[test]
fn a_start_frame_off_the_beat_grid_is_warned_about_with_both_fixes_and_snapped() {
    let r =
        resolve_dance("t.dance", "START 13\nHOP;\nSTART 505\nHOP;", &StyleCatalog::celtic(), ResolveOptions::default());
    assert!(r.diagnostics.is_empty());
    let map = reel_like_grid();
    let grid = StartGrid { map: &map, fps: 24.0, snap: true, warn: true };
    let (placed, warnings) = place_segments(&r.value, &grid);
    only(
        &warnings,
        Warning,
        3,
        1,
        "START 505 is 21.000 s, 0.32 beats after beat 41 (20.839 s); write START 501 or START BEAT 41; \
         it is moved onto beat 41",
    );
    assert_eq!((placed[0].start, placed[1].start), (0.0, 40.0), "frame 13 is on beat 1; 505 snapped to beat 41");
    // Snapping off: the thesis's exact frame, and the same warning without the move.
    let (placed, warnings) = place_segments(&r.value, &StartGrid { snap: false, ..grid });
    assert!((map.seconds_at(placed[1].start) - 21.0).abs() < 1e-9);
    assert!(warnings[0].message.ends_with("write START 501 or START BEAT 41"), "{}", warnings[0].message);
    // A frame within 1/16 beat of a beat is on the grid: no warning, and snapped all the same.
    let r = resolve_dance("t.dance", "START 501\nHOP;", &StyleCatalog::celtic(), ResolveOptions::default());
    let (placed, warnings) = place_segments(&r.value, &grid);
    assert!(warnings.is_empty());
    assert_eq!(placed[0].start, 40.0);
}

#[test]
fn start_bar_and_start_beat_follow_the_beat_map_through_a_tempo_change() {
    let text = "START BAR 27\nHOP;\nSTART BEAT 41\nHOP;\nSTART BAR 40\nHOP;\nSTART BEAT 300\nHOP;";
    let r = resolve_dance("t.dance", text, &StyleCatalog::celtic(), ResolveOptions::default());
    assert!(r.diagnostics.is_empty(), "{}", r.render_diagnostics());
    let map = reel_like_grid();
    let (placed, warnings) = place_segments(&r.value, &StartGrid { map: &map, fps: 24.0, snap: true, warn: true });
    let starts: Vec<f64> = placed.iter().map(|p| p.start).collect();
    // Bar 27 is beat 105 (index 104), the first beat at 124 BPM; bar 40 continues past the
    // last bar (35, a lone final downbeat at index 136) in 4/4.
    assert_eq!(starts, [104.0, 40.0, 156.0, 299.0]);
    assert!((map.seconds_at(104.0) - map.beats[104].time).abs() < 1e-12);
    let messages: Vec<&str> = warnings.iter().map(|w| w.message.as_str()).collect();
    assert!(messages.contains(&"START BAR 40 is after the song's last bar (bar 35)"), "{messages:?}");
    assert!(messages.contains(&"START BEAT 300 is after the song's last beat (beat 137)"), "{messages:?}");
    // The START BEAT 41 comes before bar 27's segment ends? No: bar 27's HOP ends at 104.5,
    // so BEAT 41 (40) cuts it there and is warned about.
    assert!(messages.iter().any(|m| m.starts_with("this START begins at beat 40.000")), "{messages:?}");
}

#[test]
fn idle_spans_are_every_gap_longer_than_a_bar_while_the_song_has_beats() {
    let map = reel_like_grid();
    // Moves on beats 0..8 and 10..70 (a 2-beat gap: not a bar), then nothing to the end (136).
    let spans = idle_spans([(0.0, 8.0), (10.0, 70.0)], &map);
    assert_eq!(spans, [IdleSpan { start: 70.0, end: 136.0 }]);
    assert_eq!(
        spans[0].describe(&map),
        "stands still from 36.09 s to 68.87 s (66 beats: beats 71 to 137, bars 18 to 35) while the song plays"
    );
    // A late start is idle too; a WAIT is a move like any other.
    assert_eq!(idle_spans([(5.0, 136.0)], &map), [IdleSpan { start: 0.0, end: 5.0 }]);
    assert!(idle_spans([(0.0, 136.0)], &map).is_empty());
}

#[test]
fn routine_files_ignore_start() {
    let files = [("a.dance", "R;"), ("r.dance", "HOP;\nSTART 5\nHOP;")];
    let d = only(
        &troupe("CHARACTER 1;\nMAPPING CHARACTER 1: a, R: r;", &files),
        Warning,
        2,
        1,
        "START has no meaning in a routine and is ignored",
    );
    assert_eq!(d.file, "r.dance");
}

#[test]
fn master_script_errors() {
    let a = [("a.dance", "HOP;")];
    only(&troupe("  # empty\n", &a), Warning, 1, 1, "this master script declares no CHARACTER");
    only(&troupe("HOP;", &a), Error, 1, 1, "expected CHARACTER or MAPPING, found `HOP`");
    only(&troupe("CHARACTER x;", &a), Error, 1, 11, "expected a character number after CHARACTER, found `x`");
    only(
        &troupe("CHARACTER 1 LEFTLEG: a\n RIGHTLEG: b;\nMAPPING CHARACTER 1: a;", &a),
        Error,
        1,
        23,
        "missing `,` between two entries",
    );
    only(
        &troupe("CHARACTER 1 LEFTLEG a;\nMAPPING CHARACTER 1: a;", &a),
        Error,
        1,
        21,
        "expected `:` after the body part, found `a`",
    );
    let d = only(
        &troupe("CHARACTER 1 DYNAMICS: of;\nMAPPING CHARACTER 1: a;", &a),
        Error,
        1,
        23,
        "DYNAMICS must be on or off, not `of`",
    );
    assert_eq!(d.suggestion.as_deref(), Some("off"));
    let d = only(
        &troupe("CHARACTER 1 MIRROR: yes;\nMAPPING CHARACTER 1: a;", &a),
        Error,
        1,
        21,
        "MIRROR must be on or off, not `yes`",
    );
    assert_eq!(d.expected.as_deref(), Some("on or off"));
    let d =
        only(&troupe("CHARACTER 1 STYLE: celtik;\nMAPPING CHARACTER 1: a;", &a), Error, 1, 20, "unknown style celtik");
    assert_eq!(d.suggestion.as_deref(), Some("celtic"));
    only(
        &troupe("CHARACTER 1 OFFSET: -2;\nMAPPING CHARACTER 1: a;", &a),
        Error,
        1,
        21,
        "OFFSET must be a number of beats ≥ 0, not `-2`",
    );
    only(
        &troupe("CHARACTER 1 LEFTLEG: a, leftleg: b;\nMAPPING CHARACTER 1: a;", &a),
        Error,
        1,
        25,
        "LEFTLEG is given twice for CHARACTER 1",
    );
    only(
        &troupe("CHARACTER 1;\nCHARACTER 1;\nMAPPING CHARACTER 1: a;", &a),
        Error,
        2,
        11,
        "CHARACTER 1 is declared twice",
    );
    only(
        &troupe("CHARACTER 1;\nMAPPING CHARACTER 1: a, CHARACTER 2: a;", &a),
        Error,
        2,
        35,
        "MAPPING names CHARACTER 2, which is not declared",
    );
    only(
        &troupe("CHARACTER 1;\nMAPPING CHARACTER 1: a, CHARACTER 1: a;", &a),
        Error,
        2,
        38,
        "CHARACTER 1 is mapped twice",
    );
    only(&troupe("CHARACTER 1;\nMAPPING CHARACTER 1: a, R: a, r: a;", &a), Error, 2, 31, "routine R is mapped twice");
    only(&troupe("CHARACTER 1;", &a), Error, 1, 1, "CHARACTER 1 has no dance: add `CHARACTER 1: file` under MAPPING");
    only(
        &troupe("CHARACTER 1;\nMAPPING CHARACTER 1: gone;", &a),
        Error,
        2,
        22,
        "cannot find the dance file gone (tried gone.dance, gone.txt, gone.groove, gone)",
    );
    only(
        &troupe("CHARACTER 1;\nMAPPING CHARACTER 1: a, R: nope;", &a),
        Error,
        2,
        28,
        "cannot find the routine file nope (tried nope.dance, nope.txt, nope.groove, nope)",
    );
    let groove = [("a.dance", "HOP;"), ("beats.groove", "START BAR 1 STRONG_BEAT HEADBOB: HeadCtrl;")];
    only(
        &troupe("CHARACTER 1;\nMAPPING CHARACTER 1: a, R: beats;", &groove),
        Error,
        2,
        28,
        "beats.groove is a mapping script: a routine is a sequence script (.dance or .txt)",
    );
    only(
        &troupe("CHARACTER 1;\nMAPPING CHARACTER 1: beats;", &groove),
        Error,
        2,
        22,
        "beats.groove is a hip-hop mapping script: give CHARACTER 1 `STYLE: hiphop` to dance it",
    );
    let d = only(
        &troupe("CHARACTER 1 LEFTLGE: x;\nMAPPING CHARACTER 1: a;", &a),
        Warning,
        1,
        13,
        "unknown body part LEFTLGE: kept as a control name",
    );
    assert_eq!(d.suggestion.as_deref(), Some("LEFTLEG"));
}

#[test]
fn errors_in_a_characters_dance_name_that_file() {
    let files = [("a.dance", "HOP;\nSHUFLEHOP;")];
    let d = only(&troupe("CHARACTER 1;\nMAPPING CHARACTER 1: a;", &files), Error, 2, 1, "unknown move SHUFLEHOP");
    assert_eq!(d.file, "a.dance");
}

#[test]
fn mapping_script_errors() {
    only(
        &groove("STRONG_BEAT HEADBOB: Head;"),
        Error,
        1,
        1,
        "expected START and a frame number before the first mapping, found `STRONG_BEAT`",
    );
    let d = only(
        &groove("START 1 STRONGBEAT HEADBOB: Head;"),
        Error,
        1,
        9,
        "expected START, an attribute (STRONG_BEAT, WEAK_BEAT, LOUD_DYNAMICS, SOFT_DYNAMICS) or a drum setting, found `STRONGBEAT`",
    );
    assert_eq!(d.suggestion.as_deref(), Some("STRONG_BEAT"));
    let d = only(&groove("START 1 STRONG_BEAT HEDBOB: Head;"), Error, 1, 21, "unknown move HEDBOB");
    assert_eq!(d.suggestion.as_deref(), Some("HEADBOB"));
    only(
        &groove("START 1 STRONG_BEAT HEADBOB Head;"),
        Error,
        1,
        29,
        "expected `:` and the body part after the move, found `Head`",
    );
    only(
        &groove("START 1 STRONG_BEAT LIFT: Arm, TAP: Arm;"),
        Error,
        1,
        37,
        "Arm already moves under STRONG_BEAT in this interval (line 1): a body part may be used once per attribute",
    );
    only(
        &groove("START 1 STRONG_BEAT DRUM: Arm;"),
        Error,
        1,
        27,
        "DRUM needs a scene object: `DRUM: Arm, objectName` or DRUM_NAME in the interval",
    );
    only(
        &groove("START 1 STRONG_BEAT THROW: Arm;"),
        Error,
        1,
        28,
        "THROWOBJECT needs a scene object: `THROW: Arm, objectName`",
    );
    only(
        &groove("START 1 STRONG_BEAT LIFT: Arm, stick;"),
        Warning,
        1,
        32,
        "LIFT takes no scene object: `stick` is ignored",
    );
    let d = only(
        &groove("START 1 LIFT_X"),
        Error,
        1,
        9,
        "expected START, an attribute (STRONG_BEAT, WEAK_BEAT, LOUD_DYNAMICS, SOFT_DYNAMICS) or a drum setting, found `LIFT_X`",
    );
    assert_eq!(d.suggestion, None);
    let d = only(
        &groove("START 1 STRONG_BEAT LIFT: Arm; DRUM_TYPE alternat"),
        Error,
        1,
        42,
        "DRUM_TYPE must be same or alternate, not `alternat`",
    );
    assert_eq!(d.suggestion.as_deref(), Some("alternate"));
    only(
        &groove("START 9 WEAK_BEAT LIFT: Arm;\nSTART 5 WEAK_BEAT LIFT: Arm;"),
        Warning,
        2,
        1,
        "START 5 is not after the previous START 9: the earlier interval gets no time",
    );
    only(
        &groove("START 1 WEAK_BEAT LIFT: Arm; DRUM_NAME a DRUM_NAME b"),
        Warning,
        1,
        42,
        "DRUM_NAME is given twice in this interval; the last one counts",
    );
}

#[test]
fn the_same_part_under_different_attributes_or_intervals_is_fine() {
    assert!(groove("START 1 STRONG_BEAT LIFT: Arm; WEAK_BEAT TAP: Arm;\nSTART 9 STRONG_BEAT TAP: Arm;").is_empty());
}
