//! The rig solved over whole scripts, and the long-script drift test.

use glam::{Quat, Vec3};

use super::*;
use crate::motion::{JointId, Pose, Rig, Side, Skeleton};

/// Solves every 1 ms of `timeline` and checks the legs: bone lengths kept to 1e-4, knees
/// bending towards their pole (never backwards), the ankle on its target within 1 mm.
fn check_legs(timeline: &Timeline, step: f64) {
    let rig = Rig::new(Skeleton::built_in(timeline.dims));
    let d = timeline.dims;
    let mut pose = Pose::new(rig.skeleton());
    for (t, c) in samples(timeline, step) {
        rig.solve_into(&c, &mut pose);
        for side in Side::BOTH {
            let [hip, knee, ankle, toes] = JointId::leg(side).map(|j| pose.world(j).translation);
            assert!(((knee - hip).length() - d.thigh).abs() < 1e-4, "{side:?} thigh at {t}");
            assert!(((ankle - knee).length() - d.shin).abs() < 1e-4, "{side:?} shin at {t}");
            let foot = c.foot(side);
            assert!((ankle - foot.ankle(&d)).length() < 1e-3, "{side:?} ankle off its target at {t}");
            assert!((toes - foot.position).length() < 1e-3, "{side:?} ball off its control at {t}");
            let axis = (ankle - hip).normalize();
            let bend = knee - hip - axis * axis.dot(knee - hip);
            let pole = Quat::from_axis_angle(axis, -side.sign() * foot.knee_out) * foot.forward();
            assert!(bend.dot(pole) >= -1e-6, "{side:?} knee bends backwards at {t}");
            if foot.knee_out == 0.0 {
                let facing = Vec3::new(c.locator.yaw.sin(), 0.0, c.locator.yaw.cos());
                assert!(bend.dot(facing) >= -1e-6, "{side:?} knee points behind the dancer at {t}");
            }
        }
    }
}

#[test]
fn legs_keep_their_lengths_and_knees_never_bend_backwards_over_whole_scripts() {
    let beats = tempo_change_grid(200.0);
    let troupe = fig_5_2_troupe(1);
    check_legs(&compile_celtic(&troupe.characters[0].dance, &beats).0, STEP);
    check_legs(&compile_celtic(&plan(EVERY_MOVE), &beats).0, STEP);
}

#[test]
fn figure_5_2_repeated_to_ten_minutes_does_not_drift() {
    let beats = tempo_change_grid(700.0);
    let once = fig_5_2_troupe(1);
    let (one, _) = compile_celtic(&once.characters[0].dance, &beats);
    let times = (600.0 / one.end()).ceil() as usize;
    let troupe = fig_5_2_troupe(times);
    let dance = &troupe.characters[0].dance;
    let (timeline, warnings) = compile_celtic(dance, &beats);
    assert!(warnings.is_empty(), "{warnings:#?}");
    assert!(timeline.end() >= 600.0 - 1.0, "ten minutes: {}", timeline.end());
    // The script's length in beats, times the repeats, from the START frame: no drift.
    let length = dance.segments.iter().map(|s| s.length).sum::<f64>();
    let one_length = once.characters[0].dance.segments.iter().map(|s| s.length).sum::<f64>();
    assert!((length - one_length * times as f64).abs() < 1e-9);
    let last_end = timeline.moves.iter().map(|m| m.slot_end_beat).fold(f64::MIN, f64::max);
    assert!((last_end - (beats.beat_at(0.0) + length)).abs() < 1e-9);
    let last = timeline.moves.iter().max_by(|a, b| a.end.total_cmp(&b.end)).expect("moves");
    assert!((last.end - beats.seconds_at(last.end_beat)).abs() < 1e-3);
    // Every move boundary exactly, the whole dance at 100 Hz: on the floor or above it.
    let rig = Rig::new(Skeleton::built_in(timeline.dims));
    let mut pose = Pose::new(rig.skeleton());
    let boundaries = timeline.moves.iter().flat_map(|m| [m.start, m.end]);
    let regular = (0..=(timeline.end() * 100.0) as usize).map(|i| i as f64 * 0.01);
    for t in boundaries.chain(regular) {
        let c = timeline.sample(t);
        assert!(c.left_leg.position.y >= -1e-5 && c.right_leg.position.y >= -1e-5, "below the floor at {t}");
        rig.solve_into(&c, &mut pose);
        let knee = pose.world(JointId::LeftKnee).translation;
        assert!(knee.is_finite());
    }
    // The last repeat dances exactly like the first, shifted by whole repeats of the script.
    let shift = one.moves.len() * (times - 1);
    for (a, b) in one.moves.iter().zip(&timeline.moves[shift..]) {
        assert_eq!(a.name, b.name);
        assert!((b.start_beat - a.start_beat - one_length * (times - 1) as f64).abs() < 1e-9);
    }
}
