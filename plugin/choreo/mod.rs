//! Dance styles and the choreography compiler: a resolved script plus a beat
//! map become a per-dancer timeline. Pure Rust, no bevy types.

mod compile;
mod foot_state;
pub mod generate;
pub mod groove;
pub mod primitives;
pub mod style;
mod timeline;
mod troupe;

#[cfg(test)]
mod tests;

pub use compile::{CompileSettings, Warning, compile, idle_warnings};
pub use foot_state::{CrossesOut, FootState, PlantedFoot};
pub use groove::{GrooveSettings, GrooveTimeline, compile_groove};
pub use primitives::{LegRule, MoveContext, PrimitiveMotion, PrimitiveRegistry, Tracks};
pub use timeline::{SampleCursor, TimedMove, Timeline};
pub use troupe::{CompiledCharacter, Compilers, compile_character, compile_troupe};
