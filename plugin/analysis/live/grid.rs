//! The beat phase: the offline dynamic programming (Ellis 2007, as in `auto::tracker`) run
//! again every fraction of a second on the last few seconds of the onset curve at the current
//! period. The best-scoring beat chain ending in the window's last period gives the last beat,
//! and that beat and the period the grid the next beats are predicted on. Continuity: a window
//! whose beats fall near the off-beat of those already announced does not replace them (the
//! phase check, `phase.rs`, decides between the beat and the off-beat), so the announced beats
//! do not flicker between the two when the off-beat is loud.

use crate::analysis::auto::smooth;

/// Phase jumps of at least this share of a period (to about the off-beat) are not taken.
const OFF_BEAT_ZONE: f64 = 0.4;

/// The grid the next beats are predicted on.
pub(super) struct WindowGrid {
    /// The offline tracker's interval penalty.
    tightness: f32,
    /// Phase differences up to this share of a period count as agreeing.
    tolerance: f64,
    /// A beat of the grid (frame, fractional) and its period (frames).
    grid: Option<(f64, f64)>,
    /// The share of a period added to every window's beats (the phase check's verdicts).
    offset: f64,
    cumulative: Vec<f32>,
}

/// `x` wrapped into `-0.5..0.5`.
fn wrap(x: f64) -> f64 {
    x - x.round()
}

impl WindowGrid {
    pub fn new(tightness: f32, tolerance: f64) -> Self {
        Self { tightness, tolerance, grid: None, offset: 0.0, cumulative: Vec::new() }
    }

    /// Forgets the grid (a silence): the next window decides alone.
    pub fn clear(&mut self) {
        self.grid = None;
    }

    /// Tracks `onset`, whose last value is frame `newest`, at `period` frames. `reference` is
    /// the frame of the last announced beat. Returns the share of a period the beats moved by
    /// when the window's phase differs from it and was taken. Where `fresh` (the tempo has
    /// just changed) the window's phase is taken wherever it falls: the old beats say nothing
    /// about where the new tempo's fall.
    pub fn update(
        &mut self,
        onset: &[f32],
        newest: u64,
        period: f64,
        reference: Option<f64>,
        fresh: bool,
    ) -> Option<f64> {
        if onset.len() < 2 {
            return None;
        }
        let last = self.last_beat(onset, period)?;
        let start = newest as f64 - (onset.len() - 1) as f64;
        let shift = self.offset * period;
        let beat = start + last as f64 + shift;
        let Some(reference) = reference else {
            self.grid = Some((beat, period));
            return None;
        };
        let difference = wrap((beat - reference) / period);
        if difference.abs() <= self.tolerance {
            self.grid = Some((beat, period));
            return None;
        }
        if difference.abs() < OFF_BEAT_ZONE || fresh {
            self.grid = Some((beat, period));
            return Some(difference);
        }
        // About half a period away: whether the beat or the off-beat is the beat is the phase
        // check's to say (a window that follows the loudest onsets jumps to a loud off-beat).
        // The announced phase is kept on the window's timing, half a period from its beats,
        // so that it follows the onsets as the period estimate drifts from the true one.
        self.grid = Some((reference + wrap(difference + 0.5) * period, period));
        None
    }

    /// The window frame of the last beat of the best beat chain through `onset` at `period`:
    /// Ellis's cumulative score (onset strength plus the best predecessor's score less the
    /// interval penalty), its largest value in the last period.
    fn last_beat(&mut self, onset: &[f32], period: f64) -> Option<usize> {
        let score = smooth(onset, period / 32.0);
        let shortest = ((0.5 * period).round() as usize).max(1);
        let longest = (2.0 * period).round() as usize;
        let penalty: Vec<f32> = (shortest..=longest)
            .map(|d| {
                let x = (d as f64 / period).ln();
                self.tightness * (x * x) as f32
            })
            .collect();
        let cumulative = &mut self.cumulative;
        cumulative.clear();
        for (t, &s) in score.iter().enumerate() {
            let mut best = 0f32;
            for (d, p) in (shortest..=longest.min(t)).zip(&penalty) {
                best = best.max(cumulative[t - d] - p);
            }
            cumulative.push(s + best);
        }
        let from = cumulative.len().saturating_sub(period.ceil() as usize);
        let last = (from..cumulative.len()).max_by(|&a, &b| cumulative[a].total_cmp(&cumulative[b]))?;
        (cumulative[last] > 0.0).then_some(last)
    }

    /// The phase check moved the beats by `fraction` of a period: every grid from now on is
    /// that much later.
    pub fn move_by(&mut self, fraction: f64) {
        self.offset = (self.offset + fraction).fract();
        if let Some((beat, period)) = self.grid.as_mut() {
            *beat += fraction * *period;
        }
    }

    /// The first grid beat at or after frame `from`, with the grid's period.
    pub fn next_at_or_after(&self, from: f64) -> Option<(f64, f64)> {
        let (beat, period) = self.grid?;
        let k = ((from - beat) / period - 1e-9).ceil();
        Some((beat + k * period, period))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pulses(period: usize, phase: usize, frames: usize) -> Vec<f32> {
        (0..frames).map(|k| if k % period == phase { 1.0 } else { 0.0 }).collect()
    }

    #[test]
    fn the_next_beat_falls_on_the_pulse_train() {
        let mut grid = WindowGrid::new(800.0, 0.1);
        // Pulses at frames 10, 60, …, 760 of 800 (newest frame 799).
        grid.update(&pulses(50, 10, 800), 799, 50.0, None, false);
        let (next, period) = grid.next_at_or_after(800.0).unwrap();
        assert!((next - 810.0).abs() < 1.5, "{next}");
        assert_eq!(period, 50.0);
    }

    #[test]
    fn the_off_beat_is_left_to_the_phase_check() {
        let mut grid = WindowGrid::new(800.0, 0.1);
        // The last announced beat at frame 760 (phase 10); the window's pulses at phase 35, half
        // a period on: the announced phase is kept.
        assert_eq!(grid.update(&pulses(50, 35, 800), 799, 50.0, Some(760.0), false), None);
        let (next, _) = grid.next_at_or_after(800.0).unwrap();
        assert!((next - 810.0).abs() < 1e-9, "{next}");
        // The window's pulses drift two frames later (the period estimate is a little off):
        // the announced phase follows them, half a period from them.
        assert_eq!(grid.update(&pulses(50, 37, 800), 799, 50.0, Some(760.0), false), None);
        let (next, _) = grid.next_at_or_after(800.0).unwrap();
        assert!((next - 812.0).abs() < 1.5, "{next}");
        // A quarter of a period on (a tempo change, a drift): the window's phase is taken.
        let moved = grid.update(&pulses(50, 22, 800), 799, 50.0, Some(760.0), false).unwrap();
        assert!((moved - 0.24).abs() < 0.03, "{moved}");
        let (next, _) = grid.next_at_or_after(800.0).unwrap();
        assert!((next - 822.0).abs() < 1.5, "{next}");
        // Just after a tempo change the window's phase is taken even half a period away.
        let mut changed = WindowGrid::new(800.0, 0.1);
        let moved = changed.update(&pulses(50, 35, 800), 799, 50.0, Some(760.0), true).unwrap();
        assert!((moved.abs() - 0.5).abs() < 0.03, "{moved}");
        let (next, _) = changed.next_at_or_after(800.0).unwrap();
        assert!((next - 835.0).abs() < 1.5, "{next}");
        // Once the phase check has moved the beats by half a period, every window is read so.
        grid.move_by(0.5);
        assert_eq!(grid.update(&pulses(50, 22, 800), 799, 50.0, Some(847.0), false), None);
        let (next, _) = grid.next_at_or_after(800.0).unwrap();
        assert!((next - 847.0).abs() < 1.5, "{next}");
    }
}
