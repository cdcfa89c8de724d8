//! Beat-tracking evaluation, exactly as `mir_eval.beat` defines its metrics
//! (Raffel et al. 2014; continuity after Hainsworth 2004 and Klapuri et al. 2006),
//! plus the tempo accuracies Acc1/Acc2 of Gouyon et al. (2006). Pure functions on
//! beat times in seconds.

mod bar_phase;
mod continuity;
mod f_measure;
mod matching;
mod rank;
mod tempo;

pub use bar_phase::{BarAgreement, bar_agreement};
pub use continuity::{Continuity, continuity};
pub use f_measure::f_measure;
pub use matching::count_matches;
pub use rank::{ranks, spearman};
pub use tempo::{TempoAccuracy, reference_tempo, tempo_accuracy};

/// Beats before this time are ignored, as `mir_eval.beat.trim_beats` does by default.
pub const MIN_BEAT_TIME: f64 = 5.0;
/// The F-measure's hit window, ±seconds (mir_eval's default).
pub const F_MEASURE_WINDOW: f64 = 0.07;

/// The standard scores of one song.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeatScores {
    /// F-measure of the beats matched within ±[`F_MEASURE_WINDOW`] seconds, 0..=1.
    pub f_measure: f64,
    /// Correct metrical level, continuity not required (CMLt).
    pub cml_t: f64,
    /// Any of the allowed metrical levels, continuity not required (AMLt).
    pub aml_t: f64,
    /// Correct metrical level, longest continuous segment (CMLc).
    pub cml_c: f64,
    /// Any allowed metrical level, longest continuous segment (AMLc).
    pub aml_c: f64,
}

/// Scores `estimated` beats against `reference` beats (seconds, any order) after
/// dropping beats before [`MIN_BEAT_TIME`] and non-finite values.
pub fn score_beats(reference: &[f64], estimated: &[f64]) -> BeatScores {
    let reference = trim_beats(reference, MIN_BEAT_TIME);
    let estimated = trim_beats(estimated, MIN_BEAT_TIME);
    let c = continuity(&reference, &estimated);
    BeatScores {
        f_measure: f_measure(&reference, &estimated, F_MEASURE_WINDOW),
        cml_t: c.cml_t,
        aml_t: c.aml_t,
        cml_c: c.cml_c,
        aml_c: c.aml_c,
    }
}

/// The finite beats at or after `min_time`, sorted (mir_eval's `trim_beats`).
pub fn trim_beats(beats: &[f64], min_time: f64) -> Vec<f64> {
    let mut kept: Vec<f64> = beats.iter().copied().filter(|t| t.is_finite() && *t >= min_time).collect();
    kept.sort_by(f64::total_cmp);
    kept
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trimming_drops_early_and_invalid_beats() {
        assert_eq!(trim_beats(&[6.0, 1.0, f64::NAN, 5.0, 4.99], 5.0), vec![5.0, 6.0]);
    }

    #[test]
    fn perfect_tracking_scores_one_everywhere() {
        let truth: Vec<f64> = (0..60).map(|k| f64::from(k) * 0.5).collect();
        let s = score_beats(&truth, &truth);
        assert_eq!(s, BeatScores { f_measure: 1.0, cml_t: 1.0, aml_t: 1.0, cml_c: 1.0, aml_c: 1.0 });
    }

    #[test]
    fn early_beats_do_not_count() {
        // Estimates wrong only in the first 5 s still score perfectly.
        let truth: Vec<f64> = (0..40).map(|k| f64::from(k) * 0.5).collect();
        let mut est = truth.clone();
        for t in est.iter_mut().take(9) {
            *t += 0.2;
        }
        assert_eq!(score_beats(&truth, &est).f_measure, 1.0);
    }
}
