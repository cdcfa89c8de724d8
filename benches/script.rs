//! Script parsing speed: a 100,000-line sequence script (goal: < 100 ms to parse) and its full
//! resolution into a plan.

use std::hint::black_box;

use bevy_music_dance::choreo::style::StyleCatalog;
use bevy_music_dance::script::{ResolveOptions, parse_dance, resolve_dance};
use criterion::{Criterion, criterion_group, criterion_main};

/// 100,000 lines cycling through every statement form: primitives, parts, repeats, rests,
/// sub-movements, routines, turns, comments and a START every 1,000 lines.
fn long_script() -> String {
    let lines = [
        "SIDESTEP 2;",
        "LIFTLEG: RightLeg;",
        "(^^HOP);",
        "DROPLEG: RightLeg;",
        "^^STAMP^: LeftLeg;",
        "SHUFFLEHOPBACK 3;  # a comment",
        "TURN: Left 4;",
        "WAIT 3;",
        "JUMPBACK;",
        "STEPFORWARD 4;",
    ];
    let mut text = String::new();
    for i in 0..100_000 {
        if i % 1000 == 0 {
            text += &format!("START {}\n", i * 10 + 1);
        } else {
            text += lines[i % lines.len()];
            text.push('\n');
        }
    }
    text
}

fn bench(c: &mut Criterion) {
    let text = long_script();
    let celtic = StyleCatalog::celtic();
    let mut group = c.benchmark_group("script");
    group.sample_size(10);
    group.bench_function("parse 100k lines", |b| b.iter(|| parse_dance("long.dance", black_box(&text))));
    group.bench_function("parse + resolve 100k lines", |b| {
        b.iter(|| resolve_dance("long.dance", black_box(&text), &celtic, ResolveOptions::default()))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
