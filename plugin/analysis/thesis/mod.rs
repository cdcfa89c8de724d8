//! The thesis's analysis family (chapter 3), faithfully: Tzanetakis's tempo
//! detector (§3.1), the Goto-derived beat detector with its percentage
//! threshold (§3.2.2) and the dynamics extraction (§3.3).
//!
//! The detector needs the threshold set per song, as the thesis says; the
//! default family (elsewhere in `analysis`) does not. Every constant the
//! thesis fixes is a constant in the submodules; the values it tuned by hand
//! are the fields of [`ThesisParams`], and their defaults are the thesis's.
//!
//! Strong and weak beats follow the thesis's 4/4 reading (§3.1.2, ch. 4):
//! counting from the first detected beat, beats 1 and 3 of each bar of four
//! are strong, 2 and 4 weak. The detector knows no bar phase of its own.
//!
//! Input of any sample rate is first resampled to 44.1 kHz (the rate every
//! thesis constant assumes) and its mean (DC offset) removed: full-wave
//! rectification of an offset signal would otherwise hide the beat envelope.

mod beats;
mod dwt;
mod dynamics;
mod onsets;
mod resample;
mod tempo;

#[cfg(test)]
mod reproduction;

use serde::{Deserialize, Serialize};

use crate::analysis::{AnalysisError, AnalysisSettings, Beat, BeatMap, Tempo, TempoCandidate};
use crate::audio::Audio;

pub use resample::THESIS_RATE;

/// The hand-tuned values of the thesis algorithm. `Default` gives the thesis's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ThesisParams {
    /// The beat detector's percentage threshold, 0 < threshold ≤ 1: onsets
    /// within the top `threshold` of each band's range are kept. The thesis
    /// uses 0.9 for clean signals and lowers it as noise grows (0.72, 0.45,
    /// 0.35, 0.25 in tables 3.1 and 3.3); it "changes from song to song".
    pub threshold: f32,
    /// The IBI rule's error in frame-times (the thesis's 5).
    pub ibi_error_frames: f64,
    /// Standard deviation of the Gaussian that smooths each band's onset
    /// curve, in frame-times (the thesis gives none; 1 frame-time = 5.8 ms).
    pub smoothing_frames: f64,
    /// The octave rule: when the two highest histogram peaks differ by an
    /// amplitude within `[low, high]`, the second is the tempo (500, 5000).
    pub octave_rule: [f64; 2],
    /// Dynamics values per second (the thesis worked at 24 fps; 30 serves
    /// animation at any common frame rate with sampling by `level_at`).
    pub dynamics_rate: f64,
}

impl Default for ThesisParams {
    fn default() -> Self {
        Self {
            threshold: 0.9,
            ibi_error_frames: 5.0,
            smoothing_frames: 1.0,
            octave_rule: [500.0, 5000.0],
            dynamics_rate: 30.0,
        }
    }
}

impl ThesisParams {
    /// The defaults with another threshold.
    pub fn with_threshold(threshold: f32) -> Self {
        Self { threshold, ..Self::default() }
    }

    fn validate(&self) -> Result<(), AnalysisError> {
        let bad =
            |name: &'static str, reason: &str| Err(AnalysisError::InvalidParameter { name, reason: reason.into() });
        if !(self.threshold > 0.0 && self.threshold <= 1.0) {
            return bad("threshold", "must be in 0 < threshold <= 1 (0.9 = the thesis's 90 %)");
        }
        if !(self.ibi_error_frames.is_finite() && self.ibi_error_frames >= 0.0) {
            return bad("ibi_error_frames", "must be a finite number >= 0");
        }
        if !(self.smoothing_frames.is_finite() && (0.0..=100.0).contains(&self.smoothing_frames)) {
            return bad("smoothing_frames", "must be between 0 and 100 frame-times");
        }
        let [low, high] = self.octave_rule;
        if !(low.is_finite() && high.is_finite() && low <= high) {
            return bad("octave_rule", "must be two finite amplitudes, low <= high");
        }
        if !(self.dynamics_rate.is_finite() && (1.0..=1000.0).contains(&self.dynamics_rate)) {
            return bad("dynamics_rate", "must be between 1 and 1000 per second");
        }
        Ok(())
    }
}

/// Analyses `audio` with the thesis algorithms.
pub fn analyze(audio: &Audio, params: &ThesisParams) -> Result<BeatMap, AnalysisError> {
    analyze_with_progress(audio, params, &mut |_| {})
}

/// [`analyze`], reporting the fraction done (0..=1, rising) to `progress`.
pub fn analyze_with_progress(
    audio: &Audio,
    params: &ThesisParams,
    progress: &mut dyn FnMut(f32),
) -> Result<BeatMap, AnalysisError> {
    params.validate()?;
    let samples = prepare(audio)?;
    let rate = f64::from(THESIS_RATE);

    let estimate = tempo::detect(&samples, rate, params.octave_rule, &mut |f| progress(0.35 * f));
    let raw = onsets::band_onsets(&samples, rate, &mut |f| progress(0.35 + 0.55 * f));
    let bands: [Vec<f32>; onsets::BANDS] =
        std::array::from_fn(|i| onsets::gaussian_smooth(&raw[i], params.smoothing_frames));
    drop(raw);
    let selected = match estimate.bpm {
        Some(bpm) => {
            // Eq. 3.11: the inter-beat interval in frame-times.
            let ibi = rate / (bpm / 60.0) / onsets::HOP as f64;
            let frames =
                beats::select_beats(&beats::estimated_beats(&bands, params.threshold), ibi, params.ibi_error_frames);
            beats::with_strength(&frames, &bands)
        }
        None => Vec::new(),
    };
    let dynamics = dynamics::extract(&samples, rate, params.dynamics_rate);
    progress(1.0);

    let beats = selected
        .iter()
        .enumerate()
        .map(|(i, b)| Beat::in_meter(frame_time(b.frame), b.strength, i as u32, 4))
        .collect();
    Ok(BeatMap {
        duration: audio.duration(),
        tempo: tempo_with_candidates(&estimate),
        beats,
        dynamics,
        settings: AnalysisSettings::Thesis(params.clone()),
        structure: super::Structure::default(),
    })
}

/// Seconds of frame-time `frame`. Eq. 3.12 (`onset · stepSize / Fs`) gives the
/// frame's start; the centre of its 1024-sample span is used instead, which
/// is where an onset that the frame detects lies on average (eq. 3.12's
/// times come out about 12 ms early on the synthetic signals).
fn frame_time(frame: usize) -> f64 {
    (frame * onsets::HOP + onsets::FRAME / 2) as f64 / f64::from(THESIS_RATE)
}

/// The chosen tempo first, then the other histogram peaks, highest first.
/// With no periodicity at all the tempo is 0 BPM and there are no candidates.
fn tempo_with_candidates(estimate: &tempo::TempoEstimate) -> Tempo {
    const CANDIDATES: usize = 5;
    let Some(bpm) = estimate.bpm else {
        return Tempo { bpm: 0.0, candidates: Vec::new() };
    };
    let chosen = estimate.peaks.iter().find(|p| p.0 == bpm).copied().unwrap_or((bpm, 0.0));
    let candidates = std::iter::once(chosen)
        .chain(estimate.peaks.iter().copied().filter(|p| p.0 != bpm))
        .take(CANDIDATES)
        .map(|(bpm, weight)| TempoCandidate { bpm, weight })
        .collect();
    Tempo { bpm, candidates }
}

/// Checks the input and returns it mono at 44.1 kHz with its mean removed.
fn prepare(audio: &Audio) -> Result<Vec<f32>, AnalysisError> {
    if audio.samples.is_empty() {
        return Err(AnalysisError::Empty);
    }
    if !(4_000..=768_000).contains(&audio.sample_rate) {
        return Err(AnalysisError::InvalidSampleRate(audio.sample_rate));
    }
    if let Some(index) = audio.samples.iter().position(|s| !s.is_finite()) {
        return Err(AnalysisError::NonFinite { index });
    }
    let minimum = tempo::WINDOW as f64 / f64::from(THESIS_RATE);
    if audio.duration() < minimum {
        return Err(AnalysisError::TooShort { seconds: audio.duration(), minimum });
    }
    let mut samples = resample::to_thesis_rate(&audio.samples, audio.sample_rate);
    let mean = (samples.iter().map(|&s| f64::from(s)).sum::<f64>() / samples.len() as f64) as f32;
    samples.iter_mut().for_each(|s| *s -= mean);
    // -120 dBFS: nothing a listener (or a dancer) could hear.
    if samples.iter().all(|s| s.abs() < 1e-6) {
        return Err(AnalysisError::Silent);
    }
    Ok(samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::synth::BeepSignal;

    /// 8 s of 82-BPM beeps with light noise.
    fn short_song() -> (Audio, Vec<f64>) {
        BeepSignal { beats: 10, length: 8 * 44_100, ..BeepSignal::table_3_1(Some(50.0)) }.render()
    }

    fn times(map: &BeatMap) -> Vec<f64> {
        map.beats.iter().map(|b| b.time).collect()
    }

    fn assert_sane(map: &BeatMap) {
        assert!(map.tempo.bpm.is_finite() && map.duration.is_finite());
        assert!(map.beats.windows(2).all(|w| w[0].time < w[1].time));
        assert!(map.beats.iter().all(|b| b.time.is_finite() && (0.0..=1.0).contains(&b.strength)));
        assert!(map.dynamics.loudness.iter().all(|v| v.is_finite()));
        assert!(map.dynamics.levels.iter().all(|l| (1..=5).contains(l)));
        assert!(map.dynamics.rate >= 30.0);
        assert!(map.dynamics.levels.len() as f64 >= map.duration * 30.0 - 1.0);
    }

    #[test]
    fn a_short_song_gives_a_full_map() {
        let (audio, truth) = short_song();
        let map = analyze(&audio, &ThesisParams::default()).unwrap();
        assert_sane(&map);
        assert_eq!(map.tempo.bpm, 82.0);
        assert_eq!(map.tempo.candidates[0].bpm, 82.0);
        let found = times(&map);
        assert_eq!(found.len(), truth.len(), "{found:?}");
        for (f, t) in found.iter().zip(&truth) {
            assert!((f - t).abs() < 0.03, "{f} vs {t}");
        }
        // The thesis's 4/4 reading from the first beat: strong, weak, strong, weak.
        let labels: Vec<(bool, u8, u32)> = map.beats.iter().map(|b| (b.strong, b.in_bar, b.bar)).take(5).collect();
        assert_eq!(labels, [(true, 1, 0), (false, 2, 0), (true, 3, 0), (false, 4, 0), (true, 1, 1)]);
        assert_eq!(map.settings, AnalysisSettings::Thesis(ThesisParams::default()));
        let text = ron::ser::to_string(&map).unwrap();
        assert_eq!(ron::from_str::<BeatMap>(&text).unwrap(), map);
    }

    #[test]
    fn dc_offset_clipping_and_other_rates_keep_the_beats() {
        let (audio, _) = short_song();
        let reference = times(&analyze(&audio, &ThesisParams::default()).unwrap());
        let shifted = Audio::new(audio.samples.iter().map(|s| s + 0.4).collect(), 44_100);
        let clipped = Audio::new(audio.samples.iter().map(|s| (s * 4.0).clamp(-1.0, 1.0)).collect(), 44_100);
        let half_rate = Audio::new(audio.samples.iter().step_by(2).copied().collect(), 22_050);
        for (name, variant) in [("dc", shifted), ("clipped", clipped), ("22050 Hz", half_rate)] {
            let map = analyze(&variant, &ThesisParams::default()).unwrap();
            assert_sane(&map);
            let found = times(&map);
            assert_eq!(found.len(), reference.len(), "{name}: {found:?}");
            assert!(found.iter().zip(&reference).all(|(a, b)| (a - b).abs() < 0.02), "{name}: {found:?}");
        }
    }

    #[test]
    fn noise_gives_a_sane_map() {
        let mut noise = crate::synth::Noise::new(9);
        let audio = Audio::new((0..5 * 44_100).map(|_| noise.next_f32() * 0.5).collect(), 44_100);
        assert_sane(&analyze(&audio, &ThesisParams::default()).unwrap());
        // A steady tone: no periodicity, a map with no beats rather than an error.
        let tone = Audio::new((0..3 * 44_100).map(|n| (n as f32 * 0.05).sin() * 0.5).collect(), 44_100);
        assert_sane(&analyze(&tone, &ThesisParams::default()).unwrap());
    }

    #[test]
    fn bad_input_gives_clear_errors() {
        let params = ThesisParams::default();
        assert_eq!(analyze(&Audio::new(vec![], 44_100), &params), Err(AnalysisError::Empty));
        assert!(matches!(analyze(&Audio::new(vec![0.3], 44_100), &params), Err(AnalysisError::TooShort { .. })));
        assert_eq!(analyze(&Audio::new(vec![0.0; 100_000], 0), &params), Err(AnalysisError::InvalidSampleRate(0)));
        assert_eq!(analyze(&Audio::new(vec![0.0; 100_000], 44_100), &params), Err(AnalysisError::Silent));
        assert_eq!(analyze(&Audio::new(vec![0.25; 100_000], 44_100), &params), Err(AnalysisError::Silent));
        let mut samples = vec![0.1; 100_000];
        samples[77] = f32::NAN;
        assert_eq!(analyze(&Audio::new(samples, 44_100), &params), Err(AnalysisError::NonFinite { index: 77 }));
        let (audio, _) = short_song();
        for bad in [
            ThesisParams::with_threshold(0.0),
            ThesisParams::with_threshold(f32::NAN),
            ThesisParams { octave_rule: [5000.0, 500.0], ..params.clone() },
            ThesisParams { dynamics_rate: 0.0, ..params.clone() },
            ThesisParams { ibi_error_frames: -1.0, ..params.clone() },
        ] {
            assert!(matches!(analyze(&audio, &bad), Err(AnalysisError::InvalidParameter { .. })), "{bad:?}");
        }
    }

    #[test]
    fn params_default_to_the_thesis_and_read_partial_ron() {
        let params: ThesisParams = ron::from_str("(threshold: 0.45)").unwrap();
        assert_eq!(params, ThesisParams::with_threshold(0.45));
        assert_eq!(params.ibi_error_frames, 5.0);
        assert_eq!(params.octave_rule, [500.0, 5000.0]);
        let mut seen = Vec::new();
        analyze_with_progress(&short_song().0, &params, &mut |f| seen.push(f)).unwrap();
        assert!(seen.windows(2).all(|w| w[0] <= w[1]) && seen.last() == Some(&1.0));
    }
}
