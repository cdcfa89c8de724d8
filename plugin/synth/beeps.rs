//! The thesis's synthetic beat-test signals (§3.2.3, tables 3.1–3.3): beeps on
//! every quarter, half and whole note, summed, over normalised white noise.
//!
//! The thesis does not say what its beeps sound like, only that beeps on the
//! three note levels add up "like multiple instruments playing on the beats".
//! Here each level is its own instrument, in its own register: the
//! quarter-note beep at 220 Hz, the half-note beep at 1100 Hz and the
//! whole-note beep at 2200 Hz, each with its first four harmonics (amplitudes
//! 1, 1/2, 1/3, 1/4), a 1 ms attack and a 30 ms exponential decay cut at
//! 100 ms. The quarter-note voice alone fills the bands below 1 kHz, so every
//! beat — not only the accented ones — has the same onset there, as the
//! thesis's results at lowered thresholds (31/31 at 45 %) require; the other
//! two voices accent the half and whole notes above it. Every beep has the
//! same peak amplitude (`BEEP_AMPLITUDE`); the noise follows thesis equation
//! 3.13: Gaussian samples divided by their maximum, then by the divisor, so
//! its peak is `BEEP_AMPLITUDE / divisor`.
//!
//! The thesis's Matlab used `randn(1000000, 1)`: both signals are 1,000,000
//! samples at 44.1 kHz (22.68 s). 31 beats at 82 BPM and 58 beats at
//! 153.3682 BPM both fit in that length.

use crate::audio::Audio;

use super::Noise;

/// The noise divisors of tables 3.1–3.3 (noise peak = beep amplitude / divisor).
pub const THESIS_NOISE_DIVISORS: [f64; 8] = [100.0, 50.0, 25.0, 16.0, 8.0, 6.0, 4.0, 2.0];

/// Peak amplitude of one beep. Three beeps coincide on whole notes, so the sum
/// (plus noise at 1/2) stays inside -1..1.
pub const BEEP_AMPLITUDE: f32 = 0.25;

/// Fundamentals of the quarter-, half- and whole-note beeps (see the module docs).
const VOICE_HZ: [f64; 3] = [220.0, 1100.0, 2200.0];
/// How many beats apart each voice's beeps are.
const VOICE_PERIOD_BEATS: [usize; 3] = [1, 2, 4];
const HARMONICS: usize = 4;
const ATTACK_S: f64 = 0.001;
const DECAY_S: f64 = 0.030;
const BEEP_S: f64 = 0.100;

/// One synthetic test signal: a tempo, a number of beats and a noise level.
#[derive(Clone, Debug, PartialEq)]
pub struct BeepSignal {
    /// Tempo of the beeps.
    pub bpm: f64,
    /// Number of quarter-note beats.
    pub beats: usize,
    /// Time of the first beat (a downbeat: all three voices sound), seconds.
    pub first_beat: f64,
    /// Length of the signal in samples.
    pub length: usize,
    /// Samples per second, Hz.
    pub sample_rate: u32,
    /// Noise peak = beep amplitude / divisor; `None` = no noise.
    pub noise_divisor: Option<f64>,
    /// Seed of the noise.
    pub seed: u64,
}

impl BeepSignal {
    /// The signal of table 3.1: 82 BPM, 31 beats, 1,000,000 samples at 44.1 kHz.
    pub fn table_3_1(noise_divisor: Option<f64>) -> Self {
        Self { bpm: 82.0, beats: 31, first_beat: 0.25, length: 1_000_000, sample_rate: 44_100, noise_divisor, seed: 1 }
    }

    /// The signals of tables 3.2–3.3: 153.3682 BPM, 58 beats, one per noise seed.
    pub fn table_3_3(noise_divisor: Option<f64>, seed: u64) -> Self {
        Self { bpm: 153.3682, beats: 58, first_beat: 0.1, length: 1_000_000, sample_rate: 44_100, noise_divisor, seed }
    }

    /// The exact time of every beat in seconds.
    pub fn beat_times(&self) -> Vec<f64> {
        let period = 60.0 / self.bpm;
        (0..self.beats).map(|i| self.first_beat + i as f64 * period).collect()
    }

    /// Renders the signal; returns it with its exact beat times.
    pub fn render(&self) -> (Audio, Vec<f64>) {
        let mut samples = self.noise();
        let rate = f64::from(self.sample_rate.max(1));
        let beep_len = (BEEP_S * rate) as usize;
        let voices: Vec<Vec<f32>> = VOICE_HZ.iter().map(|&hz| beep(hz, beep_len, rate)).collect();
        let times = self.beat_times();
        for (i, &time) in times.iter().enumerate() {
            let start = (time * rate).round() as usize;
            for (voice, &every) in voices.iter().zip(&VOICE_PERIOD_BEATS) {
                if i % every != 0 {
                    continue;
                }
                for (out, &v) in samples.iter_mut().skip(start).zip(voice) {
                    *out += v;
                }
            }
        }
        (Audio::new(samples, self.sample_rate), times)
    }

    /// Thesis eq. 3.13: `randn`, divided by its maximum, then by the divisor.
    fn noise(&self) -> Vec<f32> {
        let Some(divisor) = self.noise_divisor.filter(|d| d.is_finite() && *d > 0.0) else {
            return vec![0.0; self.length];
        };
        let mut gauss = Gaussian::new(self.seed);
        let mut noise: Vec<f32> = (0..self.length).map(|_| gauss.next()).collect();
        let max = noise.iter().copied().fold(0.0f32, f32::max);
        if max > 0.0 {
            let scale = BEEP_AMPLITUDE / (max * divisor as f32);
            noise.iter_mut().for_each(|v| *v *= scale);
        }
        noise
    }
}

/// One beep of peak amplitude [`BEEP_AMPLITUDE`].
fn beep(hz: f64, len: usize, rate: f64) -> Vec<f32> {
    let tone =
        |t: f64| -> f64 { (1..=HARMONICS).map(|h| (std::f64::consts::TAU * hz * h as f64 * t).sin() / h as f64).sum() };
    let envelope = |t: f64| if t < ATTACK_S { t / ATTACK_S } else { (-(t - ATTACK_S) / DECAY_S).exp() };
    let raw: Vec<f64> = (0..len).map(|n| n as f64 / rate).map(|t| tone(t) * envelope(t)).collect();
    let peak = raw.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scale = if peak > 0.0 { f64::from(BEEP_AMPLITUDE) / peak } else { 0.0 };
    raw.iter().map(|v| (v * scale) as f32).collect()
}

/// Standard normal samples by the Box–Muller transform over [`Noise`].
struct Gaussian {
    uniform: Noise,
    spare: Option<f32>,
}

impl Gaussian {
    fn new(seed: u64) -> Self {
        Self { uniform: Noise::new(seed), spare: None }
    }

    fn next(&mut self) -> f32 {
        if let Some(v) = self.spare.take() {
            return v;
        }
        // Map -1..1 to (0, 1]: ln(0) would be infinite.
        let u1 = ((f64::from(self.uniform.next_f32()) + 1.0) * 0.5).max(f64::MIN_POSITIVE);
        let u2 = (f64::from(self.uniform.next_f32()) + 1.0) * 0.5;
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some((r * s) as f32);
        (r * c) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_signals_have_the_thesis_beat_counts_and_fit() {
        let (audio, beats) = BeepSignal::table_3_1(Some(2.0)).render();
        assert_eq!(beats.len(), 31);
        assert_eq!(audio.samples.len(), 1_000_000);
        assert!((beats[1] - beats[0] - 60.0 / 82.0).abs() < 1e-12);
        assert!(*beats.last().unwrap() + BEEP_S < audio.duration());
        assert!(audio.samples.iter().all(|s| s.abs() <= 1.0));
        let fast = BeepSignal::table_3_3(None, 3).beat_times();
        assert_eq!(fast.len(), 58);
        assert!(fast.last().unwrap() + BEEP_S < 1_000_000.0 / 44_100.0);
    }

    #[test]
    fn noise_is_normalised_like_equation_3_13_and_seeded() {
        let quiet = BeepSignal { beats: 0, length: 50_000, ..BeepSignal::table_3_3(Some(4.0), 7) };
        let (a, _) = quiet.render();
        let peak = a.samples.iter().copied().fold(f32::MIN, f32::max);
        assert!((peak - BEEP_AMPLITUDE / 4.0).abs() < 1e-6);
        let mean = a.samples.iter().sum::<f32>() / a.samples.len() as f32;
        assert!(mean.abs() < 1e-3);
        assert_eq!(a, quiet.render().0);
        assert_ne!(a, BeepSignal { seed: 8, ..quiet.clone() }.render().0);
    }

    #[test]
    fn beeps_sit_on_the_beats() {
        let signal = BeepSignal { length: 100_000, ..BeepSignal::table_3_1(None) };
        let (audio, beats) = signal.render();
        let at = |t: f64| (t * 44_100.0) as usize;
        // Silence just before the first beat, sound within 5 ms after it; the
        // downbeat (three voices) is louder than beat 2 (one voice).
        assert!(audio.samples[at(beats[0]) - 100..at(beats[0])].iter().all(|s| *s == 0.0));
        let peak = |t: f64| audio.samples[at(t)..at(t + 0.02)].iter().fold(0.0f32, |m, s| m.max(s.abs()));
        assert!(peak(beats[0]) > 1.5 * peak(beats[1]));
        assert!(peak(beats[1]) > 0.5 * BEEP_AMPLITUDE);
    }
}
