//! Reproduction of thesis tables 3.1 and 3.3 (new algorithm) on the synthetic
//! beep signals, scored with ±70 ms windows.
//!
//! With the thesis's thresholds this implementation matches both tables at
//! every noise level up to 1/4 (31/31 and 58/58 — the thesis had 57.9/58 at
//! 1/4, one seed losing one beat). At noise 1/2 it finds every beat where the
//! thesis found 12/31 and 18.8/58, and at 1/6 it needs no lowered threshold
//! (the thesis found 5 beats at 90 %): the thesis does not describe its beep
//! waveform, and the beeps of [`crate::synth::BeepSignal`] hold their energy
//! in a few harmonic bins, where white noise spread over the whole spectrum
//! adds little to each band's onset curve. The failure the thesis reports is
//! reproduced when the threshold is too lenient for the noise (see
//! `a_lenient_threshold_fails_in_noise`).

use super::{ThesisParams, analyze};
use crate::synth::BeepSignal;

/// Tolerance for a beat to count as found (mir_eval's ±70 ms).
const TOLERANCE: f64 = 0.07;

/// Table 3.1, new algorithm: (noise divisor, threshold, beats found of 31).
const TABLE_3_1: [(Option<f64>, f32, usize); 9] = [
    (None, 0.9, 31),
    (Some(100.0), 0.9, 31),
    (Some(50.0), 0.9, 31),
    (Some(25.0), 0.9, 31),
    (Some(16.0), 0.9, 31),
    (Some(8.0), 0.9, 31),
    (Some(6.0), 0.72, 31),
    (Some(4.0), 0.45, 31),
    (Some(2.0), 0.35, 12),
];

/// Table 3.3: (noise divisor, threshold, mean beats found of 58 over 10 seeds).
const TABLE_3_3: [(f64, f32, f64); 8] = [
    (100.0, 0.9, 58.0),
    (50.0, 0.9, 58.0),
    (25.0, 0.9, 58.0),
    (16.0, 0.9, 58.0),
    (8.0, 0.9, 58.0),
    (6.0, 0.72, 58.0),
    (4.0, 0.65, 57.9),
    (2.0, 0.25, 18.8),
];

/// How many of `truth` have a detected beat within ±70 ms.
fn found(truth: &[f64], detected: &[f64]) -> usize {
    truth.iter().filter(|&&t| detected.iter().any(|&d| (d - t).abs() <= TOLERANCE)).count()
}

/// Beats found and the tempo, for one signal and threshold.
fn run(signal: &BeepSignal, threshold: f32) -> (usize, f64) {
    let (audio, truth) = signal.render();
    let map = analyze(&audio, &ThesisParams::with_threshold(threshold)).unwrap();
    let detected: Vec<f64> = map.beats.iter().map(|b| b.time).collect();
    (found(&truth, &detected), map.tempo.bpm)
}

#[test]
fn table_3_1_rows_with_the_thesis_thresholds() {
    // The last 90 % row and the two rows with lowered thresholds (all rows: the ignored test).
    for row in [5, 6, 7] {
        let (divisor, threshold, thesis) = TABLE_3_1[row];
        let (n, bpm) = run(&BeepSignal::table_3_1(divisor), threshold);
        assert_eq!(bpm, 82.0);
        assert_eq!(n, thesis, "noise {divisor:?}, threshold {threshold}");
    }
}

#[test]
fn table_3_3_rows_with_the_thesis_thresholds() {
    // One seed, the columns where the thesis changes its threshold.
    for column in [5, 6] {
        let (divisor, threshold, thesis) = TABLE_3_3[column];
        let (n, bpm) = run(&BeepSignal::table_3_3(Some(divisor), 6), threshold);
        assert_eq!(bpm, 153.0);
        assert!(n as f64 >= thesis.floor(), "noise 1/{divisor}, threshold {threshold}: {n}");
    }
}

#[test]
fn a_lenient_threshold_fails_in_noise() {
    // At 100 % every band is "on" wherever it has any onset, so noise alone
    // makes beats and the IBI rule walks off the grid: the failure mode the
    // thesis meets at 90 % and noise 1/6.
    let signal = BeepSignal { beats: 12, length: 10 * 44_100, ..BeepSignal::table_3_1(Some(2.0)) };
    let (lenient, _) = run(&signal, 1.0);
    let (strict, _) = run(&signal, 0.35);
    assert!(lenient < strict / 2, "lenient {lenient}, strict {strict}");
}

#[test]
#[ignore = "the full tables: 89 analyses of 22.7 s (about 10 s in release, minutes in debug)"]
fn full_tables_3_1_and_3_3() {
    for (divisor, threshold, thesis) in TABLE_3_1 {
        let (n, bpm) = run(&BeepSignal::table_3_1(divisor), threshold);
        println!("table 3.1 noise {divisor:?} threshold {threshold}: {n}/31 (thesis {thesis}/31), {bpm} BPM");
        assert!(n >= thesis);
    }
    for (divisor, threshold, thesis) in TABLE_3_3 {
        let counts: Vec<usize> =
            (1..=10).map(|seed| run(&BeepSignal::table_3_3(Some(divisor), seed), threshold).0).collect();
        let mean = counts.iter().sum::<usize>() as f64 / 10.0;
        println!("table 3.3 noise 1/{divisor} threshold {threshold}: mean {mean}/58 (thesis {thesis}/58) {counts:?}");
        assert!(mean >= thesis.floor());
    }
}
