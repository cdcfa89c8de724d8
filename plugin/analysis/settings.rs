//! Which algorithm produced a beat map, with every parameter it used.

use serde::{Deserialize, Serialize};

/// The algorithm and parameters of one analysis run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum AnalysisSettings {
    /// A constant-tempo grid given by the game (a kira clock, authored music): no analysis.
    Constant {
        /// The tempo, beats per minute.
        bpm: f64,
        /// Time of the first beat (a downbeat), seconds.
        first_beat: f64,
        /// Beats in a bar (at least 1).
        beats_per_bar: u8,
    },
    /// Beats read from a list (a ground-truth `.beats` file, a MIDI tempo map): no analysis.
    Listed,
    /// The default, fully automatic algorithm ([`crate::analysis::auto`]).
    Auto(crate::analysis::auto::AutoParams),
    /// The thesis's algorithms, faithfully ([`crate::analysis::thesis`]); needs a per-song threshold.
    Thesis(crate::analysis::thesis::ThesisParams),
}

impl Default for AnalysisSettings {
    /// The default algorithm with its default constants: what the plugin uses.
    fn default() -> Self {
        Self::Auto(crate::analysis::auto::AutoParams::default())
    }
}
