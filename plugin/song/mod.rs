//! Songs: the asset, the audio output, the song entity and its clock.

mod asset;
mod beat_map_asset;
mod output;
mod player;
pub(crate) mod systems;

pub use asset::{Song, SongLoadError, SongLoader};
pub use beat_map_asset::{BeatMapLoadError, BeatMapLoader};
pub use output::{AudioOutput, AudioOutputMode, SILENT_BUFFER_FRAMES, SILENT_SAMPLE_RATE};
pub use player::{BeatSource, SongClock, SongFinished, SongPlayback, SongPlayer, SongState};
pub use systems::SongSound;
