#![allow(dead_code)] // Each example uses a part of it.
//! A master script compiled on a song: what `bake` and `dance_report` share. The beats come
//! from `song.beats.ron` beside the song when there is one; else from `song.beats` (a beat
//! list, with the song's loudness and structure analysed); else the song is analysed.
//!
//! An example includes it with `#[path = "support/show.rs"] mod show;`.

use std::path::Path;

use bevy_music_dance::analysis::{self, AnalysisSettings, BeatMap, parse_beat_list};
use bevy_music_dance::audio::{Audio, decode_song};
use bevy_music_dance::choreo::style::StyleRegistry;
use bevy_music_dance::choreo::{CompileSettings, CompiledCharacter, Compilers, compile_troupe, idle_warnings};
use bevy_music_dance::script::{FsSource, ResolveOptions, resolve_troupe};

/// The seed of the RANDOM blocks of mapping scripts (the plugin's default seed).
pub const SEED: u64 = 1;

/// The song, its beats and every character's compiled dance.
pub struct Show {
    /// The song's length, seconds.
    pub duration: f64,
    pub beats: BeatMap,
    pub characters: Vec<CompiledCharacter>,
}

/// Reads and compiles `troupe` on `song`, printing what it found (the song, where its beats
/// came from, script and compiler warnings, idle spans). Errors stop it.
pub fn load(troupe: &Path, song: &Path) -> Result<Show, String> {
    let song_name = song.display().to_string();
    let bytes = std::fs::read(song).map_err(|e| format!("cannot read {song_name}: {e}"))?;
    let audio = decode_song(&bytes, &song_name).map_err(|e| e.to_string())?.audio;
    let beats = beat_map(song, &audio)?;
    println!("{song_name}: {:.2} s, {} beats, {:.1} BPM", audio.duration(), beats.beats.len(), beats.tempo.bpm);

    let troupe_name = troupe.display().to_string();
    let text = std::fs::read_to_string(troupe).map_err(|e| format!("cannot read {troupe_name}: {e}"))?;
    let plan = resolve_troupe(&troupe_name, &text, &FsSource, &StyleRegistry::builtin(), ResolveOptions::default());
    if !plan.diagnostics.is_empty() {
        eprintln!("{}", plan.render_diagnostics());
    }
    if plan.has_errors() {
        return Err(format!("{troupe_name} has errors"));
    }
    let characters = compile_troupe(&plan.value, &beats, &Compilers::builtin(), &CompileSettings::default(), SEED);
    if characters.is_empty() {
        return Err(format!("{troupe_name} has no CHARACTER"));
    }
    for c in &characters {
        for w in c.warnings.iter().chain(&idle_warnings(&c.timeline, &beats)) {
            let place = w.origin.first().map(|o| format!("{}:{}:{}: ", o.file, o.line, o.column)).unwrap_or_default();
            eprintln!("warning: character {}: {place}{}", c.id, w.message);
        }
    }
    Ok(Show { duration: audio.duration(), beats, characters })
}

/// The exit status of a command-line example: success, or its error printed and failure.
pub fn exit_code(result: Result<(), String>) -> std::process::ExitCode {
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            std::process::ExitCode::FAILURE
        }
    }
}

/// The song's beats: its `.beats.ron`, else its `.beats` list with analysed loudness and
/// structure, else the analysis.
pub fn beat_map(song: &Path, audio: &Audio) -> Result<BeatMap, String> {
    let analyse = || analysis::analyze(audio, &AnalysisSettings::default()).map_err(|e| format!("analysis: {e}"));
    let ron_path = song.with_extension("beats.ron");
    if let Ok(text) = std::fs::read_to_string(&ron_path) {
        println!("beats from {}", ron_path.display());
        return ron::from_str(&text).map_err(|e| format!("{} is not a beat map: {e}", ron_path.display()));
    }
    let list_path = song.with_extension("beats");
    if let Ok(text) = std::fs::read_to_string(&list_path) {
        let listed = parse_beat_list(&text).map_err(|e| format!("{}: {e}", list_path.display()))?;
        let mut map = BeatMap::from_listed_beats(&listed, audio.duration());
        map.dynamics = analyse()?.dynamics;
        map.structure = analysis::analyze_structure(audio, &map);
        println!("beats from {}, loudness and structure analysed", list_path.display());
        return Ok(map);
    }
    println!("no {} or {}: analysing the song", ron_path.display(), list_path.display());
    analyse()
}
