//! Dynamics from perceptual loudness: the ITU-R BS.1770 momentary loudness
//! (K-weighted mean square over 400 ms) of the mono mix, in LUFS, quantised to
//! levels 1..=5 relative to the song's gated integrated loudness; the loudest and
//! softest moments; and crescendo/decrescendo spans of the short-term (3 s) loudness.

use crate::analysis::{Dynamics, DynamicsChange, DynamicsSpan};

/// Dynamics constants.
#[derive(Clone, Copy, Debug)]
pub struct DynamicsConfig {
    /// Samples per second of the output curve.
    pub rate: f64,
    /// Width of one level in LU; level 3 is the song's integrated loudness ± half a step.
    pub level_step_lu: f64,
    /// How many loudest and softest moments to list.
    pub extremes: usize,
    /// A crescendo or decrescendo changes the short-term loudness by at least this many LU…
    pub span_min_lu: f64,
    /// …over at least this many seconds.
    pub span_min_seconds: f64,
}

/// Loudness below this is silence (BS.1770's absolute gate).
const ABSOLUTE_GATE_LUFS: f64 = -70.0;
const MOMENTARY_SECONDS: f64 = 0.4;
const SHORT_TERM_SECONDS: f64 = 3.0;
/// Loudness within this of a span's end value counts as its plateau.
const PLATEAU_LU: f64 = 0.5;

/// Dynamics of a song from its per-frame K-weighted power at `frame_rate`.
pub fn dynamics(k_power: &[f32], frame_rate: f64, config: &DynamicsConfig) -> Dynamics {
    let step = (frame_rate / config.rate).round().max(1.0) as usize;
    let rate = frame_rate / step as f64;
    let momentary = moving_mean(k_power, (MOMENTARY_SECONDS * frame_rate).round() as usize, step);
    let loudness: Vec<f32> = momentary.iter().map(|&ms| lufs(ms) as f32).collect();

    let integrated = integrated_loudness(&loudness, rate);
    let levels = loudness
        .iter()
        .map(|&l| {
            if f64::from(l) <= ABSOLUTE_GATE_LUFS {
                1
            } else {
                (3.0 + ((f64::from(l) - integrated) / config.level_step_lu).round()).clamp(1.0, 5.0) as u8
            }
        })
        .collect();
    let (loudest, softest) = extremes(&loudness, rate, config.extremes);
    let short_term: Vec<f32> = moving_mean(k_power, (SHORT_TERM_SECONDS * frame_rate).round() as usize, step)
        .iter()
        .map(|&ms| lufs(ms) as f32)
        .collect();
    let spans = spans(&short_term, rate, config.span_min_lu, config.span_min_seconds);
    Dynamics { rate, levels, loudness, loudest, softest, spans }
}

/// BS.1770 loudness of a mean square, floored at the absolute gate.
fn lufs(mean_square: f64) -> f64 {
    if mean_square > 0.0 { (-0.691 + 10.0 * mean_square.log10()).max(ABSOLUTE_GATE_LUFS) } else { ABSOLUTE_GATE_LUFS }
}

/// Centred moving mean over `width` frames, sampled every `step` frames.
fn moving_mean(x: &[f32], width: usize, step: usize) -> Vec<f64> {
    let width = width.max(1);
    let mut prefix = Vec::with_capacity(x.len() + 1);
    prefix.push(0f64);
    for v in x {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + f64::from(*v));
    }
    (0..x.len().div_ceil(step))
        .map(|k| {
            let centre = k * step;
            let lo = centre.saturating_sub(width / 2);
            let hi = (lo + width).min(x.len());
            if hi > lo { (prefix[hi] - prefix[lo]) / (hi - lo) as f64 } else { 0.0 }
        })
        .collect()
}

/// Gated integrated loudness (BS.1770-4) from a momentary curve at `rate`: blocks
/// every 100 ms, absolute gate, then a relative gate 10 LU below the mean.
fn integrated_loudness(momentary: &[f32], rate: f64) -> f64 {
    let step = (0.1 * rate).round().max(1.0) as usize;
    let blocks: Vec<f64> =
        momentary.iter().step_by(step).map(|&l| f64::from(l)).filter(|&l| l > ABSOLUTE_GATE_LUFS).collect();
    let mean = |values: &mut dyn Iterator<Item = f64>| {
        let (sum, count) = values.fold((0.0, 0usize), |(s, c), l| (s + 10f64.powf((l + 0.691) / 10.0), c + 1));
        if count == 0 { ABSOLUTE_GATE_LUFS } else { lufs(sum / count as f64) }
    };
    let relative_gate = mean(&mut blocks.iter().copied()) - 10.0;
    mean(&mut blocks.iter().copied().filter(|&l| l > relative_gate))
}

/// The `count` loudest and softest moments (seconds), one candidate per second of
/// the song so they spread over it, loudest/softest first.
fn extremes(loudness: &[f32], rate: f64, count: usize) -> (Vec<f64>, Vec<f64>) {
    let per_window = rate.round().max(1.0) as usize;
    let mut highs = Vec::new();
    let mut lows = Vec::new();
    for (w, chunk) in loudness.chunks(per_window).enumerate() {
        let by_value = |a: &(usize, &f32), b: &(usize, &f32)| a.1.total_cmp(b.1);
        if let Some((i, &l)) = chunk.iter().enumerate().max_by(by_value) {
            highs.push(((w * per_window + i) as f64 / rate, l));
        }
        if let Some((i, &l)) = chunk.iter().enumerate().min_by(by_value) {
            lows.push(((w * per_window + i) as f64 / rate, l));
        }
    }
    highs.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.total_cmp(&b.0)));
    lows.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.total_cmp(&b.0)));
    let times = |list: Vec<(f64, f32)>| list.into_iter().take(count).map(|(t, _)| t).collect();
    (times(highs), times(lows))
}

/// Rises and falls of at least `min_lu` lasting at least `min_seconds`: the legs
/// between the turning points of a zig-zag with `min_lu` hysteresis.
fn spans(curve: &[f32], rate: f64, min_lu: f64, min_seconds: f64) -> Vec<DynamicsSpan> {
    let mut turns = Vec::new();
    if curve.is_empty() {
        return Vec::new();
    }
    let (mut lo, mut hi) = (0usize, 0usize);
    let mut direction = 0i8; // +1 rising, -1 falling, 0 undecided
    for (i, &v) in curve.iter().enumerate() {
        let v = f64::from(v);
        if v > f64::from(curve[hi]) {
            hi = i;
        }
        if v < f64::from(curve[lo]) {
            lo = i;
        }
        match direction {
            0 if v - f64::from(curve[lo]) >= min_lu => {
                turns.push(lo);
                direction = 1;
                hi = i;
            }
            0 if f64::from(curve[hi]) - v >= min_lu => {
                turns.push(hi);
                direction = -1;
                lo = i;
            }
            1 if f64::from(curve[hi]) - v >= min_lu => {
                turns.push(hi);
                direction = -1;
                lo = i;
            }
            -1 if v - f64::from(curve[lo]) >= min_lu => {
                turns.push(lo);
                direction = 1;
                hi = i;
            }
            _ => {}
        }
    }
    match direction {
        1 => turns.push(hi),
        -1 => turns.push(lo),
        _ => {}
    }
    turns
        .windows(2)
        .filter_map(|w| {
            // A change starts where the curve leaves its starting plateau and ends where
            // it reaches the final one (within half a LU).
            let (from, to) = (f64::from(curve[w[0]]), f64::from(curve[w[1]]));
            let near = |i: &usize, level: f64| (f64::from(curve[*i]) - level).abs() <= PLATEAU_LU;
            let a = (w[0]..=w[1]).rev().find(|i| near(i, from)).unwrap_or(w[0]);
            let b = (a..=w[1]).find(|i| near(i, to)).unwrap_or(w[1]);
            let change = f64::from(curve[b]) - f64::from(curve[a]);
            let (start, end) = (a as f64 / rate, b as f64 / rate);
            let kind = if change > 0.0 { DynamicsChange::Crescendo } else { DynamicsChange::Decrescendo };
            (end - start >= min_seconds && change.abs() >= min_lu).then_some(DynamicsSpan { start, end, kind })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn config() -> DynamicsConfig {
        DynamicsConfig { rate: 50.0, level_step_lu: 3.0, extremes: 50, span_min_lu: 6.0, span_min_seconds: 2.0 }
    }

    #[test]
    fn a_swell_gives_levels_extremes_and_spans() {
        // 100 frames/s: 10 s soft, a 10 s crescendo of 30 dB, 10 s loud.
        let power: Vec<f32> = (0..3000)
            .map(|f| {
                let db = match f {
                    0..1000 => -40.0,
                    1000..2000 => -40.0 + 30.0 * (f - 1000) as f64 / 1000.0,
                    _ => -10.0,
                };
                10f64.powf(db / 10.0) as f32
            })
            .collect();
        let d = dynamics(&power, 100.0, &config());
        assert_eq!(d.rate, 50.0);
        assert_eq!(d.levels.len(), 1500);
        assert_eq!(d.levels[100], 1);
        // The loud part dominates the gated integrated loudness, so it is level 3;
        // 30 LU below it is the lowest level.
        assert_eq!(d.levels[1400], 3);
        assert!(d.levels.windows(2).all(|w| w[1] >= w[0]), "levels rise monotonically");
        assert_eq!(d.loudest.len(), 30);
        assert!(d.loudest[0] >= 20.0 && d.softest[0] < 10.0);
        assert_eq!(d.spans.len(), 1);
        let span = d.spans[0];
        assert_eq!(span.kind, DynamicsChange::Crescendo);
        assert!(span.start > 8.0 && span.start < 11.0 && span.end > 19.0 && span.end < 22.0, "{span:?}");
    }

    #[test]
    fn silence_is_level_one_without_spans() {
        let d = dynamics(&[0.0; 500], 100.0, &config());
        assert!(d.levels.iter().all(|&l| l == 1));
        assert!(d.loudness.iter().all(|&l| l == -70.0));
        assert!(d.spans.is_empty());
    }

    #[test]
    fn the_gated_loudness_ignores_silence() {
        let mut curve = vec![-20.0f32; 100];
        curve.extend(vec![-70.0f32; 100]);
        assert!((integrated_loudness(&curve, 10.0) + 20.0).abs() < 1e-9);
    }
}
