//! Every move on its beat slot, rests, brackets and START frames, on a grid whose tempo
//! changes from 120 to 100 BPM.

use super::*;
use crate::choreo::TimedMove;

/// Beats from the first move of a script line to the WAIT that closes it in
/// [`EVERY_MOVE`]: the routine lengths of SPEC §6.1.
const LINE_BEATS: [(&str, f64); 31] = [
    ("SIDESTEP", 1.0),
    ("SLIDINGSTEP", 1.0),
    ("STEPFORWARD", 0.5),
    ("STEPBACK", 0.5),
    ("JUMPBACK", 1.0),
    ("SHUFFLEHOPBACK", 1.5),
    ("KNEEBENDHOP", 1.5),
    ("FRONTCLICKJUMP", 2.0),
    ("CLICKZIGZAG 2", 2.5),
    ("CUT", 1.0),
    ("CUTBACK", 1.0),
    ("ZIGZAG 2", 2.0),
    ("TURN: Right 1", 1.5),
    ("TURN: Left 2", 1.5),
    ("HOP", 0.5),
    ("SHORTHOP", 0.5),
    ("HOPFORWARD", 0.5),
    ("CROSS: Front", 0.5),
    ("LONGSTEP; SLIDEBEHINDSTEP", 1.0),
    ("HEELSUP; HEELSDOWN", 1.0),
    ("HEELSUP: Back; HEELSDOWN: Back", 1.0),
    ("SWINGHEELSIN; SWINGHEELSOUT", 1.0),
    ("CLICKHEELSIN; CLICKHEELSOUT", 1.0),
    ("STAMP: Front", 0.5),
    ("LIFTLEG: Front; DROPLEG: Front", 1.0),
    ("LIFTLEG: Front; DROPLEGBEHIND: Front", 1.0),
    ("LIFTLEG: Back; KNEEBEND: Back; STAMPDOWN: Back", 1.5),
    ("CUTBEND: Front; STAMPDOWN: Front", 1.0),
    ("TAPOUT: Front; TAPBACK: Front; STAMPDOWN: Back", 1.5),
    ("STEPFORWARD; STEPBACK", 1.0),
    ("WAIT", 0.5),
];

fn line_of(m: &TimedMove) -> u32 {
    m.origin.first().map_or(0, |o| o.line)
}

#[test]
fn every_primitive_and_routine_starts_and_ends_on_its_slot_within_a_millisecond() {
    let beats = tempo_change_grid(200.0);
    let (timeline, warnings) = compile_celtic(&plan(EVERY_MOVE), &beats);
    assert!(warnings.is_empty(), "{warnings:#?}");
    assert!(timeline.moves.iter().all(|m| m.performed));
    for m in &timeline.moves {
        for (seconds, beat) in [
            (m.start, m.start_beat),
            (m.end, m.end_beat),
            (m.slot_start, m.slot_start_beat),
            (m.slot_end, m.slot_end_beat),
        ] {
            assert!((seconds - beats.seconds_at(beat)).abs() < 1e-3, "{} at beat {beat}", m.name);
        }
    }
    // Each script line takes the beats SPEC §6.1 gives, from its first slot to its WAIT.
    let lines: Vec<&str> = EVERY_MOVE.lines().collect();
    let mut checked = 0;
    for (number, text) in lines.iter().enumerate().skip(1) {
        let number = number as u32 + 1;
        let on_line: Vec<&TimedMove> = timeline.moves.iter().filter(|m| line_of(m) == number).collect();
        let Some(first) = on_line.iter().map(|m| m.slot_start_beat).min_by(f64::total_cmp) else { continue };
        let wait = on_line.iter().filter(|m| m.name == "WAIT").map(|m| m.slot_start_beat).max_by(f64::total_cmp);
        let body = text.trim_end_matches("WAIT;").trim().trim_end_matches(';').trim();
        let body = if body.is_empty() { "WAIT" } else { body };
        let expected = LINE_BEATS.iter().find(|(name, _)| *name == body).map(|(_, b)| *b);
        let expected = expected.unwrap_or_else(|| panic!("no length for line {number}: {body}"));
        let length = if body == "WAIT" { 0.5 } else { wait.expect("closing WAIT") - first };
        assert!((length - expected).abs() < 1e-9, "line {number} {body}: {length} beats, not {expected}");
        checked += 1;
    }
    assert_eq!(checked, LINE_BEATS.len());
    // ShortHop in ShuffleHopBack starts two rests after TapBack and ends with it.
    let tap = timeline.moves.iter().find(|m| m.name == "TAPBACK").expect("TAPBACK");
    let hop = timeline.moves.iter().find(|m| m.name == "SHORTHOP" && m.slot_start_beat == tap.slot_start_beat);
    let hop = hop.expect("SHORTHOP with TAPBACK");
    assert!((hop.start_beat - tap.start_beat - 0.25).abs() < 1e-12 && hop.end_beat == tap.end_beat);
}

#[test]
fn controls_only_move_while_a_move_runs() {
    let beats = tempo_change_grid(200.0);
    let (timeline, _) = compile_celtic(&plan(EVERY_MOVE), &beats);
    let mut prev: Option<(f64, Controls)> = None;
    for (t, c) in samples(&timeline, STEP) {
        if let Some((t0, p)) = prev
            && p != c
        {
            let running = timeline.moves.iter().any(|m| m.performed && m.name != "WAIT" && m.start <= t && m.end >= t0);
            assert!(running, "the controls move between {t0} and {t} with no move running");
        }
        prev = Some((t, c));
    }
}

#[test]
fn rests_shift_start_and_end_by_exactly_an_eighth_of_a_beat() {
    // START 241 = 10 s, in the 100 BPM part of the grid; kept off the beat (no snapping) so the
    // rests are measured from an arbitrary time.
    let beats = tempo_change_grid(60.0);
    let settings = CompileSettings { snap_starts: false, ..Default::default() };
    let dance = plan("START 241\nSTAMP: LeftLeg;\n^^STAMP^: LeftLeg;\nSTAMP: LeftLeg;\n");
    let (timeline, _) = compile(&dance, &beats, &PrimitiveRegistry::celtic(), &settings);
    let [first, rested, last] = &timeline.moves[..] else { panic!("three moves") };
    assert_eq!(rested.slot_start_beat, first.slot_end_beat);
    assert_eq!(last.slot_start_beat, rested.slot_end_beat);
    assert!((rested.start_beat - rested.slot_start_beat - 0.25).abs() < 1e-12);
    assert!((rested.slot_end_beat - rested.end_beat - 0.125).abs() < 1e-12);
    assert!((first.start - 10.0).abs() < 1e-9);
    assert!((rested.start - beats.seconds_at(rested.slot_start_beat + 0.25)).abs() < 1e-3);
    // The foot holds still through the rests and moves in between.
    let foot = |t: f64| timeline.sample(t).left_leg.position;
    let rest_before = (rested.slot_start + STEP, rested.start - STEP);
    assert_eq!(foot(rest_before.0), foot(rest_before.1));
    assert_eq!(foot(rested.end + STEP), foot(rested.slot_end - STEP));
    assert!(foot((rested.start + rested.end) / 2.0).y > 0.05);
}

#[test]
fn bracketed_moves_run_together() {
    let beats = tempo_change_grid(60.0);
    let (timeline, _) = compile_celtic(&plan("START 1\nWAIT;\nLIFTLEG: RightLeg;\n(^HOP);\nWAIT;\n"), &beats);
    let lift = timeline.moves.iter().find(|m| m.name == "LIFTLEG").expect("LIFTLEG");
    let hop = timeline.moves.iter().find(|m| m.name == "HOP").expect("HOP");
    assert_eq!((hop.slot_start_beat, hop.slot_end_beat), (lift.slot_start_beat, lift.slot_end_beat));
    assert!((hop.start_beat - lift.start_beat - 0.125).abs() < 1e-12);
    assert_eq!(hop.main, timeline.moves.iter().position(|m| m.name == "LIFTLEG").expect("index"));
    let wait = timeline.moves.iter().rfind(|m| m.name == "WAIT").expect("WAIT");
    assert_eq!(wait.slot_start_beat, lift.slot_end_beat, "the bracket takes no time of its own");
    // Mid-flight both happen: the standing foot is off the floor and the lifted leg still rising.
    let mid = hop.start + (hop.end - hop.start) * f64::from(1.0 + crate::motion::curve::HOP_TAKE_OFF) / 2.0;
    let (before, now) = (timeline.sample(mid - 0.01), timeline.sample(mid));
    assert!(now.left_leg.position.y > 0.01);
    assert!(now.right_leg.position.y > before.right_leg.position.y);
}

#[test]
fn start_frames_place_segments_and_a_late_start_cuts_the_earlier_segment() {
    let beats = BeatMap::constant_tempo(120.0, 30.0, 0.0, 4);
    let (timeline, _) = compile_celtic(&plan("START 49\nHOP;\n"), &beats);
    assert!((timeline.moves[0].start - 2.0).abs() < 1e-9, "frame 49 at 24 fps is 2 s");
    let (timeline, _) = compile_celtic(&plan("START 1\nWAIT 8;\nSTART 25\nHOP;\n"), &beats);
    let names: Vec<&str> = timeline.moves.iter().map(|m| m.name.as_str()).collect();
    assert_eq!(names, ["WAIT", "WAIT", "WAIT", "WAIT", "HOP"], "the WAITs from 1 s on are cut");
    assert!((timeline.moves[4].start - 1.0).abs() < 1e-9);
    let settings = CompileSettings { fps: 30.0, ..Default::default() };
    let (timeline, _) = compile(&plan("START 31\nHOP;\n"), &beats, &PrimitiveRegistry::celtic(), &settings);
    assert!((timeline.moves[0].start - 1.0).abs() < 1e-9);
}

#[test]
fn compiling_and_sampling_are_deterministic() {
    let beats = tempo_change_grid(200.0);
    let dance = plan(EVERY_MOVE);
    let (a, wa) = compile_celtic(&dance, &beats);
    let (b, wb) = compile_celtic(&dance, &beats);
    assert_eq!(a, b);
    assert_eq!(wa, wb);
    for k in 0..500 {
        let t = f64::from(k) * 0.0731;
        assert_eq!(a.sample(t), b.sample(t));
    }
}
