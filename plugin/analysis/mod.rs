//! Music analysis: mono audio in, [`BeatMap`] out. Pure Rust, no bevy types.

mod beat_map;
mod settings;

pub use beat_map::{Beat, BeatMap, Dynamics, DynamicsChange, DynamicsSpan, Tempo, TempoCandidate};
pub use settings::AnalysisSettings;
