//! [`SongPlugin`]: songs, their beat maps and their clocks.

use bevy::prelude::*;

use super::systems::{advance_silent_output, follow_live_beats, follow_sounds, prepare_songs};
use super::{
    AudioOutput, AudioOutputMode, BeatMapLoader, BeatMapOrigin, BeatMapReady, BeatSource, ManualSongTime, PlayedBy,
    Song, SongClock, SongFinished, SongLoader, SongPlayback, SongPlayer, SongSound, SongSpawnOrder, SongState,
    add_to_spawn_order, finish_beat_map_tasks, remove_from_spawn_order, start_beat_map_tasks,
};
use crate::MusicDanceSystems;
use crate::analysis::BeatMap;

/// Plays the [`SongPlayer`]s the plugin plays through its audio output, finds each song's
/// beat map (its `.beats.ron`, or analysis) and keeps its [`SongClock`] following the sound
/// that plays it, in [`MusicDanceSystems::Clock`].
/// Part of [`MusicDancePlugin`](crate::MusicDancePlugin).
#[derive(Clone, Debug, Default)]
pub struct SongPlugin {
    /// Which audio output to open.
    pub audio_output: AudioOutputMode,
}

impl Plugin for SongPlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(AudioOutput::new(self.audio_output))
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
            .register_type::<PlayedBy>()
            .register_type::<ManualSongTime>()
            .register_type::<BeatSource>()
            .register_type::<BeatMapOrigin>()
            .register_type::<SongFinished>()
            .register_type::<BeatMapReady>()
            .add_systems(
                PreUpdate,
                (
                    advance_silent_output,
                    prepare_songs,
                    start_beat_map_tasks,
                    finish_beat_map_tasks,
                    (follow_sounds::<SongSound>, follow_sounds::<ManualSongTime>),
                    follow_live_beats,
                )
                    .chain()
                    .in_set(MusicDanceSystems::Clock),
            );
        #[cfg(feature = "bevy_audio")]
        app.add_systems(
            PreUpdate,
            (follow_sounds::<bevy::audio::AudioSink>, follow_sounds::<bevy::audio::SpatialAudioSink>)
                .after(finish_beat_map_tasks)
                .before(follow_live_beats)
                .in_set(MusicDanceSystems::Clock),
        );
        #[cfg(feature = "bevy_kira_audio")]
        app.register_type::<super::KiraAudioInstance>().add_systems(
            PreUpdate,
            super::kira_audio_instance::follow_kira_audio_instances
                .after(finish_beat_map_tasks)
                .before(follow_live_beats)
                .in_set(MusicDanceSystems::Clock),
        );
    }
}
