//! Songs with known beats in a folder, for the examples that score beat tracking
//! (`eval_beats`, `live_beats`, `phase_features`): every `X.wav` (or .ogg/.flac/.mp3) with
//! an `X.beats` truth beside it, and the song's row of the folder's `manifest.tsv` when the
//! folder has one (`tools/devset/`: a header line, then one line per song, its name first,
//! e.g. `split` = tune or held).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use bevy_music_dance::analysis::{ListedBeat, parse_beat_list};

const AUDIO_EXTENSIONS: [&str; 4] = ["wav", "ogg", "flac", "mp3"];

/// One song of a development set.
pub struct DevSong {
    /// The file name without its extension.
    pub name: String,
    pub audio: PathBuf,
    pub beats: PathBuf,
    /// The song's manifest columns by header name (empty without a manifest).
    tags: BTreeMap<String, String>,
}

impl DevSong {
    /// The song's true beats.
    pub fn truth(&self) -> Result<Vec<ListedBeat>, String> {
        let text =
            std::fs::read_to_string(&self.beats).map_err(|e| format!("cannot read {}: {e}", self.beats.display()))?;
        parse_beat_list(&text).map_err(|e| format!("{}: {e}", self.beats.display()))
    }

    /// The manifest groups the song belongs to: its split (`split=held`), and each yes/no
    /// column it says yes to (`electronic_44`).
    pub fn groups(&self) -> Vec<String> {
        self.tags
            .iter()
            .filter_map(|(column, value)| match value.as_str() {
                "yes" => Some(column.clone()),
                _ if column == "split" => Some(format!("split={value}")),
                _ => None,
            })
            .collect()
    }
}

/// The songs of `folder` that have a truth, sorted by name.
pub fn songs_in(folder: &Path) -> Result<Vec<DevSong>, String> {
    let entries = std::fs::read_dir(folder).map_err(|e| format!("cannot read {}: {e}", folder.display()))?;
    let manifest = read_manifest(&folder.join("manifest.tsv"));
    let mut songs: Vec<DevSong> = entries
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|path| {
            path.extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| AUDIO_EXTENSIONS.iter().any(|x| x.eq_ignore_ascii_case(e)))
        })
        .filter(|path| path.with_extension("beats").is_file())
        .map(|audio| {
            let name = audio.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
            let tags = manifest.get(&name).cloned().unwrap_or_default();
            DevSong { beats: audio.with_extension("beats"), audio, name, tags }
        })
        .collect();
    songs.sort_by(|a, b| a.name.cmp(&b.name));
    if songs.is_empty() {
        return Err(format!("no songs with a .beats file in {}", folder.display()));
    }
    Ok(songs)
}

/// Each song's columns by header name; empty when there is no manifest.
fn read_manifest(path: &Path) -> BTreeMap<String, BTreeMap<String, String>> {
    let Ok(text) = std::fs::read_to_string(path) else { return BTreeMap::new() };
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines.next().map(|h| h.split('\t').collect()).unwrap_or_default();
    lines
        .filter_map(|line| {
            let cells: Vec<&str> = line.split('\t').collect();
            let name = cells.first()?.to_string();
            let tags = header.iter().zip(&cells).map(|(h, c)| (h.to_string(), c.to_string())).collect();
            Some((name, tags))
        })
        .collect()
}
