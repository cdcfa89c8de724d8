//! How far each hip-hop gesture takes each kind of control at dynamics scale `s` (1 at
//! level 3). Distances are fractions of the leg length `l`, so every dancer moves in
//! proportion; angles are radians.

use std::f32::consts::PI;

use glam::Vec3;

use crate::motion::offset::PoseOffset;
use crate::motion::{BodyDims, ControlId, Side};

/// The kinds of rig control, by what they can do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PartKind {
    /// The locator or the upper body: the whole body moves.
    Body,
    /// A leg control (`LeftLegCtrl`, `RightLegCtrl`): the foot moves.
    Foot(Side),
    /// An arm control: the hand moves, relative to its shoulder.
    Arm(Side),
    /// The head control.
    Head,
    /// An ear control.
    Ear(Side),
}

impl PartKind {
    /// The kind of `control`.
    pub fn of(control: ControlId) -> Self {
        match control {
            ControlId::Locator | ControlId::UpperBody => PartKind::Body,
            ControlId::LeftLeg => PartKind::Foot(Side::Left),
            ControlId::RightLeg => PartKind::Foot(Side::Right),
            ControlId::LeftArm => PartKind::Arm(Side::Left),
            ControlId::RightArm => PartKind::Arm(Side::Right),
            ControlId::Head => PartKind::Head,
            ControlId::LeftEar => PartKind::Ear(Side::Left),
            ControlId::RightEar => PartKind::Ear(Side::Right),
        }
    }

    /// The side of a sided control.
    pub fn side(self) -> Option<Side> {
        match self {
            PartKind::Foot(s) | PartKind::Arm(s) | PartKind::Ear(s) => Some(s),
            PartKind::Body | PartKind::Head => None,
        }
    }

    /// +1 for a left part, −1 for a right part, +1 for the body and head.
    fn sign(self) -> f32 {
        self.side().map_or(1.0, Side::sign)
    }
}

fn up(d: f32) -> PoseOffset {
    PoseOffset::moved(Vec3::Y * d)
}

fn pitch(a: f32) -> PoseOffset {
    PoseOffset::turned(a, 0.0, 0.0)
}

/// Bend (`big`) and HeadBob: forward and down. Bend rotates much further than a bob.
pub fn bow(kind: PartKind, s: f32, big: bool) -> PoseOffset {
    let k = if big { 1.0 } else { 0.35 };
    match kind {
        PartKind::Body => pitch((0.7 * k * s).min(1.3)),
        PartKind::Foot(_) => pitch((0.5 * k * s).min(1.0)),
        PartKind::Arm(_) => pitch((0.9 * k * s).min(2.5)),
        PartKind::Head => pitch((0.6 * k * s).min(1.0)),
        PartKind::Ear(_) => pitch((1.0 * k * s).min(1.5)),
    }
}

/// TapUp: rotated up about x. A foot rocks back onto its heel, toes in the air (the heel
/// stays where it is); other parts tip up or back.
pub fn tap(kind: PartKind, s: f32) -> PoseOffset {
    match kind {
        // Applied, a foot tipped toes up turns about its heel (`offset::onto_heel`).
        PartKind::Foot(_) => pitch(-(0.4 * s).min(0.9)),
        PartKind::Body => pitch(-0.15 * s),
        PartKind::Arm(_) => pitch(0.5 * s),
        PartKind::Head => pitch(-0.3 * s),
        PartKind::Ear(_) => pitch(-0.6 * s),
    }
}

/// Lift: raised by a height (rotational parts tip up instead).
pub fn lift(kind: PartKind, s: f32, dims: &BodyDims) -> PoseOffset {
    let l = dims.leg;
    match kind {
        PartKind::Body => up(0.05 * l * s),
        PartKind::Foot(_) => PoseOffset::moved(Vec3::new(0.0, 0.22 * l * s, 0.04 * l * s)),
        PartKind::Arm(_) => PoseOffset::moved(Vec3::new(0.0, 0.3 * l * s, 0.08 * l * s)),
        PartKind::Head => pitch(-0.25 * s),
        PartKind::Ear(_) => pitch(-0.7 * s),
    }
}

/// Twist: a bearing of 30° (at level 3) about y, outwards for a sided part.
pub fn twist(kind: PartKind, s: f32) -> PoseOffset {
    PoseOffset::turned(0.0, kind.sign() * PI / 6.0 * s, 0.0)
}

/// Sway: the pose jutting out (and up) towards `side` (+1 left), and the dip added on the
/// way through the middle.
pub fn sway(kind: PartKind, s: f32, side: f32, dims: &BodyDims) -> (PoseOffset, PoseOffset) {
    let l = dims.leg;
    match kind {
        PartKind::Body => (
            PoseOffset { translation: Vec3::new(side * 0.06 * l * s, 0.015 * l * s, 0.0), ..PoseOffset::ZERO },
            up(-0.015 * l * s),
        ),
        PartKind::Foot(_) => (PoseOffset::turned(0.0, side * 0.3 * s, 0.0), PoseOffset::ZERO),
        PartKind::Arm(_) => (PoseOffset::moved(Vec3::new(side * 0.15 * l * s, 0.04 * l * s, 0.0)), up(-0.04 * l * s)),
        PartKind::Head => (PoseOffset::turned(0.0, 0.0, -side * 0.2 * s), PoseOffset::ZERO),
        PartKind::Ear(_) => (PoseOffset::turned(0.0, 0.0, -side * 0.45 * s), PoseOffset::ZERO),
    }
}

/// UpDown: the low and the high pose. A foot goes from the floor up; other parts go as far
/// below their rest as above it.
pub fn updown(kind: PartKind, s: f32, dims: &BodyDims) -> (PoseOffset, PoseOffset) {
    let l = dims.leg;
    let symmetric = |a: PoseOffset| (a * -1.0, a);
    match kind {
        PartKind::Foot(_) => (PoseOffset::ZERO, up(0.15 * l * s)),
        PartKind::Body => symmetric(up(0.04 * l * s)),
        PartKind::Arm(_) => symmetric(up(0.12 * l * s)),
        PartKind::Head => symmetric(pitch(0.2 * s)),
        PartKind::Ear(_) => symmetric(pitch(0.5 * s)),
    }
}

/// Jump on a part other than the body: the flight's peak and the dip ratio (the feet do
/// not dip into the floor).
pub fn hop(kind: PartKind, s: f32, dims: &BodyDims) -> (PoseOffset, f32) {
    let l = dims.leg;
    match kind {
        PartKind::Foot(_) => (up(0.2 * l * s), 0.0),
        PartKind::Arm(_) | PartKind::Body => (up(0.25 * l * s), 0.25),
        PartKind::Head => (pitch(-0.3 * s), 0.25),
        PartKind::Ear(_) => (pitch(-0.8 * s), 0.25),
    }
}

/// Jump on the body: the flight's apex and the knee dip (fig. 4.6: a small value for the
/// preparation and the landing, a large one for the jump).
pub fn body_jump(s: f32, dims: &BodyDims) -> (f32, f32) {
    (0.25 * dims.leg * s, 0.06 * dims.leg * s)
}

/// ThrowObject: where the hand lets go (raised and forward), and the dip before the toss
/// and the give on the catch.
pub fn throw_release(dims: &BodyDims) -> (PoseOffset, PoseOffset) {
    let l = dims.leg;
    (PoseOffset::moved(Vec3::new(0.0, 0.12 * l, 0.08 * l)), up(-0.06 * l))
}

/// The thrown object's apex above the hand, scaled by dynamics.
pub fn throw_height(s: f32, dims: &BodyDims) -> f32 {
    0.35 * dims.leg * s
}

/// Drum: the wind-up lift of the hand on the way to the drum and back.
pub fn drum_wind_up(s: f32, dims: &BodyDims) -> PoseOffset {
    up(0.08 * dims.leg * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gestures_scale_with_dynamics_and_tap_keeps_the_heel_down() {
        let dims = BodyDims::default();
        let k = PartKind::Arm(Side::Left);
        assert!((lift(k, 5.0 / 3.0, &dims).translation.y / lift(k, 1.0 / 3.0, &dims).translation.y - 5.0).abs() < 1e-5);
        assert!(bow(PartKind::Body, 1.0, true).pitch > 2.0 * bow(PartKind::Body, 1.0, false).pitch);
        assert!((twist(PartKind::Head, 1.0).yaw - PI / 6.0).abs() < 1e-6);
        assert_eq!(twist(PartKind::Foot(Side::Right), 1.0).yaw, -twist(PartKind::Foot(Side::Left), 1.0).yaw);
        let t = tap(PartKind::Foot(Side::Left), 1.0);
        assert!(t.pitch < 0.0 && t.translation == Vec3::ZERO, "toes up; the heel stays down as it is applied");
        let (low, high) = updown(PartKind::Foot(Side::Left), 1.0, &dims);
        assert!(low == PoseOffset::ZERO && high.translation.y > 0.0);
    }
}
