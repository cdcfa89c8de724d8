//! Dancer update cost without the ECS (SPEC §9: 10,000 dancers in ≤ 2 ms per frame on one
//! core, linear in dancers): each dancer samples its timeline at its own song time and
//! solves the rig (two-bone IK for both legs and both arms) into buffers reused from frame
//! to frame, for 1, 100, 1,000 and 10,000 dancers. Criterion's throughput line gives the
//! cost per dancer.

use std::hint::black_box;

use bevy_music_dance::analysis::BeatMap;
use bevy_music_dance::choreo::style::StyleCatalog;
use bevy_music_dance::choreo::{CompileSettings, PrimitiveRegistry, SampleCursor, Timeline, compile};
use bevy_music_dance::motion::{Controls, JointTransform, Pose, Rig, Skeleton};
use bevy_music_dance::script::{ResolveOptions, resolve_dance};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

/// Every Celtic routine, repeated for about four minutes at 120 BPM.
const DANCE: &str = "SIDESTEP 2; SLIDINGSTEP; JUMPBACK; SHUFFLEHOPBACK 2; KNEEBENDHOP; FRONTCLICKJUMP;
CLICKZIGZAG 2; CUT; CUTBACK; ZIGZAG 2; TURN: Left 2; STEPFORWARD 4; STEPBACK 2;\n";

const SIZES: [usize; 4] = [1, 100, 1_000, 10_000];

/// One troupe's buffers: each dancer's controls, sample cursor, joint locals (what the ECS
/// keeps in `DancerPose`) and full pose, and its place in the dance (dancers spread over
/// the dance: an unsynchronised troupe, the costliest case).
struct Troupe {
    controls: Vec<Controls>,
    cursors: Vec<SampleCursor>,
    locals: Vec<Vec<JointTransform>>,
    poses: Vec<Pose>,
    offsets: Vec<f64>,
    /// When the dance ends (dancers loop it).
    end: f64,
}

impl Troupe {
    fn new(size: usize, rig: &Rig, end: f64) -> Self {
        Self {
            controls: vec![Controls::default(); size],
            cursors: vec![SampleCursor::default(); size],
            locals: vec![vec![JointTransform::IDENTITY; rig.skeleton().joints.len()]; size],
            poses: vec![Pose::new(rig.skeleton()); size],
            offsets: (0..size).map(|i| (i as f64 * 0.0173) % end).collect(),
            end,
        }
    }
}

fn timeline() -> Timeline {
    let text = format!("START 1\n{}", DANCE.repeat(14));
    let plan = resolve_dance("bench.dance", &text, &StyleCatalog::celtic(), ResolveOptions::default()).value;
    let beats = BeatMap::constant_tempo(120.0, 600.0, 0.0, 4);
    compile(&plan, &beats, &PrimitiveRegistry::celtic(), &CompileSettings::default()).0
}

/// What the troupe does with its sampled controls (a call through a pointer: nanoseconds
/// against a frame's milliseconds).
type Solve<'a> = &'a dyn Fn(&[Controls], &mut [Vec<JointTransform>], &mut [Pose]);

impl Troupe {
    /// One 60 Hz frame: each dancer samples the timeline at its own song time `now + offset`,
    /// then `solve` turns the troupe's controls into poses.
    fn frame(&mut self, timeline: &Timeline, now: f64, solve: Solve) {
        let end = self.end;
        for ((controls, cursor), offset) in self.controls.iter_mut().zip(&mut self.cursors).zip(&self.offsets) {
            timeline.sample_with((now + offset) % end, cursor, controls);
        }
        solve(&self.controls, &mut self.locals, &mut self.poses);
        black_box((&self.locals, &self.poses));
    }
}

fn bench(c: &mut Criterion) {
    let timeline = timeline();
    let rig = Rig::new(Skeleton::built_in(timeline.dims));
    let mut frame = 0u64;
    // Each iteration advances the song one 60 Hz frame.
    let mut next_time = move || {
        frame += 1;
        frame as f64 / 60.0
    };
    // Controls only; every joint's local transform (what the ECS needs), four dancers per
    // SIMD lane group and one dancer at a time; locals plus stage-space transforms (export,
    // debugging).
    let solvers: [(&str, Solve); 4] = [
        ("sample", &|_, _, _| {}),
        ("sample_and_local_ik", &|controls, locals, _| {
            rig.solve_locals(controls.iter().zip(locals.iter_mut().map(Vec::as_mut_slice)))
        }),
        ("sample_and_local_ik_one_by_one", &|controls, locals, _| {
            for (c, local) in controls.iter().zip(locals) {
                rig.solve_local_into(c, local)
            }
        }),
        ("sample_and_ik", &|controls, _, poses| {
            for (c, pose) in controls.iter().zip(poses) {
                rig.solve_into(c, pose)
            }
        }),
    ];
    let mut group = c.benchmark_group("dancer_update");
    for size in SIZES {
        let mut troupe = Troupe::new(size, &rig, timeline.end());
        group.throughput(Throughput::Elements(size as u64));
        for (name, solve) in solvers {
            group.bench_function(BenchmarkId::new(name, size), |b| {
                b.iter(|| troupe.frame(&timeline, next_time(), solve))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
