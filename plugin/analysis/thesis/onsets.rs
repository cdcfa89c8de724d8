//! The front end of the thesis's Goto-derived beat detector (§3.2.2, eqs. 3.9–3.10):
//! power spectrogram, degree of onset, seven frequency bands, Gaussian smoothing.
//!
//! A Hann window of 1024 samples moves in steps of 256. The degree of onset
//! `d(t, f)` is the power rise at frame-time `t` over the *median* of the three
//! neighbouring bins at `t − 1` (Goto uses their maximum). Summed per band and
//! smoothed, it gives `D_i(t)`, one onset curve per band. The seven bands are
//! Goto's: 0–125, 125–250, 250–500, 500–1000, 1000–2000, 2000–4000 and
//! 4000–11025 Hz (his 22.05 kHz input's full range).
//!
//! The spectrogram is streamed — three power rows at a time — so memory is
//! seven floats per frame, not a whole spectrogram.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Samples per frame (the Hann window).
pub const FRAME: usize = 1024;
/// Samples between frames.
pub const HOP: usize = 256;
/// Number of frequency bands.
pub const BANDS: usize = 7;
const BAND_EDGES_HZ: [f64; BANDS + 1] = [0.0, 125.0, 250.0, 500.0, 1000.0, 2000.0, 4000.0, 11025.0];
const BINS: usize = FRAME / 2 + 1;
/// Progress is reported every this many frames.
const PROGRESS_EVERY: usize = 2048;

/// Number of frames the detector reads from `len` samples (at least one; a
/// short input is zero-padded).
pub fn frame_count(len: usize) -> usize {
    if len <= FRAME { 1 } else { (len - FRAME) / HOP + 1 }
}

/// `D_i(t)` for every band `i` and frame-time `t`, before smoothing.
/// `progress` gets the fraction of frames done.
pub fn band_onsets(samples: &[f32], sample_rate: f64, progress: &mut dyn FnMut(f32)) -> [Vec<f32>; BANDS] {
    let frames = frame_count(samples.len());
    let mut bands: [Vec<f32>; BANDS] = std::array::from_fn(|_| vec![0.0; frames]);
    let band_of_bin: Vec<Option<usize>> = (0..BINS)
        .map(|bin| {
            let hz = bin as f64 * sample_rate / FRAME as f64;
            BAND_EDGES_HZ.windows(2).position(|edge| hz >= edge[0] && hz < edge[1])
        })
        .collect();
    let mut spectrogram = Spectrogram::new();
    // Rolling rows p(t − 1), p(t), p(t + 1).
    let mut rows = [vec![0.0f32; BINS], vec![0.0f32; BINS], vec![0.0f32; BINS]];
    for t in 0..frames {
        rows.rotate_left(1);
        spectrogram.power(samples, t * HOP, &mut rows[2]);
        // rows[2] is p(t), so rows[0..3] are p(t−2), p(t−1), p(t): the centre is frame t − 1.
        if t >= 2 {
            let centre = t - 1;
            let [previous, current, next] = &rows;
            for (bin, band) in band_of_bin.iter().enumerate() {
                let Some(band) = *band else { continue };
                bands[band][centre] += degree_of_onset(previous, current, next, bin);
            }
        }
        if t % PROGRESS_EVERY == 0 {
            progress(t as f32 / frames as f32);
        }
    }
    progress(1.0);
    bands
}

/// Thesis eq. 3.9 at one bin.
fn degree_of_onset(previous: &[f32], current: &[f32], next: &[f32], bin: usize) -> f32 {
    let below = previous[bin.saturating_sub(1)];
    let above = previous[(bin + 1).min(previous.len() - 1)];
    let pp = median3(below, previous[bin], above);
    let (now, then) = (current[bin], next[bin]);
    if now.min(then) > pp { now.max(then) - pp } else { 0.0 }
}

fn median3(a: f32, b: f32, c: f32) -> f32 {
    a.max(b).min(a.min(b).max(c))
}

/// Convolves `signal` with a normalised Gaussian of `sigma` frames (radius 3σ),
/// treating samples outside the signal as zero.
pub fn gaussian_smooth(signal: &[f32], sigma: f64) -> Vec<f32> {
    if sigma <= 0.0 || signal.is_empty() {
        return signal.to_vec();
    }
    let radius = (3.0 * sigma).ceil() as usize;
    let kernel: Vec<f32> = (0..=2 * radius)
        .map(|i| {
            let x = i as f64 - radius as f64;
            (-0.5 * (x / sigma).powi(2)).exp()
        })
        .map(|w| w as f32)
        .collect();
    let total: f32 = kernel.iter().sum();
    let n = signal.len();
    (0..n)
        .map(|t| {
            let lo = t.saturating_sub(radius);
            let hi = (t + radius).min(n - 1);
            (lo..=hi).map(|s| signal[s] * kernel[s + radius - t]).sum::<f32>() / total
        })
        .collect()
}

/// Hann-windowed power spectra with reused buffers.
struct Spectrogram {
    fft: std::sync::Arc<dyn rustfft::Fft<f32>>,
    window: Vec<f32>,
    buffer: Vec<Complex<f32>>,
    scratch: Vec<Complex<f32>>,
}

impl Spectrogram {
    fn new() -> Self {
        let fft = FftPlanner::new().plan_fft_forward(FRAME);
        let scratch = vec![Complex::default(); fft.get_inplace_scratch_len()];
        // Periodic Hann window.
        let window =
            (0..FRAME).map(|n| (0.5 - 0.5 * (std::f64::consts::TAU * n as f64 / FRAME as f64).cos()) as f32).collect();
        Self { fft, window, buffer: vec![Complex::default(); FRAME], scratch }
    }

    /// `p(t, f)` of the frame starting at `start` (zero-padded past the end) into `out`.
    fn power(&mut self, samples: &[f32], start: usize, out: &mut [f32]) {
        for (n, c) in self.buffer.iter_mut().enumerate() {
            let x = samples.get(start + n).copied().unwrap_or(0.0);
            *c = Complex::new(x * self.window[n], 0.0);
        }
        self.fft.process_with_scratch(&mut self.buffer, &mut self.scratch);
        for (o, c) in out.iter_mut().zip(&self.buffer) {
            *o = c.norm_sqr();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_and_degree_of_onset_follow_equation_3_9() {
        assert_eq!(median3(3.0, 1.0, 2.0), 2.0);
        assert_eq!(median3(1.0, 2.0, 3.0), 2.0);
        assert_eq!(median3(2.0, 3.0, 1.0), 2.0);
        let previous = [1.0, 5.0, 2.0];
        // pp = median(1, 5, 2) = 2; min(4, 6) > 2 → d = 6 − 2.
        assert_eq!(degree_of_onset(&previous, &[0.0, 4.0, 0.0], &[0.0, 6.0, 0.0], 1), 4.0);
        // A rise that does not last into the next frame is no onset.
        assert_eq!(degree_of_onset(&previous, &[0.0, 4.0, 0.0], &[0.0, 1.0, 0.0], 1), 0.0);
    }

    #[test]
    fn a_burst_gives_an_onset_in_its_band_at_its_time() {
        let rate = 44_100.0;
        let onset = 20_000;
        let samples: Vec<f32> = (0..40_000)
            .map(|n| if n >= onset { (n as f32 * 1500.0 * std::f32::consts::TAU / 44_100.0).sin() } else { 0.0 })
            .collect();
        let bands = band_onsets(&samples, rate, &mut |_| {});
        assert_eq!(bands[0].len(), frame_count(40_000));
        // 1500 Hz lies in band 4 (1–2 kHz); its onset frame is where the tone enters the window.
        let peak = (0..bands[4].len()).max_by(|&a, &b| bands[4][a].total_cmp(&bands[4][b])).unwrap();
        let time = (peak * HOP) as f64;
        assert!((time - onset as f64).abs() < FRAME as f64, "peak at sample {time}");
        assert!(bands[4][peak] > 10.0 * bands[0][peak]);
        assert!(bands.iter().flatten().all(|v| v.is_finite() && *v >= 0.0));
    }

    #[test]
    fn gaussian_smoothing_keeps_area_and_spreads_a_spike() {
        let mut spike = vec![0.0f32; 41];
        spike[20] = 1.0;
        let smooth = gaussian_smooth(&spike, 2.0);
        assert!((smooth.iter().sum::<f32>() - 1.0).abs() < 1e-5);
        assert!(smooth[20] > smooth[22] && smooth[22] > smooth[24] && smooth[18] == smooth[22]);
        assert_eq!(gaussian_smooth(&spike, 0.0), spike);
    }
}
