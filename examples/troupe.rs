//! The main scene. For now it plays the bundled song windowless and prints
//! the song clock: seconds, beats and bar position, once per beat.
//!
//! ```text
//! cargo run --release --example troupe -- [--seconds N]
//! ```
//! Runs with no display and no sound card (silently, with a warning, unless
//! built with `--features audio-output` on a machine with a device). Exits when
//! the song ends or after N seconds.

use std::time::Duration;

use bevy::app::ScheduleRunnerPlugin;
use bevy::prelude::*;
use bevy_music_dance::analysis::{BeatMap, parse_beat_list};
use bevy_music_dance::prelude::*;

#[derive(Resource)]
struct RunFor(Option<f64>);

fn main() -> AppExit {
    let seconds = match parse_seconds() {
        Ok(seconds) => seconds,
        Err(message) => {
            eprintln!("{message}\nusage: troupe [--seconds N]");
            return AppExit::error();
        }
    };
    App::new()
        .add_plugins((
            MinimalPlugins.set(ScheduleRunnerPlugin::run_loop(Duration::from_secs_f64(1.0 / 60.0))),
            AssetPlugin::default(),
            bevy::log::LogPlugin::default(),
            MusicDancePlugin::default(),
        ))
        .insert_resource(RunFor(seconds))
        .add_systems(Startup, start_song)
        .add_systems(Update, (print_beats, stop_when_done))
        .run()
}

fn parse_seconds() -> Result<Option<f64>, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [] => Ok(None),
        [flag, value] if flag == "--seconds" => value
            .parse::<f64>()
            .ok()
            .filter(|s| *s >= 0.0)
            .map(Some)
            .ok_or_else(|| format!("bad --seconds value '{value}'")),
        _ => Err(format!("unexpected arguments {args:?}")),
    }
}

fn start_song(mut commands: Commands, assets: Res<AssetServer>, mut beat_maps: ResMut<Assets<BeatMap>>) {
    // The bundled song ships its exact beats; the analysis issue replaces this with a computed map.
    let truth = parse_beat_list(include_str!("../assets/music/reel.beats")).expect("bundled beats parse");
    let grid = beat_maps.add(BeatMap::from_listed_beats(&truth, 71.0));
    commands.spawn(SongPlayer::new(assets.load("music/reel.wav")).with_beats(BeatSource::Map(grid)));
}

fn print_beats(clocks: Query<&SongClock>, beat_maps: Res<Assets<BeatMap>>, players: Query<&SongPlayer>) {
    for (clock, player) in clocks.iter().zip(&players) {
        let (Some(beats), BeatSource::Map(handle)) = (clock.beats(), &player.beats) else { continue };
        let Some(map) = beat_maps.get(handle) else { continue };
        let previous = map.beat_at(clock.previous_seconds());
        if clock.is_playing() && beats.floor() > previous.floor() && beats >= 0.0 {
            let beat = &map.beats[(beats.floor() as usize).min(map.beats.len() - 1)];
            let kind = if beat.strong { "strong" } else { "weak" };
            println!(
                "{:7.3} s  beat {:4.0}  bar {:3} beat {}  {kind}",
                clock.seconds(),
                beats.floor(),
                beat.bar + 1,
                beat.in_bar
            );
        }
    }
}

fn stop_when_done(
    clocks: Query<&SongClock>,
    run_for: Res<RunFor>,
    time: Res<Time<Real>>,
    mut exit: MessageWriter<AppExit>,
) {
    let song_over = clocks.iter().any(|c| c.state() == SongState::Finished);
    let time_up = run_for.0.is_some_and(|limit| time.elapsed_secs_f64() >= limit);
    if song_over || time_up {
        exit.write(AppExit::Success);
    }
}
