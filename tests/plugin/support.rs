//! A headless app whose real time advances by exactly one 60 Hz frame per update.

use std::time::{Duration, Instant};

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_music_dance::analysis::{BeatMap, parse_beat_list};
use bevy_music_dance::prelude::*;

pub const FRAME: f64 = 1.0 / 60.0;

/// An app with the plugin on a silent output that follows the (manual) real time.
pub fn app() -> App {
    app_with(MusicDancePlugin::default())
}

/// [`app`] with the plugin configured as given (its output made silent).
pub fn app_with(plugin: MusicDancePlugin) -> App {
    app_with_plugins(plugin, ())
}

/// [`app_with`], with more plugins (another crate's audio).
pub fn app_with_plugins<M>(plugin: MusicDancePlugin, more: impl bevy::app::Plugins<M>) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin { file_path: concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into(), ..default() },
        MusicDancePlugin { audio_output: AudioOutputMode::Silent, ..plugin },
    ))
    .add_plugins(more)
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(FRAME)));
    app.finish();
    app.cleanup();
    app
}

/// Runs updates until `done` holds (at most `max` updates); panics if it never does.
pub fn update_until(app: &mut App, max: usize, mut done: impl FnMut(&mut App) -> bool) {
    for _ in 0..max {
        app.update();
        if done(app) {
            return;
        }
    }
    panic!("condition not reached after {max} updates");
}

/// Runs updates until `done` holds, giving the asset server's worker threads
/// wall-clock time between updates (assets load in the background).
pub fn wait_until(app: &mut App, mut done: impl FnMut(&mut App) -> bool) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while Instant::now() < deadline {
        app.update();
        if done(app) {
            return;
        }
        std::thread::sleep(Duration::from_millis(2));
    }
    panic!("condition not reached within 60 s");
}

/// The clock of the only song.
pub fn clock(app: &mut App) -> SongClock {
    app.world_mut().query::<&SongClock>().single(app.world()).expect("one song").clone()
}

/// Spawns the bundled song with its ground-truth beats as the grid (not yet playing).
pub fn spawn_reel_with_true_beats(app: &mut App) -> (Entity, BeatMap) {
    spawn_reel_played_by(app, SongPlayer::new)
}

/// [`spawn_reel_with_true_beats`], with the song entity made by `player` (which says who
/// plays it) from the song's handle.
pub fn spawn_reel_played_by(app: &mut App, player: impl FnOnce(Handle<Song>) -> SongPlayer) -> (Entity, BeatMap) {
    let truth = parse_beat_list(include_str!("../../assets/music/reel.beats")).unwrap();
    let map = BeatMap::from_listed_beats(&truth, 71.0);
    let grid = app.world_mut().resource_mut::<Assets<BeatMap>>().add(map.clone());
    let song = app.world().resource::<AssetServer>().load("music/reel.wav");
    let entity = app.world_mut().spawn(player(song).with_beats(BeatSource::Map(grid))).id();
    (entity, map)
}

/// The clock of song `song`.
pub fn song_clock(app: &App, song: Entity) -> SongClock {
    app.world().get::<SongClock>(song).unwrap().clone()
}

/// Each dancer's controls equal its timeline sampled at the song's time on its beat map
/// (the song time, except for live beats) (±1e-5).
pub fn assert_controls_match_timeline(app: &App, song: Entity, dancers: &[Entity]) {
    let t = song_clock(app, song).grid_seconds();
    for &dancer in dancers {
        let timeline = app.world().get::<Choreography>(dancer).unwrap().timeline().unwrap().clone();
        let expected = timeline.sample(t);
        let actual = &app.world().get::<DancerControls>(dancer).unwrap().0;
        for (a, e) in [
            (actual.left_leg.position, expected.left_leg.position),
            (actual.right_leg.position, expected.right_leg.position),
            (actual.upper_body.position, expected.upper_body.position),
            (actual.locator.position, expected.locator.position),
        ] {
            assert!((a - e).length() < 1e-5, "dancer {dancer:?} at {t}: {a} vs {e}");
        }
        assert!((actual.locator.yaw - expected.locator.yaw).abs() < 1e-5);
    }
}
