//! Checks a choreography script and prints its timing.
//!
//! ```text
//! cargo run --example check -- assets/troupes/reel.troupe [--bpm 120 | --beats song.beats.ron] [--fps 24]
//!                                                        [--style waltz.ron]
//! ```
//!
//! Takes a master script (`.troupe`), a sequence script (`.dance`, `.txt`) or a mapping script
//! (`.groove`). Prints every error and warning with its line and a caret, then per character
//! each line's start and end in beats (and seconds, given `--bpm` or a beat map), the totals and
//! a sync report across characters. Exits with status 1 when there are errors.

use std::path::Path;
use std::process::ExitCode;

use bevy_music_dance::analysis::BeatMap;
use bevy_music_dance::choreo::style::{StyleCatalog, StyleRegistry};
use bevy_music_dance::script::{
    Diagnostic, FsSource, ResolveOptions, Timebase, dance_report, groove_report, resolve_dance, resolve_groove,
    resolve_troupe, troupe_report,
};

const USAGE: &str =
    "usage: check <script.troupe|.dance|.txt|.groove> [--bpm N | --beats song.beats.ron] [--fps N] [--style style.ron]";

/// Seconds → beats or beats → seconds.
type Conversion = Box<dyn Fn(f64) -> f64>;

/// The tempo the report uses.
enum Tempo {
    /// Nothing given: START frames are placed at this BPM and no seconds are shown.
    Assumed(f64),
    Bpm(f64),
    Map(Box<BeatMap>),
}

struct Args {
    script: String,
    tempo: Tempo,
    fps: f64,
    styles: Vec<String>,
}

fn parse_args() -> Result<Args, String> {
    let mut args = std::env::args().skip(1);
    let mut script = None;
    let mut tempo = Tempo::Assumed(120.0);
    let mut fps = 24.0;
    let mut styles = Vec::new();
    let number = |flag: &str, value: Option<String>| -> Result<f64, String> {
        let value = value.ok_or(format!("{flag} needs a value"))?;
        match value.parse::<f64>() {
            Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
            _ => Err(format!("{flag} needs a positive number, not `{value}`")),
        }
    };
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--bpm" => tempo = Tempo::Bpm(number("--bpm", args.next())?),
            "--fps" => fps = number("--fps", args.next())?,
            "--beats" => {
                let path = args.next().ok_or("--beats needs a .beats.ron file")?;
                let text = std::fs::read_to_string(&path).map_err(|e| format!("cannot read {path}: {e}"))?;
                let map: BeatMap = ron::from_str(&text).map_err(|e| format!("{path} is not a beat map: {e}"))?;
                tempo = Tempo::Map(Box::new(map));
            }
            "--style" => styles.push(args.next().ok_or("--style needs a .ron style file")?),
            "-h" | "--help" => return Err(USAGE.to_string()),
            _ if script.is_none() && !arg.starts_with("--") => script = Some(arg),
            _ => return Err(format!("unexpected argument `{arg}`\n{USAGE}")),
        }
    }
    Ok(Args { script: script.ok_or(USAGE)?, tempo, fps, styles })
}

fn main() -> ExitCode {
    match run() {
        Ok(clean) if clean => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::from(2)
        }
    }
}

/// Prints the report; `Ok(false)` when the script has errors.
fn run() -> Result<bool, String> {
    let args = parse_args()?;
    let text = std::fs::read_to_string(&args.script).map_err(|e| format!("cannot read {}: {e}", args.script))?;
    let mut registry = StyleRegistry::builtin();
    for path in &args.styles {
        let ron = std::fs::read_to_string(path).map_err(|e| format!("cannot read {path}: {e}"))?;
        registry.register(StyleCatalog::from_ron(&ron).map_err(|e| format!("{path}: {e}"))?);
    }

    let (beat_at, seconds_at): (Conversion, Option<Conversion>) = match &args.tempo {
        Tempo::Assumed(bpm) => {
            let bpm = *bpm;
            (Box::new(move |s| s * bpm / 60.0), None)
        }
        Tempo::Bpm(bpm) => {
            let bpm = *bpm;
            (Box::new(move |s| s * bpm / 60.0), Some(Box::new(move |b| b * 60.0 / bpm)))
        }
        Tempo::Map(map) => {
            let (a, b) = (map.clone(), map.clone());
            (Box::new(move |s| a.beat_at(s)), Some(Box::new(move |beat| b.seconds_at(beat))))
        }
    };
    let time = Timebase { fps: args.fps, beat_at: &*beat_at, seconds_at: seconds_at.as_deref() };
    if let Tempo::Assumed(bpm) = args.tempo {
        println!("(no --bpm or --beats: START frames are placed at {bpm} BPM, {} fps)\n", args.fps);
    }

    let extension = Path::new(&args.script).extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let options = ResolveOptions::default();
    let (diagnostics, sources, report, warnings) = match extension.as_str() {
        "troupe" => {
            let r = resolve_troupe(&args.script, &text, &FsSource, &registry, options);
            let (report, warnings) = troupe_report(&r.value, &time);
            (r.diagnostics, r.sources, report, warnings)
        }
        "groove" => {
            let style = registry.get("hiphop").ok_or("the hiphop style is not registered")?;
            let r = resolve_groove(&args.script, &text, style);
            let report = groove_report(&r.value, &time);
            (r.diagnostics, r.sources, report, Vec::new())
        }
        _ => {
            let style = registry.get("celtic").ok_or("the celtic style is not registered")?;
            let r = resolve_dance(&args.script, &text, style, options);
            let (report, warnings) = dance_report(&r.value, &time);
            (r.diagnostics, r.sources, report, warnings)
        }
    };
    let all: Vec<&Diagnostic> = diagnostics.iter().chain(&warnings).collect();
    for d in &all {
        println!("{}", d.render(sources.get(&d.file).map_or("", String::as_str)));
    }
    print!("{report}");
    let errors = all.iter().filter(|d| d.is_error()).count();
    println!("\n{errors} error(s), {} warning(s)", all.len() - errors);
    Ok(errors == 0)
}
