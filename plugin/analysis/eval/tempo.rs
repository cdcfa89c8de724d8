//! Tempo accuracy Acc1/Acc2 (Gouyon et al. 2006), as used in tempo-estimation evaluations.

/// Relative tolerance of Acc1 and Acc2 (±4 %).
pub const TEMPO_TOLERANCE: f64 = 0.04;
/// Acc2 also accepts these multiples of the reference tempo (octave and triple errors).
const ACC2_FACTORS: [f64; 5] = [1.0, 2.0, 0.5, 3.0, 1.0 / 3.0];

/// Whether an estimated tempo is right.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TempoAccuracy {
    /// Within ±4 % of the reference.
    pub acc1: bool,
    /// Within ±4 % of the reference times 1, 2, ½, 3 or ⅓.
    pub acc2: bool,
}

/// Scores `estimated_bpm` against `reference_bpm`.
pub fn tempo_accuracy(reference_bpm: f64, estimated_bpm: f64) -> TempoAccuracy {
    let within = |factor: f64| {
        let target = reference_bpm * factor;
        (estimated_bpm - target).abs() <= TEMPO_TOLERANCE * target
    };
    TempoAccuracy { acc1: within(1.0), acc2: ACC2_FACTORS.iter().any(|&f| within(f)) }
}

/// The reference tempo of annotated beats (sorted seconds): 60 / the median
/// inter-beat interval, robust to tempo changes and single missing beats.
/// `None` with fewer than two beats.
pub fn reference_tempo(beats: &[f64]) -> Option<f64> {
    let mut intervals: Vec<f64> = beats.windows(2).map(|w| w[1] - w[0]).filter(|d| *d > 0.0).collect();
    if intervals.is_empty() {
        return None;
    }
    intervals.sort_by(f64::total_cmp);
    let n = intervals.len();
    let median = if n % 2 == 1 { intervals[n / 2] } else { 0.5 * (intervals[n / 2 - 1] + intervals[n / 2]) };
    Some(60.0 / median)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn acc1_and_acc2() {
        assert_eq!(tempo_accuracy(120.0, 124.7), TempoAccuracy { acc1: true, acc2: true });
        assert_eq!(tempo_accuracy(120.0, 125.0), TempoAccuracy { acc1: false, acc2: false });
        assert_eq!(tempo_accuracy(120.0, 240.0), TempoAccuracy { acc1: false, acc2: true });
        assert_eq!(tempo_accuracy(120.0, 61.0), TempoAccuracy { acc1: false, acc2: true });
        assert_eq!(tempo_accuracy(60.0, 180.0), TempoAccuracy { acc1: false, acc2: true });
        assert_eq!(tempo_accuracy(180.0, 60.0), TempoAccuracy { acc1: false, acc2: true });
        assert_eq!(tempo_accuracy(120.0, 160.0), TempoAccuracy { acc1: false, acc2: false });
    }

    #[test]
    fn reference_tempo_is_the_median_interval() {
        assert_eq!(reference_tempo(&[0.0, 0.5, 1.0, 1.5, 2.5]), Some(120.0));
        assert_eq!(reference_tempo(&[1.0]), None);
    }
}
