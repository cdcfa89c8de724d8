//! Renders the project's bundled song, "The Bevy Reel", and its exact beats.
//!
//! ```text
//! cargo run --release --example compose -- [assets/music]
//! ```
//! writes `reel.wav` (44.1 kHz, 16-bit, mono) and `reel.beats` (one beat per
//! line: seconds, a tab, the beat's number in its bar) into the folder.

use std::path::PathBuf;

use bevy_music_dance::analysis::format_beat_list;
use bevy_music_dance::synth::render_reel;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "assets/music".into()));
    std::fs::create_dir_all(&dir)?;
    let song = render_reel(44_100);
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: song.audio.sample_rate,
        bits_per_sample: 16,
        sample_format: hound::SampleFormat::Int,
    };
    let wav = dir.join("reel.wav");
    let mut writer = hound::WavWriter::create(&wav, spec)?;
    for &s in &song.audio.samples {
        writer.write_sample((s.clamp(-1.0, 1.0) * f32::from(i16::MAX)).round() as i16)?;
    }
    writer.finalize()?;
    let beats = dir.join("reel.beats");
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
