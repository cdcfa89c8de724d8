//! # bevy_music_dance
//!
//! A Bevy plugin that turns music into new dance animation: it analyses a song
//! (tempo, beats, strong and weak beats, loudness), reads choreography scripts,
//! and drives dancers so every move lands on a beat.
//!
//! The pure pipeline (no bevy types) is in [`audio`], [`analysis`], [`script`],
//! [`choreo`], [`motion`] and [`synth`]; the ECS side is [`MusicDancePlugin`]
//! with the [`song`], [`dance`] and [`character`] modules. [`export`] bakes dances into
//! BVH and glTF files.

#![warn(missing_docs)]

pub mod analysis;
mod announce;
mod asset_file;
pub mod audio;
pub mod character;
pub mod choreo;
pub mod clock;
pub mod dance;
pub mod export;
pub mod motion;
#[cfg(feature = "panel")]
mod panel;
mod plugin;
mod reflect_opaque;
pub mod script;
mod settings;
pub mod song;
pub mod synth;

pub use asset_file::AssetReadError;
#[cfg(feature = "panel")]
pub use panel::MusicDancePanelPlugin;
pub use plugin::{MusicDanceCorePlugin, MusicDancePlugin, MusicDanceSystems};
pub use settings::MusicDanceSettings;

/// Everything a game needs to get started.
pub mod prelude {
    pub use crate::analysis::BeatMap;
    pub use crate::character::{CustomCharacter, NamedCharacter};
    pub use crate::choreo::FootState;
    pub use crate::dance::{
        Choreography, DanceOnHold, DanceScript, DanceSource, DanceStyles, Dancer, DancerControls, DancerPose,
        DynamicsChanged, MoveEnded, MoveStarted, MusicDanceAppExt, ScriptError, SongBeat, Troupe,
    };
    pub use crate::song::{
        AudioOutputMode, BeatMapReady, BeatSource, Song, SongClock, SongFinished, SongPlayback, SongPlayer, SongState,
    };
    pub use crate::{MusicDancePlugin, MusicDanceSettings, MusicDanceSystems};
}
