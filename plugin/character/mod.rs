//! The built-in procedural character: a joint entity per joint of the motion
//! layer's skeleton, named as in the skeleton data, posed by the dance systems.
//! With the `render` feature each bone also gets a mesh. A game's own character (a glTF
//! scene) is driven through its node names instead ([`NamedCharacter`]).

mod named_nodes;
mod plugin;
mod spawn;
#[cfg(feature = "render")]
mod visuals;

pub use named_nodes::{ControlNodes, NamedCharacter};
pub(crate) use named_nodes::{bind_named_characters, write_control_nodes};
pub use plugin::{BuiltinCharacterPlugin, CharacterPlugin};
pub(crate) use spawn::spawn_builtin_characters;
pub use spawn::{CustomCharacter, RigCache};
#[cfg(feature = "render")]
pub use visuals::CharacterLook;
#[cfg(feature = "render")]
pub(crate) use visuals::add_character_visuals;
