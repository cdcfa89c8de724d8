//! Contact, continuity and the Celtic position over the whole figure 5.2 script, sampled
//! at 1 kHz on a grid with a tempo change.

use glam::Vec3;

use super::*;
use crate::choreo::TimedMove;
use crate::choreo::primitives::celtic::TURN_OUT;
use crate::motion::Side;

/// Moves during which the upper body leaves the point between the feet (it turns about
/// the front foot).
const TURN_MOVES: [&str; 3] = ["TURNLIFT", "TURNPIVOT", "TURNLOWER"];
/// A foot at most this high is on the floor, metres.
const FLOOR: f32 = 0.001;
/// Fastest a control point may move: 12 m/s (a LiftLeg at 200 BPM is about 7 m/s).
const MAX_SPEED: f32 = 12.0;
/// Fastest a control may turn: 60 rad/s (a full TURN in half a beat at 120 BPM is 40).
const MAX_TURN_RATE: f32 = 60.0;

/// The figure 5.2 script, and every move once with rests between.
fn timelines() -> [Timeline; 2] {
    let beats = tempo_change_grid(200.0);
    let troupe = fig_5_2_troupe(1);
    [compile_celtic(&troupe.characters[0].dance, &beats).0, compile_celtic(&plan(EVERY_MOVE), &beats).0]
}

/// Whether a move works on a foot: its leg, or every foot for whole-body moves (WAIT
/// moves nothing).
fn moves_foot(m: &TimedMove, side: Side) -> bool {
    match m.leg {
        Some(leg) => leg == side || TURN_MOVES.contains(&m.name.as_str()),
        None => m.name != "WAIT",
    }
}

#[test]
fn feet_are_on_the_floor_when_down_never_below_it_and_only_slide_by_design() {
    for timeline in timelines() {
        feet_on_the_floor(&timeline);
    }
}

fn feet_on_the_floor(timeline: &Timeline) {
    let registry = PrimitiveRegistry::celtic();
    let slides = |m: &TimedMove| registry.get(&m.name).is_some_and(|p| p.slides_foot());
    let mut anchors: [Option<(f64, Vec3)>; 2] = [None, None];
    let mut resting_checked = 0;
    for (t, c) in samples(timeline, STEP) {
        for side in Side::BOTH {
            let p = c.foot(side).position;
            assert!(p.y >= -1e-5, "{side:?} foot below the floor at {t}: {p}");
            let busy = timeline.running_at(t).any(|m| moves_foot(m, side));
            let state = timeline.foot_state_at(t);
            if !busy && !state.is_airborne(side) {
                assert!(p.y.abs() <= FLOOR, "{side:?} foot resting {} m off the floor at {t}", p.y);
                resting_checked += 1;
            }
            let slot = &mut anchors[side.index()];
            if p.y > FLOOR {
                *slot = None;
                continue;
            }
            let sliding = timeline.running_at(t).any(|m| m.leg == Some(side) && slides(m));
            match slot {
                Some((since, anchor)) if !sliding => {
                    let drift = Vec3::new(p.x - anchor.x, 0.0, p.z - anchor.z).length();
                    assert!(drift <= 0.001, "{side:?} foot slid {drift} m on the floor between {since} and {t}");
                }
                _ => *slot = Some((t, p)),
            }
        }
    }
    assert!(resting_checked > 10_000);
}

#[test]
fn controls_move_continuously_with_bounded_speed() {
    for timeline in timelines() {
        bounded_speed(&timeline);
    }
}

fn bounded_speed(timeline: &Timeline) {
    let mut prev: Option<Controls> = None;
    let (mut top_speed, mut top_turn) = (0.0f32, 0.0f32);
    for (t, c) in samples(timeline, STEP) {
        if let Some(p) = prev {
            let points = [
                (p.left_leg.position, c.left_leg.position),
                (p.right_leg.position, c.right_leg.position),
                (p.upper_body.position, c.upper_body.position),
                (p.locator.position, c.locator.position),
            ];
            let angles = [
                (p.left_leg.yaw, c.left_leg.yaw),
                (p.right_leg.yaw, c.right_leg.yaw),
                (p.left_leg.pitch, c.left_leg.pitch),
                (p.right_leg.pitch, c.right_leg.pitch),
                (p.left_leg.knee_out, c.left_leg.knee_out),
                (p.right_leg.knee_out, c.right_leg.knee_out),
                (p.upper_body.yaw, c.upper_body.yaw),
                (p.locator.yaw, c.locator.yaw),
            ];
            for (a, b) in points {
                let speed = (b - a).length() / STEP as f32;
                top_speed = top_speed.max(speed);
                assert!(speed <= MAX_SPEED, "a control moves at {speed} m/s at {t}");
            }
            for (a, b) in angles {
                let rate = (b - a).abs() / STEP as f32;
                top_turn = top_turn.max(rate);
                assert!(rate <= MAX_TURN_RATE, "a control turns at {rate} rad/s at {t}");
            }
        }
        prev = Some(c);
    }
    assert!(top_speed > 0.5 && top_turn > 1.0, "the dancer moves: {top_speed} m/s, {top_turn} rad/s");
}

/// Whenever both feet rest on the floor outside Turn, the upper body is halfway between
/// the ankles within 1 mm (while a leg moves it stays over the midpoint of the feet's
/// planted spots, so a lifted or tapping leg does not drag it along).
#[test]
fn upper_body_stays_between_the_feet_and_the_feet_stay_turned_out() {
    for timeline in timelines() {
        balanced_and_turned_out(&timeline);
    }
}

fn balanced_and_turned_out(timeline: &Timeline) {
    let mut balanced = 0;
    for (t, c) in samples(timeline, STEP) {
        let facing = c.locator.yaw;
        for side in Side::BOTH {
            let out = side.sign() * (c.foot(side).yaw - facing);
            assert!(out >= TURN_OUT - 1e-4, "{side:?} foot turned out only {out} rad at {t}");
        }
        if timeline.running_at(t).any(|m| TURN_MOVES.contains(&m.name.as_str())) {
            continue;
        }
        let pelvis = Vec3::new(c.upper_body.position.x, 0.0, c.upper_body.position.z);
        let state = timeline.foot_state_at(t);
        let resting =
            Side::BOTH.iter().all(|&s| !state.is_airborne(s) && !timeline.running_at(t).any(|m| moves_foot(m, s)));
        if resting {
            let ankles = (c.left_leg.ankle(&timeline.dims) + c.right_leg.ankle(&timeline.dims)) * 0.5;
            let off = (pelvis - Vec3::new(ankles.x, 0.0, ankles.z)).length();
            assert!(off <= 0.001, "upper body {off} m from halfway between the ankles at {t}");
            balanced += 1;
        }
    }
    assert!(balanced > 500, "only {balanced} samples with both feet resting");
}
