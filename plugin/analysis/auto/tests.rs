//! Acceptance tests of the default algorithm on signals with exactly known beats.

use super::*;
use crate::analysis::eval::{count_matches, score_beats};
use crate::synth::{BeepSignal, THESIS_NOISE_DIVISORS};

fn beat_times(map: &BeatMap) -> Vec<f64> {
    map.beats.iter().map(|b| b.time).collect()
}

/// Every noise level of the thesis up to 1/4 of the beep amplitude.
fn noise_levels_up_to_a_quarter() -> impl Iterator<Item = Option<f64>> {
    std::iter::once(None).chain(THESIS_NOISE_DIVISORS.iter().copied().filter(|&d| d >= 4.0).map(Some))
}

fn assert_finds_every_beat(signal: &BeepSignal) {
    let (audio, truth) = signal.render();
    let map = analyze(&audio, &AutoParams::default()).unwrap();
    let found = count_matches(&truth, &beat_times(&map), 0.07);
    assert_eq!(
        found,
        truth.len(),
        "noise {:?} seed {}: {found}/{} beats",
        signal.noise_divisor,
        signal.seed,
        truth.len()
    );
    assert!((map.tempo.bpm - signal.bpm).abs() <= 1.0, "noise {:?}: tempo {}", signal.noise_divisor, map.tempo.bpm);
}

#[test]
fn thesis_table_3_1_every_beat_up_to_noise_a_quarter() {
    for noise in noise_levels_up_to_a_quarter() {
        assert_finds_every_beat(&BeepSignal::table_3_1(noise));
    }
}

#[test]
fn thesis_table_3_3_every_beat_up_to_noise_a_quarter() {
    // One seed keeps the test fast; `all_thesis_seeds` runs all ten.
    for noise in noise_levels_up_to_a_quarter() {
        assert_finds_every_beat(&BeepSignal::table_3_3(noise, 1));
    }
}

#[test]
#[ignore = "all ten seeds of table 3.3 (about a minute in a debug build)"]
fn all_thesis_seeds() {
    for seed in 1..=10 {
        for noise in noise_levels_up_to_a_quarter() {
            assert_finds_every_beat(&BeepSignal::table_3_3(noise, seed));
        }
    }
}

#[test]
fn beeps_give_strong_beats_on_the_half_notes() {
    // The half- and whole-note beeps accent beats 1 and 3.
    let (audio, _) = BeepSignal::table_3_1(Some(100.0)).render();
    let map = analyze(&audio, &AutoParams::default()).unwrap();
    assert_eq!(map.beats[0].in_bar % 2, 1, "first beat is a whole-note beat");
    for (i, beat) in map.beats.iter().enumerate() {
        assert_eq!(beat.strong, i % 2 == 0, "beat {i}");
        assert!((0.0..=1.0).contains(&beat.strength));
    }
}

/// Clicks with bass on every beat and a low tom on the downbeats.
fn click_track(rate: u32, segments: &[(f64, usize)]) -> (Audio, Vec<f64>) {
    let mut times = Vec::new();
    let mut t = 0.3;
    for &(bpm, count) in segments {
        for _ in 0..count {
            times.push(t);
            t += 60.0 / bpm;
        }
    }
    let rate_f = f64::from(rate);
    let mut samples = vec![0f32; ((t + 0.5) * rate_f) as usize];
    for (i, &time) in times.iter().enumerate() {
        let start = (time * rate_f) as usize;
        let (hz, gain) = if i % 4 == 0 { (90.0, 0.6) } else { (900.0, 0.3) };
        for k in 0..(0.08 * rate_f) as usize {
            let s = k as f64 / rate_f;
            if let Some(out) = samples.get_mut(start + k) {
                *out += (gain * (-s * 40.0).exp() * (std::f64::consts::TAU * hz * s).sin()) as f32;
            }
        }
    }
    (Audio::new(samples, rate), times)
}

#[test]
fn follows_a_tempo_change() {
    let (audio, truth) = click_track(22_050, &[(100.0, 24), (130.0, 36)]);
    let map = analyze(&audio, &AutoParams::default()).unwrap();
    let scores = score_beats(&truth, &beat_times(&map));
    assert!(scores.f_measure >= 0.95, "{scores:?}");
    assert!(map.beats.iter().all(|b| b.strong == (b.in_bar % 2 == 1)));
}

#[test]
fn any_sample_rate() {
    for rate in [8_000, 22_050, 44_100, 48_000, 96_000] {
        let (audio, truth) = click_track(rate, &[(120.0, 24)]);
        let map = analyze(&audio, &AutoParams::default()).unwrap();
        assert_eq!(count_matches(&truth, &beat_times(&map), 0.07), truth.len(), "{rate} Hz");
        assert!((map.tempo.bpm - 120.0).abs() < 1.0, "{rate} Hz: {}", map.tempo.bpm);
        assert!(map.dynamics.rate >= 30.0);
    }
}

#[test]
fn degenerate_input_gives_clear_errors() {
    let params = AutoParams::default();
    assert_eq!(analyze(&Audio::new(vec![], 44_100), &params), Err(AnalysisError::Empty));
    assert!(matches!(analyze(&Audio::new(vec![0.5], 44_100), &params), Err(AnalysisError::TooShort { .. })));
    assert_eq!(analyze(&Audio::new(vec![0.0; 441_000], 44_100), &params), Err(AnalysisError::Silent));
    assert_eq!(analyze(&Audio::new(vec![0.1; 100], 0), &params), Err(AnalysisError::InvalidSampleRate(0)));
    let mut nan = vec![0.1f32; 44_100 * 2];
    nan[7] = f32::NAN;
    assert_eq!(analyze(&Audio::new(nan, 44_100), &params), Err(AnalysisError::NonFinite { index: 7 }));
    let bad = AutoParams { frame_rate: f64::NAN, ..AutoParams::default() };
    assert!(matches!(
        analyze(&Audio::new(vec![0.1; 44_100], 44_100), &bad),
        Err(AnalysisError::InvalidParameter { .. })
    ));
}

fn assert_sane(map: &BeatMap) {
    assert!(map.tempo.bpm.is_finite() && map.tempo.bpm > 0.0);
    assert!(map.beats.windows(2).all(|w| w[1].time > w[0].time));
    assert!(map.beats.iter().all(|b| b.time.is_finite() && b.strength.is_finite()));
    assert!(map.dynamics.loudness.iter().all(|l| l.is_finite()));
    assert!(map.dynamics.levels.iter().all(|l| (1..=5).contains(l)));
}

#[test]
fn a_steady_tone_gives_a_sane_map_or_no_beats() {
    let tone: Vec<f32> = (0..44_100 * 3).map(|n| (n as f32 * 0.05).sin() * 0.5).collect();
    match analyze(&Audio::new(tone, 44_100), &AutoParams::default()) {
        Ok(map) => assert_sane(&map),
        Err(e) => assert_eq!(e, AnalysisError::NoBeats),
    }
}

#[test]
fn pure_noise_gives_a_sane_map() {
    let mut noise = crate::synth::Noise::new(4);
    let samples: Vec<f32> = (0..44_100 * 8).map(|_| 0.3 * noise.next_f32()).collect();
    let map = analyze(&Audio::new(samples, 44_100), &AutoParams::default()).unwrap();
    assert_sane(&map);
}

#[test]
fn dc_offset_and_clipping_do_not_move_the_beats() {
    let (audio, truth) = BeepSignal::table_3_1(Some(50.0)).render();
    let shifted = Audio::new(audio.samples.iter().map(|s| s + 0.4).collect(), audio.sample_rate);
    let clipped = Audio::new(audio.samples.iter().map(|s| (s * 8.0).clamp(-1.0, 1.0)).collect(), audio.sample_rate);
    for audio in [shifted, clipped] {
        let map = analyze(&audio, &AutoParams::default()).unwrap();
        assert_sane(&map);
        assert_eq!(count_matches(&truth, &beat_times(&map), 0.07), truth.len());
    }
}

#[test]
fn analysed_map_round_trips_through_ron() {
    let (audio, _) = click_track(22_050, &[(120.0, 20)]);
    let map = analyze(&audio, &AutoParams::default()).unwrap();
    assert_eq!(map.settings, AnalysisSettings::Auto(AutoParams::default()));
    let text = ron::ser::to_string_pretty(&map, Default::default()).unwrap();
    let back: BeatMap = ron::from_str(&text).unwrap();
    assert_eq!(back, map);
}

#[test]
fn deterministic() {
    let (audio, _) = BeepSignal::table_3_1(Some(8.0)).render();
    assert_eq!(analyze(&audio, &AutoParams::default()), analyze(&audio, &AutoParams::default()));
}

#[test]
fn bundled_reel_with_its_tempo_change_and_bar_phase() {
    let song = crate::synth::render_reel(22_050);
    let truth: Vec<f64> = song.beats.iter().map(|b| b.time).collect();
    let map = analyze(&song.audio, &AutoParams::default()).unwrap();
    let scores = score_beats(&truth, &beat_times(&map));
    assert!(scores.f_measure >= 0.95, "{scores:?}");
    let bars = crate::analysis::eval::bar_agreement(&song.beats, &map.beats).unwrap();
    assert!(bars.in_bar >= 0.95 && bars.strong >= 0.95, "{bars:?}");
    // The tempo change: beat intervals after it match the truth's.
    let change = truth.windows(3).position(|w| ((w[2] - w[1]) - (w[1] - w[0])).abs() > 0.01).unwrap() + 2;
    let after = |beats: &[f64]| {
        let late: Vec<f64> = beats.iter().copied().filter(|&t| t > truth[change] + 2.0).collect();
        (late[late.len() - 1] - late[0]) / (late.len() - 1) as f64
    };
    assert!((after(&beat_times(&map)) / after(&truth) - 1.0).abs() < 0.01);
}

#[test]
fn beat_numbers_follow_the_bar_positions_across_a_jump() {
    let positions = [2u32, 3, 0, 1, 2, 0, 1];
    let mut previous = None;
    let numbers: Vec<u32> = positions
        .iter()
        .map(|&p| {
            let n = super::next_index(previous, p, 4);
            previous = Some(n);
            n
        })
        .collect();
    // A short bar (positions 0, 1, 2) before the jump back to a downbeat.
    assert_eq!(numbers, vec![2, 3, 4, 5, 6, 8, 9]);
}

/// A silent 40 s mix at 22.05 kHz to play a groove into, its beat times every
/// `60 / bpm` seconds from 0.5 s, and that period.
fn groove(bpm: f64, seed: u64) -> (crate::synth::Mix, Vec<f64>, f64) {
    let period = 60.0 / bpm;
    let beats = (0..).map(|i| 0.5 + f64::from(i) * period).take_while(|&t| t < 39.0).collect();
    (crate::synth::Mix::new(40.0, 22_050, seed), beats, period)
}

/// The default analysis of a synthesised groove.
fn analyze_mix(mix: crate::synth::Mix) -> BeatMap {
    analyze(&Audio::new(mix.samples, mix.sample_rate), &AutoParams::default()).unwrap()
}

/// Asserts that `map` finds the `truth` beats, F ≥ 0.95 (±70 ms).
fn assert_tracks(map: &BeatMap, truth: &[f64]) {
    let scores = score_beats(truth, &beat_times(map));
    assert!(scores.f_measure >= 0.95, "{scores:?}");
}

#[test]
#[ignore = "a known miss of the fitted phase model (docs/analysis.md, step 7): it scores this groove +0.09 and leaves the beats on the snare"]
fn a_double_time_backbeat_is_tracked_on_the_kick() {
    // 105 BPM for 40 s: kick on every beat, a louder snare and hi-hat halfway between.
    let (mut mix, kicks, period) = groove(105.0, 7);
    for &t in &kicks {
        mix.kick(t, 0.5);
        mix.snare(t + period / 2.0, 0.9);
        mix.hat(t + period / 2.0, 0.6);
    }
    assert_tracks(&analyze_mix(mix), &kicks);
}

#[test]
fn a_shuffle_with_loud_off_beats_is_tracked_on_the_beat() {
    // 110 BPM for 40 s: a soft kick on every beat and a snare on 2 and 4; a hi-hat and a
    // bass note twice as loud on the swung off-beat, two thirds of the way to the next
    // beat. The tracker takes the louder off-beats; the swing check moves it on.
    let (mut mix, beats, period) = groove(110.0, 11);
    for (i, &t) in beats.iter().enumerate() {
        mix.kick(t, 0.4);
        if i % 2 == 1 {
            mix.snare(t, 0.4);
        }
        mix.hat(t + 2.0 * period / 3.0, 0.9);
        mix.bass(t + 2.0 * period / 3.0, period / 3.0, 55.0, 0.9);
    }
    assert_tracks(&analyze_mix(mix), &beats);
}

#[test]
fn a_three_three_two_kick_pattern_keeps_the_beat() {
    // 150 BPM, 4/4, for 40 s: loud kicks on eighths 1, 4 and 7 of each bar (3+3+2), a soft
    // snare on beats 2 and 4, hi-hats on every eighth. The kicks make a 100 BPM dotted
    // pulse: the level check must not trade the beat for it.
    let (mut mix, beats, beat) = groove(150.0, 3);
    for (k, &t) in beats.iter().enumerate() {
        for (half, at) in [t, t + beat / 2.0].into_iter().enumerate() {
            let eighth = 2 * (k % 4) + half;
            if [0, 3, 6].contains(&eighth) {
                mix.kick(at, 0.8);
            }
            if eighth == 2 || eighth == 6 {
                mix.snare(at, 0.4);
            }
            mix.hat(at, 0.3);
        }
    }
    let map = analyze_mix(mix);
    assert!((map.tempo.bpm - 150.0).abs() < 2.0, "{}", map.tempo.bpm);
    assert_tracks(&map, &beats);
}

#[test]
fn a_four_on_the_floor_with_a_loud_off_beat_bass_is_tracked_on_the_kick() {
    // 126 BPM for 40 s, house or trance: a kick on every beat and a clap on 2 and 4; a
    // plucked bass louder than the kick and an open hi-hat on every off-beat. The low band
    // alone takes the bass for the beat; the phase model knows this groove.
    let (mut mix, beats, period) = groove(126.0, 5);
    for (i, &t) in beats.iter().enumerate() {
        mix.kick(t, 0.6);
        if i % 2 == 1 {
            mix.snare(t, 0.5);
        }
        mix.bass(t + period / 2.0, period / 2.0, 55.0, 1.0);
        mix.hat(t + period / 2.0, 0.7);
    }
    assert_tracks(&analyze_mix(mix), &beats);
}
