//! Dynamics (thesis §5.3.2): distances are base × level, paired moves share a level,
//! the level is fixed at a move's start, DYNAMICS off uses a constant level.

use super::*;
use crate::choreo::primitives::celtic::jumps::HOP_PER_LEVEL;
use crate::choreo::primitives::celtic::legs::LIFT_PER_LEVEL;

/// A 120 BPM grid (first beat at 0) whose dynamics level is `soft` for the first second
/// and `loud` after.
fn changing_level(soft: u8, loud: u8) -> BeatMap {
    let mut map = BeatMap::constant_tempo(120.0, 20.0, 0.0, 4);
    let rate = map.dynamics.rate;
    for (i, level) in map.dynamics.levels.iter_mut().enumerate() {
        *level = if (i as f64) < rate { soft } else { loud };
    }
    map
}

/// Highest the left foot gets during `timeline`, sampled at 1 kHz.
fn apex(timeline: &Timeline) -> f32 {
    samples(timeline, STEP).map(|(_, c)| c.left_leg.position.y).fold(0.0, f32::max)
}

#[test]
fn hop_apex_grows_linearly_with_the_level() {
    let beats = BeatMap::constant_tempo(120.0, 10.0, 0.0, 4);
    let dance = plan("START 1\nHOP;\n");
    let leg = CompileSettings::default().leg_length;
    for level in 1..=5u8 {
        let settings = CompileSettings { dynamics: false, constant_level: level, ..Default::default() };
        let (timeline, _) = compile(&dance, &beats, &PrimitiveRegistry::celtic(), &settings);
        let expected = HOP_PER_LEVEL * leg * f32::from(level);
        let got = apex(&timeline);
        assert!((got - expected).abs() < 1e-4, "level {level}: apex {got}, want {expected}");
        assert_eq!(timeline.moves[0].level, level);
    }
}

#[test]
fn level_is_fixed_at_the_move_s_start() {
    // A hop from 0.75 s to 1.25 s: level 2 at its start, 5 from 1 s on.
    let (timeline, _) = compile_celtic(&plan("START 1\nWAIT 3;\nHOP;\n"), &changing_level(2, 5));
    let hop = timeline.moves.last().expect("HOP");
    assert_eq!(hop.level, 2);
    let expected = HOP_PER_LEVEL * timeline.dims.leg * 2.0;
    assert!((apex(&timeline) - expected).abs() < 1e-4);
}

#[test]
fn drop_leg_and_slide_behind_step_reuse_their_partner_s_level() {
    let beats = changing_level(2, 5);
    for drop in ["DROPLEG", "DROPLEGBEHIND"] {
        let text = format!("START 1\nLIFTLEG: RightLeg;\nWAIT 3;\n{drop}: RightLeg;\n");
        let (timeline, warnings) = compile_celtic(&plan(&text), &beats);
        assert!(warnings.is_empty(), "{warnings:#?}");
        let lift = timeline.moves.iter().find(|m| m.name == "LIFTLEG").expect("LIFTLEG");
        let dropped = timeline.moves.iter().find(|m| m.name == drop).expect("drop");
        assert_eq!((lift.level, dropped.level), (2, 2), "{drop} takes its LiftLeg's level, not the loud 5");
        assert!(dropped.start >= 1.0, "the level changed in between");
        // It lowers the leg from where the level-2 LiftLeg left it, down to the floor.
        let at_start = timeline.sample(dropped.start).right_leg;
        let ankle = at_start.ankle(&timeline.dims).y - timeline.dims.ankle_height;
        assert!((ankle - LIFT_PER_LEVEL * timeline.dims.leg * 2.0).abs() < 1e-3, "lifted {ankle}");
        assert!(timeline.sample(dropped.end).right_leg.position.y.abs() < 1e-5);
    }
    let (timeline, _) = compile_celtic(&plan("START 1\nLONGSTEP;\nWAIT 3;\nSLIDEBEHINDSTEP;\n"), &beats);
    let levels: Vec<(&str, u8)> = timeline.moves.iter().map(|m| (m.name.as_str(), m.level)).collect();
    assert_eq!(levels.first(), Some(&("LONGSTEP", 2)));
    assert_eq!(levels.last(), Some(&("SLIDEBEHINDSTEP", 2)));
}

#[test]
fn a_sidestep_back_takes_the_level_of_the_sidestep_out() {
    // Out at level 2 (the first second), the front foot changes, back where the level is 5:
    // each foot's Cross back takes its Cross out's level, so the dancer ends where it began
    // instead of creeping to one side. The same out loud and back soft.
    let dance = plan("START 1\nSIDESTEP; STEPFORWARD; WAIT; SIDESTEP; STEPBACK;\n");
    for (out, back) in [(2, 5), (5, 2)] {
        let (timeline, warnings) = compile_celtic(&dance, &changing_level(out, back));
        assert!(warnings.is_empty(), "{warnings:#?}");
        let crosses: Vec<u8> = timeline.moves.iter().filter(|m| m.name == "CROSS").map(|m| m.level).collect();
        assert_eq!(crosses, [out; 4], "the steps back are the steps out's length");
        let starts: Vec<f64> = timeline.moves.iter().filter(|m| m.name == "CROSS").map(|m| m.start).collect();
        assert!(starts[2] >= 1.0, "the level changed before the steps back: {starts:?}");
        let (first, last) = (timeline.sample(0.0), timeline.sample(timeline.end() + 0.5));
        for (a, b) in
            [(first.left_leg.position, last.left_leg.position), (first.right_leg.position, last.right_leg.position)]
        {
            assert!((a - b).length() < 1e-4, "{out} → {back}: a foot ended {} m from where it began", (a - b).length());
        }
    }
    // Four out and four back: the steps back take the levels of the steps out, latest first.
    let (timeline, _) = compile_celtic(&plan("START 1\nSIDESTEP 2; STEPFORWARD; SIDESTEP 2;\n"), &changing_level(1, 4));
    let crosses: Vec<u8> = timeline.moves.iter().filter(|m| m.name == "CROSS").map(|m| m.level).collect();
    assert_eq!(crosses, [1, 1, 1, 1, 1, 1, 1, 1]);
    let (timeline, _) = compile_celtic(&plan("START 1\nSIDESTEP 3; STEPFORWARD; SIDESTEP 3;\n"), &changing_level(1, 4));
    let crosses: Vec<u8> = timeline.moves.iter().filter(|m| m.name == "CROSS").map(|m| m.level).collect();
    assert_eq!(crosses, [1, 1, 1, 1, 4, 4, 4, 4, 1, 1, 1, 1], "out 1, 1, 4; back 4, 1, 1");
}

#[test]
fn dynamics_off_uses_the_constant_level_and_on_follows_the_music() {
    let beats = changing_level(1, 5);
    let dance = plan("START 1\nHOP 8;\n");
    let off = CompileSettings { dynamics: false, constant_level: 3, ..Default::default() };
    let (timeline, _) = compile(&dance, &beats, &PrimitiveRegistry::celtic(), &off);
    assert!(timeline.moves.iter().all(|m| m.level == 3));
    let (timeline, _) = compile_celtic(&dance, &beats);
    let levels: Vec<u8> = timeline.moves.iter().map(|m| m.level).collect();
    assert_eq!(levels, [1, 1, 1, 1, 5, 5, 5, 5]);
}

#[test]
fn distances_scale_with_the_leg_length() {
    let beats = tempo_change_grid(60.0);
    let dance = plan("START 1\nSIDESTEP; JUMPBACK; SLIDINGSTEP; CUT; TURN: Left 1; SHUFFLEHOPBACK;\n");
    let short = CompileSettings { leg_length: 0.6, ..Default::default() };
    let tall = CompileSettings { leg_length: 1.2, ..Default::default() };
    let (a, _) = compile(&dance, &beats, &PrimitiveRegistry::celtic(), &short);
    let (b, _) = compile(&dance, &beats, &PrimitiveRegistry::celtic(), &tall);
    for k in 0..400 {
        let t = f64::from(k) * 0.025;
        let (ca, cb) = (a.sample(t), b.sample(t));
        for (pa, pb) in [
            (ca.left_leg.position, cb.left_leg.position),
            (ca.right_leg.position, cb.right_leg.position),
            (ca.upper_body.position, cb.upper_body.position),
        ] {
            assert!((pa * 2.0 - pb).length() < 1e-4, "at {t}: {pa} vs {pb}");
        }
        assert_eq!(ca.left_leg.yaw, cb.left_leg.yaw);
    }
}
