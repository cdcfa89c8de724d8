//! One pass of short-time Fourier analysis that yields every per-frame feature the
//! default algorithm needs: the onset-strength (spectral flux) curve, a bass-band
//! flux and a chroma for the bar phase, a low-band and a bright flux for the beat
//! phase, the flux and the level of each octave for the beat phase decision, and the
//! K-weighted power for loudness.

use std::f64::consts::PI;

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

use super::AutoParams;
use super::kweight::KWeighting;

/// Octaves of [`Features::octave_onset`]: 30 Hz to 15 kHz at the default `min_hz`.
pub const OCTAVES: usize = 9;

/// The per-frame features. Frame `i` is centred on `i / frame_rate` seconds.
#[derive(Clone, Debug, Default)]
pub struct Features {
    pub frame_rate: f64,
    /// Half-wave rectified log-magnitude spectral flux summed over all bands.
    pub onset: Vec<f32>,
    /// The same flux summed over the bass bands only.
    pub bass_onset: Vec<f32>,
    /// The flux of the bands below `phase_bass_hz` (kick drum and bass notes).
    pub low_onset: Vec<f32>,
    /// The flux with each band weighted by the bins it spans, as a linear-frequency
    /// flux weighs it: the noise of snare drums and cymbals dominates it.
    pub bright_onset: Vec<f32>,
    /// The flux of each octave from `min_hz` up ([`OCTAVES`] values per frame, the
    /// last octave taking every band above it): which instruments play on the beat.
    pub octave_onset: Vec<f32>,
    /// The mean log magnitude of each octave's bands ([`OCTAVES`] values per frame): the
    /// spectral envelope, whose changes (a new chord, a new instrument) mark the beats.
    pub octave_level: Vec<f32>,
    /// Mean square of the K-weighted signal in the frame (BS.1770 weighting).
    pub k_power: Vec<f32>,
    /// Chroma: spectral power folded onto the 12 pitch classes, 12 values per frame.
    pub chroma: Vec<f32>,
    /// Each band's log magnitude, `band_count` values per frame: what the learned beat
    /// activation reads.
    pub bands: Vec<f32>,
    /// Bands of the filterbank (fewer at low sample rates, where its top is cut).
    pub band_count: usize,
}

/// Computes the features of `samples` at `sample_rate`. `peak` is the largest
/// absolute sample: the log compression is relative to it, so the onset curve
/// does not depend on the recording level.
pub fn analyze_frames(samples: &[f32], sample_rate: u32, peak: f32, config: &AutoParams) -> Features {
    let rate = f64::from(sample_rate);
    let size = window_size(rate, config.window_seconds);
    let half = size / 2;
    let frames = ((samples.len() as f64 / rate) * config.frame_rate).ceil().max(1.0) as usize;
    let fft = FftPlanner::<f32>::new().plan_fft_forward(size);
    let mut scratch = vec![Complex::default(); fft.get_inplace_scratch_len()];
    let mut buffer = vec![Complex::default(); size];

    let window = hann(size);
    let window_energy: f64 = window.iter().map(|w| f64::from(*w) * f64::from(*w)).sum();
    // Samples are scaled by 1/peak inside the window.
    let scaled_window: Vec<f32> = window.iter().map(|w| w / peak).collect();
    let bands = FilterBank::new(size, rate, config);
    let kw = KWeighting::new(rate);
    // Squared K-weighting gain per bin, with the one-sided doubling and the
    // Parseval normalisation folded in, and the 1/peak scaling undone.
    let k_gain: Vec<f32> = (0..=half)
        .map(|k| {
            let f = k as f64 * rate / size as f64;
            let side = if k == 0 || k == half { 1.0 } else { 2.0 };
            (kw.power_gain(f) * side * f64::from(peak) * f64::from(peak) / (size as f64 * window_energy)) as f32
        })
        .collect();

    let mut out = Features {
        frame_rate: config.frame_rate,
        onset: Vec::with_capacity(frames),
        bass_onset: Vec::with_capacity(frames),
        low_onset: Vec::with_capacity(frames),
        bright_onset: Vec::with_capacity(frames),
        octave_onset: Vec::with_capacity(frames * OCTAVES),
        octave_level: Vec::with_capacity(frames * OCTAVES),
        k_power: Vec::with_capacity(frames),
        chroma: Vec::with_capacity(frames * 12),
        bands: Vec::with_capacity(frames * bands.count),
        band_count: bands.count,
    };
    let pitch_class = pitch_classes(size, rate);
    // The chroma range is one run of bins: only those are read.
    let chroma_bins = {
        let first = pitch_class.iter().position(|&c| c < 12).unwrap_or(0);
        let last = pitch_class.iter().rposition(|&c| c < 12).map_or(0, |l| l + 1);
        first..last.max(first)
    };
    let lag = config.flux_lag.max(1);
    // Ring of the last `lag + 1` log-band spectra.
    let mut history = vec![vec![0f32; bands.count]; lag + 1];
    let mut power = [vec![0f32; half + 1], vec![0f32; half + 1]];
    let mut frame = 0;
    while frame < frames {
        // Two real frames per complex FFT: frame in the real part, the next in the imaginary part.
        let pair = (frames - frame).min(2);
        buffer.fill(Complex::default());
        for j in 0..pair {
            let centre = ((frame + j) as f64 * rate / config.frame_rate).round() as isize;
            let start = centre - half as isize;
            let first = (-start).clamp(0, size as isize) as usize;
            let last = (samples.len() as isize - start).clamp(0, size as isize) as usize;
            for n in first..last.max(first) {
                let v = samples[(start + n as isize) as usize] * scaled_window[n];
                if j == 0 {
                    buffer[n].re = v;
                } else {
                    buffer[n].im = v;
                }
            }
        }
        fft.process_with_scratch(&mut buffer, &mut scratch);
        for k in 0..=half {
            let z = buffer[k];
            let zc = buffer[(size - k) % size].conj();
            power[0][k] = (z + zc).norm_sqr() * 0.25;
            power[1][k] = (z - zc).norm_sqr() * 0.25;
        }
        for p in power.iter().take(pair) {
            let slot = out.onset.len() % (lag + 1);
            let previous = (out.onset.len() + 1) % (lag + 1); // the spectrum `lag` frames back
            bands.log_magnitudes(p, &mut history[slot]);
            let (mut flux, mut bass, mut low, mut bright) = (0f32, 0f32, 0f32, 0f32);
            let mut octaves = [0f32; OCTAVES];
            if out.onset.len() >= lag {
                for (b, (now, before)) in history[slot].iter().zip(&history[previous]).enumerate() {
                    let rise = (now - before).max(0.0);
                    flux += rise;
                    bright += rise * bands.width[b];
                    octaves[bands.octave[b]] += rise;
                    if b < bands.bass_count {
                        bass += rise;
                    }
                    if b < bands.low_count {
                        low += rise;
                    }
                }
            }
            out.onset.push(flux);
            out.bass_onset.push(bass);
            out.low_onset.push(low);
            out.bright_onset.push(bright);
            out.octave_onset.extend_from_slice(&octaves);
            out.octave_level.extend_from_slice(&octave_levels(&history[slot], &bands.octave));
            out.bands.extend_from_slice(&history[slot]);
            out.k_power.push(weighted_sum(p, &k_gain));
            let mut chroma = [0f32; 12];
            for (p, &class) in p[chroma_bins.clone()].iter().zip(&pitch_class[chroma_bins.clone()]) {
                chroma[class as usize] += p;
            }
            out.chroma.extend_from_slice(&chroma);
        }
        frame += pair;
    }
    out
}

/// The mean of the log magnitudes `spectrum` of the bands in each octave, `octave` giving
/// each band's (an octave without bands reads 0). The live front end's too.
pub(crate) fn octave_levels(spectrum: &[f32], octave: &[usize]) -> [f32; OCTAVES] {
    let mut sums = [0f32; OCTAVES];
    let mut counts = [0u32; OCTAVES];
    for (&value, &o) in spectrum.iter().zip(octave) {
        sums[o] += value;
        counts[o] += 1;
    }
    std::array::from_fn(|o| sums[o] / counts[o].max(1) as f32)
}

/// Σ a·b in eight lanes (the per-frame loudness sum: one lane would wait on each add).
fn weighted_sum(a: &[f32], b: &[f32]) -> f32 {
    let mut lanes = [0f32; 8];
    let (a_chunks, b_chunks) = (a.chunks_exact(8), b.chunks_exact(8));
    let tail: f32 = a_chunks.remainder().iter().zip(b_chunks.remainder()).map(|(x, y)| x * y).sum();
    for (x, y) in a_chunks.zip(b_chunks) {
        for k in 0..8 {
            lanes[k] += x[k] * y[k];
        }
    }
    lanes.iter().sum::<f32>() + tail
}

/// The power-of-two window length nearest to `seconds` at `rate` (at least 64 samples).
fn window_size(rate: f64, seconds: f64) -> usize {
    let exact = (rate * seconds).max(64.0);
    1usize << exact.log2().round() as u32
}

/// Chroma range: below it bins are too coarse for pitch, above it overtones dominate.
const CHROMA_HZ: (f64, f64) = (80.0, 5000.0);

/// The pitch class (0 = A) of every bin in the chroma range, 12 elsewhere.
fn pitch_classes(size: usize, rate: f64) -> Vec<u8> {
    (0..=size / 2)
        .map(|k| {
            let f = k as f64 * rate / size as f64;
            if f < CHROMA_HZ.0 || f > CHROMA_HZ.1 {
                12
            } else {
                ((12.0 * (f / 440.0).log2()).round().rem_euclid(12.0)) as u8
            }
        })
        .collect()
}

fn hann(size: usize) -> Vec<f32> {
    (0..size).map(|n| (0.5 - 0.5 * (2.0 * PI * n as f64 / size as f64).cos()) as f32).collect()
}

/// Rectangular log-frequency bands over FFT bins.
struct FilterBank {
    /// The bins of each band, in order (bands are runs of neighbouring bins).
    bins: Vec<std::ops::Range<usize>>,
    count: usize,
    /// Bins in each band.
    width: Vec<f32>,
    /// The octave above `min_hz` each band starts in, at most `OCTAVES - 1`.
    octave: Vec<usize>,
    bass_count: usize,
    low_count: usize,
}

impl FilterBank {
    fn new(size: usize, rate: f64, config: &AutoParams) -> Self {
        let max_hz = config.max_hz.min(rate / 2.0);
        let mut band_of_bin = vec![usize::MAX; size / 2 + 1];
        let mut count = 0;
        let mut bass_count = 0;
        let mut low_count = 0;
        let mut last_raw = None;
        let mut octave = Vec::new();
        for (k, slot) in band_of_bin.iter_mut().enumerate().skip(1) {
            let f = k as f64 * rate / size as f64;
            if f < config.min_hz || f > max_hz {
                continue;
            }
            // Bands narrower than a bin merge with their neighbour: renumber consecutively.
            let raw = (config.bands_per_octave * (f / config.min_hz).log2()).floor() as i64;
            if last_raw != Some(raw) {
                last_raw = Some(raw);
                count += 1;
                octave.push(((f / config.min_hz).log2().floor() as usize).min(OCTAVES - 1));
                if f < config.bass_max_hz {
                    bass_count = count;
                }
                if f < config.phase_bass_hz {
                    low_count = count;
                }
            }
            *slot = count - 1;
        }
        let mut bins = vec![0..0; count];
        for (k, &band) in band_of_bin.iter().enumerate().filter(|(_, b)| **b != usize::MAX) {
            if bins[band].is_empty() {
                bins[band] = k..k;
            }
            bins[band].end = k + 1;
        }
        let width = bins.iter().map(|r| r.len() as f32).collect();
        Self { bins, count, width, octave, bass_count, low_count }
    }

    /// Log-compressed band magnitudes `ln(1 + sqrt(band power))` of one power spectrum.
    fn log_magnitudes(&self, power: &[f32], out: &mut [f32]) {
        for (v, bins) in out.iter_mut().zip(&self.bins) {
            *v = power[bins.clone()].iter().sum::<f32>().sqrt().ln_1p();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> AutoParams {
        AutoParams {
            frame_rate: 100.0,
            window_seconds: 0.046,
            min_hz: 30.0,
            max_hz: 16_000.0,
            bands_per_octave: 6.0,
            bass_max_hz: 200.0,
            flux_lag: 2,
            ..AutoParams::default()
        }
    }

    #[test]
    fn window_sizes_follow_the_sample_rate() {
        assert_eq!(window_size(44_100.0, 0.046), 2048);
        assert_eq!(window_size(22_050.0, 0.046), 1024);
        assert_eq!(window_size(48_000.0, 0.046), 2048);
        assert_eq!(window_size(1_000.0, 0.046), 64);
    }

    #[test]
    fn a_click_gives_one_flux_peak_and_sine_power_is_its_mean_square() {
        let rate = 44_100;
        let mut samples: Vec<f32> =
            (0..rate * 2).map(|n| 0.5 * (2.0 * std::f32::consts::PI * 997.0 * n as f32 / rate as f32).sin()).collect();
        for s in samples.iter_mut().skip(rate as usize).take(200) {
            *s += 0.4;
        }
        let f = analyze_frames(&samples, rate, 0.9, &config());
        assert_eq!(f.onset.len(), 200);
        let peak = (0..f.onset.len()).max_by(|&a, &b| f.onset[a].total_cmp(&f.onset[b])).unwrap();
        assert!((99..=102).contains(&peak), "flux peak at frame {peak}");
        // K-weighting is about +0.7 dB at 1 kHz; mean square of a 0.5 sine is 0.125.
        let ms = f.k_power[50];
        assert!((ms / 0.125 - 1.17).abs() < 0.05, "k power {ms}");
    }

    #[test]
    fn the_bright_flux_weighs_noise_over_a_bass_note() {
        // A 60 Hz note (20 ms attack) at 0.5 s, then a white-noise burst (a hi-hat) at 1.5 s.
        let rate = 44_100;
        let mut noise = crate::synth::Noise::new(3);
        let samples: Vec<f32> = (0..rate * 2)
            .map(|n| {
                let t = n as f32 / rate as f32;
                let attack = ((t - 0.5) / 0.02).clamp(0.0, 1.0);
                let note = if t < 1.0 { 0.5 * attack * (std::f32::consts::TAU * 60.0 * t).sin() } else { 0.0 };
                let hat = if (1.5..1.55).contains(&t) { 0.3 * noise.next_f32() } else { 0.0 };
                note + hat
            })
            .collect();
        let f = analyze_frames(&samples, rate, 0.5, &config());
        let peak = |curve: &[f32], from: usize| curve[from..from + 10].iter().copied().fold(0.0, f32::max);
        // Bright over full-band flux: small for the note, large for the noise.
        let note = peak(&f.bright_onset, 48) / peak(&f.onset, 48);
        let hat = peak(&f.bright_onset, 148) / peak(&f.onset, 148);
        assert!(hat > 5.0 * note, "note {note}, hat {hat}");
    }
}
