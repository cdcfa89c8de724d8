//! A character the game brings (as a glTF scene gives it: nodes with names under the
//! dancer), driven through its node names: joints named like the built-in skeleton's,
//! controls named like the master script's.

use bevy::prelude::*;
use bevy_music_dance::character::ControlNodes;
use bevy_music_dance::export::{bake, write_glb};
use bevy_music_dance::motion::{ControlId, Controls, JointTransform, Rig, control_transform};
use bevy_music_dance::prelude::*;

use crate::support::{app, spawn_reel_with_true_beats, update_until, wait_until};

fn to_bevy(t: &JointTransform) -> Transform {
    Transform {
        translation: Vec3::from_array(t.translation.to_array()),
        rotation: Quat::from_array(t.rotation.to_array()),
        ..default()
    }
}

/// Spawns a scene like a glTF import's under `dancer`: an armature node holding the
/// built-in skeleton's joints (some with a Maya-style namespace, the ears missing) and a
/// moved and turned group holding two of the troupe's control nodes. Returns the group.
fn spawn_scene(app: &mut App, dancer: Entity, rig: &Rig) -> Entity {
    let world = app.world_mut();
    let armature = world.spawn((Name::new("Armature"), Transform::default(), ChildOf(dancer))).id();
    let mut joints: Vec<Entity> = Vec::new();
    for (index, joint) in rig.skeleton().joints.iter().enumerate() {
        let parent = joint.parent.map_or(armature, |p| joints[p]);
        let name = if joint.name.contains("Ear") {
            format!("{}_unused", joint.name)
        } else if index % 3 == 0 {
            format!("character1:{}", joint.name)
        } else {
            joint.name.clone()
        };
        let rest = Transform::from_translation(Vec3::from_array(joint.rest_offset.to_array()));
        joints.push(world.spawn((Name::new(name), rest, ChildOf(parent))).id());
    }
    let group = Transform::from_xyz(0.3, 0.0, -0.2).with_rotation(Quat::from_rotation_y(0.6));
    let controls = world.spawn((Name::new("Controls"), group, ChildOf(dancer))).id();
    for name in ["LeftLegCtrl", "upperBodyGroup"] {
        world.spawn((Name::new(name), Transform::default(), ChildOf(controls)));
    }
    controls
}

/// A named character of the demo troupe's first character, dancing, its scene not yet spawned.
fn named_dancer(app: &mut App) -> Entity {
    let (song, _) = spawn_reel_with_true_beats(app);
    let troupe: Handle<Troupe> = app.world().resource::<AssetServer>().load("troupes/reel.troupe");
    let dancer = app.world_mut().spawn((Dancer::character(troupe, 1), NamedCharacter)).id();
    wait_until(app, |app| {
        app.world().get::<Choreography>(dancer).unwrap().timeline().is_some()
            && app.world().get::<SongClock>(song).unwrap().is_playing()
    });
    // No scene yet: nothing is bound and no built-in character is spawned.
    assert!(app.world().get::<ControlNodes>(dancer).is_none());
    assert!(app.world().get::<Children>(dancer).is_none());
    dancer
}

/// The song time and the controls and joint locals the dancer should have now.
fn expected_pose(app: &App, dancer: Entity, rig: &Rig) -> (f64, Controls, Vec<JointTransform>) {
    let choreography = app.world().get::<Choreography>(dancer).unwrap();
    let (timeline, t) = (choreography.timeline().unwrap().clone(), choreography.time());
    let controls = timeline.sample(t);
    let mut local = vec![JointTransform::IDENTITY; rig.skeleton().joints.len()];
    rig.solve_local_into(&controls, &mut local);
    (t, controls, local)
}

/// Every bound joint entity carries its solved local transform.
fn assert_joints_follow(app: &App, bound: &[Entity], local: &[JointTransform], t: f64) {
    for (entity, expected) in bound.iter().zip(local) {
        if *entity == Entity::PLACEHOLDER {
            continue;
        }
        let actual = app.world().get::<Transform>(*entity).unwrap();
        let expected = to_bevy(expected);
        assert!(actual.translation.abs_diff_eq(expected.translation, 1e-5), "at {t}");
        assert!(actual.rotation.abs_diff_eq(expected.rotation, 1e-5), "at {t}");
    }
}

fn bound_joints(app: &App, dancer: Entity) -> Vec<Entity> {
    app.world().get::<bevy_music_dance::dance::DancerRig>(dancer).unwrap().joints.clone()
}

#[test]
fn a_scene_s_named_nodes_follow_the_dance() {
    let mut app = app();
    let dancer = named_dancer(&mut app);
    let rig = Rig::default();
    let group = spawn_scene(&mut app, dancer, &rig);
    update_until(&mut app, 5, |app| app.world().get::<ControlNodes>(dancer).is_some());
    let nodes: Vec<(ControlId, Entity)> = app.world().get::<ControlNodes>(dancer).unwrap().nodes().collect();
    assert_eq!(nodes.iter().map(|(c, _)| *c).collect::<Vec<_>>(), [ControlId::LeftLeg, ControlId::UpperBody]);
    let bound = bound_joints(&app, dancer);
    let missing = bound.iter().filter(|e| **e == Entity::PLACEHOLDER).count();
    assert_eq!(missing, 2, "only the ears are missing");

    let group_transform = JointTransform::new(glam::Vec3::new(0.3, 0.0, -0.2), glam::Quat::from_rotation_y(0.6));
    for _ in 0..8 {
        for _ in 0..37 {
            app.update();
        }
        let (t, controls, local) = expected_pose(&app, dancer, &rig);
        assert_joints_follow(&app, &bound, &local, t);
        for (control, entity) in &nodes {
            let node = app.world().get::<Transform>(*entity).unwrap();
            let node = JointTransform::new(
                glam::Vec3::from_array(node.translation.to_array()),
                glam::Quat::from_array(node.rotation.to_array()),
            );
            let in_dancer = group_transform.mul(&node);
            let expected = control_transform(*control, &controls, rig.skeleton(), &local);
            assert!((in_dancer.translation - expected.translation).length() < 1e-5, "{control:?} at {t}");
            assert!(in_dancer.rotation.abs_diff_eq(expected.rotation, 1e-5), "{control:?} at {t}");
        }
    }
    // The group above the controls is the scene's own and stays where it was.
    assert_eq!(app.world().get::<Transform>(group).unwrap().translation, Vec3::new(0.3, 0.0, -0.2));
}

/// Spawns a `.glb`'s default scene under `parent` as bevy's glTF loader does: an entity per
/// node with its name and transform, in the node hierarchy.
fn spawn_gltf_scene(app: &mut App, parent: Entity, glb: &[u8]) {
    fn spawn_node(world: &mut World, node: gltf::Node, parent: Entity) {
        let (translation, rotation, scale) = node.transform().decomposed();
        let transform = Transform {
            translation: Vec3::from_array(translation),
            rotation: Quat::from_array(rotation),
            scale: Vec3::from_array(scale),
        };
        let mut entity = world.spawn((transform, ChildOf(parent)));
        if let Some(name) = node.name() {
            entity.insert(Name::new(name.to_owned()));
        }
        let id = entity.id();
        for child in node.children() {
            spawn_node(world, child, id);
        }
    }
    let gltf = gltf::Gltf::from_slice(glb).unwrap();
    let scene = gltf.default_scene().or_else(|| gltf.scenes().next()).unwrap();
    let root = app.world_mut().spawn((Name::new("Scene0"), Transform::default(), ChildOf(parent))).id();
    for node in scene.nodes() {
        spawn_node(app.world_mut(), node, root);
    }
}

#[test]
fn the_baked_gltf_character_dances_when_given_to_a_dancer() {
    let mut app = app();
    let dancer = named_dancer(&mut app);
    // The project's own glTF character: the bake exporter's .glb of this very dance.
    let timeline = app.world().get::<Choreography>(dancer).unwrap().timeline().unwrap().clone();
    let glb = write_glb(&bake(&timeline, 1.0, 10.0).unwrap(), "dancer").unwrap();
    spawn_gltf_scene(&mut app, dancer, &glb);
    update_until(&mut app, 5, |app| app.world().get::<ControlNodes>(dancer).is_some());
    let rig = Rig::new(bevy_music_dance::motion::Skeleton::built_in(timeline.dims));
    let bound = bound_joints(&app, dancer);
    assert!(bound.iter().all(|e| *e != Entity::PLACEHOLDER), "every joint of the .glb is found by name");
    for _ in 0..4 {
        for _ in 0..45 {
            app.update();
        }
        let (t, _, local) = expected_pose(&app, dancer, &rig);
        assert_joints_follow(&app, &bound, &local, t);
    }
}

#[test]
fn a_child_added_before_the_scene_does_not_leave_the_dancer_bound_to_nothing() {
    let mut app = app();
    let dancer = named_dancer(&mut app);
    // The game gives the dancer a child of its own (a shadow, a name tag) before the scene loads.
    app.world_mut().spawn((Name::new("Shadow"), Transform::default(), ChildOf(dancer)));
    for _ in 0..5 {
        app.update();
    }
    assert!(app.world().get::<ControlNodes>(dancer).is_none(), "nothing to bind yet");
    // The scene arrives: its nodes are bound.
    let rig = Rig::default();
    spawn_scene(&mut app, dancer, &rig);
    update_until(&mut app, 5, |app| app.world().get::<ControlNodes>(dancer).is_some());
    let bound = bound_joints(&app, dancer);
    assert_eq!(bound.iter().filter(|e| **e == Entity::PLACEHOLDER).count(), 2, "only the ears are missing");
    for _ in 0..30 {
        app.update();
    }
    let (t, _, local) = expected_pose(&app, dancer, &rig);
    assert_joints_follow(&app, &bound, &local, t);
}
