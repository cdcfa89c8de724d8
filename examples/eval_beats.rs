// Scores beat tracking on folders of songs with ground truth.
//
//     cargo run --release --example eval_beats -- FOLDER... [--algorithm default|thesis] [--threshold 0.9]
//
// Every `X.wav` (or .ogg/.flac/.mp3) in each FOLDER that has an `X.beats` beside it
// (one beat per line: time in seconds, optionally a tab and the beat's number in
// its bar) is analysed and scored with the metrics of mir_eval.beat: F-measure
// (±70 ms), CMLt and AMLt, beats before 5 s ignored; tempo Acc1/Acc2 against the
// median annotated interval; and, where the truth numbers its beats, how often the
// bar position and the strong/weak label agree. Prints one row per song and the means;
// where a folder has a `manifest.tsv` (tools/devset/), also the means of each `split`
// and of the songs marked `yes` in a yes/no column. "off" counts the songs with the
// off-beat signature: AMLt at least 0.9 but F below 0.5 (the right tempo, half a beat off).

#[path = "support/dev_set.rs"]
mod dev_set;

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use bevy_music_dance::analysis::eval::{bar_agreement, reference_tempo, score_beats, tempo_accuracy, trim_beats};
use bevy_music_dance::analysis::thesis::ThesisParams;
use bevy_music_dance::analysis::{self, AnalysisSettings};
use bevy_music_dance::audio::decode_song;
use dev_set::DevSong;

const USAGE: &str = "usage: eval_beats FOLDER... [--algorithm default|thesis] [--threshold 0.9]

  FOLDER       songs (X.wav, .ogg, .flac, .mp3) each with its ground truth X.beats,
               and optionally a manifest.tsv (tools/devset/) whose groups are scored too
  --algorithm  default (automatic, the plugin's) or thesis (thesis chapter 3)
  --threshold  the thesis algorithm's percentage threshold (default 0.9)";

/// One scored song.
struct Row {
    name: String,
    /// Manifest groups the song belongs to, e.g. `split=held`, `electronic_44`.
    groups: Vec<String>,
    f_measure: f64,
    cml_t: f64,
    aml_t: f64,
    bpm: f64,
    reference_bpm: f64,
    acc1: bool,
    acc2: bool,
    in_bar: Option<f64>,
    strong: Option<f64>,
    seconds: f64,
    analysis_seconds: f64,
}

fn main() -> ExitCode {
    match run(std::env::args().skip(1).collect()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: Vec<String>) -> Result<(), String> {
    let (folders, settings) = parse_args(&args)?;
    let mut songs = Vec::new();
    for folder in &folders {
        songs.extend(dev_set::songs_in(folder)?);
    }
    println!(
        "{:<24} {:>6} {:>6} {:>6} {:>7} {:>7} {:>4} {:>4} {:>6} {:>6} {:>7}",
        "song", "F", "CMLt", "AMLt", "BPM", "ref", "Acc1", "Acc2", "inBar", "strong", "×rt"
    );
    let mut rows = Vec::new();
    for song in &songs {
        match score_song(song, &settings) {
            Ok(row) => {
                print_row(&row);
                rows.push(row);
            }
            Err(message) => eprintln!("{}: {message}", song.audio.display()),
        }
    }
    let mut groups: Vec<&String> = rows.iter().flat_map(|r| &r.groups).collect();
    groups.sort();
    groups.dedup();
    for group in groups {
        let members: Vec<&Row> = rows.iter().filter(|r| r.groups.contains(group)).collect();
        print_means(group, &members);
    }
    print_means("ALL", &rows.iter().collect::<Vec<_>>());
    Ok(())
}

fn parse_args(args: &[String]) -> Result<(Vec<PathBuf>, AnalysisSettings), String> {
    let mut folders = Vec::new();
    let mut thesis = false;
    let mut threshold = None;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--algorithm" => match it.next().map(String::as_str) {
                Some("default") => thesis = false,
                Some("thesis") => thesis = true,
                other => return Err(format!("unknown algorithm {other:?}\n{USAGE}")),
            },
            "--threshold" => {
                let value = it.next().ok_or(USAGE)?;
                threshold = Some(value.parse::<f32>().map_err(|_| format!("bad threshold {value:?}\n{USAGE}"))?);
            }
            "-h" | "--help" => return Err(USAGE.into()),
            other if !other.starts_with("--") => folders.push(PathBuf::from(other)),
            other => return Err(format!("unexpected argument {other:?}\n{USAGE}")),
        }
    }
    if folders.is_empty() {
        return Err(USAGE.into());
    }
    let settings = if thesis {
        let mut params = ThesisParams::default();
        if let Some(t) = threshold {
            params.threshold = t;
        }
        AnalysisSettings::Thesis(params)
    } else {
        AnalysisSettings::default()
    };
    Ok((folders, settings))
}

fn score_song(dev: &DevSong, settings: &AnalysisSettings) -> Result<Row, String> {
    let truth = dev.truth()?;
    let bytes = std::fs::read(&dev.audio).map_err(|e| format!("cannot read: {e}"))?;
    let song = decode_song(&bytes, &dev.audio.to_string_lossy()).map_err(|e| e.to_string())?;
    let start = Instant::now();
    let map = analysis::analyze(&song.audio, settings).map_err(|e| e.to_string())?;
    let analysis_seconds = start.elapsed().as_secs_f64();

    let reference: Vec<f64> = truth.iter().map(|b| b.time).collect();
    let estimated: Vec<f64> = map.beats.iter().map(|b| b.time).collect();
    let scores = score_beats(&reference, &estimated);
    let reference_bpm = reference_tempo(&trim_beats(&reference, 5.0)).unwrap_or(f64::NAN);
    let tempo = tempo_accuracy(reference_bpm, map.tempo.bpm);
    let bars = bar_agreement(&truth, &map.beats);
    Ok(Row {
        name: dev.name.clone(),
        groups: dev.groups(),
        f_measure: scores.f_measure,
        cml_t: scores.cml_t,
        aml_t: scores.aml_t,
        bpm: map.tempo.bpm,
        reference_bpm,
        acc1: tempo.acc1,
        acc2: tempo.acc2,
        in_bar: bars.map(|b| b.in_bar),
        strong: bars.map(|b| b.strong),
        seconds: song.audio.duration(),
        analysis_seconds,
    })
}

/// The right tempo half a beat off: what a viewer sees first.
fn off_beat(row: &Row) -> bool {
    row.aml_t >= 0.9 && row.f_measure < 0.5
}

fn fraction(value: Option<f64>) -> String {
    value.map_or_else(|| "-".into(), |v| format!("{v:.3}"))
}

fn print_row(row: &Row) {
    println!(
        "{:<24} {:>6.3} {:>6.3} {:>6.3} {:>7.2} {:>7.2} {:>4} {:>4} {:>6} {:>6} {:>7.0}",
        row.name,
        row.f_measure,
        row.cml_t,
        row.aml_t,
        row.bpm,
        row.reference_bpm,
        u8::from(row.acc1),
        u8::from(row.acc2),
        fraction(row.in_bar),
        fraction(row.strong),
        row.seconds / row.analysis_seconds.max(1e-9),
    );
}

fn print_means(label: &str, rows: &[&Row]) {
    if rows.is_empty() {
        return;
    }
    let n = rows.len() as f64;
    let mean = |f: &dyn Fn(&Row) -> f64| rows.iter().map(|r| f(r)).sum::<f64>() / n;
    let mean_of = |f: &dyn Fn(&Row) -> Option<f64>| {
        let values: Vec<f64> = rows.iter().filter_map(|r| f(r)).collect();
        (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
    };
    let audio: f64 = rows.iter().map(|r| r.seconds).sum();
    let analysis: f64 = rows.iter().map(|r| r.analysis_seconds).sum();
    println!(
        "{:<24} {:>6.3} {:>6.3} {:>6.3} {:>7} {:>7} {:>4.2} {:>4.2} {:>6} {:>6} {:>7.0}",
        format!("MEAN {label} ({} songs, {:.1} min)", rows.len(), audio / 60.0),
        mean(&|r| r.f_measure),
        mean(&|r| r.cml_t),
        mean(&|r| r.aml_t),
        format!("off {}", rows.iter().filter(|r| off_beat(r)).count()),
        "",
        mean(&|r| f64::from(u8::from(r.acc1))),
        mean(&|r| f64::from(u8::from(r.acc2))),
        fraction(mean_of(&|r| r.in_bar)),
        fraction(mean_of(&|r| r.strong)),
        audio / analysis.max(1e-9),
    );
}
