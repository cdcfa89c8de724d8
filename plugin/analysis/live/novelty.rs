//! The onset-strength curve the tracker follows, made causal: the flux minus its trailing
//! moving mean, half-wave rectified and divided by its running RMS (with a floor, so faint
//! noise in a silence is not raised to the level of music).

/// The running normalisation of the flux.
pub(super) struct Novelty {
    /// The last `mean_frames` flux values.
    ring: Vec<f32>,
    pos: usize,
    sum: f64,
    filled: usize,
    /// Per-frame decay of the running mean square.
    decay: f32,
    mean_square: f32,
    floor: f32,
}

impl Novelty {
    /// A curve whose mean is taken over `mean_frames` and whose RMS forgets with a time
    /// constant of `rms_frames`, never dividing by less than `floor`.
    pub fn new(mean_frames: usize, rms_frames: f64, floor: f32) -> Self {
        Self {
            ring: vec![0.0; mean_frames.max(1)],
            pos: 0,
            sum: 0.0,
            filled: 0,
            decay: (-1.0 / rms_frames.max(1.0)).exp() as f32,
            mean_square: 0.0,
            floor,
        }
    }

    /// The normalised onset strength of the next frame, whose flux is `flux`.
    pub fn next(&mut self, flux: f32) -> f32 {
        self.sum += f64::from(flux) - f64::from(self.ring[self.pos]);
        self.ring[self.pos] = flux;
        self.pos = (self.pos + 1) % self.ring.len();
        self.filled = (self.filled + 1).min(self.ring.len());
        let mean = (self.sum / self.filled as f64) as f32;
        let rise = (flux - mean).max(0.0);
        self.mean_square = self.decay * self.mean_square + (1.0 - self.decay) * rise * rise;
        rise / self.mean_square.sqrt().max(self.floor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pulses_come_out_at_a_level_independent_of_their_height() {
        for height in [1.0f32, 30.0] {
            let mut novelty = Novelty::new(100, 300.0, 0.01);
            let out: Vec<f32> = (0..3000).map(|k| novelty.next(if k % 50 == 0 { height } else { 0.0 })).collect();
            let peak = out[2950];
            assert!(out[2951] == 0.0, "between the pulses nothing is left");
            assert!((4.0..10.0).contains(&peak), "height {height}: peak {peak}");
        }
    }

    #[test]
    fn the_floor_keeps_faint_noise_faint() {
        let mut novelty = Novelty::new(100, 300.0, 1.0);
        let out: Vec<f32> = (0..1000).map(|k| novelty.next(if k % 50 == 0 { 0.01 } else { 0.0 })).collect();
        assert!(out.iter().all(|&v| v <= 0.01));
    }
}
