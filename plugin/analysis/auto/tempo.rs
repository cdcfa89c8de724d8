//! Tempo: a windowed autocorrelation tempogram of the onset curve, weighted by a
//! log-Gaussian perceptual tempo prior (Ellis 2007, after Moelants' preferred
//! tempo near 120 BPM), gives the main tempo and its candidates; a Viterbi path
//! through the tempogram with a penalty on tempo jumps gives the local beat period
//! the beat tracker follows, so tempo changes are tracked. The path's prior is
//! the perceptual one times the song's own tempo salience, so a section with a
//! strong dotted or triplet pulse does not pull the path off the song's tempi.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Weights of the autocorrelation at 1, 2, 3 and 4 beat periods in a period's score.
const COMB_WEIGHTS: [f32; 4] = [1.0, 0.5, 0.25, 0.5];

/// Weight of the autocorrelation at half the beat period: a true beat is usually
/// subdivided in two, while a dotted (1.5-beat) pulse is not.
const HALF_WEIGHT: f32 = 0.5;

/// Tempo estimation constants.
#[derive(Clone, Copy, Debug)]
pub struct TempoConfig {
    pub frame_rate: f64,
    pub min_bpm: f64,
    pub max_bpm: f64,
    /// Centre of the tempo prior, BPM.
    pub prior_bpm: f64,
    /// Standard deviation of the prior, octaves.
    pub prior_octaves: f64,
    /// Length and hop of the tempogram windows, seconds.
    pub window_seconds: f64,
    pub hop_seconds: f64,
    /// Cost of a local tempo change of one octave between neighbouring windows,
    /// in units of a window's best normalised score.
    pub change_penalty: f64,
}

/// The tempo found in one onset curve.
#[derive(Clone, Debug)]
pub struct TempoEstimate {
    /// Global beat period in frames (fractional).
    pub period: f64,
    /// Candidate tempi (BPM, weight), best first; weights sum to 1.
    pub candidates: Vec<(f64, f64)>,
    /// Local beat period in frames at every frame of the onset curve.
    pub local_period: Vec<f32>,
    /// The tempogram the local periods are read from, for paths within other ranges.
    pub tempogram: Tempogram,
}

/// The comb-filtered autocorrelation of each window and the prior of the local tempo.
#[derive(Clone, Debug)]
pub struct Tempogram {
    /// One row of `lags` values per window.
    rows: Vec<f32>,
    lags: usize,
    /// Frame at the centre of each window.
    centres: Vec<usize>,
    /// Prior of the local period at each lag (perceptual prior × song salience).
    prior: Vec<f64>,
    min_lag: usize,
    max_lag: usize,
    change_penalty: f64,
    frames: usize,
}

impl Tempogram {
    /// The local beat period (frames) at every frame along the best path through
    /// the tempogram restricted to periods `shortest..=longest` frames.
    pub fn local_period_within(&self, shortest: f64, longest: f64) -> Vec<f32> {
        let lo = (shortest.floor() as usize).clamp(self.min_lag, self.max_lag);
        let hi = (longest.ceil() as usize).clamp(lo, self.max_lag);
        let path = viterbi_periods(&self.rows, self.lags, &self.prior, lo, hi, self.change_penalty);
        interpolate_path(&path, &self.centres, self.frames)
    }

    /// The shortest and longest periods searched, frames.
    pub fn lag_range(&self) -> (usize, usize) {
        (self.min_lag, self.max_lag)
    }
}

/// Estimates the tempo of `onset` (a normalised onset-strength curve).
pub fn estimate(onset: &[f32], config: &TempoConfig) -> TempoEstimate {
    let fps = config.frame_rate;
    let min_lag = ((60.0 * fps / config.max_bpm).floor() as usize).max(2);
    let max_lag = ((60.0 * fps / config.min_bpm).ceil() as usize).max(min_lag + 2);
    let window = ((config.window_seconds * fps).round() as usize).max(max_lag + 1);
    let hop = ((config.hop_seconds * fps).round() as usize).max(1);
    let lags = max_lag + 2; // one spare lag on each side for interpolation
    let prior: Vec<f64> = (0..lags)
        .map(|lag| {
            if lag == 0 {
                return 0.0;
            }
            let octaves = (60.0 * fps / lag as f64 / config.prior_bpm).log2() / config.prior_octaves;
            (-0.5 * octaves * octaves).exp()
        })
        .collect();

    // Tempogram: one autocorrelation per window (by FFT), normalised by its energy,
    // then a comb over the beat's multiples so a period scores high only when the
    // bar-level periodicities agree with it.
    let combs = COMB_WEIGHTS.len();
    let acf_lags = combs * (max_lag + 1) + 1;
    let size = (window + acf_lags).next_power_of_two();
    let mut planner = FftPlanner::<f32>::new();
    let forward = planner.plan_fft_forward(size);
    let inverse = planner.plan_fft_inverse(size);
    let mut buffer = vec![Complex::default(); size];
    let mut scratch =
        vec![Complex::default(); forward.get_inplace_scratch_len().max(inverse.get_inplace_scratch_len())];
    let mut acf = vec![0f32; acf_lags];
    let centres: Vec<usize> = (0..onset.len().div_ceil(hop).max(1)).map(|k| k * hop).collect();
    let mut tempogram = vec![0f32; centres.len() * lags];
    let mut global = vec![0f64; lags];
    for (k, &centre) in centres.iter().enumerate() {
        let start = centre.saturating_sub(window / 2);
        let end = (start + window).min(onset.len());
        buffer.fill(Complex::default());
        for (slot, &v) in buffer.iter_mut().zip(&onset[start..end]) {
            slot.re = v;
        }
        forward.process_with_scratch(&mut buffer, &mut scratch);
        buffer.iter_mut().for_each(|z| *z = Complex::new(z.norm_sqr(), 0.0));
        inverse.process_with_scratch(&mut buffer, &mut scratch);
        let energy = buffer[0].re;
        if energy <= 0.0 {
            continue;
        }
        for (lag, a) in acf.iter_mut().enumerate() {
            *a = (buffer[lag].re / energy).max(0.0);
        }
        let row = &mut tempogram[k * lags..(k + 1) * lags];
        for (lag, r) in row.iter_mut().enumerate().skip(1) {
            let multiples: f32 = COMB_WEIGHTS.iter().enumerate().map(|(m, w)| w * acf[(m + 1) * lag]).sum();
            // The half period (the subdivision) at a fractional lag for odd periods.
            let half = 0.5 * (acf[lag / 2] + acf[lag.div_ceil(2)]);
            *r = multiples + HALF_WEIGHT * half;
        }
        for (g, r) in global.iter_mut().zip(row.iter()) {
            *g += f64::from(*r);
        }
    }

    let weighted: Vec<f64> = global.iter().zip(&prior).map(|(g, p)| g * p).collect();
    let peaks = local_maxima(&weighted, min_lag, max_lag);
    let best = peaks.iter().copied().max_by(|&a, &b| weighted[a].total_cmp(&weighted[b])).unwrap_or(min_lag);
    let period = refine(&weighted, best);
    let total: f64 = peaks.iter().map(|&p| weighted[p].max(0.0)).sum();
    let mut candidates: Vec<(f64, f64)> = peaks
        .iter()
        .map(|&p| (60.0 * fps / refine(&weighted, p), if total > 0.0 { weighted[p].max(0.0) / total } else { 0.0 }))
        .collect();
    candidates.sort_by(|a, b| b.1.total_cmp(&a.1));
    candidates.truncate(5);

    // The local tempo's prior: the perceptual prior times the song's own
    // (prior-weighted) tempo salience, so a section leaves the tempi the song
    // dwells on only when its own evidence is strong (an empirical prior).
    let top = weighted.iter().copied().fold(0.0, f64::max);
    let local_prior: Vec<f64> =
        prior.iter().zip(&weighted).map(|(p, w)| if top > 0.0 { p * w.max(0.0) / top } else { *p }).collect();
    let tempogram = Tempogram {
        rows: tempogram,
        lags,
        centres,
        prior: local_prior,
        min_lag,
        max_lag,
        change_penalty: config.change_penalty,
        frames: onset.len(),
    };
    let local_period = tempogram.local_period_within(min_lag as f64, max_lag as f64);
    TempoEstimate { period, candidates, local_period, tempogram }
}

/// Indices of local maxima of `v` in `lo..=hi`.
fn local_maxima(v: &[f64], lo: usize, hi: usize) -> Vec<usize> {
    (lo..=hi).filter(|&i| v[i] > 0.0 && v[i] >= v[i - 1] && v[i] > v[i + 1]).collect()
}

/// Parabolic interpolation of a peak at integer `i`.
fn refine(v: &[f64], i: usize) -> f64 {
    if i == 0 || i + 1 >= v.len() {
        return i as f64;
    }
    let (a, b, c) = (v[i - 1], v[i], v[i + 1]);
    let denom = a - 2.0 * b + c;
    if denom.abs() < 1e-12 { i as f64 } else { i as f64 + (0.5 * (a - c) / denom).clamp(-0.5, 0.5) }
}

/// The most likely sequence of beat periods (fractional frames), one per tempogram row.
fn viterbi_periods(
    tempogram: &[f32],
    lags: usize,
    prior: &[f64],
    min_lag: usize,
    max_lag: usize,
    change_penalty: f64,
) -> Vec<f64> {
    let rows = tempogram.len() / lags;
    let states = max_lag - min_lag + 1;
    // Transition cost between every pair of lags, proportional to the octave distance.
    let cost: Vec<f64> = (0..states * states)
        .map(|ij| {
            let (i, j) = (ij / states, ij % states);
            change_penalty * (((min_lag + i) as f64) / ((min_lag + j) as f64)).log2().abs()
        })
        .collect();
    let mut score = vec![0f64; states];
    let mut next = vec![0f64; states];
    let mut back = vec![0u16; rows * states];
    let mut emission = vec![0f64; states];
    for r in 0..rows {
        let row = &tempogram[r * lags..(r + 1) * lags];
        for (s, e) in emission.iter_mut().enumerate() {
            *e = f64::from(row[min_lag + s]).max(0.0) * prior[min_lag + s];
        }
        let top = emission.iter().copied().fold(0.0, f64::max);
        if top > 0.0 {
            emission.iter_mut().for_each(|e| *e /= top);
        }
        for s in 0..states {
            let (mut best, mut arg) = (f64::NEG_INFINITY, 0);
            for (p, sc) in score.iter().enumerate() {
                let v = sc - cost[s * states + p];
                if v > best {
                    best = v;
                    arg = p;
                }
            }
            next[s] = best + emission[s];
            back[r * states + s] = arg as u16;
        }
        std::mem::swap(&mut score, &mut next);
    }
    let mut state = (0..states).max_by(|&a, &b| score[a].total_cmp(&score[b])).unwrap_or(0);
    let mut path = vec![0f64; rows];
    for r in (0..rows).rev() {
        let row: Vec<f64> = tempogram[r * lags..(r + 1) * lags].iter().map(|&v| f64::from(v)).collect();
        path[r] = refine(&row, min_lag + state);
        state = usize::from(back[r * states + state]);
    }
    path
}

/// Piecewise-linear local period at every frame from the per-window path.
fn interpolate_path(path: &[f64], centres: &[usize], frames: usize) -> Vec<f32> {
    let mut out = Vec::with_capacity(frames);
    let mut k = 0;
    for t in 0..frames {
        while k + 1 < centres.len() && centres[k + 1] <= t {
            k += 1;
        }
        let value = if k + 1 < centres.len() {
            let u = (t - centres[k]) as f64 / (centres[k + 1] - centres[k]) as f64;
            path[k] + u * (path[k + 1] - path[k])
        } else {
            path[k]
        };
        out.push(value as f32);
    }
    out
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// The tempo estimator's settings at 100 onset frames a second, for tests.
    pub(crate) fn config() -> TempoConfig {
        TempoConfig {
            frame_rate: 100.0,
            min_bpm: 40.0,
            max_bpm: 240.0,
            prior_bpm: 120.0,
            prior_octaves: 1.0,
            window_seconds: 8.0,
            hop_seconds: 1.0,
            change_penalty: 2.0,
        }
    }

    /// An onset curve with a unit pulse every `period` frames, `count` times per segment.
    fn pulses(segments: &[(usize, usize)]) -> Vec<f32> {
        let mut onset = Vec::new();
        for &(period, count) in segments {
            for _ in 0..count {
                onset.push(1.0);
                onset.extend(std::iter::repeat_n(0.0, period - 1));
            }
        }
        onset
    }

    #[test]
    fn finds_a_constant_tempo() {
        // 100 frames per second, a pulse every 50 frames: 120 BPM.
        let t = estimate(&pulses(&[(50, 40)]), &config());
        assert!((60.0 * 100.0 / t.period - 120.0).abs() < 1.0, "{}", t.period);
        assert!((t.candidates[0].0 - 120.0).abs() < 1.0);
    }

    #[test]
    fn the_local_period_follows_a_tempo_change() {
        // 30 s at 120 BPM, then 30 s at 150 BPM.
        let t = estimate(&pulses(&[(50, 60), (40, 75)]), &config());
        assert!((t.local_period[1000] - 50.0).abs() < 1.0, "{}", t.local_period[1000]);
        assert!((t.local_period[5000] - 40.0).abs() < 1.0, "{}", t.local_period[5000]);
    }
}
