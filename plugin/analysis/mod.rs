//! Music analysis: mono audio in, [`BeatMap`] out. Pure Rust, no bevy types.

pub mod auto;
mod beat_list;
mod beat_map;
mod error;
pub mod eval;
pub mod live;
mod settings;
pub mod structure;
pub mod thesis;

pub use beat_list::{ListedBeat, format_beat_list, parse_beat_list};
pub use beat_map::{Beat, BeatMap, Dynamics, DynamicsChange, DynamicsSpan, Tempo, TempoCandidate};
pub use error::AnalysisError;
pub use settings::AnalysisSettings;
pub use structure::{Structure, analyze_structure};

/// Analyses `audio` with the algorithm and parameters `settings` names: its beats, then its
/// structure on them ([`analyze_structure`]).
pub fn analyze(audio: &crate::audio::Audio, settings: &AnalysisSettings) -> Result<BeatMap, AnalysisError> {
    let mut map = analyze_beats(audio, settings)?;
    map.structure = analyze_structure(audio, &map);
    Ok(map)
}

/// The beat map of `audio` without its structure.
fn analyze_beats(audio: &crate::audio::Audio, settings: &AnalysisSettings) -> Result<BeatMap, AnalysisError> {
    match settings {
        AnalysisSettings::Constant { bpm, first_beat, beats_per_bar } => {
            Ok(BeatMap::constant_tempo(*bpm, audio.duration(), *first_beat, *beats_per_bar))
        }
        AnalysisSettings::Listed => Err(AnalysisError::InvalidParameter {
            name: "settings",
            reason: "a listed beat map is read from its beat list, not analysed".into(),
        }),
        AnalysisSettings::Auto(params) => auto::analyze(audio, params),
        AnalysisSettings::Thesis(params) => thesis::analyze(audio, params),
    }
}
