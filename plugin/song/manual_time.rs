//! [`ManualSongTime`]: a song whose position the game sets itself.

use bevy::prelude::*;

use super::{FollowedSound, SoundReading};

/// The position of a song the game times itself: its own audio engine, a cutscene timeline,
/// or a party synchronised over the network. Put it on a
/// [`SongPlayer::following`](super::SongPlayer::following) song and set it every frame; the
/// [`SongClock`](super::SongClock) follows it as it follows any player (smoothed, with the
/// latency offset), and pauses and seeks asked for through
/// [`SongPlayback`](super::SongPlayback) are written here for the game to carry out.
///
/// ```
/// # use bevy::prelude::*;
/// # use bevy_music_dance::prelude::*;
/// fn follow_cutscene(time: Res<Time>, mut songs: Query<&mut ManualSongTime>) {
///     for mut song in &mut songs {
///         song.seconds += time.delta_secs_f64();
///     }
/// }
/// ```
#[derive(Component, Reflect, Clone, Debug, PartialEq)]
#[reflect(Component, Debug, Clone, PartialEq)]
pub struct ManualSongTime {
    /// The song's position, seconds.
    pub seconds: f64,
    /// Whether the song is playing (false: paused; the clock holds).
    pub playing: bool,
    /// Whether the song is over (the clock finishes and announces it).
    pub finished: bool,
    /// The playback speed, 1 for normal.
    pub speed: f64,
}

impl Default for ManualSongTime {
    fn default() -> Self {
        Self { seconds: 0.0, playing: true, finished: false, speed: 1.0 }
    }
}

impl FollowedSound for ManualSongTime {
    fn reading(&self) -> Option<SoundReading> {
        Some(SoundReading {
            position: self.seconds,
            playing: self.playing && !self.finished,
            finished: self.finished,
            speed: Some(self.speed),
        })
    }

    fn pause(&mut self) {
        self.playing = false;
    }

    fn resume(&mut self) {
        self.playing = true;
    }

    fn seek(&mut self, seconds: f64) {
        self.seconds = seconds;
    }
}
