//! Writes the beat phase features of development sets' true beats, the data the beat phase
//! model (`analysis::auto`, `phase_weights.rs`) is fitted on by `tools/phase/fit.py`.
//!
//! ```text
//! cargo run --release --example phase_features -- FOLDER... > features.tsv
//! ```
//! For every song with a truth in each FOLDER (`X.wav` + `X.beats`, and its `manifest.tsv`
//! row when there is one): the features of its true beats in windows of 64 beats every 32
//! (`kind` = window) and of all of them (`kind` = song). Every feature changes sign when the
//! beats move by half a beat, so these rows are the model's positive examples and their
//! negations its negative ones. Tab-separated, one header line.

#[path = "support/dev_set.rs"]
mod dev_set;
#[path = "support/feature_table.rs"]
mod feature_table;

use bevy_music_dance::analysis::auto::phase_feature_names;

const USAGE: &str = "usage: phase_features FOLDER... > features.tsv";
/// Beats per window, and between window starts.
const WINDOW: usize = 64;
const HOP: usize = 32;

fn main() -> std::process::ExitCode {
    feature_table::main(
        USAGE,
        "kind",
        &phase_feature_names(),
        |_, truth| {
            let windows = (0..truth.len().saturating_sub(HOP))
                .step_by(HOP)
                .map(|start| ("window", truth[start..(start + WINDOW).min(truth.len())].to_vec()));
            windows.chain([("song", truth.to_vec())]).collect()
        },
        |probe, beats| probe.features(beats),
    )
}
