//! The clock systems: set songs up when their files load, play the ones the plugin plays,
//! apply playback requests, and turn each followed sound's position into its [`SongClock`].

use bevy::ecs::component::Mutable;
use bevy::prelude::*;

use super::live_beats::{LIVE_GRID_BEATS_PER_BAR, LIVE_GRID_BPM};
use super::{
    AudioOutput, BeatSource, FollowedSound, LiveBeats, PlayedBy, Song, SongClock, SongFinished, SongPlayback,
    SongPlayer, SongSound, SongState,
};
use crate::MusicDanceSettings;
use crate::analysis::BeatMap;
use crate::announce::announce;

/// How long the constant grid of a known tempo lasts for music no file describes, seconds.
const UNFILED_GRID_SECONDS: f64 = 3600.0;

pub(crate) fn advance_silent_output(time: Res<Time<Real>>, mut output: ResMut<AudioOutput>) {
    output.advance(time.delta_secs_f64());
}

/// Sets up each new song once its file (if any) has loaded: its length, a known tempo's
/// grid, and, for the songs the plugin plays, the sound.
pub(crate) fn prepare_songs(
    mut commands: Commands,
    mut finished: MessageWriter<SongFinished>,
    mut output: ResMut<AudioOutput>,
    songs: Res<Assets<Song>>,
    assets: Res<AssetServer>,
    mut beat_maps: ResMut<Assets<BeatMap>>,
    mut players: Query<(Entity, &mut SongPlayer, &mut SongClock)>,
) {
    for (entity, mut player, mut clock) in &mut players {
        if clock.prepared {
            continue;
        }
        let song = match &player.song {
            Some(handle) => match songs.get(handle) {
                Some(song) => Some(song),
                None => {
                    if let Some(bevy::asset::LoadState::Failed(error)) = assets.get_load_state(handle) {
                        error!("song failed to load: {error}");
                        clock.prepared = true;
                        if matches!(player.beats, BeatSource::Auto) {
                            player.beats = BeatSource::None;
                        }
                        // A song the game plays goes on without its file; one the plugin
                        // plays cannot.
                        if player.played_by == PlayedBy::Plugin {
                            clock.state = SongState::Finished;
                            announce(&mut finished, &mut commands, SongFinished { song: entity });
                        }
                    }
                    continue;
                }
            },
            None => None,
        };
        clock.prepared = true;
        clock.duration = song.map_or(0.0, Song::duration);
        if let BeatSource::Tempo { bpm, first_beat, beats_per_bar } = player.beats {
            // A known tempo is a constant grid: from here on it is like any other beat map.
            let seconds = song.map_or(UNFILED_GRID_SECONDS, Song::duration);
            let grid = BeatMap::constant_tempo(bpm, seconds, first_beat, beats_per_bar);
            player.beats = BeatSource::Map(beat_maps.add(grid));
        }
        if player.played_by == PlayedBy::Game {
            continue;
        }
        let Some(song) = song else {
            error!("a song the plugin plays needs a file (SongPlayer::new)");
            clock.state = SongState::Finished;
            announce(&mut finished, &mut commands, SongFinished { song: entity });
            continue;
        };
        let live = matches!(player.beats, BeatSource::Live);
        match output.play(song.sound.clone(), live) {
            Ok((handle, tap)) => {
                let mut song = commands.entity(entity);
                song.insert(SongSound::from(handle));
                if let Some(tap) = tap {
                    song.insert(tap);
                }
            }
            Err(error) => {
                error!("cannot play song: {error}");
                clock.state = SongState::Finished;
                announce(&mut finished, &mut commands, SongFinished { song: entity });
            }
        }
    }
}

/// Real time and settings every followed sound is read with.
pub(crate) struct ClockFrame<'a> {
    pub now: f64,
    pub latency: f64,
    pub beat_maps: &'a Assets<BeatMap>,
}

/// Follows every song whose sound is an `S` on the song entity.
pub(crate) fn follow_sounds<S: Component<Mutability = Mutable> + FollowedSound>(
    mut commands: Commands,
    time: Res<Time<Real>>,
    settings: Res<MusicDanceSettings>,
    beat_maps: Res<Assets<BeatMap>>,
    mut finished: MessageWriter<SongFinished>,
    mut songs: Query<(Entity, &SongPlayer, &mut SongClock, &mut SongPlayback, &mut S)>,
) {
    let frame = ClockFrame { now: time.elapsed_secs_f64(), latency: settings.latency, beat_maps: &beat_maps };
    for (entity, player, mut clock, mut playback, mut sound) in &mut songs {
        if follow_sound(player, &mut clock, &mut playback, &mut *sound, &frame) {
            announce(&mut finished, &mut commands, SongFinished { song: entity });
        }
    }
}

/// Applies the song's playback requests to its sound and moves its clock to where the sound
/// is (whether or not the song's file has loaded yet). Returns whether the song finished this
/// frame.
pub(crate) fn follow_sound(
    player: &SongPlayer,
    clock: &mut SongClock,
    playback: &mut SongPlayback,
    sound: &mut dyn FollowedSound,
    frame: &ClockFrame,
) -> bool {
    let now = frame.now;
    let (pause, seek) = playback.take_requests(now);
    match pause {
        Some(true) => sound.pause(),
        Some(false) => sound.resume(),
        None => {}
    }
    if let Some(seconds) = seek {
        sound.seek(seconds);
        clock.estimator.snap(seconds, now);
        clock.rate.restart();
    }
    let Some(reading) = sound.reading() else { return false };
    if player.played_by == PlayedBy::Game {
        playback.follow_sound(reading.playing, now);
    }
    let audible = reading.playing && !playback.is_paused();
    let rate = reading.speed.unwrap_or_else(|| clock.rate.update(reading.position, now, audible));
    let estimate = clock.estimator.update(reading.position, now, rate, audible);
    clock.previous_seconds = clock.seconds;
    clock.seconds = estimate - frame.latency;
    clock.jumped = clock.estimator.jumped();
    clock.previous_grid_seconds = clock.grid_seconds;
    // A live song's beats and grid time come from its tracker, next.
    if !matches!(player.beats, BeatSource::Live) {
        clock.grid_seconds = clock.seconds;
        clock.beats = match &player.beats {
            BeatSource::Map(handle) => frame.beat_maps.get(handle).map(|map| map.beat_at(clock.seconds)),
            _ => None,
        };
    }
    let state = if reading.finished {
        SongState::Finished
    } else if playback.is_paused() || !reading.playing {
        SongState::Paused
    } else {
        SongState::Playing
    };
    let newly_finished = state == SongState::Finished && clock.state != SongState::Finished;
    clock.state = state;
    newly_finished
}

/// Hands each live song's new audio to its tracker and sets its clock's beats and grid time
/// from what the tracker heard.
pub(crate) fn follow_live_beats(
    mut beat_maps: ResMut<Assets<BeatMap>>,
    mut songs: Query<(&SongPlayer, &mut SongClock, &mut LiveBeats)>,
) {
    for (player, mut clock, mut live) in &mut songs {
        if !matches!(player.beats, BeatSource::Live) {
            continue;
        }
        if live.grid.is_none() {
            let grid = BeatMap::constant_tempo(LIVE_GRID_BPM, UNFILED_GRID_SECONDS, 0.0, LIVE_GRID_BEATS_PER_BAR);
            live.grid = Some(beat_maps.add(grid));
        }
        if !clock.is_playing() && !clock.jumped {
            continue;
        }
        let beats = live.listen(clock.seconds, clock.jumped);
        clock.beats = beats.map(|beats| beats.max(0.0));
        if let Some(beats) = clock.beats {
            clock.grid_seconds = beats * 60.0 / LIVE_GRID_BPM;
        }
    }
}
