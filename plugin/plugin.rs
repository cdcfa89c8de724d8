//! [`MusicDancePlugin`]: its settings and the order its systems run in.

use bevy::prelude::*;

use crate::analysis::BeatMap;
use crate::song::{self, AudioOutput, AudioOutputMode, BeatMapLoader, Song, SongFinished, SongLoader};

/// Adds music-driven dance to an app.
///
/// ```no_run
/// use bevy::prelude::*;
/// use bevy_music_dance::prelude::*;
///
/// App::new()
///     .add_plugins((MinimalPlugins, AssetPlugin::default(), MusicDancePlugin::default()))
///     .run();
/// ```
#[derive(Clone, Debug)]
pub struct MusicDancePlugin {
    /// Output latency in seconds, subtracted from the audio position so the
    /// dancers match what the listener hears (calibrate per device; 0 when silent).
    pub latency: f64,
    /// Frames per second of `START f` frame numbers in scripts (the thesis used 24).
    pub start_frame_rate: f64,
    /// Which audio output to open.
    pub audio_output: AudioOutputMode,
}

impl Default for MusicDancePlugin {
    fn default() -> Self {
        Self { latency: 0.0, start_frame_rate: 24.0, audio_output: AudioOutputMode::Auto }
    }
}

/// The plugin's settings, as a resource the systems read (change it at run time
/// to recalibrate latency).
#[derive(Resource, Clone, Debug)]
pub struct MusicDanceSettings {
    pub latency: f64,
    pub start_frame_rate: f64,
}

/// The plugin's system sets, in the order they run each frame:
///
/// 1. [`MusicDanceSystems::Clock`] (in `PreUpdate`): advance the silent output,
///    start loaded songs, apply pause/seek requests, update every [`SongClock`](crate::song::SongClock).
///
/// Game systems in `Update` therefore see this frame's song time.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MusicDanceSystems {
    Clock,
}

impl Plugin for MusicDancePlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(MusicDanceSettings { latency: self.latency, start_frame_rate: self.start_frame_rate })
            .insert_resource(AudioOutput::open(self.audio_output))
            .init_asset::<Song>()
            .init_asset_loader::<SongLoader>()
            .init_asset::<BeatMap>()
            .init_asset_loader::<BeatMapLoader>()
            .add_message::<SongFinished>()
            .configure_sets(PreUpdate, MusicDanceSystems::Clock)
            .add_systems(
                PreUpdate,
                (song::systems::advance_silent_output, song::systems::start_songs, song::systems::update_clocks)
                    .chain()
                    .in_set(MusicDanceSystems::Clock),
            );
    }
}
