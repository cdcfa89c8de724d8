//! Measures how a troupe's dance fits its song, from the baked frames as a viewer sees them.
//!
//! ```text
//! cargo run --release --example dance_report -- show.troupe song.wav [--fps 60]
//! ```
//!
//! Compiles every character of the master script on the song (beats as `bake` finds them),
//! bakes it (60 fps by default) and prints per character: the share of the song's beats it
//! dances, the Beat Align Score, the share of foot strikes within 40 ms of a beat or half-beat,
//! the largest planted-foot drift outside designed slides, the lowest foot point against the
//! floor, the most a knee bent backwards, how far the dancer travels (farthest / at the
//! end), and every span longer than a bar where it stands
//! still while the song plays. docs/dance-report.md says what good values are. Exits with
//! status 1 when a character misses one of them.

#[path = "support/show.rs"]
mod show;

use std::path::PathBuf;
use std::process::ExitCode;

use bevy_music_dance::choreo::PrimitiveRegistry;
use bevy_music_dance::export::{DanceMeasures, bake, measure};

const USAGE: &str = "usage: dance_report SHOW.troupe SONG [--fps N]";

/// What a good dance reaches (docs/dance-report.md).
const GOOD_DANCED: f64 = 0.95;
const GOOD_ALIGN: f64 = 0.25;
const GOOD_STRIKES: f64 = 0.80;
const GOOD_DRIFT: f32 = 0.001;
const GOOD_FLOOR: f32 = -0.001;
const GOOD_KNEE: f32 = 0.01;

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<bool, String> {
    let mut args = std::env::args().skip(1);
    let (mut troupe, mut song, mut fps) = (None, None, 60.0);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-h" | "--help" => return Err(USAGE.to_string()),
            "--fps" => {
                let value = args.next().ok_or("--fps needs a value")?;
                fps = value
                    .parse()
                    .ok()
                    .filter(|f: &f64| f.is_finite() && *f > 0.0)
                    .ok_or(format!("--fps needs a positive number, not '{value}'"))?;
            }
            flag if flag.starts_with("--") => return Err(format!("unknown option {flag}\n{USAGE}")),
            path if troupe.is_none() => troupe = Some(PathBuf::from(path)),
            path if song.is_none() => song = Some(PathBuf::from(path)),
            extra => return Err(format!("unexpected argument '{extra}'\n{USAGE}")),
        }
    }
    let (Some(troupe), Some(song)) = (troupe, song) else { return Err(USAGE.to_string()) };
    let show = show::load(&troupe, &song)?;
    let primitives = PrimitiveRegistry::celtic();
    let slides = |m: &bevy_music_dance::choreo::TimedMove| primitives.get(&m.name).is_some_and(|p| p.slides_foot());

    println!(
        "\nbaked at {fps} fps; good: danced ≥ 95 %, BAS ≥ 0.25, strikes on the grid ≥ 80 %, drift ≤ 1 mm, feet not below the floor, no knee bent backwards, no idle span\n"
    );
    println!(
        "{:>9} {:>13} {:>6} {:>16} {:>9} {:>10} {:>9} {:>11} {:>5}  verdict",
        "character", "danced", "BAS", "strikes on grid", "drift mm", "lowest mm", "knee back", "travel m", "idle"
    );
    let mut all_good = true;
    for c in &show.characters {
        let clip = bake(&c.timeline, show.duration, fps).map_err(|e| format!("character {}: {e}", c.id))?;
        let m = measure(&clip, &c.timeline, &show.beats, &slides);
        let misses = misses(&m);
        all_good &= misses.is_empty();
        println!(
            "{:>9} {:>5}/{:<3} {:>3.0}% {:>6.3} {:>5}/{:<4} {:>4.0}% {:>9.2} {:>10.2} {:>8.1}° {:>5.2}/{:<5.2} {:>5}  {}",
            c.id,
            m.beats_danced,
            m.beats,
            100.0 * m.danced_share(),
            m.beat_align_score,
            m.strikes_on_grid,
            m.strikes,
            100.0 * m.strikes_on_grid_share(),
            1000.0 * m.planted_drift,
            1000.0 * m.lowest_foot,
            m.backward_knee.to_degrees(),
            m.farthest_travel,
            m.end_travel,
            m.idle.len(),
            if misses.is_empty() { "good".to_string() } else { format!("low: {}", misses.join(", ")) }
        );
        for span in &m.idle {
            println!("{:>9}   idle: {}", "", span.describe(&show.beats));
        }
    }
    Ok(all_good)
}

/// The measures that miss a good dance's values.
fn misses(m: &DanceMeasures) -> Vec<&'static str> {
    let checks = [
        (m.danced_share() >= GOOD_DANCED, "danced"),
        (m.beat_align_score >= GOOD_ALIGN, "BAS"),
        (m.strikes_on_grid_share() >= GOOD_STRIKES, "strikes"),
        (m.planted_drift <= GOOD_DRIFT, "drift"),
        (m.lowest_foot >= GOOD_FLOOR, "floor"),
        (m.backward_knee <= GOOD_KNEE, "knee"),
        (m.idle.is_empty(), "idle"),
    ];
    checks.into_iter().filter(|(ok, _)| !ok).map(|(_, name)| name).collect()
}
