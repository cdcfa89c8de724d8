//! [`SongPlugin`]: songs, their beat maps and their clocks.

use bevy::prelude::*;

use super::systems::{advance_silent_output, start_songs, update_clocks};
use super::{
    AudioOutput, AudioOutputMode, BeatMapLoader, BeatMapOrigin, BeatMapReady, BeatSource, Song, SongClock,
    SongFinished, SongLoader, SongPlayback, SongPlayer, SongSpawnOrder, SongState, add_to_spawn_order,
    finish_beat_map_tasks, remove_from_spawn_order, start_beat_map_tasks,
};
use crate::MusicDanceSystems;
use crate::analysis::BeatMap;

/// Plays every [`SongPlayer`] through the plugin's audio output, finds its beat map (its
/// `.beats.ron`, or analysis) and keeps its [`SongClock`], in [`MusicDanceSystems::Clock`].
/// Part of [`MusicDancePlugin`](crate::MusicDancePlugin).
#[derive(Clone, Debug, Default)]
pub struct SongPlugin {
    /// Which audio output to open.
    pub audio_output: AudioOutputMode,
}

impl Plugin for SongPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(AudioOutput::open(self.audio_output))
            .init_resource::<SongSpawnOrder>()
            .add_observer(add_to_spawn_order)
            .add_observer(remove_from_spawn_order)
            .register_type::<SongSpawnOrder>()
            .init_asset::<Song>()
            .init_asset_loader::<SongLoader>()
            .init_asset::<BeatMap>()
            .init_asset_loader::<BeatMapLoader>()
            .add_message::<SongFinished>()
            .add_message::<BeatMapReady>()
            .register_type::<SongPlayer>()
            .register_type::<SongClock>()
            .register_type::<SongPlayback>()
            .register_type::<SongState>()
            .register_type::<BeatSource>()
            .register_type::<BeatMapOrigin>()
            .register_type::<SongFinished>()
            .register_type::<BeatMapReady>()
            .add_systems(
                PreUpdate,
                (advance_silent_output, start_songs, start_beat_map_tasks, finish_beat_map_tasks, update_clocks)
                    .chain()
                    .in_set(MusicDanceSystems::Clock),
            );
    }
}
