//! Analysis speed on a 4-minute 44.1 kHz song (goal for the default algorithm:
//! ≥ 500× real time on one core). The song is the bundled reel, rendered by
//! the synth and repeated to 4 minutes. Prints × real time for each algorithm,
//! then lets criterion measure it.

use std::hint::black_box;
use std::time::{Duration, Instant};

use bevy_music_dance::analysis::thesis::ThesisParams;
use bevy_music_dance::analysis::{AnalysisSettings, analyze};
use bevy_music_dance::audio::Audio;
use bevy_music_dance::synth::render_reel;
use criterion::{Criterion, criterion_group, criterion_main};

const SECONDS: usize = 240;
const RATE: u32 = 44_100;

fn four_minute_song() -> Audio {
    let reel = render_reel(RATE).audio;
    let samples = reel.samples.iter().copied().cycle().take(SECONDS * RATE as usize).collect();
    Audio::new(samples, RATE)
}

/// Median wall time of a few runs, reported as × real time.
fn report_real_time(name: &str, audio: &Audio, settings: &AnalysisSettings) {
    let mut times: Vec<Duration> = (0..3)
        .map(|_| {
            let start = Instant::now();
            black_box(analyze(audio, settings).expect("the bench song analyses"));
            start.elapsed()
        })
        .collect();
    times.sort();
    let median = times[1].as_secs_f64();
    println!("{name}: {median:.3} s for {SECONDS} s of audio = {:.0}× real time", audio.duration() / median);
}

fn bench(c: &mut Criterion) {
    let audio = four_minute_song();
    let algorithms =
        [("default", AnalysisSettings::default()), ("thesis", AnalysisSettings::Thesis(ThesisParams::default()))];
    let mut group = c.benchmark_group("analysis_4min_44k");
    group.sample_size(10).measurement_time(Duration::from_secs(20));
    for (name, settings) in &algorithms {
        report_real_time(name, &audio, settings);
        group.bench_function(*name, |b| b.iter(|| analyze(black_box(&audio), settings)));
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
