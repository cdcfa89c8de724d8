use std::collections::BTreeSet;

use super::*;
use crate::analysis::structure::BarInfo;
use crate::choreo::{Compilers, compile_troupe, idle_warnings};

/// A minute at 120 BPM in 4/4 with no structure: phrases of four bars, one section.
fn song() -> BeatMap {
    BeatMap::constant_tempo(120.0, 60.0, 0.5, 4)
}

fn options(relation: Relation, dancers: u32, seed: u64) -> GenerateOptions {
    GenerateOptions { dancers, seed, relation, ..GenerateOptions::default() }
}

#[test]
fn the_same_seed_writes_the_same_bytes_and_another_seed_another_dance() {
    let map = song();
    let write = |seed| generate(&map, "song", &options(Relation::Variation, 3, seed));
    let (a, b, c) = (write(7), write(7), write(8));
    assert_eq!((&a.troupe, &a.scripts), (&b.troupe, &b.scripts));
    assert_ne!(a.scripts, c.scripts);
}

#[test]
fn the_mirrored_half_of_the_troupe_dances_the_mirror_image() {
    let map = song();
    let generated = generate(&map, "song", &options(Relation::Mirror, 5, 3));
    // Five dancers: the middle one and those before it as written, the last two mirrored.
    let mirrored: Vec<bool> =
        generated.troupe.lines().filter(|l| l.contains("LOCATOR")).map(|l| l.contains("MIRROR: on")).collect();
    assert_eq!(mirrored, [false, false, false, true, true]);
    let resolved = generated.resolve(&StyleRegistry::builtin());
    assert!(resolved.diagnostics.is_empty(), "{:?}", resolved.diagnostics);
    let characters = compile_troupe(&resolved.value, &map, &Compilers::builtin(), &Default::default(), 1);
    assert!(characters.iter().all(|c| c.warnings.is_empty()));
    let (written, mirror) = (&characters[0].timeline, &characters[4].timeline);
    let mut asymmetric = 0;
    for k in 0..240 {
        let t = 0.5 + f64::from(k) * 0.25;
        let (a, b) = (written.sample(t), mirror.sample(t));
        assert_eq!(b, a.mirrored(), "at {t} s");
        let (feet, mirrored_feet) = (written.foot_state_at(t), mirror.foot_state_at(t));
        assert_eq!(mirrored_feet, feet.mirrored(), "at {t} s");
        assert_eq!(mirrored_feet.front, feet.front.other());
        asymmetric += usize::from(a.mirrored() != a);
    }
    // One foot in front, steps to a side: most of the time a pose is not its own mirror image.
    assert!(asymmetric > 120, "{asymmetric} of 240 poses differ from their mirror image");
}

#[test]
fn a_hiphop_troupe_maps_groove_scripts_that_dance_every_beat_in_any_metre() {
    for per_bar in [4, 3] {
        let map = BeatMap::constant_tempo(120.0, 60.0, 0.5, per_bar);
        for relation in [Relation::Unison, Relation::Canon { beats: 1 }, Relation::CallAndResponse, Relation::Mirror] {
            let options = GenerateOptions { style: Style::HipHop, ..options(relation, 4, 5) };
            let generated = generate(&map, "song", &options);
            assert!(generated.scripts.iter().all(|(file, _)| file.ends_with(".groove")));
            // Every interval starts on a bar.
            for (_, text) in &generated.scripts {
                assert!(text.lines().filter(|l| l.starts_with("START")).all(|l| l.starts_with("START BAR ")), "{text}");
            }
            let resolved = generated.resolve(&StyleRegistry::builtin());
            assert!(resolved.diagnostics.is_empty(), "{}", resolved.render_diagnostics());
            assert!(resolved.value.characters.iter().all(|c| c.groove.is_some()));
            for c in compile_troupe(&resolved.value, &map, &Compilers::builtin(), &Default::default(), 1) {
                assert!(c.warnings.is_empty(), "{per_bar}/4, {relation:?}: {:?}", c.warnings);
                let timeline = &c.timeline;
                assert!(idle_warnings(timeline, &map).is_empty(), "{per_bar}/4, {relation:?}: idle");
                // Every move starts on a beat, the first on the song's first beat (a canon voice later).
                let offset = map.beat_at(timeline.moves[0].start);
                assert!(offset < 4.0 && (offset - offset.round()).abs() < 1e-9);
                assert!(timeline.moves.iter().all(|m| {
                    let beat = map.beat_at(m.start);
                    (2.0 * beat - (2.0 * beat).round()).abs() < 1e-9
                }));
            }
        }
    }
}

/// `map` with bars of energy `quiet` in its first half and `loud` in its second.
fn two_halves(mut map: BeatMap, quiet: f32, loud: f32) -> BeatMap {
    let bars = map.bar_count();
    map.structure.bars = (0..bars)
        .map(|b| {
            let energy = if b >= bars / 2 { loud } else { quiet };
            BarInfo { start: map.seconds_at(map.bar_start(b)), energy, loudness_db: -40.0 + 30.0 * energy }
        })
        .collect();
    map
}

#[test]
fn a_fast_song_is_danced_half_time_where_it_is_quiet() {
    // A minute (whole bars), its first half quiet and its second loud: at 160 BPM the quiet
    // phrases are danced half-time, a move a beat, and the loud ones two moves a beat; at 120
    // BPM every phrase two moves a beat. In 3/4 half-time takes two bars together (six beats of
    // the song, three of the figure).
    // Each half a whole number of phrases: 40 bars of 4/4 (20 at 120 BPM), 48 of 3/4.
    for (bpm, per_bar, seconds) in [(160.0, 4, 60.2), (120.0, 4, 60.2), (160.0, 3, 54.2)] {
        let map = two_halves(BeatMap::constant_tempo(bpm, seconds, 0.5, per_bar), 0.2, 0.8);
        let bars = map.bar_count();
        let generated = generate(&map, "song", &options(Relation::Unison, 2, 4));
        let text = &generated.scripts[0].1;
        for line in text.lines().filter(|l| l.starts_with("START BAR ")) {
            let bar: u32 = line["START BAR ".len()..].split(' ').next().unwrap().parse().unwrap();
            let quiet = bar - 1 < bars / 2;
            assert_eq!(line.ends_with(" HALFTIME"), bpm > 150.0 && quiet, "{bpm} BPM in {per_bar}: {line}");
        }
        let resolved = generated.resolve(&StyleRegistry::builtin());
        assert!(resolved.diagnostics.is_empty(), "{}", resolved.render_diagnostics());
        let characters = compile_troupe(&resolved.value, &map, &Compilers::builtin(), &Default::default(), 1);
        let timeline = &characters[0].timeline;
        let idle = idle_warnings(timeline, &map);
        assert!(characters[0].warnings.is_empty() && idle.is_empty(), "{bpm} BPM in {per_bar}: {idle:?}");
        // Main movements a beat, in each half.
        let half = map.seconds_at(map.bar_start(bars / 2));
        let per_beat = |quiet: bool| {
            let main = timeline.moves.iter().enumerate().filter(|&(i, m)| m.main == i && (m.start < half) == quiet);
            main.count() as f64 / (map.beats.len() / 2) as f64
        };
        let slow = bpm > 150.0;
        assert!(
            (per_beat(true) < 1.3) == slow && per_beat(false) > 1.6,
            "{bpm} BPM in {per_bar}: {} {}",
            per_beat(true),
            per_beat(false)
        );
    }
}

#[test]
fn half_time_phrases_move_as_fast_as_their_energy_calls_for() {
    // At 160 BPM, phrases of energy 0.45 are danced half-time and phrases of 0.55 are not. A
    // cell danced half-time moves at half its speed, so the quieter phrases take livelier cells:
    // danced, they move a little slower than the louder ones (0.72 times as fast), not half as
    // fast (drawn by the cells' speed at the song's pace: 0.43 times).
    let map = two_halves(BeatMap::constant_tempo(160.0, 60.0, 0.5, 4), 0.45, 0.55);
    let (mut quiet, mut loud) = (Vec::new(), Vec::new());
    for seed in 1..=10 {
        let generated = generate(&map, "song", &options(Relation::Unison, 1, seed));
        for section in &generated.sections {
            for (figure, &half_time) in section.figures.iter().zip(&section.half_time) {
                // Each cell's speed at the song's pace, as the probe test measured it.
                let at_pace = figure.iter().map(|p| p.speed(Danced::default()) * p.beats() as f32).sum::<f32>();
                let speed = at_pace / figure_beats(figure) as f32 / if half_time { 2.0 } else { 1.0 };
                if half_time { quiet.push(speed) } else { loud.push(speed) }
            }
        }
    }
    let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
    let ratio = mean(&quiet) / mean(&loud);
    assert!(!quiet.is_empty() && !loud.is_empty());
    assert!((0.6..1.0).contains(&ratio), "half-time phrases move {ratio} times as fast as the others");
}

#[test]
fn no_move_is_danced_more_than_four_times_in_a_row() {
    // Loud fast bars, where the hops are drawn most, for many seeds.
    let mut map = BeatMap::constant_tempo(150.0, 60.0, 0.5, 4);
    map.structure.bars = (0..map.bar_count())
        .map(|b| BarInfo { start: map.seconds_at(map.bar_start(b)), energy: 0.9, loudness_db: -10.0 })
        .collect();
    for seed in 1..=20 {
        let generated = generate(&map, "song", &options(Relation::Unison, 1, seed));
        let resolved = generated.resolve(&StyleRegistry::builtin());
        let characters = compile_troupe(&resolved.value, &map, &Compilers::builtin(), &Default::default(), 1);
        let longest = characters[0].timeline.longest_run();
        assert!(longest <= MAX_RUN, "seed {seed}: {longest} in a row\n{}", generated.scripts[0].1);
    }
}

#[test]
fn a_hiphop_repeat_that_comes_back_much_louder_redraws_at_most_one_bar_in_eight() {
    // Two sections of 16 bars, both A. The first is soft throughout; the repeat is a little
    // louder, with bars 20 and 28 far louder (moved 0.7) and bar 24 less so (0.4): at most two
    // of its 16 bars are drawn anew, the two that moved most.
    let mut map = BeatMap::constant_tempo(120.0, 64.2, 0.5, 4);
    assert_eq!(map.bar_count(), 32);
    map.structure.sections = vec![
        Section { first_bar: 0, bars: 16, label: "A".into() },
        Section { first_bar: 16, bars: 16, label: "A".into() },
    ];
    map.structure.bars = (0..32)
        .map(|b| {
            let energy = match b {
                0..16 => 0.2,
                20 | 28 => 0.9,
                24 => 0.6,
                _ => 0.3,
            };
            BarInfo { start: map.seconds_at(map.bar_start(b)), energy, loudness_db: -40.0 + 30.0 * energy }
        })
        .collect();
    let mut redrawn = BTreeSet::new();
    for seed in 1..=10 {
        let options = GenerateOptions { style: Style::HipHop, ..options(Relation::Unison, 1, seed) };
        let generated = generate(&map, "song", &options);
        let (first, repeat) = (&generated.sections[0], &generated.sections[1]);
        assert!(repeat.repeat);
        let bars = |figures: &[Vec<Piece>]| figures.concat();
        let (was, now) = (bars(&first.figures), bars(&repeat.figures));
        assert_eq!(was.len(), 16, "a groove a bar");
        for (b, (a, c)) in was.iter().zip(&now).enumerate() {
            if a != c {
                redrawn.insert(16 + b);
            }
        }
        // Within each section, from phrase to phrase too (the repeat's first groove is the first
        // section's first, which may be its last as well).
        for (section, grooves) in [(0, &was), (16, &now)] {
            let twice: Vec<usize> = (1..grooves.len())
                .filter(|&k| grooves[k - 1].text() == grooves[k].text())
                .map(|k| section + k)
                .collect();
            assert!(twice.is_empty(), "seed {seed}: a groove follows itself at bars {twice:?}");
        }
    }
    assert_eq!(redrawn.into_iter().collect::<Vec<_>>(), [20, 28], "only the bars that moved most");
}
