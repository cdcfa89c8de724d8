//! Meter and bar phase from beat-synchronous cues (Goto 2001; Klapuri et al.
//! 2006): bass onsets (kick drum, bass notes) mark the strong beats, and chords
//! change on the downbeat. The meter (3 or 4 beats) is the one whose phases
//! differ most; the position of each beat in the bar is a Viterbi path over bar
//! positions, so a dropped or added beat shifts the labels only for a while.

/// Cost of a jump in the bar position (a dropped or added beat, an odd bar), in
/// units of one beat's standardised evidence: a jump needs sustained evidence,
/// many bars of it, not one loud fill.
const JUMP_COST: f32 = 32.0;
/// Weight of harmonic change against bass accents in a beat's evidence: equal,
/// both being standardised.
const HARMONY_WEIGHT: f32 = 1.0;

/// Beats per bar (3 or 4) from per-beat bass accents. `triple_bias` (> 1) is how
/// much clearer a three-beat pattern must be than a four-beat one to be chosen:
/// four is by far the most common meter.
pub fn beats_per_bar(accents: &[f32], triple_bias: f32) -> u8 {
    if accents.len() < 8 {
        return 4;
    }
    let three = best_phase(accents, 3);
    let four = best_phase(accents, 4);
    if three > 0.0 && three > triple_bias * four.max(0.0) { 3 } else { 4 }
}

/// Position in the bar (0 = downbeat) of every beat. Each beat moves the
/// position on by one, or jumps to any other at `JUMP_COST`. A beat's evidence
/// for a position is its standardised bass accent when the position is strong
/// (1 and 3 in four, the downbeat otherwise) plus, weighted by
/// `HARMONY_WEIGHT`, its standardised harmonic change when the position is the
/// downbeat (chords change on the one).
pub fn bar_positions(accents: &[f32], harmonic_change: &[f32], beats_per_bar: u8) -> Vec<u8> {
    let m = usize::from(beats_per_bar.max(1));
    let n = accents.len();
    if n == 0 {
        return Vec::new();
    }
    let a = standardised(accents);
    let c = standardised(harmonic_change);
    let evidence = |i: usize, k: usize| {
        let accent = a[i];
        let change = c.get(i).copied().unwrap_or(0.0);
        let strong = if m == 4 { k.is_multiple_of(2) } else { k == 0 };
        let harmony = if k == 0 { change } else { 0.0 };
        let bass = if strong { accent } else { 0.0 };
        bass + HARMONY_WEIGHT * harmony
    };
    let argmax =
        |v: &[f32]| v.iter().enumerate().fold((0, f32::NEG_INFINITY), |b, (j, &x)| if x > b.1 { (j, x) } else { b });
    let mut score: Vec<f32> = (0..m).map(|k| evidence(0, k)).collect();
    let mut next = vec![0f32; m];
    let mut back = vec![0u8; n * m];
    for i in 1..n {
        let (jump_from, best) = argmax(&score);
        for (k, slot) in next.iter_mut().enumerate() {
            let on = (k + m - 1) % m;
            let (from, value) =
                if score[on] >= best - JUMP_COST { (on, score[on]) } else { (jump_from, best - JUMP_COST) };
            *slot = value + evidence(i, k);
            back[i * m + k] = from as u8;
        }
        std::mem::swap(&mut score, &mut next);
    }
    let mut k = argmax(&score).0;
    let mut positions = vec![0u8; n];
    for i in (0..n).rev() {
        positions[i] = k as u8;
        k = usize::from(back[i * m + k]);
    }
    positions
}

/// `x` minus its mean, over its standard deviation (zeros when flat).
fn standardised(x: &[f32]) -> Vec<f32> {
    let n = x.len().max(1) as f32;
    let mean = x.iter().sum::<f32>() / n;
    let sd = (x.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / n).sqrt();
    x.iter().map(|v| if sd > 0.0 { (v - mean) / sd } else { 0.0 }).collect()
}

/// Harmonic change at each beat: one minus the cosine similarity of the mean
/// chroma over the beat interval that starts there and the one before it.
pub fn harmonic_change(chroma: &[f32], beats: &[usize]) -> Vec<f32> {
    let frames = chroma.len() / 12;
    let mean = |from: usize, to: usize| {
        let mut c = [0f32; 12];
        for f in from..to.min(frames) {
            for (acc, v) in c.iter_mut().zip(&chroma[f * 12..f * 12 + 12]) {
                *acc += v;
            }
        }
        c
    };
    let cosine = |a: &[f32; 12], b: &[f32; 12]| {
        let dot: f32 = a.iter().zip(b).map(|(x, y)| x * y).sum();
        let norm = (a.iter().map(|x| x * x).sum::<f32>() * b.iter().map(|x| x * x).sum::<f32>()).sqrt();
        if norm > 0.0 { dot / norm } else { 1.0 }
    };
    (0..beats.len())
        .map(|i| {
            if i == 0 || i + 1 >= beats.len() {
                return 0.0;
            }
            1.0 - cosine(&mean(beats[i - 1], beats[i]), &mean(beats[i], beats[i + 1]))
        })
        .collect()
}

/// How far the mean accent of the best phase (0..period) stands above the mean
/// of all beats.
fn best_phase(accents: &[f32], period: usize) -> f32 {
    let mean_all = accents.iter().sum::<f32>() / accents.len().max(1) as f32;
    (0..period)
        .map(|phase| {
            let picked: Vec<f32> = accents.iter().skip(phase).step_by(period).copied().collect();
            picked.iter().sum::<f32>() / picked.len().max(1) as f32 - mean_all
        })
        .fold(f32::NEG_INFINITY, f32::max)
}

/// The strongest value of `curve` within `radius` frames of each beat.
pub fn accents_at(curve: &[f32], beats: &[usize], radius: usize) -> Vec<f32> {
    beats
        .iter()
        .map(|&b| {
            let lo = b.saturating_sub(radius);
            let hi = (b + radius + 1).min(curve.len());
            curve.get(lo..hi).map_or(0.0, |w| w.iter().copied().fold(0.0, f32::max))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Positions 0, 1, 2, ... counted from the beat at list index `downbeat`.
    fn counted_from(downbeat: usize, per_bar: usize, n: usize) -> Vec<u8> {
        (0..n).map(|i| ((i + per_bar - downbeat % per_bar) % per_bar) as u8).collect()
    }

    #[test]
    fn four_four_with_downbeat_on_the_second_beat() {
        // Strong bass on list positions 1 and 3 of each bar, chords change on 1.
        let pattern = [1.0, 3.0, 1.0, 2.0];
        let accents: Vec<f32> = (0..40).map(|i| pattern[i % 4]).collect();
        let change: Vec<f32> = (0..40).map(|i| if i % 4 == 1 { 0.8 } else { 0.1 }).collect();
        assert_eq!(beats_per_bar(&accents, 1.3), 4);
        assert_eq!(bar_positions(&accents, &change, 4), counted_from(1, 4, 40));
    }

    #[test]
    fn three_four() {
        let pattern = [1.0, 1.0, 3.0];
        let accents: Vec<f32> = (0..42).map(|i| pattern[i % 3]).collect();
        assert_eq!(beats_per_bar(&accents, 1.3), 3);
        assert_eq!(bar_positions(&accents, &[], 3), counted_from(2, 3, 42));
    }

    #[test]
    fn chord_changes_pick_the_one_among_the_strong_beats() {
        // Bass equally strong on list positions 0 and 2; chords change on 2.
        let accents: Vec<f32> = (0..40).map(|i| if i % 2 == 0 { 2.0 } else { 1.0 }).collect();
        let change: Vec<f32> = (0..40).map(|i| if i % 4 == 2 { 0.8 } else { 0.1 }).collect();
        assert_eq!(bar_positions(&accents, &change, 4), counted_from(2, 4, 40));
    }

    #[test]
    fn a_dropped_beat_shifts_the_bar_positions_back_into_place() {
        // 100 bars of 3-1-2-1 accents with chords on the one; one beat missing after bar 50.
        let pattern = [3.0, 1.0, 2.0, 1.0];
        let mut accents: Vec<f32> = (0..400).map(|i| pattern[i % 4]).collect();
        let mut change: Vec<f32> = (0..400).map(|i| if i % 4 == 0 { 0.8 } else { 0.1 }).collect();
        accents.remove(201);
        change.remove(201);
        let positions = bar_positions(&accents, &change, 4);
        assert_eq!(&positions[..200], &counted_from(0, 4, 200)[..]);
        // After the gap the list index is one behind the music.
        let expected: Vec<u8> = (201..400).map(|i| (i % 4) as u8).collect();
        assert_eq!(&positions[230..], &expected[30..]);
    }

    #[test]
    fn flat_or_empty_evidence_is_fine() {
        assert!(bar_positions(&[], &[], 4).is_empty());
        assert_eq!(bar_positions(&[1.0; 10], &[0.0; 10], 4).len(), 10);
        assert_eq!(beats_per_bar(&[1.0; 5], 1.3), 4);
    }

    #[test]
    fn harmonic_change_is_high_where_the_chord_changes() {
        // Frames 0..10 pitch class 0, frames 10..20 pitch class 7; beats every 5 frames.
        let mut chroma = vec![0f32; 20 * 12];
        for f in 0..20 {
            chroma[f * 12 + if f < 10 { 0 } else { 7 }] = 1.0;
        }
        let change = harmonic_change(&chroma, &[0, 5, 10, 15, 19]);
        assert_eq!(change, vec![0.0, 0.0, 1.0, 0.0, 0.0]);
    }

    #[test]
    fn accents_take_the_nearby_maximum() {
        let curve = [0.0, 1.0, 0.0, 0.0, 5.0, 0.0];
        assert_eq!(accents_at(&curve, &[0, 4, 5], 1), vec![1.0, 5.0, 5.0]);
    }
}
