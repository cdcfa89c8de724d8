//! The thesis's beat selection (§3.2.2, after eq. 3.10): the percentage
//! threshold, the onset rate of recurrence and the IBI rule.
//!
//! Threshold: the thesis keeps "the values in `D_i(t)` that fall within the
//! highest 80–90 % of the signal's amplitude". That is a value above
//! `(1 − threshold) · max_i`: a larger percentage keeps softer onsets (the
//! thesis lowers it, making the test stricter, as the noise grows — 90 % for a
//! clean signal, 35 % at noise 1/2). Read the other way (`threshold · max_i`)
//! a clean signal at 90 % would keep only its loudest beats, not the 31/31 of
//! table 3.1.
//!
//! Recurrence: a frame-time whose smoothed onset passes the threshold in more
//! than one band is an estimated beat.
//!
//! IBI rule: the first estimated beat is a beat; after that, the next estimated
//! beat more than `IBI − error` frame-times after the last beat is the next
//! beat (error = 5 frame-times), with `IBI = 44100 / (bpm / 60) / 256` (eq. 3.11).

use super::onsets::BANDS;

/// A selected beat: its frame-time and how strongly the bands agreed on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SelectedBeat {
    pub frame: usize,
    /// Mean over bands of `D_i(t) / max_i`, 0..=1.
    pub strength: f32,
}

/// Frame-times where more than one band's smoothed onset curve passes its
/// threshold `(1 − threshold) · max`.
pub fn estimated_beats(bands: &[Vec<f32>; BANDS], threshold: f32) -> Vec<usize> {
    let frames = bands[0].len();
    let limits: Vec<f32> =
        bands.iter().map(|band| (1.0 - threshold) * band.iter().copied().fold(0.0f32, f32::max)).collect();
    (0..frames)
        .filter(|&t| {
            let recurrence =
                bands.iter().zip(&limits).filter(|(band, limit)| band[t] > 0.0 && band[t] > **limit).count();
            recurrence > 1
        })
        .collect()
}

/// The IBI rule over the estimated beats (in time order).
pub fn select_beats(estimated: &[usize], ibi_frames: f64, error_frames: f64) -> Vec<usize> {
    let mut beats: Vec<usize> = Vec::new();
    for &t in estimated {
        match beats.last() {
            Some(&last) if ((t - last) as f64) <= ibi_frames - error_frames => {}
            _ => beats.push(t),
        }
    }
    beats
}

/// Each beat's strength from the smoothed band curves.
pub fn with_strength(beats: &[usize], bands: &[Vec<f32>; BANDS]) -> Vec<SelectedBeat> {
    let maxima: Vec<f32> = bands.iter().map(|band| band.iter().copied().fold(0.0f32, f32::max)).collect();
    beats
        .iter()
        .map(|&frame| {
            let sum: f32 =
                bands.iter().zip(&maxima).map(|(band, &max)| if max > 0.0 { band[frame] / max } else { 0.0 }).sum();
            SelectedBeat { frame, strength: (sum / BANDS as f32).clamp(0.0, 1.0) }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bands_with(pulses: &[(usize, f32)], frames: usize, in_bands: usize) -> [Vec<f32>; BANDS] {
        std::array::from_fn(|b| {
            let mut v = vec![0.0; frames];
            if b < in_bands {
                for &(t, a) in pulses {
                    v[t] = a;
                }
            }
            v
        })
    }

    #[test]
    fn threshold_keeps_the_top_percentage_and_needs_two_bands() {
        let bands = bands_with(&[(10, 1.0), (20, 0.5), (30, 0.05)], 40, 2);
        assert_eq!(estimated_beats(&bands, 0.9), vec![10, 20]);
        assert_eq!(estimated_beats(&bands, 0.35), vec![10]);
        assert_eq!(estimated_beats(&bands, 1.0), vec![10, 20, 30]);
        // An onset in a single band is not a beat.
        assert!(estimated_beats(&bands_with(&[(10, 1.0)], 40, 1), 0.9).is_empty());
    }

    #[test]
    fn ibi_rule_skips_onsets_closer_than_ibi_minus_error() {
        // IBI 20, error 5: anything within 15 frame-times of the last beat is skipped.
        let estimated = [3, 4, 5, 12, 19, 21, 30, 37, 60];
        assert_eq!(select_beats(&estimated, 20.0, 5.0), vec![3, 19, 37, 60]);
        assert!(select_beats(&[], 20.0, 5.0).is_empty());
    }

    #[test]
    fn strength_is_the_mean_normalised_onset() {
        let bands = bands_with(&[(10, 1.0), (20, 0.5)], 40, 7);
        let beats = with_strength(&[10, 20, 30], &bands);
        assert_eq!(beats.iter().map(|b| b.strength).collect::<Vec<_>>(), [1.0, 0.5, 0.0]);
    }
}
