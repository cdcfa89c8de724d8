//! The thesis's dynamics extraction (§3.3): 1-second windows, the
//! autocorrelation of each, and the 50 highest and 50 lowest positions.
//!
//! The thesis takes the maximum of each window's |autocorrelation| (through
//! the power spectrum). That maximum is always lag 0, the window's energy
//! (`|r[k]| ≤ r[0]` by Cauchy–Schwarz), so it is computed here directly as a sum of
//! squares — the same number without an FFT — which lets the window slide at
//! the animation rate (≥ 30 Hz) instead of jumping a second.
//! The thesis also lists each window's *minimum* |autocorrelation|; that is a
//! near-zero crossing in every window of real audio and says nothing about
//! loudness, so the softest positions here are the windows of least energy.
//!
//! The thesis gives no rule for its levels 1..5; here the energy in dB is cut
//! into five equal steps between its 5th and 95th percentiles over the song.
//! The 50 loudest (softest) positions are taken greedily, at least one window
//! apart — the thesis's distinct windows — and from above (below) the median,
//! so a short song does not list one moment as both. Crescendo and
//! decrescendo spans join each soft position to the loud one that follows it,
//! and each loud one to the soft one that follows.

use crate::analysis::{Dynamics, DynamicsChange, DynamicsSpan};

/// Positions listed at each end.
pub const POSITIONS: usize = 50;
/// Window length in seconds.
const WINDOW_S: f64 = 1.0;
/// Below this spread of dB the song counts as level 3 throughout.
const FLAT_DB: f32 = 0.5;
/// Floor of the loudness curve (silence), dB.
const FLOOR_DB: f32 = -120.0;

/// Dynamics of `samples` at `rate` values per second.
pub fn extract(samples: &[f32], sample_rate: f64, rate: f64) -> Dynamics {
    let duration = samples.len() as f64 / sample_rate;
    let count = (duration * rate).ceil().max(1.0) as usize;
    let loudness = window_energy_db(samples, sample_rate, rate, count);
    let levels = quantise(&loudness);
    let spacing = (WINDOW_S * rate).round().max(1.0) as usize;
    let mut sorted: Vec<f32> = loudness.clone();
    sorted.sort_by(f32::total_cmp);
    let median = sorted[sorted.len() / 2];
    let loudest = separated_extremes(&loudness, spacing, |a, b| b.total_cmp(&a), |v| v > median);
    let softest = separated_extremes(&loudness, spacing, |a, b| a.total_cmp(&b), |v| v < median);
    let to_seconds = |frames: &[usize]| frames.iter().map(|&i| i as f64 / rate).collect::<Vec<f64>>();
    let spans = spans(&loudest, &softest, rate);
    Dynamics { rate, levels, loudness, loudest: to_seconds(&loudest), softest: to_seconds(&softest), spans }
}

/// Mean power in dB of the 1 s window centred on each of `count` times `i / rate`.
/// The song is summed in blocks of `1 / rate` seconds first (a few floats per
/// second, so an hour of audio needs no second copy), and each window adds up
/// the blocks it covers.
fn window_energy_db(samples: &[f32], sample_rate: f64, rate: f64, count: usize) -> Vec<f32> {
    let block_of = |n: usize| ((n as f64 * rate / sample_rate) as usize).min(count - 1);
    let mut energy = vec![0.0f64; count];
    let mut length = vec![0usize; count];
    for (n, &s) in samples.iter().enumerate() {
        let b = block_of(n);
        energy[b] += f64::from(s) * f64::from(s);
        length[b] += 1;
    }
    let mut prefix_energy = Vec::with_capacity(count + 1);
    let mut prefix_length = Vec::with_capacity(count + 1);
    let (mut e, mut l) = (0.0f64, 0usize);
    prefix_energy.push(e);
    prefix_length.push(l);
    for (block_energy, block_length) in energy.iter().zip(&length) {
        e += block_energy;
        l += block_length;
        prefix_energy.push(e);
        prefix_length.push(l);
    }
    // Blocks on each side of the centre block: half a window.
    let half = ((WINDOW_S * rate - 1.0) / 2.0).round().max(0.0) as usize;
    (0..count)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(half), (i + half + 1).min(count));
            let samples = prefix_length[hi] - prefix_length[lo];
            if samples == 0 {
                return FLOOR_DB;
            }
            let power = (prefix_energy[hi] - prefix_energy[lo]) / samples as f64;
            if power > 0.0 { ((10.0 * power.log10()) as f32).max(FLOOR_DB) } else { FLOOR_DB }
        })
        .collect()
}

/// Levels 1..=5: five equal dB steps between the 5th and 95th percentiles.
fn quantise(loudness: &[f32]) -> Vec<u8> {
    let mut sorted = loudness.to_vec();
    sorted.sort_by(f32::total_cmp);
    let at = |q: f64| sorted[((sorted.len() - 1) as f64 * q).round() as usize];
    let (lo, hi) = (at(0.05), at(0.95));
    if hi - lo < FLAT_DB {
        return vec![3; loudness.len()];
    }
    loudness.iter().map(|&db| (1.0 + 5.0 * (db - lo) / (hi - lo)).floor().clamp(1.0, 5.0) as u8).collect()
}

/// Up to [`POSITIONS`] indices, best first by `order`, each at least `spacing`
/// from those already taken and passing `keep`.
fn separated_extremes(
    values: &[f32],
    spacing: usize,
    order: impl Fn(f32, f32) -> std::cmp::Ordering,
    keep: impl Fn(f32) -> bool,
) -> Vec<usize> {
    let mut indices: Vec<usize> = (0..values.len()).filter(|&i| keep(values[i])).collect();
    indices.sort_by(|&a, &b| order(values[a], values[b]).then(a.cmp(&b)));
    let mut taken: Vec<usize> = Vec::with_capacity(POSITIONS);
    for i in indices {
        if taken.len() == POSITIONS {
            break;
        }
        if taken.iter().all(|&t| t.abs_diff(i) >= spacing) {
            taken.push(i);
        }
    }
    taken
}

/// Crescendo from each soft position to the next loud one, decrescendo from
/// each loud position to the next soft one (time order).
fn spans(loudest: &[usize], softest: &[usize], rate: f64) -> Vec<DynamicsSpan> {
    let mut marks: Vec<(usize, bool)> =
        loudest.iter().map(|&i| (i, true)).chain(softest.iter().map(|&i| (i, false))).collect();
    marks.sort_unstable();
    marks
        .windows(2)
        .filter(|pair| pair[0].1 != pair[1].1)
        .map(|pair| DynamicsSpan {
            start: pair[0].0 as f64 / rate,
            end: pair[1].0 as f64 / rate,
            kind: if pair[1].1 { DynamicsChange::Crescendo } else { DynamicsChange::Decrescendo },
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rustfft::FftPlanner;
    use rustfft::num_complex::Complex;

    #[test]
    fn autocorrelation_maximum_is_the_window_energy() {
        let mut noise = crate::synth::Noise::new(3);
        let window: Vec<f32> = (0..4096).map(|n| noise.next_f32() * (n as f32 / 4096.0)).collect();
        let mut spectrum: Vec<Complex<f32>> = window.iter().map(|&x| Complex::new(x, 0.0)).collect();
        let mut planner = FftPlanner::new();
        planner.plan_fft_forward(4096).process(&mut spectrum);
        spectrum.iter_mut().for_each(|c| *c = Complex::new(c.norm_sqr(), 0.0));
        planner.plan_fft_inverse(4096).process(&mut spectrum);
        let max = spectrum[..2048].iter().map(|c| c.re.abs() / 4096.0).fold(0.0f32, f32::max);
        let energy: f32 = window.iter().map(|x| x * x).sum();
        assert!((max - energy).abs() < 1e-3 * energy);
    }

    #[test]
    fn a_swell_gives_levels_positions_and_spans() {
        // 20 s: quiet, loud, quiet (a crescendo then a decrescendo).
        let rate = 8_000.0;
        let mut noise = crate::synth::Noise::new(1);
        let samples: Vec<f32> = (0..160_000)
            .map(|n| {
                let t = n as f64 / rate;
                let gain = 0.01 + 0.5 * (-(t - 10.0).powi(2) / 8.0).exp();
                noise.next_f32() * gain as f32
            })
            .collect();
        let d = extract(&samples, rate, 30.0);
        assert_eq!(d.levels.len(), 600);
        assert_eq!((d.level_at(0.5), d.level_at(10.0), d.level_at(19.5)), (1, 5, 1));
        assert!((d.loudest[0] - 10.0).abs() < 0.2, "{:?}", d.loudest);
        assert!(d.softest[0] < 3.0 || d.softest[0] > 17.0);
        assert!(d.loudest.len() <= POSITIONS && d.softest.len() <= POSITIONS);
        assert!(d.loudest.iter().all(|t| !d.softest.contains(t)));
        let kinds: Vec<_> = d.spans.iter().map(|s| s.kind).collect();
        assert!(kinds.contains(&DynamicsChange::Crescendo) && kinds.contains(&DynamicsChange::Decrescendo));
        let rise = d.spans.iter().find(|s| s.kind == DynamicsChange::Crescendo).unwrap();
        assert!(rise.start < rise.end && rise.end <= 11.0);
    }

    #[test]
    fn silence_is_flat_level_three_and_finite() {
        let d = extract(&vec![0.0; 10_000], 44_100.0, 30.0);
        assert!(d.levels.iter().all(|&l| l == 3));
        assert!(d.loudness.iter().all(|v| v.is_finite()));
        assert!(d.loudest.is_empty() && d.softest.is_empty() && d.spans.is_empty());
    }
}
