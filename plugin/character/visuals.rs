//! Meshes for the built-in character (the `render` feature): a capsule along
//! every bone, a head, flat feet, ears when asked for. The meshes hang under the
//! joint entities, so posing the joints moves them.

use bevy::prelude::*;

use crate::dance::DancerRig;
use crate::motion::JointId;

/// How a dancer with the built-in character looks. Optional: dancers without it
/// get [`CharacterLook::default`].
#[derive(Component, Clone, Debug)]
pub struct CharacterLook {
    pub body: Color,
    pub limbs: Color,
    /// Long ears (the thesis's rabbit character), off for people.
    pub ears: bool,
}

impl Default for CharacterLook {
    fn default() -> Self {
        Self { body: Color::srgb(0.8, 0.25, 0.2), limbs: Color::srgb(0.9, 0.8, 0.7), ears: false }
    }
}

/// Adds meshes under the joints of every dancer that just got its rig.
pub(crate) fn add_character_visuals(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
    dancers: Query<(Entity, &DancerRig, Option<&CharacterLook>), Added<DancerRig>>,
) {
    for (dancer, rig, look) in &dancers {
        let look = look.cloned().unwrap_or_default();
        let body = materials.add(StandardMaterial { base_color: look.body, perceptual_roughness: 0.7, ..default() });
        let limbs = materials.add(StandardMaterial { base_color: look.limbs, perceptual_roughness: 0.8, ..default() });
        commands.entity(dancer).insert_if_new(Visibility::default());
        let skeleton = rig.rig.skeleton();
        let scale = skeleton.dims.leg;
        for (index, joint) in skeleton.joints.iter().enumerate() {
            let entity = rig.joints[index];
            commands.entity(entity).insert(Visibility::default());
            let Some(parent) = joint.parent else { continue };
            let id = JointId::ALL[index];
            let is_ear = matches!(id, JointId::LeftEar | JointId::RightEar);
            if is_ear && !look.ears {
                continue;
            }
            let offset = Vec3::from_array(joint.rest_offset.to_array());
            let length = offset.length();
            if length < 1e-4 {
                continue;
            }
            let torso = matches!(id, JointId::Spine | JointId::Chest | JointId::Neck);
            let radius = if torso {
                0.11 * scale
            } else if is_ear {
                0.025 * scale
            } else {
                0.045 * scale
            };
            let material = if torso { body.clone() } else { limbs.clone() };
            // A bone from the parent joint to this one, in the parent's frame.
            let mesh = if matches!(id, JointId::LeftToes | JointId::RightToes) {
                meshes.add(Cuboid::new(0.09 * scale, 0.05 * scale, length + 0.05 * scale))
            } else {
                meshes.add(Capsule3d::new(radius, (length - radius).max(0.0)))
            };
            let rotation = if matches!(id, JointId::LeftToes | JointId::RightToes) {
                Quat::from_rotation_arc(Vec3::Z, Vec3::new(0.0, 0.0, offset.z.signum()))
            } else {
                Quat::from_rotation_arc(Vec3::Y, offset / length)
            };
            let at = if matches!(id, JointId::LeftToes | JointId::RightToes) {
                Vec3::new(0.0, offset.y + 0.025 * scale, offset.z * 0.5)
            } else {
                offset * 0.5
            };
            commands.spawn((
                Mesh3d(mesh),
                MeshMaterial3d(material),
                Transform::from_translation(at).with_rotation(rotation),
                ChildOf(rig.joints[parent]),
            ));
        }
        let head = rig.joints[JointId::Head.index()];
        commands.spawn((
            Mesh3d(meshes.add(Sphere::new(0.12 * scale))),
            MeshMaterial3d(limbs),
            Transform::from_xyz(0.0, 0.12 * scale, 0.0),
            ChildOf(head),
        ));
    }
}
