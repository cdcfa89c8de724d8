//! The choreography compiler: a resolved dance plan plus a beat map become one dancer's
//! timeline. Moves are laid down in start order; each primitive's motion code reads the
//! foot state at its start, so a move starts from wherever the previous one left the
//! controls, and the Celtic constraints are checked against the foot in front.

use std::collections::HashMap;

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::foot_state::{FootState, PlantedFoot};
use super::primitives::{LegRule, MoveContext, PrimitiveRegistry, Tracks, celtic};
use super::timeline::{TimedMove, Timeline};
use crate::analysis::BeatMap;
use crate::motion::track::{FootKey, Track};
use crate::motion::{BodyDims, ControlId, FootControl, Side};
use crate::script::{self, DancePlan, PartRef, PlannedMove, SourceLocation, StartGrid};

/// How a plan is turned into a timeline.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CompileSettings {
    /// Frame rate of `START f` frames (frame 1 is time 0).
    pub fps: f64,
    /// Scale distances with the music's dynamics (`DYNAMICS: on`); off uses `constant_level`.
    pub dynamics: bool,
    /// The level (1..=5) used when dynamics are off.
    pub constant_level: u8,
    /// The dancer's leg length, metres: every distance scales with it.
    pub leg_length: f32,
    /// The foot in front at the start.
    pub front: Side,
    /// Where the dancer stands at the start (the point between the feet) and its facing.
    pub position: Vec3,
    /// The dancer's facing at the start: yaw about +Y in radians, 0 faces +Z, positive turns left.
    pub facing: f32,
    /// The whole dance starts this many beats later (`OFFSET:` in a master script).
    pub offset_beats: f64,
    /// Move `START f` frames onto the song's nearest beat (a frame further than 1/16 beat
    /// from it is warned about either way). Off keeps the thesis's exact frames.
    pub snap_starts: bool,
    /// The dance seen in a mirror (`MIRROR: on` in a master script): the timeline's samples
    /// have left and right swapped ([`Controls::mirrored`](crate::motion::Controls::mirrored)).
    pub mirror: bool,
}

impl CompileSettings {
    /// Where this compile puts START points: on `beats`, at `fps`.
    pub fn start_grid<'a>(&self, beats: &'a BeatMap) -> StartGrid<'a> {
        StartGrid { map: beats, fps: self.fps, snap: self.snap_starts, warn: true }
    }
}

impl Default for CompileSettings {
    fn default() -> Self {
        Self {
            fps: 24.0,
            dynamics: true,
            constant_level: 3,
            leg_length: crate::motion::DEFAULT_LEG_LENGTH,
            front: Side::Right,
            position: Vec3::ZERO,
            facing: 0.0,
            offset_beats: 0.0,
            snap_starts: true,
            mirror: false,
        }
    }
}

/// Something the compiler did not do as written, with where it was written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// The warning in one line (a foot rule broken, a START off the beat grid, a span standing still).
    pub message: String,
    /// The move's origin (script line first, then routine lines), empty if unknown.
    pub origin: Vec<SourceLocation>,
    /// When, in song beats.
    pub beat: f64,
}

/// A move waiting to be laid down, with its absolute beats.
struct Pending<'a> {
    planned: &'a PlannedMove,
    segment: usize,
    index: usize,
    slot: (f64, f64),
    motion: (f64, f64),
    carries_body: bool,
}

/// Compiles one dance. Segments without `START` follow the previous segment (the first
/// starts at time 0, i.e. frame 1); a `START` segment that begins before the previous
/// one ended drops that segment's moves whose slots had not begun (moves already under
/// way finish unless a new move takes over their control).
pub fn compile(
    plan: &DancePlan,
    beats: &BeatMap,
    registry: &PrimitiveRegistry,
    settings: &CompileSettings,
) -> (Timeline, Vec<Warning>) {
    let mut warnings = Vec::new();
    let mut pending = place_segments(plan, beats, registry, settings, &mut warnings);
    pending.sort_by(|a, b| {
        a.motion
            .0
            .total_cmp(&b.motion.0)
            .then(b.carries_body.cmp(&a.carries_body))
            .then(a.segment.cmp(&b.segment))
            .then(a.index.cmp(&b.index))
    });

    let dims = BodyDims::from_leg_length(settings.leg_length);
    let (initial, mut tracks) = initial_state(settings, &dims);
    let mut state = initial;
    let mut moves = Vec::with_capacity(pending.len());
    let mut position_of = HashMap::with_capacity(pending.len());
    for (i, p) in pending.iter().enumerate() {
        position_of.insert((p.segment, p.index), i);
    }
    for p in &pending {
        let seconds = |beat: f64| beats.seconds_at(beat);
        let (start, end) = (seconds(p.motion.0), seconds(p.motion.1));
        let level =
            if settings.dynamics { beats.dynamics.level_at(start) } else { settings.constant_level }.clamp(1, 5);
        state.level = level;
        let before = state;
        let name = p.planned.name.as_str();
        let mut warn = |message: String| {
            warnings.push(Warning { message, origin: p.planned.origin.clone(), beat: p.motion.0 });
        };
        let mut leg = None;
        let mut used_level = level;
        let performed = match registry.get(name) {
            None => {
                warn(format!("{name}: no motion is registered for this primitive; it is skipped (its slot is kept)"));
                false
            }
            Some(motion) => match resolve_leg(name, p.planned.part.as_ref(), motion.legs(), &state) {
                Err(message) => {
                    warn(message);
                    false
                }
                Ok(resolved) => {
                    leg = resolved;
                    let mut ctx = MoveContext {
                        start,
                        end: end.max(start),
                        leg: resolved,
                        level,
                        turn: p.planned.turn,
                        dims: &dims,
                        state: &mut state,
                        tracks: &mut tracks,
                    };
                    let result = motion.apply(&mut ctx);
                    used_level = ctx.level;
                    match result {
                        Ok(()) => true,
                        Err(why) => {
                            warn(format!("{name} {why}; it is skipped (its slot is kept)"));
                            false
                        }
                    }
                }
            },
        };
        settle_state(&mut state, &tracks, &dims);
        let main = position_of.get(&(p.segment, p.planned.main)).copied().unwrap_or(moves.len());
        moves.push(TimedMove {
            name: name.to_string(),
            part: p.planned.part.clone(),
            leg,
            slot_start_beat: p.slot.0,
            slot_end_beat: p.slot.1,
            start_beat: p.motion.0,
            end_beat: p.motion.1,
            slot_start: seconds(p.slot.0),
            slot_end: seconds(p.slot.1),
            start,
            end,
            level: used_level,
            turn: p.planned.turn,
            main,
            performed,
            before,
            after: state,
            origin: p.planned.origin.clone(),
        });
    }
    warnings.sort_by(|a, b| a.beat.total_cmp(&b.beat));
    (Timeline { moves, initial, dims, tracks, mirrored: settings.mirror }, warnings)
}

/// Places every segment on the beat grid and collects its moves in absolute beats.
fn place_segments<'a>(
    plan: &'a DancePlan,
    beats: &BeatMap,
    registry: &PrimitiveRegistry,
    settings: &CompileSettings,
    warnings: &mut Vec<Warning>,
) -> Vec<Pending<'a>> {
    let offset = if settings.offset_beats.is_finite() { settings.offset_beats } else { 0.0 };
    let (placed, diagnostics) = script::place_segments(plan, &settings.start_grid(beats));
    for d in diagnostics {
        // Each is about a START: it happens where that segment begins.
        let location = d.location();
        let segment = plan.segments.iter().position(|s| s.origin.as_ref() == Some(&location));
        let beat = segment.and_then(|i| placed.get(i)).map_or(0.0, |p| p.start) + offset;
        warnings.push(Warning { message: d.message, origin: vec![location], beat });
    }
    let mut pending: Vec<Pending<'a>> = Vec::new();
    for (segment, (seg, at)) in plan.segments.iter().zip(&placed).enumerate() {
        let start = at.start + offset;
        for (index, m) in seg.moves.iter().enumerate() {
            let values = [m.slot_start, m.slot_end, m.start, m.end];
            if values.iter().any(|v| !v.is_finite()) || m.end < m.start || m.slot_end < m.slot_start {
                warnings.push(Warning {
                    message: format!("{}: its timing is not valid; it is skipped", m.name),
                    origin: m.origin.clone(),
                    beat: start,
                });
                continue;
            }
            // A later START cut the segment: what had not begun by then is left out.
            if at.cut && at.start + m.slot_start >= at.end {
                continue;
            }
            let carries_body = registry.get(&m.name).is_some_and(|motion| motion.carries_body());
            pending.push(Pending {
                planned: m,
                segment,
                index,
                slot: (start + m.slot_start, start + m.slot_end),
                motion: (start + m.start, start + m.end),
                carries_body,
            });
        }
    }
    pending
}

/// Every span longer than a bar where the song has beats and the dancer of `timeline` no move
/// (an explicit WAIT is a move), as a warning located at the move before it (or after it, for
/// the song's opening). Not part of [`compile`]'s warnings: it says how a dance fits a song,
/// which only the caller knows `beats` to be.
pub fn idle_warnings(timeline: &Timeline, beats: &BeatMap) -> Vec<Warning> {
    let moves = &timeline.moves;
    let spans = script::idle_spans(moves.iter().map(|m| (m.slot_start_beat, m.slot_end_beat)), beats);
    spans
        .into_iter()
        .map(|span| {
            let near = span.neighbour(moves, |m| (m.slot_start_beat, m.slot_end_beat));
            Warning {
                message: format!("the dancer {}", span.describe(beats)),
                origin: near.map(|m| m.origin.clone()).unwrap_or_default(),
                beat: span.start,
            }
        })
        .collect()
}

/// The dancer standing in the Celtic position.
fn initial_state(settings: &CompileSettings, dims: &BodyDims) -> (FootState, Tracks) {
    let position = if settings.position.is_finite() { settings.position } else { Vec3::ZERO };
    let facing = if settings.facing.is_finite() { settings.facing } else { 0.0 };
    let feet = celtic::initial_feet(Vec3::new(position.x, 0.0, position.z), facing, settings.front, dims.leg);
    let keys = feet.map(|(base, yaw)| {
        let dir = Vec3::new(yaw.sin(), 0.0, yaw.cos());
        FootKey {
            control: FootControl { position: base + dir * dims.ball_forward, yaw, pitch: 0.0, knee_out: 0.0 },
            base,
        }
    });
    standing_start(keys, settings.front, settings.constant_level, facing)
}

/// The state and tracks of a dancer standing still on `keys` (feet `[left, right]`) before
/// its first move: shared by the Celtic and the groove compilers.
pub(crate) fn standing_start(keys: [FootKey; 2], front: Side, level: u8, facing: f32) -> (FootState, Tracks) {
    let state = FootState {
        front,
        planted: keys.map(|k| PlantedFoot { position: k.base, yaw: k.control.yaw }),
        airborne: [false; 2],
        level: level.clamp(1, 5),
        facing,
        lift_level: [None; 2],
        long_step_level: None,
        crosses_out: Default::default(),
        stance_centre: None,
    };
    let tracks = Tracks {
        feet: keys.map(Track::new),
        jumps: Track::new((0.0, 0.0)),
        facing: Track::new(facing),
        twist: Track::new(0.0),
        offsets: Default::default(),
    };
    (state, tracks)
}

/// Which leg a move is done with, checking the Celtic front/back constraints.
fn resolve_leg(name: &str, part: Option<&PartRef>, rule: LegRule, state: &FootState) -> Result<Option<Side>, String> {
    let named = match part {
        None => None,
        Some(PartRef::LeftLeg) => Some(Side::Left),
        Some(PartRef::RightLeg) => Some(Side::Right),
        Some(PartRef::FrontLeg) => Some(state.front),
        Some(PartRef::BackLeg) => Some(state.back()),
        Some(PartRef::Control(control)) => match ControlId::from_thesis_name(control) {
            Some(ControlId::LeftLeg) => Some(Side::Left),
            Some(ControlId::RightLeg) => Some(Side::Right),
            _ if rule == LegRule::Body => None,
            _ => {
                return Err(format!(
                    "{name} is a leg move and cannot be done by {control}; it is skipped (its slot is kept)"
                ));
            }
        },
    };
    let role = |side: Side| if side == state.front { "front" } else { "back" };
    let leg_name = |side: Side| match side {
        Side::Left => "LeftLeg",
        Side::Right => "RightLeg",
    };
    let constrained = |wanted: Side, must: &str| match named {
        Some(side) if side != wanted => Err(format!(
            "{name} is done only by the {must} foot, but {} is the {} foot here; it is skipped (its slot is kept)",
            leg_name(side),
            role(side)
        )),
        _ => Ok(Some(wanted)),
    };
    match rule {
        LegRule::Body => Ok(None),
        LegRule::Optional => Ok(named),
        LegRule::Any => Ok(Some(named.unwrap_or(state.front))),
        LegRule::Front => constrained(state.front, "front"),
        LegRule::Back => constrained(state.back(), "back"),
    }
}

/// Brings the state up to date with the tracks: planted spots, airborne feet, facing and
/// which foot is in front (the one further along the facing; unchanged when level).
fn settle_state(state: &mut FootState, tracks: &Tracks, dims: &BodyDims) {
    let keys = [tracks.feet[0].final_value(), tracks.feet[1].final_value()];
    state.facing = tracks.facing.final_value();
    for side in Side::BOTH {
        let key = keys[side.index()];
        state.planted[side.index()] = PlantedFoot { position: key.base, yaw: key.control.yaw };
        state.airborne[side.index()] = key.control.position.y > 1e-3 * dims.leg;
    }
    let forward = Vec3::new(state.facing.sin(), 0.0, state.facing.cos());
    let lead = (keys[0].base - keys[1].base).dot(forward);
    if lead.abs() > 0.02 * dims.leg {
        state.front = if lead > 0.0 { Side::Left } else { Side::Right };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::{Segment, StartPoint};

    fn planned(name: &str, part: Option<PartRef>, slot: (f64, f64)) -> PlannedMove {
        PlannedMove {
            name: name.to_string(),
            part,
            slot_start: slot.0,
            slot_end: slot.1,
            start: slot.0,
            end: slot.1,
            turn: None,
            main: 0,
            origin: vec![SourceLocation { file: "x.dance".into(), line: 2, column: 1, length: 4 }],
        }
    }

    fn dance(moves: Vec<PlannedMove>) -> DancePlan {
        let length = moves.iter().map(|m| m.slot_end).fold(0.0, f64::max);
        DancePlan {
            file: "x.dance".into(),
            segments: vec![Segment { start: Some(StartPoint::Frame(1)), moves, length, origin: None }],
        }
    }

    fn run(plan: &DancePlan, beats: &BeatMap) -> (Timeline, Vec<Warning>) {
        compile(plan, beats, &PrimitiveRegistry::celtic(), &CompileSettings::default())
    }

    #[test]
    fn unknown_names_and_non_leg_controls_are_skipped_with_located_warnings() {
        let beats = BeatMap::constant_tempo(120.0, 10.0, 0.0, 4);
        let mut moves = vec![
            planned("MOONWALK", None, (0.0, 0.5)),
            planned("STAMP", Some(PartRef::Control("HeadCtrl".into())), (0.5, 1.0)),
            planned("STAMP", Some(PartRef::Control("leftlegctrl".into())), (1.0, 1.5)),
        ];
        for (i, m) in moves.iter_mut().enumerate() {
            m.main = i;
        }
        let (timeline, warnings) = run(&dance(moves), &beats);
        assert_eq!(warnings.len(), 2, "{warnings:#?}");
        assert!(warnings[0].message.contains("MOONWALK") && warnings[1].message.contains("HeadCtrl"));
        assert_eq!(warnings[0].origin[0].line, 2);
        let performed: Vec<bool> = timeline.moves.iter().map(|m| m.performed).collect();
        assert_eq!(performed, [false, false, true]);
        assert_eq!(timeline.moves[2].leg, Some(Side::Left));
    }

    #[test]
    fn bad_input_never_panics() {
        let beats = BeatMap::constant_tempo(120.0, 10.0, 0.0, 4);
        let mut broken = planned("HOP", None, (0.0, 0.5));
        broken.end = f64::NAN;
        let mut backwards = planned("HOP", None, (1.0, 1.5));
        backwards.end = 0.2;
        let (timeline, warnings) = run(&dance(vec![broken, backwards]), &beats);
        assert_eq!(warnings.len(), 2);
        assert!(timeline.moves.is_empty());
        assert!(timeline.sample(f64::NAN).left_leg.position.is_finite());

        let mut empty_grid = BeatMap::constant_tempo(120.0, 10.0, 0.0, 4);
        empty_grid.beats.clear();
        let settings = CompileSettings {
            fps: 0.0,
            leg_length: -1.0,
            constant_level: 0,
            position: Vec3::NAN,
            facing: f32::INFINITY,
            offset_beats: f64::NAN,
            ..Default::default()
        };
        let (timeline, _) = compile(
            &dance(vec![planned("HOP", None, (0.0, 0.5)), planned("STEPFORWARD", None, (0.5, 1.0))]),
            &empty_grid,
            &PrimitiveRegistry::celtic(),
            &settings,
        );
        for k in 0..100 {
            let c = timeline.sample(f64::from(k) * 0.01);
            assert!(c.left_leg.position.is_finite() && c.upper_body.position.is_finite());
        }
        let (timeline, warnings) = run(&DancePlan { file: String::new(), segments: Vec::new() }, &beats);
        assert!(timeline.moves.is_empty() && warnings.is_empty() && timeline.end() == 0.0);
        assert_eq!(timeline.foot_state_at(3.0), timeline.initial);
    }
}
