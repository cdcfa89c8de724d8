//! Bar position and meter from the beats already heard: the low band's onset strength (kick
//! drum and bass, which mark the downbeat most often) at each announced beat, once it has
//! passed, is accumulated by the beat's position modulo 3 and modulo 4 with a fading memory.
//! The meter whose positions differ more wins (triple needs `triple_bias` times the contrast,
//! as in the offline meter), and its strongest position is the downbeat.

use std::collections::VecDeque;

/// Frames of low-band onset kept: enough to look a little around each passed beat.
const RING: usize = 16;
/// Frames on each side of a beat searched for its accent.
const REACH: u64 = 2;

/// The running bar-position estimate.
pub(super) struct Meter {
    low: [f32; RING],
    /// Beats announced whose accent is not measured yet: (frame, index).
    pending: VecDeque<(u64, u64)>,
    triple: [f64; 3],
    quadruple: [f64; 4],
    /// Per-beat fading of the accumulated accents.
    decay: f64,
    triple_bias: f64,
}

impl Meter {
    /// Accents fade to 1/e over `memory_beats` beats.
    pub fn new(memory_beats: f64, triple_bias: f64) -> Self {
        Self {
            low: [0.0; RING],
            pending: VecDeque::new(),
            triple: [0.0; 3],
            quadruple: [0.0; 4],
            decay: (-1.0 / memory_beats.max(1.0)).exp(),
            triple_bias,
        }
    }

    /// Adds frame `frame`'s low-band onset strength; measures the beats it completes.
    pub fn push_frame(&mut self, frame: u64, low: f32) {
        self.low[(frame % RING as u64) as usize] = low;
        while let Some(&(beat, index)) = self.pending.front() {
            if frame < beat + REACH {
                break;
            }
            self.pending.pop_front();
            // A beat older than the ring (announced long ahead) has no accent to measure.
            if frame + 1 >= beat + RING as u64 - REACH {
                continue;
            }
            let accent = (beat.saturating_sub(REACH)..=beat + REACH)
                .map(|k| f64::from(self.low[(k % RING as u64) as usize]))
                .fold(0.0, f64::max);
            self.triple.iter_mut().chain(self.quadruple.iter_mut()).for_each(|a| *a *= self.decay);
            self.triple[(index % 3) as usize] += accent;
            self.quadruple[(index % 4) as usize] += accent;
        }
    }

    /// Queues the beat at `frame` numbered `index` for its accent.
    pub fn add_beat(&mut self, frame: u64, index: u64) {
        self.pending.push_back((frame, index));
    }

    /// Beat `index`'s position in its bar (0 = downbeat) and the beats per bar.
    pub fn position(&self, index: u64) -> (u8, u8) {
        let (t, q) = (contrast(&self.triple), contrast(&self.quadruple));
        let accents: &[f64] = if t > self.triple_bias * q { &self.triple } else { &self.quadruple };
        let size = accents.len() as u64;
        // The strongest position, the first of equals (so with no accents yet beat 0 is a downbeat).
        let downbeat =
            (0..accents.len()).max_by(|&a, &b| accents[a].total_cmp(&accents[b]).then(b.cmp(&a))).unwrap_or(0) as u64;
        (((index + size - downbeat) % size) as u8, size as u8)
    }
}

/// How much the strongest position stands out: its accent over the mean, minus 1.
fn contrast(accents: &[f64]) -> f64 {
    let mean = accents.iter().sum::<f64>() / accents.len() as f64;
    let top = accents.iter().copied().fold(0.0, f64::max);
    if mean > 0.0 { top / mean - 1.0 } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A meter fed beats every 50 frames whose low-band accent is `accent(index)`.
    fn fed(accent: impl Fn(u64) -> f32) -> Meter {
        let mut meter = Meter::new(16.0, 1.3);
        for index in 0..40u64 {
            let beat = 100 + 50 * index;
            meter.add_beat(beat, index);
            for frame in beat.saturating_sub(25)..beat + 25 {
                meter.push_frame(frame, if frame == beat { accent(index) } else { 0.0 });
            }
        }
        meter
    }

    #[test]
    fn a_strong_first_beat_of_four_is_the_downbeat() {
        let meter = fed(|i| if i % 4 == 1 { 3.0 } else { 1.0 });
        assert_eq!(meter.position(41), (0, 4));
        assert_eq!(meter.position(42), (1, 4));
    }

    #[test]
    fn a_strong_first_beat_of_three_gives_triple_meter() {
        let meter = fed(|i| if i % 3 == 2 { 3.0 } else { 1.0 });
        assert_eq!(meter.position(41), (0, 3));
        assert_eq!(meter.position(43), (2, 3));
    }
}
