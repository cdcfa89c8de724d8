//! Solving each dancer's skeleton from its controls (two-bone IK for legs and
//! arms) and writing the joints' transforms.

use std::sync::Arc;

use bevy::prelude::*;

use super::{DancerControls, DancerPose};
use crate::motion::lanes::LANES;
use crate::motion::{JointTransform, Rig};

/// The joint entities of a dancer's skeleton, by [`JointId::index`](crate::motion::JointId::index).
#[derive(Component, Clone, Debug)]
pub struct DancerRig {
    pub rig: Arc<Rig>,
    pub joints: Vec<Entity>,
}

/// Solves every dancer with a rig, in parallel, four dancers at a time
/// ([`Rig::solve_each`]). Allocates nothing once poses are sized.
pub(crate) fn solve_poses(mut dancers: Query<(&DancerRig, &DancerControls, &mut DancerPose)>) {
    dancers.par_iter_mut().for_each_init(SolveBatch::default, |batch, (rig, controls, mut pose)| {
        let joints = rig.joints.len();
        if pose.0.len() != joints {
            pose.0.resize(joints, JointTransform::IDENTITY);
        }
        batch.push(&rig.rig, controls, pose);
    });
}

/// Dancers waiting to be solved together, up to [`LANES`]. They are solved when the
/// batch is full and when it is dropped (at the end of each thread's share of the query).
#[derive(Default)]
struct SolveBatch<'w> {
    dancers: [Option<(&'w Rig, &'w DancerControls, Mut<'w, DancerPose>)>; LANES],
    len: usize,
}

impl<'w> SolveBatch<'w> {
    fn push(&mut self, rig: &'w Rig, controls: &'w DancerControls, pose: Mut<'w, DancerPose>) {
        self.dancers[self.len] = Some((rig, controls, pose));
        self.len += 1;
        if self.len == LANES {
            self.solve();
        }
    }

    fn solve(&mut self) {
        // Local transforms only: the joint entities' transform propagation computes the rest.
        let dancers = self.dancers[..self.len].iter_mut().flatten();
        Rig::solve_each(dancers.map(|(rig, c, p)| (*rig, &c.0, p.0.as_mut_slice())));
        self.dancers.iter_mut().for_each(|d| *d = None);
        self.len = 0;
    }
}

impl Drop for SolveBatch<'_> {
    fn drop(&mut self) {
        self.solve();
    }
}

/// Copies solved joints into the joint entities' `Transform`s (each joint in its parent's space).
pub(crate) fn write_joint_transforms(dancers: Query<(&DancerRig, &DancerPose)>, mut joints: Query<&mut Transform>) {
    for (rig, pose) in &dancers {
        for (&entity, local) in rig.joints.iter().zip(&pose.0) {
            if let Ok(mut transform) = joints.get_mut(entity) {
                set_transform(&mut transform, local);
            }
        }
    }
}

/// Writes a motion-layer transform into an entity's `Transform` (scale untouched).
pub(crate) fn set_transform(transform: &mut Transform, joint: &JointTransform) {
    transform.translation = Vec3::from_array(joint.translation.to_array());
    transform.rotation = Quat::from_array(joint.rotation.to_array());
}
