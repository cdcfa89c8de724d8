//! The beat F-measure (`mir_eval.beat.f_measure`).

use super::matching::count_matches;

/// Harmonic mean of precision and recall, counting an estimate as correct when it
/// lies within `window` seconds of a reference beat (each matched once). 0 when
/// either list is empty. Both lists must be sorted.
pub fn f_measure(reference: &[f64], estimated: &[f64], window: f64) -> f64 {
    if reference.is_empty() || estimated.is_empty() {
        return 0.0;
    }
    let matches = count_matches(reference, estimated, window) as f64;
    let precision = matches / estimated.len() as f64;
    let recall = matches / reference.len() as f64;
    if precision + recall == 0.0 { 0.0 } else { 2.0 * precision * recall / (precision + recall) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_computed_cases() {
        let truth = [5.0, 5.5, 6.0, 6.5, 7.0];
        // 4 of 5 found, 1 extra: P = 4/5, R = 4/5.
        let est = [5.01, 5.45, 6.2, 6.52, 6.98];
        assert!((f_measure(&truth, &est, 0.07) - 0.8).abs() < 1e-12);
        // Double tempo: all 5 found among 9 estimates: P = 5/9, R = 1, F = 2·5/9/(14/9) = 10/14.
        let double: Vec<f64> = (0..9).map(|k| 5.0 + f64::from(k) * 0.25).collect();
        assert!((f_measure(&truth, &double, 0.07) - 10.0 / 14.0).abs() < 1e-12);
        // Off-beat: nothing found.
        let off: Vec<f64> = truth.iter().map(|t| t + 0.25).collect();
        assert_eq!(f_measure(&truth, &off, 0.07), 0.0);
        assert_eq!(f_measure(&truth, &[], 0.07), 0.0);
    }
}
