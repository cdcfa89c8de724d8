//! When a mapping's moves happen: the moments its musical attribute occurs inside an
//! interval (thesis §4.3), and RANDOM's split of those moments into random-length runs with
//! one move picked per run.

use serde::{Deserialize, Serialize};

use crate::analysis::BeatMap;
use crate::script::MusicAttribute;
use crate::synth::Noise;

/// One moment an attribute occurs. A move starting there takes one beat interval
/// (`start..next`) or, for a two-beat move, two (`start..mid..after`); where the attribute
/// occurs again within those two beats (the weak beats of a 3/4 bar), a two-beat move is
/// danced within the one beat instead, so the next occurrence finds its part free.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Occurrence {
    /// When the attribute occurs, song seconds.
    pub start: f64,
    /// One beat later, song seconds: the end of a one-beat move.
    pub next: f64,
    /// Where a two-beat move turns: one beat later (half a beat when it is danced within one).
    pub mid: f64,
    /// Where a two-beat move ends: two beats later (one when it is danced within one).
    pub after: f64,
}

impl Occurrence {
    fn at(start: f64, next: f64, after: f64) -> Self {
        Self { start, next, mid: next, after }
    }
}

/// The moments `attribute` occurs in `from..to` seconds: strong or weak beats by their
/// labels, or the loudest / softest positions of the dynamics analysis.
pub fn occurrences(attribute: MusicAttribute, beats: &BeatMap, from: f64, to: f64) -> Vec<Occurrence> {
    let inside = |t: f64| t >= from - 1e-9 && t < to - 1e-9;
    let at_beat = |b: f64, start: f64| Occurrence::at(start, beats.seconds_at(b + 1.0), beats.seconds_at(b + 2.0));
    let mut found: Vec<Occurrence> = match attribute {
        MusicAttribute::StrongBeat | MusicAttribute::WeakBeat => {
            let strong = attribute == MusicAttribute::StrongBeat;
            beats
                .beats
                .iter()
                .enumerate()
                .filter(|(_, b)| b.strong == strong && inside(b.time))
                .map(|(k, b)| at_beat(k as f64, b.time))
                .collect()
        }
        MusicAttribute::LoudDynamics | MusicAttribute::SoftDynamics => {
            let positions = if attribute == MusicAttribute::LoudDynamics {
                &beats.dynamics.loudest
            } else {
                &beats.dynamics.softest
            };
            let mut times: Vec<f64> = positions.iter().copied().filter(|&t| t.is_finite() && inside(t)).collect();
            times.sort_by(f64::total_cmp);
            times.into_iter().map(|t| at_beat(beats.beat_at(t), t)).collect()
        }
    };
    for k in 1..found.len() {
        let again = found[k].start;
        let o = &mut found[k - 1];
        if again < o.after - 1e-9 {
            o.after = o.next.min(again);
            o.mid = (o.start + o.after) / 2.0;
        }
    }
    found
}

/// A uniform draw in `0..1` from the project's seeded noise.
fn uniform(noise: &mut Noise) -> f32 {
    (noise.next_f32() + 1.0) * 0.5
}

/// A uniform index in `0..n` (n > 0).
fn index(noise: &mut Noise, n: usize) -> usize {
    ((uniform(noise) * n as f32) as usize).min(n - 1)
}

/// RANDOM (thesis §4.3): `count` occurrences split into as many runs as there are
/// `candidates` (fewer if there are fewer occurrences), each run a random length of at
/// least one occurrence, each given one candidate picked at random (repetition allowed).
/// Returns `(first, end, candidate)`: occurrences `first..end` perform that candidate.
pub fn random_runs(count: usize, candidates: usize, noise: &mut Noise) -> Vec<(usize, usize, usize)> {
    let runs = count.min(candidates);
    if runs == 0 {
        return Vec::new();
    }
    // Cut points: runs − 1 distinct positions among 1..count (a partial Fisher–Yates shuffle).
    let mut pool: Vec<usize> = (1..count).collect();
    for i in 0..runs - 1 {
        let j = i + index(noise, pool.len() - i);
        pool.swap(i, j);
    }
    let mut cuts: Vec<usize> = pool[..runs - 1].to_vec();
    cuts.sort_unstable();
    let bounds: Vec<usize> = std::iter::once(0).chain(cuts).chain(std::iter::once(count)).collect();
    bounds.windows(2).map(|w| (w[0], w[1], index(noise, candidates))).collect()
}

/// One RANDOM run as laid down: which candidate move it performs, from when to when.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RandomPick {
    /// Index of the interval in the plan.
    pub interval: usize,
    /// The attribute of the RANDOM block the run belongs to.
    pub attribute: MusicAttribute,
    /// The run's time span, seconds: from its first occurrence (the interval's start for
    /// the first run) to the next run's first occurrence (the interval's end for the last).
    pub start: f64,
    /// The end of the run's time span, seconds.
    pub end: f64,
    /// Index of the candidate in the mapping's moves, with its name and part.
    pub choice: usize,
    /// The candidate's canonical move name (`HEADBOB`).
    pub name: String,
    /// The scene name of the body part that performs it.
    pub part: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strong_and_weak_beats_and_dynamics_positions() {
        let mut beats = BeatMap::constant_tempo(120.0, 10.0, 0.0, 4);
        let strong = occurrences(MusicAttribute::StrongBeat, &beats, 1.0, 3.0);
        assert_eq!(strong.iter().map(|o| o.start).collect::<Vec<_>>(), [1.0, 2.0]);
        assert_eq!((strong[0].next, strong[0].after), (1.5, 2.0));
        let weak = occurrences(MusicAttribute::WeakBeat, &beats, 1.0, 3.0);
        assert_eq!(weak.iter().map(|o| o.start).collect::<Vec<_>>(), [1.5, 2.5]);
        beats.dynamics.loudest = vec![4.2, 1.1, f64::NAN, 9.9];
        let loud = occurrences(MusicAttribute::LoudDynamics, &beats, 1.0, 5.0);
        assert_eq!(loud.iter().map(|o| o.start).collect::<Vec<_>>(), [1.1, 4.2]);
        assert!((loud[0].next - 1.6).abs() < 1e-9 && (loud[0].after - 2.1).abs() < 1e-9);
        assert!(occurrences(MusicAttribute::SoftDynamics, &beats, 0.0, 10.0).is_empty());
    }

    #[test]
    fn a_two_beat_move_on_weak_beats_that_follow_each_other_is_danced_within_its_beat() {
        // 3/4 at 120 BPM: bar 1 is 0.0 (strong), 0.5 and 1.0 (weak); bar 2 starts at 1.5.
        let waltz = BeatMap::constant_tempo(120.0, 10.0, 0.0, 3);
        let weak = occurrences(MusicAttribute::WeakBeat, &waltz, 0.0, 3.0);
        assert_eq!(weak.iter().map(|o| o.start).collect::<Vec<_>>(), [0.5, 1.0, 2.0, 2.5]);
        // Beat 2 is followed by beat 3: down and back up within the beat.
        assert_eq!((weak[0].mid, weak[0].after, weak[0].next), (0.75, 1.0, 1.0));
        // Beat 3 has two beats before the next weak beat: the usual two-beat span.
        assert_eq!((weak[1].mid, weak[1].after), (1.5, 2.0));
        let strong = occurrences(MusicAttribute::StrongBeat, &waltz, 0.0, 3.0);
        assert_eq!((strong[0].mid, strong[0].after), (0.5, 1.0));
    }

    #[test]
    fn random_runs_cover_every_occurrence_once() {
        for seed in 0..200 {
            let mut noise = Noise::new(seed);
            let runs = random_runs(9, 3, &mut noise);
            assert_eq!(runs.len(), 3);
            assert_eq!(runs[0].0, 0);
            assert_eq!(runs[2].1, 9);
            assert!(runs.windows(2).all(|w| w[0].1 == w[1].0));
            assert!(runs.iter().all(|&(a, b, c)| b > a && c < 3));
        }
        assert_eq!(random_runs(2, 5, &mut Noise::new(1)).len(), 2);
        assert!(random_runs(0, 5, &mut Noise::new(1)).is_empty());
        assert!(random_runs(5, 0, &mut Noise::new(1)).is_empty());
    }
}
