//! Loudness levels as the stream goes: the BS.1770 momentary loudness (K-weighted mean square
//! over the last 400 ms) against the gated integrated loudness of everything heard so far,
//! in steps of `LiveParams::level_step_lu`, 1..=5 (level 3 is the song's loudness so far,
//! as the offline `Dynamics` levels are relative to the whole song's).

/// Loudness below this is silence (BS.1770's absolute gate), LUFS.
pub(super) const ABSOLUTE_GATE_LUFS: f64 = -70.0;
/// Width of a histogram bin of block loudness, LU.
const BIN_LU: f64 = 0.25;
/// Loudest block the histogram holds, LUFS (louder blocks go in its top bin).
const TOP_LUFS: f64 = 10.0;

/// The running loudness.
pub(super) struct Loudness {
    /// The last frames' K-weighted power, for the momentary loudness.
    ring: Vec<f32>,
    pos: usize,
    sum: f64,
    /// Frames between the 100 ms gating blocks, and frames to the next one.
    block_frames: usize,
    until_block: usize,
    /// Per bin of block loudness: the blocks' count and summed mean square.
    counts: Vec<u32>,
    energies: Vec<f64>,
}

impl Loudness {
    /// Momentary loudness over `window_frames` frames, gating blocks every `block_frames`.
    pub fn new(window_frames: usize, block_frames: usize) -> Self {
        let bins = ((TOP_LUFS - ABSOLUTE_GATE_LUFS) / BIN_LU).ceil() as usize;
        Self {
            ring: vec![0.0; window_frames.max(1)],
            pos: 0,
            sum: 0.0,
            block_frames: block_frames.max(1),
            until_block: block_frames.max(1),
            counts: vec![0; bins],
            energies: vec![0.0; bins],
        }
    }

    /// Adds the next frame's K-weighted mean square.
    pub fn push(&mut self, k_power: f32) {
        self.sum += f64::from(k_power) - f64::from(self.ring[self.pos]);
        self.ring[self.pos] = k_power;
        self.pos = (self.pos + 1) % self.ring.len();
        self.until_block -= 1;
        if self.until_block == 0 {
            self.until_block = self.block_frames;
            let mean_square = self.mean_square();
            let l = lufs(mean_square);
            if l > ABSOLUTE_GATE_LUFS {
                let bin = (((l - ABSOLUTE_GATE_LUFS) / BIN_LU) as usize).min(self.counts.len() - 1);
                self.counts[bin] += 1;
                self.energies[bin] += mean_square;
            }
        }
    }

    fn mean_square(&self) -> f64 {
        (self.sum / self.ring.len() as f64).max(0.0)
    }

    /// The momentary loudness, LUFS (at least the absolute gate).
    pub fn momentary(&self) -> f64 {
        lufs(self.mean_square())
    }

    /// The gated integrated loudness of the blocks so far (BS.1770-4: the absolute gate, then
    /// a relative gate 10 LU below their mean), LUFS.
    pub fn integrated(&self) -> f64 {
        let mean_above = |first_bin: usize| {
            let count: u64 = self.counts[first_bin..].iter().map(|&c| u64::from(c)).sum();
            let energy: f64 = self.energies[first_bin..].iter().sum();
            if count == 0 { None } else { Some(lufs(energy / count as f64)) }
        };
        let Some(ungated) = mean_above(0) else { return ABSOLUTE_GATE_LUFS };
        let gate = ((ungated - 10.0 - ABSOLUTE_GATE_LUFS) / BIN_LU).max(0.0) as usize;
        mean_above(gate.min(self.counts.len() - 1)).unwrap_or(ungated)
    }

    /// The level now, 1..=5: 3 at the integrated loudness, one more or less per `step_lu`;
    /// 1 in silence.
    pub fn level(&self, step_lu: f64) -> u8 {
        let now = self.momentary();
        if now <= ABSOLUTE_GATE_LUFS {
            return 1;
        }
        (3.0 + ((now - self.integrated()) / step_lu).round()).clamp(1.0, 5.0) as u8
    }
}

/// BS.1770 loudness of a mean square, floored at the absolute gate.
fn lufs(mean_square: f64) -> f64 {
    if mean_square > 0.0 { (-0.691 + 10.0 * mean_square.log10()).max(ABSOLUTE_GATE_LUFS) } else { ABSOLUTE_GATE_LUFS }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn levels_follow_loudness_against_the_song_so_far() {
        let mut loudness = Loudness::new(40, 10);
        assert_eq!(loudness.level(3.0), 1);
        // 10 s at -20 LUFS: level 3.
        let power = |lufs: f64| 10f64.powf((lufs + 0.691) / 10.0) as f32;
        (0..1000).for_each(|_| loudness.push(power(-20.0)));
        assert!((loudness.integrated() + 20.0).abs() < 0.3, "{}", loudness.integrated());
        assert_eq!(loudness.level(3.0), 3);
        // 1 s at -11 LUFS: 9 LU louder, level 5 (capped); then 1 s at -26: level 1.
        (0..100).for_each(|_| loudness.push(power(-11.0)));
        assert_eq!(loudness.level(3.0), 5);
        (0..100).for_each(|_| loudness.push(power(-26.0)));
        assert_eq!(loudness.level(3.0), 1);
        (0..100).for_each(|_| loudness.push(0.0));
        assert_eq!(loudness.level(3.0), 1);
        assert!(loudness.momentary() <= ABSOLUTE_GATE_LUFS);
    }
}
