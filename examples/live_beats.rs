//! Streams a song through the live beat tracker (`analysis::live`) as if it were playing, and
//! prints every beat as it is announced; or scores a folder of songs.
//!
//! ```text
//! cargo run --release --example live_beats -- SONG.wav [--block 512] [--beats OUT.beats]
//! cargo run --release --example live_beats -- FOLDER [--block 512]
//! ```
//! With a song: the decoded mono samples go to the tracker `--block` samples at a time (no
//! look-ahead beyond the block just delivered); each announced beat is printed (its predicted
//! time, when it was announced, the lead in ms, the tempo, the bar position and the loudness
//! level), then the latency statistics. `--beats` writes the announced times as a beat list.
//! With a folder: every `X.wav` that has an `X.beats` truth beside it is streamed and scored
//! (`analysis::eval::score_beats`: F-measure and AMLt, beats before 5 s ignored) next to the
//! offline default analysis of the same song; one row per song, then the means.

#[path = "support/dev_set.rs"]
mod dev_set;
#[path = "support/show.rs"]
mod show;

use std::path::{Path, PathBuf};
use std::time::Instant;

use bevy_music_dance::analysis::eval::score_beats;
use bevy_music_dance::analysis::live::{LiveBeat, LiveTracker};
use bevy_music_dance::analysis::{AnalysisSettings, ListedBeat, analyze, format_beat_list};
use bevy_music_dance::audio::{Audio, decode_song};

const USAGE: &str = "usage: live_beats SONG.wav [--block 512] [--beats OUT.beats]
       live_beats FOLDER [--block 512]

  SONG      a song (.wav, .ogg, .flac, .mp3): its beats are printed as they are announced
  FOLDER    every X.wav with an X.beats truth beside it is scored, live and offline
  --block   samples delivered to the tracker at a time (default 512)
  --beats   write the announced beat times to this file (.beats text)";

/// A beat later than its time by more than this is late.
const LATE_SECONDS: f64 = 0.020;

fn main() -> std::process::ExitCode {
    show::exit_code(run(std::env::args().skip(1).collect()))
}

struct Args {
    input: PathBuf,
    block: usize,
    beats: Option<PathBuf>,
}

fn parse_args(args: &[String]) -> Result<Args, String> {
    let (mut input, mut block, mut beats) = (None, 512, None);
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--block" => {
                let value = it.next().ok_or(USAGE)?;
                block =
                    value.parse().ok().filter(|b| (1..=100_000).contains(b)).ok_or(format!("bad block {value:?}"))?;
            }
            "--beats" => beats = Some(PathBuf::from(it.next().ok_or(USAGE)?)),
            "-h" | "--help" => return Err(USAGE.into()),
            other if input.is_none() && !other.starts_with("--") => input = Some(PathBuf::from(other)),
            other => return Err(format!("unexpected argument {other:?}\n{USAGE}")),
        }
    }
    Ok(Args { input: input.ok_or(USAGE)?, block, beats })
}

fn run(args: Vec<String>) -> Result<(), String> {
    let args = parse_args(&args)?;
    if args.input.is_dir() { score_folder(&args.input, args.block) } else { play_song(&args) }
}

fn load(path: &Path) -> Result<Audio, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    Ok(decode_song(&bytes, &path.to_string_lossy()).map_err(|e| e.to_string())?.audio)
}

/// Streams `audio` through a tracker `block` samples at a time, handing each announced beat to
/// `each`; every beat announced, and the seconds it took.
fn stream(audio: &Audio, block: usize, mut each: impl FnMut(&LiveBeat)) -> (Vec<LiveBeat>, f64) {
    let mut tracker = LiveTracker::new(audio.sample_rate);
    let mut beats = Vec::new();
    let start = Instant::now();
    for chunk in audio.samples.chunks(block) {
        let before = beats.len();
        tracker.push(chunk, &mut beats);
        beats[before..].iter().for_each(&mut each);
    }
    (beats, start.elapsed().as_secs_f64())
}

/// Lead times (time − announced_at, seconds): min, median, max, and the count later than
/// [`LATE_SECONDS`].
struct Leads {
    min: f64,
    median: f64,
    max: f64,
    late: usize,
}

fn leads(beats: &[LiveBeat]) -> Option<Leads> {
    let mut leads: Vec<f64> = beats.iter().map(|b| b.time - b.announced_at).collect();
    leads.sort_by(f64::total_cmp);
    Some(Leads {
        min: *leads.first()?,
        median: leads[leads.len() / 2],
        max: *leads.last()?,
        late: leads.iter().filter(|&&l| l < -LATE_SECONDS).count(),
    })
}

fn play_song(args: &Args) -> Result<(), String> {
    let audio = load(&args.input)?;
    println!(
        "{}: {:.2} s at {} Hz, blocks of {}",
        args.input.display(),
        audio.duration(),
        audio.sample_rate,
        args.block
    );
    println!("{:>9} {:>9} {:>7} {:>7} {:>5} {:>5}", "beat s", "told s", "lead ms", "BPM", "bar", "level");
    let (beats, seconds) = stream(&audio, args.block, |b| {
        println!(
            "{:>9.3} {:>9.3} {:>7.1} {:>7.2} {:>3}/{} {:>5}",
            b.time,
            b.announced_at,
            1000.0 * (b.time - b.announced_at),
            b.bpm,
            b.bar_position + 1,
            b.beats_per_bar,
            b.level
        );
    });
    match leads(&beats) {
        Some(l) => println!(
            "{} beats; lead min {:.1} ms, median {:.1} ms, max {:.1} ms; {} later than {:.0} ms; {:.0}× real time",
            beats.len(),
            1000.0 * l.min,
            1000.0 * l.median,
            1000.0 * l.max,
            l.late,
            1000.0 * LATE_SECONDS,
            audio.duration() / seconds.max(1e-9)
        ),
        None => println!("no beats announced"),
    }
    if let Some(path) = &args.beats {
        let listed = beats.iter().map(|b| ListedBeat { time: b.time, in_bar: Some(b.bar_position + 1) });
        std::fs::write(path, format_beat_list(listed)).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// One scored song of a folder.
struct Row {
    /// Manifest groups the song belongs to (`dev_set::DevSong::groups`).
    groups: Vec<String>,
    live_f: f64,
    live_aml_t: f64,
    offline_f: f64,
    leads: Option<Leads>,
    seconds: f64,
    stream_seconds: f64,
}

fn score_folder(folder: &Path, block: usize) -> Result<(), String> {
    let songs = dev_set::songs_in(folder)?;
    println!(
        "{:<26} {:>6} {:>6} {:>6} {:>7} {:>7} {:>7} {:>4} {:>6}",
        "song", "F", "AMLt", "off F", "lead<", "lead~", "lead>", "late", "×rt"
    );
    let mut rows = Vec::new();
    for song in &songs {
        match score_song(song, block) {
            Ok(row) => {
                print_row(&song.name, &row);
                rows.push(row);
            }
            Err(message) => eprintln!("{}: {message}", song.audio.display()),
        }
    }
    let mut groups: Vec<&String> = rows.iter().flat_map(|r| &r.groups).collect();
    groups.sort();
    groups.dedup();
    for group in groups {
        print_means(group, &rows.iter().filter(|r| r.groups.contains(group)).collect::<Vec<_>>());
    }
    print_means("ALL", &rows.iter().collect::<Vec<_>>());
    Ok(())
}

fn score_song(song: &dev_set::DevSong, block: usize) -> Result<Row, String> {
    let truth: Vec<f64> = song.truth()?.iter().map(|b| b.time).collect();
    let audio = load(&song.audio)?;
    let (beats, stream_seconds) = stream(&audio, block, |_| {});
    let live = score_beats(&truth, &beats.iter().map(|b| b.time).collect::<Vec<_>>());
    let map = analyze(&audio, &AnalysisSettings::default()).map_err(|e| e.to_string())?;
    let offline = score_beats(&truth, &map.beats.iter().map(|b| b.time).collect::<Vec<_>>());
    Ok(Row {
        groups: song.groups(),
        live_f: live.f_measure,
        live_aml_t: live.aml_t,
        offline_f: offline.f_measure,
        leads: leads(&beats),
        seconds: audio.duration(),
        stream_seconds,
    })
}

fn print_row(name: &str, row: &Row) {
    let ms = |f: fn(&Leads) -> f64| row.leads.as_ref().map_or("-".into(), |l| format!("{:.1}", 1000.0 * f(l)));
    println!(
        "{:<26} {:>6.3} {:>6.3} {:>6.3} {:>7} {:>7} {:>7} {:>4} {:>6.0}",
        name,
        row.live_f,
        row.live_aml_t,
        row.offline_f,
        ms(|l| l.min),
        ms(|l| l.median),
        ms(|l| l.max),
        row.leads.as_ref().map_or(0, |l| l.late),
        row.seconds / row.stream_seconds.max(1e-9)
    );
}

fn print_means(label: &str, rows: &[&Row]) {
    let n = rows.len().max(1) as f64;
    let mean = |f: fn(&Row) -> f64| rows.iter().map(|r| f(r)).sum::<f64>() / n;
    let all: Vec<&Leads> = rows.iter().filter_map(|r| r.leads.as_ref()).collect();
    let min = all.iter().map(|l| l.min).fold(f64::INFINITY, f64::min);
    let max = all.iter().map(|l| l.max).fold(f64::NEG_INFINITY, f64::max);
    let mut medians: Vec<f64> = all.iter().map(|l| l.median).collect();
    medians.sort_by(f64::total_cmp);
    let median = medians.get(medians.len() / 2).copied().unwrap_or(f64::NAN);
    let audio: f64 = rows.iter().map(|r| r.seconds).sum();
    let streamed: f64 = rows.iter().map(|r| r.stream_seconds).sum();
    println!(
        "{:<26} {:>6.3} {:>6.3} {:>6.3} {:>7.1} {:>7.1} {:>7.1} {:>4} {:>6.0}",
        format!("MEAN {label} ({} songs, {:.1} min)", rows.len(), audio / 60.0),
        mean(|r| r.live_f),
        mean(|r| r.live_aml_t),
        mean(|r| r.offline_f),
        1000.0 * min,
        1000.0 * median,
        1000.0 * max,
        all.iter().map(|l| l.late).sum::<usize>(),
        audio / streamed.max(1e-9)
    );
}
