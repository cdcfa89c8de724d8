//! [`MusicDancePlugin`]: the plugin group a game adds, its settings, and the order its
//! systems run in.

use bevy::app::PluginGroupBuilder;
use bevy::prelude::*;
use bevy::transform::TransformSystems;

use crate::analysis::AnalysisSettings;
use crate::character::{BuiltinCharacterPlugin, CharacterPlugin};
use crate::dance::DancePlugin;
use crate::settings::MusicDanceSettings;
use crate::song::{AudioOutputMode, SongPlugin};

/// Adds music-driven dance to an app: a group of [`MusicDanceCorePlugin`] (the settings and
/// the system order), [`SongPlugin`], [`DancePlugin`], [`CharacterPlugin`] and
/// [`BuiltinCharacterPlugin`]. Add it like one plugin; leave a part out with
/// `MusicDancePlugin::default().build().disable::<BuiltinCharacterPlugin>()` (when every
/// dancer is the game's own character).
///
/// ```no_run
/// use bevy::prelude::*;
/// use bevy_music_dance::prelude::*;
///
/// App::new()
///     .add_plugins((MinimalPlugins, AssetPlugin::default(), MusicDancePlugin::default()))
///     .run();
/// ```
#[derive(Clone, Debug)]
pub struct MusicDancePlugin {
    /// Output latency in seconds, subtracted from the audio position so the
    /// dancers match what the listener hears (calibrate per device; 0 when silent).
    pub latency: f64,
    /// Frames per second of `START f` frame numbers in scripts (the thesis used 24).
    pub start_frame_rate: f64,
    /// Move each script's `START f` frame onto the song's nearest beat, since START is how a
    /// script pins a part to the music (a frame more than 1/16 beat off is also warned
    /// about in [`ScriptErrors`](crate::dance::ScriptErrors)). `false` keeps the thesis's exact frames.
    pub snap_starts: bool,
    /// Which audio output to open.
    pub audio_output: AudioOutputMode,
    /// How songs without a `.beats.ron` are analysed ([`BeatSource::Auto`](crate::song::BeatSource::Auto)).
    pub analysis: AnalysisSettings,
    /// The seed of `.groove` scripts' RANDOM choices: the same seed gives the same dance.
    pub seed: u64,
}

impl Default for MusicDancePlugin {
    fn default() -> Self {
        Self {
            latency: 0.0,
            start_frame_rate: 24.0,
            snap_starts: true,
            audio_output: AudioOutputMode::Auto,
            analysis: AnalysisSettings::default(),
            seed: 1,
        }
    }
}

/// The plugin's system sets, in the order they run each frame:
///
/// 1. [`MusicDanceSystems::Clock`] (`PreUpdate`): advance the silent output,
///    start loaded songs, start and collect beat-map tasks (sidecar file or
///    analysis), apply pause/seek requests, update every
///    [`SongClock`](crate::song::SongClock).
/// 2. [`MusicDanceSystems::Beats`] (`PreUpdate`): [`SongBeat`](crate::dance::SongBeat)s and
///    [`DynamicsChanged`](crate::dance::DynamicsChanged) for what the clocks played.
/// 3. [`MusicDanceSystems::Choreography`] (`PostUpdate`): compile or swap
///    timelines, sample every dancer's controls at its song's time, announce
///    [`MoveStarted`](crate::dance::MoveStarted) and [`MoveEnded`](crate::dance::MoveEnded).
/// 4. [`MusicDanceSystems::Pose`] (`PostUpdate`): solve skeletons (two-bone IK)
///    and write joint `Transform`s, before `TransformSystems::Propagate`.
///
/// Game systems in `Update` see this frame's song time and beat messages, and
/// what they change about dancers shows in the same frame's poses.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MusicDanceSystems {
    /// Songs start, beat maps arrive, clocks advance.
    Clock,
    /// Beats and dynamics changes are announced.
    Beats,
    /// Timelines are compiled and sampled; moves are announced.
    Choreography,
    /// Skeletons are solved and joint transforms written.
    Pose,
}

impl PluginGroup for MusicDancePlugin {
    fn build(self) -> PluginGroupBuilder {
        let settings = MusicDanceSettings {
            latency: self.latency,
            start_frame_rate: self.start_frame_rate,
            snap_starts: self.snap_starts,
            analysis: self.analysis,
            seed: self.seed,
        };
        PluginGroupBuilder::start::<Self>()
            .add(MusicDanceCorePlugin { settings })
            .add(SongPlugin { audio_output: self.audio_output })
            .add(DancePlugin)
            .add(CharacterPlugin)
            .add(BuiltinCharacterPlugin)
    }
}

/// What the other parts of [`MusicDancePlugin`] share: the [`MusicDanceSettings`] resource and
/// the order of the [`MusicDanceSystems`] sets.
#[derive(Clone, Debug)]
pub struct MusicDanceCorePlugin {
    /// The settings to insert.
    pub settings: MusicDanceSettings,
}

impl Plugin for MusicDanceCorePlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(self.settings.clone())
            .register_type::<MusicDanceSettings>()
            .register_type::<AudioOutputMode>()
            .configure_sets(PreUpdate, (MusicDanceSystems::Clock, MusicDanceSystems::Beats).chain())
            .configure_sets(
                PostUpdate,
                (MusicDanceSystems::Choreography, MusicDanceSystems::Pose).chain().before(TransformSystems::Propagate),
            );
    }
}
