//! Beat phase check: a tracker that follows the loudest onsets can lock onto the
//! off-beat, where a loud snare or cymbal sits between the beats (a double-time
//! backbeat) or where the bass or a syncopated kick does. The kick and the bass
//! mostly play on the beat, and so does the snare of a rock backbeat (Goto 2001;
//! Klapuri et al. 2006), so the tracked beats and the positions halfway between
//! them are compared as log ratios of onset energy: the upper spectrum (the mean
//! of the full band's log-frequency flux and the bright, linear-frequency flux
//! that the snare and cymbals dominate) and the low band weigh the same. The
//! beats move by half a period when the sum says the in-between positions carry
//! the beat.

/// Whether the positions halfway between `beats` are the better beats, judged
/// on the onset curves of the full band, the bright flux and the low band
/// (strongest value within `radius` frames of each position).
pub fn prefers_half_shift(full: &[f32], bright: &[f32], low: &[f32], beats: &[usize], radius: usize) -> bool {
    if beats.len() < 8 {
        return false;
    }
    let log_ratio = |curve: &[f32]| {
        let (mut on, mut between) = (0f64, 0f64);
        for w in beats.windows(2) {
            on += f64::from(peak_near(curve, w[0], radius));
            between += f64::from(peak_near(curve, (w[0] + w[1]) / 2, radius));
        }
        // A small floor keeps a silent band from deciding alone.
        let floor = 1e-3 * (beats.len() - 1) as f64;
        ((on + floor) / (between + floor)).ln()
    };
    (log_ratio(full) + log_ratio(bright)) / 2.0 + log_ratio(low) < 0.0
}

/// The beats moved by half a period: the midpoints of consecutive beats, with
/// one more half an interval before the first and after the last beat when
/// they fall inside `0..frames`.
pub fn shift_half(beats: &[usize], frames: usize) -> Vec<usize> {
    let mut out = Vec::with_capacity(beats.len() + 1);
    if let [a, b, ..] = beats
        && let Some(before) = a.checked_sub((b - a) / 2)
    {
        out.push(before);
    }
    out.extend(beats.windows(2).map(|w| (w[0] + w[1]) / 2));
    if let [.., a, b] = beats {
        let after = b + (b - a) / 2;
        if after < frames {
            out.push(after);
        }
    }
    out
}

fn peak_near(curve: &[f32], at: usize, radius: usize) -> f32 {
    let lo = at.saturating_sub(radius);
    let hi = (at + radius + 1).min(curve.len());
    curve.get(lo..hi).map_or(0.0, |w| w.iter().copied().fold(0.0, f32::max))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Beats every 50 frames from frame 20, and a curve with pulses of the given
    /// heights on the beats and halfway between them.
    fn groove(on_beat: f32, off_beat: f32) -> (Vec<f32>, Vec<usize>) {
        let mut curve = vec![0f32; 2000];
        let beats: Vec<usize> = (20..1970).step_by(50).collect();
        for &b in &beats {
            curve[b] = on_beat;
            curve[b + 25] = off_beat;
        }
        (curve, beats)
    }

    #[test]
    fn the_band_with_the_clearer_beat_decides() {
        // Upper spectrum: strokes between the beats 1.5 times louder than on them.
        let (upper, beats) = groove(2.0, 3.0);
        // Low band: the kick is on the tracked positions' midpoints, nothing on them.
        let (low, _) = groove(0.0, 2.0);
        assert!(prefers_half_shift(&upper, &upper, &low, &beats, 3));
        // Low band with the kick on the tracked beats: keep them.
        let (low, _) = groove(2.0, 0.2);
        assert!(!prefers_half_shift(&upper, &upper, &low, &beats, 3));
    }

    #[test]
    fn a_snare_on_the_beat_outweighs_a_syncopated_kick() {
        // Full band: about even. Bright flux: snare and hi-hat on the tracked beats.
        let (full, beats) = groove(2.0, 1.8);
        let (bright, _) = groove(3.0, 0.5);
        // Low band: the kick mostly between the beats.
        let (low, _) = groove(1.0, 2.0);
        assert!(!prefers_half_shift(&full, &bright, &low, &beats, 3));
        // Tracked on the off-beat instead: the same song seen half a beat late.
        let late = |(on, off): (f32, f32)| groove(off, on).0;
        assert!(prefers_half_shift(&late((2.0, 1.8)), &late((3.0, 0.5)), &late((1.0, 2.0)), &beats, 3));
    }

    #[test]
    fn a_clear_beat_is_kept_and_short_lists_are_left_alone() {
        let (full, beats) = groove(3.0, 1.0);
        let (low, _) = groove(1.0, 1.2);
        assert!(!prefers_half_shift(&full, &full, &low, &beats, 3));
        assert!(!prefers_half_shift(&full, &full, &full, &beats[..5], 3));
    }

    #[test]
    fn shifting_takes_the_midpoints_and_one_more_beat_at_each_end() {
        assert_eq!(shift_half(&[10, 20, 30, 40], 100), vec![5, 15, 25, 35, 45]);
        assert_eq!(shift_half(&[4, 20, 36], 100), vec![12, 28, 44]);
        assert_eq!(shift_half(&[10, 20, 30, 40], 44), vec![5, 15, 25, 35]);
        assert!(shift_half(&[10], 100).is_empty());
    }
}
