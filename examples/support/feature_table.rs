//! The tables the fitted models of `analysis::auto` are fitted on (`tools/phase/fit.py`,
//! `tools/octave/fit.py`): for every song with a truth in each folder (`X.wav` + `X.beats`,
//! and its `manifest.tsv` row when there is one), one row per labelled list of beat times: set,
//! song, groups, the label, then the list's features. Tab-separated, one header line.

use std::path::PathBuf;
use std::process::ExitCode;

use bevy_music_dance::analysis::auto::{AutoParams, PhaseProbe};
use bevy_music_dance::audio::decode_song;

use crate::dev_set;

/// The example's `main`: writes the table of the folders on the command line to standard
/// output, the label column called `label`, the feature columns `names`; `lists` gives a
/// song's labelled beat lists from its true beats (and what the tracker would make of them),
/// `features` one list's features (none: no row). Errors, and a bad command line (`usage`),
/// go to standard error.
pub fn main<const N: usize>(
    usage: &str,
    label: &str,
    names: &[String],
    lists: impl Fn(&PhaseProbe, &[f64]) -> Vec<(&'static str, Vec<f64>)>,
    features: impl Fn(&PhaseProbe, &[f64]) -> Option<[f64; N]>,
) -> ExitCode {
    let folders: Vec<PathBuf> = std::env::args().skip(1).map(PathBuf::from).collect();
    match write(&folders, usage, label, names, lists, features) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}

fn write<const N: usize>(
    folders: &[PathBuf],
    usage: &str,
    label: &str,
    names: &[String],
    lists: impl Fn(&PhaseProbe, &[f64]) -> Vec<(&'static str, Vec<f64>)>,
    features: impl Fn(&PhaseProbe, &[f64]) -> Option<[f64; N]>,
) -> Result<(), String> {
    if folders.is_empty() || folders.iter().any(|f| f.to_string_lossy().starts_with('-')) {
        return Err(usage.into());
    }
    println!("set\tsong\tgroups\t{label}\t{}", names.join("\t"));
    for folder in folders {
        let set = folder.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        for song in dev_set::songs_in(folder)? {
            if let Err(message) = write_song(&set, &song, &lists, &features) {
                eprintln!("{}: {message}", song.audio.display());
            }
        }
    }
    Ok(())
}

fn write_song<const N: usize>(
    set: &str,
    song: &dev_set::DevSong,
    lists: &impl Fn(&PhaseProbe, &[f64]) -> Vec<(&'static str, Vec<f64>)>,
    features: &impl Fn(&PhaseProbe, &[f64]) -> Option<[f64; N]>,
) -> Result<(), String> {
    let truth: Vec<f64> = song.truth()?.iter().map(|b| b.time).collect();
    let bytes = std::fs::read(&song.audio).map_err(|e| e.to_string())?;
    let audio = decode_song(&bytes, &song.audio.to_string_lossy()).map_err(|e| e.to_string())?.audio;
    let probe = PhaseProbe::new(&audio, &AutoParams::default()).map_err(|e| e.to_string())?;
    let groups = song.groups().join(",");
    for (label, beats) in lists(&probe, &truth) {
        if let Some(values) = features(&probe, &beats) {
            let values: Vec<String> = values.iter().map(|v| format!("{v:.5}")).collect();
            println!("{set}\t{}\t{groups}\t{label}\t{}", song.name, values.join("\t"));
        }
    }
    Ok(())
}
