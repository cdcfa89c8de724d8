//! Timeline compile cost: the thesis's figure 5.2 master script (with its DUALCUT routine),
//! its dance repeated to fill a 10-minute song whose tempo changes, compiled into one
//! dancer's timeline. And the generator's cost (goal: a 4-minute song's dance for 16 dancers in
//! at most 50 ms on one core, analysis excluded): writing the scripts, and writing, resolving
//! and compiling them, for 16 dancers in unison and 16 with their own figures, in the Celtic
//! and the hip-hop style.

use std::hint::black_box;

use bevy_music_dance::analysis::{AnalysisSettings, BeatMap, ListedBeat, analyze};
use bevy_music_dance::choreo::generate::{GenerateOptions, Relation, Style, generate};
use bevy_music_dance::choreo::style::StyleRegistry;
use bevy_music_dance::choreo::{CompileSettings, PrimitiveRegistry, compile};
use bevy_music_dance::choreo::{Compilers, compile_troupe};
use bevy_music_dance::script::{DancePlan, MemorySource, ResolveOptions, resolve_troupe};
use bevy_music_dance::synth::render_medley;
use criterion::{Criterion, criterion_group, criterion_main};

const FIG_5_2_TROUPE: &str = include_str!("../tests/fixtures/scripts/fig5_2.troupe");
const FIG_5_2_DANCE: &str = include_str!("../tests/fixtures/scripts/fig5_2.dance");
const DUAL_CUT: &str = include_str!("../tests/fixtures/scripts/dualCut.txt");

/// Ten minutes of beats: 118 BPM, then 124 BPM from the third minute, as in a reel.
fn ten_minute_beats() -> BeatMap {
    let mut listed = Vec::new();
    let mut time = 0.25;
    while time < 600.0 {
        listed.push(ListedBeat { time, in_bar: None });
        time += if time < 180.0 { 60.0 / 118.0 } else { 60.0 / 124.0 };
    }
    BeatMap::from_listed_beats(&listed, 600.5)
}

/// Figure 5.2's dance, its body repeated `passes` times after its START line.
fn figure_5_2(passes: usize) -> DancePlan {
    let (start, body) = FIG_5_2_DANCE.split_once('\n').expect("a START line");
    let dance = format!("{start}\n{}", body.repeat(passes));
    let source = MemorySource::new().with("fig5_2.dance", dance).with("dualCut.txt", DUAL_CUT);
    let options = ResolveOptions::default();
    let mut troupe = resolve_troupe("fig5_2.troupe", FIG_5_2_TROUPE, &source, &StyleRegistry::builtin(), options).value;
    troupe.characters.remove(0).dance
}

fn bench(c: &mut Criterion) {
    let beats = ten_minute_beats();
    let registry = PrimitiveRegistry::celtic();
    let settings = CompileSettings::default();
    let lasts = |passes: usize| compile(&figure_5_2(passes), &beats, &registry, &settings).0.end();
    let passes = (1..).find(|&p| lasts(p) >= 600.0).expect("ten minutes");
    let plan = &figure_5_2(passes);
    let (timeline, _) = compile(plan, &beats, &registry, &settings);
    eprintln!("figure 5.2 x {passes}: {} moves, ends at {:.1} s", timeline.moves.len(), timeline.end());
    c.bench_function("compile figure 5.2 over 10 min", |b| {
        b.iter(|| compile(black_box(plan), &beats, &registry, &settings))
    });
}

fn bench_generate(c: &mut Criterion) {
    // A 4-minute medley, analysed once (beats and structure) outside the timing.
    let song = render_medley(2026, 240.0, 22_050);
    let map = analyze(&song.audio, &AnalysisSettings::default()).expect("the medley analyses");
    let compilers = Compilers::builtin();
    let styles = StyleRegistry::builtin();
    let settings = CompileSettings::default();
    eprintln!("medley: {:.1} s, {} bars, {} sections", map.duration, map.bar_count(), map.structure.sections.len());
    for (name, relation, style) in [
        ("unison", Relation::Unison, Style::Celtic),
        ("variation", Relation::Variation, Style::Celtic),
        ("hip-hop unison", Relation::Unison, Style::HipHop),
        ("hip-hop variation", Relation::Variation, Style::HipHop),
    ] {
        let options = GenerateOptions { dancers: 16, relation, style, ..GenerateOptions::default() };
        c.bench_function(&format!("generate 4 min, 16 dancers, {name}"), |b| {
            b.iter(|| generate(black_box(&map), "medley", &options))
        });
        c.bench_function(&format!("generate, resolve and compile 4 min, 16 dancers, {name}"), |b| {
            b.iter(|| {
                let plan = generate(black_box(&map), "medley", &options).resolve(&styles).value;
                compile_troupe(&plan, &map, &compilers, &settings, 1)
            })
        });
    }
}

criterion_group!(benches, bench, bench_generate);
criterion_main!(benches);
