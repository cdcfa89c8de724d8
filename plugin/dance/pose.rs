//! Solving each dancer's skeleton from its controls (two-bone IK for legs and
//! arms) and writing the joints' transforms.

use std::sync::Arc;

use bevy::prelude::*;

use super::{DancerControls, DancerPose};
use crate::motion::rig::LaneGroup;
use crate::motion::{JointTransform, Rig};

/// The joint entities of a dancer's skeleton, by [`JointId::index`](crate::motion::JointId::index).
#[derive(Component, Reflect, Clone, Debug)]
#[reflect(Component, Debug, Clone, from_reflect = false)]
pub struct DancerRig {
    /// The skeleton the joints are solved with (shared by every dancer of the same size).
    #[reflect(ignore)]
    pub rig: Arc<Rig>,
    /// The joint entities, by [`JointId::index`](crate::motion::JointId::index).
    pub joints: Vec<Entity>,
}

/// Solves every dancer with a rig, in parallel, four dancers at a time
/// ([`Rig::solve_each`]; each thread fills its own group). Allocates nothing once poses
/// are sized.
pub(crate) fn solve_poses(mut dancers: Query<(&DancerRig, &DancerControls, &mut DancerPose)>) {
    dancers.par_iter_mut().for_each_init(LaneGroup::default, |group, (rig, controls, pose)| {
        let pose = pose.into_inner();
        let joints = rig.joints.len();
        if pose.0.len() != joints {
            pose.0.resize(joints, JointTransform::IDENTITY);
        }
        // Local transforms only: the joint entities' transform propagation computes the rest.
        group.push(&rig.rig, &controls.0, &mut pose.0);
    });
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
