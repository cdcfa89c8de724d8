//! Every component, resource and moment of the plugin is registered for reflection, so
//! inspectors, scenes and the remote protocol see them: a dancer's and a song's components
//! read through the type registry.

use bevy::ecs::reflect::{ReflectComponent, ReflectResource};
use bevy::prelude::*;
use bevy::reflect::serde::ReflectSerializer;
use bevy::reflect::{GetPath, TypeRegistry};
use bevy_music_dance::prelude::*;

use crate::support::{app, spawn_reel_with_true_beats, wait_until};

/// The type paths of the registered components on `entity`, each read through the registry.
fn reflected_components(app: &App, entity: Entity, registry: &TypeRegistry) -> Vec<String> {
    let world = app.world();
    let mut paths = Vec::new();
    for info in world.inspect_entity(entity).unwrap() {
        let Some(registration) = info.type_id().and_then(|id| registry.get(id)) else { continue };
        let path = registration.type_info().type_path();
        let reflect = registration.data::<ReflectComponent>().unwrap_or_else(|| panic!("{path}: no ReflectComponent"));
        let value = reflect.reflect(world.entity(entity)).unwrap();
        assert_eq!(value.reflect_type_path(), path);
        paths.push(path.to_string());
    }
    paths
}

/// The entity that holds resource `R`.
fn resource_entity<R: Resource>(world: &World) -> Entity {
    world.resource_entities().get(world.component_id::<R>().unwrap()).unwrap()
}

#[test]
fn a_dancer_and_its_song_are_read_through_the_type_registry() {
    let mut app = app();
    let (song, _) = spawn_reel_with_true_beats(&mut app);
    let troupe: Handle<Troupe> = app.world().resource::<AssetServer>().load("troupes/reel.troupe");
    let dancer = app.world_mut().spawn(Dancer::character(troupe, 2).with_leg_length(0.85)).id();
    wait_until(&mut app, |app| {
        app.world().get::<FootState>(dancer).is_some() && app.world().get::<SongClock>(song).unwrap().is_playing()
    });
    for _ in 0..30 {
        app.update();
    }
    let registry = app.world().resource::<AppTypeRegistry>().clone();
    let registry = registry.read();

    let dancer_components = reflected_components(&app, dancer, &registry);
    for wanted in ["Dancer", "Choreography", "DancerControls", "DancerPose", "DancerRig", "FootState"] {
        assert!(
            dancer_components.iter().any(|p| p.ends_with(&format!("::{wanted}"))),
            "{wanted}: {dancer_components:?}"
        );
    }
    let song_components = reflected_components(&app, song, &registry);
    for wanted in ["SongPlayer", "SongClock", "SongPlayback", "ReportedLevel"] {
        assert!(song_components.iter().any(|p| p.ends_with(&format!("::{wanted}"))), "{wanted}: {song_components:?}");
    }

    // Fields read by path, as an inspector does.
    let world = app.world();
    let reflect_of = |type_id| registry.get(type_id).unwrap().data::<ReflectComponent>().unwrap();
    let dancer_ref = reflect_of(std::any::TypeId::of::<Dancer>()).reflect(world.entity(dancer)).unwrap();
    assert_eq!(*dancer_ref.reflect_path("leg_length").unwrap().try_downcast_ref::<f32>().unwrap(), 0.85);
    let clock = reflect_of(std::any::TypeId::of::<SongClock>()).reflect(world.entity(song)).unwrap();
    let seconds = *clock.reflect_path("seconds").unwrap().try_downcast_ref::<f64>().unwrap();
    assert_eq!(seconds, world.get::<SongClock>(song).unwrap().seconds());
    // The pure layers' data is reflected whole, with its serde form (scenes, the remote protocol).
    let feet = reflect_of(std::any::TypeId::of::<FootState>()).reflect(world.entity(dancer)).unwrap();
    let text = ron::to_string(&ReflectSerializer::new(feet.as_partial_reflect(), &registry)).unwrap();
    assert!(text.contains("front") && text.contains("planted"), "{text}");

    // The settings and the script errors, as resources (in Bevy 0.19, components of their own entities).
    let settings_entity = resource_entity::<MusicDanceSettings>(world);
    let settings = reflect_of(std::any::TypeId::of::<MusicDanceSettings>()).reflect(world.entity(settings_entity));
    assert_eq!(*settings.unwrap().reflect_path("start_frame_rate").unwrap().try_downcast_ref::<f64>().unwrap(), 24.0);
    let errors_type = std::any::TypeId::of::<bevy_music_dance::dance::ScriptErrors>();
    assert!(registry.get(errors_type).unwrap().data::<ReflectResource>().is_some());
    let errors_entity = resource_entity::<bevy_music_dance::dance::ScriptErrors>(world);
    assert!(reflect_of(errors_type).reflect(world.entity(errors_entity)).is_some());
    // And every moment.
    for type_id in [
        std::any::TypeId::of::<SongBeat>(),
        std::any::TypeId::of::<DynamicsChanged>(),
        std::any::TypeId::of::<MoveStarted>(),
        std::any::TypeId::of::<MoveEnded>(),
        std::any::TypeId::of::<BeatMapReady>(),
        std::any::TypeId::of::<SongFinished>(),
        std::any::TypeId::of::<ScriptError>(),
    ] {
        assert!(registry.get(type_id).is_some());
    }
}
