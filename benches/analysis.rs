//! Song loading and analysis speed on music like a user's: a 4-minute procedural medley that
//! never repeats (sections with their own tempo, key, loudness and band), rendered and written
//! as a 16-bit stereo 44.1 kHz WAV in memory. Decoding (what loading a [`Song`] asset does,
//! once, for both playing and analysis) and analysis are measured separately. Set
//! `BENCH_SONG=path/to/song.wav` (or .ogg, .flac, .mp3) to measure a file of your own as well.
//! Prints × real time for each, then lets criterion measure them.
//!
//! Goals: decoding a WAV ≥ 1000× real time; the default analysis ≥ 1000× real time, one core.
//!
//! [`Song`]: bevy_music_dance::song::Song

use std::hint::black_box;
use std::io::Cursor;
use std::time::{Duration, Instant};

use bevy_music_dance::analysis::thesis::ThesisParams;
use bevy_music_dance::analysis::{AnalysisSettings, analyze};
use bevy_music_dance::audio::decode_song;
use bevy_music_dance::synth::render_medley;
use criterion::{Criterion, criterion_group, criterion_main};

const SECONDS: f64 = 240.0;
const RATE: u32 = 44_100;

/// The medley as the bytes of a 16-bit stereo WAV file (the right channel a little quieter,
/// so the channels differ).
fn medley_wav() -> Vec<u8> {
    let audio = render_medley(2026, SECONDS, RATE).audio;
    let spec =
        hound::WavSpec { channels: 2, sample_rate: RATE, bits_per_sample: 16, sample_format: hound::SampleFormat::Int };
    let mut bytes = Cursor::new(Vec::new());
    let mut writer = hound::WavWriter::new(&mut bytes, spec).expect("an in-memory WAV");
    for &s in &audio.samples {
        writer.write_sample((s * 32767.0) as i16).unwrap();
        writer.write_sample((s * 0.9 * 32767.0) as i16).unwrap();
    }
    writer.finalize().unwrap();
    bytes.into_inner()
}

/// Median of five timed runs of `run`, seconds.
fn median_seconds(mut run: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..5)
        .map(|_| {
            let start = Instant::now();
            run();
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[2]
}

/// Prints decode and analysis times of one song file's bytes.
fn report(name: &str, bytes: &[u8], file: &str, algorithms: &[(&str, AnalysisSettings)]) {
    let decoded = decode_song(bytes, file).expect("the bench song decodes");
    let length = decoded.audio.duration();
    let decode = median_seconds(|| {
        black_box(decode_song(black_box(bytes), file).unwrap());
    });
    println!("{name}: {length:.1} s of audio; decode {decode:.3} s = {:.0}× real time", length / decode);
    for (algorithm, settings) in algorithms {
        let analysis = median_seconds(|| {
            black_box(analyze(&decoded.audio, settings).expect("the bench song analyses"));
        });
        println!("{name}: analysis ({algorithm}) {analysis:.3} s = {:.0}× real time", length / analysis);
    }
}

fn bench(c: &mut Criterion) {
    let algorithms =
        [("default", AnalysisSettings::default()), ("thesis", AnalysisSettings::Thesis(ThesisParams::default()))];
    let wav = medley_wav();
    report("medley.wav", &wav, "medley.wav", &algorithms);
    if let Ok(path) = std::env::var("BENCH_SONG") {
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("BENCH_SONG {path}: {e}"));
        report(&path, &bytes, &path, &algorithms);
    }
    let audio = decode_song(&wav, "medley.wav").unwrap().audio;
    let mut group = c.benchmark_group("medley_4min_44k");
    group.sample_size(10).measurement_time(Duration::from_secs(15));
    group.bench_function("decode_wav", |b| b.iter(|| decode_song(black_box(&wav), "medley.wav")));
    for (name, settings) in &algorithms {
        group.bench_function(format!("analysis_{name}"), |b| b.iter(|| analyze(black_box(&audio), settings)));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
