//! The discrete wavelet transform the tempo detector splits each window with.
//!
//! The wavelet is the 4-coefficient Daubechies wavelet (D4; Matlab's `db2`).
//! The thesis used "Matlab's DWT" without naming the wavelet; Tzanetakis's own
//! beat-histogram work, which the thesis follows and compares against, uses
//! exactly this wavelet, and its short support keeps the octave bands'
//! envelopes sharp in time. The signal is extended periodically (as in
//! Numerical Recipes' `pwt`, which Tzanetakis's code follows), so each level
//! has exactly half the samples of the one above and upsampling by `2^level`
//! gives back the window length with nothing to trim.

const SQRT3: f64 = 1.732_050_807_568_877_2;
const NORM: f64 = 4.0 * std::f64::consts::SQRT_2;
/// D4 low-pass (scaling) filter.
const D4: [f64; 4] = [(1.0 + SQRT3) / NORM, (3.0 + SQRT3) / NORM, (3.0 - SQRT3) / NORM, (1.0 - SQRT3) / NORM];

/// Approximation coefficients of levels `1..=levels` of `signal` (periodic
/// extension). `out[i]` holds level `i + 1`, of length `signal.len() >> (i + 1)`.
/// `signal.len()` must be divisible by `2^levels`; the buffers in `out` are
/// reused so the caller's per-window loop allocates nothing after the first window.
pub fn approximations(signal: &[f32], levels: usize, out: &mut Vec<Vec<f32>>) {
    out.resize_with(levels, Vec::new);
    for level in 0..levels {
        let (done, rest) = out.split_at_mut(level);
        let input: &[f32] = if level == 0 { signal } else { &done[level - 1] };
        let target = &mut rest[0];
        target.clear();
        let n = input.len();
        let tap = |a: f32, b: f32, c: f32, d: f32| {
            (D4[0] * f64::from(a) + D4[1] * f64::from(b) + D4[2] * f64::from(c) + D4[3] * f64::from(d)) as f32
        };
        // All but the last output read inside the signal; the last wraps around (periodic extension).
        target.extend(input.windows(4).step_by(2).map(|w| tap(w[0], w[1], w[2], w[3])));
        if n >= 2 {
            target.push(tap(input[n - 2], input[n - 1], input[0], input[1 % n]));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d4_is_orthonormal_and_keeps_constants() {
        let sum: f64 = D4.iter().sum();
        let energy: f64 = D4.iter().map(|h| h * h).sum();
        assert!((sum - std::f64::consts::SQRT_2).abs() < 1e-12);
        assert!((energy - 1.0).abs() < 1e-12);
        let mut out = Vec::new();
        approximations(&[1.0; 64], 5, &mut out);
        assert_eq!(out.iter().map(Vec::len).collect::<Vec<_>>(), [32, 16, 8, 4, 2]);
        // A constant grows by sqrt(2) per level.
        assert!((out[4][0] - 2f32.powf(2.5)).abs() < 1e-4);
    }

    #[test]
    fn approximation_follows_the_slow_part_of_a_signal() {
        // A slow sine plus a Nyquist-rate alternation: level 1 keeps the sine, drops the alternation.
        let signal: Vec<f32> =
            (0..256).map(|n| (n as f32 * 0.05).sin() + if n % 2 == 0 { 0.5 } else { -0.5 }).collect();
        let mut out = Vec::new();
        approximations(&signal, 1, &mut out);
        for (i, a) in out[0].iter().enumerate().take(120) {
            let slow = ((2 * i) as f32 * 0.05 + 0.05).sin() * std::f32::consts::SQRT_2;
            assert!((a - slow).abs() < 0.15, "{i}: {a} vs {slow}");
        }
    }
}
