//! The thesis's printed scripts (`tests/fixtures/scripts/`) parse, and their timing matches what
//! the thesis says about them.

use super::*;
use crate::choreo::style::{StyleCatalog, StyleRegistry};

fn fixture_dir() -> String {
    format!("{}/tests/fixtures/scripts", env!("CARGO_MANIFEST_DIR"))
}

fn read(name: &str) -> (String, String) {
    let path = format!("{}/{name}", fixture_dir());
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("fixture {path}: {e}"));
    (path, text)
}

fn no_diagnostics<T>(r: &Resolved<T>) {
    assert!(r.diagnostics.is_empty(), "{}", r.render_diagnostics());
}

fn troupe(name: &str) -> Resolved<TroupePlan> {
    let (path, text) = read(name);
    resolve_troupe(&path, &text, &FsSource, &StyleRegistry::builtin(), ResolveOptions::default())
}

fn dance(name: &str) -> DancePlan {
    let (path, text) = read(name);
    let r = resolve_dance(&path, &text, &StyleCatalog::celtic(), ResolveOptions::default());
    no_diagnostics(&r);
    r.value
}

/// Line spans of a plan, START frames placed at 24 fps and 120 BPM (the fixtures' only START is
/// frame 1, beat 0).
fn spans(plan: &DancePlan) -> Vec<LineSpan> {
    let map = crate::analysis::BeatMap::constant_tempo(120.0, 600.0, 0.0, 4);
    let grid = StartGrid { map: &map, fps: 24.0, snap: true, warn: true };
    let (placed, warnings) = place_segments(plan, &grid);
    assert!(warnings.is_empty());
    line_spans(plan, &placed)
}

fn span_of(spans: &[LineSpan], line: u32) -> (f64, f64) {
    let s = spans.iter().find(|s| s.line == line).unwrap_or_else(|| panic!("no line {line}"));
    (s.start, s.end)
}

fn beats(spans: &[LineSpan], line: u32) -> f64 {
    let (a, b) = span_of(spans, line);
    b - a
}

#[test]
fn figure_5_2_lines_take_the_beats_the_thesis_gives() {
    let r = troupe("fig5_2.troupe");
    no_diagnostics(&r);
    let plan = &r.value.characters[0].dance;
    let s = spans(plan);
    assert_eq!(beats(&s, 2), 1.5, "WAIT 3 waits 3 half-beats");
    assert_eq!(beats(&s, 3), 10.0, "SIDESTEP 10 needs 10 beats");
    assert_eq!(beats(&s, 4), 7.0, "STEPFORWARD 14 takes 7 beats");
    assert_eq!(beats(&s, 6), 1.0, "JUMPBACK takes 1 beat");
    assert_eq!(beats(&s, 7), 7.5, "SHUFFLEHOPBACK 5 uses 7.5 beats");
    assert_eq!(beats(&s, 8), 1.5, "KNEEBENDHOP takes 1.5 beats");
    assert_eq!(beats(&s, 9), 2.0, "FRONTCLICKJUMP takes 2 beats");
    assert_eq!(beats(&s, 10), 3.5, "CLICKZIGZAG 3: 3 beats and 1/2 to restore the feet");
    assert_eq!(beats(&s, 12), 2.0, "DUALCUT = CUT + CUTBACK = 2 beats");
    assert_eq!(beats(&s, 14), 1.5, "TURN takes 1.5 beats");
    // Lines 16 and 17: the hop starts with the leg lift, one rest later.
    let moves = &plan.segments[0].moves;
    let lift = moves.iter().rfind(|m| m.name == "LIFTLEG").expect("LIFTLEG");
    let hop = moves.iter().rfind(|m| m.name == "HOP").expect("HOP");
    assert_eq!(hop.slot_start, lift.slot_start);
    assert_eq!(hop.start - lift.start, REST_BEATS);
    assert_eq!(moves[hop.main].name, "LIFTLEG");
    // Line 15 `^^STAMP^`: starts 2/8 late, ends 1/8 early, slot unchanged.
    let stamp = moves.iter().find(|m| m.name == "STAMP" && m.part == Some(PartRef::LeftLeg)).expect("STAMP");
    assert_eq!((stamp.start - stamp.slot_start, stamp.slot_end - stamp.end), (0.25, 0.125));
    let turn = moves.iter().find(|m| m.name == "TURNPIVOT").and_then(|m| m.turn);
    assert_eq!(turn, Some(TurnSpec { direction: TurnDirection::Left, quarters: 4 }));
}

#[test]
fn figure_5_3_pairs_stay_in_sync_line_by_line() {
    let a = spans(&dance("fig5_3_character1.dance"));
    let b = spans(&dance("fig5_3_character2.dance"));
    let report = sync_report(&[a, b]);
    assert_eq!(report.rows.len(), 6);
    assert!(report.rows.iter().all(|r| r.in_sync), "{report:?}");
    assert_eq!(report.totals, vec![5.0, 5.0]);
}

#[test]
fn figure_5_4_shufflehopback_matches_four_lines_and_jumpback_lands_together() {
    let a = spans(&dance("fig5_4_character1.dance"));
    let b = spans(&dance("fig5_4_character2.dance"));
    assert_eq!(beats(&a, 2), 1.5, "SHUFFLEHOPBACK takes 1.5 beats");
    let (from, _) = span_of(&b, 2);
    let (_, to) = span_of(&b, 6);
    assert_eq!(to - from, 1.5, "STEPFORWARD to STAMP take 1.5 beats");
    assert_eq!(span_of(&a, 3), span_of(&b, 7), "JUMPBACK at the same time");
    let report = sync_report(&[a, b]);
    assert_eq!(report.common_ends, vec![0.5, 2.0, 3.0]);
}

#[test]
fn figure_5_1_and_5_8_two_characters_in_sync_row_by_row() {
    let r = troupe("fig5_1.troupe");
    no_diagnostics(&r);
    let plan = &r.value;
    assert_eq!(plan.characters.len(), 2);
    assert!(!plan.characters[0].dynamics && plan.characters[1].dynamics);
    assert_eq!(plan.characters[0].controls[2], ("UPPERBODY".to_string(), "upperBodyGroup".to_string()));
    assert!(plan.characters[0].dance.file.ends_with("warriorsLeft_1.txt"));
    let a = spans(&plan.characters[0].dance);
    let b = spans(&plan.characters[1].dance);
    assert_eq!(beats(&a, 2), 1.5, "WAIT 3 lasts as long as SHUFFLEHOPBACK");
    assert_eq!(beats(&b, 2), 1.5);
    assert_eq!(span_of(&a, 3), span_of(&b, 3), "SIDESTEP starts together");
    let report = sync_report(&[a, b]);
    assert!(report.rows.iter().all(|r| r.in_sync), "{report:?}");
    assert_eq!(report.totals[0], report.totals[1]);
}

#[test]
fn shufflehopback_reconstruction_times_like_the_builtin() {
    let (path, text) = read("shufflehopback.txt");
    let user = UserRoutine { name: "MYSHUFFLE".into(), path: path.clone(), text };
    let celtic = StyleCatalog::celtic();
    let mut resolver = DanceResolver::new(&celtic, None, [user], ResolveOptions::default());
    let plan = resolver.resolve("t.dance", "MYSHUFFLE 5;\nSHUFFLEHOPBACK 5;");
    assert!(resolver.diagnostics.is_empty(), "{:?}", resolver.diagnostics);
    let s = spans(&plan);
    assert_eq!(beats(&s, 1), 7.5);
    assert_eq!(beats(&s, 2), 7.5, "SHUFFLEHOPBACK 5 = 7.5 beats");
    let moves = &plan.segments[0].moves;
    let (mine, builtin) = moves.split_at(moves.len() / 2);
    for (m, b) in mine.iter().zip(builtin) {
        assert_eq!(m.name, b.name);
        assert_eq!((m.slot_start + 7.5, m.slot_end + 7.5), (b.slot_start, b.slot_end));
    }
    let hop = mine.iter().find(|m| m.name == "SHORTHOP").expect("SHORTHOP");
    assert_eq!((hop.slot_start, hop.start, hop.end), (0.5, 0.625, 1.0), "starts later, ends with TAPBACK");
    assert_eq!(hop.origin.len(), 2, "script line, then the routine line");
    assert!(hop.origin[1].file.ends_with("shufflehopback.txt"));
}

#[test]
fn figures_4_1_and_4_2_resolve() {
    let hiphop = StyleCatalog::hiphop();
    let (path, text) = read("fig4_1.groove");
    let r = resolve_groove(&path, &text, &hiphop);
    no_diagnostics(&r);
    let frames: Vec<_> = r.value.intervals.iter().map(|i| (i.start, i.end)).collect();
    let frame = StartPoint::Frame;
    assert_eq!(frames, vec![(frame(180), Some(frame(460))), (frame(460), Some(frame(680))), (frame(680), None)]);
    assert_eq!(r.value.intervals[2].mappings[0].moves.len(), 3);

    let (path, text) = read("fig4_2.groove");
    let r = resolve_groove(&path, &text, &hiphop);
    no_diagnostics(&r);
    let first = &r.value.intervals[0];
    assert_eq!(first.drum_name.as_deref(), Some("drum"));
    assert_eq!(first.drum_type, Some(Pairing::Alternate));
    assert_eq!(first.mappings[0].moves[0].object.as_deref(), Some("drum"), "DRUM uses the interval's drum");
    assert!(first.mappings[1].random);
    let throw = &r.value.intervals[1].mappings[0].moves[0];
    assert_eq!((throw.name.as_str(), throw.object.as_deref()), ("THROWOBJECT", Some("leftDrumStickGroup")));
    let attrs: Vec<_> = r.value.intervals[1].mappings.iter().map(|m| m.attribute).collect();
    use MusicAttribute::*;
    assert_eq!(attrs, vec![StrongBeat, WeakBeat, LoudDynamics, SoftDynamics]);
}

#[test]
fn builtin_routines_have_the_lengths_of_spec_table_6_1() {
    let celtic = StyleCatalog::celtic();
    let table = [
        ("CLICKZIGZAG", 1.5),
        ("CUT", 1.0),
        ("CUTBACK", 1.0),
        ("FRONTCLICKJUMP", 2.0),
        ("JUMPBACK", 1.0),
        ("KNEEBENDHOP", 1.5),
        ("SHUFFLEHOPBACK", 1.5),
        ("SIDESTEP", 1.0),
        ("SLIDINGSTEP", 1.0),
        ("TURN: Right", 1.5),
        ("ZIGZAG", 1.0),
    ];
    for (name, length) in table {
        let r = resolve_dance("t.dance", &format!("{name};"), &celtic, ResolveOptions::default());
        no_diagnostics(&r);
        assert_eq!(r.value.segments[0].length, length, "{name}");
    }
    let r = resolve_dance("t.dance", "CLICKZIGZAG 3;", &celtic, ResolveOptions::default());
    assert_eq!(r.value.segments[0].length, 3.5, "1 beat each, +1/2 after the last");
    assert_eq!(r.value.segments[0].moves.last().map(|m| m.name.as_str()), Some("RESTOREFEET"));
}

#[test]
fn resolved_plans_round_trip_through_ron() {
    let r = troupe("fig5_1.troupe");
    let text = ron::ser::to_string(&r.value).expect("serialises");
    let back: TroupePlan = ron::from_str(&text).expect("reads back");
    assert_eq!(back, r.value);
    let (path, groove) = read("fig4_2.groove");
    let g = resolve_groove(&path, &groove, &StyleCatalog::hiphop()).value;
    let back: GroovePlan = ron::from_str(&ron::ser::to_string(&g).expect("serialises")).expect("reads back");
    assert_eq!(back, g);
}

#[test]
fn the_demo_troupe_resolves_and_the_lead_keeps_time_with_the_line() {
    let path = format!("{}/assets/troupes/reel.troupe", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("demo troupe");
    let r = resolve_troupe(&path, &text, &FsSource, &StyleRegistry::builtin(), ResolveOptions::default());
    no_diagnostics(&r);
    let c = &r.value.characters;
    assert_eq!(c.len(), 4);
    assert_eq!(c[1].dance, c[2].dance, "the line shares one dance");
    assert_eq!((c[2].dynamics, c[3].offset_beats), (false, 2.0));
    // Every part is pinned to a bar: the count-in (2 bars), four sections of 8 bars, the final
    // downbeat, each filling its bars exactly.
    let spans = |i: usize| spans(&c[i].dance);
    let report = sync_report(&[spans(0), spans(1)]);
    assert!(report.rows.iter().all(|r| r.in_sync), "{report:?}");
    for dance in [&c[0].dance, &c[1].dance] {
        let starts: Vec<Option<StartPoint>> = dance.segments.iter().map(|s| s.start).collect();
        let bars = [1, 3, 11, 19, 27, 35].map(|b| Some(StartPoint::Bar(b)));
        assert_eq!(starts, bars, "{}", dance.file);
        let lengths: Vec<f64> = dance.segments.iter().map(|s| s.length).collect();
        assert_eq!(lengths, [8.0, 32.0, 32.0, 32.0, 32.0, 1.0], "{}", dance.file);
    }
}

#[test]
fn the_language_guide_names_every_catalog_move() {
    let path = format!("{}/docs/script-language.md", env!("CARGO_MANIFEST_DIR"));
    let guide = std::fs::read_to_string(&path).expect("docs/script-language.md");
    for style in StyleRegistry::builtin().styles() {
        for name in style.primitives.iter().map(|p| &p.name).chain(style.routines.iter().map(|r| &r.name)) {
            assert!(guide.contains(name.as_str()), "{name} of {} is not in the guide", style.name);
        }
        for r in &style.routines {
            assert!(guide.contains(&r.body), "the body of {} in the guide differs from the catalog", r.name);
        }
    }
}
