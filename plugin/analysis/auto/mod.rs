//! The default, fully automatic analysis: no per-song threshold, ever.
//!
//! Pipeline (one STFT pass, then cheap curve processing):
//! 1. log-magnitude spectral flux on a log-frequency filterbank (Böck et al. 2012),
//!    level-independent, plus a bass-band flux and the K-weighted frame power;
//!    and a learned beat activation: a small dilated convolutional network
//!    (`activation.rs`, Davies & Böck 2019) fitted on the development sets' exact beat
//!    grids reads the bands and says where the beats are; steps 2–6 run on it where it
//!    is sure of the beats it gives (at least 1.2 times as much activation on them as
//!    halfway between them) and the phase model (step 5) does not dispute them; otherwise
//!    on the onset strength;
//! 2. an autocorrelation tempogram with a log-Gaussian tempo prior (Ellis 2007)
//!    and a Viterbi path through it for the local tempo;
//! 3. dynamic-programming beat tracking that follows that local tempo (Ellis 2007),
//!    also run near 2/3 and 3/2 of that tempo: the sequence on more onset
//!    strength wins (duple/triple level check); sections that follow a pulse
//!    4/3, 3/2, 2/3 or 3/4 as fast as the song's main tempo are tracked again at
//!    that tempo unless they land on clearly more onset strength per second;
//! 4. in a song at one steady tempo, sections that slid a half or a quarter beat
//!    off are moved back onto the one grid most beats share (steady grid);
//!    elsewhere, sections that drifted onto the off-beat are moved back onto the
//!    grid of the longest section (phase slips);
//! 5. a beat phase check: in swung music, beats on the swung off-beat move on by
//!    a third of a period; otherwise beats move by half a period when the
//!    positions between them carry more onset energy in the upper spectrum and
//!    the kick/bass band together;
//! 6. a tempo octave check: where a small fitted model of where each band's onsets
//!    sit within the beats says they are every other beat, the beats halfway are added;
//! 7. meter and bar phase from beat-synchronous bass accents and chord changes;
//! 8. BS.1770 loudness quantised to levels 1..=5 relative to the song.
//!
//! See `docs/analysis.md` for the reasoning and measured accuracy.

mod activation;
mod activation_weights;
mod grid;
mod kweight;
mod level;
mod loudness;
mod meter;
pub(crate) mod octave;
mod octave_weights;
pub(crate) mod phase;
mod phase_weights;
mod sections;
mod slips;
mod spectrum;
mod tempo;
#[cfg(test)]
mod tests;
mod tracker;

use serde::{Deserialize, Serialize};

use crate::analysis::{AnalysisError, AnalysisSettings, Beat, BeatMap, Tempo, TempoCandidate};
use crate::audio::Audio;
use phase::PhaseCurves;
pub(crate) use spectrum::{OCTAVES, octave_levels};

/// Constants of the default algorithm. None of them is a per-song setting: the
/// defaults are meant for every song.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct AutoParams {
    /// Onset-curve frames per second.
    pub frame_rate: f64,
    /// STFT window in seconds (rounded to a power of two in samples).
    pub window_seconds: f64,
    /// Log-frequency filterbank: lowest/highest frequency (Hz) and bands per octave.
    pub min_hz: f64,
    /// Highest frequency of the filterbank, Hz (capped at half the sample rate).
    pub max_hz: f64,
    /// Filterbank bands per octave.
    pub bands_per_octave: f64,
    /// Upper edge of the bass bands used for the bar phase, Hz.
    pub bass_max_hz: f64,
    /// Upper edge of the low band (kick drum, bass) that checks the beat phase, Hz.
    pub phase_bass_hz: f64,
    /// Frames between the spectra differenced by the flux.
    pub flux_lag: usize,
    /// Seconds the onset curve lags the sound it responds to (subtracted from beat times).
    pub onset_latency: f64,
    /// Tempo range searched, BPM.
    pub min_bpm: f64,
    /// Fastest tempo searched, BPM (above `min_bpm`).
    pub max_bpm: f64,
    /// Log-Gaussian tempo prior: centre (BPM) and width (octaves).
    pub prior_bpm: f64,
    /// Standard deviation of the tempo prior, octaves.
    pub prior_octaves: f64,
    /// Tempogram window and hop, seconds.
    pub tempo_window_seconds: f64,
    /// Hop between tempogram windows, seconds.
    pub tempo_hop_seconds: f64,
    /// Cost of a one-octave local tempo change between tempogram windows.
    pub tempo_change_penalty: f64,
    /// Weight of regular beat intervals against onset strength in the beat tracker.
    pub tightness: f32,
    /// How much clearer a 3-beat bar pattern must be than a 4-beat one.
    pub triple_meter_bias: f32,
    /// Dynamics curve rate (Hz), level width (LU), extremes listed, span size.
    pub dynamics_rate: f64,
    /// Width of one dynamics level in LU; level 3 is the song's integrated loudness ± half a step.
    pub level_step_lu: f64,
    /// How many loudest and softest moments to list.
    pub dynamics_extremes: usize,
    /// Least change of the short-term loudness, LU, that makes a crescendo or decrescendo span.
    pub span_min_lu: f64,
    /// Least length of a crescendo or decrescendo span, seconds.
    pub span_min_seconds: f64,
    /// The learned beat activation's beats are kept where the activation at them is at
    /// least this many times the activation halfway between them; otherwise (and where the
    /// front end is not the one the network was fitted on) the onset strength is tracked
    /// and the phase model checks the beats. A value above any contrast (1e9) turns the
    /// activation off.
    pub activation_contrast: f64,
    /// Nor are they kept where the beat phase model scores them below minus this (it is
    /// sure they are the off-beat).
    pub activation_dispute: f64,
}

impl Default for AutoParams {
    fn default() -> Self {
        Self {
            frame_rate: 100.0,
            window_seconds: 0.046,
            min_hz: 30.0,
            max_hz: 16_000.0,
            bands_per_octave: 6.0,
            bass_max_hz: 200.0,
            phase_bass_hz: 100.0,
            flux_lag: 2,
            onset_latency: 0.0,
            min_bpm: 40.0,
            max_bpm: 240.0,
            prior_bpm: 120.0,
            prior_octaves: 1.0,
            tempo_window_seconds: 12.0,
            tempo_hop_seconds: 1.0,
            tempo_change_penalty: 8.0,
            tightness: 800.0,
            triple_meter_bias: 1.3,
            dynamics_rate: 50.0,
            level_step_lu: 3.0,
            dynamics_extremes: 50,
            span_min_lu: 6.0,
            span_min_seconds: 2.0,
            activation_contrast: 1.2,
            activation_dispute: 2.0,
        }
    }
}

/// Shortest audio the default algorithm analyses, seconds.
pub const MIN_SECONDS: f64 = 1.0;
/// Lowest sample rate accepted, Hz.
pub const MIN_SAMPLE_RATE: u32 = 1_000;
/// A peak below this (about -120 dBFS) is silence.
const SILENCE_PEAK: f32 = 1e-6;

/// Analyses `audio` with the default algorithm.
pub fn analyze(audio: &Audio, params: &AutoParams) -> Result<BeatMap, AnalysisError> {
    check_params(params)?;
    let peak = checked_peak(audio)?;
    let duration = audio.duration();
    let features = spectrum::analyze_frames(&audio.samples, audio.sample_rate, peak, params);
    let fps = features.frame_rate;
    let novelty = normalised_novelty(&features.onset, fps).ok_or(AnalysisError::NoBeats)?;
    let tempo_config = tempo::TempoConfig {
        frame_rate: fps,
        min_bpm: params.min_bpm,
        max_bpm: params.max_bpm,
        prior_bpm: params.prior_bpm,
        prior_octaves: params.prior_octaves,
        window_seconds: params.tempo_window_seconds,
        hop_seconds: params.tempo_hop_seconds,
        change_penalty: params.tempo_change_penalty,
    };
    let curves = phase_curves(&features, novelty);
    let phase_checked = |frames: Vec<usize>| match phase::best_shift(&curves, &frames) {
        Some(fraction) => phase::shift(&frames, fraction, curves.full.len()),
        None => frames,
    };
    // Tempo, beats and tempo octave from an onset curve; `check`: the phase model may move
    // the beats by half a period.
    let track = |onset: &[f32], check: bool| {
        let estimate = tempo::estimate(onset, &tempo_config);
        let score = smooth(onset, estimate.period / 32.0);
        let frames = level::best_level(&score, &estimate.local_period, &estimate.tempogram, params.tightness);
        let frames = sections::at_main_tempo(&score, frames, &estimate.tempogram, params.tightness);
        let frames = grid::steady(&frames, score.len()).unwrap_or_else(|| slips::align(&frames, &score));
        let frames = if check { phase_checked(frames) } else { frames };
        // Doubled beats are checked again: at half the tempo the check could only choose
        // between two beats, and the off-beat is a quarter of the way now.
        let frames = match octave::doubled(&curves, &frames, fps, params.max_bpm) {
            Some(doubled) => phase_checked(doubled),
            None => frames,
        };
        (estimate, frames)
    };
    let learned = activation::fits(params, features.band_count)
        .then(|| activation::beat_activation(&features.bands, features.band_count))
        .and_then(|act| {
            let picked = track(&activation::normalised(&act), false);
            let sure = activation::contrast(&act, &picked.1) >= params.activation_contrast;
            let disputed = phase::song_evidence(&curves, &picked.1).shift(params.activation_dispute, false).is_some();
            (sure && !disputed).then_some(picked)
        });
    let from_activation = learned.is_some();
    let (estimate, frames) = learned.unwrap_or_else(|| track(&curves.full, true));
    if frames.len() < 2 {
        return Err(AnalysisError::NoBeats);
    }
    // The beats' strengths, and the frame each sound starts in, are the onset strength's.
    let score = smooth(&curves.full, estimate.period / 32.0);
    let frames = if from_activation { activation::onto_onsets(&frames, &score) } else { frames };

    let radius = ((estimate.period / 8.0).round() as usize).max(1);
    let bass = band_novelty(&features.bass_onset, fps);
    let bass_accents = meter::accents_at(&bass, &frames, radius);
    let change = meter::harmonic_change(&features.chroma, &frames);
    let per_bar = meter::beats_per_bar(&bass_accents, params.triple_meter_bias);
    let positions = meter::bar_positions(&bass_accents, &change, per_bar);
    let strengths = beat_strengths(&score, &frames);
    let mut index = None;
    let beats: Vec<Beat> = frames
        .iter()
        .zip(&strengths)
        .zip(&positions)
        .map(|((&f, &s), &position)| {
            let time = (f as f64 / fps - params.onset_latency).clamp(0.0, duration);
            let number = next_index(index, u32::from(position), u32::from(per_bar));
            index = Some(number);
            Beat::in_meter(time, s, number, per_bar)
        })
        .collect();

    let bpm = main_tempo(&beats).unwrap_or(60.0 * fps / estimate.period);
    let candidates = tempo_candidates(bpm, &estimate.candidates);
    let dynamics_config = loudness::DynamicsConfig {
        rate: params.dynamics_rate,
        level_step_lu: params.level_step_lu,
        extremes: params.dynamics_extremes,
        span_min_lu: params.span_min_lu,
        span_min_seconds: params.span_min_seconds,
    };
    let dynamics = loudness::dynamics(&features.k_power, fps, &dynamics_config);
    Ok(BeatMap {
        duration,
        tempo: Tempo { bpm, candidates },
        beats,
        dynamics,
        settings: AnalysisSettings::Auto(params.clone()),
        structure: super::Structure::default(),
    })
}

/// The largest absolute sample of `audio`, once it is known to be analysable.
fn checked_peak(audio: &Audio) -> Result<f32, AnalysisError> {
    if audio.samples.is_empty() {
        return Err(AnalysisError::Empty);
    }
    if audio.sample_rate < MIN_SAMPLE_RATE {
        return Err(AnalysisError::InvalidSampleRate(audio.sample_rate));
    }
    let duration = audio.duration();
    if duration < MIN_SECONDS {
        return Err(AnalysisError::TooShort { seconds: duration, minimum: MIN_SECONDS });
    }
    let mut peak = 0f32;
    for (index, &s) in audio.samples.iter().enumerate() {
        if !s.is_finite() {
            return Err(AnalysisError::NonFinite { index });
        }
        peak = peak.max(s.abs());
    }
    if peak < SILENCE_PEAK {
        return Err(AnalysisError::Silent);
    }
    Ok(peak)
}

/// The curves the beat phase is judged on, `novelty` being the full band's.
fn phase_curves(features: &spectrum::Features, novelty: Vec<f32>) -> PhaseCurves {
    let fps = features.frame_rate;
    let octave =
        |k: usize| -> Vec<f32> { features.octave_onset.iter().skip(k).step_by(spectrum::OCTAVES).copied().collect() };
    PhaseCurves {
        bright: band_novelty(&features.bright_onset, fps),
        low: band_novelty(&features.low_onset, fps),
        octaves: std::array::from_fn(|k| band_novelty(&octave(k), fps)),
        full: novelty,
        levels: features
            .octave_level
            .chunks_exact(spectrum::OCTAVES)
            .map(|l| l.try_into().expect("an octave level each"))
            .collect(),
    }
}

/// A band's novelty; a band with no onsets at all (silence there) gives a flat curve.
fn band_novelty(onset: &[f32], fps: f64) -> Vec<f32> {
    normalised_novelty(onset, fps).unwrap_or_else(|| vec![0.0; onset.len()])
}

/// The log band spectrogram of `audio` that the learned beat activation reads: the
/// number of bands, then their values frame by frame. The data `tools/activation/train.py`
/// fits the network on (`examples/activation_data.rs`).
pub fn band_spectrogram(audio: &Audio, params: &AutoParams) -> Result<(usize, Vec<f32>), AnalysisError> {
    check_params(params)?;
    let peak = checked_peak(audio)?;
    let features = spectrum::analyze_frames(&audio.samples, audio.sample_rate, peak, params);
    Ok((features.band_count, features.bands))
}

/// The beat phase features of given beats in a song, for fitting the phase model
/// (`examples/phase_features.rs`, `tools/phase/fit.py`): the features the tracker
/// judges its own beats by.
pub struct PhaseProbe {
    curves: PhaseCurves,
    frame_rate: f64,
}

impl PhaseProbe {
    /// Runs the front end of [`analyze`] on `audio`.
    pub fn new(audio: &Audio, params: &AutoParams) -> Result<Self, AnalysisError> {
        check_params(params)?;
        let peak = checked_peak(audio)?;
        let features = spectrum::analyze_frames(&audio.samples, audio.sample_rate, peak, params);
        let novelty = normalised_novelty(&features.onset, features.frame_rate).ok_or(AnalysisError::NoBeats)?;
        Ok(Self { frame_rate: features.frame_rate, curves: phase_curves(&features, novelty) })
    }

    /// The features ([`phase_feature_names`]) of beats at `beat_times` (seconds); those
    /// outside the song are left out. `None` for fewer than 8 beats.
    pub fn features(&self, beat_times: &[f64]) -> Option<[f64; phase::FEATURES]> {
        let frames = self.frames(beat_times);
        (frames.len() >= 8).then(|| phase::half_beat_features(&self.curves, &frames))
    }

    /// The tempo octave features ([`octave_feature_names`]) of beats at `beat_times`
    /// (seconds), for fitting the octave model (`tools/octave/fit.py`). `None` for
    /// fewer than 8 beats.
    pub fn octave_features(&self, beat_times: &[f64]) -> Option<[f64; octave::FEATURES]> {
        let frames = self.frames(beat_times);
        (frames.len() >= 8).then(|| octave::features(&self.curves, &frames, self.frame_rate))
    }

    /// Whether the phase check keeps beats at `beat_times` (seconds) where they are: the
    /// beats the tracker would go on with.
    pub fn phase_kept(&self, beat_times: &[f64]) -> bool {
        phase::best_shift(&self.curves, &self.frames(beat_times)).is_none()
    }

    /// The frames of `beat_times` that fall inside the song.
    fn frames(&self, beat_times: &[f64]) -> Vec<usize> {
        beat_times
            .iter()
            .map(|t| (t * self.frame_rate).round())
            .filter(|&f| f >= 0.0 && f < self.curves.full.len() as f64)
            .map(|f| f as usize)
            .collect()
    }
}

/// Names of the tempo octave features, in the order of [`PhaseProbe::octave_features`].
pub fn octave_feature_names() -> Vec<String> {
    octave::feature_names()
}

/// Names of the beat phase features, in the order of [`PhaseProbe::features`]: the three
/// band log ratios, then per octave `shape`/`contrast` at each position (`o2.shape3`), then
/// per band the envelope change at a quarter and at half a beat (`mid.change_half`).
pub fn phase_feature_names() -> Vec<String> {
    let half = phase::BINS / 2;
    let mut names: Vec<String> = ["full", "bright", "low"].map(String::from).to_vec();
    for o in 0..spectrum::OCTAVES {
        for kind in ["shape", "contrast"] {
            names.extend((0..half).map(|k| format!("o{o}.{kind}{k}")));
        }
    }
    for band in ["low", "mid", "high"] {
        names.extend(["change_quarter", "change_half"].map(|scale| format!("{band}.{scale}")));
    }
    debug_assert_eq!(names.len(), phase::FEATURES);
    names
}

fn check_params(p: &AutoParams) -> Result<(), AnalysisError> {
    let bad = |name: &'static str, reason: &str| Err(AnalysisError::InvalidParameter { name, reason: reason.into() });
    let positive = [
        ("frame_rate", p.frame_rate),
        ("window_seconds", p.window_seconds),
        ("min_hz", p.min_hz),
        ("bands_per_octave", p.bands_per_octave),
        ("min_bpm", p.min_bpm),
        ("prior_bpm", p.prior_bpm),
        ("prior_octaves", p.prior_octaves),
        ("tempo_window_seconds", p.tempo_window_seconds),
        ("tempo_hop_seconds", p.tempo_hop_seconds),
        ("dynamics_rate", p.dynamics_rate),
        ("level_step_lu", p.level_step_lu),
        ("activation_contrast", p.activation_contrast),
        ("activation_dispute", p.activation_dispute),
    ];
    for (name, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return bad(name, "must be a positive number");
        }
    }
    if p.max_hz.is_nan() || p.max_hz <= p.min_hz {
        return bad("max_hz", "must be above min_hz");
    }
    if !(p.max_bpm > p.min_bpm && p.max_bpm.is_finite()) {
        return bad("max_bpm", "must be above min_bpm");
    }
    if !(p.frame_rate <= 1000.0 && p.window_seconds <= 1.0) {
        return bad("frame_rate", "frame rate at most 1000 Hz and window at most 1 s");
    }
    if !(p.tightness.is_finite() && p.tightness >= 0.0) {
        return bad("tightness", "must be a non-negative number");
    }
    if !p.onset_latency.is_finite() || !p.tempo_change_penalty.is_finite() || !p.triple_meter_bias.is_finite() {
        return bad("onset_latency", "all parameters must be finite");
    }
    Ok(())
}

/// The onset curve minus its local mean (1 s), half-wave rectified and divided by
/// its standard deviation. `None` when the curve is flat (no onsets at all).
fn normalised_novelty(onset: &[f32], fps: f64) -> Option<Vec<f32>> {
    let width = (fps.round() as usize).max(1);
    let mut prefix = Vec::with_capacity(onset.len() + 1);
    prefix.push(0f64);
    for v in onset {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + f64::from(*v));
    }
    let mut out: Vec<f32> = (0..onset.len())
        .map(|t| {
            let lo = t.saturating_sub(width / 2);
            let hi = (lo + width).min(onset.len());
            let mean = (prefix[hi] - prefix[lo]) / (hi - lo) as f64;
            (f64::from(onset[t]) - mean).max(0.0) as f32
        })
        .collect();
    let n = out.len().max(1) as f64;
    let mean = out.iter().map(|&v| f64::from(v)).sum::<f64>() / n;
    let var = out.iter().map(|&v| (f64::from(v) - mean).powi(2)).sum::<f64>() / n;
    if var <= 1e-20 {
        return None;
    }
    let scale = (1.0 / var.sqrt()) as f32;
    out.iter_mut().for_each(|v| *v *= scale);
    Some(out)
}

/// Gaussian smoothing with standard deviation `sigma` frames (unnormalised kernel
/// peak 1, as in Ellis 2007, so the onset scale the tightness refers to is kept).
pub(crate) fn smooth(x: &[f32], sigma: f64) -> Vec<f32> {
    let sigma = sigma.max(0.5);
    let radius = (3.0 * sigma).ceil() as usize;
    let kernel: Vec<f32> = (0..=2 * radius)
        .map(|k| {
            let d = k as f64 - radius as f64;
            (-0.5 * (d / sigma).powi(2)).exp() as f32
        })
        .collect();
    (0..x.len())
        .map(|t| {
            let mut acc = 0f32;
            for (k, w) in kernel.iter().enumerate() {
                if let Some(&v) = (t + k).checked_sub(radius).and_then(|i| x.get(i)) {
                    acc += w * v;
                }
            }
            acc
        })
        .collect()
}

/// The running beat number of a beat at `position` in its bar: the first number
/// after the previous beat's with that position (a jump in position makes a
/// short or long bar). The first beat's number is its position.
fn next_index(previous: Option<u32>, position: u32, per_bar: u32) -> u32 {
    let Some(previous) = previous else { return position };
    let bar_start = previous - previous % per_bar;
    if bar_start + position > previous { bar_start + position } else { bar_start + per_bar + position }
}

/// Beat strengths in 0..=1: the onset score at each beat over the 95th percentile.
fn beat_strengths(score: &[f32], frames: &[usize]) -> Vec<f32> {
    let values: Vec<f32> = frames.iter().map(|&f| score[f]).collect();
    let mut sorted = values.clone();
    sorted.sort_by(f32::total_cmp);
    let reference = sorted[((sorted.len() - 1) as f64 * 0.95).round() as usize];
    values.iter().map(|&v| if reference > 0.0 { (v / reference).clamp(0.0, 1.0) } else { 0.0 }).collect()
}

/// The song's main tempo: 60 / the median of the mean beat interval over spans of
/// 8 beats (precise despite the frame grid, and the most common tempo when it changes).
fn main_tempo(beats: &[Beat]) -> Option<f64> {
    const SPAN: usize = 8;
    let span = SPAN.min(beats.len().checked_sub(1)?);
    if span == 0 {
        return None;
    }
    let mut intervals: Vec<f64> =
        beats.windows(span + 1).map(|w| (w[span].time - w[0].time) / span as f64).filter(|d| *d > 0.0).collect();
    intervals.sort_by(f64::total_cmp);
    intervals.get(intervals.len() / 2).map(|d| 60.0 / d)
}

/// Candidates for the map: the main tempo first, then the tempogram's other peaks.
fn tempo_candidates(bpm: f64, peaks: &[(f64, f64)]) -> Vec<TempoCandidate> {
    let near = |a: f64, b: f64| (a / b - 1.0).abs() < 0.04;
    let main_weight = peaks.iter().find(|(b, _)| near(*b, bpm)).map_or(0.0, |p| p.1);
    let mut out = vec![TempoCandidate { bpm, weight: main_weight }];
    out.extend(peaks.iter().filter(|(b, _)| !near(*b, bpm)).map(|&(bpm, weight)| TempoCandidate { bpm, weight }));
    out
}
