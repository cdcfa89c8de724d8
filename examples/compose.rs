//! Renders the project's bundled songs and their exact beats: "The Bevy Reel" and a medley
//! (sections of their own tempo, key and band, some coming back), or a set of medleys with
//! their known sections for judging structure analysis and generated dances.
//!
//! ```text
//! cargo run --release --example compose -- [assets/music]
//! cargo run --release --example compose -- --medleys 1-20 [--seconds 150] [--rate 22050] DIR
//! ```
//! writes `reel.wav` (44.1 kHz, 16-bit, mono) and `reel.beats` (one beat per line: seconds, a
//! tab, the beat's number in its bar) and `medley.wav` (75 s at 22.05 kHz) with its `.beats`
//! into the folder; with `--medleys`, `medley-<seed>.wav`, `.beats` and `.sections` (one section
//! per line: its start in seconds, a tab, its label) for each seed.

use std::path::{Path, PathBuf};

use bevy_music_dance::analysis::format_beat_list;
use bevy_music_dance::synth::{Composition, render_medley, render_reel};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let (mut dir, mut medleys, mut seconds, mut rate) = (PathBuf::from("assets/music"), None, 150.0, 22_050);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--medleys" => {
                let span = args.next().ok_or("--medleys needs FIRST-LAST")?;
                let (a, b) = span.split_once('-').ok_or("--medleys needs FIRST-LAST")?;
                medleys = Some(a.parse::<u64>()?..=b.parse::<u64>()?);
            }
            "--seconds" => seconds = args.next().ok_or("--seconds needs a value")?.parse()?,
            "--rate" => rate = args.next().ok_or("--rate needs a value")?.parse()?,
            _ => dir = PathBuf::from(arg),
        }
    }
    std::fs::create_dir_all(&dir)?;
    match medleys {
        Some(seeds) => {
            for seed in seeds {
                let song = render_medley(seed, seconds, rate);
                write(&dir, &format!("medley-{seed}"), &song)?;
                let sections: String = song.sections.iter().map(|s| format!("{:.6}\t{}\n", s.start, s.label)).collect();
                std::fs::write(dir.join(format!("medley-{seed}.sections")), sections)?;
            }
        }
        None => {
            write(&dir, "reel", &render_reel(44_100))?;
            write(&dir, "medley", &render_medley(2027, 75.0, 22_050))?;
        }
    }
    Ok(())
}

/// Writes `<name>.wav` (16-bit mono) and `<name>.beats` into `dir`.
fn write(dir: &Path, name: &str, song: &Composition) -> Result<(), Box<dyn std::error::Error>> {
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: song.audio.sample_rate,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let wav = dir.join(format!("{name}.wav"));
    let mut writer = hound::WavWriter::create(&wav, spec)?;
    for &s in &song.audio.samples {
        writer.write_sample((s.clamp(-1.0, 1.0) * f32::from(i16::MAX)).round() as i16)?;
    }
    writer.finalize()?;
    let beats = dir.join(format!("{name}.beats"));
    std::fs::write(&beats, format_beat_list(song.beats.iter().copied()))?;
    println!(
        "wrote {} ({:.1} s) and {} ({} beats)",
        wav.display(),
        song.audio.duration(),
        beats.display(),
        song.beats.len()
    );
    Ok(())
}
