//! Songs that `bevy_kira_audio` plays: the clock follows one of its `AudioInstance`s
//! (feature `bevy_kira_audio`).

use bevy::prelude::*;
use bevy_kira_audio::{AudioInstance, AudioTween, PlaybackState};

use super::systems::{ClockFrame, follow_sound};
use super::{FollowedSound, SongClock, SongFinished, SongPlayback, SongPlayer, SoundReading};
use crate::MusicDanceSettings;
use crate::analysis::BeatMap;
use crate::announce::announce;

/// The `bevy_kira_audio` instance a [`SongPlayer::following`] song follows:
///
/// ```no_run
/// # use bevy::prelude::*;
/// # use bevy_kira_audio::prelude::*;
/// # use bevy_music_dance::prelude::*;
/// fn start(mut commands: Commands, assets: Res<AssetServer>, audio: Res<Audio>) {
///     let instance = audio.play(assets.load("music/reel.ogg")).handle();
///     commands.spawn((SongPlayer::following(assets.load("music/reel.ogg")), KiraAudioInstance(instance)));
/// }
/// ```
#[derive(Component, Reflect, Clone, Debug)]
#[reflect(Component, Debug, Clone)]
pub struct KiraAudioInstance(pub Handle<AudioInstance>);

/// Pauses and resumes without a fade, so the clock and the sound stop together.
const NO_FADE: AudioTween = AudioTween::linear(std::time::Duration::ZERO);

impl FollowedSound for AudioInstance {
    fn reading(&self) -> Option<SoundReading> {
        let state = self.state();
        let position = state.position();
        let playing = matches!(
            state,
            PlaybackState::Playing { .. } | PlaybackState::Stopping { .. } | PlaybackState::Resuming { .. }
        );
        match state {
            PlaybackState::Queued => None,
            PlaybackState::Stopped => Some(SoundReading { position: 0.0, playing: false, finished: true, speed: None }),
            _ => Some(SoundReading { position: position.unwrap_or(0.0), playing, finished: false, speed: None }),
        }
    }

    fn pause(&mut self) {
        AudioInstance::pause(self, NO_FADE);
    }

    fn resume(&mut self) {
        AudioInstance::resume(self, NO_FADE);
    }

    fn seek(&mut self, seconds: f64) {
        self.seek_to(seconds);
    }
}

/// Follows every song whose sound is a `bevy_kira_audio` instance (an asset, not a component).
pub(crate) fn follow_kira_audio_instances(
    mut commands: Commands,
    time: Res<Time<Real>>,
    settings: Res<MusicDanceSettings>,
    beat_maps: Res<Assets<BeatMap>>,
    instances: Option<ResMut<Assets<AudioInstance>>>,
    mut finished: MessageWriter<SongFinished>,
    mut songs: Query<(Entity, &SongPlayer, &mut SongClock, &mut SongPlayback, &KiraAudioInstance)>,
) {
    // Without bevy_kira_audio's AudioPlugin there are no instances to follow.
    let Some(mut instances) = instances else { return };
    let frame = ClockFrame { now: time.elapsed_secs_f64(), latency: settings.latency, beat_maps: &beat_maps };
    for (entity, player, mut clock, mut playback, instance) in &mut songs {
        // Borrowed mutably only to carry out a request: that marks the asset changed.
        let done = if playback.has_requests() {
            let Some(mut sound) = instances.get_mut(&instance.0) else { continue };
            follow_sound(player, &mut clock, &mut playback, &mut *sound, &frame)
        } else {
            let Some(sound) = instances.get(&instance.0) else { continue };
            follow_sound(player, &mut clock, &mut playback, &mut Untouched(sound.reading()), &frame)
        };
        if done {
            announce(&mut finished, &mut commands, SongFinished { song: entity });
        }
    }
}

/// An instance's reading, for a frame with no request to carry out.
struct Untouched(Option<SoundReading>);

impl FollowedSound for Untouched {
    fn reading(&self) -> Option<SoundReading> {
        self.0
    }

    fn pause(&mut self) {}

    fn resume(&mut self) {}

    fn seek(&mut self, _: f64) {}
}
