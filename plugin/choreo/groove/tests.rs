//! Acceptance tests of the hip-hop compiler (issue 6): thesis figures 4.1 and 4.2 sampled
//! at 1 kHz, throws, drums, RANDOM and the look-ahead.

use glam::Vec3;

use super::*;
use crate::analysis::{Beat, BeatMap};
use crate::choreo::primitives::hiphop::GrooveRegistry;
use crate::choreo::style::StyleCatalog;
use crate::motion::{JointId, Rig};
use crate::script::{GroovePlan, MusicAttribute, resolve_groove};

/// 1 kHz.
const STEP: f64 = 0.001;

fn fixture(name: &str) -> String {
    let path = format!("{}/tests/fixtures/scripts/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("fixture {path}: {e}"))
}

fn plan(name: &str, text: &str) -> GroovePlan {
    let resolved = resolve_groove(name, text, &StyleCatalog::hiphop());
    assert!(!resolved.has_errors(), "{}", resolved.render_diagnostics());
    resolved.value
}

/// 117 BPM from 0.23 s in 4/4 (beats off the millisecond grid), the level climbing 1..5
/// every two seconds, loud and soft positions in the last interval of figure 4.2.
fn song(duration: f64) -> BeatMap {
    let mut beats = BeatMap::constant_tempo(117.0, duration, 0.23, 4);
    let d = &mut beats.dynamics;
    d.levels = (0..d.levels.len()).map(|i| 1 + ((i / 60) % 5) as u8).collect();
    d.loudest = vec![70.3, 72.07, 74.5, 77.01];
    d.softest = vec![71.2, 73.33, 75.9];
    beats
}

fn compile(plan: &GroovePlan, beats: &BeatMap, settings: &GrooveSettings) -> (GrooveTimeline, Vec<Warning>) {
    compile_groove(plan, beats, &GrooveRegistry::hiphop(), settings)
}

/// Every scalar of a pose, to look for jumps.
fn scalars(c: &Controls) -> Vec<f32> {
    let mut v = Vec::with_capacity(40);
    v.extend(c.locator.position.to_array());
    v.push(c.locator.yaw);
    v.extend(c.upper_body.position.to_array());
    v.extend([c.upper_body.yaw, c.upper_body.pitch]);
    for f in [&c.left_leg, &c.right_leg] {
        v.extend(f.position.to_array());
        v.extend([f.yaw, f.pitch, f.knee_out]);
    }
    v.extend(c.left_arm.hand.to_array());
    v.extend(c.right_arm.hand.to_array());
    v.extend([
        c.head.yaw,
        c.head.pitch,
        c.head.roll,
        c.left_ear.pitch,
        c.left_ear.roll,
        c.right_ear.pitch,
        c.right_ear.roll,
    ]);
    v
}

/// The largest change of any control between consecutive 1 kHz samples.
fn largest_step(timeline: &Timeline, from: f64, to: f64) -> (f32, f64) {
    let mut prev = scalars(&timeline.sample(from));
    let (mut worst, mut at) = (0.0_f32, from);
    let mut t = from + STEP;
    while t <= to {
        let now = scalars(&timeline.sample(t));
        let step = prev.iter().zip(&now).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
        if step > worst {
            (worst, at) = (step, t);
        }
        prev = now;
        t += STEP;
    }
    (worst, at)
}

/// The attribute a part is mapped to in the interval containing `t`, the intervals placed as
/// the compiler places them.
fn attribute_of(plan: &GroovePlan, grid: &crate::script::StartGrid, t: f64, part: &str) -> Option<MusicAttribute> {
    let from = |i: &crate::script::GrooveInterval| grid.map.seconds_at(grid.place(i.start, None).0);
    let interval = plan.intervals.iter().rev().find(|i| from(i) <= t + 1e-9)?;
    interval.mappings.iter().find(|m| m.moves.iter().any(|mv| mv.part == part)).map(|m| m.attribute)
}

fn performed_majors(timeline: &Timeline) -> impl Iterator<Item = (usize, &TimedMove)> {
    timeline.moves.iter().enumerate().filter(|(i, m)| m.main == *i && m.performed)
}

fn check_figure(name: &str) {
    let text = fixture(name);
    let plan = plan(name, &text);
    let beats = song(80.0);
    let settings = GrooveSettings::default();
    let (groove, warnings) = compile(&plan, &beats, &settings);
    // The figures' START frames are the thesis's, for its own song: off this one's grid.
    assert!(warnings.iter().all(|w| w.message.contains("; write START")), "{name}: {warnings:?}");
    let timeline = &groove.timeline;
    let majors: Vec<&TimedMove> = performed_majors(timeline).map(|(_, m)| m).collect();
    assert!(majors.len() > 40, "{name}: {} moves", majors.len());
    let grid = settings.compile.start_grid(&beats);
    let interval_ends: Vec<f64> =
        plan.intervals.iter().filter_map(|i| i.end).map(|e| beats.seconds_at(grid.place(e, None).0)).collect();
    for m in &majors {
        let part = match &m.part {
            Some(PartRef::Control(p)) => p.as_str(),
            other => panic!("{other:?}"),
        };
        let attribute = attribute_of(&plan, &settings.compile.start_grid(&beats), m.start, part).unwrap();
        match attribute {
            MusicAttribute::StrongBeat | MusicAttribute::WeakBeat => {
                let beat: &Beat = beats
                    .beats
                    .iter()
                    .min_by(|a, b| (a.time - m.start).abs().total_cmp(&(b.time - m.start).abs()))
                    .unwrap();
                assert!((beat.time - m.start).abs() < 1e-3, "{name}: {} at {}", m.name, m.start);
                assert_eq!(
                    beat.strong,
                    attribute == MusicAttribute::StrongBeat,
                    "{name}: {} on {part} at {}",
                    m.name,
                    m.start
                );
            }
            MusicAttribute::LoudDynamics => assert!(beats.dynamics.loudest.iter().any(|&p| (p - m.start).abs() < 1e-3)),
            MusicAttribute::SoftDynamics => assert!(beats.dynamics.softest.iter().any(|&p| (p - m.start).abs() < 1e-3)),
        }
        // One beat interval, or two for the two-beat moves (one where its interval ends a beat on).
        let beats_long = m.end_beat - m.start_beat;
        let two = matches!(m.name.as_str(), "BEND" | "DRUM" | "HEADBOB" | "TAP" | "UPDOWN");
        let at_interval_end = interval_ends.iter().any(|&e| (e - m.end).abs() < 1e-6);
        let long = if two && !(at_interval_end && beats_long < 1.5) { 2.0 } else { 1.0 };
        assert!((beats_long - long).abs() < 1e-6, "{} {beats_long}", m.name);
        // Its part's layer starts moving on the beat.
        let layer = timeline.tracks.offsets.layers.iter().find(|l| l.name == part).unwrap();
        assert!(layer.track.motions.iter().any(|s| (s.start - m.start).abs() < 1e-9));
    }
    // At 1 kHz: no body part does two moves at once.
    let end = timeline.end();
    let mut t = 0.0;
    while t < end {
        let mut active: Vec<&str> = majors
            .iter()
            .filter(|m| m.start <= t && t < m.end)
            .filter_map(|m| match &m.part {
                Some(PartRef::Control(p)) => Some(p.as_str()),
                _ => None,
            })
            .collect();
        let n = active.len();
        active.sort_unstable();
        active.dedup();
        assert_eq!(active.len(), n, "{name}: a part does two moves at {t}");
        t += STEP;
    }
    // And no control jumps anywhere.
    let (step, at) = largest_step(timeline, 0.0, end);
    assert!(step < 0.01, "{name}: a control jumps by {step} at {at}");
}

#[test]
fn figure_4_1_moves_land_on_their_beats() {
    check_figure("fig4_1.groove");
    // The first interval: the left ear bobs on strong beats, the right on weak ones, in turn.
    let plan = plan("fig4_1.groove", &fixture("fig4_1.groove"));
    let (groove, _) = compile(&plan, &song(80.0), &GrooveSettings::default());
    let ears: Vec<&str> = performed_majors(&groove.timeline)
        .map(|(_, m)| m)
        .filter(|m| m.name == "HEADBOB")
        .map(|m| match &m.part {
            Some(PartRef::Control(p)) => p.as_str(),
            _ => "",
        })
        .collect();
    assert!(ears.len() > 10);
    assert!(ears.windows(2).all(|w| w[0] != w[1]), "{ears:?}");
}

#[test]
fn figure_4_2_moves_land_on_their_beats() {
    check_figure("fig4_2.groove");
}

fn one_line(text: &str) -> GroovePlan {
    plan("test.groove", text)
}

#[test]
fn throw_leaves_and_returns_to_the_hand_peaks_at_its_height_and_spins() {
    for level in [1, 3, 5] {
        let mut beats = BeatMap::constant_tempo(100.0, 4.0, 0.0, 4);
        beats.dynamics = crate::analysis::Dynamics::constant(level, 4.0);
        let plan = one_line("START 1 STRONG_BEAT THROW: LeftArmCtrl, leftDrumStickGroup;");
        let (groove, warnings) = compile(&plan, &beats, &GrooveSettings::default());
        assert!(warnings.is_empty(), "{warnings:?}");
        let index = groove.scene.find("leftDrumStickGroup").unwrap();
        let flights = &groove.scene.objects[index].flights;
        assert_eq!(flights.len(), 3, "one throw per strong beat that fits");
        let grip = groove.scene.grip;
        let dims = groove.timeline.dims;
        for f in flights {
            let (start, end) = (f.flight.start, f.flight.end);
            for t in [start, end] {
                let c = groove.timeline.sample(t);
                let object = groove.scene.pose(index, t, &c);
                assert!(object.position.distance(grip.hand(&c, Side::Left)) < 1e-3, "level {level} at {t}");
            }
            let expected = 0.35 * dims.leg * f32::from(level) / 3.0;
            let (mut peak, mut turned) = (0.0_f32, 0.0_f32);
            let mut prev = groove.scene.pose(index, start, &groove.timeline.sample(start));
            let mut t = start + STEP;
            while t <= end + 1e-9 {
                let pose = groove.scene.pose(index, t, &groove.timeline.sample(t));
                let base = f.release.lerp(f.catch, f.flight.progress(t));
                peak = peak.max(pose.position.y - base.y);
                if pose.in_flight || prev.in_flight {
                    turned += prev.rotation.angle_between(pose.rotation);
                }
                prev = pose;
                t += STEP;
            }
            assert!((peak - expected).abs() < 0.01 * expected, "level {level}: peak {peak} vs {expected}");
            let turns = turned / std::f32::consts::TAU;
            assert!((1.0 - 1e-3..=2.0 + 1e-3).contains(&turns), "level {level}: {turns} turns");
        }
        // Before and after the flights the sticks are in the hand.
        let c = groove.timeline.sample(3.9);
        assert!(groove.sample_objects(3.9)[index].position.distance(grip.hand(&c, Side::Left)) < 1e-6);
    }
}

/// Compiles a drumming script and checks every hit: the stick tip on the drum's surface at
/// the hit beat (±2 mm), by the scene's geometry and by the solved rig.
fn check_drums(scene: SceneObjects, pairing: &str) -> GrooveTimeline {
    let beats = BeatMap::constant_tempo(120.0, 6.0, 0.0, 4);
    let text = format!("START 1 STRONG_BEAT DRUM: RightArmCtrl, DRUM: LeftArmCtrl; DRUM_NAME drum DRUM_TYPE {pairing}");
    let settings = GrooveSettings { scene: Some(scene.clone()), ..GrooveSettings::default() };
    let (groove, warnings) = compile(&one_line(&text), &beats, &settings);
    assert!(warnings.is_empty(), "{warnings:?}");
    let drum = scene.drum("drum").unwrap();
    let rig = Rig::new(crate::motion::Skeleton::built_in(groove.timeline.dims));
    let grip = groove.scene.grip;
    let hits: Vec<&TimedMove> = groove.timeline.moves.iter().filter(|m| m.name == "TOWARDSDRUM").collect();
    assert!(hits.len() >= 4, "{} hits", hits.len());
    for hit in &hits {
        let side = if hit.part == Some(PartRef::Control("LeftArmCtrl".into())) { Side::Left } else { Side::Right };
        let c = groove.timeline.sample(hit.end);
        let tip = grip.stick_tip(&c, side);
        let target = drum.hit_point(side, Vec3::X);
        assert!(tip.distance(target) < 2e-3, "{side:?} at {}: {tip} vs {target}", hit.end);
        assert!((tip.y - drum.top.y).abs() < 2e-3);
        let wrist = rig.solve(&c).world(JointId::arm(side)[2]).translation;
        let rig_tip = wrist + c.upper_body.rotation() * grip.stick(side);
        assert!(rig_tip.distance(target) < 2e-3, "rig: {rig_tip} vs {target}");
        // Before the hit the stick is above the drum, not through it.
        let before = grip.stick_tip(&groove.timeline.sample(hit.end - 0.05), side);
        assert!(before.y > drum.top.y, "{side:?} at {}: {before} vs {}", hit.end, drum.top);
    }
    groove
}

#[test]
fn drum_sticks_hit_the_drum_in_reach_and_when_the_body_must_rise() {
    let dims = BodyDims::default();
    let standard = SceneObjects::standard(&dims, Vec3::ZERO, 0.0);
    let groove = check_drums(standard.clone(), "same");
    let rest = groove.timeline.sample(0.0).upper_body.position.y;
    let hit = groove.timeline.moves.iter().find(|m| m.name == "TOWARDSDRUM").unwrap();
    assert!((groove.timeline.sample(hit.end).upper_body.position.y - rest).abs() < 1e-6, "no rise needed");
    // A drum 95 cm higher: the body rises (about 5 cm) to reach it.
    let mut high = standard.clone();
    high.drums[0].top.y += 0.95;
    let groove = check_drums(high, "same");
    let hit = groove.timeline.moves.iter().find(|m| m.name == "TOWARDSDRUM").unwrap();
    let rise = groove.timeline.sample(hit.end).upper_body.position.y - rest;
    assert!(rise > 0.02, "rise {rise}");
    // Alternate drumming: the arms take turns.
    let groove = check_drums(standard, "alternate");
    let sides: Vec<_> = groove.timeline.moves.iter().filter(|m| m.name == "DRUM").map(|m| m.part.clone()).collect();
    assert!(sides.windows(2).all(|w| w[0] != w[1]), "{sides:?}");
}

#[test]
fn random_is_seeded_uses_every_candidate_and_one_move_per_run() {
    let text = "START 1 WEAK_BEAT RANDOM TAP: LeftFootCtrl, LIFT: RightArmCtrl, HEADBOB: HeadCtrl; START 200 STRONG_BEAT SWAY: UpperBody;";
    let plan = one_line(text);
    let beats = song(20.0);
    let at = |seed| compile(&plan, &beats, &GrooveSettings { seed, ..GrooveSettings::default() });
    let (a, _) = at(7);
    assert_eq!(a, at(7).0, "same seed, same dance");
    assert_eq!(a.seed, 7);
    let mut used = [false; 3];
    let mut different = false;
    for seed in 0..100 {
        let (g, warnings) = at(seed);
        assert!(warnings.iter().all(|w| w.message.starts_with("START 200 is 8.292 s")), "{warnings:?}");
        different |= g.timeline != a.timeline;
        assert_eq!(g.random.len(), 3);
        for pick in &g.random {
            used[pick.choice] = true;
            let inside: Vec<(&str, &Option<PartRef>)> = performed_majors(&g.timeline)
                .map(|(_, m)| m)
                .filter(|m| m.start >= pick.start - 1e-9 && m.start < pick.end - 1e-9 && m.name != "SWAY")
                .map(|m| (m.name.as_str(), &m.part))
                .collect();
            assert!(!inside.is_empty(), "seed {seed}: an empty run");
            let part = Some(PartRef::Control(pick.part.clone()));
            assert!(inside.iter().all(|&(n, p)| n == pick.name && *p == part), "seed {seed}: {inside:?} in {pick:?}");
        }
    }
    assert!(used.iter().all(|&u| u), "{used:?}");
    assert!(different, "other seeds give other dances");
}

#[test]
fn look_ahead_fills_free_frames_in_a_straight_line_without_jumps() {
    // Sways on strong beats only: a free beat between them, and the level (so the start
    // pose) changes from one to the next.
    let plan = one_line("START 1 STRONG_BEAT SWAY: UpperBody, LIFT: HeadCtrl; WEAK_BEAT BEND: LeftArmCtrl;");
    let beats = song(12.0);
    let (groove, warnings) = compile(&plan, &beats, &GrooveSettings::default());
    assert!(warnings.is_empty(), "{warnings:?}");
    let layer = groove.timeline.tracks.offsets.layers.iter().find(|l| l.name == "UpperBody").unwrap();
    let sways: Vec<&OffsetMotion> =
        layer.track.motions.iter().filter(|m| m.path == crate::motion::offset::Path::Ease).collect();
    let links: Vec<&OffsetMotion> =
        layer.track.motions.iter().filter(|m| m.path == crate::motion::offset::Path::Linear).collect();
    assert!(sways.len() > 5 && links.len() >= 2, "{} sways, {} links", sways.len(), links.len());
    for pair in sways.windows(2) {
        let (end, next) = (pair[0].eval(1.0), pair[1].from);
        match links.iter().find(|l| (l.start - pair[0].end).abs() < 1e-9) {
            // The level changed: a straight line over the whole gap to the next start pose.
            Some(link) => {
                assert!((link.end - pair[1].start).abs() < 1e-9);
                assert_eq!((link.from, link.to), (end, next));
            }
            // Same level: the part is already where the next sway starts.
            None => assert_eq!(end, next),
        }
    }
    let (step, at) = largest_step(&groove.timeline, 0.0, 12.0);
    assert!(step < 0.01, "a control jumps by {step} at {at}");
}

#[test]
fn updown_pairs_and_bad_input() {
    let beats = BeatMap::constant_tempo(120.0, 4.0, 0.0, 4);
    let plan = one_line("START 1 STRONG_BEAT UPDOWN: LeftArmCtrl, UPDOWN: RightArmCtrl; UPDOWNTYPE alternate");
    let (groove, _) = compile(&plan, &beats, &GrooveSettings::default());
    let c = groove.timeline.sample(0.5);
    let rest = Controls::relaxed_hand(Side::Left, &groove.timeline.dims).y;
    assert!(c.left_arm.hand.y > rest + 0.05 && c.right_arm.hand.y < rest - 0.05, "{c:?}");
    // An unknown part, a throw from a foot and a drum that is not there: warnings, no panic.
    let plan =
        one_line("START 1 STRONG_BEAT LIFT: Tail, THROW: LeftFootCtrl, stick; WEAK_BEAT DRUM: LeftArmCtrl, bongo;");
    let (groove, warnings) = compile(&plan, &beats, &GrooveSettings::default());
    assert!(warnings.len() >= 3, "{warnings:?}");
    assert!(groove.timeline.moves.iter().all(|m| !m.performed));
    // Jump on the body lifts the feet off the floor in the middle third.
    let plan = one_line("START 1 STRONG_BEAT JUMP: UpperBody;");
    let (groove, _) = compile(&plan, &beats, &GrooveSettings::default());
    assert!(groove.timeline.sample(0.25).left_leg.position.y > 0.05);
    assert!(groove.timeline.sample(0.05).upper_body.position.y < groove.timeline.sample(0.0).upper_body.position.y);
}

#[test]
fn every_major_primitive_on_every_control_stays_finite_and_smooth() {
    let beats = song(3.0);
    let parts = [
        "Locator",
        "UpperBody",
        "LeftFootCtrl",
        "RightGround",
        "LeftArmCtrl",
        "RightArmCtrl",
        "HeadCtrl",
        "LeftEarCtrl",
    ];
    for major in crate::choreo::primitives::hiphop::Major::ALL {
        for part in parts {
            let object = match major.name() {
                "DRUM" => ", drum",
                "THROWOBJECT" => ", rightDrumStickGroup",
                _ => "",
            };
            let text = format!("START 1 STRONG_BEAT {}: {part}{object}; WEAK_BEAT TWIST: Hips;", major.name());
            let (groove, warnings) = compile(&one_line(&text), &beats, &GrooveSettings::default());
            let arm = part.contains("Arm");
            if object.is_empty() || arm {
                assert!(warnings.is_empty(), "{text}: {warnings:?}");
            } else {
                assert!(!warnings.is_empty(), "{text}: needs an arm");
            }
            let (step, at) = largest_step(&groove.timeline, 0.0, 3.0);
            assert!(step.is_finite() && step < 0.01, "{text}: a control jumps by {step} at {at}");
            let poses = groove.sample_objects(1.3);
            assert!(poses.iter().all(|p| p.position.is_finite() && p.rotation.is_finite()), "{text}");
        }
    }
}

#[test]
fn a_move_keeps_the_level_of_its_start() {
    // The level jumps from 1 to 5 in the middle of the first beat interval (0.5 s).
    let mut beats = BeatMap::constant_tempo(120.0, 4.0, 0.0, 4);
    let d = &mut beats.dynamics;
    d.levels = (0..d.levels.len()).map(|i| if (i as f64) / d.rate < 0.25 { 1 } else { 5 }).collect();
    let plan = one_line("START 1 STRONG_BEAT LIFT: LeftArmCtrl;");
    let (groove, _) = compile(&plan, &beats, &GrooveSettings::default());
    let first = &groove.timeline.moves[0];
    assert_eq!(first.level, 1);
    let dims = groove.timeline.dims;
    let rest = Controls::relaxed_hand(Side::Left, &dims).y;
    let peak = groove.timeline.sample(0.25).left_arm.hand.y - rest;
    assert!((peak - 0.3 * dims.leg / 3.0).abs() < 1e-5, "peak {peak}");
    let second = groove.timeline.moves.iter().find(|m| m.start > 0.9).unwrap();
    assert_eq!(second.level, 5);
    let peak = groove.timeline.sample(second.start + 0.25).left_arm.hand.y - rest;
    assert!((peak - 0.3 * dims.leg * 5.0 / 3.0).abs() < 1e-5, "peak {peak}");
}
