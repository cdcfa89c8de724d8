//! [`LiveBeats`]: a song's beats tracked live from its audio as it plays, for music no file
//! describes (procedural or adaptive music, a stream, a microphone).

use std::collections::VecDeque;

use bevy::prelude::*;
use kira::track::TrackHandle;

use super::LiveTapHandle;
use crate::analysis::BeatMap;
use crate::analysis::live::{LiveBeat, LiveTracker};

/// The tempo of the steady grid a live song's dances are compiled on: its beats are the live
/// beats, wherever they fall.
pub(crate) const LIVE_GRID_BPM: f64 = 120.0;
/// The grid's beats in a bar: the live downbeats land on its bar starts.
pub(crate) const LIVE_GRID_BEATS_PER_BAR: u8 = 4;

/// The live beat tracker of a song with [`BeatSource::Live`](super::BeatSource::Live), and
/// where its audio comes from. The plugin puts one on each song it plays itself with live
/// beats (tapping its own output); for a song the game plays, the game adds one: tapping a
/// [`LiveTap`](super::LiveTap) on its own Kira track, or with [`pushed`](Self::pushed) samples.
///
/// The song's [`SongClock::beats`](super::SongClock::beats) are then the tracker's beats,
/// [`SongBeat`](crate::dance::SongBeat)s are announced as the beats it heard are played, and
/// the dancers dance on a steady grid whose beats are mapped onto them: a dance keeps to the
/// music's tempo as it changes.
#[derive(Component)]
pub struct LiveBeats {
    input: LiveInput,
    tracker: Option<LiveTracker>,
    /// Samples taken from the input, not yet given to the tracker, and their rate.
    pending: Vec<f32>,
    rate: u32,
    /// The song time at the tracker's stream time 0.
    origin: Option<f64>,
    /// The grid beat of the tracker's beat 0, so live downbeats fall on the grid's.
    grid_offset: Option<u64>,
    /// Beats announced (in song time) and not yet played.
    upcoming: VecDeque<LiveBeat>,
    announced: Vec<LiveBeat>,
    level: Option<u8>,
    /// The steady grid the song's dances are compiled on (made by the plugin).
    pub(crate) grid: Option<Handle<BeatMap>>,
    /// The plugin's own track the tap is on, kept while the song is.
    track: Option<TrackHandle>,
}

enum LiveInput {
    Tap(LiveTapHandle),
    Pushed,
}

impl LiveBeats {
    /// Tracks the audio that passes a [`LiveTap`](super::LiveTap).
    pub fn tapping(tap: LiveTapHandle) -> Self {
        Self::with_input(LiveInput::Tap(tap))
    }

    /// Tracks the samples the game gives [`push`](Self::push).
    pub fn pushed() -> Self {
        Self::with_input(LiveInput::Pushed)
    }

    fn with_input(input: LiveInput) -> Self {
        Self {
            input,
            tracker: None,
            pending: Vec::new(),
            rate: 0,
            origin: None,
            grid_offset: None,
            upcoming: VecDeque::new(),
            announced: Vec::new(),
            level: None,
            grid: None,
            track: None,
        }
    }

    /// Keeps `track` (the one the tap is on) as long as the song entity.
    pub(crate) fn keeping(mut self, track: TrackHandle) -> Self {
        self.track = Some(track);
        self
    }

    /// Gives the tracker the next mono samples as they are played (any block size): the
    /// plugin hands them to it at the start of the next frame. A change of sample rate starts
    /// the tracking afresh.
    pub fn push(&mut self, samples: &[f32], sample_rate: u32) {
        if sample_rate != self.rate {
            self.restart();
            self.rate = sample_rate;
        }
        self.pending.extend_from_slice(samples);
    }

    /// The tempo the tracker hears, BPM, once it has locked on.
    pub fn tempo(&self) -> Option<f64> {
        self.tracker.as_ref().and_then(LiveTracker::tempo)
    }

    /// The loudness level 1..=5 of the last beat announced.
    pub fn level(&self) -> Option<u8> {
        self.level
    }

    /// The beats announced and not yet played, in song time: the tracker predicts each a
    /// little before it falls (see `docs/music-sources.md`).
    pub fn upcoming(&self) -> impl Iterator<Item = &LiveBeat> {
        self.upcoming.iter()
    }

    /// Forgets what was heard (the song jumped: what comes next does not follow on).
    fn restart(&mut self) {
        self.tracker = None;
        self.pending.clear();
        self.origin = None;
        self.grid_offset = None;
        self.upcoming.clear();
    }

    /// Hands the new audio to the tracker, with the song at `song_seconds` now, and returns
    /// the grid's beat count there (`None` until the tracker has locked on).
    pub(crate) fn listen(&mut self, song_seconds: f64, jumped: bool) -> Option<f64> {
        if jumped {
            self.restart();
        }
        let tap_rate = match &self.input {
            LiveInput::Tap(tap) => Some(tap.sample_rate()).filter(|&rate| rate != 0),
            LiveInput::Pushed => None,
        };
        if let Some(rate) = tap_rate.filter(|&rate| rate != self.rate) {
            self.restart();
            self.rate = rate;
        }
        if let LiveInput::Tap(tap) = &mut self.input {
            tap.drain_into(&mut self.pending);
        }
        if !self.pending.is_empty() && self.rate != 0 {
            let tracker = self.tracker.get_or_insert_with(|| LiveTracker::new(self.rate));
            tracker.push(&self.pending, &mut self.announced);
            self.pending.clear();
            // The audio just delivered is what plays now.
            let origin = *self.origin.get_or_insert(song_seconds - tracker.now());
            for mut beat in self.announced.drain(..) {
                beat.time += origin;
                beat.announced_at += origin;
                self.level = Some(beat.level);
                let bar = u64::from(LIVE_GRID_BEATS_PER_BAR);
                self.grid_offset.get_or_insert((u64::from(beat.bar_position) + bar - beat.index % bar) % bar);
                self.upcoming.push_back(beat);
            }
        }
        let (tracker, origin) = (self.tracker.as_ref()?, self.origin?);
        Some(tracker.beat_at(song_seconds - origin)? + self.grid_offset? as f64)
    }

    /// The announced beats played by `song_seconds`, with their beat number on the grid.
    pub(crate) fn take_played(&mut self, song_seconds: f64) -> impl Iterator<Item = (u64, LiveBeat)> + '_ {
        let offset = self.grid_offset.unwrap_or(0);
        let played = self.upcoming.partition_point(|beat| beat.time <= song_seconds);
        self.upcoming.drain(..played).map(move |beat| (beat.index + offset, beat))
    }
}
