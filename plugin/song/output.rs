//! The kira audio manager: a real device when the `audio-output` feature is on
//! and a device opens, otherwise kira's `MockBackend`, stepped from Bevy's real
//! time so songs advance silently at the right speed. Both run the same code. It opens when
//! the plugin first plays a song itself: a game whose music plays elsewhere gets no second
//! output.

use bevy::prelude::*;
use kira::PlaySoundError;
use kira::backend::mock::{MockBackend, MockBackendSettings};
use kira::sound::static_sound::{StaticSoundData, StaticSoundHandle};
use kira::track::TrackBuilder;
use kira::{AudioManager, AudioManagerSettings};

use super::{LiveBeats, LiveTap};

/// Sample rate of the silent backend.
pub const SILENT_SAMPLE_RATE: u32 = 48_000;
/// Frames per silent callback: 48 frames at 48 kHz is exactly 1 ms, so the
/// published position is never more than 1 ms behind the rendered audio.
pub const SILENT_BUFFER_FRAMES: usize = 48;

/// Which kind of output the plugin should open.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Reflect)]
pub enum AudioOutputMode {
    /// The default device when the `audio-output` feature is on and one opens;
    /// silent otherwise (with one warning).
    #[default]
    Auto,
    /// Always silent, stepped by hand or from real time: tests, servers, baking.
    Silent,
}

/// The audio manager the songs the plugin plays itself play through.
#[derive(Resource)]
pub struct AudioOutput {
    mode: AudioOutputMode,
    /// `None` until the first song the plugin plays.
    manager: Option<Manager>,
}

enum Manager {
    #[cfg(feature = "audio-output")]
    Device(AudioManager<kira::backend::cpal::CpalBackend>),
    Silent {
        manager: AudioManager<MockBackend>,
        /// Frames of real time not yet rendered (a fraction of a callback).
        backlog: f64,
        /// Whether [`AudioOutput::advance`] runs from real time (false: tests step by hand).
        follow_real_time: bool,
    },
}

impl AudioOutput {
    /// The output `mode` asks for, opened when the plugin first plays a song.
    pub fn new(mode: AudioOutputMode) -> Self {
        Self { mode, manager: None }
    }

    /// A silent output, open now. With `follow_real_time` false nothing advances unless
    /// [`AudioOutput::render`] is called, which is what deterministic tests want.
    pub fn silent(follow_real_time: bool) -> Self {
        Self { mode: AudioOutputMode::Silent, manager: Some(Manager::silent(follow_real_time)) }
    }

    /// Whether the output is open (the plugin has played a song itself).
    pub fn is_open(&self) -> bool {
        self.manager.is_some()
    }

    /// Whether sound reaches a real device.
    pub fn is_device(&self) -> bool {
        matches!(self.manager, Some(ref manager) if !matches!(manager, Manager::Silent { .. }))
    }

    /// Starts playing `sound`, opening the output first if this is the first song. With
    /// `tapped`, it plays on a track of its own whose audio reaches a [`LiveBeats`] tracker,
    /// returned with it.
    pub fn play(
        &mut self,
        sound: StaticSoundData,
        tapped: bool,
    ) -> Result<(StaticSoundHandle, Option<LiveBeats>), PlaySoundError<()>> {
        let mode = self.mode;
        let manager = self.manager.get_or_insert_with(|| Manager::open(mode));
        let (handle, live) = if tapped {
            let mut builder = TrackBuilder::new();
            let tap = builder.add_effect(LiveTap);
            let mut track = match manager {
                #[cfg(feature = "audio-output")]
                Manager::Device(manager) => manager.add_sub_track(builder),
                Manager::Silent { manager, .. } => manager.add_sub_track(builder),
            }
            .map_err(|_| PlaySoundError::SoundLimitReached)?;
            let handle = track.play(sound)?;
            (handle, Some(LiveBeats::tapping(tap).keeping(track)))
        } else {
            let handle = match manager {
                #[cfg(feature = "audio-output")]
                Manager::Device(manager) => manager.play(sound),
                Manager::Silent { manager, .. } => manager.play(sound),
            };
            (handle?, None)
        };
        // The silent backend only learns of new sounds at its next callback; publish now
        // so the first frame reads a valid position.
        self.render(0.0);
        Ok((handle, live))
    }

    /// Advances a silent output by `seconds` of real time (called every frame by the plugin).
    pub(crate) fn advance(&mut self, seconds: f64) {
        if let Some(Manager::Silent { follow_real_time: true, .. }) = self.manager {
            self.render(seconds);
        }
    }

    /// Renders `seconds` of silent audio now, whole callbacks at a time (the
    /// remainder carries over), then publishes positions as a device callback would.
    /// Does nothing on a real device, whose callbacks come from the sound card.
    pub fn render(&mut self, seconds: f64) {
        if let Some(Manager::Silent { manager, backlog, .. }) = &mut self.manager {
            *backlog += seconds.max(0.0) * f64::from(SILENT_SAMPLE_RATE);
            let callbacks = (*backlog / SILENT_BUFFER_FRAMES as f64).floor();
            *backlog -= callbacks * SILENT_BUFFER_FRAMES as f64;
            let backend = manager.backend_mut();
            for _ in 0..callbacks as u64 {
                backend.on_start_processing();
                backend.process();
            }
            backend.on_start_processing();
        }
    }
}

impl Manager {
    /// Opens what `mode` asks for, falling back to silence with a warning.
    fn open(mode: AudioOutputMode) -> Self {
        if mode == AudioOutputMode::Auto {
            #[cfg(feature = "audio-output")]
            match AudioManager::<kira::backend::cpal::CpalBackend>::new(AudioManagerSettings::default()) {
                Ok(manager) => return Self::Device(manager),
                Err(error) => warn!("no audio device ({error}); songs will play silently"),
            }
            #[cfg(not(feature = "audio-output"))]
            warn!("built without the `audio-output` feature; songs will play silently");
        }
        Self::silent(true)
    }

    fn silent(follow_real_time: bool) -> Self {
        let settings = AudioManagerSettings {
            backend_settings: MockBackendSettings { sample_rate: SILENT_SAMPLE_RATE },
            internal_buffer_size: SILENT_BUFFER_FRAMES,
            ..Default::default()
        };
        let manager = AudioManager::<MockBackend>::new(settings).expect("the mock backend cannot fail to start");
        Self::Silent { manager, backlog: 0.0, follow_real_time }
    }
}
