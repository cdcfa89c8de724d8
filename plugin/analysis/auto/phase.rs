//! Beat phase check: a tracker that follows the loudest onsets can lock onto the
//! off-beat, where a loud snare or cymbal sits between the beats (a double-time
//! backbeat) or where the bass or a syncopated kick does. The kick and the bass
//! mostly play on the beat, and so does the snare of a rock backbeat (Goto 2001;
//! Klapuri et al. 2006), so the tracked beats and the positions halfway between
//! them are compared as log ratios of onset energy: the upper spectrum (the mean
//! of the full band's log-frequency flux and the bright, linear-frequency flux
//! that the snare and cymbals dominate) and the low band weigh the same. The
//! beats move by half a period when the sum says the in-between positions carry
//! the beat. Beside the onsets, the spectral envelope: chords and instruments change
//! on the beats (most on the downbeats) and seldom halfway between them, even where
//! the off-beat is the loudest onset, so how much the envelope changes across the
//! beats and across the halfway positions is compared too.
//!
//! Swing is checked first. A swung off-beat falls two thirds of the way to the
//! next beat (a dotted one three quarters), and nothing falls a third of the
//! way, so where the positions a third or two thirds of the way carry clearly
//! more onset energy than those halfway, the music swings; and where the energy
//! is a third of the way, the tracked beats sit on the swung off-beats, whose
//! next beat is a third of a period later. Which onset is louder does not
//! decide it (swung off-beats are often as loud as the beats): the long-short
//! order of the intervals does.

use super::phase_weights;
use super::spectrum::OCTAVES;

/// The octaves read together: the kick and the bass (30-240 Hz), the body of the
/// snare and most notes (240-1900 Hz), and the snare's rattle, cymbals and hi-hats
/// (1.9-16 kHz). Three bands, not nine octaves: the development sets are too small
/// to weigh each octave on its own.
pub(crate) const BANDS: [std::ops::Range<usize>; 3] = [0..3, 3..6, 6..OCTAVES];

/// How much more the sum of log ratios must favour a third-of-a-beat
/// subdivision over the halfway one for the music to count as swung. Measured:
/// 1.3 to 8.6 in swung songs, at most 0.5 in straight ones (docs/analysis.md).
const SWING_MARGIN: f64 = 1.0;
/// Largest sum of log ratios (beats over swung off-beats) at which the swung
/// off-beats count as played: about e^-2.5 (8 %) of the beats' energy in each
/// term. Measured: at most 1.3 in the swung songs, 2.2 to 3 in a shuffle whose
/// off-beats are twice as loud as the beats; clicks with nothing between them
/// sit near 17, where the ratios are only noise over the floor.
const SWUNG_OFF_BEAT: f64 = 5.0;

/// The onset curves the beat phase is judged on, each normalised like the novelty:
/// the full band, the bright flux, the low band and each octave; and each frame's
/// octave levels.
pub struct PhaseCurves {
    pub full: Vec<f32>,
    pub bright: Vec<f32>,
    pub low: Vec<f32>,
    pub octaves: [Vec<f32>; OCTAVES],
    /// Per frame, the mean log magnitude of each octave's bands.
    pub levels: Vec<[f32; OCTAVES]>,
}

/// Curves of [`OnsetCurves`]: the full band, the bright flux, the low band, then each octave.
pub(crate) const CURVES: usize = 3 + OCTAVES;

/// Onset curves the phase evidence reads: the whole song's ([`PhaseCurves`]) or the
/// recent frames of a stream (the live tracker's).
pub(crate) trait OnsetCurves {
    /// The strongest value of curve `curve` (see [`CURVES`]) within `radius` frames of
    /// frame `at`; frames outside the curve count as 0.
    fn peak(&self, curve: usize, at: usize, radius: usize) -> f32;

    /// The octave levels of frame `at`, if they are known.
    fn levels(&self, at: usize) -> Option<&[f32; OCTAVES]>;
}

impl OnsetCurves for PhaseCurves {
    fn peak(&self, curve: usize, at: usize, radius: usize) -> f32 {
        let curve = match curve {
            0 => &self.full,
            1 => &self.bright,
            2 => &self.low,
            octave => &self.octaves[octave - 3],
        };
        peak_near(curve, at, radius)
    }

    fn levels(&self, at: usize) -> Option<&[f32; OCTAVES]> {
        self.levels.get(at)
    }
}

/// Positions per beat at which each octave's onsets are read.
pub(crate) const BINS: usize = 16;
/// Per octave: the shape of its onsets over the beat and the backbeat contrast, half
/// the bins each (see [`PhaseEvidence::features`]).
const PER_OCTAVE: usize = BINS;

/// Window lengths, in quarters of a beat, over which the envelope before and after a
/// position is compared: a quarter and a half.
const CHANGE_QUARTERS: [usize; 2] = [1, 2];
/// The longest window, in quarters of a beat.
const MAX_QUARTERS: usize = CHANGE_QUARTERS[CHANGE_QUARTERS.len() - 1];
/// Features of [`half_beat_features`]: the log ratios on/halfway of the full band, the
/// bright flux and the low band, then each octave's shape and contrast, then each band's
/// envelope change at each scale.
pub const FEATURES: usize = 3 + OCTAVES * PER_OCTAVE + BANDS.len() * CHANGE_QUARTERS.len();

/// Positions per beat interval at which the three band curves are read: sixths, so that
/// the halfway and the swung (a third, two thirds) positions are among them, and moving
/// the beats by half a period maps them onto each other.
const SIXTHS: usize = 6;
const HALFWAY: usize = SIXTHS / 2;

/// The onset energy at and between the beats, summed over beat intervals: what the
/// phase decision ([`PhaseEvidence::shift`]) reads. The whole song's beats give it at
/// once ([`best_shift`]); the live tracker adds each beat as it is heard and fades the
/// older ones.
#[derive(Clone, Debug, Default)]
pub(crate) struct PhaseEvidence {
    /// Per band curve (full, bright, low): the onset energy `k` sixths of the way from
    /// each beat to the next.
    bands: [[f64; SIXTHS]; 3],
    /// Beat intervals added (faded like the sums).
    intervals: f64,
    /// Per octave, for the even and the odd intervals: the onset at each of `BINS`
    /// positions.
    templates: [[[f64; BINS]; 2]; OCTAVES],
    /// Even and odd intervals added.
    parity_intervals: [f64; 2],
    /// Per band and scale: how much the envelope changed across the beats and across the
    /// halfway positions ([`envelope_change`]).
    changes: [[[f64; 2]; CHANGE_QUARTERS.len()]; BANDS.len()],
}

impl PhaseEvidence {
    /// Adds the beat interval `start..end` of `curves`, the band curves read within
    /// `radius` frames of each position; `parity` tells even intervals from odd ones.
    pub fn add(&mut self, curves: &impl OnsetCurves, start: usize, end: usize, radius: usize, parity: usize) {
        for (curve, sums) in self.bands.iter_mut().enumerate() {
            for (k, sum) in sums.iter_mut().enumerate() {
                *sum += f64::from(curves.peak(curve, along(start, end, k as f64 / SIXTHS as f64), radius));
            }
        }
        self.intervals += 1.0;
        let width = (end - start) as f64 / BINS as f64;
        let bin_radius = ((width / 2.0).round() as usize).max(1);
        for (o, template) in self.templates.iter_mut().enumerate() {
            for (k, sum) in template[parity % 2].iter_mut().enumerate() {
                let at = start + (k as f64 * width).round() as usize;
                *sum += f64::from(curves.peak(3 + o, at, bin_radius));
            }
        }
        self.parity_intervals[parity % 2] += 1.0;
        let quarter = ((end - start) as f64 / 4.0).round().max(1.0) as usize;
        for (at, position) in [start, along(start, end, 0.5)].into_iter().zip(0..) {
            if let Some(change) = envelope_change(curves, at, quarter) {
                for (sums, change) in self.changes.iter_mut().zip(change) {
                    for (sum, change) in sums.iter_mut().zip(change) {
                        sum[position] += change;
                    }
                }
            }
        }
    }

    /// Beat intervals added, faded as the sums are.
    pub fn intervals(&self) -> f64 {
        self.intervals
    }

    /// Scales everything added so far by `factor` (a fading memory).
    pub fn fade(&mut self, factor: f64) {
        self.bands.iter_mut().flatten().for_each(|s| *s *= factor);
        self.templates.iter_mut().flatten().flatten().for_each(|s| *s *= factor);
        self.intervals *= factor;
        self.parity_intervals.iter_mut().for_each(|s| *s *= factor);
        self.changes.iter_mut().flatten().flatten().for_each(|s| *s *= factor);
    }

    /// Octave `octave`'s rhythm templates: the mean onset at each of the `BINS`
    /// positions of a beat interval over all intervals, over the even ones and over
    /// the odd ones.
    pub fn templates(&self, octave: usize) -> [[f64; BINS]; 3] {
        let sums = &self.templates[octave];
        let mean = |sum: &[f64; BINS], count: f64| sum.map(|s| s / count.max(1e-9));
        let total = self.parity_intervals[0] + self.parity_intervals[1];
        let both: [f64; BINS] = std::array::from_fn(|k| sums[0][k] + sums[1][k]);
        [mean(&both, total), mean(&sums[0], self.parity_intervals[0]), mean(&sums[1], self.parity_intervals[1])]
    }

    /// The evidence of the beats moved by half a period: what was halfway is on the beat.
    pub fn move_half(&mut self) {
        for sums in &mut self.bands {
            sums.rotate_left(HALFWAY);
        }
        for template in self.templates.iter_mut().flatten() {
            template.rotate_left(BINS / 2);
        }
        self.changes.iter_mut().flatten().for_each(|sums| sums.swap(0, 1));
    }

    /// ln(onset energy at the beats / `sixth` sixths of the way to the next) in band
    /// curve `curve`.
    fn log_ratio(&self, curve: usize, sixth: usize) -> f64 {
        // A small floor keeps a silent band from deciding alone.
        let floor = 1e-3 * self.intervals;
        ((self.bands[curve][0] + floor) / (self.bands[curve][sixth] + floor)).ln()
    }

    /// What says that the beats, rather than the positions halfway between them, are the
    /// beat. Every feature changes sign when the beats move by half a period, so a linear
    /// model without intercept judges both phases alike.
    ///
    /// Each beat interval is read at `BINS` positions (the strongest onset within half a
    /// bin of each), and for each octave two rhythm templates are compared with themselves
    /// half a beat later: the shape (the mean onset at each position, `ln(at k) - ln(at k
    /// + BINS/2)` for the first half of the positions: where the kick, the snare and the
    /// hi-hats sit against the beat) and the backbeat contrast (how much alternate beats
    /// differ at each position, a snare or clap on 2 and 4 marking the beats that way,
    /// hi-hats on every off-beat not). Then, per band and window length, ln(envelope change
    /// across the beats / across the halfway positions). The model learns from the
    /// development sets which templates mean a beat (`tools/phase/fit.py`).
    pub fn features(&self) -> [f64; FEATURES] {
        let mut out = [0.0; FEATURES];
        for (curve, slot) in out.iter_mut().take(3).enumerate() {
            *slot = self.log_ratio(curve, HALFWAY);
        }
        let half = BINS / 2;
        for o in 0..OCTAVES {
            let [mean, even, odd] = self.templates(o);
            let at = 3 + o * PER_OCTAVE;
            let shape = |k: usize| (mean[k] + SHAPE_FLOOR).ln();
            let contrast = |k: usize| alternation(&even, &odd, k);
            for k in 0..half {
                out[at + k] = shape(k) - shape(k + half);
                out[at + half + k] = contrast(k) - contrast(k + half);
            }
        }
        // A small floor keeps a steady envelope from deciding alone.
        let floor = CHANGE_FLOOR * self.intervals;
        let changes = self.changes.iter().flatten();
        for (slot, [beats, halfway]) in out[3 + OCTAVES * PER_OCTAVE..].iter_mut().zip(changes) {
            *slot = ((beats + floor) / (halfway + floor)).ln();
        }
        out
    }

    /// The fraction of a period by which the beats should move: a third when `swing` is
    /// checked, the music swings and the beats sit on its off-beats, a half when the model
    /// ([`phase_weights::WEIGHTS`]) scores the beats below `-margin` (the positions
    /// halfway between them carry the beat), none otherwise.
    pub fn shift(&self, margin: f64, swing: bool) -> Option<f64> {
        // Positive where the beats carry more onset energy than the positions `sixth`
        // sixths of the way to the next beat.
        let evidence =
            |sixth: usize| (self.log_ratio(0, sixth) + self.log_ratio(1, sixth)) / 2.0 + self.log_ratio(2, sixth);
        if swing {
            let half = evidence(HALFWAY);
            let (third, two_thirds) = (evidence(SIXTHS / 3), evidence(2 * SIXTHS / 3));
            let swung = third.min(two_thirds);
            if swung < half - SWING_MARGIN && swung < SWUNG_OFF_BEAT {
                return (third < two_thirds).then_some(1.0 / 3.0);
            }
        }
        (self.score() < -margin).then_some(0.5)
    }

    /// The model's score of the beats: positive where they are the beat.
    pub fn score(&self) -> f64 {
        self.features().iter().zip(phase_weights::WEIGHTS).map(|(x, w)| x * w).sum()
    }
}

/// Novelty (unit standard deviation) below which a template's onsets count as silence.
pub(crate) const SHAPE_FLOOR: f64 = 0.05;
/// Envelope change (mean log-magnitude difference) below which it counts as none.
const CHANGE_FLOOR: f64 = 1e-3;

/// Per band of [`BANDS`] and window length of [`CHANGE_QUARTERS`] (`quarter` frames
/// each): the mean over the band's octaves of how much the mean level
/// of the window before frame `at` and of the one after it differ. `None` where a window
/// reaches past the frames known.
fn envelope_change(
    curves: &impl OnsetCurves,
    at: usize,
    quarter: usize,
) -> Option<[[f64; CHANGE_QUARTERS.len()]; BANDS.len()]> {
    // The sums of the quarters around `at`, as many before it as after it.
    let mut quarters = [[0f64; OCTAVES]; 2 * MAX_QUARTERS];
    let first = at.checked_sub(MAX_QUARTERS * quarter)?;
    for (q, sums) in quarters.iter_mut().enumerate() {
        for frame in first + q * quarter..first + (q + 1) * quarter {
            for (sum, &level) in sums.iter_mut().zip(curves.levels(frame)?) {
                *sum += f64::from(level);
            }
        }
    }
    let windows = |quarters_each: usize| -> [f64; OCTAVES] {
        let (before, after) = (MAX_QUARTERS - quarters_each..MAX_QUARTERS, MAX_QUARTERS..MAX_QUARTERS + quarters_each);
        let mean = |range: std::ops::Range<usize>, o: usize| {
            range.map(|q| quarters[q][o]).sum::<f64>() / (quarters_each * quarter) as f64
        };
        std::array::from_fn(|o| (mean(after.clone(), o) - mean(before.clone(), o)).abs())
    };
    let by_scale: [[f64; OCTAVES]; CHANGE_QUARTERS.len()] = CHANGE_QUARTERS.map(windows);
    Some(std::array::from_fn(|b| {
        std::array::from_fn(|k| BANDS[b].clone().map(|o| by_scale[k][o]).sum::<f64>() / BANDS[b].len() as f64)
    }))
}

/// How much the onsets at position `k` of the even and the odd beat intervals differ,
/// 0..1: a snare on every other beat alternates, hi-hats on every beat do not.
pub(crate) fn alternation(even: &[f64; BINS], odd: &[f64; BINS], k: usize) -> f64 {
    (even[k] - odd[k]).abs() / (even[k] + odd[k] + SHAPE_FLOOR)
}

/// The evidence of `beats`, every interval once, the band curves read within a
/// sixteenth of the median beat interval.
pub(crate) fn song_evidence(curves: &PhaseCurves, beats: &[usize]) -> PhaseEvidence {
    let radius = radius(beats);
    let mut evidence = PhaseEvidence::default();
    for (j, w) in beats.windows(2).enumerate() {
        evidence.add(curves, w[0], w[1], radius, j);
    }
    evidence
}

/// The phase features ([`PhaseEvidence::features`]) of `beats` in a song.
pub fn half_beat_features(curves: &PhaseCurves, beats: &[usize]) -> [f64; FEATURES] {
    song_evidence(curves, beats).features()
}

/// The fraction of a period by which `beats` should move ([`PhaseEvidence::shift`]);
/// none for fewer than 8 beats.
pub fn best_shift(curves: &PhaseCurves, beats: &[usize]) -> Option<f64> {
    if beats.len() < 8 {
        return None;
    }
    song_evidence(curves, beats).shift(0.0, true)
}

/// The onset energy at a position is the strongest value within a sixteenth of the
/// median beat interval of it.
fn radius(beats: &[usize]) -> usize {
    let mut intervals: Vec<usize> = beats.windows(2).map(|w| w[1] - w[0]).collect();
    intervals.sort_unstable();
    intervals.get(intervals.len() / 2).map_or(1, |&i| ((i as f64 / 16.0).round() as usize).max(1))
}

/// The frame `fraction` of the way from beat `a` to beat `b`.
fn along(a: usize, b: usize, fraction: f64) -> usize {
    a + ((b - a) as f64 * fraction).round() as usize
}

/// The beats moved by `fraction` of their interval (none from a single beat),
/// with one more beat before the first when it falls at or after frame 0; the
/// last moves by its interval before it, so it stays inside `0..frames` or goes.
pub fn shift(beats: &[usize], fraction: f64, frames: usize) -> Vec<usize> {
    let [a, b, ..] = *beats else { return Vec::new() };
    let mut out = Vec::with_capacity(beats.len() + 1);
    out.extend(along(a, b, fraction).checked_sub(b - a));
    out.extend(moved(beats, 0..beats.len(), fraction, frames));
    out
}

/// The beats `range` of `beats`, each moved by `fraction` of its interval in
/// that direction (the one after it when moving later, the one before it when
/// moving earlier, the other one at the ends), those that stay inside
/// `0..frames`.
pub fn moved(beats: &[usize], range: std::ops::Range<usize>, fraction: f64, frames: usize) -> Vec<usize> {
    range
        .filter_map(|j| {
            let next = beats.get(j + 1).map(|&b| b - beats[j]);
            let previous = j.checked_sub(1).map(|p| beats[j] - beats[p]);
            let interval = if fraction >= 0.0 { next.or(previous) } else { previous.or(next) }.unwrap_or(0);
            let at = (beats[j] as f64 + fraction * interval as f64).round();
            (at >= 0.0 && at < frames as f64).then_some(at as usize)
        })
        .collect()
}

fn peak_near(curve: &[f32], at: usize, radius: usize) -> f32 {
    let lo = at.saturating_sub(radius);
    let hi = (at + radius + 1).min(curve.len());
    curve.get(lo..hi).map_or(0.0, |w| w.iter().copied().fold(0.0, f32::max))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The curves of a song with the given full band, bright flux and low band and
    /// silent octaves.
    fn curves(full: &[f32], bright: &[f32], low: &[f32]) -> PhaseCurves {
        PhaseCurves {
            full: full.to_vec(),
            bright: bright.to_vec(),
            low: low.to_vec(),
            octaves: std::array::from_fn(|_| vec![0.0; full.len()]),
            levels: vec![[0.0; OCTAVES]; full.len()],
        }
    }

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
        assert_eq!(best_shift(&curves(&upper, &upper, &low), &beats), Some(0.5));
        // Low band with the kick on the tracked beats: keep them.
        let (low, _) = groove(2.0, 0.2);
        assert_eq!(best_shift(&curves(&upper, &upper, &low), &beats), None);
    }

    #[test]
    fn a_snare_on_the_beat_outweighs_a_syncopated_kick() {
        // Full band: about even. Bright flux: snare and hi-hat on the tracked beats.
        let (full, beats) = groove(2.0, 1.8);
        let (bright, _) = groove(3.0, 0.5);
        // Low band: the kick mostly between the beats.
        let (low, _) = groove(1.0, 2.0);
        assert_eq!(best_shift(&curves(&full, &bright, &low), &beats), None);
        // Tracked on the off-beat instead: the same song seen half a beat late.
        let late = |(on, off): (f32, f32)| groove(off, on).0;
        assert_eq!(best_shift(&curves(&late((2.0, 1.8)), &late((3.0, 0.5)), &late((1.0, 2.0))), &beats), Some(0.5));
    }

    #[test]
    fn a_new_chord_on_the_downbeats_tells_the_beat_from_the_off_beat() {
        // Onsets as loud on the beats as halfway between them, in every band: they say
        // nothing. The envelope changes every four beats (a new chord on each downbeat).
        let (curve, beats) = groove(1.0, 1.0);
        let mut song = curves(&curve, &curve, &curve);
        song.levels = (0..curve.len())
            .map(|f| {
                let bar = (f as f64 - 20.0) / 200.0;
                [if bar.floor() as i64 % 2 == 0 { 2.0 } else { 1.0 }; OCTAVES]
            })
            .collect();
        let features = half_beat_features(&song, &beats);
        assert!(features[3 + OCTAVES * PER_OCTAVE..].iter().all(|&f| f > 1.0), "{features:?}");
        assert_eq!(best_shift(&song, &beats), None);
        let off_beat: Vec<usize> = beats.iter().map(|b| b + 25).collect();
        assert_eq!(best_shift(&song, &off_beat), Some(0.5));
    }

    #[test]
    fn a_clear_beat_is_kept_and_short_lists_are_left_alone() {
        let (full, beats) = groove(3.0, 1.0);
        let (low, _) = groove(1.0, 1.2);
        assert_eq!(best_shift(&curves(&full, &full, &low), &beats), None);
        assert_eq!(best_shift(&curves(&full, &full, &full), &beats[..5]), None);
    }

    /// Beats every 60 frames from frame 30, and a swung groove: strokes of
    /// `beat` on the beats and of `swung` two thirds of the way to the next,
    /// seen from beats tracked `offset` frames late.
    fn swung(beat: f32, swung: f32, offset: usize) -> (Vec<f32>, Vec<usize>) {
        let mut curve = vec![0f32; 2400];
        let beats: Vec<usize> = (30 + offset..2300).step_by(60).collect();
        for b in (30..2300).step_by(60) {
            curve[b] = beat;
            curve[b + 40] = swung;
        }
        (curve, beats)
    }

    #[test]
    fn beats_on_the_swung_off_beat_move_on_by_a_third() {
        // The swung off-beats as loud as the beats, or louder: the order of the
        // long and the short interval decides, not the loudness.
        for loudness in [1.0, 1.5] {
            let (curve, beats) = swung(1.0, loudness, 40);
            assert_eq!(best_shift(&curves(&curve, &curve, &curve), &beats), Some(1.0 / 3.0));
            let moved = shift(&beats, 1.0 / 3.0, curve.len());
            assert!(moved.iter().all(|&b| (b - 30) % 60 == 0), "{moved:?}");
        }
    }

    #[test]
    fn beats_on_a_swung_beat_stay() {
        let (curve, beats) = swung(1.0, 1.5, 0);
        assert_eq!(best_shift(&curves(&curve, &curve, &curve), &beats), None);
    }

    #[test]
    fn shifting_takes_the_midpoints_and_one_more_beat_at_each_end() {
        assert_eq!(shift(&[10, 20, 30, 40], 0.5, 100), vec![5, 15, 25, 35, 45]);
        assert_eq!(shift(&[4, 20, 36], 0.5, 100), vec![12, 28, 44]);
        assert_eq!(shift(&[10, 20, 30, 40], 0.5, 44), vec![5, 15, 25, 35]);
        assert!(shift(&[10], 0.5, 100).is_empty());
        assert_eq!(shift(&[30, 60, 90], 1.0 / 3.0, 100), vec![10, 40, 70]);
    }
}
