//! The song entity: what to play, where its beats come from, and its clock.

use bevy::prelude::*;

use super::Song;
use crate::analysis::BeatMap;
use crate::clock::{ClockEstimator, RateMeter};

/// A song entity: the song, who plays it, where its beats come from, and (required) its
/// [`SongClock`] and [`SongPlayback`]. Spawn one per song:
///
/// ```no_run
/// # use bevy::prelude::*;
/// # use bevy_music_dance::prelude::*;
/// fn start(mut commands: Commands, assets: Res<AssetServer>) {
///     // The plugin plays it; beats from music/reel.beats.ron if it exists, else from analysis.
///     commands.spawn(SongPlayer::new(assets.load("music/reel.wav")));
///     // Or a known tempo, no analysis:
///     commands.spawn(SongPlayer::new(assets.load("music/loop.ogg"))
///         .with_beats(BeatSource::Tempo { bpm: 120.0, first_beat: 0.0, beats_per_bar: 4 }));
///     // Or the game plays it and the clock follows (here a position the game sets itself):
///     commands.spawn((SongPlayer::following(assets.load("music/reel.wav")), ManualSongTime::default()));
/// }
/// ```
#[derive(Component, Reflect, Clone, Debug)]
#[reflect(Component, Debug, Clone)]
#[require(SongClock, SongPlayback)]
pub struct SongPlayer {
    /// The song's audio file: played when [`played_by`](Self::played_by) is the plugin,
    /// and analysed for its beats with [`BeatSource::Auto`]. `None` for music no file
    /// describes (its beats come from a known tempo, a map, or the live tracker).
    pub song: Option<Handle<Song>>,
    /// Where its beat grid comes from (a [`BeatSource::Map`] once it is known).
    pub beats: BeatSource,
    /// Who plays the song.
    pub played_by: PlayedBy,
}

impl SongPlayer {
    /// The plugin plays `song`, with [`BeatSource::Auto`]: its `.beats.ron` if there is one,
    /// else analysis.
    pub fn new(song: Handle<Song>) -> Self {
        Self { song: Some(song), beats: BeatSource::Auto, played_by: PlayedBy::Plugin }
    }

    /// The game plays `song` itself and the clock follows the sound on the same entity (see
    /// [`PlayedBy::Game`]); the file gives the beats, as with [`new`](Self::new).
    pub fn following(song: Handle<Song>) -> Self {
        Self { played_by: PlayedBy::Game, ..Self::new(song) }
    }

    /// The game plays music no file describes (procedural, a stream, a microphone): the
    /// clock follows the sound on the same entity, and the beats must come from
    /// [`with_beats`](Self::with_beats) (a tempo, a map, or [`BeatSource::Live`]).
    pub fn without_file() -> Self {
        Self { song: None, beats: BeatSource::None, played_by: PlayedBy::Game }
    }

    /// Takes the beat grid from `beats` instead of [`BeatSource::Auto`].
    pub fn with_beats(mut self, beats: BeatSource) -> Self {
        self.beats = beats;
        self
    }

    /// The beat map its dances are compiled on, once known: its map, or a live song's steady
    /// grid.
    pub(crate) fn dance_grid<'a>(&'a self, live: Option<&'a super::LiveBeats>) -> Option<&'a Handle<BeatMap>> {
        match &self.beats {
            BeatSource::Map(map) => Some(map),
            BeatSource::Live => live?.grid.as_ref(),
            _ => None,
        }
    }
}

/// Who plays a [`SongPlayer`]'s music, and so what its clock follows.
#[derive(Reflect, Clone, Copy, Debug, Default, PartialEq, Eq)]
#[reflect(Debug, Clone, Default, PartialEq)]
pub enum PlayedBy {
    /// The plugin, through its own audio output.
    #[default]
    Plugin,
    /// The game. The clock follows whichever of these is on the song entity: a
    /// [`SongSound`](super::SongSound) (a Kira sound of the game's own manager), a
    /// [`ManualSongTime`](super::ManualSongTime), a `bevy_audio` `AudioSink` or
    /// `SpatialAudioSink` (feature `bevy_audio`), or a `KiraAudioInstance` of
    /// `bevy_kira_audio` (feature `bevy_kira_audio`). Until one is there and playing, the
    /// song is loading. `docs/music-sources.md` compares them.
    Game,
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
    /// Tracked live from the song's audio as it plays (`analysis::live`), for music no file
    /// describes: the plugin taps the songs it plays itself; a song the game plays needs a
    /// [`LiveBeats`](super::LiveBeats) on its entity, fed from the game's audio.
    Live,
}

/// Seconds a pause or resume request takes to reach the audio thread, at the most.
const REQUEST_GRACE: f64 = 0.25;

/// Requests to the song's playback, applied at the start of the next frame's
/// clock update (so the clock and the audio change together).
#[derive(Component, Reflect, Clone, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct SongPlayback {
    paused: bool,
    pending_seek: Option<f64>,
    pending_pause: Option<bool>,
    /// Real time of the last pause or resume request applied.
    requested_at: f64,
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

    /// Whether a pause, resume or seek waits to be carried out.
    #[cfg(feature = "bevy_kira_audio")]
    pub(crate) fn has_requests(&self) -> bool {
        self.pending_pause.is_some() || self.pending_seek.is_some()
    }

    /// The requests made since the last frame, applied at real time `now`.
    pub(crate) fn take_requests(&mut self, now: f64) -> (Option<bool>, Option<f64>) {
        if let Some(paused) = self.pending_pause {
            self.paused = paused;
            self.requested_at = now;
        }
        (self.pending_pause.take(), self.pending_seek.take())
    }

    /// A sound the game plays can be paused or resumed by the game directly: once a request
    /// has had time to reach the audio thread, what the sound does is what counts.
    pub(crate) fn follow_sound(&mut self, playing: bool, now: f64) {
        if self.pending_pause.is_none() && now - self.requested_at > REQUEST_GRACE {
            self.paused = !playing;
        }
    }
}

/// The song's time, as the dancers and the game see it: seconds (after the
/// latency offset) and, once a beat grid is known, beats.
#[derive(Component, Reflect, Clone, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct SongClock {
    #[reflect(ignore)]
    pub(crate) estimator: ClockEstimator,
    #[reflect(ignore)]
    pub(crate) rate: RateMeter,
    /// Whether the song's file (if any) has loaded (or failed to) and its grid is set up.
    pub(crate) prepared: bool,
    pub(crate) seconds: f64,
    pub(crate) previous_seconds: f64,
    /// Time on the song's beat map, now and at the previous frame.
    pub(crate) grid_seconds: f64,
    pub(crate) previous_grid_seconds: f64,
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

    /// Time on the song's beat map, seconds: where the dancers are in their dances. The song
    /// time itself, except with [`BeatSource::Live`], whose dances are compiled on a steady
    /// grid whose beats are mapped onto the beats heard (it holds until the first is heard).
    pub fn grid_seconds(&self) -> f64 {
        self.grid_seconds
    }

    /// [`grid_seconds`](Self::grid_seconds) at the previous frame.
    pub fn previous_grid_seconds(&self) -> f64 {
        self.previous_grid_seconds
    }

    /// Where the song is in its life: loading, playing, paused or finished.
    pub fn state(&self) -> SongState {
        self.state
    }

    /// Whether the song is playing (not loading, paused or finished).
    pub fn is_playing(&self) -> bool {
        self.state == SongState::Playing
    }

    /// Length of the song in seconds (0 while loading, and for music no file describes).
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
