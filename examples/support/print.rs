//! Without the `render` feature: the scene runs headless in real time, the song plays
//! silently, and every beat is printed.

use std::time::Duration;

use bevy::app::ScheduleRunnerPlugin;
use bevy::prelude::*;
use bevy_music_dance::prelude::*;

use super::{Options, Presentation};

pub fn build(app: &mut App, options: Options) -> Result<(), AppExit> {
    eprintln!("built without the `render` feature: printing what happens instead of drawing it");
    app.add_plugins((
        MinimalPlugins.set(ScheduleRunnerPlugin::run_loop(Duration::from_secs_f64(1.0 / 60.0))),
        AssetPlugin::default(),
        bevy::log::LogPlugin::default(),
        MusicDancePlugin::default(),
    ))
    .insert_resource(options)
    .insert_resource(Presentation::Print)
    .add_systems(Update, print_beats);
    Ok(())
}

fn print_beats(mut beats: MessageReader<SongBeat>, clocks: Query<&SongClock>) {
    for beat in beats.read() {
        let Ok(clock) = clocks.get(beat.song) else { continue };
        let kind = if beat.strong { "strong" } else { "weak" };
        println!(
            "{:7.3} s  beat {:4}  bar {:3} beat {}  {kind}",
            clock.seconds(),
            beat.index,
            beat.bar + 1,
            beat.in_bar
        );
    }
}
