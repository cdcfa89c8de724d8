//! Steady grids. Most music a game plays runs on a sequencer's clock: one
//! tempo from the first beat to the last, and the beat stays on one grid
//! through intros, breakdowns and fills however the onsets fall there. The
//! tracker follows the locally strongest onsets, so in a breakdown of off-beat
//! stabs or a riff of sixteenths it slides a half or a quarter beat off that
//! grid and back again (electronic music does this in a third of its songs).
//!
//! So the tracked beats are compared with the best single grid: its period is
//! first the one at which the most beats fall on one grid of quarter beats (a
//! section a quarter or half off still counts), then the slope of the runs of
//! beats that keep one phase of it for several beats. Where nearly all beats are
//! in such runs, the song is steady: every run moves onto the phase most beats
//! share (modulo half a beat, which the phase check decides), each beat keeping
//! its small distance from it, and the beats between runs (the slides, and gaps
//! the tracker left) are the grid's own. Music whose tempo moves fits no single
//! grid and keeps its tracked beats. Tracker modules whose patterns break off
//! mid-beat do shift their beat, and lose it here; music from a sequencer or a
//! band does not (docs/analysis.md).

use std::f64::consts::TAU;

/// Fewest beats a steady grid is fitted to.
const MIN_BEATS: usize = 32;
/// Periods searched, as a fraction of the median interval either way.
const SEARCH: f64 = 0.02;
/// Step of the period search, as a fraction of the median interval.
const STEP: f64 = 1e-4;
/// Phases per beat of the grid the period is fitted to: sections a quarter or a
/// half beat off still count towards it.
const PHASES: f64 = 4.0;
/// Largest distance of a beat from its run's phase, in beats: 28 ms at 130 BPM.
const TOLERANCE: f64 = 0.06;
/// Fewest beats in a run.
const MIN_RUN: usize = 8;
/// Smallest share of the beats in runs for the song to count as steady.
/// Steady songs measure 0.84 to 1.00 (slides between sections are off it),
/// songs with a ritardando or a tempo step below (docs/analysis.md).
const MIN_COVERAGE: f64 = 0.85;

/// `beats` (frames, rising) moved onto one steady grid where they fit it, `None`
/// where they do not (see the module docs). Beats before the first and after the
/// last run on the grid are kept as tracked; none falls at or after frame `frames`.
pub fn steady(beats: &[usize], frames: usize) -> Option<Vec<usize>> {
    if beats.len() < MIN_BEATS {
        return None;
    }
    let origin = beats[0] as f64;
    // Each beat's place on the grid, in beats from the first.
    let places = |period: f64| -> Vec<f64> { beats.iter().map(|&b| (b as f64 - origin) / period).collect() };
    // The period that puts the most beats on a grid of quarter beats finds the runs,
    // but leans towards putting sections a quarter apart; the runs' own slope does not.
    let period = run_period(beats, &runs(&places(best_period(beats)?)))?;
    let at = places(period);
    let runs = runs(&at);
    let covered: usize = runs.iter().map(|r| r.beats.len()).sum();
    if (covered as f64) < MIN_COVERAGE * beats.len() as f64 {
        return None;
    }
    let phase = main_phase(&runs);
    // Every beat of a run names the beat of the main phase its run belongs to and
    // keeps its distance from its run's phase; the first to name a beat wins.
    let mut named: Vec<(i64, f64)> = Vec::with_capacity(covered);
    for run in &runs {
        let shift = wrap(run.offset - phase);
        let shift = if shift.abs() <= TOLERANCE { 0.0 } else { shift };
        for &a in &at[run.beats.clone()] {
            let beat = (a - phase - shift).round();
            named.push((beat as i64, a - phase - shift - beat));
        }
    }
    named.dedup_by_key(|(beat, _)| *beat);
    let (first, last) = (named.first()?.0, named.last()?.0);
    let time = |beat: i64, distance: f64| origin + (phase + beat as f64 + distance) * period;

    let mut out: Vec<usize> = beats.iter().copied().filter(|&b| (b as f64) < time(first, 0.0) - period / 2.0).collect();
    let mut named = named.into_iter().peekable();
    for beat in first..=last {
        let distance = match named.peek() {
            Some(&(b, d)) if b == beat => {
                named.next();
                d
            }
            _ => 0.0,
        };
        let frame = time(beat, distance).round().max(0.0) as usize;
        if frame < frames && out.last().is_none_or(|&l| frame > l) {
            out.push(frame);
        }
    }
    let end = (time(last, 0.0) + period / 2.0).max(out.last().map_or(0.0, |&l| l as f64));
    out.extend(beats.iter().copied().filter(|&b| b as f64 > end));
    Some(out)
}

/// The period (frames) of the least-squares lines through the beats of each run,
/// one slope for all of them.
fn run_period(beats: &[usize], runs: &[Run]) -> Option<f64> {
    let (mut sxy, mut sxx) = (0f64, 0f64);
    for run in runs {
        let frames = &beats[run.beats.clone()];
        let n = frames.len() as f64;
        let mean_k = (n - 1.0) / 2.0;
        let mean_b = frames.iter().map(|&b| b as f64).sum::<f64>() / n;
        for (k, &b) in frames.iter().enumerate() {
            sxy += (k as f64 - mean_k) * (b as f64 - mean_b);
            sxx += (k as f64 - mean_k).powi(2);
        }
    }
    (sxx > 0.0 && sxy > 0.0).then(|| sxy / sxx)
}

/// Beats in a row, one beat apart on the grid, at one phase of it.
struct Run {
    beats: std::ops::Range<usize>,
    /// The run's phase on the grid, beats (-0.5..=0.5).
    offset: f64,
}

/// The runs of beats at the grid's tempo: at least [`MIN_RUN`] beats in a row, each
/// a whole beat after the one before and within [`TOLERANCE`] of the first one's
/// phase. A tempo change, however slow, breaks the phase away within a few beats.
fn runs(at: &[f64]) -> Vec<Run> {
    let mut out = Vec::new();
    let mut start = 0;
    for k in 1..=at.len() {
        let continues =
            k < at.len() && (at[k] - at[k - 1]).round() == 1.0 && wrap(at[k] - at[start]).abs() <= TOLERANCE;
        if !continues {
            if k - start >= MIN_RUN {
                let (sin, cos) =
                    at[start..k].iter().fold((0.0, 0.0), |(s, c), &a| (s + (TAU * a).sin(), c + (TAU * a).cos()));
                out.push(Run { beats: start..k, offset: sin.atan2(cos) / TAU });
            }
            start = k;
        }
    }
    out
}

/// The phase (beats) most beats of the runs share: first the pair of phases half a
/// beat apart that the most runs' beats fall on (the phase check decides between
/// them), then the one of the pair more of them do.
fn main_phase(runs: &[Run]) -> f64 {
    let near = |a: f64, b: f64| wrap(a - b).abs() <= TOLERANCE;
    let beats_at = |phase: f64| runs.iter().filter(|r| near(r.offset, phase)).map(|r| r.beats.len()).sum::<usize>();
    let pair = |phase: f64| beats_at(phase) + beats_at(phase + 0.5);
    let best = runs.iter().map(|r| r.offset).max_by_key(|&p| pair(p)).unwrap_or(0.0);
    if beats_at(best) >= beats_at(best + 0.5) { best } else { wrap(best + 0.5) }
}

/// `x` wrapped into -0.5..=0.5.
fn wrap(x: f64) -> f64 {
    x - x.round()
}

/// The period (frames) at which the most beats fall on one grid of
/// [`PHASES`] phases per beat, within [`SEARCH`] of the median interval.
fn best_period(beats: &[usize]) -> Option<f64> {
    let mut intervals: Vec<usize> = beats.windows(2).map(|w| w[1] - w[0]).collect();
    intervals.sort_unstable();
    let median = *intervals.get(intervals.len() / 2)? as f64;
    if median <= 0.0 {
        return None;
    }
    let origin = beats[0] as f64;
    let steps = (SEARCH / STEP).round() as i64;
    let concentration = |period: f64| {
        let (re, im) = beats.iter().fold((0.0, 0.0), |(re, im), &b| {
            let angle = TAU * PHASES * (b as f64 - origin) / period;
            (re + angle.cos(), im + angle.sin())
        });
        (re * re + im * im).sqrt()
    };
    let scores: Vec<f64> = (-steps..=steps).map(|s| concentration(median * (1.0 + s as f64 * STEP))).collect();
    let best = (0..scores.len()).max_by(|&a, &b| scores[a].total_cmp(&scores[b]))?;
    // Parabolic interpolation between the neighbouring steps.
    let shift = match (best.checked_sub(1).map(|i| scores[i]), scores.get(best + 1)) {
        (Some(a), Some(&c)) => {
            let denom = a - 2.0 * scores[best] + c;
            if denom.abs() > 1e-12 { (0.5 * (a - c) / denom).clamp(-0.5, 0.5) } else { 0.0 }
        }
        _ => 0.0,
    };
    Some(median * (1.0 + ((best as i64 - steps) as f64 + shift) * STEP))
}

#[cfg(test)]
mod tests {
    use super::*;

    const PERIOD: f64 = 46.3;
    /// Frames of the songs: longer than any of them.
    const FRAMES: usize = 20_000;

    /// Beats on the grid `20 + k * PERIOD`, the beats `from..to` moved by `shift` beats,
    /// with `slide` beats on each side gliding there.
    fn tracked(beats: usize, from: usize, to: usize, shift: f64, slide: usize) -> Vec<usize> {
        (0..beats)
            .map(|k| {
                let up = (k as f64 - (from - slide) as f64).clamp(0.0, slide as f64) / slide as f64;
                let down = (k as f64 - to as f64).clamp(0.0, slide as f64) / slide as f64;
                (20.0 + (k as f64 + shift * (up - down)) * PERIOD).round() as usize
            })
            .collect()
    }

    fn grid(beats: usize) -> Vec<usize> {
        (0..beats).map(|k| (20.0 + k as f64 * PERIOD).round() as usize).collect()
    }

    /// Every beat within `TOLERANCE` of where it should be: a beat at the edge of a
    /// section keeps its distance from the grid, as every beat on it does.
    fn assert_near(got: &[usize], want: &[usize]) {
        assert_eq!(got.len(), want.len(), "{got:?}");
        let tolerance = (TOLERANCE * PERIOD).ceil() as usize;
        assert!(got.iter().zip(want).all(|(g, w)| g.abs_diff(*w) <= tolerance), "{got:?}");
    }

    #[test]
    fn sections_a_half_or_a_quarter_beat_off_move_back_onto_the_grid() {
        for shift in [0.5, -0.5, 0.25, -0.25, 0.27] {
            let beats = tracked(200, 60, 100, shift, 6);
            assert_near(&steady(&beats, FRAMES).expect("steady"), &grid(200));
        }
    }

    #[test]
    fn a_gap_the_tracker_left_is_filled_with_the_grid() {
        let mut beats = grid(120);
        beats.drain(50..60);
        assert_near(&steady(&beats, FRAMES).expect("steady"), &grid(120));
    }

    #[test]
    fn no_beat_falls_after_the_song() {
        // The last 40 beats on the off-beat, the song ending just after the last:
        // moved onto the grid, one of them could land after the end.
        for shift in [0.5, -0.5] {
            let beats = tracked(100, 60, 1000, shift, 6);
            let end = beats[99] + 3;
            let moved = steady(&beats, end).expect("steady");
            assert!(moved.iter().all(|&b| b < end), "{moved:?}");
            assert!(moved.len() >= 99, "{moved:?}");
        }
    }

    #[test]
    fn beats_already_on_the_grid_stay_where_they_are() {
        // Each keeps its own small distance from the grid.
        let beats: Vec<usize> = grid(150).iter().enumerate().map(|(k, &b)| b + [0, 1, 2, 1][k % 4]).collect();
        assert_eq!(steady(&beats, FRAMES).expect("steady"), beats);
    }

    #[test]
    fn a_tempo_change_is_not_steady() {
        // 30 beats slowing down by a third at the end of 100 (a ritardando).
        let mut beats = grid(70);
        let mut t = *beats.last().unwrap() as f64;
        for k in 0..30 {
            t += PERIOD * (1.0 + k as f64 / 90.0);
            beats.push(t.round() as usize);
        }
        assert_eq!(steady(&beats, FRAMES), None);
        // A step from 46.3 to 40 frames a beat halfway.
        let step: Vec<usize> =
            (0..120usize).map(|k| 20 + (k.min(60) as f64 * PERIOD) as usize + k.saturating_sub(60) * 40).collect();
        assert_eq!(steady(&step, FRAMES), None);
        // Too few beats to tell.
        assert_eq!(steady(&grid(20), FRAMES), None);
    }
}
