//! A compiled dance for one dancer: its moves in beats and seconds, the foot state at
//! every move boundary, and the control tracks that `sample` evaluates.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::foot_state::FootState;
use super::primitives::Tracks;
use crate::motion::{BodyDims, Controls, LocatorControl, Side, TrackCursor, UpperBodyControl};
use crate::script::{PartRef, SourceLocation, TurnSpec};

/// One primitive placed on the song's time line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimedMove {
    /// Canonical primitive name.
    pub name: String,
    /// The part the script asked for.
    pub part: Option<PartRef>,
    /// The leg it was done with (`None`: the whole body or both feet).
    pub leg: Option<Side>,
    /// Its slot and its motion (after rests), in song beats.
    pub slot_start_beat: f64,
    /// The end of its slot, song beats.
    pub slot_end_beat: f64,
    /// The start of its motion (later by any `^` rests before it), song beats.
    pub start_beat: f64,
    /// The end of its motion (earlier by any `^` rests after it), song beats.
    pub end_beat: f64,
    /// The same in song seconds.
    pub slot_start: f64,
    /// The end of its slot, song seconds.
    pub slot_end: f64,
    /// The start of its motion, song seconds.
    pub start: f64,
    /// The end of its motion, song seconds.
    pub end: f64,
    /// The dynamics level the move used (fixed at its start, or its pair's).
    pub level: u8,
    /// `TURN: Left|Right N`: the direction and quarter turns; `None` for other moves.
    pub turn: Option<TurnSpec>,
    /// Index in [`Timeline::moves`] of the main movement this one runs with.
    pub main: usize,
    /// False when the move was skipped (wrong foot, unknown name…): it keeps its slot
    /// and the controls hold still for it.
    pub performed: bool,
    /// The foot state when it starts and once it is laid down.
    pub before: FootState,
    /// The foot state once the move is laid down.
    pub after: FootState,
    /// Where it was written (script line first, then the routine lines it came through).
    pub origin: Vec<SourceLocation>,
}

/// Where a dancer is in each of a timeline's tracks (see [`Timeline::sample_with`]).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct SampleCursor {
    feet: [TrackCursor; 2],
    jumps: TrackCursor,
    facing: TrackCursor,
    twist: TrackCursor,
    offsets: Vec<TrackCursor>,
}

/// The compiled dance of one dancer.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Timeline {
    /// Every move, sorted by start time.
    pub moves: Vec<TimedMove>,
    /// The foot state before the first move.
    pub initial: FootState,
    /// The dancer's body lengths, metres (from the leg length it was compiled for).
    pub dims: BodyDims,
    /// The control tracks that sampling evaluates.
    pub tracks: Tracks,
    /// Samples and foot states ([`Timeline::foot_state_at`]) are mirrored: left and right
    /// swapped (the tracks, the moves and their foot states are the dance as written; the
    /// compiler's foot rules judge that one).
    pub mirrored: bool,
}

impl Timeline {
    /// Every control's pose at song time `t` seconds.
    pub fn sample(&self, t: f64) -> Controls {
        let mut controls = Controls::default();
        self.sample_into(t, &mut controls);
        controls
    }

    /// Writes every control's pose at song time `t` into `out`: a binary search per
    /// track and a curve evaluation; no allocation. A dancer sampled frame after frame
    /// does better with [`Timeline::sample_with`].
    pub fn sample_into(&self, t: f64, out: &mut Controls) {
        self.sample_from(t, &mut SampleCursor::default(), out);
    }

    /// [`Timeline::sample_into`] searching each track from where `cursor` was left (a
    /// dancer keeps one from frame to frame, making each lookup O(1)). Any cursor gives
    /// the same controls; a new one allocates once for a dance with offset layers.
    pub fn sample_with(&self, t: f64, cursor: &mut SampleCursor, out: &mut Controls) {
        cursor.offsets.resize(self.tracks.offsets.layers.len(), TrackCursor::default());
        self.sample_from(t, cursor, out);
    }

    /// The sample itself. The upper body stays halfway between the feet's bases at
    /// standing height, raised with the supporting foot's heel and by jumps, and lowered
    /// where a foot would otherwise be out of the leg's reach.
    fn sample_from(&self, t: f64, cursor: &mut SampleCursor, out: &mut Controls) {
        let d = &self.dims;
        let tracks = &self.tracks;
        let left = tracks.feet[0].value_with(t, &mut cursor.feet[0]);
        let right = tracks.feet[1].value_with(t, &mut cursor.feet[1]);
        let (body_jump, feet_jump) = tracks.jumps.value_with(t, &mut cursor.jumps);
        let facing = tracks.facing.value_with(t, &mut cursor.facing);
        let twist = tracks.twist.value_with(t, &mut cursor.twist);
        let mut feet = [left.control, right.control];
        let ankles = feet.map(|f| f.ankle(d));
        let rise = (ankles[0].y.min(ankles[1].y) - d.ankle_height).max(0.0);
        let centre = (left.base + right.base) * 0.5;
        let centre = Vec3::new(centre.x, 0.0, centre.z);
        let yaw = facing + twist;
        let (sin, cos) = yaw.sin_cos();
        let torso_left = Vec3::new(cos, 0.0, -sin);
        let mut pelvis_y = d.pelvis_height + rise + body_jump;
        let reach = d.reach();
        for (side, ankle) in Side::BOTH.into_iter().zip(ankles) {
            let hip = centre + torso_left * (side.sign() * d.hip_half_width);
            let h2 = (hip.x - ankle.x).powi(2) + (hip.z - ankle.z).powi(2);
            if h2 < reach * reach {
                pelvis_y = pelvis_y.min(ankle.y + feet_jump + (reach * reach - h2).sqrt());
            }
        }
        for foot in &mut feet {
            foot.position.y += feet_jump;
        }
        out.locator = LocatorControl { position: centre, yaw: facing };
        out.upper_body = UpperBodyControl { position: Vec3::new(centre.x, pelvis_y, centre.z), yaw, pitch: 0.0 };
        out.left_leg = feet[0];
        out.right_leg = feet[1];
        out.left_arm.hand = Controls::relaxed_hand(Side::Left, d);
        out.right_arm.hand = Controls::relaxed_hand(Side::Right, d);
        out.head = Default::default();
        out.left_ear = Default::default();
        out.right_ear = Default::default();
        tracks.offsets.apply(t, out, d, &mut cursor.offsets);
        if self.mirrored {
            *out = out.mirrored();
        }
    }

    /// When the last move ends, seconds (0 for an empty dance).
    pub fn end(&self) -> f64 {
        self.moves.iter().map(|m| m.end.max(m.slot_end)).fold(0.0, f64::max)
    }

    /// The most times one move follows itself among the main movements (sub-movements left
    /// out): the generator's variety rule keeps it to four.
    pub fn longest_run(&self) -> usize {
        let main: Vec<&str> =
            self.moves.iter().enumerate().filter(|&(i, m)| m.main == i).map(|(_, m)| m.name.as_str()).collect();
        main.chunk_by(|a, b| a == b).map(<[&str]>::len).max().unwrap_or(0)
    }

    /// The performed moves whose motion (rests excluded) runs at `t`.
    pub fn running_at(&self, t: f64) -> impl Iterator<Item = &TimedMove> {
        let until = self.moves.partition_point(|m| m.start <= t);
        self.moves[..until].iter().filter(move |m| m.performed && m.end >= t)
    }

    /// The index of the latest move that has started by `t`.
    pub fn move_index_at(&self, t: f64) -> Option<usize> {
        self.moves.partition_point(|m| m.start <= t).checked_sub(1)
    }

    /// The foot state at `t`, as danced (mirrored for a mirrored timeline): the state once
    /// the latest move started by `t` is laid down (the initial state before any).
    pub fn foot_state_at(&self, t: f64) -> FootState {
        let state = self.move_index_at(t).map_or(&self.initial, |i| &self.moves[i].after);
        if self.mirrored { state.mirrored() } else { *state }
    }
}
