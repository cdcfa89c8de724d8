//! Songs that `bevy_audio` plays: the clock follows the entity's `AudioSink` or
//! `SpatialAudioSink` (feature `bevy_audio`).

use bevy::audio::{AudioSink, AudioSinkPlayback, SpatialAudioSink};

use super::{FollowedSound, SoundReading};

/// What a `bevy_audio` sink says about its sound. bevy_audio inserts the sink when the sound
/// starts and keeps it (with `PlaybackMode::Once`) after the end, when it is empty.
fn sink_reading(sink: &impl AudioSinkPlayback) -> SoundReading {
    let finished = sink.empty();
    SoundReading {
        position: sink.position().as_secs_f64(),
        playing: !sink.is_paused() && !finished,
        finished,
        // Not the sink's speed: rodio 0.22 counts a sped-up sink's position in played time
        // (one second a second at any speed), so the clock measures how the position moves.
        speed: None,
    }
}

/// Seeks a sink; the decoders that cannot seek say so once per request.
fn seek_sink(sink: &impl AudioSinkPlayback, seconds: f64) {
    if let Err(error) = sink.try_seek(std::time::Duration::from_secs_f64(seconds.max(0.0))) {
        bevy::log::warn!("the song's bevy_audio sink cannot seek: {error}");
    }
}

/// The two sinks have the same controls through bevy_audio's `AudioSinkPlayback`.
macro_rules! followed_sink {
    ($sink:ty) => {
        impl FollowedSound for $sink {
            fn reading(&self) -> Option<SoundReading> {
                Some(sink_reading(self))
            }

            fn pause(&mut self) {
                AudioSinkPlayback::pause(self);
            }

            fn resume(&mut self) {
                self.play();
            }

            fn seek(&mut self, seconds: f64) {
                seek_sink(self, seconds);
            }
        }
    };
}

followed_sink!(AudioSink);
followed_sink!(SpatialAudioSink);
