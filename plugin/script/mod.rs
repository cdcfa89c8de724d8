//! Script languages: `.troupe` master scripts, `.dance` sequence scripts and
//! user routines, `.groove` hip-hop mapping scripts. Pure Rust, no bevy types.

mod plan;

pub use plan::{CharacterPlan, DancePlan, PartRef, PlannedMove, Segment, SourceLocation, TroupePlan, TurnDirection, TurnSpec};
