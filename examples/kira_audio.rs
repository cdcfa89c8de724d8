//! A game that plays its music with `bevy_kira_audio`, and dancers that follow it: the plugin
//! plays nothing itself (no second audio output) and reads the song's time from the game's
//! `AudioInstance`. The song's beats come from its `.beats.ron`, or from analysing the file.
//!
//! ```text
//! cargo run --release --example kira_audio --features bevy_kira_audio,render
//! ```
//! Space pauses and resumes the game's music (through bevy_kira_audio: the dancers follow),
//! the arrow keys seek five seconds (through the plugin's `SongPlayback`, which reaches the
//! game's instance). It needs a sound card: where bevy_kira_audio opens none it says so and
//! exits. Windowless (no display) it writes frames as the other scenes do, timed by the device
//! that plays the music, so it needs one that plays in real time (ALSA's null device, which the
//! tests use, plays the whole song in a few seconds).

#[path = "support/mod.rs"]
mod support;

use std::time::Duration;

use bevy::prelude::*;
use bevy_kira_audio::prelude::{Audio, AudioControl, AudioInstance, AudioPlugin, AudioSource, AudioTween};
use bevy_music_dance::prelude::*;
use support::{Example, Timebase};

const EXAMPLE: Example = Example { name: "kira_audio", from: 10.0, to: 14.0, timebase: Timebase::Song };

/// How long to wait for bevy_kira_audio's instance before saying there is no device.
const DEVICE_WAIT: Duration = Duration::from_secs(5);

fn main() -> AppExit {
    support::main(EXAMPLE, |app| {
        app.add_plugins(AudioPlugin)
            .add_systems(Startup, (play_music, support_stage))
            .add_systems(Update, (dancers_when_the_music_plays, keys, no_device));
    })
}

/// The game's music entity: the instance it plays, and the song the dancers follow.
#[derive(Component)]
struct Music(Handle<AudioInstance>);

fn play_music(mut commands: Commands, assets: Res<AssetServer>, audio: Res<Audio>) {
    // The game plays its music as it always did ...
    let source: Handle<AudioSource> = assets.load("music/reel.wav");
    let instance = audio.play(source).handle();
    // ... and a song entity follows it: the same file gives the plugin its beats.
    commands.spawn((
        SongPlayer::following(assets.load("music/reel.wav")),
        KiraAudioInstance(instance.clone()),
        Music(instance),
    ));
}

/// Four dancers of the demo troupe, in a row, once the song's clock runs.
fn dancers_when_the_music_plays(
    mut commands: Commands,
    assets: Res<AssetServer>,
    clocks: Query<&SongClock, With<Music>>,
    mut spawned: Local<bool>,
) {
    let Ok(clock) = clocks.single() else { return };
    if *spawned || clock.state() == SongState::Loading {
        return;
    }
    *spawned = true;
    let troupe: Handle<Troupe> = assets.load("troupes/reel.troupe");
    for (k, (character, rgb)) in
        [(1, [0.75, 0.2, 0.2]), (2, [0.2, 0.45, 0.8]), (3, [0.25, 0.65, 0.3]), (4, [0.85, 0.65, 0.15])]
            .into_iter()
            .enumerate()
    {
        let x = (k as f32 - 1.5) * 1.6;
        commands.spawn((
            Dancer::character(troupe.clone(), character),
            support::look(rgb),
            Transform::from_xyz(x, 0.0, 0.0),
        ));
    }
}

/// Space: the game pauses or resumes its own instance. Arrows: seek through the plugin.
fn keys(
    keys: Option<Res<ButtonInput<KeyCode>>>,
    mut instances: ResMut<Assets<AudioInstance>>,
    mut music: Query<(&Music, &SongClock, &mut SongPlayback)>,
) {
    let Some(keys) = keys else { return };
    let Ok((music, clock, mut playback)) = music.single_mut() else { return };
    if keys.just_pressed(KeyCode::Space)
        && let Some(mut instance) = instances.get_mut(&music.0)
    {
        if clock.is_playing() {
            instance.pause(AudioTween::default());
        } else {
            instance.resume(AudioTween::default());
        }
    }
    if keys.just_pressed(KeyCode::ArrowRight) {
        playback.seek(clock.seconds() + 5.0);
    }
    if keys.just_pressed(KeyCode::ArrowLeft) {
        playback.seek((clock.seconds() - 5.0).max(0.0));
    }
}

/// Where bevy_kira_audio opened no output its instance never appears: say so and exit.
fn no_device(
    time: Res<Time<Real>>,
    instances: Res<Assets<AudioInstance>>,
    music: Query<&Music>,
    mut exit: MessageWriter<AppExit>,
) {
    let Ok(music) = music.single() else { return };
    if time.elapsed() > DEVICE_WAIT && instances.get(&music.0).is_none() {
        eprintln!(
            "bevy_kira_audio opened no audio device, so the game's music never started.\n\
             This example plays through a sound card; on Linux it needs ALSA (a card, or for a\n\
             silent check ALSA's null device: ALSA_CONFIG_PATH=tests/fixtures/alsa-null.conf)."
        );
        exit.write(AppExit::error());
    }
}

/// The lit floor and the camera (built with `render`).
fn support_stage(
    mut commands: Commands,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    support::stage::lit_floor(&mut commands, &mut meshes, &mut materials, Vec2::new(16.0, 12.0));
    commands.spawn(support::stage::camera(Vec3::new(0.0, 2.6, 8.0), Vec3::new(0.0, 0.9, 0.0)));
}
