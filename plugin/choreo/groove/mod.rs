//! The hip-hop compiler (thesis §4.3–4.4, SPEC §5.3): a resolved `.groove` mapping script
//! plus a beat map become one dancer's [`Timeline`] (the same type the Celtic compiler
//! makes, so sampling, the ECS and export work unchanged) and the motion of the scene's
//! objects.
//!
//! In every interval, each mapping's moves start where its musical attribute occurs: strong
//! beats, weak beats (by the beat map's labels), the loudest or the softest positions. A
//! move takes one beat interval, a two-beat move two (down on one beat, back on the next).
//! Distances scale with the dynamics level fixed at a move's start. Between two moves of a
//! part with free time between them, the part travels in a straight line to the next
//! move's start pose (the look-ahead); with none, the difference fades out over the next
//! move's first segment. RANDOM splits an interval's occurrences into random runs, one move
//! each, from a seed.

mod parts;
mod scene;
mod schedule;

#[cfg(test)]
mod tests;

use std::collections::{HashMap, HashSet};

use glam::Vec3;
use serde::{Deserialize, Serialize};

pub use parts::PartNames;
pub use scene::{
    DrumObject, Grip, HeldObject, ObjectKind, ObjectPose, ObjectTrack, SceneMotion, SceneObjects, ThrownFlight,
};
pub use schedule::{Occurrence, RandomPick, occurrences, random_runs};

use super::compile::standing_start;
use super::compile::{CompileSettings, Warning};
use super::foot_state::FootState;
use super::primitives::Tracks;
use super::primitives::hiphop::{Flight, GrooveRegistry, MoveRequest, Performance};
use super::timeline::{TimedMove, Timeline};
use crate::analysis::BeatMap;
use crate::motion::offset::{OffsetMotion, PoseOffset, swing};
use crate::motion::track::{FootKey, JumpMotion, JumpShape};
use crate::motion::{BodyDims, ControlId, Controls, Side};
use crate::script::{GrooveMove, GroovePlan, MusicAttribute, Pairing, PartRef};
use crate::synth::Noise;

/// How a mapping script is turned into a timeline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GrooveSettings {
    /// Frame rate of `START f`, dynamics on/off and the constant level, leg length, where
    /// the dancer stands and faces (the Celtic-only fields are not used).
    pub compile: CompileSettings,
    /// RANDOM's seed: the same seed gives the same dance, another seed another one.
    pub seed: u64,
    /// The scene's drums and held objects; `None`: [`SceneObjects::standard`].
    pub scene: Option<SceneObjects>,
    /// Which control each body-part name moves.
    pub parts: PartNames,
}

impl Default for GrooveSettings {
    fn default() -> Self {
        Self { compile: CompileSettings::default(), seed: 1, scene: None, parts: PartNames::default() }
    }
}

/// A compiled mapping script.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GrooveTimeline {
    /// The dancer's moves and control tracks, as the Celtic compiler makes them.
    pub timeline: Timeline,
    /// The scene objects (drums, drumsticks) and their throws.
    pub scene: SceneMotion,
    /// The seed RANDOM used (report it to reproduce the dance).
    pub seed: u64,
    /// What every RANDOM run picked.
    pub random: Vec<RandomPick>,
}

impl GrooveTimeline {
    /// Every scene object's pose at `t` (in [`SceneMotion::objects`] order).
    pub fn sample_objects(&self, t: f64) -> Vec<ObjectPose> {
        let mut out = Vec::with_capacity(self.scene.objects.len());
        self.scene.sample_into(t, &self.timeline.sample(t), &mut out);
        out
    }
}

/// A move waiting to be laid down.
struct Pending<'a> {
    start: f64,
    mid: f64,
    end: f64,
    /// The interval's start: a part's first move looks ahead from there.
    interval_start: f64,
    interval: usize,
    attribute: MusicAttribute,
    inverted: bool,
    /// Interval, mapping and move index: the script's order, for moves starting together.
    order: (usize, usize, usize),
    mv: &'a GrooveMove,
}

/// Compiles a mapping script against a beat map. Never panics: what cannot be done is
/// skipped with a warning (unknown body part, a part asked to do two moves at once, a
/// throw from a foot, an unknown drum…).
pub fn compile_groove(
    plan: &GroovePlan,
    beats: &BeatMap,
    registry: &GrooveRegistry,
    settings: &GrooveSettings,
) -> (GrooveTimeline, Vec<Warning>) {
    let cs = &settings.compile;
    let dims = BodyDims::from_leg_length(cs.leg_length);
    let position = if cs.position.is_finite() { Vec3::new(cs.position.x, 0.0, cs.position.z) } else { Vec3::ZERO };
    let facing = if cs.facing.is_finite() { cs.facing } else { 0.0 };
    let (state, tracks) = stance(&dims, position, facing, cs);
    let scene_objects = settings.scene.clone().unwrap_or_else(|| SceneObjects::standard(&dims, position, facing));
    let scene = SceneMotion::new(&scene_objects, &dims);
    let mut compiler = Compiler {
        beats,
        registry,
        settings,
        dims,
        left: Vec3::new(facing.cos(), 0.0, -facing.sin()),
        scene_objects,
        scene,
        // Mirrored when sampled, like a Celtic dance; the props follow the hands as sampled.
        timeline: Timeline { moves: Vec::new(), initial: state, dims, tracks, mirrored: cs.mirror },
        busy: HashMap::new(),
        sway_side: HashMap::new(),
        object_busy: HashMap::new(),
        flights: Vec::new(),
        warned: HashSet::new(),
        warnings: Vec::new(),
    };
    let mut random = Vec::new();
    let bounds = compiler.interval_bounds(plan);
    let mut pending = compiler.schedule(plan, &bounds, &mut random);
    pending.sort_by(|a, b| a.start.total_cmp(&b.start).then(a.order.cmp(&b.order)));
    let mut i = 0;
    while i < pending.len() {
        let group_end = i + pending[i..].iter().take_while(|p| p.start - pending[i].start < 1e-9).count();
        compiler.lay_group(&pending[i..group_end]);
        i = group_end;
    }
    compiler.finish_flights();
    let Compiler { mut timeline, scene, mut warnings, .. } = compiler;
    sort_moves(&mut timeline.moves);
    warnings.sort_by(|a, b| a.beat.total_cmp(&b.beat));
    (GrooveTimeline { timeline, scene, seed: settings.seed, random }, warnings)
}

/// The hip-hop stance: feet side by side under the hips, toes forward.
fn stance(dims: &BodyDims, position: Vec3, facing: f32, cs: &CompileSettings) -> (FootState, Tracks) {
    let standing = Controls::standing(dims, 0.0);
    let turn = glam::Quat::from_rotation_y(facing);
    let keys = Side::BOTH.map(|side| {
        let mut control = *standing.foot(side);
        control.position = position + turn * control.position;
        control.yaw += facing;
        FootKey { control, base: control.position - control.forward() * dims.ball_forward }
    });
    standing_start(keys, cs.front, cs.constant_level, facing)
}

/// Sorts moves by start (stably) and keeps each `main` pointing at its major move.
fn sort_moves(moves: &mut Vec<TimedMove>) {
    let mut order: Vec<usize> = (0..moves.len()).collect();
    order.sort_by(|&a, &b| moves[a].start.total_cmp(&moves[b].start));
    let mut new_index = vec![0; moves.len()];
    for (new, &old) in order.iter().enumerate() {
        new_index[old] = new;
    }
    let mut sorted: Vec<TimedMove> = order.iter().map(|&old| moves[old].clone()).collect();
    for m in &mut sorted {
        m.main = new_index.get(m.main).copied().unwrap_or(m.main);
    }
    *moves = sorted;
}

/// A throw waiting for the finished timeline to know where the hand is at its ends.
struct PendingFlight {
    object: usize,
    side: Side,
    flight: Flight,
}

struct Compiler<'a> {
    beats: &'a BeatMap,
    registry: &'a GrooveRegistry,
    settings: &'a GrooveSettings,
    dims: BodyDims,
    /// The dancer's left on the floor.
    left: Vec3,
    scene_objects: SceneObjects,
    scene: SceneMotion,
    timeline: Timeline,
    /// When each part (layer name, lower case) is free again.
    busy: HashMap<String, f64>,
    /// The side each part's next Sway goes to.
    sway_side: HashMap<String, f32>,
    /// When each thrown object is back in a hand.
    object_busy: HashMap<usize, f64>,
    flights: Vec<PendingFlight>,
    /// Warnings given once per key.
    warned: HashSet<String>,
    warnings: Vec<Warning>,
}

impl<'a> Compiler<'a> {
    /// `t` seconds moved `OFFSET` beats later (a canon voice), on the song's beat grid.
    fn offset(&self, t: f64) -> f64 {
        let beats = self.settings.compile.offset_beats;
        if beats.is_finite() && beats != 0.0 { self.beats.seconds_at(self.beats.beat_at(t) + beats) } else { t }
    }

    /// Each interval's start and end in song seconds: its START placed on the beat map (a
    /// frame off the grid warned about and snapped as for Celtic dances), to the next START
    /// or the song's end.
    fn interval_bounds(&mut self, plan: &GroovePlan) -> Vec<(f64, f64)> {
        let grid = self.settings.compile.start_grid(self.beats);
        let seconds = |beat: f64| self.beats.seconds_at(beat);
        let mut bounds = Vec::with_capacity(plan.intervals.len());
        for interval in &plan.intervals {
            let (from, warning) = grid.place(interval.start, Some(&interval.origin));
            if let Some(d) = warning {
                self.warnings.push(Warning { message: d.message.clone(), origin: vec![d.location()], beat: from });
            }
            let from = seconds(from);
            let to = interval.end.map_or(self.beats.duration, |end| seconds(grid.place(end, None).0));
            bounds.push((from, to.max(from)));
        }
        bounds
    }

    /// Adds a warning; one with a key is given only the first time (a mapping that fails
    /// fails on every beat of its interval).
    fn warn(&mut self, once: Option<String>, message: String, mv: &GrooveMove, start: f64) {
        if let Some(key) = once
            && !self.warned.insert(key)
        {
            return;
        }
        let beat = self.beats.beat_at(start);
        self.warnings.push(Warning { message, origin: vec![mv.origin.clone()], beat });
    }

    /// Every move of every interval at the moments its attribute occurs.
    fn schedule(&self, plan: &'a GroovePlan, bounds: &[(f64, f64)], random: &mut Vec<RandomPick>) -> Vec<Pending<'a>> {
        let mut out = Vec::new();
        for (i, (interval, &(written_from, written_to))) in plan.intervals.iter().zip(bounds).enumerate() {
            let (from, to) = (self.offset(written_from), self.offset(written_to));
            for (j, mapping) in interval.mappings.iter().enumerate() {
                // Where the music has the attribute, `OFFSET` beats later for a canon voice.
                let occ: Vec<Occurrence> = occurrences(mapping.attribute, self.beats, written_from, written_to)
                    .into_iter()
                    .map(|o| Occurrence {
                        start: self.offset(o.start),
                        next: self.offset(o.next),
                        mid: self.offset(o.mid),
                        after: self.offset(o.after),
                    })
                    .collect();
                let mut push = |o: &Occurrence, m: usize, inverted: bool| {
                    let mv = &mapping.moves[m];
                    let two = self.registry.get(&mv.name).is_some_and(|p| p.two_beats());
                    let (mid, end) = match two {
                        true if o.after <= to + 1e-6 => (o.mid, o.after),
                        // The interval ends a beat on: the two-beat move is danced within that beat.
                        true => ((o.start + o.next) / 2.0, o.next),
                        false => (o.next, o.next),
                    };
                    // A move is placed only where it ends inside its interval.
                    if end <= to + 1e-6 {
                        let (start, attribute, order) = (o.start, mapping.attribute, (i, j, m));
                        out.push(Pending {
                            start,
                            mid,
                            end,
                            interval_start: from,
                            interval: i,
                            attribute,
                            inverted,
                            order,
                            mv,
                        });
                    }
                };
                if mapping.random {
                    // Only occurrences where any candidate fits, so every run performs its move.
                    let longest =
                        mapping.moves.iter().any(|mv| self.registry.get(&mv.name).is_some_and(|p| p.two_beats()));
                    let occ: Vec<Occurrence> =
                        occ.iter().copied().filter(|o| if longest { o.after } else { o.next } <= to + 1e-6).collect();
                    let mut noise = Noise::new(self.settings.seed ^ ((i as u64) << 40) ^ ((j as u64) << 20));
                    let runs = random_runs(occ.len(), mapping.moves.len(), &mut noise);
                    for (r, &(a, b, choice)) in runs.iter().enumerate() {
                        for o in &occ[a..b] {
                            push(o, choice, false);
                        }
                        let mv = &mapping.moves[choice];
                        random.push(RandomPick {
                            interval: i,
                            attribute: mapping.attribute,
                            start: if r == 0 { from } else { occ[a].start },
                            end: if r + 1 == runs.len() { to } else { occ[b].start },
                            choice,
                            name: mv.name.clone(),
                            part: mv.part.clone(),
                        });
                    }
                    continue;
                }
                let rank = |name: &str, m: usize| mapping.moves[..m].iter().filter(|x| x.name == name).count();
                let count = |name: &str| mapping.moves.iter().filter(|x| x.name == name).count();
                let (drums, alternate_drums) = (count("DRUM"), interval.drum_type == Some(Pairing::Alternate));
                let alternate_updown = interval.updown_type == Some(Pairing::Alternate);
                for (k, o) in occ.iter().enumerate() {
                    for (m, mv) in mapping.moves.iter().enumerate() {
                        // DRUM_TYPE alternate: the drumming arms take turns, one per occurrence.
                        if mv.name == "DRUM" && alternate_drums && drums > 1 && k % drums != rank("DRUM", m) {
                            continue;
                        }
                        // UPDOWNTYPE alternate: every second UPDOWN part moves in opposition.
                        let inverted = mv.name == "UPDOWN" && alternate_updown && rank("UPDOWN", m) % 2 == 1;
                        push(o, m, inverted);
                    }
                }
            }
        }
        out
    }

    /// Lays down the moves starting together: first those that are not drumming, then the
    /// drum hits, aimed with the body where the others put it.
    fn lay_group(&mut self, group: &[Pending<'_>]) {
        let hits = |p: &&Pending<'_>| self.registry.get(&p.mv.name).is_some_and(|m| m.hits_drum());
        let (drums, others): (Vec<&Pending<'_>>, Vec<&Pending<'_>>) = group.iter().partition(hits);
        for p in others {
            self.lay(p, None);
        }
        if !drums.is_empty() {
            self.lay_drums(&drums);
        }
    }

    /// The drum hits of one moment: raise (or lower) the body where a stick cannot reach,
    /// then aim every stick at its side of the drum.
    fn lay_drums(&mut self, drums: &[&Pending<'_>]) {
        let mut aims: Vec<(&Pending<'_>, Side, Vec3)> = Vec::new();
        for &p in drums {
            let arm = match self.settings.parts.control(&p.mv.part) {
                Some(ControlId::LeftArm) => Side::Left,
                Some(ControlId::RightArm) => Side::Right,
                _ => {
                    self.lay(p, None);
                    continue;
                }
            };
            let name = p.mv.object.clone().unwrap_or_default();
            let Some(drum) = self.scene_objects.drum(&name).cloned() else {
                let msg = format!("DRUM: there is no drum `{name}` in the scene; the move is skipped");
                self.warn(Some(format!("drum {name}")), msg, p.mv, p.start);
                self.lay(p, None);
                continue;
            };
            aims.push((p, arm, drum.hit_point(arm, self.left)));
        }
        let Some(&(first, ..)) = aims.first() else { return };
        let (start, mid, end) = (first.start, first.mid, first.end);
        let grip = self.scene.grip;
        let before = self.timeline.sample(mid);
        let mut rise = 0.0_f32;
        for &(p, side, point) in &aims {
            let (r, reachable) = grip.rise_to_reach(&before, side, point);
            if !reachable {
                let msg = format!("DRUM: {} cannot reach the drum even rising; it reaches as far as it can", p.mv.part);
                self.warn(Some(format!("reach {}", p.mv.part)), msg, p.mv, p.start);
            }
            if r.abs() > rise.abs() {
                rise = r;
            }
        }
        if rise != 0.0 {
            let layer = self.timeline.tracks.offsets.layer_mut("drum rise", ControlId::UpperBody);
            let from = layer.track.value(start);
            let raised = PoseOffset::moved(Vec3::Y * rise);
            layer.track.push(OffsetMotion::ease(start, mid, from, raised));
            layer.track.push(OffsetMotion::ease(mid, end, raised, PoseOffset::ZERO));
        }
        let body = self.timeline.sample(mid);
        for (p, side, point) in aims {
            let target = grip.aim(&body, side, point);
            let arm = if side == Side::Left { ControlId::LeftArm } else { ControlId::RightArm };
            let others = self
                .timeline
                .tracks
                .offsets
                .layers
                .iter()
                .filter(|l| l.control == arm && !l.name.eq_ignore_ascii_case(&p.mv.part))
                .fold(PoseOffset::ZERO, |sum, l| sum + l.track.value(mid));
            let relaxed = Controls::relaxed_hand(side, &self.dims);
            let hit = target - swing(others) * relaxed - others.translation;
            self.lay(p, Some(PoseOffset::moved(hit)));
        }
    }

    /// Lays down one move on its part's layer and records it.
    fn lay(&mut self, p: &Pending<'_>, drum_hit: Option<PoseOffset>) {
        let mv = p.mv;
        let key = mv.part.to_ascii_lowercase();
        let level = {
            let cs = &self.settings.compile;
            if cs.dynamics { self.beats.dynamics.level_at(p.start) } else { cs.constant_level }.clamp(1, 5)
        };
        let Some(control) = self.settings.parts.control(&mv.part) else {
            let msg = format!("{}: no control is named `{}`; its moves are skipped", mv.name, mv.part);
            self.warn(Some(format!("part {key}")), msg, mv, p.start);
            return self.record(p, None, level, false, &[]);
        };
        let Some(motion) = self.registry.get(&mv.name) else {
            let msg = format!("{}: no motion is registered for this primitive; it is skipped", mv.name);
            self.warn(Some(format!("prim {}", mv.name)), msg, mv, p.start);
            return self.record(p, Some(control), level, false, &[]);
        };
        if self.busy.get(&key).is_some_and(|&until| until > p.start + 1e-9) {
            let msg = format!(
                "{} on {}: {} is still busy with its previous move; such overlapping moves are skipped",
                mv.name,
                p.attribute.keyword(),
                mv.part
            );
            self.warn(Some(format!("busy {} {key} {:?}", p.interval, p.attribute)), msg, mv, p.start);
            return;
        }
        let sway_to = *self.sway_side.get(&key).unwrap_or(&1.0);
        let request = MoveRequest {
            control,
            start: p.start,
            mid: p.mid,
            end: p.end,
            level,
            dims: &self.dims,
            inverted: p.inverted,
            sway_to,
            drum_hit,
        };
        let performance = match motion.perform(&request) {
            Ok(performance) => performance,
            Err(why) => {
                let once = format!("fail {} {key} {}", p.interval, mv.name);
                self.warn(Some(once), format!("{} on {} {why}; it is skipped", mv.name, mv.part), mv, p.start);
                return self.record(p, Some(control), level, false, &[]);
            }
        };
        if mv.name == "SWAY" {
            self.sway_side.insert(key.clone(), -sway_to);
        }
        self.busy.insert(key.clone(), p.end);
        self.push_segments(p, control, &performance);
        if let Some((height, dip)) = performance.body_jump {
            if self.timeline.tracks.jumps.busy_until() > p.start + 1e-9 {
                let msg = format!("JUMP on {}: the body is still in the air from another jump", mv.part);
                self.warn(Some(format!("jump {} {key}", p.interval)), msg, mv, p.start);
            } else {
                self.timeline.tracks.jumps.push(JumpMotion {
                    start: p.start,
                    end: p.end,
                    height,
                    dip,
                    shape: JumpShape::Thesis,
                });
            }
        }
        if let Some(flight) = performance.flight {
            self.throw(p, control, flight);
        }
        // Consecutive segments of one minor primitive are one minor move.
        let mut minors: Vec<(&'static str, f64, f64)> = Vec::new();
        for s in &performance.segments {
            match (s.minor, minors.last_mut()) {
                (Some(name), Some(last)) if last.0 == name && (last.2 - s.motion.start).abs() < 1e-9 => {
                    last.2 = s.motion.end
                }
                (Some(name), _) => minors.push((name, s.motion.start, s.motion.end)),
                (None, _) => {}
            }
        }
        self.record(p, Some(control), level, true, &minors);
    }

    /// Appends a performance to its layer: a straight-line look-ahead to its start pose
    /// when the part has free time before it, else a blend from where the part is.
    fn push_segments(&mut self, p: &Pending<'_>, control: ControlId, performance: &Performance) {
        let layer = self.timeline.tracks.offsets.layer_mut(&p.mv.part, control);
        let track = &mut layer.track;
        let Some(first) = performance.segments.first() else { return };
        let look_from = if track.motions.is_empty() { p.interval_start } else { track.busy_until() };
        let now = track.value(p.start);
        let mut first = first.motion;
        if p.start - look_from > 1e-6 {
            let was = track.value(look_from);
            if was != first.from {
                track.push(OffsetMotion::linear(look_from, p.start, was, first.from));
            }
        } else if now != first.from {
            first.blend = now - first.from;
        }
        track.push(first);
        for s in &performance.segments[1..] {
            track.push(s.motion);
        }
    }

    /// A ThrowObject's flight, unless its object is still in the air.
    fn throw(&mut self, p: &Pending<'_>, control: ControlId, flight: Flight) {
        let side = if control == ControlId::LeftArm { Side::Left } else { Side::Right };
        let name = p.mv.object.clone().unwrap_or_default();
        let Some(object) = self.scene.held_index(&name, side) else {
            let msg = format!("THROW: `{name}` is a drum, not an object a hand can throw");
            return self.warn(Some(format!("throw {name}")), msg, p.mv, p.start);
        };
        if self.object_busy.get(&object).is_some_and(|&until| until > flight.start + 1e-9) {
            let msg = format!("THROW: `{name}` is still in the air; this throw goes without it");
            return self.warn(Some(format!("airborne {} {name}", p.interval)), msg, p.mv, p.start);
        }
        self.object_busy.insert(object, flight.end);
        self.flights.push(PendingFlight { object, side, flight });
    }

    /// Fixes where each flight leaves and meets the hand, now that the body's motion is known.
    fn finish_flights(&mut self) {
        let grip = self.scene.grip;
        for f in std::mem::take(&mut self.flights) {
            let at_release = self.timeline.sample(f.flight.start);
            let at_catch = self.timeline.sample(f.flight.end);
            self.scene.objects[f.object].flights.push(ThrownFlight {
                flight: f.flight,
                side: f.side,
                release: grip.hand(&at_release, f.side),
                catch: grip.hand(&at_catch, f.side),
                release_rotation: grip.held_rotation(&at_release, f.side),
                spin_axis: at_release.upper_body.rotation() * Vec3::X,
            });
        }
        for o in &mut self.scene.objects {
            o.flights.sort_by(|a, b| a.flight.start.total_cmp(&b.flight.start));
        }
    }

    /// Records a move (and its minor pieces) in the timeline's move list.
    fn record(
        &mut self,
        p: &Pending<'_>,
        control: Option<ControlId>,
        level: u8,
        performed: bool,
        minors: &[(&str, f64, f64)],
    ) {
        let leg = match control {
            Some(ControlId::LeftLeg) => Some(Side::Left),
            Some(ControlId::RightLeg) => Some(Side::Right),
            _ => None,
        };
        let state = self.timeline.initial;
        let main = self.timeline.moves.len();
        let beats = self.beats;
        let timed = |name: &str, start: f64, end: f64| TimedMove {
            name: name.to_string(),
            part: Some(PartRef::Control(p.mv.part.clone())),
            leg,
            slot_start_beat: beats.beat_at(start),
            slot_end_beat: beats.beat_at(end),
            start_beat: beats.beat_at(start),
            end_beat: beats.beat_at(end),
            slot_start: start,
            slot_end: end,
            start,
            end,
            level,
            turn: None,
            main,
            performed,
            before: state,
            after: state,
            origin: vec![p.mv.origin.clone()],
        };
        let major = timed(&p.mv.name, p.start, p.end);
        self.timeline.moves.push(major);
        for &(name, start, end) in minors {
            let minor = timed(name, start, end);
            self.timeline.moves.push(minor);
        }
    }
}
