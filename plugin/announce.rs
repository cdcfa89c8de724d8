//! Sending a moment (a beat, a move starting, a song ending) both ways the plugin promises:
//! as a message for systems that read every moment, and as an event on the entity it
//! concerns for observers watching that entity.

use bevy::prelude::*;

/// Writes `moment` as a message and triggers it as an entity event.
pub(crate) fn announce<M>(messages: &mut MessageWriter<M>, commands: &mut Commands, moment: M)
where
    M: Message + Clone + for<'a> EntityEvent<Trigger<'a>: Default>,
{
    messages.write(moment.clone());
    commands.trigger(moment);
}
