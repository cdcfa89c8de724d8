//! Songs as Bevy assets: `.wav`, `.ogg`, `.flac` and `.mp3` files decoded once
//! into what kira plays and what analysis reads.

use std::sync::Arc;

use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::prelude::*;
use kira::sound::static_sound::StaticSoundData;

use crate::asset_file::{AssetReadError, read_asset_file};
use crate::audio::{Audio, DecodeError, decode_song};

/// A decoded song.
#[derive(Asset, TypePath, Clone)]
pub struct Song {
    /// The sound kira plays.
    pub sound: StaticSoundData,
    /// The mono mix the beat tracker analyses.
    pub audio: Arc<Audio>,
}

impl Song {
    /// Length in seconds.
    pub fn duration(&self) -> f64 {
        self.audio.duration()
    }
}

/// Loads [`Song`]s.
#[derive(Default, TypePath)]
pub struct SongLoader;

/// Why a song did not load.
#[derive(Debug, thiserror::Error)]
pub enum SongLoadError {
    /// The file could not be read.
    #[error(transparent)]
    Read(#[from] AssetReadError),
    /// The file is not audio the decoders know (or is broken).
    #[error(transparent)]
    Decode(#[from] DecodeError),
}

impl AssetLoader for SongLoader {
    type Asset = Song;
    type Settings = ();
    type Error = SongLoadError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _: &(),
        context: &mut LoadContext<'_>,
    ) -> Result<Song, SongLoadError> {
        let file = read_asset_file(reader, context).await?;
        let decoded = decode_song(&file.bytes, &file.path)?;
        Ok(Song { sound: decoded.sound, audio: Arc::new(decoded.audio) })
    }

    fn extensions(&self) -> &[&str] {
        &["wav", "ogg", "oga", "flac", "mp3"]
    }
}
