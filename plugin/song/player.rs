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
#[derive(Component, Reflect, Clone, Debug)]
#[reflect(Component, Debug, Clone)]
#[require(SongClock, SongPlayback)]
pub struct SongPlayer {
    /// The song to play.
    pub song: Handle<Song>,
    /// Where its beat grid comes from (a [`BeatSource::Map`] once it is known).
    pub beats: BeatSource,
}

impl SongPlayer {
    /// Plays `song` with [`BeatSource::Auto`]: its `.beats.ron` if there is one, else analysis.
    pub fn new(song: Handle<Song>) -> Self {
        Self { song, beats: BeatSource::Auto }
    }

    /// Takes the beat grid from `beats` instead of [`BeatSource::Auto`].
    pub fn with_beats(mut self, beats: BeatSource) -> Self {
        self.beats = beats;
        self
    }
}

/// Where a song's beat grid comes from.
#[derive(Reflect, Clone, Debug, Default)]
#[reflect(Debug, Clone, Default)]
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
    Tempo {
        /// Beats per minute.
        bpm: f64,
        /// The first beat's time in the song, seconds.
        first_beat: f64,
        /// Beats in a bar (4 for 4/4).
        beats_per_bar: u8,
    },
}

/// Requests to the song's playback, applied at the start of the next frame's
/// clock update (so the clock and the audio change together).
#[derive(Component, Reflect, Clone, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct SongPlayback {
    paused: bool,
    pending_seek: Option<f64>,
    pending_pause: Option<bool>,
}

impl SongPlayback {
    /// Pauses the song (and with it the clock and the dancers).
    pub fn pause(&mut self) {
        self.pending_pause = Some(true);
    }

    /// Resumes a paused song.
    pub fn resume(&mut self) {
        self.pending_pause = Some(false);
    }

    /// Pauses a playing song, resumes a paused one.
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
#[derive(Component, Reflect, Clone, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct SongClock {
    #[reflect(ignore)]
    pub(crate) estimator: ClockEstimator,
    pub(crate) seconds: f64,
    pub(crate) previous_seconds: f64,
    pub(crate) jumped: bool,
    pub(crate) beats: Option<f64>,
    pub(crate) state: SongState,
    pub(crate) duration: f64,
}

/// Where a song is in its life.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Reflect)]
#[reflect(Debug, PartialEq, Clone, Default)]
pub enum SongState {
    /// The song asset is still loading.
    #[default]
    Loading,
    /// Playing: the clock advances.
    Playing,
    /// Paused by [`SongPlayback::pause`]: the clock holds.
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

    /// Whether the song jumped this frame (a seek, or the audio position leapt) instead of
    /// playing on from [`previous_seconds`](Self::previous_seconds): what lies between the two
    /// was skipped, not played, so no beat or move in it is reported. A slow frame is not a
    /// jump.
    pub fn jumped(&self) -> bool {
        self.jumped
    }

    /// Song time in beats (fractional), when the song has a beat grid.
    pub fn beats(&self) -> Option<f64> {
        self.beats
    }

    /// Where the song is in its life: loading, playing, paused or finished.
    pub fn state(&self) -> SongState {
        self.state
    }

    /// Whether the song is playing (not loading, paused or finished).
    pub fn is_playing(&self) -> bool {
        self.state == SongState::Playing
    }

    /// Length of the song in seconds (0 while loading).
    pub fn duration(&self) -> f64 {
        self.duration
    }
}

/// Every [`SongPlayer`] entity in the order it was spawned (kept by observers): a dancer with
/// no [`Dancer::song`](crate::dance::Dancer::song) follows the first.
#[derive(Resource, Reflect, Clone, Debug, Default)]
#[reflect(Resource, Debug, Clone, Default)]
pub struct SongSpawnOrder(Vec<Entity>);

impl SongSpawnOrder {
    /// The song spawned first that is still there.
    pub fn first(&self) -> Option<Entity> {
        self.0.first().copied()
    }

    /// Every song, first spawned first.
    pub fn songs(&self) -> &[Entity] {
        &self.0
    }
}

/// Adds a new song to the order.
pub(crate) fn add_to_spawn_order(added: On<Add, SongPlayer>, mut order: ResMut<SongSpawnOrder>) {
    order.0.push(added.entity);
}

/// Takes a removed song out of the order.
pub(crate) fn remove_from_spawn_order(removed: On<Remove, SongPlayer>, mut order: ResMut<SongSpawnOrder>) {
    order.0.retain(|&song| song != removed.entity);
}

/// A song has played to its end (or could not be played): sent once, as a message and as an
/// event on the song entity.
#[derive(Message, EntityEvent, Reflect, Clone, Copy, Debug, PartialEq, Eq)]
#[reflect(Debug, PartialEq, Clone)]
pub struct SongFinished {
    /// The song entity.
    #[event_target]
    pub song: Entity,
}
