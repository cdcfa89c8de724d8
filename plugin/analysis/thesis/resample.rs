//! Brings audio to the 44.1 kHz rate every thesis constant is tuned for
//! (65536-sample windows, 1024-sample frames, eq. 3.11's 44100).

/// The rate the thesis's constants assume.
pub const THESIS_RATE: u32 = 44_100;

/// `samples` at `from` Hz resampled to [`THESIS_RATE`] by linear
/// interpolation (a moving average of the ratio's width first when
/// downsampling, against aliasing). Beat and tempo detection read envelopes
/// and band energies, which this preserves; it is not meant for listening.
pub fn to_thesis_rate(samples: &[f32], from: u32) -> Vec<f32> {
    if from == THESIS_RATE || samples.is_empty() || from == 0 {
        return samples.to_vec();
    }
    let step = f64::from(from) / f64::from(THESIS_RATE);
    let smoothed;
    let source: &[f32] = if step > 1.0 {
        smoothed = box_filter(samples, step.round() as usize);
        &smoothed
    } else {
        samples
    };
    let len = ((samples.len() as f64) / step).floor().max(1.0) as usize;
    let last = source.len() - 1;
    (0..len)
        .map(|i| {
            let x = i as f64 * step;
            let j = (x.floor() as usize).min(last);
            let frac = (x - j as f64) as f32;
            let next = source[(j + 1).min(last)];
            source[j] + (next - source[j]) * frac
        })
        .collect()
}

/// Centred moving average of `width` samples.
fn box_filter(samples: &[f32], width: usize) -> Vec<f32> {
    if width <= 1 {
        return samples.to_vec();
    }
    let half = width / 2;
    let mut prefix = Vec::with_capacity(samples.len() + 1);
    prefix.push(0.0f64);
    let mut sum = 0.0;
    for &s in samples {
        sum += f64::from(s);
        prefix.push(sum);
    }
    (0..samples.len())
        .map(|i| {
            let lo = i.saturating_sub(half);
            let hi = (i + width - half).min(samples.len());
            ((prefix[hi] - prefix[lo]) / (hi - lo) as f64) as f32
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_length_in_seconds_and_a_slow_sine() {
        for from in [8_000u32, 22_050, 48_000, 96_000] {
            let sine: Vec<f32> = (0..from)
                .map(|n| (std::f64::consts::TAU * 5.0 * f64::from(n) / f64::from(from)).sin() as f32)
                .collect();
            let out = to_thesis_rate(&sine, from);
            assert!(out.len().abs_diff(44_100) <= 1, "{from}: {}", out.len());
            for (i, v) in out.iter().enumerate().step_by(997) {
                let expected = (std::f64::consts::TAU * 5.0 * i as f64 / 44_100.0).sin() as f32;
                assert!((v - expected).abs() < 0.02, "{from} at {i}: {v} vs {expected}");
            }
        }
        assert_eq!(to_thesis_rate(&[0.5], 44_100), vec![0.5]);
    }
}
