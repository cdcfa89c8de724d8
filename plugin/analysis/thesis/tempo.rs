//! Tzanetakis's tempo detector as thesis §3.1.1 implements it: a beat
//! histogram built from the autocorrelation of DWT octave-band envelopes.
//!
//! Per window of 65536 samples (hop 32768): five D4 approximation levels, each
//! upsampled back to the window length, full-wave rectified, low-passed by a
//! one-pole filter (α = 0.99), downsampled by 16 and normalised
//! (`0.5 · (x − mean) / std`); the five envelopes are summed, zero-padded and
//! autocorrelated through the power spectrum. Of the 30 highest autocorrelation
//! peaks in the 40–200 BPM lag range, the three highest that lie more than 60
//! lags apart add their amplitudes to the 40–200 BPM histogram. The tempo is
//! the histogram's highest peak, or the second highest when the two differ by
//! between 500 and 5000 units (the thesis's octave rule).
//!
//! Where this follows the thesis's intent rather than its letter:
//! - eq. 3.2 is printed `y[n] = (1 − α)x[n] − αy[n−1]`; with the minus sign the
//!   pole sits at −0.99, a resonance at the Nyquist frequency, not the low-pass
//!   the text describes. The sign is Tzanetakis's difference-equation
//!   convention (`a₁ = −α`); the filter here is the low-pass `+ αy[n−1]`.
//! - eq. 3.5 converts lags with `(k − 1)`, which would report every tempo 16/15
//!   too fast; a lag of `P` downsampled samples is `P · k` input samples, so
//!   `S = 60 · Fs / (P · k)` is used.
//! - upsampling repeats each coefficient `2^level` times (sample-and-hold)
//!   instead of Matlab's zero-stuffing `upsample`; after rectification and the
//!   low-pass the two differ only by a scale the normalisation removes, but
//!   zero-stuffing leaves a ripple the downsampling would alias.
//! - the envelope (4096 samples) is zero-padded to 8192, not to 65536: any
//!   padding of at least twice the length gives the same linear
//!   autocorrelation, at an eighth of the FFT cost.
//! - peaks whose autocorrelation is not positive are not periodicities and are
//!   not counted.

use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use super::dwt;

/// Samples per analysis window.
pub const WINDOW: usize = 65_536;
/// Samples between windows.
pub const HOP: usize = 32_768;
/// DWT levels (the thesis uses 5 where Tzanetakis used 12).
const LEVELS: usize = 5;
/// One-pole low-pass coefficient.
const ALPHA: f32 = 0.99;
/// Envelope downsampling factor `k`.
const DOWNSAMPLE: usize = 16;
/// Envelope length per window.
const ENVELOPE: usize = WINDOW / DOWNSAMPLE;
/// Highest autocorrelation peaks considered per window.
const CANDIDATE_PEAKS: usize = 30;
/// Peaks kept per window.
const KEPT_PEAKS: usize = 3;
/// Kept peaks must be more than this many lags apart.
const MIN_PEAK_DISTANCE: usize = 60;
/// Histogram range in BPM (one bin per integer BPM).
pub const MIN_BPM: usize = 40;
pub const MAX_BPM: usize = 200;

/// The beat histogram of a song and the tempo chosen from it.
#[derive(Clone, Debug, PartialEq)]
pub struct TempoEstimate {
    /// Amplitude per integer BPM; `histogram[i]` is `MIN_BPM + i` BPM.
    pub histogram: Vec<f64>,
    /// Histogram peaks (local maxima), highest first: (bpm, amplitude).
    pub peaks: Vec<(f64, f64)>,
    /// The chosen tempo (after the octave rule); `None` when no window held a periodicity.
    pub bpm: Option<f64>,
}

/// Builds the beat histogram of `samples` at `sample_rate` and picks the tempo.
/// `octave_rule` is the (low, high) amplitude difference that makes the second
/// peak win. `progress` gets the fraction of windows done.
pub fn detect(
    samples: &[f32],
    sample_rate: f64,
    octave_rule: [f64; 2],
    progress: &mut dyn FnMut(f32),
) -> TempoEstimate {
    let mut detector = WindowAnalyser::new(sample_rate);
    let mut histogram = vec![0.0f64; MAX_BPM - MIN_BPM + 1];
    let windows = if samples.len() <= WINDOW { 1 } else { (samples.len() - WINDOW) / HOP + 1 };
    let mut window = vec![0.0f32; WINDOW];
    for w in 0..windows {
        let start = w * HOP;
        let end = (start + WINDOW).min(samples.len());
        window.fill(0.0);
        window[..end - start].copy_from_slice(&samples[start..end]);
        for (bpm, amplitude) in detector.window_tempos(&window) {
            let bin = bpm.round() as usize;
            if (MIN_BPM..=MAX_BPM).contains(&bin) {
                histogram[bin - MIN_BPM] += f64::from(amplitude);
            }
        }
        progress((w + 1) as f32 / windows as f32);
    }
    let peaks = histogram_peaks(&histogram);
    let bpm = choose_tempo(&peaks, octave_rule);
    TempoEstimate { histogram, peaks, bpm }
}

/// The octave rule: the second highest peak wins when the top two differ by
/// an amplitude within `octave_rule`.
fn choose_tempo(peaks: &[(f64, f64)], octave_rule: [f64; 2]) -> Option<f64> {
    match peaks {
        [] => None,
        [only] => Some(only.0),
        [first, second, ..] => {
            let difference = first.1 - second.1;
            Some(if difference >= octave_rule[0] && difference <= octave_rule[1] { second.0 } else { first.0 })
        }
    }
}

/// Local maxima of the histogram with positive amplitude, highest first.
fn histogram_peaks(histogram: &[f64]) -> Vec<(f64, f64)> {
    let n = histogram.len();
    let mut peaks: Vec<(f64, f64)> = (0..n)
        .filter(|&i| {
            let h = histogram[i];
            h > 0.0 && (i == 0 || h > histogram[i - 1]) && (i + 1 == n || h >= histogram[i + 1])
        })
        .map(|i| ((MIN_BPM + i) as f64, histogram[i]))
        .collect();
    peaks.sort_by(|a, b| b.1.total_cmp(&a.1));
    peaks
}

/// Per-window work with its buffers, so the window loop allocates nothing.
struct WindowAnalyser {
    sample_rate: f64,
    fft: Arc<dyn Fft<f32>>,
    ifft: Arc<dyn Fft<f32>>,
    levels: Vec<Vec<f32>>,
    envelope: Vec<f32>,
    band: Vec<f32>,
    spectrum: Vec<Complex<f32>>,
    scratch: Vec<Complex<f32>>,
    peaks: Vec<usize>,
}

impl WindowAnalyser {
    fn new(sample_rate: f64) -> Self {
        let mut planner = FftPlanner::new();
        let fft = planner.plan_fft_forward(2 * ENVELOPE);
        let ifft = planner.plan_fft_inverse(2 * ENVELOPE);
        let scratch_len = fft.get_inplace_scratch_len().max(ifft.get_inplace_scratch_len());
        Self {
            sample_rate,
            fft,
            ifft,
            levels: Vec::new(),
            envelope: vec![0.0; ENVELOPE],
            band: vec![0.0; ENVELOPE],
            spectrum: vec![Complex::default(); 2 * ENVELOPE],
            scratch: vec![Complex::default(); scratch_len],
            peaks: Vec::with_capacity(ENVELOPE),
        }
    }

    /// Up to three (bpm, amplitude) pairs for one window of `WINDOW` samples.
    fn window_tempos(&mut self, window: &[f32]) -> Vec<(f64, f32)> {
        dwt::approximations(window, LEVELS, &mut self.levels);
        self.envelope.fill(0.0);
        for (level, coefficients) in self.levels.iter().enumerate() {
            band_envelope(coefficients, level + 1, &mut self.band);
            normalise(&mut self.band);
            self.envelope.iter_mut().zip(&self.band).for_each(|(e, b)| *e += b);
        }
        self.autocorrelate();
        self.pick_peaks()
    }

    /// Linear autocorrelation of the envelope into `spectrum[..ENVELOPE]` (real parts),
    /// through the power spectrum of the zero-padded envelope.
    fn autocorrelate(&mut self) {
        for (i, c) in self.spectrum.iter_mut().enumerate() {
            *c = Complex::new(self.envelope.get(i).copied().unwrap_or(0.0), 0.0);
        }
        self.fft.process_with_scratch(&mut self.spectrum, &mut self.scratch);
        for c in &mut self.spectrum {
            *c = Complex::new(c.norm_sqr(), 0.0);
        }
        self.ifft.process_with_scratch(&mut self.spectrum, &mut self.scratch);
        let scale = 1.0 / self.spectrum.len() as f32;
        for c in &mut self.spectrum {
            c.re *= scale;
        }
    }

    /// The three highest autocorrelation peaks more than 60 lags apart among
    /// the 30 highest in the 40–200 BPM range, as (bpm, amplitude).
    fn pick_peaks(&mut self) -> Vec<(f64, f32)> {
        let lag_bpm = |lag: usize| 60.0 * self.sample_rate / (lag * DOWNSAMPLE) as f64;
        let samples_per_minute = 60.0 * self.sample_rate / DOWNSAMPLE as f64;
        let first = ((samples_per_minute / MAX_BPM as f64).ceil() as usize).max(1);
        let last = ((samples_per_minute / MIN_BPM as f64).floor() as usize).min(ENVELOPE - 2);
        let r = |lag: usize| self.spectrum[lag].re;
        self.peaks.clear();
        for lag in first..=last {
            if r(lag) > 0.0 && r(lag) > r(lag - 1) && r(lag) >= r(lag + 1) {
                self.peaks.push(lag);
            }
        }
        let spectrum = &self.spectrum;
        self.peaks.sort_by(|&a, &b| spectrum[b].re.total_cmp(&spectrum[a].re));
        self.peaks.truncate(CANDIDATE_PEAKS);
        let mut kept: Vec<usize> = Vec::with_capacity(KEPT_PEAKS);
        for &lag in &self.peaks {
            if kept.len() == KEPT_PEAKS {
                break;
            }
            if kept.iter().all(|&k| k.abs_diff(lag) > MIN_PEAK_DISTANCE) {
                kept.push(lag);
            }
        }
        kept.into_iter().map(|lag| (lag_bpm(lag), r(lag))).collect()
    }
}

/// Rectify, one-pole low-pass and downsample one approximation level, upsampled
/// by `2^level` (each coefficient held `2^level` samples). Over a run of `L`
/// equal inputs `x` the filter's recursion has the closed form
/// `y ← x + (y − x) · α^L`, so it steps whole runs instead of samples.
fn band_envelope(coefficients: &[f32], level: usize, out: &mut [f32]) {
    let hold = 1usize << level;
    let alpha_hold = ALPHA.powi(hold as i32);
    let mut y = 0.0f32;
    let mut k = 0;
    for (j, c) in coefficients.iter().enumerate() {
        let x = c.abs();
        let start = j * hold;
        // Output samples n = 16·k inside this run, each after the run's first n − start + 1 samples.
        while k < out.len() && k * DOWNSAMPLE < start + hold {
            let steps = (k * DOWNSAMPLE - start + 1) as i32;
            out[k] = x + (y - x) * ALPHA.powi(steps);
            k += 1;
        }
        y = x + (y - x) * alpha_hold;
    }
}

/// Thesis eq. 3.4: `0.5 · (x − mean) / std`; a flat band becomes zeros.
fn normalise(band: &mut [f32]) {
    let n = band.len() as f64;
    let mean = band.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let variance = band.iter().map(|&v| (f64::from(v) - mean).powi(2)).sum::<f64>() / n;
    let std = variance.sqrt();
    if std <= 1e-6 * mean.abs() || std < 1e-20 {
        band.fill(0.0);
        return;
    }
    let scale = 0.5 / std;
    band.iter_mut().for_each(|v| *v = ((f64::from(*v) - mean) * scale) as f32);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_stepping_equals_the_sample_by_sample_filter() {
        let mut noise = crate::synth::Noise::new(2);
        for level in 1..=LEVELS {
            let coefficients: Vec<f32> = (0..WINDOW >> level).map(|_| noise.next_f32()).collect();
            let mut fast = vec![0.0; ENVELOPE];
            band_envelope(&coefficients, level, &mut fast);
            let mut y = 0.0f32;
            for n in 0..WINDOW {
                y = (1.0 - ALPHA) * coefficients[n >> level].abs() + ALPHA * y;
                if n % DOWNSAMPLE == 0 {
                    assert!((fast[n / DOWNSAMPLE] - y).abs() < 1e-4, "level {level} n {n}");
                }
            }
        }
    }

    /// Clicks every `period` seconds: 10 ms noise bursts.
    fn clicks(period: f64, seconds: f64) -> Vec<f32> {
        let rate = 44_100.0;
        let mut noise = crate::synth::Noise::new(5);
        (0..(seconds * rate) as usize)
            .map(|n| {
                let t = n as f64 / rate;
                if t % period < 0.01 { noise.next_f32() * 0.5 } else { 0.0 }
            })
            .collect()
    }

    #[test]
    fn finds_the_tempo_of_a_click_track() {
        for bpm in [82.0, 120.0, 153.3682] {
            let estimate = detect(&clicks(60.0 / bpm, 12.0), 44_100.0, [500.0, 5000.0], &mut |_| {});
            let found = estimate.bpm.unwrap();
            // One bin is one BPM; lags quantise to ~0.3 BPM around 150.
            assert!((found - bpm).abs() <= 1.0, "{bpm}: {found} ({:?})", &estimate.peaks[..3]);
        }
    }

    #[test]
    fn silence_has_no_tempo_and_the_octave_rule_swaps_close_peaks() {
        let estimate = detect(&vec![0.0; 70_000], 44_100.0, [500.0, 5000.0], &mut |_| {});
        assert_eq!(estimate.bpm, None);
        assert!(estimate.histogram.iter().all(|h| *h == 0.0));
        let peaks = [(160.0, 9000.0), (80.0, 7000.0)];
        assert_eq!(choose_tempo(&peaks, [500.0, 5000.0]), Some(80.0));
        assert_eq!(choose_tempo(&peaks, [500.0, 1000.0]), Some(160.0));
        assert_eq!(choose_tempo(&peaks[..1], [500.0, 5000.0]), Some(160.0));
    }

    #[test]
    fn normalise_gives_half_unit_deviation() {
        let mut band: Vec<f32> = (0..1000).map(|i| (i % 10) as f32).collect();
        normalise(&mut band);
        let mean = band.iter().sum::<f32>() / 1000.0;
        let var = band.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / 1000.0;
        assert!(mean.abs() < 1e-4 && (var.sqrt() - 0.5).abs() < 1e-4);
        let mut flat = vec![3.0f32; 16];
        normalise(&mut flat);
        assert!(flat.iter().all(|v| *v == 0.0));
    }
}
