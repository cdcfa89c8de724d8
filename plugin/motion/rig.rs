//! Solving the built-in character: controls in, joint transforms out.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::controls::{Controls, Side};
use super::ik::{Chainsx4, Front, solve_two_bone_rotations};
use super::lanes::{F4, LANES, Quatx4, Vec3x4, gather};
use super::skeleton::{JointId, Skeleton};

/// A joint's rigid transform (no scale).
///
/// The four bytes after the translation are a field held at zero rather than padding:
/// SIMD code loads the translation as four lanes, and leftover bits in the fourth can be
/// a subnormal float, which makes every operation on the lane a hundred times slower.
#[derive(Clone, Copy, PartialEq, Serialize, Deserialize)]
#[repr(C)]
pub struct JointTransform {
    /// Position in the outer frame (the parent's, or stage space), metres.
    pub translation: Vec3,
    #[serde(skip)]
    zero_lane: f32,
    /// Orientation in the outer frame.
    pub rotation: Quat,
}

impl std::fmt::Debug for JointTransform {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("JointTransform")
            .field("translation", &self.translation)
            .field("rotation", &self.rotation)
            .finish()
    }
}

impl JointTransform {
    /// No translation and no rotation.
    pub const IDENTITY: Self = Self::new(Vec3::ZERO, Quat::IDENTITY);

    /// The transform that moves by `translation` (metres) and turns by `rotation`.
    pub const fn new(translation: Vec3, rotation: Quat) -> Self {
        Self { translation, zero_lane: 0.0, rotation }
    }

    /// `self ∘ other`: `other` expressed in `self`'s frame, taken to the outer frame.
    pub fn mul(&self, other: &JointTransform) -> JointTransform {
        JointTransform::new(self.translation + self.rotation * other.translation, self.rotation * other.rotation)
    }

    /// A point of this frame in the outer frame.
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.translation + self.rotation * p
    }

    /// The inverse transform.
    pub fn inverse(&self) -> JointTransform {
        let r = self.rotation.inverse();
        JointTransform::new(r * -self.translation, r)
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
    /// Every joint at its rest offset with no rotation: what joints no control turns keep.
    rest: [JointTransform; JointId::ALL.len()],
    relaxed_arms: [ArmLocals; 2],
}

impl Rig {
    /// A rig for `skeleton` (normally [`Skeleton::built_in`]); solves the relaxed arms once.
    pub fn new(skeleton: Skeleton) -> Self {
        let rest = JointId::ALL.map(|j| {
            JointTransform::new(
                skeleton.joints.get(j.index()).map_or(Vec3::ZERO, |joint| joint.rest_offset),
                Quat::IDENTITY,
            )
        });
        let relaxed_arms =
            Side::BOTH.map(|side| solve_arm(&skeleton, &rest, side, Controls::relaxed_hand(side, &skeleton.dims)));
        Self { skeleton, rest, relaxed_arms }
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
        self.skeleton.world_into(&pose.local, &mut pose.world);
    }

    /// Writes each joint's transform in its parent's frame (what entity `Transform`s
    /// take) into `local`, indexed by [`JointId::index`]; a slice of the wrong length is
    /// left as it is. Root from the `Locator`, pelvis and spine from `upperBodyGroup`, legs
    /// by two-bone IK (solved in the pelvis frame) to the foot controls with the knee pole
    /// along the toes turned by `knee_out`, arms by two-bone IK to the hand targets (elbows
    /// pointing back), head and ears from their controls; the toes stay flat on the floor
    /// when the heel is raised. The cheapest way to drive entities: no stage-space
    /// transforms are computed. Many dancers solve faster together, with
    /// [`Rig::solve_locals`] or [`Rig::solve_each`].
    pub fn solve_local_into(&self, controls: &Controls, local: &mut [JointTransform]) {
        LaneGroup::default().push(self, controls, local);
    }

    /// [`Rig::solve_local_into`] for every `(controls, local)` pair, four dancers at a
    /// time: the legs and the body of four dancers are solved together, one per SIMD
    /// lane, for about the cost of one.
    pub fn solve_locals<'a>(&'a self, dancers: impl IntoIterator<Item = (&'a Controls, &'a mut [JointTransform])>) {
        Self::solve_each(dancers.into_iter().map(|(controls, local)| (self, controls, local)));
    }

    /// [`Rig::solve_locals`] for dancers that may each have their own rig (their own
    /// size): four at a time whatever their rigs.
    pub fn solve_each<'a>(dancers: impl IntoIterator<Item = (&'a Rig, &'a Controls, &'a mut [JointTransform])>) {
        let mut group = LaneGroup::default();
        for (rig, controls, local) in dancers {
            group.push(rig, controls, local);
        }
    }

    /// Joint `j` at its rest offset, turned by `rotation`.
    fn turned(&self, j: JointId, rotation: Quat) -> JointTransform {
        JointTransform::new(self.rest[j.index()].translation, rotation)
    }

    /// Solves the dancers in `lanes`, each with its rig (the first is always there;
    /// empty lanes compute a copy of it and are not written).
    fn solve_lanes(lanes: &mut [Option<(&Rig, &Controls, &mut Locals)>; LANES]) {
        let Some(first) = lanes[0].as_ref().map(|(r, c, _)| (*r, *c)) else { return };
        let dancers: [(&Rig, &Controls); LANES] =
            std::array::from_fn(|i| lanes[i].as_ref().map_or(first, |(r, c, _)| (*r, *c)));
        let c = |i: usize| dancers[i].1;
        let dims = |i: usize| &dancers[i].0.skeleton.dims;
        let root = Quatx4::about_y(gather(|i| c(i).locator.yaw));
        let (root_position, pelvis_position) =
            (Vec3x4::gather(|i| c(i).locator.position), Vec3x4::gather(|i| c(i).upper_body.position));
        let pelvis =
            Quatx4::about_y(gather(|i| c(i).upper_body.yaw)) * Quatx4::about_x(gather(|i| c(i).upper_body.pitch));
        let to_root = root.conjugate();
        let (pelvis_translation, pelvis_rotation) = (to_root.rotate(pelvis_position - root_position), to_root * pelvis);

        // The legs in the pelvis's frame.
        let to_pelvis = pelvis.conjugate();
        let ankle_offset = Vec3x4::gather(|i| Vec3::new(0.0, -dims(i).ankle_height, dims(i).ball_forward));
        let lengths = (gather(|i| dims(i).thigh), gather(|i| dims(i).shin));
        let mut legs = [[[Quat::IDENTITY; LANES]; 4]; 2];
        for side in Side::BOTH {
            let foot = |i: usize| c(i).foot(side);
            let turn = Quatx4::about_y(gather(|i| foot(i).yaw));
            let raise = Quatx4::about_x(gather(|i| foot(i).pitch));
            let foot_rotation = turn * raise;
            let ankle = Vec3x4::gather(|i| foot(i).position) - foot_rotation.rotate(ankle_offset);
            // Where the toes point: `turn * Z` from the half-angle quaternion.
            let two = F4::splat(2.0);
            let toes_forward = Vec3x4 { x: two * turn.y * turn.w, y: F4::ZERO, z: F4::ONE - two * turn.y * turn.y };
            let hip = JointId::leg(side)[0].index();
            let chain = Chainsx4::new(
                Vec3x4::gather(|i| dancers[i].0.rest[hip].translation),
                to_pelvis.rotate(ankle - pelvis_position),
                lengths,
                to_pelvis.rotate(toes_forward),
                gather(|i| -side.sign() * foot(i).knee_out),
            );
            let bones = chain.rotations(F4::splat(Front::Bend.sign()));
            // The foot keeps its control's rotation; the toes stay flat, undoing the raise.
            let ankle_rotation = bones.lower.conjugate() * (to_pelvis * foot_rotation);
            legs[side.index()] = [bones.upper, bones.hinge, ankle_rotation, raise.conjugate()].map(|q| q.lanes());
        }
        let (root, pelvis_translation, pelvis_rotation) =
            (root.lanes(), pelvis_translation.lanes(), pelvis_rotation.lanes());

        for (i, lane) in lanes.iter_mut().enumerate() {
            let Some((rig, controls, local)) = lane else { continue };
            local[JointId::Root.index()] = JointTransform::new(controls.locator.position, root[i]);
            local[JointId::Pelvis.index()] = JointTransform::new(pelvis_translation[i], pelvis_rotation[i]);
            for side in Side::BOTH {
                for (j, rotations) in JointId::leg(side).into_iter().zip(&legs[side.index()]) {
                    local[j.index()] = rig.turned(j, rotations[i]);
                }
            }
            rig.solve_upper_body(controls, local);
        }
    }

    /// The joints above the pelvis, one dancer at a time: spine, head and ears from their
    /// controls, arms from the relaxed solution or by IK.
    fn solve_upper_body(&self, controls: &Controls, local: &mut Locals) {
        let rest = &self.rest;
        for j in [JointId::Spine, JointId::Chest, JointId::Neck] {
            local[j.index()] = rest[j.index()];
        }
        local[JointId::Head.index()] = self.turned(JointId::Head, controls.head.rotation());
        local[JointId::LeftEar.index()] = self.turned(JointId::LeftEar, controls.left_ear.rotation());
        local[JointId::RightEar.index()] = self.turned(JointId::RightEar, controls.right_ear.rotation());
        for side in Side::BOTH {
            let hand = controls.arm(side).hand;
            let cached = &self.relaxed_arms[side.index()];
            let solved;
            let arm = if cached.hand == hand {
                cached
            } else {
                solved = solve_arm(&self.skeleton, rest, side, hand);
                &solved
            };
            for (j, t) in JointId::arm(side).into_iter().zip(&arm.joints) {
                local[j.index()] = *t;
            }
        }
    }
}

/// Every joint's local transform, indexed by [`JointId::index`].
type Locals = [JointTransform; JointId::ALL.len()];

/// Dancers waiting to be solved together: a group is solved as soon as it holds
/// [`LANES`] dancers, and what is left when it is dropped. A slice of the wrong length
/// for its rig is skipped.
#[derive(Default)]
pub(crate) struct LaneGroup<'a> {
    lanes: [Option<(&'a Rig, &'a Controls, &'a mut Locals)>; LANES],
    len: usize,
}

impl<'a> LaneGroup<'a> {
    pub(crate) fn push(&mut self, rig: &'a Rig, controls: &'a Controls, local: &'a mut [JointTransform]) {
        let Ok(local) = <&mut Locals>::try_from(local) else { return };
        self.lanes[self.len] = Some((rig, controls, local));
        self.len += 1;
        if self.len == LANES {
            self.solve();
        }
    }

    fn solve(&mut self) {
        if self.len > 0 {
            Rig::solve_lanes(&mut self.lanes);
        }
        self.lanes.iter_mut().for_each(|lane| *lane = None);
        self.len = 0;
    }
}

impl Drop for LaneGroup<'_> {
    fn drop(&mut self) {
        self.solve();
    }
}

/// Two-bone IK for an arm in the chest's frame: shoulder, elbow and wrist locals reaching
/// for `hand` (relative to the shoulder), the elbow pointing back.
fn solve_arm(skeleton: &Skeleton, rest: &[JointTransform], side: Side, hand: Vec3) -> ArmLocals {
    let [shoulder, elbow, wrist] = JointId::arm(side).map(|j| rest[j.index()]);
    let lengths = (skeleton.upper_arm, skeleton.forearm);
    let root = shoulder.translation;
    let chain = solve_two_bone_rotations(root, root + hand, lengths, Vec3::NEG_Z, 0.0, Front::AwayFromBend);
    let joints = [
        JointTransform { rotation: chain.upper, ..shoulder },
        JointTransform { rotation: chain.hinge, ..elbow },
        wrist,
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

    #[test]
    fn solving_in_lanes_gives_each_dancer_its_own_pose() {
        let rig = Rig::default();
        let dims = rig.skeleton().dims;
        // Different dancers: turned, leaning, feet apart and raised, knees out, arms up.
        let dancer = |k: usize| {
            let k = k as f32;
            let mut c = Controls::standing(&dims, 0.1 * k);
            c.locator.yaw = 0.7 * k - 2.0;
            c.upper_body.yaw = c.locator.yaw + 0.1;
            c.upper_body.pitch = 0.05 * k;
            c.upper_body.position.y -= 0.01 * k;
            c.left_leg.position += Vec3::new(0.02 * k, 0.03 * (k % 3.0), -0.01 * k);
            c.right_leg.pitch = 0.1 * (k % 4.0);
            c.right_leg.knee_out = 0.05 * k;
            c.left_arm.hand = Vec3::new(0.1, 0.1 * k - 0.4, 0.2);
            c
        };
        for count in 0..=9 {
            let controls: Vec<Controls> = (0..count).map(dancer).collect();
            let mut together = vec![vec![JointTransform::IDENTITY; 22]; count];
            rig.solve_locals(controls.iter().zip(together.iter_mut().map(Vec::as_mut_slice)));
            for (c, pose) in controls.iter().zip(&together) {
                let mut alone = vec![JointTransform::IDENTITY; 22];
                rig.solve_local_into(c, &mut alone);
                assert_eq!(pose, &alone, "{count} dancers");
            }
        }
        // Dancers of three sizes in the same lane groups: each gets its own rig's pose.
        let rigs = [0.8, 0.9, 1.05].map(|leg| Rig::new(Skeleton::built_in(BodyDims::from_leg_length(leg))));
        let controls: Vec<Controls> = (0..7).map(dancer).collect();
        let mut together = vec![vec![JointTransform::IDENTITY; 22]; 7];
        let mixed = controls.iter().zip(together.iter_mut()).enumerate();
        Rig::solve_each(mixed.map(|(k, (c, local))| (&rigs[k % 3], c, local.as_mut_slice())));
        for (k, (c, pose)) in controls.iter().zip(&together).enumerate() {
            let mut alone = vec![JointTransform::IDENTITY; 22];
            rigs[k % 3].solve_local_into(c, &mut alone);
            assert_eq!(pose, &alone, "dancer {k}");
        }
        // A slice of the wrong length is skipped, not solved into.
        let c = dancer(1);
        let mut short = vec![JointTransform::IDENTITY; 5];
        let mut right = vec![JointTransform::IDENTITY; 22];
        rig.solve_locals([(&c, short.as_mut_slice()), (&c, right.as_mut_slice())]);
        assert!(short.iter().all(|j| *j == JointTransform::IDENTITY));
        assert_ne!(right[JointId::LeftKnee.index()], JointTransform::IDENTITY);
    }
}
