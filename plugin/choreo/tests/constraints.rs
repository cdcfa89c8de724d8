//! The Celtic constraints (thesis §5.4) and the foot state after each routine.

use std::f32::consts::FRAC_PI_2;

use super::*;
use crate::motion::Side;

/// Each constrained primitive asked of the wrong foot (the dancer starts with the right
/// foot in front).
const WRONG_FOOT: [(&str, &str, &str); 4] = [
    ("STEPFORWARD", "RightLeg", "back"),
    ("SLIDEBEHINDSTEP", "RightLeg", "back"),
    ("STEPBACK", "LeftLeg", "front"),
    ("LONGSTEP", "LeftLeg", "front"),
];

#[test]
fn a_constrained_primitive_asked_of_the_wrong_foot_is_skipped_with_a_located_warning() {
    let beats = tempo_change_grid(30.0);
    for (name, leg, must) in WRONG_FOOT {
        let text = format!("START 1\nWAIT;\n{name}: {leg};\nHOP;\n");
        let (timeline, warnings) = compile_celtic(&plan(&text), &beats);
        assert_eq!(warnings.len(), 1, "{name}: {warnings:#?}");
        let warning = &warnings[0];
        assert!(warning.message.contains(name) && warning.message.contains(must), "{}", warning.message);
        assert_eq!(warning.origin.first().map(|o| (o.line, o.column)), Some((3, 1)), "{name}");
        let skipped = timeline.moves.iter().find(|m| m.name == name).expect("the move is in the timeline");
        assert!(!skipped.performed);
        let hop = timeline.moves.iter().find(|m| m.name == "HOP").expect("HOP");
        assert_eq!(hop.slot_start_beat, skipped.slot_end_beat, "{name} keeps its slot");
        assert_eq!(skipped.slot_end_beat - skipped.slot_start_beat, 0.5);
        let (a, b) = (timeline.sample(skipped.slot_start), timeline.sample(skipped.slot_end));
        assert_eq!(a, b, "{name} on the wrong foot does not move");
        assert_eq!(skipped.after, skipped.before);

        let right_foot = if leg == "RightLeg" { "LeftLeg" } else { "RightLeg" };
        let text = format!("START 1\nWAIT;\n{name}: {right_foot};\nHOP;\n");
        let (timeline, warnings) = compile_celtic(&plan(&text), &beats);
        assert!(warnings.is_empty(), "{name}: {warnings:#?}");
        let done = timeline.moves.iter().find(|m| m.name == name).expect("the move");
        assert!(done.performed && timeline.sample(done.start) != timeline.sample(done.end));
    }
}

/// The dancer after one performance of `text`, starting with the right foot in front,
/// facing +Z at the origin.
fn after(text: &str) -> (crate::choreo::FootState, crate::choreo::FootState) {
    let (timeline, warnings) = compile_celtic(&plan(&format!("START 1\n{text}\n")), &tempo_change_grid(30.0));
    assert!(warnings.is_empty(), "{text}: {warnings:#?}");
    (timeline.initial, timeline.moves.last().expect("moves").after)
}

#[test]
fn foot_state_after_each_routine_is_the_thesis_s() {
    // (routine, feet swap, where the dancer goes: +X left, +Z forward, 0 stays)
    let routines: [(&str, bool, [f32; 2]); 14] = [
        ("JUMPBACK;", true, [0.0, -1.0]),
        ("SHUFFLEHOPBACK;", true, [0.0, -1.0]),
        ("STEPFORWARD;", true, [0.0, 1.0]),
        ("STEPBACK;", true, [0.0, -1.0]),
        ("SIDESTEP;", false, [-1.0, 0.0]),
        ("SLIDINGSTEP;", false, [-1.0, 1.0]),
        ("CUT;", false, [0.0, 0.0]),
        ("CUTBACK;", false, [0.0, 0.0]),
        ("FRONTCLICKJUMP;", false, [0.0, 0.0]),
        ("KNEEBENDHOP;", false, [0.0, 0.0]),
        ("CLICKZIGZAG 2;", false, [0.0, 0.0]),
        ("ZIGZAG 2;", false, [0.0, 0.0]),
        ("TURN: Left 2;", false, [0.0, 0.0]),
        ("HOP;", false, [0.0, 0.0]),
    ];
    for (text, swaps, travel) in routines {
        let (before, after) = after(text);
        let front = if swaps { before.front.other() } else { before.front };
        assert_eq!(after.front, front, "{text}: front foot");
        assert_eq!(after.airborne, [false, false], "{text}: both feet down");
        let centre = |s: &crate::choreo::FootState| (s.planted[0].position + s.planted[1].position) * 0.5;
        let moved = centre(&after) - centre(&before);
        for (axis, want) in [(moved.x, travel[0]), (moved.z, travel[1])] {
            match want {
                0.0 if !text.starts_with("TURN") => assert!(axis.abs() < 1e-3, "{text}: moved {moved}"),
                w if w > 0.0 => assert!(axis > 0.02, "{text}: moved {moved}"),
                w if w < 0.0 => assert!(axis < -0.02, "{text}: moved {moved}"),
                _ => {}
            }
        }
        if !text.starts_with("TURN") {
            // The feet are back in the Celtic position, one in front of the other.
            let spread = after.foot(after.front).position - after.foot(after.back()).position;
            let lead = before.foot(before.front).position - before.foot(before.back()).position;
            assert!((spread.z - lead.z).abs() < 1e-3, "{text}: feet {spread} apart, were {lead}");
        }
    }
}

#[test]
fn turn_rotates_the_dancer_about_the_front_foot() {
    for (text, quarters) in [("TURN: Left 1;", 1.0), ("TURN: Right 3;", -3.0), ("TURN: Left 4;", 4.0)] {
        let (timeline, _) = compile_celtic(&plan(&format!("START 1\n{text}\n")), &tempo_change_grid(30.0));
        let (before, after) = (timeline.initial, timeline.moves.last().expect("moves").after);
        assert!((after.facing - before.facing - quarters * FRAC_PI_2).abs() < 1e-5, "{text}");
        assert_eq!(after.front, before.front);
        let front = before.front;
        let start = timeline.sample(0.0).foot(front).position;
        let end = timeline.sample(timeline.end() + 0.1).foot(front).position;
        assert!((end - start).length() < 1e-4, "{text}: the front foot stays where it is");
        // The back foot ends behind the front foot along the new facing.
        let forward = glam::Vec3::new(after.facing.sin(), 0.0, after.facing.cos());
        let lead = (after.foot(front).position - after.foot(front.other()).position).dot(forward);
        assert!(lead > 0.1, "{text}: lead {lead}");
    }
    let (timeline, _) = compile_celtic(&plan("START 1\nTURN: Right 1;\n"), &tempo_change_grid(30.0));
    let back = timeline.moves.iter().find(|m| m.name == "TURNLIFT").expect("TURNLIFT");
    assert_eq!(back.leg, Some(Side::Left), "the back leg lifts");
}
