//! Phase slips. The tracker follows the locally strongest onsets, so in a
//! section where the off-beat is louder (an intro of off-beat stabs, a riff
//! pushed ahead of the beat) it drifts off the song's grid over a few beats,
//! and back onto it later. Music at a steady tempo keeps its grid through such
//! sections, so each section between slips is moved back onto the grid of the
//! longest one when the beats land there on a fair share of the onset
//! strength they had.
//!
//! A slip is only taken between two spans of beats that each lie on a straight
//! line, at the same tempo: where a player drifts or rushes, the tempo moves
//! around the place where the phase does, and the tracker is left alone.

use super::phase::moved;

/// Most beats a slip may take: the tracker spreads a phase change over many
/// slightly short or long intervals, which is cheaper than one odd interval.
const WINDOW: usize = 24;
/// Beats on each side of a slip that must lie on a straight line, at one tempo.
const SETTLE: usize = 16;
/// Fewer beats that do after a slip where that span reaches the song's last
/// beat: a section that drifted off just before the end has no `SETTLE` beats
/// after it. Not before a slip: the tracker's first beats are its least
/// settled, and a short span there passed the line test beside a stray beat.
const END_SETTLE: usize = 8;
/// Largest relative difference between the periods before and after a slip.
const STEADY: f64 = 0.02;
/// Largest RMS distance of the beats on each side from a straight line, in
/// beats: the phase must be still there.
const FLAT: f64 = 0.02;
/// Smallest slip, in beats, that moves a section (more where the tempos on the
/// two sides differ).
const MIN_SLIP: f64 = 0.2;
/// Least onset strength a moved section must land on, as a share of what its
/// tracked beats landed on.
const MIN_STRENGTH: f32 = 0.25;

/// `beats` (frames into `score`, the tracker's onset curve) with the sections
/// between phase slips moved onto the grid of the longest section, where they
/// land there on at least `MIN_STRENGTH` of their onset strength.
pub fn align(beats: &[usize], score: &[f32]) -> Vec<usize> {
    let slips = find(beats);
    if slips.is_empty() {
        return beats.to_vec();
    }
    // Sections: the beats before the first slip, between slips, after the last.
    let mut sections = Vec::with_capacity(slips.len() + 1);
    let mut start = 0;
    for s in &slips {
        sections.push(start..s.start + 1);
        start = s.end;
    }
    sections.push(start..beats.len());
    let span = |k: usize| beats[sections[k].end - 1] - beats[sections[k].start];
    let reference = (0..sections.len()).max_by_key(|&k| span(k)).unwrap_or(0);
    // Each section's phase against the reference, in beats.
    let mut phase = vec![0f64; sections.len()];
    for k in (0..reference).rev() {
        phase[k] = wrap(phase[k + 1] - slips[k].beats);
    }
    for k in reference + 1..sections.len() {
        phase[k] = wrap(phase[k - 1] + slips[k - 1].beats);
    }
    let strength = |frames: &[usize]| frames.iter().map(|&f| score.get(f).copied().unwrap_or(0.0)).sum::<f32>();
    let moves: Vec<f64> = sections
        .iter()
        .zip(&phase)
        .map(|(range, &phase)| {
            let section = moved(beats, range.clone(), -phase, score.len());
            let kept = strength(&section) >= MIN_STRENGTH * strength(&beats[range.clone()]);
            if kept { -phase } else { 0.0 }
        })
        .collect();

    let mut out: Vec<usize> = Vec::with_capacity(beats.len() + 8);
    for (k, range) in sections.iter().enumerate() {
        let section = moved(beats, range.clone(), moves[k], score.len());
        if k > 0 {
            if moves[k] == moves[k - 1] {
                // Both sides stay as they are to each other: so do the beats of the slip.
                out.extend(moved(beats, sections[k - 1].end..range.start, moves[k], score.len()));
            } else if let (Some(&last), Some(&first)) = (out.last(), section.first()) {
                fill(&mut out, last, first, slips[k - 1].period);
            }
        }
        for b in section {
            if out.last().is_none_or(|&l| b > l) {
                out.push(b);
            }
        }
    }
    out
}

/// A drift off the grid: the beats `start..=end` take `beats` of a beat more
/// (or, negative, less) than the steady `period` around them gives.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Slip {
    start: usize,
    end: usize,
    beats: f64,
    period: f64,
}

/// The slips of `beats`: windows of `WINDOW` intervals between steady spans
/// of the same tempo that take at least `MIN_SLIP` of a beat more or less than
/// that tempo gives; the largest first where windows overlap.
fn find(beats: &[usize]) -> Vec<Slip> {
    let n = beats.len();
    if n < SETTLE + WINDOW + END_SETTLE + 1 {
        return Vec::new();
    }
    let mut candidates: Vec<Slip> = (SETTLE..n - WINDOW - END_SETTLE)
        .filter_map(|i| {
            // Where the song ends sooner, the span reaching its last beat.
            let last = (i + WINDOW + SETTLE).min(n - 1);
            let (before, after) = (line(&beats[i - SETTLE..=i])?, line(&beats[i + WINDOW..=last])?);
            if (before / after - 1.0).abs() > STEADY {
                return None;
            }
            let period = 0.5 * (before + after);
            let beats = wrap((beats[i + WINDOW] - beats[i]) as f64 / period);
            // A change between the two tempos anywhere in the window would explain up to
            // half the window times their difference: a slip must be larger than that too.
            let explained = 0.5 * WINDOW as f64 * (before / after).ln().abs();
            (beats.abs() >= MIN_SLIP + explained).then_some(Slip { start: i, end: i + WINDOW, beats, period })
        })
        .collect();
    candidates.sort_by(|a, b| b.beats.abs().total_cmp(&a.beats.abs()));
    let mut chosen: Vec<Slip> = Vec::new();
    for c in candidates {
        if chosen.iter().all(|s| s.start.abs_diff(c.start) >= WINDOW + SETTLE) {
            chosen.push(c);
        }
    }
    chosen.sort_by_key(|s| s.start);
    chosen
}

/// The period of `beats` when they lie on a straight line: the slope of the
/// least-squares line through them, if their RMS distance from it is at most
/// `FLAT` of it.
fn line(beats: &[usize]) -> Option<f64> {
    let n = beats.len() as f64;
    let mean_k = (n - 1.0) / 2.0;
    let mean_b = beats.iter().map(|&b| b as f64).sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0f64, 0f64);
    for (k, &b) in beats.iter().enumerate() {
        sxy += (k as f64 - mean_k) * (b as f64 - mean_b);
        sxx += (k as f64 - mean_k).powi(2);
    }
    let slope = sxy / sxx;
    let rms = (beats
        .iter()
        .enumerate()
        .map(|(k, &b)| (b as f64 - mean_b - slope * (k as f64 - mean_k)).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    (slope > 0.0 && rms <= FLAT * slope).then_some(slope)
}

/// `x` wrapped into -0.5..=0.5.
fn wrap(x: f64) -> f64 {
    x - x.round()
}

/// Pushes evenly spaced beats between `last` and `first`, about `period` apart.
fn fill(out: &mut Vec<usize>, last: usize, first: usize, period: f64) {
    if first <= last {
        return;
    }
    let gap = (first - last) as f64;
    let steps = (gap / period).round().max(1.0) as usize;
    out.extend((1..steps).map(|s| last + (gap * s as f64 / steps as f64).round() as usize));
}

#[cfg(test)]
mod tests {
    use super::*;

    const PERIOD: usize = 40;

    /// An onset curve with strokes of `on` on the grid `20 + k * PERIOD` and of
    /// `off` halfway between, `beats` long.
    fn groove(beats: usize, on: f32, off: f32) -> Vec<f32> {
        let mut score = vec![0f32; beats * PERIOD + 40];
        for k in 0..beats {
            score[20 + k * PERIOD] = on;
            score[40 + k * PERIOD] = off;
        }
        score
    }

    /// Beats on the grid, except `from..to`, which drifted onto the off-beat
    /// over the eight beats before `from` and back over the eight after.
    fn tracked(beats: usize, from: usize, to: usize) -> Vec<usize> {
        (0..beats)
            .map(|k| {
                let drift = |edge: usize| (k.saturating_sub(edge - 8)).min(8) as f64 / 8.0;
                let phase = 0.5 * (drift(from) - drift(to + 8));
                20 + k * PERIOD + (phase * PERIOD as f64) as usize
            })
            .collect()
    }

    #[test]
    fn a_section_on_the_off_beat_moves_back_onto_the_grid() {
        let score = groove(200, 1.0, 2.0);
        let beats = tracked(200, 60, 100);
        let aligned = align(&beats, &score);
        let grid: Vec<usize> = (0..200).map(|k| 20 + k * PERIOD).collect();
        assert_eq!(aligned, grid);
    }

    #[test]
    fn a_section_that_drifts_off_just_before_the_end_moves_back() {
        // On the off-beat for the last 12 beats: fewer than SETTLE after the slip.
        let score = groove(200, 1.0, 2.0);
        let beats = tracked(200, 188, usize::MAX / 2);
        let aligned = align(&beats, &score);
        assert_eq!(aligned.len(), 200);
        // The beats of the slip are an even fill, within a frame of the grid.
        assert!(aligned.iter().enumerate().all(|(k, &b)| b.abs_diff(20 + k * PERIOD) <= 1), "{aligned:?}");
    }

    #[test]
    fn a_section_with_nothing_on_the_grid_stays() {
        // Strokes only on the off-beat from beat 50 to 110: the grid there is silent.
        let mut score = groove(200, 1.0, 2.0);
        for k in 50..110 {
            score[20 + k * PERIOD] = 0.0;
        }
        let beats = tracked(200, 60, 100);
        assert_eq!(align(&beats, &score), beats);
    }

    #[test]
    fn steady_beats_and_tempo_changes_are_left_alone() {
        let score = groove(200, 1.0, 0.5);
        let steady: Vec<usize> = (0..150).map(|k| 20 + k * PERIOD).collect();
        assert_eq!(align(&steady, &score), steady);
        // 40 frames a beat, then 36: no phase to restore.
        let change: Vec<usize> = (0..150).map(|k| 20 + k * PERIOD - k.saturating_sub(70) * 4).collect();
        assert_eq!(align(&change, &score), change);
    }

    #[test]
    fn a_small_tempo_step_is_not_a_slip() {
        // 40 frames a beat, then 1.9 % slower: within the steady tolerance, and a
        // window after the step takes a fifth of a beat more than the mean period.
        let beats: Vec<usize> = (0..150)
            .map(|k: usize| (20.0 + 40.0 * k.min(60) as f64 + 40.75 * k.saturating_sub(60) as f64).round() as usize)
            .collect();
        let score = vec![1.0f32; beats[149] + PERIOD];
        assert_eq!(align(&beats, &score), beats);
    }

    #[test]
    fn a_drifting_tempo_is_not_a_slip() {
        // The period swings ±5 % over 40 beats, as a player's might, and the
        // strokes follow it.
        let mut beats = vec![20usize];
        for k in 1..150 {
            let period = PERIOD as f64 * (1.0 + 0.05 * (k as f64 / 40.0 * std::f64::consts::TAU).sin());
            beats.push(beats[k - 1] + period.round() as usize);
        }
        let mut score = vec![0f32; beats[149] + PERIOD];
        for w in beats.windows(2) {
            score[w[0]] = 1.0;
            score[(w[0] + w[1]) / 2] = 0.5;
        }
        assert_eq!(align(&beats, &score), beats);
        // Not even a steady section before and after a drift in the middle.
        let mut bent = (0..150).map(|k| 20 + k * PERIOD).collect::<Vec<_>>();
        for (k, b) in bent.iter_mut().enumerate().skip(40) {
            *b += (k - 40).min(60) * 2;
        }
        assert_eq!(align(&bent, &groove(200, 1.0, 0.5)), bent);
    }

    #[test]
    fn short_lists_are_returned_as_they_are() {
        assert!(align(&[], &[]).is_empty());
        assert_eq!(align(&[10, 50, 90], &[0.0; 100]), vec![10, 50, 90]);
    }
}
