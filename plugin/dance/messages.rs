//! What the dance tells the game: beats, dynamics changes and moves, as
//! buffered messages, plus an entity event on a dancer when its move starts.

use std::sync::Arc;

use bevy::prelude::*;

use crate::choreo::{TimedMove, Timeline};

/// A beat of a song has just sounded.
#[derive(Message, Clone, Copy, Debug, PartialEq)]
pub struct BeatMessage {
    /// The song entity.
    pub song: Entity,
    /// The beat's number in the song's beat map.
    pub index: usize,
    /// Its time in seconds.
    pub time: f64,
    /// Strong (beats 1 and 3 of a 4/4 bar) or weak.
    pub strong: bool,
    /// The bar (0 = the first) and the beat's place in it (1 = downbeat).
    pub bar: u32,
    pub in_bar: u8,
}

/// A song's dynamics level (1..=5) has changed.
#[derive(Message, Clone, Copy, Debug, PartialEq, Eq)]
pub struct DynamicsMessage {
    pub song: Entity,
    pub level: u8,
    pub previous: u8,
}

/// A dancer's move and the timeline it belongs to (shared, so sending one allocates nothing).
#[derive(Clone, Debug)]
pub struct MoveRef {
    pub timeline: Arc<Timeline>,
    pub index: usize,
}

impl MoveRef {
    pub fn timed_move(&self) -> &TimedMove {
        &self.timeline.moves[self.index]
    }

    /// The move's canonical name, e.g. `HOP`.
    pub fn name(&self) -> &str {
        &self.timed_move().name
    }
}

/// A dancer has started a move.
#[derive(Message, Clone, Debug)]
pub struct MoveStarted {
    pub dancer: Entity,
    pub dance_move: MoveRef,
}

/// A dancer has finished a move.
#[derive(Message, Clone, Debug)]
pub struct MoveEnded {
    pub dancer: Entity,
    pub dance_move: MoveRef,
}

/// Triggered on the dancer entity when one of its moves starts, for observers:
/// `commands.entity(npc).observe(|start: On<MoveStart>| …)`.
#[derive(EntityEvent, Clone, Debug)]
pub struct MoveStart {
    pub entity: Entity,
    pub dance_move: MoveRef,
}
