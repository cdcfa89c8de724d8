//! Writes a dance for a song nobody scripted: analyses the song (beats, loudness, structure),
//! generates a troupe (`choreo::generate`) and writes `OUT/<song stem>.troupe` with the scripts
//! it maps (`.dance` files for the Celtic style, `.groove` files for hip-hop), then prints the
//! structure it used and the moves it chose.
//!
//! ```text
//! cargo run --release --example choreograph -- song.wav [--style celtic|hiphop] [--dancers N] [--seed S]
//!     [--relation unison|canon|call|variation|mirror] [--formation line|two-lines|circle|grid] [--out DIR]
//! cargo run --release --example bake -- DIR/song.troupe song.wav        # bake it
//! cargo run --release --example dance_report -- DIR/song.troupe song.wav  # judge it
//! ```
//!
//! The beats come from where `bake` takes them (`song.beats.ron`, `song.beats`, or analysis),
//! so the three agree. The scripts are ordinary scripts: edit them and `check` them.

#[path = "support/show.rs"]
mod show;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use bevy_music_dance::audio::decode_song;
use bevy_music_dance::choreo::generate::{Formation, GenerateOptions, Relation, Style, generate};

const USAGE: &str = "usage: choreograph SONG [--style celtic|hiphop] [--dancers N] [--seed S] \
                     [--relation unison|canon|call|variation|mirror] [--formation line|two-lines|circle|grid] [--out DIR]";

fn main() -> ExitCode {
    show::exit_code(run())
}

fn run() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let mut song: Option<PathBuf> = None;
    let mut options = GenerateOptions::default();
    let mut out = PathBuf::from("out/choreograph");
    while let Some(arg) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{arg} needs a value\n{USAGE}"));
        match arg.as_str() {
            "--dancers" => options.dancers = value()?.parse().map_err(|e| format!("--dancers: {e}"))?,
            "--seed" => options.seed = value()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--relation" => {
                let name = value()?;
                options.relation =
                    Relation::from_name(&name).ok_or_else(|| format!("unknown relation {name}\n{USAGE}"))?;
            }
            "--formation" => {
                options.formation = match value()?.as_str() {
                    "line" => Formation::Line,
                    "two-lines" => Formation::TwoLines,
                    "circle" => Formation::Circle,
                    "grid" => Formation::Grid,
                    other => return Err(format!("unknown formation {other}\n{USAGE}")),
                }
            }
            "--out" => out = PathBuf::from(value()?),
            "--style" => {
                let name = value()?;
                options.style = Style::from_name(&name).ok_or_else(|| format!("unknown style {name}\n{USAGE}"))?;
            }
            _ if song.is_none() && !arg.starts_with("--") => song = Some(PathBuf::from(arg)),
            _ => return Err(USAGE.into()),
        }
    }
    let song = song.ok_or(USAGE)?;
    let name = song.display().to_string();
    let bytes = std::fs::read(&song).map_err(|e| format!("cannot read {name}: {e}"))?;
    let audio = decode_song(&bytes, &name).map_err(|e| e.to_string())?.audio;
    let map = show::beat_map(&song, &audio)?;
    let stem = song.file_stem().and_then(|s| s.to_str()).unwrap_or("song").to_string();
    let started = std::time::Instant::now();
    let troupe = generate(&map, &stem, &options);
    let took = started.elapsed();

    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let write = |path: &Path, text: &str| std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()));
    let troupe_path = out.join(format!("{stem}.troupe"));
    write(&troupe_path, &troupe.troupe)?;
    for (file, text) in &troupe.scripts {
        write(&out.join(file), text)?;
    }

    let structure = &map.structure;
    println!(
        "{name}: {:.1} s, {} beats, {:.1} BPM, {} bars in {} phrases and {} sections",
        audio.duration(),
        map.beats.len(),
        map.tempo.bpm,
        structure.bars.len(),
        structure.phrases.len(),
        structure.sections.len()
    );
    for choice in &troupe.sections {
        let section = &choice.section;
        let energy = structure.section_energy(section);
        // A phrase danced half-time (a move a beat) is marked with a `/2`.
        let tiers: Vec<String> = choice
            .tiers
            .iter()
            .zip(&choice.half_time)
            .map(|(t, &half)| format!("{t:?}{}", if half { "/2" } else { "" }))
            .collect();
        println!(
            "  section {} at {:7.2} s, bars {:3}-{:3}, energy {energy:.2}{}: {}",
            section.label,
            choice.start,
            section.first_bar + 1,
            section.first_bar + section.bars,
            if choice.repeat { " (repeats its figures)" } else { "" },
            tiers.join(" ")
        );
        let pieces = choice.figures.iter().flatten().map(|piece| piece.text());
        println!("      moves: {}", move_names(pieces).join(", "));
    }
    println!(
        "wrote {} and {} script(s) for {} dancers ({:?}, {:?}, {:?}) in {:.2} ms",
        troupe_path.display(),
        troupe.scripts.len(),
        options.dancers,
        options.style,
        options.relation,
        options.formation,
        took.as_secs_f64() * 1000.0
    );
    Ok(())
}

/// The moves named in script statements (`SIDESTEP 2;`, `STRONG_BEAT HEADBOB: HeadCtrl, …;`),
/// each once, in the order they first come.
fn move_names<'a>(texts: impl Iterator<Item = &'a str>) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for statement in texts.flat_map(|text| text.split([';', ','])) {
        let words = statement.split_whitespace().skip_while(|w| w.ends_with("_BEAT"));
        let Some(name) = words.map(|w| w.trim_end_matches(':')).next() else { continue };
        if !names.iter().any(|n| n == name) {
            names.push(name.to_string());
        }
    }
    names
}
