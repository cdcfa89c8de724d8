//! The pieces of a lit stage (the `render` feature).

use bevy::core_pipeline::tonemapping::Tonemapping;
use bevy::prelude::*;

/// A wooden floor of `size` metres centred on the origin, a sun with shadows, and ambient light.
pub fn lit_floor(
    commands: &mut Commands,
    meshes: &mut Assets<Mesh>,
    materials: &mut Assets<StandardMaterial>,
    size: Vec2,
) {
    commands.spawn((
        Mesh3d(meshes.add(Plane3d::default().mesh().size(size.x, size.y))),
        MeshMaterial3d(materials.add(StandardMaterial {
            base_color: Color::srgb(0.45, 0.33, 0.22),
            perceptual_roughness: 0.9,
            ..default()
        })),
    ));
    commands.spawn((
        DirectionalLight { illuminance: 9_000.0, shadow_maps_enabled: true, ..default() },
        Transform::from_xyz(4.0, 9.0, 6.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.insert_resource(GlobalAmbientLight { brightness: 350.0, ..default() });
}

/// A camera at `at` looking at `target` (windowless it renders into the frame image).
pub fn camera(at: Vec3, target: Vec3) -> impl Bundle {
    (Camera3d::default(), Tonemapping::AcesFitted, Transform::from_translation(at).looking_at(target, Vec3::Y))
}
