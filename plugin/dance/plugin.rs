//! [`DancePlugin`]: script assets, timelines, and every dancer's controls and pose.

use bevy::prelude::*;

use super::*;
use crate::MusicDanceSystems;

/// Loads `.troupe`, `.dance` and `.groove` scripts, compiles each [`Dancer`]'s timeline
/// against its song, announces beats, dynamics changes and moves, and solves every dancer
/// that has a [`DancerRig`]. Part of [`MusicDancePlugin`](crate::MusicDancePlugin).
#[derive(Clone, Debug, Default)]
pub struct DancePlugin;

impl Plugin for DancePlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<DanceStyles>()
            .init_resource::<TimelineCache>()
            .init_resource::<ScriptErrors>()
            .init_asset::<Troupe>()
            .init_asset_loader::<TroupeLoader>()
            .init_asset::<DanceScript>()
            .init_asset_loader::<DanceScriptLoader>()
            .init_asset::<GrooveScript>()
            .init_asset_loader::<GrooveScriptLoader>()
            .add_message::<SongBeat>()
            .add_message::<DynamicsChanged>()
            .add_message::<SectionStarted>()
            .add_message::<MoveStarted>()
            .add_message::<MoveEnded>()
            .add_message::<ScriptError>()
            .register_type::<Dancer>()
            .register_type::<DanceSource>()
            .register_type::<Choreography>()
            .register_type::<DanceOnHold>()
            .register_type::<DancerControls>()
            .register_type::<DancerPose>()
            .register_type::<DancerRig>()
            .register_type::<DanceProps>()
            .register_type::<DanceProp>()
            .register_type::<ReportedLevel>()
            .register_type::<crate::choreo::FootState>()
            .register_type::<ScriptErrors>()
            .register_type::<ScriptError>()
            .register_type::<ScriptWarning>()
            .register_type::<SongBeat>()
            .register_type::<DynamicsChanged>()
            .register_type::<SectionStarted>()
            .register_type::<MoveStarted>()
            .register_type::<MoveEnded>()
            .register_type::<MoveRef>()
            .add_systems(PreUpdate, announce_beats.in_set(MusicDanceSystems::Beats))
            .add_systems(
                PostUpdate,
                (
                    (
                        collect_script_errors,
                        forget_changed_scripts,
                        assign_timelines.run_if(timelines_may_change.or_else(dances_being_written)),
                        hold_dancers,
                        advance_dancers,
                        advance_props,
                        forget_unused_timelines,
                    )
                        .chain()
                        .in_set(MusicDanceSystems::Choreography),
                    (solve_poses, write_joint_transforms).chain().in_set(MusicDanceSystems::Pose),
                ),
            );
    }
}
