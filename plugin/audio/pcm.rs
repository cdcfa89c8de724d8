//! The mono `f32` buffer every analysis algorithm takes.

/// Mono audio samples in -1..=1 at `sample_rate` Hz.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Audio {
    /// One mono sample per frame, in -1..=1.
    pub samples: Vec<f32>,
    /// Frames per second, in Hz.
    pub sample_rate: u32,
}

impl Audio {
    /// Wraps mono `samples` played at `sample_rate` Hz.
    pub fn new(samples: Vec<f32>, sample_rate: u32) -> Self {
        Self { samples, sample_rate }
    }

    /// Length in seconds.
    pub fn duration(&self) -> f64 {
        if self.sample_rate == 0 { 0.0 } else { self.samples.len() as f64 / f64::from(self.sample_rate) }
    }

    /// Mixes interleaved frames of `channels` channels down to mono (the mean of the channels).
    pub fn from_interleaved(interleaved: &[f32], channels: usize, sample_rate: u32) -> Self {
        let channels = channels.max(1);
        let scale = 1.0 / channels as f32;
        let samples = interleaved.chunks_exact(channels).map(|frame| frame.iter().sum::<f32>() * scale).collect();
        Self { samples, sample_rate }
    }
}
