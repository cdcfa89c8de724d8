//! What the dance tells the game: beats, dynamics changes and moves. Each moment is one
//! type, sent two ways: as a buffered message (read with a `MessageReader`, every moment of
//! every song and dancer) and as an entity event on the song or dancer it concerns (for
//! observers on that entity). See `docs/architecture.md`, "Moments".

use std::sync::Arc;

use bevy::prelude::*;

use crate::choreo::{TimedMove, Timeline};

/// A beat of a song has just sounded. Sent for every beat the song's clock passed this
/// frame (none for the beats a seek skips); the event targets the song entity.
#[derive(Message, EntityEvent, Reflect, Clone, Copy, Debug, PartialEq)]
#[reflect(Debug, PartialEq, Clone)]
pub struct SongBeat {
    /// The song entity (the one with the [`SongPlayer`](crate::song::SongPlayer)).
    #[event_target]
    pub song: Entity,
    /// The beat's number in the song's beat map (0 = the first beat).
    pub index: usize,
    /// Its time in the song, seconds.
    pub time: f64,
    /// Strong (beats 1 and 3 of a 4/4 bar) or weak.
    pub strong: bool,
    /// The bar the beat is in (0 = the first bar).
    pub bar: u32,
    /// The beat's place in its bar (1 = the downbeat).
    pub in_bar: u8,
}

/// A song's dynamics (loudness) level has changed; the event targets the song entity.
#[derive(Message, EntityEvent, Reflect, Clone, Copy, Debug, PartialEq, Eq)]
#[reflect(Debug, PartialEq, Clone)]
pub struct DynamicsChanged {
    /// The song entity.
    #[event_target]
    pub song: Entity,
    /// The new level, 1 (softest) to 5 (loudest).
    pub level: u8,
    /// The level before, 1 to 5.
    pub previous: u8,
}

/// A section of a song (verse, chorus … as the structure analysis found it) has just begun, on
/// its first downbeat; the event targets the song entity.
#[derive(Message, EntityEvent, Reflect, Clone, Debug, PartialEq)]
#[reflect(Debug, PartialEq, Clone)]
pub struct SectionStarted {
    /// The song entity.
    #[event_target]
    pub song: Entity,
    /// The section's number in the song's structure (0 = the first).
    pub index: usize,
    /// Its label: sections with the same label sound alike (`A`, `B`, `A` again …); `A′` is an
    /// `A` that comes back much louder or softer.
    pub label: String,
    /// Its first bar (0 = the song's first bar).
    pub first_bar: u32,
    /// How many bars it lasts.
    pub bars: u32,
    /// How much is going on in it, 0 (the song's calmest) to 1 (its most intense): the mean
    /// energy of its bars.
    pub energy: f32,
}

/// A dancer's move and the timeline it belongs to (shared, so sending one allocates nothing).
#[derive(Reflect, Clone, Debug)]
#[reflect(opaque, Debug, Clone)]
pub struct MoveRef {
    /// The compiled dance the move is part of.
    pub timeline: Arc<Timeline>,
    /// The move's index in [`Timeline::moves`].
    pub index: usize,
}

impl MoveRef {
    /// The move, with its name, times and slot.
    pub fn timed_move(&self) -> &TimedMove {
        &self.timeline.moves[self.index]
    }

    /// The move's canonical name, e.g. `HOP`.
    pub fn name(&self) -> &str {
        &self.timed_move().name
    }
}

/// A dancer has started a move; the event targets the dancer:
/// `commands.entity(npc).observe(|started: On<MoveStarted>| …)`.
#[derive(Message, EntityEvent, Reflect, Clone, Debug)]
#[reflect(Debug, Clone)]
pub struct MoveStarted {
    /// The dancer entity.
    #[event_target]
    pub dancer: Entity,
    /// The move that started.
    pub dance_move: MoveRef,
}

/// A dancer has finished a move; the event targets the dancer.
#[derive(Message, EntityEvent, Reflect, Clone, Debug)]
#[reflect(Debug, Clone)]
pub struct MoveEnded {
    /// The dancer entity.
    #[event_target]
    pub dancer: Entity,
    /// The move that ended.
    pub dance_move: MoveRef,
}
