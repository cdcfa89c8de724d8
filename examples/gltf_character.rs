//! A character the game brings, loaded from a glTF file and driven through its node names
//! (`NamedCharacter`): two dancers of the demo troupe's lead part side by side, the left
//! one the built-in character, the right one `assets/characters/dancer.glb` — a skinned
//! mesh whose joints are named like the built-in skeleton's (the bake example wrote it).
//! They dance the same moves at the same time; a canon two beats late stands behind them.
//!
//! ```text
//! cargo run --release --features gltf --example gltf_character
//! cargo run --release --features gltf --example gltf_character -- --frames out/gltf --from 10 --to 12 --fps 24
//! ```

#[path = "support/mod.rs"]
mod support;

use bevy::prelude::*;
use bevy_music_dance::prelude::*;
use support::{Example, Timebase};

const EXAMPLE: Example = Example { name: "gltf_character", from: 10.0, to: 14.0, timebase: Timebase::Song };

fn main() -> AppExit {
    support::main(EXAMPLE, |app| {
        app.add_systems(Startup, setup);
    })
}

fn setup(
    mut commands: Commands,
    assets: Res<AssetServer>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    commands.spawn(SongPlayer::new(assets.load("music/reel.wav")));
    let troupe: Handle<Troupe> = assets.load("troupes/reel.troupe");
    let scene = assets.load(GltfAssetLabel::Scene(0).from_asset("characters/dancer.glb"));
    for (z, offset) in [(0.0, 0.0), (-2.0, 2.0)] {
        // The built-in character.
        commands.spawn((
            Dancer::character(troupe.clone(), 1).with_offset_beats(offset),
            support::look([0.2, 0.45, 0.8]),
            Transform::from_xyz(-0.9, 0.0, z),
        ));
        // The glTF character: no built-in one is spawned; its nodes are found by name once
        // the scene has spawned.
        commands.spawn((
            Dancer::character(troupe.clone(), 1).with_offset_beats(offset),
            NamedCharacter,
            WorldAssetRoot(scene.clone()),
            Transform::from_xyz(0.9, 0.0, z),
        ));
    }
    support::stage::lit_floor(&mut commands, &mut meshes, &mut materials, Vec2::new(16.0, 14.0));
    commands.spawn(support::stage::camera(Vec3::new(0.0, 2.2, 5.5), Vec3::new(0.0, 0.8, -0.8)));
}
