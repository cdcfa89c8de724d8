//! The beat phase: the offline dynamic programming (Ellis 2007, as in `auto::tracker`) run
//! again every fraction of a second on the last few seconds of the onset curve at the current
//! period. The best-scoring beat chain ending in the window's last period gives the last beat,
//! and that beat and the period the grid the next beats are predicted on. Continuity: a window
//! whose beats fall near the off-beat of those already announced replaces them only when its
//! chain scores clearly more than theirs, so the announced beats do not flicker between the
//! beat and the off-beat.

use crate::analysis::auto::smooth;

/// Phase jumps of at least this share of a period (to about the off-beat) need the margin.
const OFF_BEAT_ZONE: f64 = 0.4;

/// The grid the next beats are predicted on.
pub(super) struct WindowGrid {
    /// The offline tracker's interval penalty.
    tightness: f32,
    /// Phase differences up to this share of a period count as agreeing.
    tolerance: f64,
    /// A phase near the off-beat must score this many times the announced phase's chain.
    margin: f32,
    /// A beat of the grid (frame, fractional) and its period (frames).
    grid: Option<(f64, f64)>,
    /// Half a period added to every window's beats (the half-beat phase check's verdict).
    offset: bool,
    cumulative: Vec<f32>,
}

/// `x` wrapped into `-0.5..0.5`.
fn wrap(x: f64) -> f64 {
    x - x.round()
}

impl WindowGrid {
    pub fn new(tightness: f32, tolerance: f64, margin: f32) -> Self {
        Self { tightness, tolerance, margin, grid: None, offset: false, cumulative: Vec::new() }
    }

    /// Forgets the grid (a silence): the next window decides alone.
    pub fn clear(&mut self) {
        self.grid = None;
    }

    /// Tracks `onset`, whose last value is frame `newest`, at `period` frames. `reference` is
    /// the frame of the last announced beat. Returns the share of a period the beats moved by
    /// when the window's phase differs from it and was taken.
    pub fn update(&mut self, onset: &[f32], newest: u64, period: f64, reference: Option<f64>) -> Option<f64> {
        if onset.len() < 2 {
            return None;
        }
        let last = self.last_beat(onset, period)?;
        let start = newest as f64 - (onset.len() - 1) as f64;
        let shift = if self.offset { 0.5 * period } else { 0.0 };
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
        if difference.abs() < OFF_BEAT_ZONE {
            self.grid = Some((beat, period));
            return Some(difference);
        }
        // The announced phase's chain: its best score near its own last beat in the window.
        let window = self.cumulative.len() as f64;
        let own = reference - shift - start;
        let own = own + ((window - period - own) / period).ceil() * period;
        let reach = (self.tolerance * period).ceil();
        let (lo, hi) = ((own - reach).max(0.0) as usize, ((own + reach) as usize).min(self.cumulative.len() - 1));
        let own_score = self.cumulative[lo.min(hi)..=hi].iter().copied().fold(0f32, f32::max);
        if self.cumulative[last] < self.margin * own_score {
            self.grid = Some((reference, period));
            return None;
        }
        self.grid = Some((beat, period));
        Some(difference)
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

    /// The half-beat check moved the beats: every grid from now on is half a period later.
    pub fn move_half(&mut self) {
        self.offset = !self.offset;
        if let Some((beat, period)) = self.grid.as_mut() {
            *beat += 0.5 * *period;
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
        let mut grid = WindowGrid::new(800.0, 0.1, 1.5);
        // Pulses at frames 10, 60, …, 760 of 800 (newest frame 799).
        grid.update(&pulses(50, 10, 800), 799, 50.0, None);
        let (next, period) = grid.next_at_or_after(800.0).unwrap();
        assert!((next - 810.0).abs() < 1.5, "{next}");
        assert_eq!(period, 50.0);
    }

    #[test]
    fn the_off_beat_must_score_clearly_more() {
        let mut grid = WindowGrid::new(800.0, 0.1, 1.5);
        // The last announced beat at frame 760 (phase 10). The window's pulses at phase 35 are
        // stronger, but not 1.5 times as strong as those at phase 10: the phase is kept.
        let onset: Vec<f32> =
            (0..800).map(|k| [0.0, 1.0, 1.2][usize::from(k % 50 == 10) + 2 * usize::from(k % 50 == 35)]).collect();
        grid.update(&onset, 799, 50.0, Some(760.0));
        let (next, _) = grid.next_at_or_after(800.0).unwrap();
        assert!((next - 810.0).abs() < 1e-9, "{next}");
        // With nothing at phase 10 the window's phase is taken, half a period on.
        let moved = grid.update(&pulses(50, 35, 800), 799, 50.0, Some(760.0)).unwrap();
        assert!((moved.abs() - 0.5).abs() < 0.05, "{moved}");
        let (next, _) = grid.next_at_or_after(800.0).unwrap();
        assert!((next - 835.0).abs() < 1.5, "{next}");
    }
}
