//! Metrical level check between duple and triple neighbours. The comb-filtered
//! tempogram with its prior is good at octave decisions but cannot tell a beat
//! from a pulse 3/2 or 2/3 as fast: in 3+3+2 syncopations, hemiolas and 3/4
//! bars the dotted pulse has as much periodicity as the beat. So the tracker
//! also runs near 2/3 and 3/2 of the tempo it followed, and the beat sequence
//! that lands on more onset strength per second wins (a multi-hypothesis
//! choice in the spirit of Dixon 2001's beat agents). Between these levels
//! that total is fair: the faster pulse has 3/2 as many beats, but in duple
//! music every other one of them falls between the subdivisions. The faster
//! hypothesis must catch `MARGIN` times as much to replace the comb's choice.

use super::tempo::Tempogram;
use super::tracker;

/// The two levels tried besides the one tracked: 2/3 and 3/2 of its tempo.
const RATIOS: [f64; 2] = [2.0 / 3.0, 1.5];
/// Local periods allowed around each alternative's period: ±6 %, so the path
/// cannot slide to a 4/3 or 3/4 neighbour.
const SPREAD: f64 = 1.06;
/// How much more onset strength an alternative must land on than the tracked
/// beats.
const MARGIN: f32 = 1.1;

/// The beats of `score` tracked along `local_period`, or along a path near 2/3
/// or 3/2 of their tempo when that one lands on clearly more onset strength.
pub fn best_level(score: &[f32], local_period: &[f32], tempogram: &Tempogram, tightness: f32) -> Vec<usize> {
    let tracked = tracker::track(score, local_period, tightness);
    let Some(period) = median_period(&tracked) else { return tracked };
    let strength = |frames: &[usize]| frames.iter().map(|&f| score[f]).sum::<f32>();
    let (shortest, longest) = tempogram.lag_range();
    let mut best_strength = MARGIN * strength(&tracked);
    let mut best = tracked;
    for ratio in RATIOS {
        let p = period / ratio;
        if p / SPREAD < shortest as f64 || p * SPREAD > longest as f64 {
            continue;
        }
        let frames = track_near(score, tempogram, p, tightness);
        let s = strength(&frames);
        if s > best_strength {
            best_strength = s;
            best = frames;
        }
    }
    best
}

/// The beats of `score` tracked along a tempo path held within `SPREAD` of
/// `period` (frames).
pub(super) fn track_near(score: &[f32], tempogram: &Tempogram, period: f64, tightness: f32) -> Vec<usize> {
    tracker::track(score, &tempogram.local_period_within(period / SPREAD, period * SPREAD), tightness)
}

/// The median beat period over spans of 8 beats, in frames (the tempo most of
/// the song has when it changes).
pub(super) fn median_period(frames: &[usize]) -> Option<f64> {
    let span = 8.min(frames.len().checked_sub(1)?);
    if span == 0 {
        return None;
    }
    let mut periods: Vec<f64> = frames.windows(span + 1).map(|w| (w[span] - w[0]) as f64 / span as f64).collect();
    periods.sort_by(f64::total_cmp);
    periods.get(periods.len() / 2).copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_period_of_even_beats() {
        let beats: Vec<usize> = (0..20).map(|i| i * 30).collect();
        assert_eq!(median_period(&beats), Some(30.0));
        assert_eq!(median_period(&[5]), None);
        assert_eq!(median_period(&[]), None);
    }

    #[test]
    fn a_pulse_followed_at_two_thirds_speed_is_replaced_by_the_beat() {
        // Onsets every 30 frames, but the tracker was told the period is 45.
        let mut score = vec![0f32; 3000];
        for t in (15..3000).step_by(30) {
            score[t] = 1.0;
        }
        let config = crate::analysis::auto::tempo::tests::config();
        let tempogram = crate::analysis::auto::tempo::estimate(&score, &config).tempogram;
        let beats = best_level(&score, &vec![45.0; 3000], &tempogram, 100.0);
        assert_eq!(median_period(&beats), Some(30.0));
        assert!(beats.iter().all(|b| b % 30 == 15), "{beats:?}");
    }
}
