//! A learned beat activation: a small dilated convolutional network (a temporal
//! convolutional network, as in Davies & Böck 2019) reads the log band spectrogram and
//! says, frame by frame, how likely a beat is there. Unlike the onset strength, it has
//! learned from the development sets' exact grids that a loud off-beat bass or hi-hat is
//! not a beat. Fitted by `tools/activation/train.py`; weights in `activation_weights.rs`.

use super::activation_weights as w;

/// Channels of every hidden layer.
pub(crate) const CHANNELS: usize = w::CHANNELS;
/// Bands the network reads (the filterbank's at 44.1 kHz or more; at lower sample rates
/// the missing top bands read silence).
pub(crate) const BANDS: usize = w::BANDS;

type Row = [f32; CHANNELS];

/// One convolution: `weights[k][i]` is the row of output weights of input `i` at tap `k`.
struct Layer<'a, const I: usize> {
    weights: &'a [[Row; I]; 3],
    bias: &'a Row,
    dilation: usize,
}

/// ELU, the network's nonlinearity: `x` above 0, `exp(x) - 1` below. The exponential is a
/// polynomial (relative error about 1e-7) that every lane computes at once: libm's
/// `expm1f`, called for each value, took longer than the convolutions.
fn elu(x: f32) -> f32 {
    // Round to nearest by the float adder: 1.5 · 2^23 leaves no fraction bits.
    const ROUND: f32 = 12_582_912.0;
    let negative = x.clamp(-80.0, 0.0);
    let n = (negative * std::f32::consts::LOG2_E + ROUND) - ROUND;
    // Cody and Waite's two-part ln 2 keeps the reduced argument exact.
    let r = negative - n * 0.693_145_75 - n * 1.428_606_8e-6;
    let p = 1.0 + r * (1.0 + r * (0.5 + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0))))));
    let scale = f32::from_bits(((n as i32 + 127) << 23) as u32);
    if x > 0.0 { x } else { p * scale - 1.0 }
}

/// The beat activation (0..1) of each frame of `bands` (`count` log magnitudes per frame).
pub(crate) fn beat_activation(bands: &[f32], count: usize) -> Vec<f32> {
    let frames = bands.len().checked_div(count).unwrap_or(0);
    // Input: each band's log magnitude and its rise over two frames.
    let input: Vec<[f32; 2 * BANDS]> = (0..frames)
        .map(|t| {
            let mut row = [0f32; 2 * BANDS];
            let now = &bands[t * count..t * count + count.min(BANDS)];
            let before = &bands[t.saturating_sub(2) * count..][..count.min(BANDS)];
            for (b, (&n, &p)) in now.iter().zip(before).enumerate() {
                row[b] = n;
                row[BANDS + b] = (n - p).max(0.0);
            }
            row
        })
        .collect();
    let mut h = vec![[0f32; CHANNELS]; frames];
    let first = Layer { weights: &w::INPUT_WEIGHTS, bias: &w::INPUT_BIAS, dilation: 1 };
    convolve(&input, &mut h, &first, |_, y| elu(y));
    let mut next = vec![[0f32; CHANNELS]; frames];
    for (layer, &dilation) in w::DILATIONS.iter().enumerate() {
        let hidden = Layer { weights: &w::LAYER_WEIGHTS[layer], bias: &w::LAYER_BIAS[layer], dilation };
        convolve(&h, &mut next, &hidden, |x, y| x + elu(y));
        std::mem::swap(&mut h, &mut next);
    }
    h.iter()
        .map(|row| {
            let logit = w::OUTPUT_BIAS + row.iter().zip(&w::OUTPUT_WEIGHTS).map(|(a, b)| a * b).sum::<f32>();
            1.0 / (1.0 + (-logit).exp())
        })
        .collect()
}

/// One layer: `out[t] = f(in[t], bias + Σ_k weights[k] · in[t + (k - 1) · dilation])`,
/// zero outside the song.
fn convolve<const I: usize>(input: &[[f32; I]], out: &mut [Row], layer: &Layer<I>, f: impl Fn(f32, f32) -> f32) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2, the one feature the copy is compiled for. Without FMA
        // the sums are the same IEEE operations as the portable copy's, so every CPU gives
        // the same activation.
        unsafe { convolve_avx2(input, out, layer, f) };
        return;
    }
    convolve_portable(input, out, layer, f);
}

/// [`convolve`] compiled for AVX2: eight lanes at a time instead of four.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn convolve_avx2<const I: usize>(input: &[[f32; I]], out: &mut [Row], layer: &Layer<I>, f: impl Fn(f32, f32) -> f32) {
    convolve_portable(input, out, layer, f);
}

#[inline(always)]
fn convolve_portable<const I: usize>(
    input: &[[f32; I]],
    out: &mut [Row],
    layer: &Layer<I>,
    f: impl Fn(f32, f32) -> f32,
) {
    let Layer { weights, bias, dilation } = *layer;
    let frames = input.len();
    for (t, slot) in out.iter_mut().enumerate() {
        let mut acc = *bias;
        for (k, taps) in weights.iter().enumerate() {
            let Some(source) = (t + k * dilation).checked_sub(dilation).filter(|&s| s < frames) else { continue };
            for (&x, row) in input[source].iter().zip(taps) {
                // Half the input rises are zero.
                if x == 0.0 {
                    continue;
                }
                for (a, &wo) in acc.iter_mut().zip(row) {
                    *a += x * wo;
                }
            }
        }
        // The residual input is the same frame's hidden row where the layer keeps the width.
        let residual = |o: usize| if I == CHANNELS { input[t][o] } else { 0.0 };
        for (o, value) in slot.iter_mut().enumerate() {
            *value = f(residual(o), acc[o]);
        }
    }
}

/// Whether the network can read the front end of `params` (the default's, which it was
/// fitted on, with at most its `BANDS` bands: fewer at low sample rates).
pub(crate) fn fits(params: &super::AutoParams, band_count: usize) -> bool {
    let fitted = super::AutoParams::default();
    band_count <= BANDS
        && params.frame_rate == fitted.frame_rate
        && params.window_seconds == fitted.window_seconds
        && params.min_hz == fitted.min_hz
        && params.bands_per_octave == fitted.bands_per_octave
        && params.flux_lag == fitted.flux_lag
}

/// The activation divided by its RMS: the unit scale of the onset strength, which the
/// tracker's tightness refers to.
pub(crate) fn normalised(activation: &[f32]) -> Vec<f32> {
    let n = activation.len().max(1) as f64;
    let rms = (activation.iter().map(|&v| f64::from(v).powi(2)).sum::<f64>() / n).sqrt().max(1e-9);
    activation.iter().map(|&v| (f64::from(v) / rms) as f32).collect()
}

/// How sure the activation is of `beats` (frames): its mean peak at them over its mean
/// peak halfway between them. A network that has not learned this music's beats gives
/// about as much to both.
pub(crate) fn contrast(activation: &[f32], beats: &[usize]) -> f64 {
    let peak = |at: usize| {
        let range = at.saturating_sub(2)..(at + 3).min(activation.len());
        f64::from(activation.get(range).unwrap_or_default().iter().fold(0f32, |m, &v| m.max(v)))
    };
    let mean = |values: Vec<f64>| values.iter().sum::<f64>() / values.len().max(1) as f64;
    let on = mean(beats.iter().map(|&b| peak(b)).collect());
    let halfway = mean(beats.windows(2).map(|w| peak((w[0] + w[1]) / 2)).collect());
    on / halfway.max(1e-6)
}

/// Frames a beat may move to reach the onset strength's peak.
const ONSET_REACH: usize = 2;

/// Each beat moved to the strongest frame of `onset` within two frames: the network places
/// a beat within a frame or two, the onset strength in the frame its sound starts in (which
/// the bar position's chord and bass windows begin with).
pub(crate) fn onto_onsets(beats: &[usize], onset: &[f32]) -> Vec<usize> {
    beats
        .iter()
        .map(|&b| {
            let range = b.saturating_sub(ONSET_REACH)..(b + ONSET_REACH + 1).min(onset.len());
            range.fold(b, |best, f| if onset[f] > onset.get(best).copied().unwrap_or(f32::MIN) { f } else { best })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::auto::AutoParams;

    #[test]
    fn the_contrast_is_the_activation_at_the_beats_over_halfway() {
        // Peaks of 0.8 every 50 frames from frame 10, 0.2 halfway between them.
        let mut activation = vec![0.0f32; 500];
        for k in 0..10 {
            activation[10 + 50 * k] = 0.8;
            activation[35 + 50 * k] = 0.2;
        }
        let beats: Vec<usize> = (0..9).map(|k| 10 + 50 * k).collect();
        assert!((contrast(&activation, &beats) - 4.0).abs() < 1e-6);
        // The same curve read at the halfway points: a quarter.
        let halfway: Vec<usize> = beats.iter().map(|b| b + 25).collect();
        assert!((contrast(&activation, &halfway) - 0.25).abs() < 1e-6);
    }

    #[test]
    fn beats_move_onto_the_onset_within_two_frames() {
        let mut onset = vec![0.0f32; 40];
        onset[11] = 1.0;
        onset[30] = 1.0;
        assert_eq!(onto_onsets(&[10, 20, 33], &onset), vec![11, 20, 33], "20 and 33 have no onset near");
    }

    #[test]
    fn elu_is_exp_minus_one_below_zero() {
        for x in [-80.0f32, -20.0, -3.7, -1.0, -0.3, -1e-3, 0.0, 0.5, 7.0] {
            let expected = if x > 0.0 { x } else { x.exp_m1() };
            assert!((elu(x) - expected).abs() <= 2e-7 * (1.0 + expected.abs()), "{x}: {} against {expected}", elu(x));
        }
    }

    #[test]
    fn only_the_front_end_it_was_fitted_on_is_read() {
        let fitted = AutoParams::default();
        assert!(fits(&fitted, BANDS));
        assert!(fits(&fitted, BANDS - 3), "a lower sample rate drops the top bands");
        assert!(!fits(&AutoParams { frame_rate: 200.0, ..fitted.clone() }, BANDS));
        assert!(!fits(&AutoParams { bands_per_octave: 12.0, ..fitted }, 2 * BANDS));
    }

    #[test]
    fn silence_reads_no_beat_and_every_frame_gets_a_value() {
        let frames = 300;
        let activation = beat_activation(&vec![0.0; frames * BANDS], BANDS);
        assert_eq!(activation.len(), frames);
        assert!(activation.iter().all(|&a| (0.0..0.5).contains(&a)), "{:?}", &activation[..5]);
    }
}
