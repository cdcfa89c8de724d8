//! The song entity: what to play, where its beats come from, and its clock.

use bevy::prelude::*;

use super::Song;
use crate::analysis::BeatMap;
use crate::clock::ClockEstimator;

/// Plays a [`Song`] and keeps its [`SongClock`]. Spawn one per song:
///
/// ```no_run
/// # use bevy::prelude::*;
/// # use bevy_music_dance::prelude::*;
/// fn start(mut commands: Commands, assets: Res<AssetServer>) {
///     // Beats from music/reel.beats.ron if it exists, else from analysing the song.
///     commands.spawn(SongPlayer::new(assets.load("music/reel.wav")));
///     // Or a known tempo, no analysis:
///     commands.spawn(SongPlayer::new(assets.load("music/loop.ogg"))
///         .with_beats(BeatSource::Tempo { bpm: 120.0, first_beat: 0.0, beats_per_bar: 4 }));
/// }
/// ```
#[derive(Component, Clone, Debug)]
#[require(SongClock, SongPlayback)]
pub struct SongPlayer {
    pub song: Handle<Song>,
    pub beats: BeatSource,
}

impl SongPlayer {
    /// Plays `song` with [`BeatSource::Auto`]: its `.beats.ron` if there is one, else analysis.
    pub fn new(song: Handle<Song>) -> Self {
        Self { song, beats: BeatSource::Auto }
    }

    pub fn with_beats(mut self, beats: BeatSource) -> Self {
        self.beats = beats;
        self
    }
}

/// Where a song's beat grid comes from.
#[derive(Clone, Debug, Default)]
pub enum BeatSource {
    /// The `.beats.ron` file beside the song (`music/reel.wav` → `music/reel.beats.ron`)
    /// if there is one, else the song is analysed on the async compute pool with the
    /// plugin's [`analysis`](crate::MusicDancePlugin::analysis) settings. Either way it
    /// becomes a [`BeatSource::Map`], announced by a
    /// [`BeatMapReady`](crate::song::BeatMapReady) message.
    #[default]
    Auto,
    /// No grid: the clock gives seconds only.
    None,
    /// A beat map asset (a `.beats.ron` file, or one the game built).
    Map(Handle<BeatMap>),
    /// Known tempo (authored or procedural music): a constant grid, no analysis.
    /// It becomes a [`BeatSource::Map`] of that grid when the song starts.
    Tempo { bpm: f64, first_beat: f64, beats_per_bar: u8 },
}

/// Requests to the song's playback, applied at the start of the next frame's
/// clock update (so the clock and the audio change together).
#[derive(Component, Clone, Debug, Default)]
pub struct SongPlayback {
    paused: bool,
    pending_seek: Option<f64>,
    pending_pause: Option<bool>,
}

impl SongPlayback {
    pub fn pause(&mut self) {
        self.pending_pause = Some(true);
    }

    pub fn resume(&mut self) {
        self.pending_pause = Some(false);
    }

    pub fn toggle(&mut self) {
        let paused = self.pending_pause.unwrap_or(self.paused);
        self.pending_pause = Some(!paused);
    }

    /// Jumps to `seconds` into the song.
    pub fn seek(&mut self, seconds: f64) {
        if seconds.is_finite() {
            self.pending_seek = Some(seconds.max(0.0));
        }
    }

    /// Whether the game asked for a pause (the clock holds while paused).
    pub fn is_paused(&self) -> bool {
        self.pending_pause.unwrap_or(self.paused)
    }

    pub(crate) fn take_requests(&mut self) -> (Option<bool>, Option<f64>) {
        if let Some(paused) = self.pending_pause {
            self.paused = paused;
        }
        (self.pending_pause.take(), self.pending_seek.take())
    }
}

/// The song's time, as the dancers and the game see it: seconds (after the
/// latency offset) and, once a beat grid is known, beats.
#[derive(Component, Clone, Debug, Default)]
pub struct SongClock {
    pub(crate) estimator: ClockEstimator,
    pub(crate) seconds: f64,
    pub(crate) previous_seconds: f64,
    pub(crate) beats: Option<f64>,
    pub(crate) state: SongState,
    pub(crate) duration: f64,
}

/// Where a song is in its life.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Reflect)]
pub enum SongState {
    /// The song asset is still loading.
    #[default]
    Loading,
    Playing,
    Paused,
    /// Played to the end (or could not be played).
    Finished,
}

impl SongClock {
    /// Song time in seconds: what the listener hears now.
    pub fn seconds(&self) -> f64 {
        self.seconds
    }

    /// Song time at the previous frame (for "did a beat pass this frame" checks).
    pub fn previous_seconds(&self) -> f64 {
        self.previous_seconds
    }

    /// Song time in beats (fractional), when the song has a beat grid.
    pub fn beats(&self) -> Option<f64> {
        self.beats
    }

    pub fn state(&self) -> SongState {
        self.state
    }

    pub fn is_playing(&self) -> bool {
        self.state == SongState::Playing
    }

    /// Length of the song in seconds (0 while loading).
    pub fn duration(&self) -> f64 {
        self.duration
    }
}

/// Sent once when a song has played to its end.
#[derive(Message, Clone, Copy, Debug)]
pub struct SongFinished {
    pub song: Entity,
}
