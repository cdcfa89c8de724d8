//! Writes the tempo octave features of development sets' true beats, the data the tempo
//! octave model (`analysis::auto`, `octave_weights.rs`) is fitted on by `tools/octave/fit.py`.
//!
//! ```text
//! cargo run --release --example octave_features -- FOLDER... > octave.tsv
//! ```
//! For every song with a truth in each FOLDER (`X.wav` + `X.beats`, and its `manifest.tsv`
//! row when there is one): the features of its true beats (`label` = beat) and of every
//! other true beat, from the first and from the second (`label` = every_other): what the
//! tracker sees when it is right and when it follows half the tempo. Tab-separated, one
//! header line.

#[path = "support/dev_set.rs"]
mod dev_set;
#[path = "support/show.rs"]
mod show;

use std::path::PathBuf;

use bevy_music_dance::analysis::auto::{AutoParams, PhaseProbe, octave_feature_names};
use bevy_music_dance::audio::decode_song;

const USAGE: &str = "usage: octave_features FOLDER... > octave.tsv";

fn main() -> std::process::ExitCode {
    show::exit_code(run(std::env::args().skip(1).map(PathBuf::from).collect()))
}

fn run(folders: Vec<PathBuf>) -> Result<(), String> {
    if folders.is_empty() || folders.iter().any(|f| f.to_string_lossy().starts_with('-')) {
        return Err(USAGE.into());
    }
    println!("set\tsong\tgroups\tlabel\t{}", octave_feature_names().join("\t"));
    for folder in &folders {
        let set = folder.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        for song in dev_set::songs_in(folder)? {
            if let Err(message) = write_song(&set, &song) {
                eprintln!("{}: {message}", song.audio.display());
            }
        }
    }
    Ok(())
}

fn write_song(set: &str, song: &dev_set::DevSong) -> Result<(), String> {
    let truth: Vec<f64> = song.truth()?.iter().map(|b| b.time).collect();
    let bytes = std::fs::read(&song.audio).map_err(|e| e.to_string())?;
    let audio = decode_song(&bytes, &song.audio.to_string_lossy()).map_err(|e| e.to_string())?.audio;
    let probe = PhaseProbe::new(&audio, &AutoParams::default()).map_err(|e| e.to_string())?;
    let groups = song.groups().join(",");
    let row = |label: &str, beats: &[f64]| {
        if let Some(features) = probe.octave_features(beats) {
            let values: Vec<String> = features.iter().map(|v| format!("{v:.5}")).collect();
            println!("{set}\t{}\t{groups}\t{label}\t{}", song.name, values.join("\t"));
        }
    };
    row("beat", &truth);
    for first in 0..2 {
        let every_other: Vec<f64> = truth.iter().skip(first).step_by(2).copied().collect();
        row("every_other", &every_other);
    }
    Ok(())
}
