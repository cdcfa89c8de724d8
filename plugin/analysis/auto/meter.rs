//! Meter and bar phase from beat-synchronous accents: bars are marked by bass
//! onsets (kick drum, bass notes) on their first beat (a cue of Goto 2001 and
//! Klapuri et al. 2006). The meter (3 or 4 beats) is the one whose phases differ
//! most, and the downbeat is the phase with the strongest bass accents.

/// Meter and the index (into the beat list) of one downbeat.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BarPhase {
    pub beats_per_bar: u8,
    /// Beat `first_downbeat` (and every `beats_per_bar`-th beat from it) is a downbeat.
    pub first_downbeat: usize,
}

/// Chooses meter and bar phase from per-beat bass accents (one value per beat).
/// `triple_bias` (> 1) is how much clearer a three-beat pattern must be than a
/// four-beat one to be chosen: four is by far the most common meter.
pub fn bar_phase(accents: &[f32], triple_bias: f32) -> BarPhase {
    if accents.len() < 8 {
        return BarPhase { beats_per_bar: 4, first_downbeat: 0 };
    }
    let (three, phase3) = best_phase(accents, 3);
    let (four, phase4) = best_phase(accents, 4);
    if three > 0.0 && three > triple_bias * four.max(0.0) {
        BarPhase { beats_per_bar: 3, first_downbeat: phase3 }
    } else {
        BarPhase { beats_per_bar: 4, first_downbeat: phase4 }
    }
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
        assert_eq!(bar_phase(&accents, 1.3), BarPhase { beats_per_bar: 4, first_downbeat: 1 });
    }

    #[test]
    fn three_four() {
        let pattern = [1.0, 1.0, 3.0];
        let accents: Vec<f32> = (0..42).map(|i| pattern[i % 3]).collect();
        assert_eq!(bar_phase(&accents, 1.3), BarPhase { beats_per_bar: 3, first_downbeat: 2 });
    }

    #[test]
    fn accents_take_the_nearby_maximum() {
        let curve = [0.0, 1.0, 0.0, 0.0, 5.0, 0.0];
        assert_eq!(accents_at(&curve, &[0, 4, 5], 1), vec![1.0, 5.0, 5.0]);
    }
}
