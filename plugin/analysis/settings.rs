//! Which algorithm produced a beat map, with every parameter it used.

use serde::{Deserialize, Serialize};

/// The algorithm and parameters of one analysis run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum AnalysisSettings {
    /// A constant-tempo grid given by the game (a kira clock, authored music): no analysis.
    Constant { bpm: f64, first_beat: f64, beats_per_bar: u8 },
    /// Beats read from a list (a ground-truth `.beats` file, a MIDI tempo map): no analysis.
    Listed,
}
