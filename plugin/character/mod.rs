//! The built-in procedural character: a joint entity per joint of the motion
//! layer's skeleton, named as in the skeleton data, posed by the dance systems.

mod spawn;

pub(crate) use spawn::spawn_builtin_characters;
pub use spawn::{CustomCharacter, RigCache};
