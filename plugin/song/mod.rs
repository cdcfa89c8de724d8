//! Songs: the asset, the audio output, the song entity, the sounds its clock can follow,
//! and the clock.

mod asset;
mod auto_beats;
mod beat_map_asset;
#[cfg(feature = "bevy_audio")]
mod bevy_audio_sink;
mod followed_sound;
#[cfg(feature = "bevy_kira_audio")]
mod kira_audio_instance;
mod kira_sound;
mod live_beats;
mod live_tap;
mod manual_time;
mod output;
mod player;
mod plugin;
pub(crate) mod systems;

pub use asset::{Song, SongLoadError, SongLoader};
pub use auto_beats::{BeatMapOrigin, BeatMapReady};
pub(crate) use auto_beats::{finish_beat_map_tasks, start_beat_map_tasks};
pub use beat_map_asset::{BeatMapLoadError, BeatMapLoader};
pub use followed_sound::{FollowedSound, SoundReading};
#[cfg(feature = "bevy_kira_audio")]
pub use kira_audio_instance::KiraAudioInstance;
pub use kira_sound::SongSound;
pub use live_beats::LiveBeats;
pub use live_tap::{LiveTap, LiveTapHandle};
pub use manual_time::ManualSongTime;
pub use output::{AudioOutput, AudioOutputMode, SILENT_BUFFER_FRAMES, SILENT_SAMPLE_RATE};
pub use player::{BeatSource, PlayedBy, SongClock, SongFinished, SongPlayback, SongPlayer, SongSpawnOrder, SongState};
pub(crate) use player::{add_to_spawn_order, remove_from_spawn_order};
pub use plugin::SongPlugin;
