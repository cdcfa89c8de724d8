//! Bakes every dancer of a troupe into files for Blender and Maya: the thesis's "bake IK
//! keys" step, without Maya.
//!
//! ```text
//! cargo run --release --example bake -- assets/troupes/reel.troupe assets/music/reel.wav --out out/bake [--fps 30]
//! ```
//!
//! For each character of the master script it writes `<troupe>_character<N>.bvh` (the
//! built-in skeleton and every frame of the song) and `<troupe>_character<N>.glb` (glTF 2.0:
//! the skeleton, the built-in character's mesh skinned to it, and the animation). The beats
//! come from `song.beats.ron` beside the song when there is one; else from `song.beats` (a
//! beat list, with the song's loudness analysed for `DYNAMICS: on`); else the song is
//! analysed. See docs/baking.md for axes, units and importing; `dance_report` measures the
//! same frames.

#[path = "support/show.rs"]
mod show;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use bevy_music_dance::export::{bake, write_bvh, write_glb};
const USAGE: &str = "usage: bake SHOW.troupe SONG [--out DIR] [--fps N] [--seconds S]

  SHOW.troupe   a master script (its MAPPING names the dances)
  SONG          the song it is danced to (WAV, OGG, FLAC or MP3)
  --out         where to write the files (default out/bake)
  --fps         frames per second of the baked keys (default 30)
  --seconds     bake only the first S seconds (0: a character in its first pose)";

struct Args {
    troupe: PathBuf,
    song: PathBuf,
    out: PathBuf,
    fps: f64,
    seconds: Option<f64>,
}

fn parse_args(mut args: impl Iterator<Item = String>) -> Result<Args, String> {
    let (mut troupe, mut song, mut out, mut fps, mut seconds) = (None, None, PathBuf::from("out/bake"), 30.0, None);
    let number = |flag: &str, text: String, positive: bool| {
        text.parse().ok().filter(|x: &f64| x.is_finite() && (*x > 0.0 || !positive && *x == 0.0)).ok_or(format!(
            "{flag} needs a {} number, not '{text}'",
            if positive { "positive" } else { "non-negative" }
        ))
    };
    while let Some(arg) = args.next() {
        let mut value = |name: &str| args.next().ok_or_else(|| format!("{name} needs a value"));
        match arg.as_str() {
            "-h" | "--help" => return Err(USAGE.to_string()),
            "--out" => out = PathBuf::from(value("--out")?),
            "--fps" => fps = number("--fps", value("--fps")?, true)?,
            "--seconds" => seconds = Some(number("--seconds", value("--seconds")?, false)?),
            flag if flag.starts_with("--") => return Err(format!("unknown option {flag}\n{USAGE}")),
            path if troupe.is_none() => troupe = Some(PathBuf::from(path)),
            path if song.is_none() => song = Some(PathBuf::from(path)),
            extra => return Err(format!("unexpected argument '{extra}'\n{USAGE}")),
        }
    }
    match (troupe, song) {
        (Some(troupe), Some(song)) => Ok(Args { troupe, song, out, fps, seconds }),
        _ => Err(USAGE.to_string()),
    }
}

fn main() -> ExitCode {
    show::exit_code(run())
}

fn run() -> Result<(), String> {
    let args = parse_args(std::env::args().skip(1))?;
    let show = show::load(&args.troupe, &args.song).map_err(|e| format!("{e}; nothing written"))?;
    let duration = args.seconds.map_or(show.duration, |s| s.min(show.duration));
    let characters = &show.characters;

    std::fs::create_dir_all(&args.out).map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    let stem = args.troupe.file_stem().and_then(|s| s.to_str()).unwrap_or("troupe");
    for c in characters {
        let clip = bake(&c.timeline, duration, args.fps).map_err(|e| format!("character {}: {e}", c.id))?;
        let name = format!("{stem}_character{}", c.id);
        let glb = write_glb(&clip, &name).map_err(|e| format!("{name}: {e}"))?;
        let summary = format!(
            "{} joints, {} frames at {} fps ({:.2} s), {} moves",
            clip.skeleton.joints.len(),
            clip.frames(),
            args.fps,
            clip.duration(),
            c.timeline.moves.len()
        );
        write(&args.out.join(format!("{name}.bvh")), write_bvh(&clip).as_bytes(), &summary)?;
        write(&args.out.join(format!("{name}.glb")), &glb, &summary)?;
    }
    Ok(())
}

fn write(path: &Path, bytes: &[u8], summary: &str) -> Result<(), String> {
    std::fs::write(path, bytes).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    println!("wrote {} ({:.1} MB): {summary}", path.display(), bytes.len() as f64 / 1e6);
    Ok(())
}
