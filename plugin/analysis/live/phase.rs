//! The half-beat phase check of the offline tracker (`auto/phase.rs`), made causal: a tracker
//! that follows the loudest onsets can lock onto the off-beat (a loud snare or hi-hat between
//! the beats). The kick and the bass mostly play on the beat, so at every announced beat,
//! once half a period after it has been heard, the onset strength on the beat and halfway to
//! the next is taken (the strongest value within a sixteenth of a period) in the band below
//! 100 Hz and in the upper spectrum (the mean of the full band's and the bright flux's log
//! ratios), with equal weight, and summed with a fading memory. When the sum says the
//! positions between carry the beat, the tracker moves by half a period.

use std::collections::VecDeque;

/// Frames of the three flux curves kept.
const RING: usize = 256;

/// The on-beat and between-beat sums of one curve.
#[derive(Clone, Copy, Default)]
struct Sums {
    on: f64,
    between: f64,
}

impl Sums {
    fn log_ratio(&self) -> f64 {
        ((self.on + 1e-9) / (self.between + 1e-9)).ln()
    }
}

/// The running phase evidence.
pub(super) struct PhaseCheck {
    /// Per frame: full-band, low-band and bright flux.
    ring: Vec<[f32; 3]>,
    /// Beats announced, not measured yet: (frame, period).
    pending: VecDeque<(u64, f64)>,
    sums: [Sums; 3],
    /// Beats measured since the last move.
    measured: u32,
    decay: f64,
    min_beats: u32,
    margin: f64,
}

impl PhaseCheck {
    /// Evidence fading over `memory_beats`; a move needs `min_beats` beats measured and the
    /// summed log ratio below `-margin`.
    pub fn new(memory_beats: f64, min_beats: u32, margin: f64) -> Self {
        Self {
            ring: vec![[0.0; 3]; RING],
            pending: VecDeque::new(),
            sums: [Sums::default(); 3],
            measured: 0,
            decay: (-1.0 / memory_beats.max(1.0)).exp(),
            min_beats,
            margin,
        }
    }

    /// Queues the beat announced at `frame` with `period` (frames) for measuring.
    pub fn add_beat(&mut self, frame: u64, period: f64) {
        self.pending.push_back((frame, period));
    }

    /// Adds frame `n`'s flux values and measures the beats it completes.
    pub fn push_frame(&mut self, n: u64, full: f32, low: f32, bright: f32) {
        self.ring[(n % RING as u64) as usize] = [full, low, bright];
        while let Some(&(beat, period)) = self.pending.front() {
            let reach = (period / 16.0).round().max(1.0) as u64;
            let between = beat + (period / 2.0).round() as u64;
            if n < between + reach {
                break;
            }
            self.pending.pop_front();
            if n >= beat + RING as u64 - reach {
                continue;
            }
            for (curve, sums) in self.sums.iter_mut().enumerate() {
                let peak = |at: u64| {
                    (at.saturating_sub(reach)..=at + reach)
                        .map(|k| f64::from(self.ring[(k % RING as u64) as usize][curve]))
                        .fold(0.0, f64::max)
                };
                sums.on = self.decay * sums.on + peak(beat);
                sums.between = self.decay * sums.between + peak(between);
            }
            self.measured += 1;
        }
    }

    /// The beats moved by `fraction` of a period: by about half, the on-beat and between-beat
    /// evidence trade places; otherwise it starts afresh.
    pub fn moved(&mut self, fraction: f64) {
        if (fraction.abs() - 0.5).abs() < 0.15 {
            for sums in &mut self.sums {
                std::mem::swap(&mut sums.on, &mut sums.between);
            }
        } else {
            self.sums = [Sums::default(); 3];
            self.measured = 0;
        }
    }

    /// Whether the beats should move by half a period; if so the evidence starts afresh.
    pub fn take_verdict(&mut self) -> bool {
        if self.measured < self.min_beats {
            return false;
        }
        let [full, low, bright] = self.sums.map(|s| s.log_ratio());
        let on_beat = low + 0.5 * (full + bright);
        if on_beat >= -self.margin {
            return false;
        }
        self.sums = [Sums::default(); 3];
        self.measured = 0;
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A check fed 20 beats every 50 frames from frame 100, with the flux `at(frame)`.
    fn fed(at: impl Fn(u64) -> [f32; 3]) -> PhaseCheck {
        let mut check = PhaseCheck::new(16.0, 8, 0.1);
        for beat in 0..20u64 {
            check.add_beat(100 + 50 * beat, 50.0);
        }
        for n in 0..1200u64 {
            let [full, low, bright] = at(n);
            check.push_frame(n, full, low, bright);
        }
        check
    }

    #[test]
    fn a_kick_between_the_beats_moves_them() {
        // Kick and bass halfway (frames 125, 175, …), a hi-hat on the beats and between.
        let mut check = fed(|n| match n % 50 {
            25 => [2.0, 1.0, 1.0],
            0 => [1.0, 0.1, 1.0],
            _ => [0.0; 3],
        });
        assert!(check.take_verdict());
        assert!(!check.take_verdict(), "the evidence starts afresh");
    }

    #[test]
    fn beats_on_the_kick_stay() {
        let mut check = fed(|n| match n % 50 {
            0 => [2.0, 1.0, 1.0],
            25 => [1.0, 0.1, 1.5],
            _ => [0.0; 3],
        });
        assert!(!check.take_verdict());
    }
}
