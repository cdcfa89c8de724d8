//! [`SongSound`]: a Kira sound a song follows, the plugin's own or one the game plays on its
//! own Kira `AudioManager`.

use bevy::prelude::*;
use kira::sound::static_sound::StaticSoundHandle;
use kira::sound::streaming::StreamingSoundHandle;
use kira::sound::{FromFileError, PlaybackState};
use kira::{StartTime, Tween};

use super::{FollowedSound, SoundReading};

/// Pauses and resumes without a fade, so the clock and the sound stop together.
const NO_FADE: Tween =
    Tween { start_time: StartTime::Immediate, duration: std::time::Duration::ZERO, easing: kira::Easing::Linear };

/// The Kira sound a song entity follows. The plugin inserts one for each song it plays
/// itself; a game that plays its music on its own Kira manager inserts one on a
/// [`SongPlayer::following`](super::SongPlayer::following) song:
///
/// ```no_run
/// # use bevy::prelude::*;
/// # use bevy_music_dance::prelude::*;
/// # use kira::{AudioManager, DefaultBackend, sound::static_sound::StaticSoundData};
/// fn start(mut commands: Commands, assets: Res<AssetServer>) {
///     let mut manager = AudioManager::<DefaultBackend>::new(default()).unwrap();
///     let music = StaticSoundData::from_file("assets/music/reel.wav").unwrap();
///     let handle = manager.play(music).unwrap();
///     // The clock follows the game's sound; the file gives the beats (its .beats.ron or analysis).
///     commands.spawn((SongPlayer::following(assets.load("music/reel.wav")), SongSound::from(handle)));
/// #   std::mem::forget(manager);
/// }
/// ```
#[derive(Component)]
pub struct SongSound(KiraHandle);

/// The two kinds of Kira handle, which have the same controls but no common trait.
enum KiraHandle {
    Static(StaticSoundHandle),
    Streaming(StreamingSoundHandle<FromFileError>),
}

impl From<StaticSoundHandle> for SongSound {
    fn from(handle: StaticSoundHandle) -> Self {
        Self(KiraHandle::Static(handle))
    }
}

impl From<StreamingSoundHandle<FromFileError>> for SongSound {
    fn from(handle: StreamingSoundHandle<FromFileError>) -> Self {
        Self(KiraHandle::Streaming(handle))
    }
}

impl SongSound {
    /// The raw position Kira last published, in seconds (stale by up to one audio callback;
    /// [`SongClock`](super::SongClock) is the smoothed value to animate with).
    pub fn position(&self) -> f64 {
        match &self.0 {
            KiraHandle::Static(handle) => handle.position(),
            KiraHandle::Streaming(handle) => handle.position(),
        }
    }

    fn state(&self) -> PlaybackState {
        match &self.0 {
            KiraHandle::Static(handle) => handle.state(),
            KiraHandle::Streaming(handle) => handle.state(),
        }
    }
}

impl FollowedSound for SongSound {
    fn reading(&self) -> Option<SoundReading> {
        let state = self.state();
        Some(SoundReading {
            position: self.position(),
            playing: state == PlaybackState::Playing,
            finished: state == PlaybackState::Stopped,
            // Kira's handles do not say their playback rate; the clock measures it.
            speed: None,
        })
    }

    fn pause(&mut self) {
        match &mut self.0 {
            KiraHandle::Static(handle) => handle.pause(NO_FADE),
            KiraHandle::Streaming(handle) => handle.pause(NO_FADE),
        }
    }

    fn resume(&mut self) {
        match &mut self.0 {
            KiraHandle::Static(handle) => handle.resume(NO_FADE),
            KiraHandle::Streaming(handle) => handle.resume(NO_FADE),
        }
    }

    fn seek(&mut self, seconds: f64) {
        match &mut self.0 {
            KiraHandle::Static(handle) => handle.seek_to(seconds),
            KiraHandle::Streaming(handle) => handle.seek_to(seconds),
        }
    }
}
