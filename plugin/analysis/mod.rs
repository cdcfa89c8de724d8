//! Music analysis: mono audio in, [`BeatMap`] out. Pure Rust, no bevy types.

mod beat_list;
mod beat_map;
mod settings;

pub use beat_list::{ListedBeat, format_beat_list, parse_beat_list};
pub use beat_map::{Beat, BeatMap, Dynamics, DynamicsChange, DynamicsSpan, Tempo, TempoCandidate};
pub use settings::AnalysisSettings;
