//! The built-in character's skeleton as plain data: joint names, parents, rest
//! offsets and bone lengths. The ECS side spawns entities from it and the exporters
//! (BVH, glTF) write it out.
//!
//! Conventions: metres, Y up, the character faces +Z (its left is +X). A joint's rest
//! offset is its position in its parent's frame; in the rest pose every rotation is the
//! identity, legs and arms hang straight down (−Y) and the knee/elbow hinge is the local
//! X axis. All lengths come from [`BodyDims`], i.e. from the leg length.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::controls::Side;
use super::dims::BodyDims;
use super::rig::JointTransform;

/// Every joint of the built-in character, in parent-before-child order. The value is
/// the joint's index in [`Skeleton::joints`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[repr(usize)]
pub enum JointId {
    /// The dancer's root on the floor, driven by the `Locator` control.
    Root,
    /// Between the hip joints, driven by `upperBodyGroup`.
    Pelvis,
    /// Above the pelvis; keeps its rest rotation, so it turns with the upper body.
    Spine,
    /// Above the spine; the shoulders hang from it.
    Chest,
    /// Between the chest and the head.
    Neck,
    /// Driven by `HeadCtrl`.
    Head,
    /// Driven by `LeftEarCtrl` (optional in the mesh).
    LeftEar,
    /// Driven by `RightEarCtrl` (optional in the mesh).
    RightEar,
    /// Shoulder joint; with `LeftElbow` and `LeftWrist` solved by two-bone IK to `LeftArmCtrl`.
    LeftShoulder,
    /// The left elbow, the middle joint of the arm's IK chain.
    LeftElbow,
    /// The left hand, the end of the arm's IK chain: where `LeftArmCtrl` puts it.
    LeftWrist,
    /// Shoulder joint; with `RightElbow` and `RightWrist` solved by two-bone IK to `RightArmCtrl`.
    RightShoulder,
    /// The right elbow, the middle joint of the arm's IK chain.
    RightElbow,
    /// The right hand, the end of the arm's IK chain: where `RightArmCtrl` puts it.
    RightWrist,
    /// Hip joint; with `LeftKnee` and `LeftAnkle` solved by two-bone IK to `LeftLegCtrl`.
    LeftHip,
    /// The left knee, the middle joint of the leg's IK chain.
    LeftKnee,
    /// The left ankle, the end of the leg's IK chain; turned by `LeftLegCtrl`'s yaw and heel raise.
    LeftAnkle,
    /// The ball of the foot (the `LeftLegCtrl` contact point); stays flat on the floor.
    LeftToes,
    /// Hip joint; with `RightKnee` and `RightAnkle` solved by two-bone IK to `RightLegCtrl`.
    RightHip,
    /// The right knee, the middle joint of the leg's IK chain.
    RightKnee,
    /// The right ankle, the end of the leg's IK chain; turned by `RightLegCtrl`'s yaw and heel raise.
    RightAnkle,
    /// The ball of the foot (the `RightLegCtrl` contact point); stays flat on the floor.
    RightToes,
}

impl JointId {
    /// All joints in index order.
    pub const ALL: [JointId; 22] = [
        JointId::Root,
        JointId::Pelvis,
        JointId::Spine,
        JointId::Chest,
        JointId::Neck,
        JointId::Head,
        JointId::LeftEar,
        JointId::RightEar,
        JointId::LeftShoulder,
        JointId::LeftElbow,
        JointId::LeftWrist,
        JointId::RightShoulder,
        JointId::RightElbow,
        JointId::RightWrist,
        JointId::LeftHip,
        JointId::LeftKnee,
        JointId::LeftAnkle,
        JointId::LeftToes,
        JointId::RightHip,
        JointId::RightKnee,
        JointId::RightAnkle,
        JointId::RightToes,
    ];

    /// Index into [`Skeleton::joints`] and the pose arrays.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The joint's name as written into scenes and exports.
    pub fn name(self) -> &'static str {
        match self {
            JointId::Root => "Root",
            JointId::Pelvis => "Pelvis",
            JointId::Spine => "Spine",
            JointId::Chest => "Chest",
            JointId::Neck => "Neck",
            JointId::Head => "Head",
            JointId::LeftEar => "LeftEar",
            JointId::RightEar => "RightEar",
            JointId::LeftShoulder => "LeftShoulder",
            JointId::LeftElbow => "LeftElbow",
            JointId::LeftWrist => "LeftWrist",
            JointId::RightShoulder => "RightShoulder",
            JointId::RightElbow => "RightElbow",
            JointId::RightWrist => "RightWrist",
            JointId::LeftHip => "LeftHip",
            JointId::LeftKnee => "LeftKnee",
            JointId::LeftAnkle => "LeftAnkle",
            JointId::LeftToes => "LeftToes",
            JointId::RightHip => "RightHip",
            JointId::RightKnee => "RightKnee",
            JointId::RightAnkle => "RightAnkle",
            JointId::RightToes => "RightToes",
        }
    }

    /// The (hip, knee, ankle, toes) joints of a leg.
    pub fn leg(side: Side) -> [JointId; 4] {
        match side {
            Side::Left => [JointId::LeftHip, JointId::LeftKnee, JointId::LeftAnkle, JointId::LeftToes],
            Side::Right => [JointId::RightHip, JointId::RightKnee, JointId::RightAnkle, JointId::RightToes],
        }
    }

    /// The (shoulder, elbow, wrist) joints of an arm.
    pub fn arm(side: Side) -> [JointId; 3] {
        match side {
            Side::Left => [JointId::LeftShoulder, JointId::LeftElbow, JointId::LeftWrist],
            Side::Right => [JointId::RightShoulder, JointId::RightElbow, JointId::RightWrist],
        }
    }

    /// The ear joint of a side.
    pub fn ear(side: Side) -> JointId {
        match side {
            Side::Left => JointId::LeftEar,
            Side::Right => JointId::RightEar,
        }
    }
}

/// What drives a joint's rotation when the rig is solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum JointDrive {
    /// Follows its parent (rest rotation).
    Fixed,
    /// Set directly from a control (root, pelvis, head, ears, ankles).
    Control,
    /// Solved by two-bone IK (hips, knees, shoulders, elbows).
    Ik,
}

/// One joint of the skeleton.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    /// The name written into scenes and exports ([`JointId::name`] for the built-in joints).
    pub name: String,
    /// Index of the parent joint; `None` for the root.
    pub parent: Option<usize>,
    /// Position in the parent's frame in the rest pose, metres.
    pub rest_offset: Vec3,
    /// Length of the bone from this joint to its (main) child, metres; 0 for end joints.
    pub length: f32,
    /// What sets the joint's rotation when the rig is solved.
    pub drive: JointDrive,
}

/// The built-in character: joints in parent-before-child order, indexed by [`JointId`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Skeleton {
    /// Every joint, indexed by [`JointId::index`]; parents come before their children.
    pub joints: Vec<Joint>,
    /// The proportions the skeleton was built from.
    pub dims: BodyDims,
    /// Upper arm and forearm lengths.
    pub upper_arm: f32,
    /// Elbow to wrist, metres.
    pub forearm: f32,
}

impl Skeleton {
    /// The built-in character scaled to `dims`.
    pub fn built_in(dims: BodyDims) -> Self {
        let l = dims.leg;
        let (upper_arm, forearm) = (0.33 * l, 0.3 * l);
        let mut joints = Vec::with_capacity(JointId::ALL.len());
        for id in JointId::ALL {
            let (parent, rest_offset, length, drive) = Self::joint_layout(id, &dims, upper_arm, forearm);
            debug_assert_eq!(joints.len(), id.index());
            joints.push(Joint {
                name: id.name().to_owned(),
                parent: parent.map(JointId::index),
                rest_offset,
                length,
                drive,
            });
        }
        Self { joints, dims, upper_arm, forearm }
    }

    fn joint_layout(
        id: JointId,
        d: &BodyDims,
        upper_arm: f32,
        forearm: f32,
    ) -> (Option<JointId>, Vec3, f32, JointDrive) {
        use JointDrive::{Control, Fixed, Ik};
        use JointId::*;
        let l = d.leg;
        let side = |left: bool| if left { 1.0 } else { -1.0 };
        match id {
            Root => (None, Vec3::ZERO, 0.0, Control),
            Pelvis => (Some(Root), Vec3::new(0.0, d.ankle_height + d.leg, 0.0), 0.1 * l, Control),
            Spine => (Some(Pelvis), Vec3::new(0.0, 0.1 * l, 0.0), 0.25 * l, Fixed),
            Chest => (Some(Spine), Vec3::new(0.0, 0.25 * l, 0.0), 0.25 * l, Fixed),
            Neck => (Some(Chest), Vec3::new(0.0, 0.25 * l, 0.0), 0.1 * l, Fixed),
            Head => (Some(Neck), Vec3::new(0.0, 0.1 * l, 0.0), 0.25 * l, Control),
            LeftEar | RightEar => {
                (Some(Head), Vec3::new(side(id == LeftEar) * 0.06 * l, 0.2 * l, 0.0), 0.2 * l, Control)
            }
            LeftShoulder | RightShoulder => {
                (Some(Chest), Vec3::new(side(id == LeftShoulder) * 0.2 * l, 0.22 * l, 0.0), upper_arm, Ik)
            }
            LeftElbow => (Some(LeftShoulder), Vec3::new(0.0, -upper_arm, 0.0), forearm, Ik),
            RightElbow => (Some(RightShoulder), Vec3::new(0.0, -upper_arm, 0.0), forearm, Ik),
            LeftWrist => (Some(LeftElbow), Vec3::new(0.0, -forearm, 0.0), 0.0, Fixed),
            RightWrist => (Some(RightElbow), Vec3::new(0.0, -forearm, 0.0), 0.0, Fixed),
            LeftHip | RightHip => {
                (Some(Pelvis), Vec3::new(side(id == LeftHip) * d.hip_half_width, 0.0, 0.0), d.thigh, Ik)
            }
            LeftKnee => (Some(LeftHip), Vec3::new(0.0, -d.thigh, 0.0), d.shin, Ik),
            RightKnee => (Some(RightHip), Vec3::new(0.0, -d.thigh, 0.0), d.shin, Ik),
            LeftAnkle => (Some(LeftKnee), Vec3::new(0.0, -d.shin, 0.0), d.ball_forward, Control),
            RightAnkle => (Some(RightKnee), Vec3::new(0.0, -d.shin, 0.0), d.ball_forward, Control),
            LeftToes => (Some(LeftAnkle), Vec3::new(0.0, -d.ankle_height, d.ball_forward), 0.0, Control),
            RightToes => (Some(RightAnkle), Vec3::new(0.0, -d.ankle_height, d.ball_forward), 0.0, Control),
        }
    }

    /// The index of the joint called `name`.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }

    /// Every joint's transform in the dancer's stage space from their local ones (both
    /// indexed like [`Self::joints`]; parents come before their children).
    pub fn world_into(&self, local: &[JointTransform], world: &mut [JointTransform]) {
        for (i, joint) in self.joints.iter().enumerate().take(local.len().min(world.len())) {
            world[i] = match joint.parent {
                Some(p) => world[p].mul(&local[i]),
                None => local[i],
            };
        }
    }

    /// Joint `joint`'s transform in the dancer's stage space, composed from the local
    /// transforms of it and its ancestors (identity for an index out of range).
    pub fn world_transform(&self, joint: usize, local: &[JointTransform]) -> JointTransform {
        let Some(mut world) = local.get(joint).copied() else { return JointTransform::IDENTITY };
        let mut parent = self.joints.get(joint).and_then(|j| j.parent);
        while let Some(p) = parent {
            world = local.get(p).map_or(world, |l| l.mul(&world));
            parent = self.joints[p].parent;
        }
        world
    }
}

impl Default for Skeleton {
    fn default() -> Self {
        Self::built_in(BodyDims::default())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hierarchy_is_parent_before_child_and_named_by_id() {
        let s = Skeleton::default();
        assert_eq!(s.joints.len(), JointId::ALL.len());
        for (i, (joint, id)) in s.joints.iter().zip(JointId::ALL).enumerate() {
            assert_eq!(id.index(), i);
            assert_eq!(joint.name, id.name());
            assert_eq!(s.find(id.name()), Some(i));
            if let Some(p) = joint.parent {
                assert!(p < i);
            } else {
                assert_eq!(i, 0);
            }
        }
    }

    #[test]
    fn rest_pose_stands_on_the_floor_with_leg_lengths_from_dims() {
        let s = Skeleton::default();
        let mut world = vec![Vec3::ZERO; s.joints.len()];
        for (i, j) in s.joints.iter().enumerate() {
            world[i] = j.parent.map_or(Vec3::ZERO, |p| world[p]) + j.rest_offset;
        }
        for side in Side::BOTH {
            let [hip, knee, ankle, toes] = JointId::leg(side).map(JointId::index);
            assert!(world[toes].y.abs() < 1e-6);
            assert!(((world[hip] - world[knee]).length() - s.dims.thigh).abs() < 1e-6);
            assert!(((world[knee] - world[ankle]).length() - s.dims.shin).abs() < 1e-6);
            assert_eq!(s.joints[hip].length, s.dims.thigh);
        }
        assert!(world[JointId::LeftHip.index()].x > 0.0, "left is +X");
        assert!(world[JointId::Head.index()].y > world[JointId::Chest.index()].y);
    }
}
