//! Meter and bar phase from beat-synchronous cues (Goto 2001; Klapuri et al.
//! 2006): bass onsets (kick drum, bass notes) mark the strong beats, and chords
//! change on the downbeat. The meter (3 or 4 beats) is the one whose phases
//! differ most.

/// Meter and the index (into the beat list) of one downbeat.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BarPhase {
    pub beats_per_bar: u8,
    /// Beat `first_downbeat` (and every `beats_per_bar`-th beat from it) is a downbeat.
    pub first_downbeat: usize,
}

/// Chooses meter and bar phase from per-beat bass accents and harmonic change
/// (one value of each per beat). `triple_bias` (> 1) is how much clearer a
/// three-beat pattern must be than a four-beat one to be chosen: four is by far
/// the most common meter. In four, the bass picks the strong beats (1 and 3)
/// and, of those two phases, chords change more often on the one.
pub fn bar_phase(accents: &[f32], harmonic_change: &[f32], triple_bias: f32) -> BarPhase {
    if accents.len() < 8 {
        return BarPhase { beats_per_bar: 4, first_downbeat: 0 };
    }
    let (three, phase3) = best_phase(accents, 3);
    let (four, phase4) = best_phase(accents, 4);
    if three > 0.0 && three > triple_bias * four.max(0.0) {
        BarPhase { beats_per_bar: 3, first_downbeat: phase3 }
    } else {
        let strong = phase4 % 2;
        let change_at = |phase: usize| {
            let picked: Vec<f32> = harmonic_change.iter().skip(phase).step_by(4).copied().collect();
            picked.iter().sum::<f32>() / picked.len().max(1) as f32
        };
        let first_downbeat = if change_at(strong + 2) > change_at(strong) { strong + 2 } else { strong };
        BarPhase { beats_per_bar: 4, first_downbeat }
    }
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

/// The phase (0..period) whose beats have the highest mean accent, and how far
/// that mean stands above the mean of all beats.
fn best_phase(accents: &[f32], period: usize) -> (f32, usize) {
    let mean_all = accents.iter().sum::<f32>() / accents.len().max(1) as f32;
    (0..period)
        .map(|phase| {
            let picked: Vec<f32> = accents.iter().skip(phase).step_by(period).copied().collect();
            (picked.iter().sum::<f32>() / picked.len().max(1) as f32 - mean_all, phase)
        })
        .fold((f32::NEG_INFINITY, 0), |best, x| if x.0 > best.0 { x } else { best })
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

    #[test]
    fn four_four_with_downbeat_on_the_second_beat() {
        let pattern = [1.0, 3.0, 1.0, 2.0];
        let accents: Vec<f32> = (0..40).map(|i| pattern[i % 4]).collect();
        assert_eq!(bar_phase(&accents, &[], 1.3), BarPhase { beats_per_bar: 4, first_downbeat: 1 });
    }

    #[test]
    fn three_four() {
        let pattern = [1.0, 1.0, 3.0];
        let accents: Vec<f32> = (0..42).map(|i| pattern[i % 3]).collect();
        assert_eq!(bar_phase(&accents, &[], 1.3), BarPhase { beats_per_bar: 3, first_downbeat: 2 });
    }

    #[test]
    fn chord_changes_pick_the_one_among_the_strong_beats() {
        // Bass equally strong on list positions 0 and 2; chords change on 2.
        let accents: Vec<f32> = (0..40).map(|i| if i % 2 == 0 { 2.0 } else { 1.0 }).collect();
        let change: Vec<f32> = (0..40).map(|i| if i % 4 == 2 { 0.8 } else { 0.1 }).collect();
        assert_eq!(bar_phase(&accents, &change, 1.3), BarPhase { beats_per_bar: 4, first_downbeat: 2 });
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
