//! [`MusicDanceSettings`]: the plugin's settings as a resource its systems read.

use bevy::prelude::*;

use crate::analysis::AnalysisSettings;

/// The plugin's settings, as a resource the systems read. [`MusicDancePlugin`](crate::MusicDancePlugin)
/// inserts it from its fields; change it at run time to recalibrate (`latency`) or to change
/// how later scripts compile and songs are analysed.
#[derive(Resource, Reflect, Clone, Debug)]
#[reflect(Resource, Debug, Clone)]
pub struct MusicDanceSettings {
    /// Output latency in seconds, subtracted from the audio position.
    pub latency: f64,
    /// Frames per second of `START f` frame numbers in scripts.
    pub start_frame_rate: f64,
    /// Move each script's `START f` frame onto the song's nearest beat.
    pub snap_starts: bool,
    /// How songs without a `.beats.ron` are analysed.
    pub analysis: AnalysisSettings,
    /// The seed of `.groove` scripts' RANDOM choices.
    pub seed: u64,
}
