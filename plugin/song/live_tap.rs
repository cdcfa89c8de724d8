//! [`LiveTap`]: a Kira effect that hands the audio passing through a track to the live beat
//! tracker, without a lock on the audio thread.

use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex};

use kira::Frame;
use kira::effect::{Effect, EffectBuilder};
use kira::info::Info;

/// Seconds of audio the queue holds between two frames of the game (a slow frame loses the
/// oldest audio beyond that, and the tracker hears a gap).
const QUEUE_SECONDS: usize = 2;
/// The sample rate the queue is sized for before the effect knows its own.
const LARGEST_RATE: usize = 192_000;

/// Add it to the Kira track the music plays on, and give its handle to
/// [`LiveBeats::tapping`](super::LiveBeats::tapping): the track's audio, mixed to mono, reaches
/// the live tracker as it plays.
///
/// ```no_run
/// # use bevy::prelude::*;
/// # use bevy_music_dance::prelude::*;
/// # use bevy_music_dance::song::{LiveBeats, LiveTap};
/// # use kira::{AudioManager, DefaultBackend, track::TrackBuilder};
/// fn start(mut commands: Commands) {
///     let mut manager = AudioManager::<DefaultBackend>::new(default()).unwrap();
///     let mut builder = TrackBuilder::new();
///     let tap = builder.add_effect(LiveTap);
///     let track = manager.add_sub_track(builder).unwrap();
///     // ... the game plays its procedural music on `track` ...
///     commands.spawn((
///         SongPlayer::without_file().with_beats(BeatSource::Live),
///         ManualSongTime::default(),
///         LiveBeats::tapping(tap),
///     ));
/// #   std::mem::forget((manager, track));
/// }
/// ```
#[derive(Clone, Copy, Debug, Default)]
pub struct LiveTap;

/// The game's end of a [`LiveTap`]: the samples the track played since the last drain.
pub struct LiveTapHandle {
    /// In a mutex only to be `Sync` (a component's fields must be): taken with `get_mut`.
    samples: Mutex<rtrb::Consumer<f32>>,
    sample_rate: Arc<AtomicU32>,
}

impl LiveTapHandle {
    /// The track's sample rate (0 until the effect has started).
    pub fn sample_rate(&self) -> u32 {
        self.sample_rate.load(Ordering::Relaxed)
    }

    /// Moves every sample the track played since the last call to the end of `out`.
    pub fn drain_into(&mut self, out: &mut Vec<f32>) {
        let samples = self.samples.get_mut().unwrap_or_else(|poisoned| poisoned.into_inner());
        if let Ok(chunk) = samples.read_chunk(samples.slots()) {
            out.extend(chunk);
        }
    }
}

impl EffectBuilder for LiveTap {
    type Handle = LiveTapHandle;

    fn build(self) -> (Box<dyn Effect>, LiveTapHandle) {
        let (producer, consumer) = rtrb::RingBuffer::new(QUEUE_SECONDS * LARGEST_RATE);
        let sample_rate = Arc::new(AtomicU32::new(0));
        let effect = TapEffect { samples: producer, sample_rate: Arc::clone(&sample_rate) };
        (Box::new(effect), LiveTapHandle { samples: Mutex::new(consumer), sample_rate })
    }
}

/// The audio thread's end: copies the track's frames, as mono, into the queue.
struct TapEffect {
    samples: rtrb::Producer<f32>,
    sample_rate: Arc<AtomicU32>,
}

impl Effect for TapEffect {
    fn init(&mut self, sample_rate: u32, _internal_buffer_size: usize) {
        self.sample_rate.store(sample_rate, Ordering::Relaxed);
    }

    fn on_change_sample_rate(&mut self, sample_rate: u32) {
        self.sample_rate.store(sample_rate, Ordering::Relaxed);
    }

    fn process(&mut self, input: &mut [Frame], _dt: f64, _info: &Info) {
        // When the game has not drained the queue, the newest audio is dropped: never block.
        let room = self.samples.slots().min(input.len());
        if let Ok(chunk) = self.samples.write_chunk_uninit(room) {
            chunk.fill_from_iter(input.iter().map(|frame| 0.5 * (frame.left + frame.right)));
        }
    }
}
