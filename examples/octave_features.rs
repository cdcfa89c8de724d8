//! Writes the tempo octave features of development sets' true beats, the data the tempo
//! octave model (`analysis::auto`, `octave_weights.rs`) is fitted on by `tools/octave/fit.py`.
//!
//! ```text
//! cargo run --release --example octave_features -- FOLDER... > octave.tsv
//! ```
//! For every song with a truth in each FOLDER (`X.wav` + `X.beats`, and its `manifest.tsv`
//! row when there is one): the features of its true beats (`label` = beat) and of every
//! other true beat, from the first or from the second, whichever the phase check keeps
//! (`label` = every_other; both where it keeps both): what the tracker sees when it is right
//! and when it follows half the tempo. Tab-separated, one header line.

#[path = "support/dev_set.rs"]
mod dev_set;
#[path = "support/feature_table.rs"]
mod feature_table;

use bevy_music_dance::analysis::auto::octave_feature_names;

const USAGE: &str = "usage: octave_features FOLDER... > octave.tsv";

fn main() -> std::process::ExitCode {
    feature_table::main(
        USAGE,
        "label",
        &octave_feature_names(),
        |probe, truth| {
            // The tracker meets every other beat only after the phase check: the half-tempo
            // grid it keeps, not the one it would move.
            let every_other = (0..2)
                .map(|first| truth.iter().skip(first).step_by(2).copied().collect::<Vec<f64>>())
                .filter(|half| probe.phase_kept(half))
                .map(|half| ("every_other", half));
            std::iter::once(("beat", truth.to_vec())).chain(every_other).collect()
        },
        |probe, beats| probe.octave_features(beats),
    )
}
