//! Dancers in the ECS: script assets, the dancer entity, shared timelines, and
//! the systems that advance, pose and report every dancer each frame.

mod advance;
mod beats;
mod dancer;
mod messages;
mod plugin;
mod pose;
mod props;
mod script_assets;
mod script_errors;
mod styles;
mod timelines;

pub(crate) use advance::{advance_dancers, hold_dancers};
pub use beats::ReportedLevel;
pub(crate) use beats::announce_beats;
pub use dancer::{Choreography, DanceOnHold, DanceSource, Dancer, DancerControls, DancerPose};
pub use messages::{DynamicsChanged, MoveEnded, MoveRef, MoveStarted, SectionStarted, SongBeat};
pub use plugin::DancePlugin;
pub use pose::DancerRig;
pub(crate) use pose::{set_transform, solve_poses, write_joint_transforms};
pub(crate) use props::advance_props;
pub use props::{DanceProp, DanceProps};
pub use script_assets::{
    DanceScript, DanceScriptLoader, GrooveScript, GrooveScriptLoader, ScriptLoadError, StandaloneScript,
    StandaloneScriptLoader, Troupe, TroupeLoader,
};
pub(crate) use script_errors::collect_script_errors;
pub use script_errors::{ScriptError, ScriptErrors, ScriptWarning};
pub use styles::{DanceStyles, MusicDanceAppExt};
pub use timelines::{TimelineCache, TimelineKey};
pub(crate) use timelines::{
    assign_timelines, dances_being_written, forget_changed_scripts, forget_unused_timelines, timelines_may_change,
};
