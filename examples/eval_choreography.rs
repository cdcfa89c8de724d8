//! Judges generated dances on a set of songs, as docs/choreography.md reports them: for each
//! song, generates a troupe (`choreo::generate`), checks its scripts, bakes every distinct
//! dance at 60 fps and measures it, then prints one row per song and the means.
//!
//! ```text
//! cargo run --release --example eval_choreography -- SONG... [--style celtic|hiphop]
//!     [--relation unison|canon|call|variation|mirror] [--dancers N]
//! ```
//!
//! Columns: script errors and warnings (resolver and compiler, idle spans included); the share
//! of the song's beats danced, the Beat Align Score and the share of foot strikes within 40 ms
//! of a beat or half-beat (the worst dancer's); the largest planted-foot drift, the lowest
//! foot and the most a knee bent backwards (mm, mm, degrees); Spearman's ρ between each bar's
//! mean joint speed and its loudness; the share of phrases in repeated sections that dance the
//! figure of the section they repeat; the longest run of one move; and whether ten seeds give
//! ten different scripts and one seed the same bytes twice. Beats come from where `bake` takes
//! them (`song.beats.ron`, `song.beats`, or analysis).

#[path = "support/show.rs"]
mod show;

use std::collections::BTreeSet;
use std::path::PathBuf;
use std::process::ExitCode;

use bevy_music_dance::analysis::eval::{f_measure, spearman};
use bevy_music_dance::audio::decode_song;
use bevy_music_dance::choreo::generate::{GenerateOptions, GeneratedTroupe, Piece, Relation, Style, generate};
use bevy_music_dance::choreo::style::StyleRegistry;
use bevy_music_dance::choreo::{CompileSettings, Compilers, TimedMove, compile_troupe, idle_warnings};
use bevy_music_dance::export::{bake, measure};

const USAGE: &str = "usage: eval_choreography SONG... [--style celtic|hiphop] [--relation unison|canon|call|variation|mirror] [--dancers N]";

/// One song's figures.
struct Row {
    name: String,
    minutes: f64,
    problems: usize,
    danced: f64,
    align: f64,
    strikes: f64,
    drift_mm: f32,
    lowest_mm: f32,
    knee_deg: f32,
    energy_rho: f64,
    repeats: Option<f64>,
    /// Section boundaries found within ±3 s of the known ones (F-measure), where a
    /// `song.sections` file gives them.
    bounds: Option<f64>,
    longest_run: usize,
    seeds_ok: bool,
}

fn main() -> ExitCode {
    show::exit_code(run())
}

fn run() -> Result<(), String> {
    let mut songs: Vec<PathBuf> = Vec::new();
    let mut options = GenerateOptions::default();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--relation" => {
                options.relation = args.next().as_deref().and_then(Relation::from_name).ok_or(USAGE)?;
            }
            "--dancers" => options.dancers = args.next().and_then(|v| v.parse().ok()).ok_or(USAGE)?,
            "--style" => options.style = args.next().as_deref().and_then(Style::from_name).ok_or(USAGE)?,
            _ if !arg.starts_with("--") => songs.push(PathBuf::from(arg)),
            _ => return Err(USAGE.into()),
        }
    }
    if songs.is_empty() {
        return Err(USAGE.into());
    }
    let rows: Vec<Row> = songs.iter().map(|song| judge(song, &options)).collect::<Result<_, _>>()?;
    println!(
        "\n| song | min | problems | danced | BAS | strikes | drift mm | lowest mm | knee ° | energy ρ | repeats | bounds F3 | run | seeds |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for r in &rows {
        println!(
            "| {} | {:.1} | {} | {:.1} % | {:.3} | {:.1} % | {:.2} | {:.2} | {:.1} | {:.2} | {} | {} | {} | {} |",
            r.name,
            r.minutes,
            r.problems,
            100.0 * r.danced,
            r.align,
            100.0 * r.strikes,
            r.drift_mm,
            r.lowest_mm,
            r.knee_deg,
            r.energy_rho,
            r.repeats.map_or("–".into(), |s| format!("{:.0} %", 100.0 * s)),
            r.bounds.map_or("–".into(), |f| format!("{f:.2}")),
            r.longest_run,
            if r.seeds_ok { "ok" } else { "FAIL" }
        );
    }
    let n = rows.len() as f64;
    let mean = |f: &dyn Fn(&Row) -> f64| rows.iter().map(f).sum::<f64>() / n;
    let with_repeats: Vec<f64> = rows.iter().filter_map(|r| r.repeats).collect();
    let with_bounds: Vec<f64> = rows.iter().filter_map(|r| r.bounds).collect();
    let mean_of = |v: &[f64], scale: f64, unit: &str| {
        if v.is_empty() {
            "–".to_string()
        } else {
            format!("{:.2}{unit}", scale * v.iter().sum::<f64>() / v.len() as f64)
        }
    };
    println!(
        "| **mean of {}** | {:.1} | {:.2} | {:.1} % | {:.3} | {:.1} % | {:.2} | {:.2} | {:.1} | {:.2} | {} | {} | {:.1} | {}/{} |",
        rows.len(),
        mean(&|r| r.minutes),
        mean(&|r| r.problems as f64),
        100.0 * mean(&|r| r.danced),
        mean(&|r| r.align),
        100.0 * mean(&|r| r.strikes),
        mean(&|r| f64::from(r.drift_mm)),
        mean(&|r| f64::from(r.lowest_mm)),
        mean(&|r| f64::from(r.knee_deg)),
        mean(&|r| r.energy_rho),
        mean_of(&with_repeats, 100.0, " %"),
        mean_of(&with_bounds, 1.0, ""),
        mean(&|r| r.longest_run as f64),
        rows.iter().filter(|r| r.seeds_ok).count(),
        rows.len()
    );
    Ok(())
}

fn judge(song: &PathBuf, options: &GenerateOptions) -> Result<Row, String> {
    let name = song.file_stem().and_then(|s| s.to_str()).unwrap_or("song").to_string();
    let bytes = std::fs::read(song).map_err(|e| format!("cannot read {}: {e}", song.display()))?;
    let audio = decode_song(&bytes, &song.display().to_string()).map_err(|e| e.to_string())?.audio;
    let map = show::beat_map(song, &audio)?;
    let generated = generate(&map, &name, options);

    let styles = StyleRegistry::builtin();
    let plan = generated.resolve(&styles);
    let compilers = Compilers::builtin();
    let characters = compile_troupe(&plan.value, &map, &compilers, &CompileSettings::default(), show::SEED);
    let mut problems = plan.diagnostics.len();
    for c in &characters {
        problems += c.warnings.len() + idle_warnings(&c.timeline, &map).len();
        for w in &c.warnings {
            eprintln!("{name}: character {}: {}", c.id, w.message);
        }
    }
    if plan.has_errors() {
        eprintln!("{}", plan.render_diagnostics());
    }
    let slides = |m: &TimedMove| compilers.primitives.get(&m.name).is_some_and(|p| p.slides_foot());
    let loudness: Vec<f32> = map.structure.bars.iter().map(|b| b.loudness_db).collect();
    let mut worst = (1.0f64, f64::INFINITY, 1.0f64, 0.0f32, 0.0f32, 0.0f32, f64::INFINITY, 0usize);
    for c in &characters {
        let clip = bake(&c.timeline, audio.duration(), 60.0).map_err(|e| format!("{name}: {e}"))?;
        let m = measure(&clip, &c.timeline, &map, &slides);
        let rho = spearman(&m.bar_speed, &loudness);
        worst.0 = worst.0.min(m.danced_share());
        worst.1 = worst.1.min(m.beat_align_score);
        worst.2 = worst.2.min(m.strikes_on_grid_share());
        worst.3 = worst.3.max(m.planted_drift * 1000.0);
        worst.4 = worst.4.min(m.lowest_foot * 1000.0);
        worst.5 = worst.5.max(m.backward_knee.to_degrees());
        worst.6 = worst.6.min(rho);
        worst.7 = worst.7.max(c.timeline.longest_run());
    }
    Ok(Row {
        name,
        minutes: audio.duration() / 60.0,
        problems,
        danced: worst.0,
        align: worst.1,
        strikes: worst.2,
        drift_mm: worst.3,
        lowest_mm: worst.4,
        knee_deg: worst.5,
        energy_rho: worst.6,
        repeats: repeated_figures(&generated),
        bounds: known_sections(song).map(|known| {
            let found: Vec<f64> = map.structure.section_starts().into_iter().skip(1).collect();
            f_measure(&known[1.min(known.len())..], &found, 3.0)
        }),
        longest_run: worst.7,
        seeds_ok: seeds_differ(&map, &generated, options),
    })
}

/// The section starts a `song.sections` file beside the song lists (seconds, a tab, a label).
fn known_sections(song: &std::path::Path) -> Option<Vec<f64>> {
    let text = std::fs::read_to_string(song.with_extension("sections")).ok()?;
    text.lines().map(|line| line.split('\t').next()?.trim().parse().ok()).collect()
}

/// Of the beats in sections that repeat an earlier label, the share danced with the same
/// pieces (cells or grooves) as the first section of that label danced at the same place (`None`
/// when no section repeats): a piece counts where the first section's phrase has the same piece
/// starting on the same beat (a groove: the same bar) of the phrase, so a repeat refitted to a
/// phrase of another length counts for the part it shares, and one piece drawn anew does not
/// stop the pieces after it from counting.
fn repeated_figures(generated: &GeneratedTroupe) -> Option<f64> {
    let (mut same, mut total) = (0u32, 0u32);
    for (k, section) in generated.sections.iter().enumerate() {
        let Some(first) = generated.sections[..k].iter().find(|s| s.section.label == section.section.label) else {
            continue;
        };
        for (p, figure) in section.figures.iter().enumerate() {
            let Some(original) = first.figures.get(p % first.figures.len().max(1)) else { continue };
            total += figure.iter().map(Piece::beats).sum::<u32>();
            let first_pieces = starts(original);
            same += starts(figure)
                .filter(|&(start, piece)| first_pieces.clone().any(|(at, p)| at == start && p.text() == piece.text()))
                .map(|(_, piece)| piece.beats())
                .sum::<u32>();
        }
    }
    (total > 0).then(|| f64::from(same) / f64::from(total))
}

/// Each piece of `figure` with where it starts, counted from the phrase's start: a cell by its
/// beat, a groove by its bar (a phrase's first bar may be a pick-up of fewer beats than the bar
/// that repeats it).
fn starts(figure: &[Piece]) -> impl Iterator<Item = (u32, &Piece)> + Clone {
    figure.iter().scan((0, 0), |(beat, bar), piece| {
        let start = match piece {
            Piece::Cell(_) => *beat,
            Piece::Groove { .. } => *bar,
        };
        *beat += piece.beats();
        *bar += if let Piece::Groove { bars, .. } = piece { *bars } else { 0 };
        Some((start, piece))
    })
}

/// Ten seeds give ten different scripts, and the same seed the same bytes again.
fn seeds_differ(
    map: &bevy_music_dance::analysis::BeatMap,
    generated: &GeneratedTroupe,
    options: &GenerateOptions,
) -> bool {
    let again = generate(map, &generated.name, options);
    let scripts: BTreeSet<String> = (1..=10)
        .map(|seed| {
            let g = generate(map, &generated.name, &GenerateOptions { seed, ..options.clone() });
            g.scripts.iter().map(|(_, text)| text.as_str()).collect::<Vec<_>>().concat()
        })
        .collect();
    again == *generated && scripts.len() == 10
}
