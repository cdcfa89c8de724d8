//! Spawning the built-in skeleton under each dancer that has no character of its own.

use std::collections::HashMap;
use std::sync::Arc;

use bevy::prelude::*;

use crate::dance::{Dancer, DancerRig};
use crate::motion::{BodyDims, Rig, Skeleton};

/// Put this on a dancer whose character the game provides, so the built-in one is not spawned.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct CustomCharacter;

/// One rig per leg length, shared by every dancer of that size.
#[derive(Resource, Default)]
pub struct RigCache {
    rigs: HashMap<u32, Arc<Rig>>,
}

impl RigCache {
    pub fn rig(&mut self, leg_length: f32) -> Arc<Rig> {
        self.rigs
            .entry(leg_length.to_bits())
            .or_insert_with(|| Arc::new(Rig::new(Skeleton::built_in(BodyDims::from_leg_length(leg_length)))))
            .clone()
    }
}

/// New dancers that want the built-in character.
type NewBuiltinDancers = (Added<Dancer>, Without<DancerRig>, Without<CustomCharacter>);

/// Gives new dancers the built-in skeleton: joint entities in the skeleton's
/// hierarchy, the root a child of the dancer, each at its rest offset.
pub(crate) fn spawn_builtin_characters(
    mut commands: Commands,
    mut rigs: ResMut<RigCache>,
    dancers: Query<(Entity, &Dancer), NewBuiltinDancers>,
) {
    for (dancer_entity, dancer) in &dancers {
        let rig = rigs.rig(dancer.leg_length);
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
