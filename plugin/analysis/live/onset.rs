//! The streaming onset-strength front end: a Hann-windowed FFT every hop of the samples
//! delivered so far, the log-magnitude spectral flux on a log-frequency filterbank (as the
//! offline `auto` front end computes it), the flux of the low band (kick and bass) and of each
//! octave, and the frame's K-weighted power for loudness.

use std::f64::consts::PI;
use std::sync::Arc;

use rustfft::num_complex::Complex;
use rustfft::{Fft, FftPlanner};

use super::LiveParams;
use super::kweight::KWeighting;
use crate::analysis::auto::{OCTAVES, octave_levels};

/// What one frame of the stream yields.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct OnsetFrame {
    /// Half-wave rectified log-magnitude flux summed over every band.
    pub flux: f32,
    /// The same flux over the bands below `LiveParams::low_hz`.
    pub low: f32,
    /// The flux with each band's rise weighted by the bins it spans (as a linear-frequency flux
    /// weighs it): the noise of snares and cymbals dominates it.
    pub bright: f32,
    /// The flux of each octave from `LiveParams::min_hz` up (the last takes every band above
    /// it), as the offline front end splits it.
    pub octaves: [f32; OCTAVES],
    /// The mean log magnitude of each octave's bands, as the offline front end's.
    pub levels: [f32; OCTAVES],
    /// Mean square of the K-weighted signal in the frame (BS.1770 weighting).
    pub k_power: f32,
}

/// The STFT of the stream, one frame per hop, each computed as soon as its last sample arrives.
pub(super) struct OnsetStream {
    /// Samples between frames.
    hop: usize,
    /// The last `size` samples, oldest at `pos` (the stream starts with `size / 2` zeros, so
    /// frame `k` is centred on sample `k * hop`).
    ring: Vec<f32>,
    pos: usize,
    /// Samples still needed before the next frame is complete.
    until_frame: usize,
    fft: Arc<dyn Fft<f32>>,
    buffer: Vec<Complex<f32>>,
    scratch: Vec<Complex<f32>>,
    window: Vec<f32>,
    /// The FFT bins of each band, `start..end`.
    bands: Vec<(usize, usize)>,
    /// Bands below `low_hz`.
    low_bands: usize,
    /// The octave each band starts in.
    octave: Vec<usize>,
    /// Squared K-weighting gain per bin, normalised so the sum is the mean square.
    k_gain: Vec<f32>,
    /// The last `lag + 1` log-band spectra, frame `k` at `k % (lag + 1)`.
    history: Vec<Vec<f32>>,
    frames: usize,
}

impl OnsetStream {
    pub fn new(sample_rate: u32, params: &LiveParams) -> Self {
        let rate = f64::from(sample_rate);
        let size = window_size(rate, params.window_seconds);
        let half = size / 2;
        let window: Vec<f32> =
            (0..size).map(|n| (0.5 - 0.5 * (2.0 * PI * n as f64 / size as f64).cos()) as f32).collect();
        let window_energy: f64 = window.iter().map(|w| f64::from(*w).powi(2)).sum();
        let kw = KWeighting::new(rate);
        let k_gain = (0..=half)
            .map(|k| {
                let side = if k == 0 || k == half { 1.0 } else { 2.0 };
                (kw.power_gain(k as f64 * rate / size as f64) * side / (size as f64 * window_energy)) as f32
            })
            .collect();
        let LogBands { bands, low_bands, octave } = log_bands(size, rate, params);
        let fft = FftPlanner::<f32>::new().plan_fft_forward(size);
        let scratch = vec![Complex::default(); fft.get_inplace_scratch_len()];
        let lag = params.flux_lag.max(1);
        Self {
            hop: hop_samples(sample_rate, params.frame_rate),
            ring: vec![0.0; size],
            pos: 0,
            until_frame: half,
            fft,
            buffer: vec![Complex::default(); size],
            scratch,
            window,
            history: vec![vec![0.0; bands.len()]; lag + 1],
            bands,
            low_bands,
            octave,
            k_gain,
            frames: 0,
        }
    }

    /// Takes samples from `samples` until a frame is complete or they run out: how many it
    /// took, and the frame if one was completed with the last of them.
    pub fn feed(&mut self, samples: &[f32]) -> (usize, Option<OnsetFrame>) {
        let take = samples.len().min(self.until_frame);
        let size = self.ring.len();
        let mut rest = &samples[..take];
        while !rest.is_empty() {
            let n = rest.len().min(size - self.pos);
            self.ring[self.pos..self.pos + n].copy_from_slice(&rest[..n]);
            self.pos = (self.pos + n) % size;
            rest = &rest[n..];
        }
        self.until_frame -= take;
        if self.until_frame > 0 {
            return (take, None);
        }
        self.until_frame = self.hop;
        (take, Some(self.frame()))
    }

    /// The features of the frame that ends with the newest sample.
    fn frame(&mut self) -> OnsetFrame {
        let size = self.ring.len();
        let (newer, older) = self.ring.split_at(self.pos);
        for ((slot, &s), &w) in self.buffer.iter_mut().zip(older.iter().chain(newer)).zip(&self.window) {
            *slot = Complex::new(s * w, 0.0);
        }
        self.fft.process_with_scratch(&mut self.buffer, &mut self.scratch);
        let half = size / 2;
        let mut k_power = 0f32;
        for (z, g) in self.buffer[..=half].iter_mut().zip(&self.k_gain) {
            let p = z.norm_sqr();
            k_power += p * g;
            z.re = p;
        }
        let lag = self.history.len() - 1;
        let slot = self.frames % (lag + 1);
        let before = (self.frames + 1) % (lag + 1);
        let mut spectrum = std::mem::take(&mut self.history[slot]);
        for (value, &(start, end)) in spectrum.iter_mut().zip(&self.bands) {
            let power: f32 = self.buffer[start..end].iter().map(|z| z.re).sum();
            *value = power.sqrt().ln_1p();
        }
        let (mut flux, mut low, mut bright) = (0f32, 0f32, 0f32);
        let mut octaves = [0f32; OCTAVES];
        if self.frames >= lag {
            for (b, ((now, then), &(start, end))) in
                spectrum.iter().zip(&self.history[before]).zip(&self.bands).enumerate()
            {
                let rise = (now - then).max(0.0);
                flux += rise;
                bright += rise * (end - start) as f32;
                octaves[self.octave[b]] += rise;
                if b < self.low_bands {
                    low += rise;
                }
            }
        }
        let levels = octave_levels(&spectrum, &self.octave);
        self.history[slot] = spectrum;
        self.frames += 1;
        OnsetFrame { flux, low, bright, octaves, levels, k_power }
    }
}

/// Samples per frame at `frame_rate` frames a second (at least one).
pub(super) fn hop_samples(sample_rate: u32, frame_rate: f64) -> usize {
    ((f64::from(sample_rate) / frame_rate).round() as usize).max(1)
}

/// The power-of-two window length nearest to `seconds` at `rate` (at least 64 samples).
fn window_size(rate: f64, seconds: f64) -> usize {
    1usize << (rate * seconds).max(64.0).log2().round() as u32
}

/// The filterbank of the flux.
struct LogBands {
    /// Contiguous FFT bin ranges, `start..end`.
    bands: Vec<(usize, usize)>,
    /// How many of them lie below `low_hz`.
    low_bands: usize,
    /// The octave above `min_hz` each starts in, at most `OCTAVES - 1`.
    octave: Vec<usize>,
}

/// `bands_per_octave` bands from `min_hz` to `max_hz` (bands narrower than a bin merge).
fn log_bands(size: usize, rate: f64, params: &LiveParams) -> LogBands {
    let bin_hz = rate / size as f64;
    let top = params.max_hz.min(rate / 2.0);
    let mut out = LogBands { bands: Vec::new(), low_bands: 0, octave: Vec::new() };
    let mut current = None;
    for k in 1..=size / 2 {
        let f = k as f64 * bin_hz;
        if f < params.min_hz || f > top {
            continue;
        }
        let band = (params.bands_per_octave * (f / params.min_hz).log2()).floor() as i64;
        match out.bands.last_mut() {
            Some(last) if current == Some(band) => last.1 = k + 1,
            _ => {
                current = Some(band);
                out.bands.push((k, k + 1));
                out.octave.push(((f / params.min_hz).log2().floor() as usize).min(OCTAVES - 1));
                if f < params.low_hz {
                    out.low_bands = out.bands.len();
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_click_gives_one_flux_peak_at_its_frame() {
        let rate = 44_100;
        let params = LiveParams::default();
        let mut samples = vec![0f32; rate as usize * 2];
        for s in samples.iter_mut().skip(rate as usize).take(200) {
            *s = 0.5;
        }
        let mut stream = OnsetStream::new(rate, &params);
        let mut flux = Vec::new();
        let mut rest = &samples[..];
        while !rest.is_empty() {
            let (used, frame) = stream.feed(rest);
            rest = &rest[used..];
            flux.extend(frame.map(|f| f.flux));
        }
        // Frames centred up to 2 s minus half a window are complete.
        assert_eq!(flux.len(), 198);
        let peak = (0..flux.len()).max_by(|&a, &b| flux[a].total_cmp(&flux[b])).unwrap();
        assert!((99..=102).contains(&peak), "flux peak at frame {peak}");
        assert!(flux[..90].iter().all(|&f| f == 0.0));
    }

    #[test]
    fn the_bands_cover_the_range_without_gaps() {
        let LogBands { bands, low_bands, octave } = log_bands(2048, 44_100.0, &LiveParams::default());
        assert!(bands.windows(2).all(|w| w[0].1 == w[1].0));
        assert!(low_bands >= 1 && low_bands < bands.len());
        assert!(bands.len() > 40, "{}", bands.len());
        assert!(octave.windows(2).all(|w| w[0] <= w[1]) && octave[bands.len() - 1] == OCTAVES - 1);
    }
}
