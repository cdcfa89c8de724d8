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
#[path = "support/show.rs"]
mod show;

use std::path::PathBuf;

use bevy_music_dance::analysis::auto::{AutoParams, PhaseProbe, phase_feature_names};
use bevy_music_dance::audio::decode_song;

const USAGE: &str = "usage: phase_features FOLDER... > features.tsv";
/// Beats per window, and between window starts.
const WINDOW: usize = 64;
const HOP: usize = 32;

fn main() -> std::process::ExitCode {
    show::exit_code(run(std::env::args().skip(1).map(PathBuf::from).collect()))
}

fn run(folders: Vec<PathBuf>) -> Result<(), String> {
    if folders.is_empty() || folders.iter().any(|f| f.to_string_lossy().starts_with('-')) {
        return Err(USAGE.into());
    }
    println!("set\tsong\tgroups\tkind\t{}", phase_feature_names().join("\t"));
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
    let row = |kind: &str, beats: &[f64]| {
        if let Some(features) = probe.features(beats) {
            let values: Vec<String> = features.iter().map(|v| format!("{v:.5}")).collect();
            println!("{set}\t{}\t{groups}\t{kind}\t{}", song.name, values.join("\t"));
        }
    };
    for start in (0..truth.len().saturating_sub(HOP)).step_by(HOP) {
        row("window", &truth[start..(start + WINDOW).min(truth.len())]);
    }
    row("song", &truth);
    Ok(())
}
