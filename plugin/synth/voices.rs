//! The instruments of the procedural band: each adds one note into a mono buffer.

use std::f32::consts::TAU;

use super::Noise;

/// A mono buffer being rendered.
pub struct Mix {
    /// The notes added so far, summed (not clipped: the caller normalises).
    pub samples: Vec<f32>,
    /// Samples per second, Hz.
    pub sample_rate: u32,
    noise: Noise,
}

impl Mix {
    /// A silent buffer of `seconds` (rounded up to whole samples) at `sample_rate` Hz; `seed`
    /// seeds the noise the snare and hi-hat use.
    pub fn new(seconds: f64, sample_rate: u32, seed: u64) -> Self {
        let len = (seconds * f64::from(sample_rate)).ceil() as usize;
        Self { samples: vec![0.0; len], sample_rate, noise: Noise::new(seed) }
    }

    /// Adds `seconds` of `voice(t)` starting at `start` (seconds), scaled by `gain`.
    fn add(&mut self, start: f64, seconds: f64, gain: f32, mut voice: impl FnMut(f32, &mut Noise) -> f32) {
        let rate = f64::from(self.sample_rate);
        let first = (start * rate).round().max(0.0) as usize;
        let count = (seconds * rate) as usize;
        let dt = 1.0 / self.sample_rate as f32;
        for (k, sample) in self.samples.iter_mut().skip(first).take(count).enumerate() {
            *sample += gain * voice(k as f32 * dt, &mut self.noise);
        }
    }

    /// Bass drum: a sine that falls from 150 Hz to 45 Hz, with a click at the onset.
    pub fn kick(&mut self, at: f64, gain: f32) {
        let mut phase = 0.0f32;
        let dt = 1.0 / self.sample_rate as f32;
        self.add(at, 0.35, gain, move |t, _| {
            let freq = 45.0 + 105.0 * (-t / 0.035).exp();
            phase += TAU * freq * dt;
            let click = if t < 0.002 { 1.0 - t / 0.002 } else { 0.0 };
            (phase.sin() + 0.3 * click) * (-t / 0.12).exp()
        });
    }

    /// Snare: band-limited noise burst plus a 190 Hz body.
    pub fn snare(&mut self, at: f64, gain: f32) {
        let mut low = 0.0f32;
        self.add(at, 0.22, gain, move |t, noise| {
            let n = noise.next_f32();
            low += 0.35 * (n - low);
            let rattle = (n - low) * (-t / 0.06).exp();
            let body = (TAU * 190.0 * t).sin() * (-t / 0.04).exp();
            0.7 * rattle + 0.5 * body
        });
    }

    /// Closed hi-hat: high-passed noise, very short.
    pub fn hat(&mut self, at: f64, gain: f32) {
        let mut prev = 0.0f32;
        self.add(at, 0.05, gain, move |t, noise| {
            let n = noise.next_f32();
            let high = n - prev;
            prev = n;
            0.5 * high * (-t / 0.012).exp()
        });
    }

    /// Plucked bass: a few harmonics of a sawtooth, decaying.
    pub fn bass(&mut self, at: f64, seconds: f64, freq: f32, gain: f32) {
        self.add(at, seconds, gain, move |t, _| {
            let attack = (t / 0.005).min(1.0);
            let saw: f32 = (1..=5).map(|h| (TAU * freq * h as f32 * t).sin() / h as f32).sum();
            attack * saw * (-t / 0.25).exp() * 0.6
        });
    }

    /// Fiddle-like lead: sawtooth harmonics with vibrato, a soft attack and release.
    pub fn lead(&mut self, at: f64, seconds: f64, freq: f32, gain: f32) {
        let length = seconds as f32;
        let mut phase = 0.0f32;
        let dt = 1.0 / self.sample_rate as f32;
        self.add(at, seconds, gain, move |t, _| {
            let vibrato = 1.0 + 0.004 * (TAU * 5.5 * t).sin() * (t / 0.1).min(1.0);
            phase += freq * vibrato * dt;
            let envelope = (t / 0.012).min(1.0) * ((length - t) / 0.02).clamp(0.0, 1.0);
            let saw: f32 = (1..=8).map(|h| (TAU * phase * h as f32).sin() / h as f32).sum();
            envelope * saw * 0.35
        });
    }

    /// Soft chord pad: sine partials of several notes, slow attack.
    pub fn pad(&mut self, at: f64, seconds: f64, freqs: &[f32], gain: f32) {
        let length = seconds as f32;
        for &freq in freqs {
            self.add(at, seconds, gain / freqs.len() as f32, move |t, _| {
                let envelope = (t / 0.15).min(1.0) * ((length - t) / 0.15).clamp(0.0, 1.0);
                envelope * ((TAU * freq * t).sin() + 0.3 * (TAU * 2.0 * freq * t).sin())
            });
        }
    }
}
