//! [`CharacterPlugin`] (a game's own characters, driven by node name) and
//! [`BuiltinCharacterPlugin`] (the built-in procedural character).

use bevy::prelude::*;

use super::*;
use crate::MusicDanceSystems;

/// Binds every [`NamedCharacter`] to the nodes of its scene and drives its control nodes.
/// Part of [`MusicDancePlugin`](crate::MusicDancePlugin).
#[derive(Clone, Debug, Default)]
pub struct CharacterPlugin;

impl Plugin for CharacterPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<RigCache>()
            .register_type::<CustomCharacter>()
            .register_type::<NamedCharacter>()
            .add_systems(
                PostUpdate,
                (
                    bind_named_characters.before(MusicDanceSystems::Choreography),
                    write_control_nodes.after(crate::dance::solve_poses).in_set(MusicDanceSystems::Pose),
                ),
            );
    }
}

/// Gives every [`Dancer`](crate::dance::Dancer) without a [`CustomCharacter`] the built-in
/// skeleton (and, with the `render` feature, its meshes). Leave it out of
/// [`MusicDancePlugin`](crate::MusicDancePlugin) when every dancer is the game's own character:
/// `MusicDancePlugin::default().build().disable::<BuiltinCharacterPlugin>()`.
#[derive(Clone, Debug, Default)]
pub struct BuiltinCharacterPlugin;

impl Plugin for BuiltinCharacterPlugin {
    fn build(&self, app: &mut App) {
        app.init_resource::<RigCache>()
            .add_systems(PostUpdate, spawn_builtin_characters.before(MusicDanceSystems::Choreography));
        #[cfg(feature = "render")]
        app.register_type::<CharacterLook>().add_systems(
            PostUpdate,
            add_character_visuals.after(spawn_builtin_characters).before(MusicDanceSystems::Choreography),
        );
    }
}
