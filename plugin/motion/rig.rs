//! Solving the built-in character: controls in, joint transforms out.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::controls::{Controls, Side, pitch_only, yaw_only, yaw_pitch};
use super::ik::{bone_rotation, hinge_rotation, solve_two_bone};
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

/// An arm solved in the chest's frame: the local transforms of shoulder, elbow, wrist.
#[derive(Clone, Copy, Debug, PartialEq)]
struct ArmLocals {
    hand: Vec3,
    joints: [JointTransform; 3],
}

/// The built-in character ready to solve: its skeleton plus IK. Arms holding the relaxed
/// pose (the Celtic style keeps them still) reuse a solution computed once.
#[derive(Clone, Debug, PartialEq)]
pub struct Rig {
    skeleton: Skeleton,
    relaxed_arms: [ArmLocals; 2],
}

impl Rig {
    pub fn new(skeleton: Skeleton) -> Self {
        let relaxed_arms =
            Side::BOTH.map(|side| solve_arm(&skeleton, side, Controls::relaxed_hand(side, &skeleton.dims)));
        Self { skeleton, relaxed_arms }
    }

    /// The skeleton this rig solves.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// Solves the pose for `controls` (allocates the pose; see [`Rig::solve_into`]).
    pub fn solve(&self, controls: &Controls) -> Pose {
        let mut pose = Pose::new(&self.skeleton);
        self.solve_into(controls, &mut pose);
        pose
    }

    /// Solves into an existing pose with no allocation once `pose` is sized: every joint's
    /// local transform ([`Rig::solve_local_into`]) and from them the stage-space ones.
    pub fn solve_into(&self, controls: &Controls, pose: &mut Pose) {
        let n = self.skeleton.joints.len();
        pose.world.resize(n, JointTransform::IDENTITY);
        pose.local.resize(n, JointTransform::IDENTITY);
        self.solve_local_into(controls, &mut pose.local);
        for (i, joint) in self.skeleton.joints.iter().enumerate() {
            pose.world[i] = match joint.parent {
                Some(p) => pose.world[p].mul(&pose.local[i]),
                None => pose.local[i],
            };
        }
    }

    /// Writes each joint's transform in its parent's frame (what entity `Transform`s
    /// take) into `local`, indexed by [`JointId::index`]; a slice of the wrong length is
    /// left as it is. Root from the `Locator`, pelvis and spine from `upperBodyGroup`, legs
    /// by two-bone IK (solved in the pelvis frame) to the foot controls with the knee pole
    /// along the toes turned by `knee_out`, arms by two-bone IK to the hand targets (elbows
    /// pointing back), head and ears from their controls; the toes stay flat on the floor
    /// when the heel is raised. The cheapest way to drive entities: no stage-space
    /// transforms are computed.
    pub fn solve_local_into(&self, controls: &Controls, local: &mut [JointTransform]) {
        if local.len() != self.skeleton.joints.len() {
            return;
        }
        let joints = &self.skeleton.joints;
        let dims = &self.skeleton.dims;
        let offset = |j: JointId| joints[j.index()].rest_offset;
        let at = |j: JointId, rotation: Quat| JointTransform { translation: offset(j), rotation };
        let mut set = |j: JointId, t: JointTransform| local[j.index()] = t;

        let root =
            JointTransform { translation: controls.locator.position, rotation: yaw_pitch(controls.locator.yaw, 0.0) };
        let pelvis =
            JointTransform { translation: controls.upper_body.position, rotation: controls.upper_body.rotation() };
        set(JointId::Root, root);
        set(JointId::Pelvis, root.inverse().mul(&pelvis));
        for j in [JointId::Spine, JointId::Chest, JointId::Neck] {
            set(j, at(j, Quat::IDENTITY));
        }
        set(JointId::Head, at(JointId::Head, controls.head.rotation()));
        set(JointId::LeftEar, at(JointId::LeftEar, controls.left_ear.rotation()));
        set(JointId::RightEar, at(JointId::RightEar, controls.right_ear.rotation()));

        for side in Side::BOTH {
            let hand = controls.arm(side).hand;
            let cached = &self.relaxed_arms[side.index()];
            let arm = if cached.hand == hand { *cached } else { solve_arm(&self.skeleton, side, hand) };
            for (j, t) in JointId::arm(side).into_iter().zip(arm.joints) {
                set(j, t);
            }
        }

        // The legs in the pelvis's frame.
        let to_pelvis = pelvis.inverse();
        for side in Side::BOTH {
            let [hip, knee, ankle, toes] = JointId::leg(side);
            let foot = controls.foot(side);
            let root = offset(hip);
            let (turn, raise) = (yaw_only(foot.yaw), pitch_only(foot.pitch));
            let foot_rot = turn * raise;
            let target = to_pelvis.point(foot.ankle_with(foot_rot, dims));
            let forward = to_pelvis.rotation * (turn * Vec3::Z);
            let pole = if foot.knee_out == 0.0 {
                forward
            } else {
                let axis = (target - root).normalize_or(Vec3::NEG_Y);
                Quat::from_axis_angle(axis, -side.sign() * foot.knee_out) * forward
            };
            let s = solve_two_bone(root, target, dims.thigh, dims.shin, pole);
            let thigh_rot = bone_rotation(root, s.mid, dims.thigh, pole);
            let knee_rot = hinge_rotation(thigh_rot, (s.end - s.mid) / dims.shin);
            let foot_in_pelvis = to_pelvis.rotation * foot_rot;
            set(hip, at(hip, thigh_rot));
            set(knee, at(knee, knee_rot));
            set(ankle, at(ankle, (thigh_rot * knee_rot).inverse() * foot_in_pelvis));
            // Toes flat: undo the heel raise.
            set(toes, at(toes, raise.conjugate()));
        }
    }
}

/// Two-bone IK for an arm in the chest's frame: shoulder, elbow and wrist locals reaching
/// for `hand` (relative to the shoulder), the elbow pointing back.
fn solve_arm(skeleton: &Skeleton, side: Side, hand: Vec3) -> ArmLocals {
    let [shoulder, elbow, wrist] = JointId::arm(side);
    let offset = |j: JointId| skeleton.joints[j.index()].rest_offset;
    let (upper, fore) = (skeleton.upper_arm, skeleton.forearm);
    let root = offset(shoulder);
    let s = solve_two_bone(root, root + hand, upper, fore, Vec3::NEG_Z);
    let upper_rot = bone_rotation(root, s.mid, upper, Vec3::Z);
    let elbow_rot = hinge_rotation(upper_rot, (s.end - s.mid) / fore);
    let joints = [
        JointTransform { translation: root, rotation: upper_rot },
        JointTransform { translation: offset(elbow), rotation: elbow_rot },
        JointTransform { translation: offset(wrist), rotation: Quat::IDENTITY },
    ];
    ArmLocals { hand, joints }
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
        for (i, joint) in rig.skeleton().joints.iter().enumerate() {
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
    fn arms_reach_any_hand_target_not_only_the_relaxed_one() {
        let rig = Rig::default();
        let mut controls = Controls::standing(&rig.skeleton().dims, 0.3);
        controls.left_arm.hand = Vec3::new(0.2, 0.1, 0.3);
        controls.upper_body.yaw = 0.8;
        let pose = rig.solve(&controls);
        let chest = pose.world(JointId::Chest).rotation;
        let wrist = pose.world(JointId::LeftWrist).translation;
        let shoulder = pose.world(JointId::LeftShoulder).translation;
        assert!((wrist - shoulder - chest * controls.left_arm.hand).length() < 1e-4);
        let elbow = pose.world(JointId::LeftElbow).translation;
        assert!(((elbow - shoulder).length() - rig.skeleton().upper_arm).abs() < 1e-4);
        assert!(((wrist - elbow).length() - rig.skeleton().forearm).abs() < 1e-4);
    }

    #[test]
    fn solve_into_reuses_the_pose() {
        let rig = Rig::default();
        let controls = Controls::standing(&rig.skeleton().dims, 0.3);
        let mut pose = Pose::new(rig.skeleton());
        let cap = pose.world.capacity();
        rig.solve_into(&controls, &mut pose);
        assert_eq!(pose.world.capacity(), cap);
        assert_eq!(pose, rig.solve(&controls));
    }
}
