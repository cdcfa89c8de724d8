//! The clock systems: start songs when loaded, apply playback requests, and
//! turn kira's audio position into each song's [`SongClock`].

use bevy::prelude::*;
use kira::Tween;
use kira::sound::PlaybackState;
use kira::sound::static_sound::StaticSoundHandle;

use super::{AudioOutput, BeatSource, Song, SongClock, SongFinished, SongPlayback, SongPlayer, SongState};
use crate::MusicDanceSettings;
use crate::analysis::BeatMap;
use crate::announce::announce;

/// The kira handle of a playing song.
#[derive(Component)]
pub struct SongSound(pub(crate) StaticSoundHandle);

impl SongSound {
    /// The raw position kira last published, in seconds (stale by up to one
    /// audio callback; [`SongClock`] is the smoothed value to animate with).
    pub fn position(&self) -> f64 {
        self.0.position()
    }
}

/// Pauses and resumes without a fade, so the clock and the sound stop together.
const NO_FADE: Tween =
    Tween { start_time: kira::StartTime::Immediate, duration: std::time::Duration::ZERO, easing: kira::Easing::Linear };

pub(crate) fn advance_silent_output(time: Res<Time<Real>>, mut output: ResMut<AudioOutput>) {
    output.advance(time.delta_secs_f64());
}

pub(crate) fn start_songs(
    mut commands: Commands,
    mut finished: MessageWriter<SongFinished>,
    mut output: ResMut<AudioOutput>,
    songs: Res<Assets<Song>>,
    assets: Res<AssetServer>,
    mut beat_maps: ResMut<Assets<BeatMap>>,
    mut players: Query<(Entity, &mut SongPlayer, &mut SongClock), Without<SongSound>>,
) {
    for (entity, mut player, mut clock) in &mut players {
        if clock.state != SongState::Loading {
            continue;
        }
        let Some(song) = songs.get(&player.song) else {
            if let Some(bevy::asset::LoadState::Failed(error)) = assets.get_load_state(&player.song) {
                error!("song failed to load: {error}");
                clock.state = SongState::Finished;
                announce(&mut finished, &mut commands, SongFinished { song: entity });
            }
            continue;
        };
        if let BeatSource::Tempo { bpm, first_beat, beats_per_bar } = player.beats {
            // A known tempo is a constant grid: from here on it is like any other beat map.
            let grid = BeatMap::constant_tempo(bpm, song.duration(), first_beat, beats_per_bar);
            player.beats = BeatSource::Map(beat_maps.add(grid));
        }
        match output.play(song.sound.clone()) {
            Ok(handle) => {
                clock.duration = song.duration();
                clock.state = SongState::Playing;
                commands.entity(entity).insert(SongSound(handle));
            }
            Err(error) => {
                error!("cannot play song: {error}");
                clock.state = SongState::Finished;
                announce(&mut finished, &mut commands, SongFinished { song: entity });
            }
        }
    }
}

pub(crate) fn update_clocks(
    mut commands: Commands,
    time: Res<Time<Real>>,
    settings: Res<MusicDanceSettings>,
    beat_maps: Res<Assets<BeatMap>>,
    mut finished: MessageWriter<SongFinished>,
    mut songs: Query<(Entity, &SongPlayer, &mut SongClock, &mut SongPlayback, &mut SongSound)>,
) {
    let now = time.elapsed_secs_f64();
    for (entity, player, mut clock, mut playback, mut sound) in &mut songs {
        let (pause, seek) = playback.take_requests();
        match pause {
            Some(true) => sound.0.pause(NO_FADE),
            Some(false) => sound.0.resume(NO_FADE),
            None => {}
        }
        if let Some(seconds) = seek {
            sound.0.seek_to(seconds);
            clock.estimator.snap(seconds, now);
        }
        let playback_state = sound.0.state();
        let audible = matches!(playback_state, PlaybackState::Playing) && !playback.is_paused();
        let estimate = clock.estimator.update(sound.0.position(), now, 1.0, audible);
        clock.previous_seconds = clock.seconds;
        clock.seconds = estimate - settings.latency;
        clock.jumped = clock.estimator.jumped();
        clock.beats = match &player.beats {
            BeatSource::None | BeatSource::Auto => None,
            BeatSource::Map(handle) => beat_maps.get(handle).map(|map| map.beat_at(clock.seconds)),
            BeatSource::Tempo { .. } => None,
        };
        let state = if playback_state == PlaybackState::Stopped {
            SongState::Finished
        } else if playback.is_paused() {
            SongState::Paused
        } else {
            SongState::Playing
        };
        if state == SongState::Finished && clock.state != SongState::Finished {
            announce(&mut finished, &mut commands, SongFinished { song: entity });
        }
        clock.state = state;
    }
}
