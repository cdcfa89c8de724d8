//! # bevy_music_dance
//!
//! A Bevy plugin that turns music into new dance animation.

pub mod analysis;
pub mod audio;
pub mod choreo;
pub mod clock;
pub mod motion;
pub mod script;
pub mod synth;
