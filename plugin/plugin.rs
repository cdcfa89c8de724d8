//! [`MusicDancePlugin`]: its settings and the order its systems run in.

use bevy::prelude::*;
use bevy::transform::TransformSystems;

use crate::analysis::{AnalysisSettings, BeatMap};
use crate::character::{self, RigCache};
use crate::dance::{
    self, BeatMessage, DanceScript, DanceScriptLoader, DanceStyles, DynamicsMessage, GrooveScript, GrooveScriptLoader,
    MoveEnded, MoveStarted, ScriptErrors, TimelineCache, Troupe, TroupeLoader,
};
use crate::song::{self, AudioOutput, AudioOutputMode, BeatMapLoader, BeatMapReady, Song, SongFinished, SongLoader};

/// Adds music-driven dance to an app.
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
    /// about in [`ScriptErrors`]). `false` keeps the thesis's exact frames.
    pub snap_starts: bool,
    /// Which audio output to open.
    pub audio_output: AudioOutputMode,
    /// How songs without a `.beats.ron` are analysed ([`BeatSource::Auto`](crate::song::BeatSource::Auto)).
    pub analysis: AnalysisSettings,
    /// The seed of `.groove` scripts' RANDOM choices: the same seed gives the same dance.
    pub seed: u64,
    /// Give every [`Dancer`](crate::dance::Dancer) without a
    /// [`CustomCharacter`](crate::character::CustomCharacter) the built-in skeleton.
    pub spawn_builtin_character: bool,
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
            spawn_builtin_character: true,
        }
    }
}

/// The plugin's settings, as a resource the systems read (change `latency` at
/// run time to recalibrate).
#[derive(Resource, Clone, Debug)]
pub struct MusicDanceSettings {
    pub latency: f64,
    pub start_frame_rate: f64,
    pub snap_starts: bool,
    pub analysis: AnalysisSettings,
    pub seed: u64,
}

/// The plugin's system sets, in the order they run each frame:
///
/// 1. [`MusicDanceSystems::Clock`] (`PreUpdate`): advance the silent output,
///    start loaded songs, start and collect beat-map tasks (sidecar file or
///    analysis), apply pause/seek requests, update every
///    [`SongClock`](crate::song::SongClock).
/// 2. [`MusicDanceSystems::Beats`] (`PreUpdate`): [`BeatMessage`]s and
///    [`DynamicsMessage`]s for what the clocks passed.
/// 3. [`MusicDanceSystems::Choreography`] (`PostUpdate`): compile or swap
///    timelines, sample every dancer's controls at its song's time, send
///    [`MoveStarted`]/[`MoveEnded`] and trigger [`MoveStart`](crate::dance::MoveStart).
/// 4. [`MusicDanceSystems::Pose`] (`PostUpdate`): solve skeletons (two-bone IK)
///    and write joint `Transform`s, before `TransformSystems::Propagate`.
///
/// Game systems in `Update` see this frame's song time and beat messages, and
/// what they change about dancers shows in the same frame's poses.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MusicDanceSystems {
    Clock,
    Beats,
    Choreography,
    Pose,
}

impl Plugin for MusicDancePlugin {
    fn build(&self, app: &mut App) {
        app.insert_resource(MusicDanceSettings {
            latency: self.latency,
            start_frame_rate: self.start_frame_rate,
            snap_starts: self.snap_starts,
            analysis: self.analysis.clone(),
            seed: self.seed,
        })
        .insert_resource(AudioOutput::open(self.audio_output))
        .init_resource::<DanceStyles>()
        .init_resource::<TimelineCache>()
        .init_resource::<ScriptErrors>()
        .init_resource::<RigCache>()
        .init_asset::<Song>()
        .init_asset_loader::<SongLoader>()
        .init_asset::<BeatMap>()
        .init_asset_loader::<BeatMapLoader>()
        .init_asset::<Troupe>()
        .init_asset_loader::<TroupeLoader>()
        .init_asset::<DanceScript>()
        .init_asset_loader::<DanceScriptLoader>()
        .init_asset::<GrooveScript>()
        .init_asset_loader::<GrooveScriptLoader>()
        .add_message::<SongFinished>()
        .add_message::<BeatMapReady>()
        .add_message::<BeatMessage>()
        .add_message::<DynamicsMessage>()
        .add_message::<MoveStarted>()
        .add_message::<MoveEnded>()
        .configure_sets(PreUpdate, (MusicDanceSystems::Clock, MusicDanceSystems::Beats).chain())
        .configure_sets(
            PostUpdate,
            (MusicDanceSystems::Choreography, MusicDanceSystems::Pose).chain().before(TransformSystems::Propagate),
        )
        .add_systems(
            PreUpdate,
            (
                (
                    song::systems::advance_silent_output,
                    song::systems::start_songs,
                    song::start_beat_map_tasks,
                    song::finish_beat_map_tasks,
                    song::systems::update_clocks,
                )
                    .chain()
                    .in_set(MusicDanceSystems::Clock),
                dance::send_beat_messages.in_set(MusicDanceSystems::Beats),
            ),
        )
        .add_systems(
            PostUpdate,
            (
                (
                    dance::collect_script_errors,
                    dance::forget_changed_scripts,
                    dance::assign_timelines.run_if(dance::timelines_may_change),
                    dance::hold_dancers,
                    dance::advance_dancers,
                    dance::advance_props,
                    dance::forget_unused_timelines,
                )
                    .chain()
                    .in_set(MusicDanceSystems::Choreography),
                (dance::solve_poses, dance::write_joint_transforms, character::write_control_nodes)
                    .chain()
                    .in_set(MusicDanceSystems::Pose),
                character::bind_named_characters.before(MusicDanceSystems::Choreography),
            ),
        );
        if self.spawn_builtin_character {
            app.add_systems(PostUpdate, character::spawn_builtin_characters.before(MusicDanceSystems::Choreography));
            #[cfg(feature = "render")]
            app.add_systems(
                PostUpdate,
                character::add_character_visuals
                    .after(character::spawn_builtin_characters)
                    .before(MusicDanceSystems::Choreography),
            );
        }
    }
}
