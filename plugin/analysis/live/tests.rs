//! Acceptance tests of the live tracker on rendered grooves with exactly known beats.

use super::*;
use crate::analysis::eval::{count_matches, score_beats};
use crate::synth::{Mix, render_medley};

const RATE: u32 = 22_050;

/// A drum-and-bass groove: kick on beats 1 and 3, snare on 2 and 4, hi-hat on every eighth,
/// a bass note on every beat. `segments` are (BPM, beats, seconds of silence after them); the
/// first beat falls at 0.5 s. Returns the samples and the beat times.
fn groove(segments: &[(f64, usize, f64)]) -> (Vec<f32>, Vec<f64>) {
    let mut beats = Vec::new();
    let mut t = 0.5;
    let mut plan = Vec::new();
    for &(bpm, count, rest) in segments {
        let period = 60.0 / bpm;
        for k in 0..count {
            plan.push((t, period, k));
            beats.push(t);
            t += period;
        }
        t += rest;
    }
    let mut mix = Mix::new(t + 1.0, RATE, 7);
    for &(at, period, k) in &plan {
        if k % 2 == 0 {
            mix.kick(at, 0.8);
        } else {
            mix.snare(at, 0.6);
        }
        mix.hat(at, 0.25);
        mix.hat(at + period / 2.0, 0.15);
        mix.bass(at, period * 0.8, if k % 4 < 2 { 55.0 } else { 73.4 }, 0.4);
    }
    let peak = mix.samples.iter().fold(0f32, |m, s| m.max(s.abs())).max(1e-9);
    (mix.samples.iter().map(|s| 0.8 * s / peak).collect(), beats)
}

/// Every beat announced when `samples` are pushed in blocks of `block`.
fn track(samples: &[f32], block: usize) -> (Vec<LiveBeat>, LiveTracker) {
    let mut tracker = LiveTracker::new(RATE);
    let mut beats = Vec::new();
    for chunk in samples.chunks(block) {
        tracker.push(chunk, &mut beats);
    }
    (beats, tracker)
}

fn times(beats: &[LiveBeat]) -> Vec<f64> {
    beats.iter().map(|b| b.time).collect()
}

#[test]
fn a_steady_groove_is_tracked_and_every_beat_announced_ahead() {
    let (samples, truth) = groove(&[(120.0, 40, 0.0)]);
    let (beats, tracker) = track(&samples, 512);
    // The music ends with its last beat; the tracker keeps the beat until the silence unlocks it.
    let during: Vec<f64> = times(&beats).into_iter().filter(|&t| t < truth[truth.len() - 1] + 0.25).collect();
    let scores = score_beats(&truth, &during);
    assert!(scores.f_measure > 0.97, "F {}", scores.f_measure);
    let bpm = tracker.tempo().unwrap();
    assert!((bpm - 120.0).abs() < 1.5, "{bpm}");
    for beat in &beats {
        let lead = beat.time - beat.announced_at;
        assert!((0.0..=0.081).contains(&lead), "beat at {} announced {lead} s ahead", beat.time);
        assert!((1..=5).contains(&beat.level));
    }
    // Locked after about two seconds, the index counts the beats.
    assert!(beats[0].time < 3.5, "first beat {}", beats[0].time);
    assert!(beats.windows(2).all(|w| w[1].index == w[0].index + 1 && w[1].time > w[0].time));
}

#[test]
fn the_same_audio_in_any_block_size_gives_the_same_beats() {
    let (samples, _) = groove(&[(132.0, 30, 0.0)]);
    let (small, _) = track(&samples, 64);
    let (medium, _) = track(&samples, 512);
    let (large, _) = track(&samples, 4096);
    assert!(small.len() > 20);
    assert_eq!(small, medium);
    assert_eq!(small, large);
}

/// How many beats after the change at `truth[change]` the tracker needs before every later
/// true beat (up to `truth[end]`) has an announced beat within 70 ms and nothing else is announced.
fn beats_to_follow(truth: &[f64], announced: &[f64], change: usize, end: usize) -> usize {
    (0..end - change)
        .find(|&k| {
            let from = truth[change + k] - 0.03;
            let settled = &truth[change + k..=end];
            let told: Vec<f64> = announced.iter().copied().filter(|&t| t >= from && t < truth[end] + 0.1).collect();
            count_matches(settled, &told, 0.07) == settled.len() && told.len() == settled.len()
        })
        .unwrap_or(end - change)
}

#[test]
fn a_tempo_change_is_followed() {
    // The target is 4 beats; measured with the defaults: 4 (100→130) and 4 (140→110); 5 and 4
    // with a 0.3-s hold, 7 and 7 with the change detector's earlier 2-s memory and 0.8-s hold,
    // 12 and 12 before the detector (a short-memory autocorrelation whose best period, held
    // for a while, replaces the long memory's). The detector needs its 1-s memory to turn
    // over and its 0.2-s hold; the beats then land on the new grid at once.
    for (before, after, within) in [(100.0, 130.0, 4), (140.0, 110.0, 4)] {
        let (samples, truth) = groove(&[(before, 24, 0.0), (after, 40, 0.0)]);
        let (beats, _) = track(&samples, 512);
        let needed = beats_to_follow(&truth, &times(&beats), 24, 63);
        assert!(needed <= within, "{before}→{after} BPM: followed after {needed} beats");
    }
}

#[test]
fn the_beat_comes_back_after_a_break() {
    // 20 beats, 3.3 s of silence (the beat comes back a little over half a beat late), 30 beats.
    let (samples, truth) = groove(&[(120.0, 20, 3.3), (120.0, 30, 0.0)]);
    let (beats, _) = track(&samples, 512);
    let resumed = truth[20];
    // Nothing is announced once the silence has lasted a second.
    let in_silence = beats.iter().filter(|b| b.time > truth[19] + 1.6 && b.time < resumed - 0.1).count();
    assert_eq!(in_silence, 0);
    // Within 3 s of the music coming back every beat is found again (`lock_seconds` is 2).
    let from = resumed + 3.0;
    let settled: Vec<f64> = truth.iter().copied().filter(|&t| t >= from).collect();
    let end = truth[truth.len() - 1] + 0.25;
    let announced: Vec<f64> = times(&beats).into_iter().filter(|&t| t >= from - 0.03 && t < end).collect();
    assert_eq!(count_matches(&settled, &announced, 0.07), settled.len(), "{announced:?}");
    assert_eq!(announced.len(), settled.len());
}

#[test]
fn the_medley_is_tracked() {
    let song = render_medley(5, 40.0, RATE);
    let truth: Vec<f64> = song.beats.iter().map(|b| b.time).collect();
    let (beats, _) = track(&song.audio.samples, 1024);
    let f = score_beats(&truth, &times(&beats)).f_measure;
    assert!(f > 0.8, "F {f}");
}

#[test]
fn beat_at_counts_beats_between_the_announced_ones() {
    let (samples, _) = groove(&[(120.0, 24, 0.0)]);
    let mut tracker = LiveTracker::new(RATE);
    let mut beats = Vec::new();
    let mut first = None;
    for chunk in samples.chunks(256) {
        tracker.push(chunk, &mut beats);
        if first.is_none() && !beats.is_empty() {
            first = Some(tracker.now());
        }
        if first.is_none() {
            assert_eq!(tracker.beat_at(tracker.now()), None);
        }
    }
    let last = beats[beats.len() - 2];
    let at = tracker.beat_at(last.time).unwrap();
    assert!((at - last.index as f64).abs() < 1e-9, "{at}");
    // Monotonic and continuous over the last few beats and beyond.
    let mut t = last.time - 3.0;
    let mut previous = tracker.beat_at(t).unwrap();
    while t < tracker.now() + 1.0 {
        t += 0.01;
        let b = tracker.beat_at(t).unwrap();
        assert!(b >= previous && b - previous < 0.05, "at {t}: {previous} → {b}");
        previous = b;
    }
    tracker.reset();
    assert_eq!(tracker.now(), 0.0);
    assert_eq!(tracker.beat_at(1.0), None);
    assert_eq!(tracker.tempo(), None);
}
