//! The beat phase decision of the offline tracker (`auto/phase.rs`), made causal: a tracker
//! that follows the loudest onsets can lock onto the off-beat (a loud snare or hi-hat between
//! the beats) or, in swung music, onto the swung off-beat. Every announced beat, once the
//! interval after it has been heard, adds that interval's onsets (the full band, the bright
//! flux, the low band and each octave, each normalised like the novelty) and how the octave
//! levels change across it to the offline model's evidence, the older beats fading; when the evidence says the beats are off, the
//! tracker moves them by the fraction of a period it names (a half, or a third for swing).

use std::collections::VecDeque;

use super::novelty::Novelty;
use super::onset::OnsetFrame;
use crate::analysis::auto::phase::{CURVES, OnsetCurves, PhaseEvidence};
use crate::analysis::auto::{OCTAVES, octave};

/// Frames of the curves kept: the longest beat interval read (1 s at 60 BPM), the half
/// interval before it whose envelope is read too, and more.
const RING: usize = 256;

/// The recent frames of every curve and of the octave levels, frame `n` at `n % RING`.
struct Recent {
    ring: Vec<[f32; CURVES]>,
    levels: Vec<[f32; OCTAVES]>,
    /// The newest frame written.
    newest: Option<u64>,
}

impl OnsetCurves for Recent {
    fn peak(&self, curve: usize, at: usize, radius: usize) -> f32 {
        (at.saturating_sub(radius)..=at + radius).map(|k| self.ring[k % RING][curve]).fold(0.0, f32::max)
    }

    fn levels(&self, at: usize) -> Option<&[f32; OCTAVES]> {
        let age = self.newest?.checked_sub(at as u64)?;
        (age < RING as u64).then(|| &self.levels[at % RING])
    }
}

/// Beats of evidence at which the half move needs the model's score below minus the margin.
const MARGIN_BEATS: f64 = 32.0;

/// The running phase evidence.
pub(super) struct PhaseCheck {
    recent: Recent,
    /// Normalises the bright flux, the low band and the octaves (the full band comes in
    /// normalised).
    normalisers: Vec<Novelty>,
    /// Beats announced, not measured yet: (frame, period, index).
    pending: VecDeque<(u64, f64, u64)>,
    evidence: PhaseEvidence,
    /// Beats measured since the evidence started afresh.
    measured: u32,
    decay: f64,
    min_beats: u32,
    margin: f64,
}

/// How the phase check is set up.
pub(super) struct PhaseSetup {
    /// Beats over which the evidence fades to 1/e.
    pub memory_beats: f64,
    /// Beats measured before a move (and after a move by other than half a period).
    pub min_beats: u32,
    /// The half move needs the model's score below minus this (with 32 beats of evidence;
    /// with `n`, this times `sqrt(32 / n)`).
    pub margin: f64,
    /// The novelty's mean window (frames), RMS time constant (frames) and floor.
    pub mean_frames: usize,
    pub rms_frames: f64,
    pub floor: f32,
}

impl PhaseCheck {
    pub fn new(setup: &PhaseSetup) -> Self {
        Self {
            recent: Recent { ring: vec![[0.0; CURVES]; RING], levels: vec![[0.0; OCTAVES]; RING], newest: None },
            normalisers: (1..CURVES).map(|_| Novelty::new(setup.mean_frames, setup.rms_frames, setup.floor)).collect(),
            pending: VecDeque::new(),
            evidence: PhaseEvidence::default(),
            measured: 0,
            decay: (-1.0 / setup.memory_beats.max(1.0)).exp(),
            min_beats: setup.min_beats,
            margin: setup.margin,
        }
    }

    /// Queues the beat announced at `frame` with `period` (frames) and running `index`.
    pub fn add_beat(&mut self, frame: u64, period: f64, index: u64) {
        self.pending.push_back((frame, period, index));
    }

    /// Adds frame `n` (its normalised full-band onset `full` and its other fluxes) and
    /// measures the beats it completes; whether it measured any.
    pub fn push_frame(&mut self, n: u64, full: f32, frame: &OnsetFrame) -> bool {
        let before = self.measured;
        let raw = [frame.bright, frame.low].into_iter().chain(frame.octaves);
        let slot = &mut self.recent.ring[(n % RING as u64) as usize];
        slot[0] = full;
        for ((value, normaliser), flux) in slot[1..].iter_mut().zip(&mut self.normalisers).zip(raw) {
            *value = normaliser.next(flux);
        }
        self.recent.levels[(n % RING as u64) as usize] = frame.levels;
        self.recent.newest = Some(n);
        while let Some(&(beat, period, index)) = self.pending.front() {
            let end = beat + period.round().max(1.0) as u64;
            let radius = (period / 16.0).round().max(1.0) as u64;
            if n < end + radius {
                break;
            }
            self.pending.pop_front();
            // The envelope is read from half a period before the beat.
            if n - beat + radius + (period / 2.0).ceil() as u64 >= RING as u64 {
                continue;
            }
            self.evidence.fade(self.decay);
            self.evidence.add(&self.recent, beat as usize, end as usize, radius as usize, index as usize);
            self.measured += 1;
        }
        self.measured != before
    }

    /// The beats moved by `fraction` of a period: by about half, the evidence is read half a
    /// period on; otherwise it starts afresh.
    pub fn moved(&mut self, fraction: f64) {
        if (fraction.abs() - 0.5).abs() < 0.15 {
            self.evidence.move_half();
        } else {
            self.restart();
        }
    }

    /// The evidence so far says nothing about the beats to come (a new tempo, or beats moved
    /// by other than half a period).
    pub fn restart(&mut self) {
        self.evidence = PhaseEvidence::default();
        self.measured = 0;
    }

    /// Whether the tempo octave model (`auto::octave`) says the beats measured, at `bpm`, are
    /// every other beat, by its margin scaled like the half move's.
    pub fn says_double(&self, bpm: f64) -> bool {
        // With less evidence than the offline tracker has, the bar is higher, never lower.
        self.measured >= self.min_beats.max(octave::MIN_BEATS as u32)
            && octave::double_score(&self.evidence, bpm) > octave::DOUBLE_MARGIN * self.margin_scale().max(1.0)
    }

    /// The margins' scale: the score's noise falls as the evidence grows, the bar with it.
    fn margin_scale(&self) -> f64 {
        (MARGIN_BEATS / self.evidence.intervals().max(1e-9)).sqrt()
    }

    /// The fraction of a period the beats should move by, if they should; the evidence
    /// follows the move.
    pub fn take_verdict(&mut self) -> Option<f64> {
        if self.measured < self.min_beats {
            return None;
        }
        let margin = self.margin * self.margin_scale();
        let fraction = self.evidence.shift(margin, false)?;
        self.moved(fraction);
        Some(fraction)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A check fed 24 beats every 50 frames from frame 100, the full band and every other
    /// curve at `full(frame)` and `low(frame)`.
    fn fed(full: impl Fn(u64) -> f32, low: impl Fn(u64) -> f32) -> PhaseCheck {
        let mut check = PhaseCheck::new(&PhaseSetup {
            memory_beats: 16.0,
            min_beats: 8,
            margin: 0.5,
            mean_frames: 100,
            rms_frames: 400.0,
            floor: 0.05,
        });
        for beat in 0..24u64 {
            check.add_beat(100 + 50 * beat, 50.0, beat);
        }
        for n in 0..1400u64 {
            let frame = OnsetFrame {
                flux: 0.0,
                low: low(n),
                bright: full(n),
                octaves: [low(n); OCTAVES],
                levels: [0.0; OCTAVES],
                k_power: 0.0,
            };
            check.push_frame(n, full(n), &frame);
        }
        check
    }

    #[test]
    fn a_kick_between_the_beats_moves_them() {
        // Kick and bass halfway (frames 125, 175, …), a hi-hat on the beats and between.
        let mut check = fed(|n| [0.0, 1.0][usize::from(n % 25 == 0)], |n| [0.0, 1.0][usize::from(n % 50 == 25)]);
        assert_eq!(check.take_verdict(), Some(0.5));
        assert_eq!(check.take_verdict(), None, "the evidence follows the move");
    }

    #[test]
    fn beats_on_the_kick_stay() {
        let mut check = fed(|n| [0.0, 1.0][usize::from(n % 25 == 0)], |n| [0.0, 1.0][usize::from(n % 50 == 0)]);
        assert_eq!(check.take_verdict(), None);
    }
}
