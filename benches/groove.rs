//! Hip-hop costs: compiling the thesis's figure 4.2 mapping script over a three-minute song,
//! and sampling 10,000 hip-hop dancers' controls and scene objects per frame.

use std::hint::black_box;

use bevy_music_dance::analysis::BeatMap;
use bevy_music_dance::choreo::primitives::hiphop::GrooveRegistry;
use bevy_music_dance::choreo::style::StyleCatalog;
use bevy_music_dance::choreo::{GrooveSettings, compile_groove};
use bevy_music_dance::motion::Controls;
use bevy_music_dance::script::resolve_groove;
use criterion::{Criterion, criterion_group, criterion_main};

/// Figures 4.1 and 4.2 of the thesis in one script, every interval about 20 s.
const GROOVE: &str = "START 1 STRONG_BEAT HEADBOB: LeftEarCtrl; WEAK_BEAT HEADBOB: RightEarCtrl;
START 480 STRONG_BEAT LIFT: LeftFootCtrl, LIFT: LeftArmCtrl; WEAK_BEAT LIFT: RightFootCtrl, LIFT: RightArmCtrl;
START 960 STRONG_BEAT TWIST: LeftGround, LIFT: RightArmCtrl, LIFT: LeftArmCtrl; WEAK_BEAT TWIST: RightGround, SWAY: UpperBody;
START 1440 STRONG_BEAT DRUM: RightArmCtrl, DRUM: LeftArmCtrl; WEAK_BEAT RANDOM TAP: LeftFootCtrl, TAP: RightFootCtrl; DRUM_NAME drum DRUM_TYPE alternate
START 1920 STRONG_BEAT THROW: LeftArmCtrl, leftDrumStickGroup; WEAK_BEAT THROW: RightArmCtrl, rightDrumStickGroup; LOUD_DYNAMICS TWIST: LeftGround; SOFT_DYNAMICS TWIST: RightGround;
START 2400 STRONG_BEAT UPDOWN: LeftArmCtrl, UPDOWN: RightArmCtrl, BEND: UpperBody; WEAK_BEAT JUMP: Locator; UPDOWNTYPE alternate
";

const DANCERS: usize = 10_000;

fn bench(c: &mut Criterion) {
    let plan = resolve_groove("bench.groove", GROOVE, &StyleCatalog::hiphop()).value;
    let mut beats = BeatMap::constant_tempo(117.0, 180.0, 0.23, 4);
    let d = &mut beats.dynamics;
    d.levels = (0..d.levels.len()).map(|i| 1 + ((i / 60) % 5) as u8).collect();
    d.loudest = (0..50).map(|i| 80.3 + f64::from(i) * 0.4).collect();
    d.softest = (0..50).map(|i| 80.5 + f64::from(i) * 0.4).collect();
    let registry = GrooveRegistry::hiphop();
    let settings = GrooveSettings::default();
    let mut group = c.benchmark_group("groove");
    group.bench_function("compile_3min", |b| b.iter(|| compile_groove(black_box(&plan), &beats, &registry, &settings)));
    let (groove, _) = compile_groove(&plan, &beats, &registry, &settings);
    let end = groove.timeline.end();
    let offsets: Vec<f64> = (0..DANCERS).map(|i| (i as f64 * 0.0173) % end).collect();
    let mut controls = vec![Controls::default(); DANCERS];
    let mut objects = Vec::new();
    let mut frame = 0u64;
    group.bench_function("sample_10k", |b| {
        b.iter(|| {
            frame += 1;
            let now = frame as f64 / 60.0;
            for (c, offset) in controls.iter_mut().zip(&offsets) {
                let t = (now + offset) % end;
                groove.timeline.sample_into(t, c);
                groove.scene.sample_into(t, c, &mut objects);
            }
            black_box(&objects);
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
