//! Meshes for the built-in character (the `render` feature): one per solid of
//! [`body_shapes`] (a capsule along every bone, a head, flat feet, ears when asked
//! for), the same solids the glTF exporter writes. The meshes hang under the joint
//! entities, so posing the joints moves them.

use bevy::prelude::*;

use crate::dance::DancerRig;
use crate::export::{BodyMaterial, ShapeKind, body_shapes};

/// How a dancer with the built-in character looks. Optional: dancers without it
/// get [`CharacterLook::default`].
#[derive(Component, Reflect, Clone, Debug)]
#[reflect(Component, Debug, Clone, Default)]
pub struct CharacterLook {
    /// The torso's and head's colour.
    pub body: Color,
    /// The arms' and legs' colour.
    pub limbs: Color,
    /// Long ears (the thesis's rabbit character), off for people.
    pub ears: bool,
}

impl Default for CharacterLook {
    fn default() -> Self {
        let [r, g, b] = BodyMaterial::Body.srgb();
        let [lr, lg, lb] = BodyMaterial::Limbs.srgb();
        Self { body: Color::srgb(r, g, b), limbs: Color::srgb(lr, lg, lb), ears: false }
    }
}

/// Dancers with the built-in character that just got a rig (their first, or one of a new size).
type NewBuiltinRigs = (Changed<DancerRig>, Without<super::CustomCharacter>);

/// Adds meshes under the joints of every dancer that just got a rig.
pub(crate) fn add_character_visuals(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    dancers: Query<(Entity, &DancerRig, Option<&CharacterLook>), NewBuiltinRigs>,
) {
    for (dancer, rig, look) in &dancers {
        let look = look.cloned().unwrap_or_default();
        let material = |base_color, part: BodyMaterial| StandardMaterial {
            base_color,
            perceptual_roughness: part.roughness(),
            ..default()
        };
        let body = materials.add(material(look.body, BodyMaterial::Body));
        let limbs = materials.add(material(look.limbs, BodyMaterial::Limbs));
        commands.entity(dancer).insert_if_new(Visibility::default());
        let skeleton = rig.rig.skeleton();
        for entity in &rig.joints {
            commands.entity(*entity).insert(Visibility::default());
        }
        for shape in body_shapes(skeleton, look.ears) {
            let mesh = match shape.kind {
                ShapeKind::Capsule { radius, half_length } => meshes.add(Capsule3d { radius, half_length }),
                ShapeKind::Cuboid { size } => meshes.add(Cuboid::from_size(size)),
                ShapeKind::Sphere { radius } => meshes.add(Sphere::new(radius)),
            };
            let material = match shape.material {
                BodyMaterial::Body => body.clone(),
                BodyMaterial::Limbs => limbs.clone(),
            };
            commands.spawn((
                Mesh3d(mesh),
                MeshMaterial3d(material),
                Transform::from_translation(shape.translation).with_rotation(shape.rotation),
                ChildOf(rig.joints[shape.joint.index()]),
            ));
        }
    }
}
