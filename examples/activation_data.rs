//! Writes the log band spectrograms of development sets' songs, the data the learned beat
//! activation (`analysis::auto`, `activation_weights.rs`) is fitted on by
//! `tools/activation/train.py`.
//!
//! ```text
//! cargo run --release --example activation_data -- FOLDER OUT_FOLDER > OUT_FOLDER.groups
//! ```
//! For every song with a truth in FOLDER (`X.wav` + `X.beats`): `OUT_FOLDER/X.f32`, the band
//! count and then the bands' log magnitudes frame by frame (little-endian f32); and a line
//! `X<TAB>groups` on stdout (its manifest groups, e.g. `split=held`).

#[path = "support/dev_set.rs"]
mod dev_set;
#[path = "support/show.rs"]
mod show;

use std::io::Write;
use std::path::Path;

use bevy_music_dance::analysis::auto::{AutoParams, band_spectrogram};
use bevy_music_dance::audio::decode_song;

const USAGE: &str = "usage: activation_data FOLDER OUT_FOLDER > OUT_FOLDER.groups";

fn main() -> std::process::ExitCode {
    show::exit_code(run(std::env::args().skip(1).collect()))
}

fn run(args: Vec<String>) -> Result<(), String> {
    let [folder, out] = args.as_slice() else { return Err(USAGE.into()) };
    let out = Path::new(out);
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    for song in dev_set::songs_in(Path::new(folder))? {
        // The fit reads the truth beside the song: a song whose truth does not parse is left out.
        if let Err(e) = song.truth() {
            eprintln!("{e}");
            continue;
        }
        let bytes = std::fs::read(&song.audio).map_err(|e| format!("cannot read {}: {e}", song.audio.display()))?;
        let audio = decode_song(&bytes, &song.audio.to_string_lossy()).map_err(|e| e.to_string())?.audio;
        let (count, bands) = match band_spectrogram(&audio, &AutoParams::default()) {
            Ok(spectrogram) => spectrogram,
            Err(e) => {
                eprintln!("{}: {e}", song.name);
                continue;
            }
        };
        let path = out.join(format!("{}.f32", song.name));
        let bytes: Vec<u8> = std::iter::once(count as f32).chain(bands).flat_map(f32::to_le_bytes).collect();
        std::fs::File::create(&path)
            .and_then(|mut file| file.write_all(&bytes))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        println!("{}\t{}", song.name, song.groups().join(","));
    }
    Ok(())
}
