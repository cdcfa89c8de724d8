// Analyses a song from the command line and writes its beat map.
//
//     cargo run --release --example analyze -- song.wav [--algorithm thesis|default]
//         [--threshold 0.9] [--out song.beats.ron] [--beats song.beats]
//         [--plot song.png] [--clicks song-clicks.wav]
//
// Prints the tempo, beat counts, a dynamics summary and the time taken.
// `--plot` draws the waveform with its strong beats (red lines, like thesis
// figure 3.5), a strip of all beats (red = strong, tall; orange = weak, short)
// and the dynamics levels 1..5 (green), with the song's sections: a dark line at
// each section start and, under the beat strip, a band coloured by label (sections
// that sound alike share a colour). `--beats` writes the beat list
// (time, tab, beat in bar) that madmom and mir_eval read. `--clicks` writes
// the song with a click on every beat, louder on strong beats, to check the
// beats by ear.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use bevy_music_dance::analysis::thesis::{self, ThesisParams};
use bevy_music_dance::analysis::{self, AnalysisSettings, BeatMap, ListedBeat, format_beat_list};
use bevy_music_dance::audio::{Audio, decode_song};

const USAGE: &str = "usage: analyze SONG [--algorithm thesis|default] [--threshold 0.9] [--out SONG.beats.ron] \
[--beats SONG.beats] [--plot SONG.png] [--clicks SONG-clicks.wav]

  SONG            a WAV, OGG, FLAC or MP3 file
  --algorithm     default (automatic, the plugin's) or thesis (thesis chapter 3)
  --threshold     the thesis algorithm's percentage threshold, 0 < t <= 1 (default 0.9)
  --out           write the beat map as RON
  --beats         write the beats as text: time<TAB>beat-in-bar, one per line
  --plot          draw waveform, beats and dynamics as a PNG
  --clicks        write the song with a click on every beat as WAV";

/// Songs longer than this get a progress bar.
const PROGRESS_AFTER_S: f64 = 60.0;

#[derive(Debug, PartialEq)]
enum Algorithm {
    Default,
    Thesis,
}

#[derive(Debug)]
struct Args {
    song: PathBuf,
    algorithm: Algorithm,
    threshold: Option<f32>,
    out: Option<PathBuf>,
    beats: Option<PathBuf>,
    plot: Option<PathBuf>,
    clicks: Option<PathBuf>,
}

fn parse_args(mut args: impl Iterator<Item = String>) -> Result<Args, String> {
    let mut song = None;
    let mut algorithm = Algorithm::Default;
    let (mut threshold, mut out, mut beats, mut plot, mut clicks) = (None, None, None, None, None);
    while let Some(arg) = args.next() {
        let mut value = |name: &str| args.next().ok_or_else(|| format!("{name} needs a value"));
        match arg.as_str() {
            "-h" | "--help" => return Err(String::new()),
            "--algorithm" => {
                algorithm = match value("--algorithm")?.as_str() {
                    "default" | "auto" => Algorithm::Default,
                    "thesis" => Algorithm::Thesis,
                    other => return Err(format!("unknown algorithm '{other}' (expected thesis or default)")),
                }
            }
            "--threshold" => {
                let text = value("--threshold")?;
                let t: f32 = text.parse().map_err(|_| format!("--threshold: '{text}' is not a number"))?;
                threshold = Some(t);
            }
            "--out" => out = Some(PathBuf::from(value("--out")?)),
            "--beats" => beats = Some(PathBuf::from(value("--beats")?)),
            "--plot" => plot = Some(PathBuf::from(value("--plot")?)),
            "--clicks" => clicks = Some(PathBuf::from(value("--clicks")?)),
            flag if flag.starts_with("--") => return Err(format!("unknown option {flag}")),
            path if song.is_none() => song = Some(PathBuf::from(path)),
            extra => return Err(format!("unexpected argument '{extra}' (one song at a time)")),
        }
    }
    let song = song.ok_or("no song given")?;
    if threshold.is_some() && algorithm != Algorithm::Thesis {
        return Err("--threshold applies to --algorithm thesis only (the default algorithm needs none)".into());
    }
    Ok(Args { song, algorithm, threshold, out, beats, plot, clicks })
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(args) => args,
        Err(message) => {
            if !message.is_empty() {
                eprintln!("error: {message}\n");
            }
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<(), String> {
    let name = args.song.display().to_string();
    let bytes = std::fs::read(&args.song).map_err(|e| format!("cannot read '{name}': {e}"))?;
    let started = Instant::now();
    let audio = decode_song(&bytes, &name).map_err(|e| e.to_string())?.audio;
    let decoded = started.elapsed();
    println!("{name}: {:.1} s at {} Hz", audio.duration(), audio.sample_rate);

    let started = Instant::now();
    let mut bar = ProgressBar::new(audio.duration() > PROGRESS_AFTER_S);
    let map = match args.algorithm {
        Algorithm::Thesis => {
            let params = ThesisParams::with_threshold(args.threshold.unwrap_or(ThesisParams::default().threshold));
            thesis::analyze_with_progress(&audio, &params, &mut |f| bar.show(f))
        }
        Algorithm::Default => {
            bar.show(0.0);
            analysis::analyze(&audio, &AnalysisSettings::default())
        }
    }
    .map_err(|e| format!("analysis failed: {e}"))?;
    bar.finish();
    let analysed = started.elapsed();

    print_summary(&map);
    println!(
        "time: decode {:.2} s, analysis {:.3} s ({:.0}x real time)",
        decoded.as_secs_f64(),
        analysed.as_secs_f64(),
        audio.duration() / analysed.as_secs_f64().max(1e-9)
    );

    if let Some(path) = &args.out {
        let text = ron::ser::to_string_pretty(&map, ron::ser::PrettyConfig::default()).map_err(|e| e.to_string())?;
        write(path, text.as_bytes())?;
    }
    if let Some(path) = &args.beats {
        let list = format_beat_list(map.beats.iter().map(|b| ListedBeat { time: b.time, in_bar: Some(b.in_bar) }));
        write(path, list.as_bytes())?;
    }
    if let Some(path) = &args.plot {
        write(path, &plot::render(&audio, &map)?)?;
    }
    if let Some(path) = &args.clicks {
        write_clicks(path, &audio, &map)?;
    }
    Ok(())
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), String> {
    std::fs::write(path, bytes).map_err(|e| format!("cannot write '{}': {e}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}

fn print_summary(map: &BeatMap) {
    let candidates: Vec<String> =
        map.tempo.candidates.iter().skip(1).take(3).map(|c| format!("{:.1} ({:.3})", c.bpm, c.weight)).collect();
    println!(
        "tempo: {:.1} BPM; runners-up: {}",
        map.tempo.bpm,
        if candidates.is_empty() { "none".into() } else { candidates.join(", ") }
    );
    let strong = map.beats.iter().filter(|b| b.strong).count();
    println!("beats: {} ({strong} strong, {} weak)", map.beats.len(), map.beats.len() - strong);
    if let (Some(first), Some(last)) = (map.beats.first(), map.beats.last()) {
        println!("       first {:.3} s, last {:.3} s, {} bars", first.time, last.time, last.bar + 1);
    }
    let d = &map.dynamics;
    let mut share = [0usize; 5];
    d.levels.iter().for_each(|&l| share[usize::from(l.clamp(1, 5)) - 1] += 1);
    let total = d.levels.len().max(1) as f64;
    let shares: Vec<String> =
        share.iter().enumerate().map(|(i, n)| format!("{}: {:.0}%", i + 1, 100.0 * *n as f64 / total)).collect();
    println!("dynamics at {:.0} Hz: levels {}", d.rate, shares.join(", "));
    let crescendos = d.spans.iter().filter(|s| s.kind == analysis::DynamicsChange::Crescendo).count();
    println!(
        "          {} loud, {} soft positions; {crescendos} crescendos, {} decrescendos; loudest at {}",
        d.loudest.len(),
        d.softest.len(),
        d.spans.len() - crescendos,
        d.loudest.first().map_or("-".into(), |t| format!("{t:.1} s"))
    );
    let structure = &map.structure;
    println!(
        "structure: {} bars in {} phrases, {} sections",
        structure.bars.len(),
        structure.phrases.len(),
        structure.sections.len()
    );
    for section in &structure.sections {
        let energy = structure.section_energy(section);
        let start = structure.bars.get(section.first_bar as usize).map_or(0.0, |b| b.start);
        println!(
            "  {} at {start:7.2} s: bars {:3} to {:3}, energy {energy:.2}",
            section.label,
            section.first_bar + 1,
            section.first_bar + section.bars
        );
    }
}

/// The song with a click on every beat (1.5 kHz, 30 ms; strong beats twice as loud), mono float WAV.
fn write_clicks(path: &Path, audio: &Audio, map: &BeatMap) -> Result<(), String> {
    let rate = f64::from(audio.sample_rate);
    let mut out: Vec<f32> = audio.samples.iter().map(|s| s * 0.6).collect();
    let click_len = (0.03 * rate) as usize;
    for beat in &map.beats {
        let gain = if beat.strong { 0.5 } else { 0.25 };
        let start = (beat.time * rate).round().max(0.0) as usize;
        for (i, sample) in out.iter_mut().skip(start).take(click_len).enumerate() {
            let t = i as f64 / rate;
            *sample += (gain * (std::f64::consts::TAU * 1500.0 * t).sin() * (-t / 0.008).exp()) as f32;
        }
    }
    let spec = hound::WavSpec {
        channels: 1,
        sample_rate: audio.sample_rate,
        bits_per_sample: 32,
        sample_format: hound::SampleFormat::Float,
    };
    let fail = |e: hound::Error| format!("cannot write '{}': {e}", path.display());
    let mut writer = hound::WavWriter::create(path, spec).map_err(fail)?;
    for s in out {
        writer.write_sample(s.clamp(-1.0, 1.0)).map_err(fail)?;
    }
    writer.finalize().map_err(fail)?;
    println!("wrote {}", path.display());
    Ok(())
}

/// A one-line progress bar on stderr.
struct ProgressBar {
    enabled: bool,
    shown: i32,
}

impl ProgressBar {
    const WIDTH: i32 = 40;

    fn new(enabled: bool) -> Self {
        Self { enabled, shown: -1 }
    }

    fn show(&mut self, fraction: f32) {
        let filled = (fraction.clamp(0.0, 1.0) * Self::WIDTH as f32) as i32;
        if !self.enabled || filled == self.shown {
            return;
        }
        self.shown = filled;
        let bar: String = (0..Self::WIDTH).map(|i| if i < filled { '#' } else { '-' }).collect();
        eprint!("\ranalysing [{bar}] {:3.0}%", fraction.clamp(0.0, 1.0) * 100.0);
    }

    fn finish(&mut self) {
        if self.enabled {
            self.show(1.0);
            eprintln!();
        }
    }
}

/// The figure: waveform and beats above, dynamics levels below.
mod plot {
    use super::{Audio, BeatMap};

    const WIDTH: usize = 1600;
    const WAVE_HEIGHT: usize = 400;
    /// The beat strip under the waveform: strong beats tall, weak beats short.
    const STRIP_HEIGHT: usize = 40;
    const GAP: usize = 12;
    const LEVEL_HEIGHT: usize = 150;
    const HEIGHT: usize = WAVE_HEIGHT + STRIP_HEIGHT + GAP + LEVEL_HEIGHT;
    const BACKGROUND: [u8; 3] = [255, 255, 255];
    const WAVE: [u8; 3] = [40, 80, 200];
    const STRONG: [u8; 3] = [215, 30, 30];
    const WEAK: [u8; 3] = [245, 150, 30];
    const LEVEL: [u8; 3] = [40, 160, 70];
    const GRID: [u8; 3] = [220, 220, 220];
    const SECTION_LINE: [u8; 3] = [60, 60, 60];
    /// Section colours by label (A, B, C …, then round again).
    const LABELS: [[u8; 3]; 6] =
        [[120, 170, 230], [240, 190, 90], [150, 210, 140], [210, 140, 200], [230, 120, 110], [170, 170, 170]];

    struct Canvas(Vec<u8>);

    impl Canvas {
        fn set(&mut self, x: usize, y: usize, colour: [u8; 3]) {
            if x < WIDTH && y < HEIGHT {
                let i = 3 * (y * WIDTH + x);
                self.0[i..i + 3].copy_from_slice(&colour);
            }
        }

        fn vertical(&mut self, x: usize, y0: usize, y1: usize, colour: [u8; 3]) {
            (y0.min(y1)..=y0.max(y1)).for_each(|y| self.set(x, y, colour));
        }
    }

    /// PNG bytes of the figure.
    pub fn render(audio: &Audio, map: &BeatMap) -> Result<Vec<u8>, String> {
        let mut canvas = Canvas(BACKGROUND.repeat(WIDTH * HEIGHT));
        let duration = audio.duration().max(1e-9);
        let x_of = |t: f64| ((t / duration) * (WIDTH - 1) as f64).round().clamp(0.0, (WIDTH - 1) as f64) as usize;
        // Ten-second grid.
        for tenth in 0..=(duration / 10.0) as usize {
            canvas.vertical(x_of(tenth as f64 * 10.0), 0, HEIGHT - 1, GRID);
        }
        // Waveform: min/max of the samples under each column.
        let peak = audio.samples.iter().fold(0.0f32, |m, s| m.max(s.abs())).max(1e-9);
        let per_column = (audio.samples.len() as f64 / WIDTH as f64).max(1.0);
        let y_of = |v: f32| ((1.0 - v / peak) * 0.5 * (WAVE_HEIGHT - 1) as f32).round() as usize;
        for x in 0..WIDTH {
            let lo = (x as f64 * per_column) as usize;
            let hi = (((x + 1) as f64 * per_column) as usize).min(audio.samples.len());
            if lo >= hi {
                continue;
            }
            let (min, max) = audio.samples[lo..hi].iter().fold((f32::MAX, f32::MIN), |(a, b), &s| (a.min(s), b.max(s)));
            canvas.vertical(x, y_of(max), y_of(min), WAVE);
        }
        // Beats: strong ones as lines over the waveform (thesis figure 3.5); both kinds in the strip below.
        let strip = WAVE_HEIGHT + 4;
        for beat in &map.beats {
            let x = x_of(beat.time);
            if beat.strong {
                canvas.vertical(x, 0, strip + STRIP_HEIGHT - 8, STRONG);
            } else {
                canvas.vertical(x, strip + STRIP_HEIGHT / 2, strip + STRIP_HEIGHT - 8, WEAK);
            }
        }
        // Sections: a band under the beat strip in the label's colour, a line at each start.
        let band = WAVE_HEIGHT + STRIP_HEIGHT;
        let starts = map.structure.section_starts();
        for (k, section) in map.structure.sections.iter().enumerate() {
            let (from, to) = (x_of(starts[k]), starts.get(k + 1).map_or(WIDTH - 1, |&t| x_of(t)));
            let label = section.label.bytes().next().map_or(0, |b| usize::from(b.saturating_sub(b'A')));
            for x in from..=to {
                for y in band..band + GAP - 2 {
                    canvas.set(x, y, LABELS[label % LABELS.len()]);
                }
            }
            canvas.vertical(from, 0, HEIGHT - 1, SECTION_LINE);
        }
        // Dynamics levels 1..5 as a filled step curve.
        let top = WAVE_HEIGHT + STRIP_HEIGHT + GAP;
        for level in 1..=5 {
            let y = top + LEVEL_HEIGHT - level * LEVEL_HEIGHT / 5;
            (0..WIDTH).for_each(|x| canvas.set(x, y, GRID));
        }
        for x in 0..WIDTH {
            let t = (x as f64 + 0.5) / WIDTH as f64 * duration;
            let level = usize::from(map.dynamics.level_at(t));
            let y = top + LEVEL_HEIGHT - level * LEVEL_HEIGHT / 5;
            canvas.vertical(x, y, top + LEVEL_HEIGHT - 1, LEVEL);
        }
        encode(&canvas.0)
    }

    fn encode(rgb: &[u8]) -> Result<Vec<u8>, String> {
        let mut bytes = Vec::new();
        let mut encoder = png::Encoder::new(&mut bytes, WIDTH as u32, HEIGHT as u32);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(rgb).map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())?;
        Ok(bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(line: &str) -> Result<Args, String> {
        parse_args(line.split_whitespace().map(String::from))
    }

    #[test]
    fn arguments() {
        let args = parse("a.wav --algorithm thesis --threshold 0.45 --plot a.png").unwrap();
        assert_eq!((args.algorithm, args.threshold), (Algorithm::Thesis, Some(0.45)));
        assert_eq!(args.plot.as_deref(), Some(Path::new("a.png")));
        assert_eq!(parse("a.wav").unwrap().algorithm, Algorithm::Default);
        assert!(parse("").unwrap_err().contains("no song"));
        assert!(parse("a.wav --threshold 0.5").unwrap_err().contains("thesis only"));
        assert!(parse("a.wav --algorithm magic").unwrap_err().contains("unknown algorithm"));
        assert!(parse("a.wav --plot").unwrap_err().contains("needs a value"));
        assert!(parse("a.wav b.wav").unwrap_err().contains("one song"));
    }
}
