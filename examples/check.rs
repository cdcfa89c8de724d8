//! Checks a choreography script and prints its timing.
//!
//! ```text
//! cargo run --example check -- assets/troupes/reel.troupe [--bpm 120 | --beats song.beats.ron] [--fps 24]
//!                                                        [--style waltz.ron] [--no-snap]
//! ```
//!
//! Takes a master script (`.troupe`), a sequence script (`.dance`, `.txt`) or a mapping script
//! (`.groove`). Prints every error and warning with its line and a caret, then per character
//! each line's start and end in beats (and seconds, given `--bpm` or a beat map), the totals and
//! a sync report across characters. Given a tempo or a beat map it also places `START BEAT n`
//! and `START BAR n` on it, warns about START frames off its beat grid (and snaps them to the
//! nearest beat, as the plugin does, unless `--no-snap`), compiles the dance for the foot
//! rules, and with a beat map reports where a character stands still while the song plays.
//! Exits with status 1 when there are errors.

use std::path::Path;
use std::process::ExitCode;

use bevy_music_dance::analysis::BeatMap;
use bevy_music_dance::choreo::primitives::hiphop::GrooveRegistry;
use bevy_music_dance::choreo::style::{StyleCatalog, StyleRegistry};
use bevy_music_dance::choreo::{
    CompileSettings, Compilers, GrooveSettings, PrimitiveRegistry, Warning, compile, compile_groove, compile_troupe,
    idle_warnings,
};
use bevy_music_dance::script::{
    Diagnostic, FsSource, HIPHOP_STYLE, ResolveOptions, Severity, StartGrid, Timebase, dance_report, groove_report,
    resolve_dance, resolve_groove, resolve_troupe, troupe_report,
};

const USAGE: &str = "usage: check <script.troupe|.dance|.txt|.groove> [--bpm N | --beats song.beats.ron] [--fps N] \
                     [--style style.ron] [--no-snap]";

/// The tempo the report uses.
enum Tempo {
    /// Nothing given: START frames are placed at this BPM, no seconds are shown and nothing
    /// is checked against the music.
    Assumed(f64),
    Bpm(f64),
    Map(Box<BeatMap>),
}

struct Args {
    script: String,
    tempo: Tempo,
    fps: f64,
    styles: Vec<String>,
    snap: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut args = std::env::args().skip(1);
    let mut script = None;
    let mut tempo = Tempo::Assumed(120.0);
    let mut fps = 24.0;
    let mut styles = Vec::new();
    let mut snap = true;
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
            "--no-snap" => snap = false,
            "-h" | "--help" => return Err(USAGE.to_string()),
            _ if script.is_none() && !arg.starts_with("--") => script = Some(arg),
            _ => return Err(format!("unexpected argument `{arg}`\n{USAGE}")),
        }
    }
    Ok(Args { script: script.ok_or(USAGE)?, tempo, fps, styles, snap })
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

    // A tempo without a song is a grid from time 0 for an hour; only a beat map is the song.
    let (map, known, song) = match args.tempo {
        Tempo::Assumed(bpm) => {
            println!("(no --bpm or --beats: START frames are placed at {bpm} BPM, {} fps)\n", args.fps);
            (BeatMap::constant_tempo(bpm, 3600.0, 0.0, 4), false, false)
        }
        Tempo::Bpm(bpm) => (BeatMap::constant_tempo(bpm, 3600.0, 0.0, 4), true, false),
        Tempo::Map(map) => (*map, true, true),
    };
    let grid = StartGrid { map: &map, fps: args.fps, snap: args.snap && known, warn: known };
    let time = Timebase { grid, seconds: known, idle: song };
    // With a known tempo the dance is compiled too, for what only the compiler sees (the
    // Celtic foot rules). The report gives the idle spans of sequence scripts; those of a
    // groove come from its compiled moves.
    let settings = CompileSettings { fps: args.fps, snap_starts: grid.snap, ..Default::default() };

    let extension = Path::new(&args.script).extension().and_then(|e| e.to_str()).unwrap_or("").to_ascii_lowercase();
    let options = ResolveOptions::default();
    let mut compiled: Vec<(String, Vec<Warning>)> = Vec::new();
    let (diagnostics, sources, report, warnings) = match extension.as_str() {
        "troupe" => {
            let r = resolve_troupe(&args.script, &text, &FsSource, &registry, options);
            let (report, warnings) = troupe_report(&r.value, &time);
            if known && !r.has_errors() {
                for (c, plan) in compile_troupe(&r.value, &map, &Compilers::builtin(), &settings, 1)
                    .into_iter()
                    .zip(&r.value.characters)
                {
                    let mut warnings = c.warnings;
                    // The report gives the idle spans of sequence scripts; a groove's come from its moves.
                    if song && plan.groove.is_some() {
                        warnings.extend(idle_warnings(&c.timeline, &map));
                    }
                    compiled.push((format!("character {}", c.id), warnings));
                }
            }
            (r.diagnostics, r.sources, report, warnings)
        }
        "groove" => {
            let style = registry.get(HIPHOP_STYLE).ok_or("the hiphop style is not registered")?;
            let r = resolve_groove(&args.script, &text, style);
            let report = groove_report(&r.value, &time);
            if known && !r.has_errors() {
                let groove = GrooveSettings { compile: settings, ..Default::default() };
                let (groove, mut warnings) = compile_groove(&r.value, &map, &GrooveRegistry::hiphop(), &groove);
                if song {
                    warnings.extend(idle_warnings(&groove.timeline, &map));
                }
                compiled.push(("the groove".to_string(), warnings));
            }
            (r.diagnostics, r.sources, report, Vec::new())
        }
        _ => {
            let style = registry.get("celtic").ok_or("the celtic style is not registered")?;
            let r = resolve_dance(&args.script, &text, style, options);
            let (report, warnings) = dance_report(&r.value, &time);
            if known && !r.has_errors() {
                let (_, warnings) = compile(&r.value, &map, &PrimitiveRegistry::celtic(), &settings);
                compiled.push(("the dance".to_string(), warnings));
            }
            (r.diagnostics, r.sources, report, warnings)
        }
    };
    let mut all: Vec<Diagnostic> = diagnostics.into_iter().chain(warnings).collect();
    all.extend(compiler_warnings(&all, &compiled));
    for d in &all {
        println!("{}", d.render(sources.get(&d.file).map_or("", String::as_str)));
    }
    print!("{report}");
    let errors = all.iter().filter(|d| d.is_error()).count();
    println!("\n{errors} error(s), {} warning(s)", all.len() - errors);
    Ok(errors == 0)
}

/// The compiler's warnings that the report has not given already, each once with every
/// character it concerns (`character 2, 3 and 4: …`).
fn compiler_warnings(reported: &[Diagnostic], compiled: &[(String, Vec<Warning>)]) -> Vec<Diagnostic> {
    let mut merged: Vec<(Diagnostic, Vec<&str>)> = Vec::new();
    for (who, warnings) in compiled {
        for w in warnings {
            let Some(at) = w.origin.first() else { continue };
            let d = Diagnostic::at(Severity::Warning, at, w.message.clone());
            if reported.contains(&d) {
                continue;
            }
            match merged.iter_mut().find(|(m, _)| *m == d) {
                Some((_, whom)) => whom.push(who),
                None => merged.push((d, vec![who])),
            }
        }
    }
    merged
        .into_iter()
        .map(|(mut d, whom)| {
            let number = |who: &str| who.trim_start_matches("character ").to_string();
            let names = match whom.split_last() {
                Some((last, rest)) if !rest.is_empty() => {
                    let rest: Vec<String> = rest.iter().map(|w| number(w)).collect();
                    format!("characters {} and {}", rest.join(", "), number(last))
                }
                _ => whom.first().copied().unwrap_or_default().to_string(),
            };
            d.message = format!("{names}: {}", d.message);
            d
        })
        .collect()
}
