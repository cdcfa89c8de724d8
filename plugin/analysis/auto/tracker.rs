//! Beat tracking by dynamic programming (Ellis 2007): the beat sequence that
//! maximises onset strength at the beats minus a penalty on intervals that
//! differ from the local beat period. The period comes from the tempo path, so
//! the tracker follows tempo changes.

/// Beat frames of `score` (the normalised, smoothed onset curve) given the local
/// period in frames at every frame. `tightness` weighs the interval penalty
/// `(ln(interval / period))²` against the onset strength.
pub fn track(score: &[f32], local_period: &[f32], tightness: f32) -> Vec<usize> {
    let n = score.len();
    if n == 0 {
        return Vec::new();
    }
    let max_period = local_period.iter().copied().fold(1.0f32, f32::max);
    let max_interval = (2.0 * max_period).ceil() as usize + 1;
    let ln_table: Vec<f32> = (0..=max_interval).map(|d| (d.max(1) as f32).ln()).collect();
    let top = score.iter().copied().fold(0.0f32, f32::max);
    let start_threshold = 0.01 * top;

    let mut cumulative = vec![0f32; n];
    let mut back = vec![u32::MAX; n];
    let ln_period: Vec<f32> = local_period.iter().map(|p| p.max(1.0).ln()).collect();
    let mut started = false;
    for t in 0..n {
        let period = local_period[t].max(1.0);
        let nearest = ((0.5 * period).round() as usize).max(1);
        let farthest = ((2.0 * period).round() as usize).min(max_interval);
        let (mut best, mut arg) = (f32::NEG_INFINITY, u32::MAX);
        for d in nearest..=farthest.min(t) {
            // The interval is compared with the geometric mean of the periods at its two ends.
            let deviation = ln_table[d] - 0.5 * (ln_period[t] + ln_period[t - d]);
            let v = cumulative[t - d] - tightness * deviation * deviation;
            if v > best {
                best = v;
                arg = (t - d) as u32;
            }
        }
        // A beat with no predecessor in reach starts the sequence.
        cumulative[t] = score[t] + if arg == u32::MAX { 0.0 } else { best.max(0.0) };
        if !started && score[t] < start_threshold {
            back[t] = u32::MAX;
        } else {
            back[t] = if best > 0.0 { arg } else { u32::MAX };
            started = true;
        }
    }

    let Some(last) = last_beat(&cumulative) else { return Vec::new() };
    let mut beats = vec![last];
    while let Some(&b) = beats.last() {
        match back[b] {
            u32::MAX => break,
            p => beats.push(p as usize),
        }
    }
    beats.reverse();
    trim_weak_ends(score, beats)
}

/// The last local maximum of the cumulative score that reaches half the median
/// of all its interior local maxima (Ellis 2007 / librosa).
fn last_beat(cumulative: &[f32]) -> Option<usize> {
    let n = cumulative.len();
    // Interior maxima only: the cumulative score may still be rising at the last frame.
    let is_max =
        |t: usize| t > 0 && t + 1 < n && cumulative[t] > cumulative[t - 1] && cumulative[t] >= cumulative[t + 1];
    let mut maxima: Vec<f32> = (0..n).filter(|&t| is_max(t)).map(|t| cumulative[t]).collect();
    if maxima.is_empty() {
        return None;
    }
    maxima.sort_by(f32::total_cmp);
    let median = maxima[maxima.len() / 2];
    (0..n).rev().find(|&t| is_max(t) && cumulative[t] >= 0.5 * median)
}

/// Share of the RMS beat strength below which beats at the ends are dropped.
/// librosa takes half; that drops quiet intros and outros (a pad, a bass line
/// with no drums) where a listener, and a dancer, still keeps the beat. A tenth
/// drops only fades and reverb tails.
const END_STRENGTH: f32 = 0.1;

/// Drops beats at both ends whose onset strength, their own or smoothed over
/// their neighbours, is below `END_STRENGTH` of the RMS of all beats' smoothed
/// strengths (music that starts late or fades out).
fn trim_weak_ends(score: &[f32], beats: Vec<usize>) -> Vec<usize> {
    if beats.len() < 3 {
        return beats;
    }
    let strengths: Vec<f32> = beats.iter().map(|&b| score[b]).collect();
    // Hann(5)-smoothed strength per beat (a weighted mean, so the ends are not diluted).
    let kernel = [0.25f32, 0.75, 1.0, 0.75, 0.25];
    let smooth: Vec<f32> = (0..strengths.len())
        .map(|i| {
            let (sum, weight) = kernel
                .iter()
                .enumerate()
                .filter_map(|(k, w)| (i + k).checked_sub(2).and_then(|j| strengths.get(j)).map(|s| (s * w, *w)))
                .fold((0f32, 0f32), |(s, t), (v, w)| (s + v, t + w));
            sum / weight
        })
        .collect();
    let rms = (smooth.iter().map(|s| s * s).sum::<f32>() / smooth.len() as f32).sqrt();
    let threshold = END_STRENGTH * rms;
    // A beat's own strength counts too: smoothing lends a beat in the silence
    // before or after the music some of its neighbours' strength.
    let strong = |i: &usize| smooth[*i] > threshold && strengths[*i] > threshold;
    let first = (0..beats.len()).find(strong).unwrap_or(0);
    let last = (0..beats.len()).rev().find(strong).unwrap_or(beats.len() - 1);
    beats[first..=last.max(first)].to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn follows_pulses_and_bridges_a_gap() {
        // Pulses every 50 frames, one missing: the tracker still puts a beat there.
        let mut score = vec![0f32; 1000];
        for t in (25..1000).step_by(50) {
            if t != 525 {
                score[t] = 1.0;
            }
        }
        let beats = track(&score, &vec![50.0; 1000], 100.0);
        let expected: Vec<usize> = (25..1000).step_by(50).collect();
        assert_eq!(beats, expected);
    }

    #[test]
    fn follows_a_changing_period() {
        let mut score = vec![0f32; 2000];
        let mut truth = Vec::new();
        let mut t = 20.0f32;
        let mut period = Vec::new();
        while (t as usize) < 2000 {
            truth.push(t.round() as usize);
            score[t.round() as usize] = 1.0;
            t += if t < 1000.0 { 50.0 } else { 40.0 };
        }
        for f in 0..2000 {
            period.push(if f < 1000 { 50.0 } else { 40.0 });
        }
        assert_eq!(track(&score, &period, 100.0), truth);
    }

    #[test]
    fn quiet_ends_keep_their_beats_and_silent_ones_do_not() {
        // 40 beats: the first 8 at a fifth of the strength (a quiet intro), the
        // last 4 in silence.
        let beats: Vec<usize> = (0..40).map(|k| 20 + 50 * k).collect();
        let mut score = vec![0f32; 2100];
        for (k, &b) in beats.iter().enumerate().take(36) {
            score[b] = if k < 8 { 0.2 } else { 1.0 };
        }
        assert_eq!(trim_weak_ends(&score, beats.clone()), beats[..36].to_vec());
    }

    #[test]
    fn empty_and_flat_inputs() {
        assert!(track(&[], &[], 100.0).is_empty());
        let beats = track(&[0.0; 300], &[50.0; 300], 100.0);
        assert!(beats.len() <= 7);
    }
}
