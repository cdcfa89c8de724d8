//! A causal, streaming beat tracker: samples in as they are played, each beat announced a
//! little before it falls. Pure Rust, no bevy types.
//!
//! It uses nothing beyond the samples delivered so far:
//! 1. **Onset strength** (`onset`, `novelty`): the log-magnitude spectral flux of the offline
//!    front end (a ≈ 46 ms Hann window every 10 ms, 6 bands per octave, 30 Hz–16 kHz), each
//!    frame computed as soon as its last sample arrives; minus its trailing 1 s mean, half-wave
//!    rectified, divided by its running RMS.
//! 2. **Tempo** (`tempo`): a leaky autocorrelation of that curve (every lag forgets with the same
//!    time constant), scored with the offline tempogram's comb and log-Gaussian prior; the
//!    period follows its own peak and jumps to another only when that one is clearly better,
//!    or when a 2 s memory copy of the same scores has held another period for 0.8 s.
//! 3. **Beat phase** (`grid`): every half second the last seconds of that curve are tracked
//!    again with the offline dynamic programming (Ellis 2007) at the current period; the best
//!    chain's last beat and the period give the grid the next beats are predicted on. A window
//!    nearer the announced beats' off-beat than their beat replaces them only when it scores
//!    clearly more. Each beat is announced once it is within the lead time, and is final.
//! 4. **Tempo octave**: fast music is often followed at half its tempo (the prior leans to
//!    120 BPM). The offline tempo octave model (`auto::octave`) reads the phase check's running
//!    templates; where it says the beats are every other beat (by the offline margin, or more
//!    with less than 32 beats of evidence), the period halves until the tempo or level changes.
//! 5. **Bar and level** (`meter`, `loudness`): the low band's accents at the passed beats give
//!    the meter and the downbeat; the momentary loudness against the song's loudness so far
//!    gives the level 1..=5.
//!
//! A silence (momentary loudness below `silence_lufs` for `silence_seconds`) unlocks the
//! tracker: no beats are announced until the music has sounded `lock_seconds` again. See
//! `docs/analysis.md` ("The live tracker") for the measured accuracy and latency.

// The offline front end's K-weighting, compiled once more here: `auto::kweight` is private to
// `auto`, and a second copy of the filter design would drift from the first.
mod grid;
#[allow(clippy::duplicate_mod, reason = "shares auto/kweight.rs instead of copying it")]
#[path = "../auto/kweight.rs"]
mod kweight;
mod loudness;
mod meter;
mod novelty;
mod onset;
mod phase;
mod tempo;
#[cfg(test)]
mod tests;

use std::collections::VecDeque;

use grid::WindowGrid;
use loudness::Loudness;
use meter::Meter;
use novelty::Novelty;
use onset::OnsetStream;
use phase::{PhaseCheck, PhaseSetup};
use tempo::{TempoSetup, TempoTracker};

/// How many announced beats [`LiveTracker::beat_at`] interpolates between.
const RECENT_BEATS: usize = 16;

/// The live tracker's constants. The defaults are meant for every song.
#[derive(Clone, Debug, PartialEq)]
pub struct LiveParams {
    /// Onset-curve frames per second (the hop is the nearest whole number of samples).
    pub frame_rate: f64,
    /// STFT window, seconds (rounded to a power of two in samples).
    pub window_seconds: f64,
    /// Lowest frequency of the log-frequency filterbank, Hz.
    pub min_hz: f64,
    /// Highest frequency of the filterbank, Hz (capped at half the sample rate).
    pub max_hz: f64,
    /// Filterbank bands per octave.
    pub bands_per_octave: f64,
    /// Upper edge of the low band (kick drum, bass) whose accents give the bar position, Hz.
    pub low_hz: f64,
    /// Frames between the spectra differenced by the flux.
    pub flux_lag: usize,
    /// Seconds over which the onset curve's trailing mean is taken.
    pub mean_seconds: f64,
    /// Time constant of the onset curve's running RMS, seconds.
    pub rms_seconds: f64,
    /// The smallest RMS the onset curve is divided by (flux units: log band magnitudes).
    pub onset_floor: f32,
    /// Slowest tempo followed, BPM.
    pub min_bpm: f64,
    /// Fastest tempo followed, BPM.
    pub max_bpm: f64,
    /// Centre of the log-Gaussian tempo prior, BPM.
    pub prior_bpm: f64,
    /// Standard deviation of the tempo prior, octaves.
    pub prior_octaves: f64,
    /// Time constant of the tempo autocorrelation's memory, seconds.
    pub tempo_memory_seconds: f64,
    /// A tempo peak must score this many times the current one's to replace it.
    pub tempo_hysteresis: f64,
    /// The least weight the song's tempo salience so far gives a tempo (1: salience unused).
    pub salience_floor: f64,
    /// The tempo scores weigh the autocorrelation at lag `l` by `1 - l / taper` (in seconds), as
    /// the offline tempogram's windows of this length do.
    pub tempo_taper_seconds: f64,
    /// Seconds of onset history the duple/triple level check folds.
    pub level_seconds: f64,
    /// A level 2/3 or 3/2 as fast needs this many times the onset rate on its beat grid.
    pub level_margin: f64,
    /// Seconds between tempo re-estimates.
    pub tempo_update_seconds: f64,
    /// Seconds of sound before the first beat is announced (and again after a silence).
    pub lock_seconds: f64,
    /// Seconds of onset history the beat tracker re-tracks (the window).
    pub retrack_seconds: f64,
    /// Seconds between re-trackings of the window.
    pub retrack_hop_seconds: f64,
    /// How strictly beat intervals keep to the period (the offline tracker's tightness).
    pub tightness: f32,
    /// A window's phase within this share of a period of the announced beats' agrees with them;
    /// one further off (short of the off-beat zone, 0.4) moves them, and the phase evidence
    /// starts afresh.
    pub phase_tolerance: f64,
    /// A beat is announced when it is predicted within this many seconds.
    pub lead_seconds: f64,
    /// Momentary loudness below which the stream is silent, LUFS.
    pub silence_lufs: f64,
    /// Seconds of silence that unlock the tracker.
    pub silence_seconds: f64,
    /// Width of one loudness level, LU (level 3 is the loudness so far).
    pub level_step_lu: f64,
    /// Beats over which the half-beat phase evidence fades to 1/e.
    pub phase_memory_beats: f64,
    /// Beats measured before the phase check may move the beats (and again after a move).
    pub phase_min_beats: u32,
    /// The phase check moves the beats by half a period when the phase model (`auto::phase`)
    /// scores them below minus this with 32 beats of evidence (with `n` beats, this times
    /// `sqrt(32 / n)`).
    pub phase_margin: f64,
    /// Beats over which the bar accents fade to 1/e.
    pub meter_memory_beats: f64,
    /// Triple meter needs this many times the accent contrast of quadruple meter.
    pub triple_meter_bias: f64,
}

impl Default for LiveParams {
    /// The front end, the tempo prior, the meter bias and the level step are the offline
    /// default algorithm's ([`AutoParams`](crate::analysis::auto::AutoParams)).
    fn default() -> Self {
        let offline = crate::analysis::auto::AutoParams::default();
        Self {
            frame_rate: offline.frame_rate,
            window_seconds: offline.window_seconds,
            min_hz: offline.min_hz,
            max_hz: offline.max_hz,
            bands_per_octave: offline.bands_per_octave,
            low_hz: offline.phase_bass_hz,
            flux_lag: offline.flux_lag,
            mean_seconds: 1.0,
            rms_seconds: 4.0,
            onset_floor: 0.05,
            min_bpm: 60.0,
            max_bpm: 200.0,
            prior_bpm: offline.prior_bpm,
            prior_octaves: offline.prior_octaves,
            tempo_memory_seconds: 4.0,
            tempo_hysteresis: 1.1,
            salience_floor: 0.3,
            tempo_taper_seconds: 8.0,
            level_seconds: 8.0,
            level_margin: 1.1,
            tempo_update_seconds: 0.1,
            lock_seconds: 2.0,
            retrack_seconds: 10.0,
            retrack_hop_seconds: 0.5,
            tightness: offline.tightness,
            phase_tolerance: 0.05,
            lead_seconds: 0.08,
            silence_lufs: -60.0,
            silence_seconds: 1.0,
            level_step_lu: offline.level_step_lu,
            phase_memory_beats: 64.0,
            phase_min_beats: 8,
            phase_margin: 1.0,
            meter_memory_beats: 16.0,
            triple_meter_bias: f64::from(offline.triple_meter_bias),
        }
    }
}

/// One beat, announced before it falls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LiveBeat {
    /// Predicted time of the beat, seconds of the stream.
    pub time: f64,
    /// Stream time when it was announced: [`LiveTracker::now`] at the sample where the tracker
    /// decided (inside the block being pushed).
    pub announced_at: f64,
    /// The tempo when it was announced, BPM.
    pub bpm: f64,
    /// Running beat number: 0 at the first beat; after a silence it goes on by the beats the
    /// silence held at the old tempo.
    pub index: u64,
    /// Position in the bar, 0 = downbeat.
    pub bar_position: u8,
    /// Beats in the bar: 4 or 3.
    pub beats_per_bar: u8,
    /// Loudness level 1..=5 when it was announced (3 = the song's loudness so far).
    pub level: u8,
}

/// The last announced beat: where the next prediction starts from.
#[derive(Clone, Copy, Debug)]
struct Anchor {
    frame: f64,
    time: f64,
    index: u64,
}

/// The streaming beat tracker. Feed it the samples as they are played with [`push`](Self::push).
pub struct LiveTracker {
    params: LiveParams,
    sample_rate: u32,
    /// Samples delivered so far.
    samples: u64,
    /// Onset frames per second (the sample rate over the whole-sample hop).
    fps: f64,
    update_frames: u64,
    window_frames: usize,
    hop_frames: u64,
    lock_frames: u64,
    silence_frames: u64,
    onset: OnsetStream,
    novelty: Novelty,
    tempo: TempoTracker,
    grid: WindowGrid,
    /// Onset frames pushed so far.
    frames: u64,
    loudness: Loudness,
    meter: Meter,
    phase: PhaseCheck,
    /// Frames of sound since the start or the last silence, and consecutive quiet frames.
    heard: u64,
    quiet: u64,
    locked: bool,
    /// The phase anchor (cleared by a silence) and the last beat announced (kept).
    anchor: Option<Anchor>,
    last: Option<Anchor>,
    /// The last announced beats, (time, index), oldest first.
    recent: VecDeque<(f64, u64)>,
    /// The period (frames) the last beat was announced with.
    last_period: f64,
}

impl LiveTracker {
    /// A tracker for mono samples at `sample_rate` Hz with [`LiveParams::default`].
    pub fn new(sample_rate: u32) -> Self {
        Self::with_params(sample_rate, LiveParams::default())
    }

    /// A tracker with `params`. A sample rate of 0 is taken as 1 Hz (nothing useful comes out).
    pub fn with_params(sample_rate: u32, params: LiveParams) -> Self {
        let sample_rate = sample_rate.max(1);
        let hop = onset::hop_samples(sample_rate, params.frame_rate);
        let fps = f64::from(sample_rate) / hop as f64;
        let onset = OnsetStream::new(sample_rate, &params);
        let frames = |seconds: f64| (seconds * fps).round().max(1.0) as u64;
        let tempo = TempoTracker::new(&TempoSetup {
            frame_rate: fps,
            min_bpm: params.min_bpm,
            max_bpm: params.max_bpm,
            prior_bpm: params.prior_bpm,
            prior_octaves: params.prior_octaves,
            memory_seconds: params.tempo_memory_seconds,
            hysteresis: params.tempo_hysteresis,
            salience_floor: params.salience_floor,
            taper_frames: params.tempo_taper_seconds * fps,
            history_frames: frames(params.level_seconds.max(params.retrack_seconds)) as usize,
            level_frames: frames(params.level_seconds) as usize,
            level_margin: params.level_margin,
        });
        Self {
            sample_rate,
            samples: 0,
            fps,
            update_frames: frames(params.tempo_update_seconds),
            window_frames: frames(params.retrack_seconds) as usize,
            hop_frames: frames(params.retrack_hop_seconds),
            lock_frames: frames(params.lock_seconds),
            silence_frames: frames(params.silence_seconds),
            onset,
            novelty: Novelty::new(frames(params.mean_seconds) as usize, params.rms_seconds * fps, params.onset_floor),
            tempo,
            grid: WindowGrid::new(params.tightness, params.phase_tolerance),
            frames: 0,
            loudness: Loudness::new(frames(0.4) as usize, frames(0.1) as usize),
            meter: Meter::new(params.meter_memory_beats, params.triple_meter_bias),
            phase: PhaseCheck::new(&PhaseSetup {
                memory_beats: params.phase_memory_beats,
                min_beats: params.phase_min_beats,
                margin: params.phase_margin,
                mean_frames: frames(params.mean_seconds) as usize,
                rms_frames: params.rms_seconds * fps,
                floor: params.onset_floor,
            }),
            heard: 0,
            quiet: 0,
            locked: false,
            anchor: None,
            last: None,
            recent: VecDeque::with_capacity(RECENT_BEATS + 1),
            last_period: 0.0,
            params,
        }
    }

    /// The parameters it runs with.
    pub fn params(&self) -> &LiveParams {
        &self.params
    }

    /// Feeds the next mono samples (any block size) and appends every beat announced while
    /// they were taken in to `announced`.
    pub fn push(&mut self, samples: &[f32], announced: &mut Vec<LiveBeat>) {
        let mut rest = samples;
        while !rest.is_empty() {
            let (used, frame) = self.onset.feed(rest);
            self.samples += used as u64;
            rest = &rest[used..];
            if let Some(frame) = frame {
                self.on_frame(frame, announced);
            }
        }
    }

    /// Seconds of audio delivered so far.
    pub fn now(&self) -> f64 {
        self.samples as f64 / f64::from(self.sample_rate)
    }

    /// The current tempo, BPM, while locked.
    pub fn tempo(&self) -> Option<f64> {
        if self.locked { self.tempo.period().map(|p| 60.0 * self.fps / p) } else { None }
    }

    /// The tracker's fractional beat count at stream time `seconds`: the announced beats'
    /// indices, interpolated linearly between them, and extrapolated at the current tempo
    /// beyond the last one (and before the oldest kept). `None` before the first beat is
    /// announced. For one state of the tracker it is continuous and increasing in `seconds`;
    /// a newly announced beat can move the values after the previous one a little (by the
    /// difference between the predicted and the extrapolated beat), and a silence long
    /// enough to unlock the tracker can make it jump when the next beat is announced.
    pub fn beat_at(&self, seconds: f64) -> Option<f64> {
        let &(first_time, first_index) = self.recent.front()?;
        let &(last_time, last_index) = self.recent.back()?;
        let period = self.tempo.period().unwrap_or(self.last_period).max(1e-9) / self.fps;
        if seconds >= last_time {
            return Some(last_index as f64 + (seconds - last_time) / period);
        }
        if seconds < first_time {
            return Some(first_index as f64 - (first_time - seconds) / period);
        }
        let after = self.recent.partition_point(|&(t, _)| t <= seconds);
        let (t0, i0) = self.recent[after - 1];
        let (t1, i1) = self.recent[after];
        Some(i0 as f64 + (i1 - i0) as f64 * (seconds - t0) / (t1 - t0))
    }

    /// Forgets everything (a seek, or a new song): as new.
    pub fn reset(&mut self) {
        *self = Self::with_params(self.sample_rate, self.params.clone());
    }

    /// One more onset frame: update every estimate, then announce the next beat if it is due.
    fn on_frame(&mut self, frame: onset::OnsetFrame, announced: &mut Vec<LiveBeat>) {
        let n = self.frames;
        self.frames += 1;
        let onset = self.novelty.next(frame.flux);
        self.tempo.push(onset);
        if n.is_multiple_of(self.update_frames) {
            self.tempo.update();
        }
        self.loudness.push(frame.k_power);
        self.meter.push_frame(n, frame.low);
        let measured = self.phase.push_frame(n, onset, &frame);
        if measured
            && let Some(fraction) = self.phase.take_verdict()
            && let (Some(anchor), Some(period)) = (self.anchor.as_mut(), self.tempo.period())
        {
            // On the off-beat: the next beat is expected that much later than it was.
            anchor.frame += fraction * period;
            self.grid.move_by(fraction);
        }
        // Fast music followed at half its tempo: the beats halfway are beats too. The evidence
        // changes only when a beat is measured.
        let doubled = match self.tempo.period() {
            Some(period)
                if measured && !self.tempo.doubled() && 2.0 * 60.0 * self.fps / period <= self.params.max_bpm =>
            {
                let says = self.phase.says_double(60.0 * self.fps / period);
                if says {
                    self.tempo.double();
                }
                says
            }
            _ => false,
        };

        if self.loudness.momentary() > self.params.silence_lufs {
            self.heard += 1;
            self.quiet = 0;
        } else {
            self.quiet += 1;
            if self.quiet >= self.silence_frames {
                self.heard = 0;
                if self.locked {
                    self.locked = false;
                    self.anchor = None;
                    self.grid.clear();
                }
            }
        }
        if !self.locked {
            if self.heard < self.lock_frames || self.tempo.period().is_none() {
                return;
            }
            self.locked = true;
        }
        if let Some(period) = self.tempo.period()
            && (n.is_multiple_of(self.hop_frames)
                || doubled
                || (n.is_multiple_of(self.update_frames) && self.tempo.changed())
                || self.grid.next_at_or_after(0.0).is_none())
        {
            // Re-track the window (the frames heard since the last silence, at most).
            let recent = self.tempo.recent();
            let heard = (self.heard as usize).min(self.window_frames).min(recent.len());
            let reference = self.anchor.map(|a| a.frame);
            let fresh = doubled || self.tempo.changed();
            let moved = self.grid.update(&recent[recent.len() - heard..], n, period, reference, fresh);
            if fresh {
                // The evidence is about the old tempo's beats. Read as a half move, a jump of
                // about half a period to the new beats would swap it and move them off-beat.
                self.phase.restart();
            } else if let Some(moved) = moved {
                self.phase.moved(moved);
            }
        }
        if let Some(beat) = self.next_beat() {
            announced.push(beat);
        }
    }

    /// The next beat, if it is due for announcement now that frame `n` is in.
    fn next_beat(&mut self) -> Option<LiveBeat> {
        let now = self.now();
        // The first frame whose time has not passed yet.
        let earliest = (now * self.fps - 1e-9).ceil().max(0.0);
        let from = match self.anchor {
            Some(anchor) => earliest.max(anchor.frame + 0.5 * self.grid.next_at_or_after(0.0)?.1),
            None => earliest,
        };
        let (frame, period) = self.grid.next_at_or_after(from)?;
        let time = frame / self.fps;
        if time - now > self.params.lead_seconds + 1e-9 {
            return None;
        }
        let index = match self.last {
            None => 0,
            Some(last) if self.anchor.is_some() => last.index + 1,
            // After a silence: on by the beats it held at the old tempo.
            Some(last) => last.index + ((time - last.time) * self.fps / self.last_period).round().max(1.0) as u64,
        };
        let beat = Anchor { frame, time, index };
        self.anchor = Some(beat);
        self.last = Some(beat);
        self.last_period = period;
        self.recent.push_back((time, index));
        if self.recent.len() > RECENT_BEATS {
            self.recent.pop_front();
        }
        self.meter.add_beat(frame.round() as u64, index);
        self.phase.add_beat(frame.round() as u64, period, index);
        let (bar_position, beats_per_bar) = self.meter.position(index);
        Some(LiveBeat {
            time,
            announced_at: now,
            bpm: 60.0 * self.fps / period,
            index,
            bar_position,
            beats_per_bar,
            level: self.loudness.level(self.params.level_step_lu),
        })
    }
}
