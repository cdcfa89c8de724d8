//! Live beat tracking speed on music like a user's: a 4-minute procedural medley that never
//! repeats (sections with their own tempo, key, loudness and band) at 44.1 kHz, streamed
//! through `analysis::live::LiveTracker` in blocks of 512 samples as a game would deliver them.
//! Set `BENCH_SONG=path/to/song.wav` (or .ogg, .flac, .mp3) to measure a file of your own too.
//! Prints × real time, then lets criterion measure it.
//!
//! Goal: ≥ 500× real time per stream, one core.

use std::hint::black_box;
use std::time::{Duration, Instant};

use bevy_music_dance::analysis::live::{LiveBeat, LiveTracker};
use bevy_music_dance::audio::{Audio, decode_song};
use bevy_music_dance::synth::render_medley;
use criterion::{Criterion, criterion_group, criterion_main};

const SECONDS: f64 = 240.0;
const RATE: u32 = 44_100;
const BLOCK: usize = 512;

/// Streams `audio` through a new tracker; the beats announced.
fn stream(audio: &Audio) -> Vec<LiveBeat> {
    let mut tracker = LiveTracker::new(audio.sample_rate);
    let mut beats = Vec::new();
    for block in audio.samples.chunks(BLOCK) {
        tracker.push(black_box(block), &mut beats);
    }
    beats
}

/// Prints the median of five streams of `audio` as × real time.
fn report(name: &str, audio: &Audio) {
    let mut times: Vec<f64> = (0..5)
        .map(|_| {
            let start = Instant::now();
            black_box(stream(audio));
            start.elapsed().as_secs_f64()
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let length = audio.duration();
    println!("{name}: {length:.1} s streamed in {:.3} s = {:.0}× real time", times[2], length / times[2]);
}

fn bench(c: &mut Criterion) {
    let audio = render_medley(2026, SECONDS, RATE).audio;
    report("medley", &audio);
    if let Ok(path) = std::env::var("BENCH_SONG") {
        let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("BENCH_SONG {path}: {e}"));
        report(&path, &decode_song(&bytes, &path).expect("the bench song decodes").audio);
    }
    let mut group = c.benchmark_group("medley_4min_44k");
    group.sample_size(10).measurement_time(Duration::from_secs(15));
    group.bench_function("live_tracker_512", |b| b.iter(|| stream(black_box(&audio))));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
