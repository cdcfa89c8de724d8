//! Continuity-based beat accuracy (`mir_eval.beat.continuity`): CMLc, CMLt, AMLc, AMLt.

/// Phase tolerance as a fraction of the reference inter-beat interval (mir_eval's default).
pub const PHASE_THRESHOLD: f64 = 0.175;
/// Period tolerance as a fraction of the reference inter-beat interval (mir_eval's default).
pub const PERIOD_THRESHOLD: f64 = 0.175;

/// The four continuity scores of one song.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Continuity {
    /// Correct metrical level, longest continuous correct segment (CMLc), 0..=1.
    pub cml_c: f64,
    /// Correct metrical level, all correct beats, continuity not required (CMLt), 0..=1.
    pub cml_t: f64,
    /// Any allowed metrical level, longest continuous correct segment (AMLc), 0..=1.
    pub aml_c: f64,
    /// Any allowed metrical level, all correct beats, continuity not required (AMLt), 0..=1.
    pub aml_t: f64,
}

/// Continuity scores of sorted `estimated` beats against sorted `reference` beats,
/// with mir_eval's default thresholds. "Correct metrical level" compares with the
/// reference itself; "allowed metrical levels" takes the best of the reference, its
/// off-beats, double tempo and the two half-tempo phases. Every step follows
/// mir_eval 0.8, including its index wrap-around at the list ends.
pub fn continuity(reference: &[f64], estimated: &[f64]) -> Continuity {
    // Intervals need two beats on each side; mir_eval scores 0 otherwise.
    if reference.len() < 2 || estimated.len() < 2 {
        return Continuity::default();
    }
    let mut best = Continuity::default();
    for (k, variation) in reference_variations(reference).iter().enumerate() {
        let (continuous, total) = accuracy(variation, estimated);
        if k == 0 {
            best.cml_c = continuous;
            best.cml_t = total;
        }
        best.aml_c = best.aml_c.max(continuous);
        best.aml_t = best.aml_t.max(total);
    }
    best
}

/// The reference, off-beat, double tempo, half tempo (odd), half tempo (even).
fn reference_variations(reference: &[f64]) -> [Vec<f64>; 5] {
    // Interpolated beats at twice the metrical level (np.interp over half indices).
    let n = reference.len();
    let mut double = Vec::with_capacity(2 * n);
    for i in 0..n {
        double.push(reference[i]);
        if i + 1 < n {
            double.push(0.5 * (reference[i] + reference[i + 1]));
        }
    }
    let off_beat = double.iter().skip(1).step_by(2).copied().collect();
    let half_odd = reference.iter().step_by(2).copied().collect();
    let half_even = reference.iter().skip(1).step_by(2).copied().collect();
    [reference.to_vec(), off_beat, double, half_odd, half_even]
}

/// (longest continuous run, total correct) as fractions of max(len ref, len est).
fn accuracy(reference: &[f64], estimated: &[f64]) -> (f64, f64) {
    if reference.is_empty() {
        return (0.0, 0.0);
    }
    // Python's negative indexing: [-1] is the last element.
    let at = |list: &[f64], i: isize| list[i.rem_euclid(list.len() as isize) as usize];
    let n = reference.len().max(estimated.len());
    let mut used = vec![false; reference.len()];
    let mut successes = vec![false; n];
    for m in 0..estimated.len() {
        let e = estimated[m];
        let (nearest, min_difference) = reference
            .iter()
            .map(|r| (e - r).abs())
            .enumerate()
            .fold((0, f64::INFINITY), |best, (i, d)| if d < best.1 { (i, d) } else { best });
        if used[nearest] {
            continue;
        }
        let (ni, mi) = (nearest as isize, m as isize);
        let (phase, period) = if m == 0 || nearest == 0 {
            let reference_interval = if nearest + 1 < reference.len() {
                reference[nearest + 1] - reference[nearest]
            } else {
                reference[nearest] - at(reference, ni - 1)
            };
            let estimated_interval = if m + 1 < estimated.len() {
                estimated[m + 1] - estimated[m]
            } else {
                estimated[m] - at(estimated, mi - 1)
            };
            if reference_interval == 0.0 {
                let phase = if min_difference == 0.0 { 1.0 } else { f64::INFINITY };
                let period = if estimated_interval == 0.0 { 0.0 } else { f64::INFINITY };
                (phase, period)
            } else {
                ((min_difference / reference_interval).abs(), (1.0 - estimated_interval / reference_interval).abs())
            }
        } else {
            let reference_interval = reference[nearest] - reference[nearest - 1];
            let estimated_interval = estimated[m] - estimated[m - 1];
            ((min_difference / reference_interval).abs(), (1.0 - estimated_interval / reference_interval).abs())
        };
        if phase < PHASE_THRESHOLD && period < PERIOD_THRESHOLD {
            used[nearest] = true;
            successes[m] = true;
        }
    }
    let mut longest = 0usize;
    let mut run = 0usize;
    for &s in &successes {
        run = if s { run + 1 } else { 0 };
        longest = longest.max(run);
    }
    let total = successes.iter().filter(|&&s| s).count();
    (longest as f64 / n as f64, total as f64 / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid(n: usize, start: f64, step: f64) -> Vec<f64> {
        (0..n).map(|k| start + k as f64 * step).collect()
    }

    #[test]
    fn metrical_level_variants() {
        let truth = grid(20, 5.0, 0.5);
        // Double tempo: wrong for CML, right for AML.
        let c = continuity(&truth, &grid(39, 5.0, 0.25));
        assert_eq!((c.cml_t, c.aml_t, c.aml_c), (0.0, 1.0, 1.0));
        // Off-beat.
        let c = continuity(&truth, &grid(19, 5.25, 0.5));
        assert_eq!((c.cml_t, c.aml_t), (0.0, 1.0));
        // Half tempo, even phase: 10 beats all right, scored out of max(10, 10).
        let c = continuity(&truth, &grid(10, 5.5, 1.0));
        assert_eq!((c.cml_t, c.aml_t), (0.0, 1.0));
    }

    #[test]
    fn a_gap_splits_the_continuous_run() {
        // 20 beats, beat 10 displaced by 0.2 s (beyond 17.5 % of 0.5 s): beats 10 and 11 fail
        // (11 because its interval to the displaced beat is off by 40 %).
        let truth = grid(20, 5.0, 0.5);
        let mut est = truth.clone();
        est[10] += 0.2;
        let c = continuity(&truth, &est);
        assert!((c.cml_t - 18.0 / 20.0).abs() < 1e-12, "{c:?}");
        assert!((c.cml_c - 10.0 / 20.0).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn empty_lists_score_zero() {
        assert_eq!(continuity(&[], &[1.0]), Continuity::default());
        assert_eq!(continuity(&[1.0, 2.0], &[]), Continuity::default());
        assert_eq!(continuity(&[6.0], &[6.0]), Continuity::default());
    }
}
