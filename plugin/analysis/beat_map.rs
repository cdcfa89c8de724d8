//! The analysis result: tempo, beats, bar phase and dynamics of one song.
//!
//! A `BeatMap` is also the song's beat grid: it converts seconds to beats and
//! back, piecewise-linearly between beats and extrapolated with the local
//! inter-beat interval outside them. All choreography is scheduled in beats,
//! so a grid that follows tempo changes makes every dancer follow them too.

use serde::{Deserialize, Serialize};

use super::ListedBeat;
use super::Structure;
use super::settings::AnalysisSettings;

/// Everything the analysis found in one song. Saved as `.beats.ron`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BeatMap {
    /// Length of the analysed audio in seconds.
    pub duration: f64,
    /// The song's main tempo and the runner-up candidates.
    pub tempo: Tempo,
    /// Every beat in time order. Beat `i` of this list is beat number `i` of the grid.
    pub beats: Vec<Beat>,
    /// Loudness over time, quantised to levels 1..=5.
    pub dynamics: Dynamics,
    /// The algorithm and parameters that produced this map, so it can be reproduced.
    pub settings: AnalysisSettings,
    /// Phrases, sections and the energy of every bar (empty for a grid made without audio).
    #[serde(default)]
    pub structure: Structure,
}

/// Tempo estimate with its alternatives.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tempo {
    /// Main tempo in beats per minute.
    pub bpm: f64,
    /// Candidates, best first (the main tempo is the first one), with their weights.
    pub candidates: Vec<TempoCandidate>,
}

/// One tempo hypothesis and its weight (histogram count or normalised score).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct TempoCandidate {
    /// The tempo, beats per minute.
    pub bpm: f64,
    /// Its support: the histogram count (thesis algorithm) or the normalised score (default algorithm).
    pub weight: f64,
}

/// One beat of the song.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Beat {
    /// Time in seconds from the start of the audio.
    pub time: f64,
    /// How clearly the beat stands out, 0..=1.
    pub strength: f32,
    /// Strong beats are beats 1 and 3 of a 4/4 bar (the thesis's strong/weak split).
    pub strong: bool,
    /// Index of the bar this beat belongs to (0 = the first bar).
    pub bar: u32,
    /// Position in the bar, 1 = downbeat.
    pub in_bar: u8,
}

/// Loudness over the song.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Dynamics {
    /// Samples per second of `levels` and `loudness`.
    pub rate: f64,
    /// Level 1 (softest) ..= 5 (loudest) at `i / rate` seconds.
    pub levels: Vec<u8>,
    /// The loudness curve the levels were quantised from (algorithm-specific units,
    /// e.g. LUFS for the default algorithm).
    pub loudness: Vec<f32>,
    /// Times in seconds of the loudest positions, loudest first.
    pub loudest: Vec<f64>,
    /// Times in seconds of the softest positions, softest first.
    pub softest: Vec<f64>,
    /// Spans where the loudness rises or falls steadily.
    pub spans: Vec<DynamicsSpan>,
}

/// A crescendo or decrescendo.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DynamicsSpan {
    /// Where the change begins, seconds.
    pub start: f64,
    /// Where it ends, seconds.
    pub end: f64,
    /// Rising or falling.
    pub kind: DynamicsChange,
}

/// Direction of a dynamics span.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum DynamicsChange {
    /// The loudness rises over the span.
    Crescendo,
    /// The loudness falls over the span.
    Decrescendo,
}

impl Dynamics {
    /// A constant level for the whole song (used for grids with no audio).
    pub fn constant(level: u8, duration: f64) -> Self {
        let rate = 30.0;
        let n = (duration * rate).ceil().max(1.0) as usize;
        Self {
            rate,
            levels: vec![level.clamp(1, 5); n],
            loudness: vec![0.0; n],
            loudest: Vec::new(),
            softest: Vec::new(),
            spans: Vec::new(),
        }
    }

    /// The level at `seconds` (nearest earlier sample; clamped to the song).
    pub fn level_at(&self, seconds: f64) -> u8 {
        if self.levels.is_empty() {
            return 1;
        }
        let i = (seconds * self.rate).floor();
        let i = if i.is_finite() && i > 0.0 { i as usize } else { 0 };
        self.levels[i.min(self.levels.len() - 1)]
    }
}

impl BeatMap {
    /// A constant-tempo grid: beats every `60 / bpm` seconds from `first_beat`,
    /// `beats_per_bar` to a bar, constant dynamics level 3. This is what a kira
    /// clock or authored music with a known tempo gives, with no analysis.
    pub fn constant_tempo(bpm: f64, duration: f64, first_beat: f64, beats_per_bar: u8) -> Self {
        let bpm = if bpm.is_finite() && bpm > 0.0 { bpm } else { 120.0 };
        let period = 60.0 / bpm;
        let per_bar = beats_per_bar.max(1);
        let mut beats = Vec::new();
        let mut i = 0u32;
        loop {
            let time = first_beat + f64::from(i) * period;
            if time > duration {
                break;
            }
            beats.push(Beat::in_meter(time, 1.0, i, per_bar));
            i += 1;
        }
        Self {
            duration,
            tempo: Tempo { bpm, candidates: vec![TempoCandidate { bpm, weight: 1.0 }] },
            beats,
            dynamics: Dynamics::constant(3, duration),
            settings: AnalysisSettings::Constant { bpm, first_beat, beats_per_bar: per_bar },
            structure: Structure::default(),
        }
    }

    /// A grid from a list of known beats (a `.beats` ground-truth file, a MIDI
    /// tempo map): beats without a bar position are counted in 4/4 from the first.
    pub fn from_listed_beats(listed: &[ListedBeat], duration: f64) -> Self {
        let per_bar = listed.iter().filter_map(|b| b.in_bar).max().unwrap_or(4);
        let mut bar = 0u32;
        let mut beats = Vec::with_capacity(listed.len());
        for (i, item) in listed.iter().enumerate() {
            let in_bar = item.in_bar.unwrap_or((i % 4) as u8 + 1);
            if i > 0 && in_bar <= beats.last().map_or(0, |b: &Beat| b.in_bar) {
                bar += 1;
            }
            let strong = if per_bar == 4 { in_bar == 1 || in_bar == 3 } else { in_bar == 1 };
            beats.push(Beat { time: item.time, strength: 1.0, strong, bar, in_bar });
        }
        let bpm = match (beats.first(), beats.last()) {
            (Some(a), Some(b)) if beats.len() > 1 && b.time > a.time => {
                60.0 * (beats.len() - 1) as f64 / (b.time - a.time)
            }
            _ => 120.0,
        };
        Self {
            duration,
            tempo: Tempo { bpm, candidates: vec![TempoCandidate { bpm, weight: 1.0 }] },
            beats,
            dynamics: Dynamics::constant(3, duration),
            settings: AnalysisSettings::Listed,
            structure: Structure::default(),
        }
    }

    /// The beat number (fractional) at `seconds`. Beat `i` of [`Self::beats`] is
    /// exactly `i as f64`; between beats the value is linear, and outside the
    /// detected beats it continues with the nearest inter-beat interval.
    /// Monotonic in `seconds`.
    pub fn beat_at(&self, seconds: f64) -> f64 {
        let b = &self.beats;
        match b.len() {
            0 => seconds / self.fallback_period(),
            1 => (seconds - b[0].time) / self.fallback_period(),
            n => {
                // Index of the first beat strictly after `seconds`.
                let next = b.partition_point(|beat| beat.time <= seconds);
                let i = next.clamp(1, n - 1) - 1;
                let (t0, t1) = (b[i].time, b[i + 1].time);
                i as f64 + (seconds - t0) / (t1 - t0)
            }
        }
    }

    /// The time in seconds of (fractional) beat number `beat`; the inverse of
    /// [`Self::beat_at`].
    pub fn seconds_at(&self, beat: f64) -> f64 {
        let b = &self.beats;
        match b.len() {
            0 => beat * self.fallback_period(),
            1 => b[0].time + beat * self.fallback_period(),
            n => {
                let floor = beat.floor();
                let i = if floor <= 0.0 { 0 } else { (floor as usize).min(n - 2) };
                let (t0, t1) = (b[i].time, b[i + 1].time);
                t0 + (beat - i as f64) * (t1 - t0)
            }
        }
    }

    /// The beat whose slot contains `seconds` (the last beat at or before it).
    pub fn beat_index_at(&self, seconds: f64) -> Option<usize> {
        self.beats.partition_point(|beat| beat.time <= seconds).checked_sub(1)
    }

    /// Beats to a bar: the most beats any bar of the map counts (4 for a map without beats).
    pub fn beats_per_bar(&self) -> u8 {
        self.beats.iter().map(|b| b.in_bar).max().filter(|&n| n > 0).unwrap_or(4)
    }

    /// How many bars the beats fall into (the last bar may be a lone final downbeat).
    pub fn bar_count(&self) -> u32 {
        self.beats.last().map_or(0, |b| b.bar + 1)
    }

    /// The beat number (as [`Self::beat_at`] counts) where bar `bar` begins (0 = the first
    /// bar): its downbeat, or the song's first beat for a pick-up first bar. Bars past the last
    /// one continue in the song's meter from the last bar's downbeat, so the result always
    /// converts to seconds with [`Self::seconds_at`].
    pub fn bar_start(&self, bar: u32) -> f64 {
        let beats = &self.beats;
        let per_bar = f64::from(self.beats_per_bar());
        let first = beats.partition_point(|b| b.bar < bar);
        if first < beats.len() {
            return first as f64;
        }
        let Some(last) = beats.last() else { return f64::from(bar) * per_bar };
        let last_first = beats.partition_point(|b| b.bar < last.bar);
        let downbeat = last_first as f64 - f64::from(beats[last_first].in_bar.saturating_sub(1));
        downbeat + f64::from(bar - last.bar) * per_bar
    }

    /// Seconds per beat where there are too few beats to measure it.
    fn fallback_period(&self) -> f64 {
        if self.tempo.bpm.is_finite() && self.tempo.bpm > 0.0 { 60.0 / self.tempo.bpm } else { 0.5 }
    }
}

impl Beat {
    /// Beat number `index` of a song in a meter of `per_bar` beats, counted from a downbeat.
    /// In 4/4 beats 1 and 3 are strong; in other meters only the downbeat is.
    pub fn in_meter(time: f64, strength: f32, index: u32, per_bar: u8) -> Self {
        let per_bar = u32::from(per_bar.max(1));
        let in_bar = (index % per_bar) as u8 + 1;
        let strong = if per_bar == 4 { in_bar == 1 || in_bar == 3 } else { in_bar == 1 };
        Self { time, strength, strong, bar: index / per_bar, in_bar }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bars_start_on_their_downbeats_and_continue_past_the_song() {
        let map = grid_with_tempo_change();
        assert_eq!((map.beats_per_bar(), map.bar_count()), (4, 5));
        assert_eq!(map.bar_start(0), 0.0);
        assert_eq!(map.bar_start(3), 12.0);
        assert!((map.seconds_at(map.bar_start(3)) - map.beats[12].time).abs() < 1e-12, "after the tempo change");
        assert_eq!(map.bar_start(7), 28.0, "two bars after the last bar's downbeat");
        // A pick-up: the song starts on beat 3, so bar 0 is its first beat and bar 1 two beats on.
        let listed: Vec<ListedBeat> =
            (0..6).map(|i| ListedBeat { time: 0.5 * f64::from(i), in_bar: Some((i + 2) % 4 + 1) }).collect();
        let pickup = BeatMap::from_listed_beats(&listed, 3.0);
        assert_eq!((pickup.bar_start(0), pickup.bar_start(1), pickup.bar_start(2)), (0.0, 2.0, 6.0));
    }

    fn grid_with_tempo_change() -> BeatMap {
        let mut map = BeatMap::constant_tempo(120.0, 10.0, 0.25, 4);
        // Second half at 100 BPM.
        let mut t = map.beats[9].time;
        for (k, beat) in map.beats.iter_mut().enumerate().skip(10) {
            t += 0.6;
            *beat = Beat::in_meter(t, 1.0, k as u32, 4);
        }
        map
    }

    #[test]
    fn grid_hits_integers_at_beats_and_inverts() {
        let map = grid_with_tempo_change();
        for (i, beat) in map.beats.iter().enumerate() {
            assert_eq!(map.beat_at(beat.time), i as f64);
            assert!((map.seconds_at(i as f64) - beat.time).abs() < 1e-12);
        }
        for k in -40..400 {
            let s = f64::from(k) * 0.037;
            assert!((map.seconds_at(map.beat_at(s)) - s).abs() < 1e-9, "at {s}");
        }
    }

    #[test]
    fn grid_is_monotonic_and_extrapolates_with_local_interval() {
        let map = grid_with_tempo_change();
        let mut prev = f64::NEG_INFINITY;
        for k in -100..2000 {
            let b = map.beat_at(f64::from(k) * 0.01);
            assert!(b > prev);
            prev = b;
        }
        // Before the first beat: 120 BPM; after the last: 100 BPM.
        assert!((map.beat_at(0.0) - (-0.5)).abs() < 1e-12);
        let last = map.beats.len() - 1;
        let t_last = map.beats[last].time;
        assert!((map.beat_at(t_last + 1.2) - (last as f64 + 2.0)).abs() < 1e-9);
    }

    #[test]
    fn meter_labels() {
        let map = BeatMap::constant_tempo(120.0, 4.0, 0.0, 4);
        let labels: Vec<_> = map.beats.iter().map(|b| (b.in_bar, b.strong, b.bar)).collect();
        assert_eq!(&labels[..5], &[(1, true, 0), (2, false, 0), (3, true, 0), (4, false, 0), (1, true, 1)]);
        let waltz = BeatMap::constant_tempo(90.0, 4.0, 0.0, 3);
        assert!(waltz.beats[0].strong && !waltz.beats[1].strong && !waltz.beats[2].strong);
    }

    #[test]
    fn degenerate_grids_do_not_divide_by_zero() {
        let mut map = BeatMap::constant_tempo(120.0, 0.0, 0.0, 4);
        assert_eq!(map.beats.len(), 1);
        assert_eq!(map.beat_at(1.0), 2.0);
        map.beats.clear();
        assert_eq!(map.seconds_at(4.0), 2.0);
        assert_eq!(map.beat_index_at(1.0), None);
    }

    #[test]
    fn from_listed_beats_keeps_bars_and_labels() {
        let listed: Vec<ListedBeat> = [(0.5, 3), (1.0, 4), (1.5, 1), (2.0, 2), (2.5, 3)]
            .map(|(time, n)| ListedBeat { time, in_bar: Some(n) })
            .to_vec();
        let map = BeatMap::from_listed_beats(&listed, 3.0);
        let labels: Vec<_> = map.beats.iter().map(|b| (b.bar, b.in_bar, b.strong)).collect();
        assert_eq!(labels, [(0, 3, true), (0, 4, false), (1, 1, true), (1, 2, false), (1, 3, true)]);
        assert!((map.tempo.bpm - 120.0).abs() < 1e-9);
    }

    #[test]
    fn ron_round_trip() {
        let map = grid_with_tempo_change();
        let text = ron::ser::to_string_pretty(&map, Default::default()).unwrap();
        let back: BeatMap = ron::from_str(&text).unwrap();
        assert_eq!(back, map);
    }
}
