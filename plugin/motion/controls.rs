//! Rig controls: what a timeline sample sets and what the rig solves from.
//! These are the thesis rig's controls (`Locator`, `upperBodyGroup`, `LeftLegCtrl`,
//! `RightLegCtrl`, plus arm, head and ear controls for other styles).
//!
//! Space: the dancer's stage space, metres, Y up, the floor at `y = 0`. A dancer that
//! has not turned faces +Z, so its left is +X. Yaw is a rotation about +Y (positive
//! turns the dancer to its left); pitch is about the control's own X axis.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::dims::BodyDims;

/// `Ry(yaw) · Rx(pitch)` built from half-angle sines directly (one `sin_cos` per non-zero
/// angle; rig solving calls this for every dancer every frame).
pub fn yaw_pitch(yaw: f32, pitch: f32) -> Quat {
    match (yaw == 0.0, pitch == 0.0) {
        (true, true) => Quat::IDENTITY,
        (false, true) => yaw_only(yaw),
        (true, false) => pitch_only(pitch),
        (false, false) => yaw_only(yaw) * pitch_only(pitch),
    }
}

/// `Ry(yaw)` from the half-angle sine.
pub fn yaw_only(yaw: f32) -> Quat {
    let (s, c) = (0.5 * yaw).sin_cos();
    Quat::from_xyzw(0.0, s, 0.0, c)
}

/// `Rx(pitch)` from the half-angle sine (the identity for 0).
pub fn pitch_only(pitch: f32) -> Quat {
    if pitch == 0.0 {
        return Quat::IDENTITY;
    }
    let (s, c) = (0.5 * pitch).sin_cos();
    Quat::from_xyzw(s, 0.0, 0.0, c)
}

/// Left or right side of the body.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Side {
    /// The dancer's left (+X when facing +Z).
    Left,
    /// The dancer's right (−X when facing +Z).
    Right,
}

impl Side {
    /// The other side.
    pub fn other(self) -> Self {
        match self {
            Side::Left => Side::Right,
            Side::Right => Side::Left,
        }
    }

    /// +1 for left (+X when facing +Z), −1 for right.
    pub fn sign(self) -> f32 {
        match self {
            Side::Left => 1.0,
            Side::Right => -1.0,
        }
    }

    /// 0 for left, 1 for right: the index into per-side arrays.
    pub fn index(self) -> usize {
        match self {
            Side::Left => 0,
            Side::Right => 1,
        }
    }

    /// Both sides, left first.
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];
}

/// The named controls of the rig.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ControlId {
    /// The dancer's root on the floor ([`LocatorControl`], thesis `Locator`).
    Locator,
    /// The pelvis and torso ([`UpperBodyControl`], thesis `upperBodyGroup`).
    UpperBody,
    /// The left foot's IK control ([`FootControl`], thesis `LeftLegCtrl`).
    LeftLeg,
    /// The right foot's IK control ([`FootControl`], thesis `RightLegCtrl`).
    RightLeg,
    /// The left hand's target ([`ArmControl`]).
    LeftArm,
    /// The right hand's target ([`ArmControl`]).
    RightArm,
    /// The head's turn, nod and tilt ([`HeadControl`]).
    Head,
    /// The left ear's flop ([`EarControl`]).
    LeftEar,
    /// The right ear's flop ([`EarControl`]).
    RightEar,
}

impl ControlId {
    /// Every control, in a fixed order.
    pub const ALL: [ControlId; 9] = [
        ControlId::Locator,
        ControlId::UpperBody,
        ControlId::LeftLeg,
        ControlId::RightLeg,
        ControlId::LeftArm,
        ControlId::RightArm,
        ControlId::Head,
        ControlId::LeftEar,
        ControlId::RightEar,
    ];

    /// The control's scene name in the thesis rig (what a master script maps to).
    pub fn thesis_name(self) -> &'static str {
        match self {
            ControlId::Locator => "Locator",
            ControlId::UpperBody => "upperBodyGroup",
            ControlId::LeftLeg => "LeftLegCtrl",
            ControlId::RightLeg => "RightLegCtrl",
            ControlId::LeftArm => "LeftArmCtrl",
            ControlId::RightArm => "RightArmCtrl",
            ControlId::Head => "HeadCtrl",
            ControlId::LeftEar => "LeftEarCtrl",
            ControlId::RightEar => "RightEarCtrl",
        }
    }

    /// The control with this thesis name (case-insensitive).
    pub fn from_thesis_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.thesis_name().eq_ignore_ascii_case(name))
    }

    /// The leg control of a side.
    pub fn leg(side: Side) -> Self {
        match side {
            Side::Left => ControlId::LeftLeg,
            Side::Right => ControlId::RightLeg,
        }
    }
}

/// The dancer's root on the stage: a point on the floor between the feet and the facing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LocatorControl {
    /// The point on the floor, stage space, metres (`y` is normally 0).
    pub position: Vec3,
    /// The facing, radians about +Y (0 faces +Z, positive turns to the dancer's left).
    pub yaw: f32,
}

/// The upper body (`upperBodyGroup`): the pelvis position (between the hip joints) and
/// the torso's orientation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct UpperBodyControl {
    /// The pelvis, stage space, metres.
    pub position: Vec3,
    /// The torso's facing in stage space, radians about +Y (not relative to the locator).
    pub yaw: f32,
    /// Forward lean (positive leans forward).
    pub pitch: f32,
}

impl UpperBodyControl {
    /// The torso's rotation: yaw, then lean.
    pub fn rotation(&self) -> Quat {
        yaw_pitch(self.yaw, self.pitch)
    }
}

/// A foot IK control (`LeftLegCtrl`/`RightLegCtrl`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FootControl {
    /// The ball of the foot: the contact point, at `y = 0` when the foot is down.
    pub position: Vec3,
    /// Where the toes point (turn-out included), about +Y.
    pub yaw: f32,
    /// Heel raise about the ball: 0 = flat, positive = on the ball of the foot.
    pub pitch: f32,
    /// Rotation of the knee's pole about the hip–ankle line, outwards positive
    /// (0 = the knee points where the toes point).
    pub knee_out: f32,
}

impl FootControl {
    /// The foot's rotation: yaw, then heel raise (toes pitch down).
    pub fn rotation(&self) -> Quat {
        yaw_pitch(self.yaw, self.pitch)
    }

    /// Where the ankle joint is for this control: `position − rotation · (0, −ankle
    /// height, ball forward)`, the rotation applied angle by angle (sampling asks for
    /// both ankles of every dancer every frame).
    pub fn ankle(&self, dims: &BodyDims) -> Vec3 {
        let (up, forward) = match self.pitch {
            0.0 => (-dims.ankle_height, dims.ball_forward),
            pitch => {
                let (sin, cos) = pitch.sin_cos();
                (-dims.ankle_height * cos - dims.ball_forward * sin, dims.ball_forward * cos - dims.ankle_height * sin)
            }
        };
        let (sin, cos) = self.yaw.sin_cos();
        self.position - Vec3::new(forward * sin, up, forward * cos)
    }

    /// The horizontal direction the toes point.
    pub fn forward(&self) -> Vec3 {
        let (sin, cos) = self.yaw.sin_cos();
        Vec3::new(sin, 0.0, cos)
    }
}

/// An arm control: the hand (wrist) target in the upper body's frame, relative to the
/// shoulder joint, metres.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ArmControl {
    /// The wrist target, metres from the shoulder in the upper body's frame (x left, y up, z forward).
    pub hand: Vec3,
}

/// The head control, relative to the torso.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct HeadControl {
    /// Turn, radians about the torso's Y axis (positive looks to the dancer's left).
    pub yaw: f32,
    /// Nod (positive looks down).
    pub pitch: f32,
    /// Tilt, radians about the forward axis (positive tips the top of the head to the dancer's right).
    pub roll: f32,
}

impl HeadControl {
    /// Yaw, then nod, then roll (the identity, with no trigonometry, when all are 0).
    pub fn rotation(&self) -> Quat {
        if self.roll == 0.0 {
            return yaw_pitch(self.yaw, self.pitch);
        }
        yaw_pitch(self.yaw, self.pitch) * Quat::from_rotation_z(self.roll)
    }
}

/// An ear control (the bunny character's ears), relative to the head.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EarControl {
    /// Forward/back flop.
    pub pitch: f32,
    /// Sideways flop.
    pub roll: f32,
}

impl EarControl {
    /// Flop forward, then sideways (the identity when both are 0).
    pub fn rotation(&self) -> Quat {
        if self.roll == 0.0 {
            return yaw_pitch(0.0, self.pitch);
        }
        yaw_pitch(0.0, self.pitch) * Quat::from_rotation_z(self.roll)
    }
}

/// Every control's pose at one moment.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Controls {
    /// The dancer's root on the floor and its facing.
    pub locator: LocatorControl,
    /// The pelvis position and the torso's orientation.
    pub upper_body: UpperBodyControl,
    /// The left foot's IK target.
    pub left_leg: FootControl,
    /// The right foot's IK target.
    pub right_leg: FootControl,
    /// The left hand's target.
    pub left_arm: ArmControl,
    /// The right hand's target.
    pub right_arm: ArmControl,
    /// The head's rotation relative to the torso.
    pub head: HeadControl,
    /// The left ear's rotation relative to the head.
    pub left_ear: EarControl,
    /// The right ear's rotation relative to the head.
    pub right_ear: EarControl,
}

impl Controls {
    /// The foot control of a side.
    pub fn foot(&self, side: Side) -> &FootControl {
        match side {
            Side::Left => &self.left_leg,
            Side::Right => &self.right_leg,
        }
    }

    /// The foot control of a side, mutably.
    pub fn foot_mut(&mut self, side: Side) -> &mut FootControl {
        match side {
            Side::Left => &mut self.left_leg,
            Side::Right => &mut self.right_leg,
        }
    }

    /// The arm control of a side.
    pub fn arm(&self, side: Side) -> &ArmControl {
        match side {
            Side::Left => &self.left_arm,
            Side::Right => &self.right_arm,
        }
    }

    /// The same pose seen in a mirror on the dancer's centre plane (`x = 0`): left and right
    /// swap, every position's `x` and every yaw and roll change sign (a turn to the left
    /// becomes a turn to the right, a turned-out left foot a turned-out right one). Pitches and
    /// the knees' outward turn, which do not tell left from right, stay.
    pub fn mirrored(&self) -> Self {
        let flip = |v: Vec3| Vec3::new(-v.x, v.y, v.z);
        let foot = |f: &FootControl| FootControl { position: flip(f.position), yaw: -f.yaw, ..*f };
        let ear = |e: &EarControl| EarControl { roll: -e.roll, ..*e };
        Self {
            locator: LocatorControl { position: flip(self.locator.position), yaw: -self.locator.yaw },
            upper_body: UpperBodyControl {
                position: flip(self.upper_body.position),
                yaw: -self.upper_body.yaw,
                ..self.upper_body
            },
            left_leg: foot(&self.right_leg),
            right_leg: foot(&self.left_leg),
            left_arm: ArmControl { hand: flip(self.right_arm.hand) },
            right_arm: ArmControl { hand: flip(self.left_arm.hand) },
            head: HeadControl { yaw: -self.head.yaw, roll: -self.head.roll, ..self.head },
            left_ear: ear(&self.right_ear),
            right_ear: ear(&self.left_ear),
        }
    }

    /// Where a relaxed arm hangs: straight down at the side, hands slightly forward and out.
    pub fn relaxed_hand(side: Side, dims: &BodyDims) -> Vec3 {
        Vec3::new(side.sign() * 0.03 * dims.leg, -0.6 * dims.leg, 0.04 * dims.leg)
    }

    /// Standing at the stage origin facing +Z with both feet flat side by side, turned
    /// out by `turn_out` radians, arms relaxed.
    pub fn standing(dims: &BodyDims, turn_out: f32) -> Self {
        let mut c = Self {
            upper_body: UpperBodyControl { position: Vec3::new(0.0, dims.pelvis_height, 0.0), ..Default::default() },
            left_arm: ArmControl { hand: Self::relaxed_hand(Side::Left, dims) },
            right_arm: ArmControl { hand: Self::relaxed_hand(Side::Right, dims) },
            ..Default::default()
        };
        for side in Side::BOTH {
            let yaw = side.sign() * turn_out;
            let ball = Vec3::new(side.sign() * dims.hip_half_width, 0.0, 0.0)
                + Vec3::new(yaw.sin(), 0.0, yaw.cos()) * dims.ball_forward;
            *c.foot_mut(side) = FootControl { position: ball, yaw, pitch: 0.0, knee_out: 0.0 };
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_names_round_trip() {
        for c in ControlId::ALL {
            assert_eq!(ControlId::from_thesis_name(c.thesis_name()), Some(c));
        }
        assert_eq!(ControlId::from_thesis_name("leftlegctrl"), Some(ControlId::LeftLeg));
        assert_eq!(ControlId::from_thesis_name("nope"), None);
    }

    #[test]
    fn yaw_pitch_matches_the_rotation_product() {
        for (yaw, pitch) in [(0.0, 0.0), (0.7, 0.0), (0.0, 0.3), (-2.1, 0.4), (3.5, -0.9)] {
            let slow = Quat::from_rotation_y(yaw) * Quat::from_rotation_x(pitch);
            assert!(yaw_pitch(yaw, pitch).abs_diff_eq(slow, 1e-6), "{yaw} {pitch}");
        }
        assert_eq!(HeadControl::default().rotation(), Quat::IDENTITY);
        let ear = EarControl { pitch: 0.3, roll: -0.2 };
        assert!(ear.rotation().abs_diff_eq(Quat::from_rotation_x(0.3) * Quat::from_rotation_z(-0.2), 1e-6));
    }

    #[test]
    fn the_mirror_swaps_the_sides_and_mirrored_twice_is_the_pose() {
        let dims = BodyDims::default();
        let mut pose = Controls::standing(&dims, 0.3);
        pose.left_leg.position.z += 0.2;
        pose.left_leg.pitch = 0.4;
        pose.locator = LocatorControl { position: Vec3::new(0.5, 0.0, 0.1), yaw: 0.7 };
        pose.head = HeadControl { yaw: 0.2, pitch: 0.1, roll: -0.3 };
        pose.right_arm.hand.y += 0.3;
        let mirrored = pose.mirrored();
        // The raised, forward left foot is now the right one, on the other side, still turned out.
        assert_eq!(mirrored.right_leg.position, Vec3::new(-pose.left_leg.position.x, 0.0, pose.left_leg.position.z));
        assert_eq!((mirrored.right_leg.pitch, mirrored.right_leg.yaw), (0.4, -pose.left_leg.yaw));
        assert!(mirrored.right_leg.yaw < 0.0 && mirrored.right_leg.position.x < 0.0);
        assert_eq!(mirrored.left_arm.hand.y, pose.right_arm.hand.y);
        assert_eq!((mirrored.locator.position.x, mirrored.locator.yaw), (-0.5, -0.7));
        assert_eq!((mirrored.head.yaw, mirrored.head.pitch, mirrored.head.roll), (-0.2, 0.1, 0.3));
        assert_eq!(mirrored.mirrored(), pose);
        // Standing straight is its own mirror image.
        let standing = Controls::standing(&dims, 0.3);
        assert_eq!(standing.mirrored(), standing);
    }

    #[test]
    fn flat_foot_ankle_is_above_and_behind_the_ball() {
        let dims = BodyDims::default();
        let foot = FootControl { position: Vec3::new(0.0, 0.0, 1.0), ..Default::default() };
        let ankle = foot.ankle(&dims);
        assert!((ankle - Vec3::new(0.0, dims.ankle_height, 1.0 - dims.ball_forward)).length() < 1e-6);
        let raised = FootControl { pitch: 0.5, ..foot };
        assert!(raised.ankle(&dims).y > ankle.y);
        assert!((raised.ankle(&dims) - raised.position).length() - (ankle - foot.position).length() < 1e-6);
        for (yaw, pitch) in [(0.0, 0.0), (0.8, 0.0), (-2.5, 0.6), (4.0, -0.3)] {
            let foot = FootControl { yaw, pitch, ..foot };
            let rotated = foot.position - foot.rotation() * Vec3::new(0.0, -dims.ankle_height, dims.ball_forward);
            assert!((foot.ankle(&dims) - rotated).length() < 1e-6, "{yaw} {pitch}");
        }
    }
}
