//! Solving the built-in character: controls in, joint transforms out.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::controls::{Controls, Side};
use super::ik::{bone_rotation, solve_two_bone};
use super::skeleton::{JointId, Skeleton};

/// A joint's rigid transform (no scale).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointTransform {
    pub translation: Vec3,
    pub rotation: Quat,
}

impl JointTransform {
    pub const IDENTITY: Self = Self { translation: Vec3::ZERO, rotation: Quat::IDENTITY };

    /// `self ∘ other`: `other` expressed in `self`'s frame, taken to the outer frame.
    pub fn mul(&self, other: &JointTransform) -> JointTransform {
        JointTransform {
            translation: self.translation + self.rotation * other.translation,
            rotation: self.rotation * other.rotation,
        }
    }

    /// A point of this frame in the outer frame.
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.translation + self.rotation * p
    }

    /// The inverse transform.
    pub fn inverse(&self) -> JointTransform {
        let r = self.rotation.inverse();
        JointTransform { translation: r * -self.translation, rotation: r }
    }
}

impl Default for JointTransform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

/// Joint transforms of one solved moment, indexed by [`JointId::index`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Pose {
    /// Each joint in its parent's frame (what entity `Transform`s take).
    pub local: Vec<JointTransform>,
    /// Each joint in the dancer's stage space.
    pub world: Vec<JointTransform>,
}

impl Pose {
    /// A pose with every joint at the identity, sized for `skeleton`.
    pub fn new(skeleton: &Skeleton) -> Self {
        let n = skeleton.joints.len();
        Self { local: vec![JointTransform::IDENTITY; n], world: vec![JointTransform::IDENTITY; n] }
    }

    /// The stage-space transform of a joint.
    pub fn world(&self, joint: JointId) -> &JointTransform {
        &self.world[joint.index()]
    }
}

/// The built-in character ready to solve: its skeleton plus IK.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rig {
    pub skeleton: Skeleton,
}

impl Rig {
    pub fn new(skeleton: Skeleton) -> Self {
        Self { skeleton }
    }

    /// Solves the pose for `controls` (allocates the pose; see [`Rig::solve_into`]).
    pub fn solve(&self, controls: &Controls) -> Pose {
        let mut pose = Pose::new(&self.skeleton);
        self.solve_into(controls, &mut pose);
        pose
    }

    /// Solves into an existing pose with no allocation once `pose` is sized: root from the
    /// `Locator`, pelvis and spine from `upperBodyGroup`, legs by two-bone IK to the foot
    /// controls (knee pole along the toes, turned by `knee_out`), arms by two-bone IK to
    /// the hand targets (elbows pointing back), head and ears from their controls.
    pub fn solve_into(&self, controls: &Controls, pose: &mut Pose) {
        let n = self.skeleton.joints.len();
        pose.world.resize(n, JointTransform::IDENTITY);
        pose.local.resize(n, JointTransform::IDENTITY);
        let joints = &self.skeleton.joints;
        let dims = &self.skeleton.dims;
        let offset = |j: JointId| joints[j.index()].rest_offset;
        let w = &mut pose.world;
        let set = |w: &mut Vec<JointTransform>, j: JointId, translation: Vec3, rotation: Quat| {
            w[j.index()] = JointTransform { translation, rotation };
        };
        let follow = |w: &mut Vec<JointTransform>, j: JointId, parent: JointId, extra: Quat| {
            let p = w[parent.index()];
            w[j.index()] = JointTransform { translation: p.point(offset(j)), rotation: p.rotation * extra };
        };

        set(w, JointId::Root, controls.locator.position, Quat::from_rotation_y(controls.locator.yaw));
        let torso = controls.upper_body.rotation();
        set(w, JointId::Pelvis, controls.upper_body.position, torso);
        follow(w, JointId::Spine, JointId::Pelvis, Quat::IDENTITY);
        follow(w, JointId::Chest, JointId::Spine, Quat::IDENTITY);
        follow(w, JointId::Neck, JointId::Chest, Quat::IDENTITY);
        follow(w, JointId::Head, JointId::Neck, controls.head.rotation());
        follow(w, JointId::LeftEar, JointId::Head, controls.left_ear.rotation());
        follow(w, JointId::RightEar, JointId::Head, controls.right_ear.rotation());

        for side in Side::BOTH {
            let [shoulder, elbow, wrist] = JointId::arm(side);
            let chest = w[JointId::Chest.index()];
            let root = chest.point(offset(shoulder));
            let target = root + chest.rotation * controls.arm(side).hand;
            let back = chest.rotation * Vec3::NEG_Z;
            let s = solve_two_bone(root, target, self.skeleton.upper_arm, self.skeleton.forearm, back);
            let front = chest.rotation * Vec3::Z;
            set(w, shoulder, root, bone_rotation(root, s.mid, front));
            set(w, elbow, s.mid, bone_rotation(s.mid, s.end, front));
            set(w, wrist, s.end, w[elbow.index()].rotation);

            let [hip, knee, ankle, toes] = JointId::leg(side);
            let foot = controls.foot(side);
            let pelvis = w[JointId::Pelvis.index()];
            let root = pelvis.point(offset(hip));
            let target = foot.ankle(dims);
            let axis = (target - root).normalize_or(Vec3::NEG_Y);
            let pole = Quat::from_axis_angle(axis, -side.sign() * foot.knee_out) * foot.forward();
            let s = solve_two_bone(root, target, dims.thigh, dims.shin, pole);
            set(w, hip, root, bone_rotation(root, s.mid, pole));
            set(w, knee, s.mid, bone_rotation(s.mid, s.end, pole));
            let foot_rot = foot.rotation();
            set(w, ankle, s.end, foot_rot);
            let ball = s.end + foot_rot * offset(toes);
            set(w, toes, ball, Quat::from_rotation_y(foot.yaw));
        }

        for (i, joint) in joints.iter().enumerate() {
            pose.local[i] = match joint.parent {
                Some(p) => pose.world[p].inverse().mul(&pose.world[i]),
                None => pose.world[i],
            };
        }
    }
}

impl Default for Rig {
    fn default() -> Self {
        Self::new(Skeleton::default())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::dims::BodyDims;

    #[test]
    fn standing_pose_puts_balls_on_the_controls_and_keeps_lengths() {
        let rig = Rig::default();
        let dims = BodyDims::default();
        let controls = Controls::standing(&dims, 0.4);
        let pose = rig.solve(&controls);
        for side in Side::BOTH {
            let [hip, knee, ankle, toes] = JointId::leg(side);
            let (h, k, a) = (pose.world(hip).translation, pose.world(knee).translation, pose.world(ankle).translation);
            assert!(((k - h).length() - dims.thigh).abs() < 1e-4);
            assert!(((a - k).length() - dims.shin).abs() < 1e-4);
            assert!((pose.world(toes).translation - controls.foot(side).position).length() < 1e-4);
            // The knee bends forward, towards the toes.
            let axis = (a - h).normalize();
            let bend = k - h - axis * axis.dot(k - h);
            assert!(bend.dot(controls.foot(side).forward()) > 0.0);
        }
        // Locals compose back to worlds.
        for (i, joint) in rig.skeleton.joints.iter().enumerate() {
            if let Some(p) = joint.parent {
                let w = pose.world[p].mul(&pose.local[i]);
                assert!((w.translation - pose.world[i].translation).length() < 1e-4);
            }
        }
        let wrist = pose.world(JointId::LeftWrist).translation;
        let shoulder = pose.world(JointId::LeftShoulder).translation;
        assert!((wrist - shoulder - controls.left_arm.hand).length() < 1e-4);
    }

    #[test]
    fn solve_into_reuses_the_pose() {
        let rig = Rig::default();
        let controls = Controls::standing(&rig.skeleton.dims, 0.3);
        let mut pose = Pose::new(&rig.skeleton);
        let cap = pose.world.capacity();
        rig.solve_into(&controls, &mut pose);
        assert_eq!(pose.world.capacity(), cap);
        assert_eq!(pose, rig.solve(&controls));
    }
}
