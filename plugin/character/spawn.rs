//! Spawning the built-in skeleton under each dancer that has no character of its own.

use std::collections::HashMap;
use std::sync::Arc;

use bevy::prelude::*;

use crate::dance::{Dancer, DancerRig};
use crate::motion::{BodyDims, Rig, Skeleton};

/// Put this on a dancer whose character the game provides, so the built-in one is not spawned.
#[derive(Component, Reflect, Clone, Copy, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct CustomCharacter;

/// One rig per leg length, shared by every dancer of that size.
#[derive(Resource, Default)]
pub struct RigCache {
    rigs: HashMap<u32, Arc<Rig>>,
}

impl RigCache {
    /// The built-in skeleton's rig for a dancer whose legs are `leg_length` metres long
    /// (the same `Arc` for every dancer of that size).
    pub fn rig(&mut self, leg_length: f32) -> Arc<Rig> {
        self.rigs
            .entry(leg_length.to_bits())
            .or_insert_with(|| Arc::new(Rig::new(Skeleton::built_in(BodyDims::from_leg_length(leg_length)))))
            .clone()
    }
}

/// Dancers that are new or changed and want the built-in character.
type BuiltinDancers = (Or<(Added<Dancer>, Changed<Dancer>)>, Without<CustomCharacter>);

/// Gives every new dancer the built-in skeleton (joint entities in the skeleton's
/// hierarchy, the root a child of the dancer, each at its rest offset), and a new one of the
/// new size to a dancer whose `leg_length` changed.
pub(crate) fn spawn_builtin_characters(
    mut commands: Commands,
    mut rigs: ResMut<RigCache>,
    dancers: Query<(Entity, &Dancer, Option<&DancerRig>), BuiltinDancers>,
) {
    for (dancer_entity, dancer, old) in &dancers {
        let rig = rigs.rig(dancer.leg_length);
        if let Some(old) = old {
            if Arc::ptr_eq(&old.rig, &rig) {
                continue;
            }
            // Another size: bones of other lengths, so other joints and meshes.
            if let Some(&root) = old.joints.first() {
                commands.entity(root).despawn();
            }
        }
        let mut joints: Vec<Entity> = Vec::with_capacity(rig.skeleton().joints.len());
        for joint in &rig.skeleton().joints {
            let parent = joint.parent.map_or(dancer_entity, |p| joints[p]);
            let offset = Vec3::from_array(joint.rest_offset.to_array());
            let entity = commands
                .spawn((Name::new(joint.name.clone()), Transform::from_translation(offset), ChildOf(parent)))
                .id();
            joints.push(entity);
        }
        commands.entity(dancer_entity).insert(DancerRig { rig, joints });
    }
}
