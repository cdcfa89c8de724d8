//! One-to-one matching of estimated to reference events within a time window.

/// The size of a maximum one-to-one matching between `reference` and `estimated`
/// (both sorted ascending), pairing events at most `window` seconds apart. This is
/// the matching `mir_eval.util.match_events` computes; on a line a greedy sweep
/// that gives each reference the earliest free estimate in reach is optimal.
pub fn count_matches(reference: &[f64], estimated: &[f64], window: f64) -> usize {
    let mut matches = 0;
    let mut next = 0; // first estimate not yet used or passed
    for &r in reference {
        while next < estimated.len() && estimated[next] < r - window {
            next += 1;
        }
        if next < estimated.len() && (estimated[next] - r).abs() <= window {
            matches += 1;
            next += 1;
        }
    }
    matches
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_event_matches_at_most_once() {
        // Two estimates near one reference: one match.
        assert_eq!(count_matches(&[1.0], &[0.98, 1.02], 0.07), 1);
        // One estimate between two references: one match.
        assert_eq!(count_matches(&[1.0, 1.1], &[1.05], 0.07), 1);
        // Window edges are inclusive.
        assert_eq!(count_matches(&[1.0], &[1.0625], 0.0625), 1);
        assert_eq!(count_matches(&[], &[1.0], 0.07), 0);
    }

    #[test]
    fn greedy_sweep_finds_the_maximum_matching() {
        // A naive nearest-neighbour pairing would give 0.95→1.0 and leave 0.9 unmatched.
        assert_eq!(count_matches(&[0.9, 1.0], &[0.95, 1.06], 0.07), 2);
    }
}
