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
        app.add_systems(Startup, setup);
        #[cfg(feature = "render")]
        app.add_systems(Startup, stage);
    })
}

/// The troupe: which character of the master script (`troupes/reel.troupe`) each group
/// dances, and its colour.
const GROUPS: [(u32, [f32; 3]); 4] =
    [(1, [0.75, 0.2, 0.2]), (2, [0.2, 0.45, 0.8]), (3, [0.25, 0.65, 0.3]), (4, [0.85, 0.65, 0.15])];

fn setup(mut commands: Commands, assets: Res<AssetServer>, options: Res<support::Options>) {
    // Beats come from music/reel.beats.ron (or reel.beats) beside the song when there is one,
    // else the plugin analyses the song in the background.
    commands.spawn(SongPlayer::new(assets.load(options.song.clone().unwrap_or_else(|| "music/reel.wav".into()))));
    let troupe: Handle<Troupe> = assets.load(options.troupe.clone().unwrap_or_else(|| "troupes/reel.troupe".into()));
    // Four rows of four, one group per row, facing the camera (+Z).
    for (row, (character, rgb)) in GROUPS.into_iter().enumerate() {
        for column in 0..4 {
            let x = (column as f32 - 1.5) * 1.6;
            let z = (1.5 - row as f32) * 2.0;
            commands.spawn((
                Dancer::character(troupe.clone(), character),
                support::look(rgb),
                Transform::from_xyz(x, 0.0, z),
            ));
        }
    }
}

/// The lit floor and the camera.
#[cfg(feature = "render")]
fn stage(mut commands: Commands, mut meshes: ResMut<Assets<Mesh>>, mut materials: ResMut<Assets<StandardMaterial>>) {
    support::stage::lit_floor(&mut commands, &mut meshes, &mut materials, Vec2::new(24.0, 20.0));
    // Far enough back for the lead's travel towards the camera in the A sections.
    commands.spawn(support::stage::camera(Vec3::new(0.0, 3.6, 10.6), Vec3::new(0.0, 0.5, 0.0)));
}
