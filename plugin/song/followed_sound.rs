//! What a song's clock reads from the sound that plays it, whoever plays it: the plugin's
//! own output, a Kira sound of the game's, a `bevy_audio` sink, a `bevy_kira_audio`
//! instance, or a position the game sets by hand.

/// What a sound says about itself at one moment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoundReading {
    /// Its position in the song, seconds, as its player last published it.
    pub position: f64,
    /// Whether it is playing (not paused, stopped or still queued).
    pub playing: bool,
    /// Whether it has played to its end or was stopped.
    pub finished: bool,
    /// Its playback speed, when the player says it (`None`: measured from the positions).
    pub speed: Option<f64>,
}

/// A sound a [`SongClock`](super::SongClock) can follow. Pauses and seeks asked for through
/// [`SongPlayback`](super::SongPlayback) reach the sound through it, so the panel and the
/// game's own controls work whoever plays the song.
pub trait FollowedSound {
    /// Where the sound is now; `None` while it has not started (loading, queued).
    fn reading(&self) -> Option<SoundReading>;
    /// Pauses the sound at once.
    fn pause(&mut self);
    /// Resumes the paused sound at once.
    fn resume(&mut self);
    /// Moves the sound to `seconds` into the song.
    fn seek(&mut self, seconds: f64);
}
