//! Dancer update cost (SPEC §9: 10,000 dancers in ≤ 2 ms per frame on one core): each
//! dancer samples its timeline at its own song time and solves the rig (two-bone IK for
//! both legs and both arms), into buffers reused from frame to frame.

use std::hint::black_box;

use bevy_music_dance::analysis::BeatMap;
use bevy_music_dance::choreo::style::StyleCatalog;
use bevy_music_dance::choreo::{CompileSettings, PrimitiveRegistry, compile};
use bevy_music_dance::motion::{Controls, Pose, Rig, Skeleton};
use bevy_music_dance::script::{ResolveOptions, resolve_dance};
use criterion::{Criterion, criterion_group, criterion_main};

/// Every Celtic routine, repeated for about four minutes at 120 BPM.
const DANCE: &str = "SIDESTEP 2; SLIDINGSTEP; JUMPBACK; SHUFFLEHOPBACK 2; KNEEBENDHOP; FRONTCLICKJUMP;
CLICKZIGZAG 2; CUT; CUTBACK; ZIGZAG 2; TURN: Left 2; STEPFORWARD 4; STEPBACK 2;\n";

const DANCERS: usize = 10_000;

fn bench(c: &mut Criterion) {
    let text = format!("START 1\n{}", DANCE.repeat(14));
    let plan = resolve_dance("bench.dance", &text, &StyleCatalog::celtic(), ResolveOptions::default()).value;
    let beats = BeatMap::constant_tempo(120.0, 600.0, 0.0, 4);
    let (timeline, _) = compile(&plan, &beats, &PrimitiveRegistry::celtic(), &CompileSettings::default());
    let rig = Rig::new(Skeleton::built_in(timeline.dims));
    let mut controls = vec![Controls::default(); DANCERS];
    let mut poses = vec![Pose::new(rig.skeleton()); DANCERS];
    // Dancers spread over the dance (unsynchronised troupes), advanced one 60 Hz frame
    // per iteration.
    let end = timeline.end();
    let offsets: Vec<f64> = (0..DANCERS).map(|i| (i as f64 * 0.0173) % end).collect();
    let mut frame = 0u64;
    let mut group = c.benchmark_group("dancer_update");
    group.bench_function("sample_10k", |b| {
        b.iter(|| {
            frame += 1;
            let now = frame as f64 / 60.0;
            for (c, offset) in controls.iter_mut().zip(&offsets) {
                timeline.sample_into((now + offset) % end, c);
            }
            black_box(&controls);
        })
    });
    // What the ECS needs: every joint's local transform.
    group.bench_function("sample_and_local_ik_10k", |b| {
        b.iter(|| {
            frame += 1;
            let now = frame as f64 / 60.0;
            for ((c, pose), offset) in controls.iter_mut().zip(&mut poses).zip(&offsets) {
                timeline.sample_into((now + offset) % end, c);
                rig.solve_local_into(c, &mut pose.local);
            }
            black_box(&poses);
        })
    });
    // Locals plus stage-space transforms (export, debugging).
    group.bench_function("sample_and_ik_10k", |b| {
        b.iter(|| {
            frame += 1;
            let now = frame as f64 / 60.0;
            for ((c, pose), offset) in controls.iter_mut().zip(&mut poses).zip(&offsets) {
                timeline.sample_into((now + offset) % end, c);
                rig.solve_into(c, pose);
            }
            black_box(&poses);
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
