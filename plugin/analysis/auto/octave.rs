//! Tempo octave: whether the tracked beats are the beat or every other beat of
//! it. Fast music (punk, drum & bass, fast swing, trap and dubstep as their
//! producers count them) is often tracked at half its tempo: the tempo prior
//! leans towards 120 BPM, and a pulse at half the tempo is as periodic as the
//! beat. What tells the two apart is where the instruments sit within each
//! tracked beat: a snare or a ride halfway through every one of them, a kick
//! on every beat against one on every other, hi-hats at sixteenths or at
//! eighths. A small model read from the development sets' exact grids
//! (`tools/octave/fit.py`) weighs those templates with the tempo itself; where
//! it says the beats are every other beat, the beats halfway between them are
//! added.

use super::level::median_period;
use super::octave_weights::WEIGHTS;
use super::phase::{BANDS, BINS, PhaseCurves, PhaseEvidence, SHAPE_FLOOR, alternation, song_evidence};

/// Features per band: the onset halfway against the beat and against the quarter
/// beats, and how much the beats and the halfway positions alternate.
const PER_BAND: usize = 4;
/// Features of [`features`]: per band, then the tempo, then a constant 1 (the
/// model's intercept).
pub const FEATURES: usize = BANDS.len() * PER_BAND + 2;
/// Least model score (log odds) that doubles the beats: odds of 2 to 1. Dancing twice
/// as fast as a slow song looks worse than dancing half-time to a fast one, so a
/// doubling must be twice as likely right as wrong (a cost ratio of 2).
pub(crate) const DOUBLE_MARGIN: f64 = std::f64::consts::LN_2;
/// Fewest beats the octave is judged on.
pub(crate) const MIN_BEATS: usize = 16;

/// What says that `beats` (frames of `curves`, `fps` a second) are every other beat
/// (see the module docs).
pub fn features(curves: &PhaseCurves, beats: &[usize], fps: f64) -> [f64; FEATURES] {
    let period = median_period(beats).unwrap_or(fps / 2.0).max(1.0);
    evidence_features(&song_evidence(curves, beats), 60.0 * fps / period)
}

/// What says that the beats `evidence` was gathered on, at `bpm`, are every other beat:
/// the features of [`features`], from the whole song's evidence or from the live
/// tracker's running one.
pub(crate) fn evidence_features(evidence: &PhaseEvidence, bpm: f64) -> [f64; FEATURES] {
    let mut out = [0.0; FEATURES];
    let (halfway, quarter) = (BINS / 2, BINS / 4);
    let log = |v: f64| (v + SHAPE_FLOOR).ln();
    for (b, octaves) in BANDS.iter().enumerate() {
        // The band's templates: the mean of its octaves'.
        let mut band = [[0.0; BINS]; 3];
        for o in octaves.clone() {
            for (sum, template) in band.iter_mut().zip(evidence.templates(o)) {
                sum.iter_mut().zip(template).for_each(|(s, t)| *s += t / octaves.len() as f64);
            }
        }
        let [mean, even, odd] = band;
        let at = b * PER_BAND;
        out[at] = log(mean[halfway]) - log(mean[0]);
        out[at + 1] = log(mean[halfway]) - log(0.5 * (mean[quarter] + mean[halfway + quarter]));
        out[at + 2] = alternation(&even, &odd, 0);
        out[at + 3] = alternation(&even, &odd, halfway);
    }
    out[FEATURES - 2] = (bpm / 120.0).log2();
    out[FEATURES - 1] = 1.0;
    out
}

/// The model's log odds that the beats `evidence` was gathered on, at `bpm`, are every
/// other beat.
pub(crate) fn double_score(evidence: &PhaseEvidence, bpm: f64) -> f64 {
    evidence_features(evidence, bpm).iter().zip(WEIGHTS).map(|(x, w)| x * w).sum()
}

/// Names of [`features`], in order: `mid.halfway`, `mid.quarters`, `mid.beat_alternation`,
/// `mid.halfway_alternation` per band (`low`, `mid`, `high`), then `tempo` and `bias`.
pub fn feature_names() -> Vec<String> {
    let mut names: Vec<String> = ["low", "mid", "high"]
        .iter()
        .flat_map(|band| {
            ["halfway", "quarters", "beat_alternation", "halfway_alternation"].map(|f| format!("{band}.{f}"))
        })
        .collect();
    names.extend(["tempo", "bias"].map(String::from));
    names
}

/// `beats` with a beat added halfway between each two where the model
/// ([`WEIGHTS`]) says they are every other beat, by [`DOUBLE_MARGIN`], and the
/// doubled tempo stays at most `max_bpm`; `None` where they stay as they are.
pub fn doubled(curves: &PhaseCurves, beats: &[usize], fps: f64, max_bpm: f64) -> Option<Vec<usize>> {
    let period = median_period(beats)?;
    if beats.len() < MIN_BEATS || 2.0 * 60.0 * fps / period > max_bpm {
        return None;
    }
    (double_score(&song_evidence(curves, beats), 60.0 * fps / period) > DOUBLE_MARGIN).then(|| {
        let mut out = Vec::with_capacity(2 * beats.len());
        for w in beats.windows(2) {
            out.extend([w[0], (w[0] + w[1]) / 2]);
        }
        out.extend(beats.last());
        out
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::auto::spectrum::OCTAVES;

    /// Frames a second of the test curves.
    const FPS: f64 = 100.0;

    /// Curves of `beats` beats `period` frames apart from frame 20: in the low band a
    /// kick on every beat, in the high band strokes of `halfway` halfway between the
    /// beats (whose body reaches the low band at half their height), of `on` on the
    /// beats and hi-hats of 1 at the quarter beats; the middle band silent.
    fn song(period: usize, beats: usize, halfway: f32, on: f32) -> (PhaseCurves, Vec<usize>) {
        let frames = 20 + period * (beats + 1);
        let beat_frames: Vec<usize> = (0..beats).map(|k| 20 + k * period).collect();
        let mut kick = vec![0f32; frames];
        let mut snare = vec![0f32; frames];
        for &b in &beat_frames {
            kick[b] = 3.0;
            kick[b + period / 2] = halfway / 2.0;
            snare[b] = on;
            snare[b + period / 2] = halfway;
            snare[b + period / 4] = 1.0;
            snare[b + 3 * period / 4] = 1.0;
        }
        let octaves = std::array::from_fn(|o| match o {
            0..3 => kick.clone(),
            3..6 => vec![0.0; frames],
            _ => snare.clone(),
        });
        let full: Vec<f32> = kick.iter().zip(&snare).map(|(k, s)| k.max(*s)).collect();
        (
            PhaseCurves { full: full.clone(), bright: snare, low: kick, octaves, levels: vec![[0.0; OCTAVES]; frames] },
            beat_frames,
        )
    }

    #[test]
    fn every_other_beat_of_a_fast_song_is_doubled() {
        // 95 BPM tracked, a snare halfway through every beat and hi-hats on the quarter
        // beats: a 190 BPM punk beat with its eighths. The snare is loud: at 3 (the kick's
        // height) the model fitted on 2026-12-22 scores 0.54, under the margin.
        let (curves, beats) = song(63, 80, 4.0, 0.3);
        let doubled = doubled(&curves, &beats, FPS, 240.0).expect("doubled");
        assert_eq!(doubled.len(), 2 * beats.len() - 1);
        assert!(doubled.iter().skip(1).step_by(2).all(|&b| (b - 20) % 63 == 31), "{doubled:?}");
    }

    #[test]
    fn the_beat_of_a_song_in_the_middle_of_the_range_stays() {
        // 120 BPM, the snare on every beat, hi-hats on the sixteenths, a quiet stroke halfway.
        let (curves, beats) = song(50, 80, 0.3, 3.0);
        assert_eq!(doubled(&curves, &beats, FPS, 240.0), None);
    }

    #[test]
    fn no_doubling_above_the_fastest_tempo() {
        let (curves, beats) = song(63, 80, 4.0, 0.3);
        assert_eq!(doubled(&curves, &beats, FPS, 180.0), None);
        assert_eq!(doubled(&curves, &beats[..10], FPS, 240.0), None);
    }
}
