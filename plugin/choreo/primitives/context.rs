//! What a primitive's motion code sees and writes: the dancer's state at the move's
//! start and the control tracks it appends to.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::choreo::foot_state::FootState;
use crate::motion::curve::Progress;
use crate::motion::offset::OffsetTracks;
use crate::motion::track::{FootKey, FootMotion, JumpMotion, JumpShape, ScalarMotion, Track};
use crate::motion::{BodyDims, FootControl, Side};
use crate::script::TurnSpec;

/// The part of a foot motion's time spent only rising or only settling, with no travel.
const TRAVEL_MARGIN: f32 = 0.15;

/// Every animated channel of one dancer. The upper body and the locator are derived
/// from these when sampling (halfway between the feet's bases, at standing height plus
/// jumps).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tracks {
    /// `[left, right]` foot controls and bases.
    pub feet: [Track<FootMotion>; 2],
    /// Whole-body jumps.
    pub jumps: Track<JumpMotion>,
    /// The dancer's facing.
    pub facing: Track<ScalarMotion>,
    /// The torso's twist relative to the facing.
    pub twist: Track<ScalarMotion>,
    /// Offsets on named controls added on top (the hip-hop primitives); none for Celtic.
    #[serde(default)]
    pub offsets: OffsetTracks,
}

/// The context one primitive is applied in.
pub struct MoveContext<'a> {
    /// Start and end of the motion in song seconds (after rests).
    pub start: f64,
    /// The end of the motion, song seconds (after rests).
    pub end: f64,
    /// The leg it was resolved to (`None` for whole-body moves, or both feet).
    pub leg: Option<Side>,
    /// The dynamics level fixed at the move's start; a primitive that pairs with an
    /// earlier move (DropLeg with its LiftLeg) replaces it with that move's level.
    pub level: u8,
    /// `TURN: Left|Right N`.
    pub turn: Option<TurnSpec>,
    /// The dancer's body lengths, metres: distances scale with `dims.leg`.
    pub dims: &'a BodyDims,
    /// The dancer's state once every earlier-starting move has been laid down.
    pub state: &'a mut FootState,
    /// The dancer's control tracks the move appends its motions to.
    pub tracks: &'a mut Tracks,
}

impl MoveContext<'_> {
    /// The leg the move was resolved to, or an error for a move that needs one.
    pub fn leg(&self) -> Result<Side, String> {
        self.leg.ok_or_else(|| "needs a leg".to_string())
    }

    /// A foot's control and base at the move's start (where the previous move left it).
    pub fn foot_now(&self, side: Side) -> FootKey {
        self.tracks.feet[side.index()].value(self.start)
    }

    /// Where a foot will be once the motions laid down so far are done.
    pub fn foot_settled(&self, side: Side) -> FootKey {
        self.tracks.feet[side.index()].final_value()
    }

    /// Whether a foot is still moving after this move's start.
    pub fn foot_busy(&self, side: Side) -> bool {
        self.tracks.feet[side.index()].busy_until() > self.start + 1e-9
    }

    /// The facing once the turns laid down so far are done.
    pub fn facing(&self) -> f32 {
        self.tracks.facing.final_value()
    }

    /// The dancer's forward direction on the floor.
    pub fn forward(&self) -> Vec3 {
        let f = self.facing();
        Vec3::new(f.sin(), 0.0, f.cos())
    }

    /// The dancer's left on the floor.
    pub fn left(&self) -> Vec3 {
        let f = self.facing();
        Vec3::new(f.cos(), 0.0, -f.sin())
    }

    /// A foot flat on the floor with its ball at `ball` (y is set to 0), toes along `yaw`.
    pub fn planted(&self, ball: Vec3, yaw: f32) -> FootKey {
        let ball = Vec3::new(ball.x, 0.0, ball.z);
        let dir = Vec3::new(yaw.sin(), 0.0, yaw.cos());
        FootKey {
            control: FootControl { position: ball, yaw, pitch: 0.0, knee_out: 0.0 },
            base: ball - dir * self.dims.ball_forward,
        }
    }

    /// A foot key whose control is `control` and whose base stays `base`.
    pub fn with_control(base: Vec3, control: FootControl) -> FootKey {
        FootKey { control, base }
    }

    /// Appends a foot motion over the whole move, starting from where the foot is now.
    /// The height eases over the whole move; a foot leaving the floor rises before it
    /// travels, a foot landing arrives before it touches down, and a lifted step travels
    /// only once it is off the floor, so a foot on the floor never slides.
    pub fn move_foot(&mut self, side: Side, to: FootKey, path: Progress, lift: f32) {
        let from = self.foot_now(side);
        let floor = 1e-4 * self.dims.leg;
        let (up, down) = (from.control.position.y > floor, to.control.position.y > floor);
        let window = match (up, down) {
            (false, true) => (TRAVEL_MARGIN, 1.0),
            (true, false) => (0.0, 1.0 - TRAVEL_MARGIN),
            (false, false) if lift > 0.0 => (TRAVEL_MARGIN, 1.0 - TRAVEL_MARGIN),
            _ => (0.0, 1.0),
        };
        let path = Progress { shape: path.shape, window };
        let motion =
            FootMotion::new(self.start, self.end, from, to, path).rising(Progress::EASE).lifted(lift, (0.0, 1.0));
        self.tracks.feet[side.index()].push(motion);
    }

    /// Appends a prepared foot motion.
    pub fn push_foot(&mut self, side: Side, motion: FootMotion) {
        self.tracks.feet[side.index()].push(motion);
    }

    /// Appends a whole-body jump, unless another jump is still in the air.
    pub fn jump(&mut self, height: f32, dip: f32) -> Result<(), String> {
        if self.tracks.jumps.busy_until() > self.start + 1e-9 {
            return Err("overlaps a jump that is still in the air".to_string());
        }
        self.tracks.jumps.push(JumpMotion {
            start: self.start,
            end: self.end,
            height,
            dip,
            shape: JumpShape::LandsOnTheBeat,
        });
        Ok(())
    }

    /// Turns the dancer's facing by `angle` (radians, positive to the left) over the move.
    pub fn turn_facing(&mut self, angle: f32, path: Progress) {
        let from = self.tracks.facing.value(self.start);
        self.tracks.facing.push(ScalarMotion { start: self.start, end: self.end, from, to: from + angle, path });
    }

    /// Eases the torso twist to `angle` over the move.
    pub fn twist_to(&mut self, angle: f32, path: Progress) {
        let from = self.tracks.twist.value(self.start);
        self.tracks.twist.push(ScalarMotion { start: self.start, end: self.end, from, to: angle, path });
    }
}
