//! Scene objects of a `.groove` dance — the drum a Drum move hits, the drumsticks
//! the hands hold and ThrowObject tosses — as child entities of the dancer, moved
//! every frame with the dance.

use std::sync::Arc;

use bevy::prelude::*;

use super::DancerControls;
use crate::choreo::groove::{ObjectPose, SceneMotion};
use crate::dance::Choreography;

/// The props of a groove dancer: their motion (shared by every dancer of the same
/// dance), this frame's poses, and the child entities that show them.
#[derive(Component, Reflect, Clone, Debug)]
#[reflect(Component, Debug, Clone, from_reflect = false)]
pub struct DanceProps {
    /// How every object moves over the dance.
    #[reflect(ignore)]
    pub scene: Arc<SceneMotion>,
    /// Each object's pose at the dance's current time, in the dancer's space.
    pub poses: Vec<ObjectPose>,
    /// One entity per object, in [`SceneMotion::objects`] order, each named after its object.
    pub entities: Vec<Entity>,
}

/// Marks a prop entity: which object of its dancer's [`DanceProps`] it shows.
#[derive(Component, Reflect, Clone, Copy, Debug)]
#[reflect(Component, Debug, Clone)]
pub struct DanceProp {
    /// The object's index in [`DanceProps::entities`] and [`SceneMotion::objects`].
    pub index: usize,
}

/// Gives a dancer its props (or new ones after its script changed).
pub(crate) fn attach_props(commands: &mut Commands, dancer: Entity, scene: Arc<SceneMotion>, old: Option<&DanceProps>) {
    if let Some(old) = old {
        for &entity in &old.entities {
            commands.entity(entity).despawn();
        }
    }
    let entities = scene
        .objects
        .iter()
        .enumerate()
        .map(|(index, object)| {
            commands
                .spawn((Name::new(object.name.clone()), DanceProp { index }, Transform::default(), ChildOf(dancer)))
                .id()
        })
        .collect();
    let poses = Vec::with_capacity(scene.objects.len());
    commands.entity(dancer).insert(DanceProps { scene, poses, entities });
}

/// Samples every dancer's props at its dance's time and moves their entities.
pub(crate) fn advance_props(
    mut dancers: Query<(&Choreography, &DancerControls, &mut DanceProps)>,
    mut props: Query<&mut Transform, With<DanceProp>>,
) {
    for (choreography, controls, mut dance_props) in &mut dancers {
        let dance_props = &mut *dance_props;
        dance_props.scene.sample_into(choreography.time(), &controls.0, &mut dance_props.poses);
        for (&entity, pose) in dance_props.entities.iter().zip(&dance_props.poses) {
            if let Ok(mut transform) = props.get_mut(entity) {
                transform.translation = Vec3::from_array(pose.position.to_array());
                transform.rotation = Quat::from_array(pose.rotation.to_array());
            }
        }
    }
}
