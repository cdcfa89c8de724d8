//! Sections at a neighbouring tempo. In a dotted or syncopated passage the
//! tempo path can follow a pulse 4/3, 3/2, 2/3 or 3/4 as fast as the beat for
//! a while (a 120 BPM pulse for 90 s of a 90 BPM song), where that pulse is
//! locally as periodic as the beat. A song mostly keeps its tempo, so such a
//! section is tracked again at the song's main tempo, and keeps its own tempo
//! only where its beats land on `KEEP` times the onset score per second: a
//! real change of tempo does (E3M9's step from 92 to 120 BPM, 1.85 times), a
//! passing pulse does not.

use super::level::{median_period, track_near};
use super::tempo::Tempogram;

/// Smallest and largest ratio of a section's period to the main period, either
/// way, for it to count as a neighbouring tempo (octaves are the level
/// check's business, and onset score per second cannot judge them).
const RATIO: (f64, f64) = (1.15, 1.75);
/// Beats on each side of a beat whose span gives its local period.
const CONTEXT: usize = 4;
/// Fewest beats in a section.
const MIN_BEATS: usize = 8;
/// How much more onset score per second a section's own beats must land on
/// than beats at the main tempo, to keep their tempo.
const KEEP: f32 = 1.5;

/// `tracked` (beat frames of `score`), with the sections that follow a
/// neighbouring tempo tracked again at the main tempo, unless they land on
/// `KEEP` times its onset score per second.
pub fn at_main_tempo(score: &[f32], tracked: Vec<usize>, tempogram: &Tempogram, tightness: f32) -> Vec<usize> {
    let n = tracked.len();
    let Some(period) = median_period(&tracked) else { return tracked };
    let local = |i: usize| {
        let (a, b) = (i.saturating_sub(CONTEXT), (i + CONTEXT).min(n - 1));
        (tracked[b] - tracked[a]) as f64 / (b - a) as f64
    };
    let neighbouring = |i: usize| {
        let r = local(i) / period;
        let r = r.max(1.0 / r);
        (RATIO.0..=RATIO.1).contains(&r)
    };
    let mut spans = Vec::new();
    let mut i = 0;
    while i < n {
        let start = i;
        while i < n && neighbouring(i) {
            i += 1;
        }
        if i - start >= MIN_BEATS {
            spans.push((tracked[start], tracked[i - 1]));
        }
        i = i.max(start + 1);
    }
    if spans.is_empty() {
        return tracked;
    }
    let main = track_near(score, tempogram, period, tightness);
    let mut out = tracked;
    for (from, to) in spans {
        let per_second = |beats: &[usize]| {
            beats.iter().filter(|&&b| (from..=to).contains(&b)).map(|&b| score[b]).sum::<f32>()
                / (to - from).max(1) as f32
        };
        if per_second(&out) >= KEEP * per_second(&main) {
            continue;
        }
        let mut spliced: Vec<usize> = out.iter().copied().filter(|&b| b < from).collect();
        spliced.extend(main.iter().copied().filter(|&b| (from..=to).contains(&b)));
        spliced.extend(out.iter().copied().filter(|&b| b > to));
        // Where the two sequences meet, a beat closer than half a period to the one before goes.
        out = Vec::with_capacity(spliced.len());
        for b in spliced {
            if out.last().is_none_or(|&l| (b - l) as f64 > period / 2.0) {
                out.push(b);
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::auto::tempo;

    /// An onset curve with a stroke every `period` frames in `from..to`.
    fn strokes(score: &mut [f32], from: usize, to: usize, period: usize, height: f32) {
        for t in (from..to).step_by(period) {
            score[t] = height;
        }
    }

    #[test]
    fn a_section_on_a_passing_pulse_goes_back_to_the_song_tempo() {
        // Beats every 40 frames all through; between frames 1220 and 2420 the
        // tracker followed a pulse 4/3 as fast, which only sometimes meets them.
        let mut score = vec![0f32; 4000];
        strokes(&mut score, 20, 4000, 40, 1.0);
        strokes(&mut score, 1220, 2420, 30, 0.6);
        let estimate = tempo::estimate(&score, &tempo::tests::config());
        let grid: Vec<usize> = (20..4000).step_by(40).collect();
        let mut tracked: Vec<usize> = grid.iter().copied().filter(|&b| !(1220..2420).contains(&b)).collect();
        tracked.extend((1220..2420).step_by(30));
        tracked.sort_unstable();
        assert_eq!(at_main_tempo(&score, tracked, &estimate.tempogram, 100.0), grid);
    }

    #[test]
    fn a_real_change_of_tempo_is_kept() {
        // The music itself goes from 40 to 30 frames a beat and back.
        let mut score = vec![0f32; 4000];
        strokes(&mut score, 20, 1220, 40, 1.0);
        strokes(&mut score, 1220, 2420, 30, 1.0);
        strokes(&mut score, 2420, 4000, 40, 1.0);
        let estimate = tempo::estimate(&score, &tempo::tests::config());
        let tracked: Vec<usize> = (0..4000).filter(|&t| score[t] > 0.0).collect();
        assert_eq!(at_main_tempo(&score, tracked.clone(), &estimate.tempogram, 100.0), tracked);
    }

    #[test]
    fn steady_and_short_lists_are_returned_as_they_are() {
        let mut score = vec![0f32; 2000];
        strokes(&mut score, 20, 2000, 40, 1.0);
        let estimate = tempo::estimate(&score, &tempo::tests::config());
        let grid: Vec<usize> = (20..2000).step_by(40).collect();
        assert_eq!(at_main_tempo(&score, grid.clone(), &estimate.tempogram, 100.0), grid);
        assert_eq!(at_main_tempo(&score, vec![20], &estimate.tempogram, 100.0), vec![20]);
        assert!(at_main_tempo(&score, Vec::new(), &estimate.tempogram, 100.0).is_empty());
    }
}
