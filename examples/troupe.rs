//! The main scene: sixteen Celtic dancers on a lit floor dance to the bundled
//! song, in four groups of four — two groups in sync with each other, one with
//! dynamics off, one a canon two beats behind.
//!
//! ```text
//! cargo run --release --example troupe                      # a window where there is a display
//! cargo run --release --example troupe -- --frames out/troupe --from 10 --to 14 --fps 24
//! cargo run --release --example troupe -- --seconds 20
//! # a troupe the generator wrote into the assets folder, on its song:
//! cargo run --release --example choreograph -- assets/music/medley.wav --style hiphop --out assets/generated
//! cargo run --release --example troupe -- --troupe generated/medley.troupe --song music/medley.wav
//! ```
//! A troupe given with `--troupe` dances one dancer per character, in rows of four.
//! Without a display it renders windowless and writes PNG frames (default
//! `out/troupe/`, song seconds 10 to 14). With no GPU driver it says how to get
//! one (Mesa's software Vulkan works). Built without the `render` feature it
//! plays the song silently and prints the clock instead.

#[path = "support/mod.rs"]
mod support;

use bevy::prelude::*;
use bevy_music_dance::prelude::*;
use support::{Example, Timebase};

const EXAMPLE: Example = Example { name: "troupe", from: 10.0, to: 14.0, timebase: Timebase::Song };

fn main() -> AppExit {
    support::main(EXAMPLE, |app| {
        app.add_systems(Startup, setup).add_systems(Update, spawn_characters);
        #[cfg(feature = "render")]
        app.add_systems(Startup, stage);
    })
}

/// The bundled troupe: which character of the master script (`troupes/reel.troupe`) each
/// group dances, and its colour (another troupe's characters take the colours in turn).
const GROUPS: [(u32, [f32; 3]); 4] =
    [(1, [0.75, 0.2, 0.2]), (2, [0.2, 0.45, 0.8]), (3, [0.25, 0.65, 0.3]), (4, [0.85, 0.65, 0.15])];

fn setup(mut commands: Commands, assets: Res<AssetServer>, options: Res<support::Options>) {
    // Beats come from music/reel.beats.ron (or reel.beats) beside the song when there is one,
    // else the plugin analyses the song in the background.
    commands.spawn(SongPlayer::new(assets.load(options.song.clone().unwrap_or_else(|| "music/reel.wav".into()))));
    let Some(path) = options.troupe.clone() else {
        // The bundled troupe: four rows of four, one group per row, facing the camera (+Z).
        let troupe: Handle<Troupe> = assets.load("troupes/reel.troupe");
        for (row, (character, rgb)) in GROUPS.into_iter().enumerate() {
            for column in 0..4 {
                commands.spawn((
                    Dancer::character(troupe.clone(), character),
                    support::look(rgb),
                    Transform::from_translation(place(row * 4 + column, 16)),
                ));
            }
        }
        return;
    };
    // Another troupe (one the generator wrote): a dancer per character, once it has loaded.
    commands.insert_resource(TroupeToSpawn(assets.load(path)));
}

/// A troupe given with `--troupe`, whose characters are not spawned yet.
#[derive(Resource)]
struct TroupeToSpawn(Handle<Troupe>);

/// Spawns one dancer per character of the `--troupe` troupe, in the troupe's order, once the
/// script has loaded.
fn spawn_characters(mut commands: Commands, pending: Option<Res<TroupeToSpawn>>, troupes: Res<Assets<Troupe>>) {
    let Some(pending) = pending else { return };
    let Some(troupe) = troupes.get(&pending.0) else { return };
    let count = troupe.plan.characters.len();
    for (k, character) in troupe.plan.characters.iter().enumerate() {
        commands.spawn((
            Dancer::character(pending.0.clone(), character.id),
            support::look(GROUPS[k % GROUPS.len()].1),
            Transform::from_translation(place(k, count)),
        ));
    }
    commands.remove_resource::<TroupeToSpawn>();
}

/// Where the `k`th of `count` dancers stands: rows of four, 1.6 m apart, 2 m between rows,
/// centred on the stage, the first row nearest the camera.
fn place(k: usize, count: usize) -> Vec3 {
    let (row, column) = (k / 4, k % 4);
    let rows = count.div_ceil(4);
    let in_row = (count - row * 4).min(4);
    let x = (column as f32 - (in_row as f32 - 1.0) / 2.0) * 1.6;
    let z = ((rows as f32 - 1.0) / 2.0 - row as f32) * 2.0;
    Vec3::new(x, 0.0, z)
}

/// The lit floor and the camera.
#[cfg(feature = "render")]
fn stage(mut commands: Commands, mut meshes: ResMut<Assets<Mesh>>, mut materials: ResMut<Assets<StandardMaterial>>) {
    support::stage::lit_floor(&mut commands, &mut meshes, &mut materials, Vec2::new(24.0, 20.0));
    // Far enough back for the lead's travel towards the camera in the A sections.
    commands.spawn(support::stage::camera(Vec3::new(0.0, 3.6, 10.6), Vec3::new(0.0, 0.5, 0.0)));
}
