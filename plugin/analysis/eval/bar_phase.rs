//! Agreement of estimated bar positions with annotated ones (not a mir_eval
//! metric: the plugin's strong/weak labels and bar phase, scored on the beats the
//! tracker found).

use super::{F_MEASURE_WINDOW, MIN_BEAT_TIME};
use crate::analysis::{Beat, ListedBeat};

/// How often the estimated bar positions agree with the reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarAgreement {
    /// Fraction of matched beats with the same beat-in-bar number.
    pub in_bar: f64,
    /// Fraction of matched beats with the same strong/weak label (strong = odd
    /// position in a four-beat bar, or the downbeat in other meters).
    pub strong: f64,
    /// Reference beats (after the first 5 s) that had an estimate within ±70 ms.
    pub matched: usize,
}

/// Compares bar positions on the reference beats (with a beat-in-bar number, at or
/// after 5 s) that have an estimated beat within the F-measure window. `None` when
/// the reference has no beat-in-bar numbers or nothing matched. `estimated` must be
/// sorted by time.
pub fn bar_agreement(reference: &[ListedBeat], estimated: &[Beat]) -> Option<BarAgreement> {
    let per_bar = reference.iter().filter_map(|b| b.in_bar).max()?;
    let (mut same_position, mut same_label, mut matched) = (0usize, 0usize, 0usize);
    for beat in reference.iter().filter(|b| b.time >= MIN_BEAT_TIME) {
        let Some(position) = beat.in_bar else { continue };
        let next = estimated.partition_point(|e| e.time < beat.time - F_MEASURE_WINDOW);
        let Some(found) = estimated[next..].iter().take_while(|e| e.time <= beat.time + F_MEASURE_WINDOW).next() else {
            continue;
        };
        matched += 1;
        same_position += usize::from(found.in_bar == position);
        let strong = if per_bar == 4 { position % 2 == 1 } else { position == 1 };
        same_label += usize::from(found.strong == strong);
    }
    (matched > 0).then(|| BarAgreement {
        in_bar: same_position as f64 / matched as f64,
        strong: same_label as f64 / matched as f64,
        matched,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_positions_and_labels() {
        let reference: Vec<ListedBeat> =
            (0..16).map(|i| ListedBeat { time: 5.0 + f64::from(i) * 0.5, in_bar: Some((i % 4) as u8 + 1) }).collect();
        // Right beats, bar phase shifted by two: positions all wrong, labels all right.
        let shifted: Vec<Beat> = (0..16).map(|i| Beat::in_meter(5.0 + f64::from(i) * 0.5, 1.0, i + 2, 4)).collect();
        let a = bar_agreement(&reference, &shifted).unwrap();
        assert_eq!((a.in_bar, a.strong, a.matched), (0.0, 1.0, 16));
        // Shifted by one: labels all wrong too.
        let off: Vec<Beat> = (0..16).map(|i| Beat::in_meter(5.0 + f64::from(i) * 0.5, 1.0, i + 1, 4)).collect();
        assert_eq!(bar_agreement(&reference, &off).unwrap().strong, 0.0);
        // No positions in the reference: nothing to compare.
        let bare: Vec<ListedBeat> = reference.iter().map(|b| ListedBeat { in_bar: None, ..*b }).collect();
        assert_eq!(bar_agreement(&bare, &shifted), None);
    }
}
