//! Motion code for primitives, registered by canonical name (the name in the style
//! catalog), so a style adds its primitives without changing the compiler.

pub mod celtic;
mod context;
pub mod hiphop;

use std::collections::HashMap;
use std::sync::Arc;

pub use context::{MoveContext, Tracks};

/// Which leg a primitive is done with, and the constraint on it (thesis §5.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegRule {
    /// The whole body or both feet; a named leg is ignored.
    Body,
    /// Either leg; with none named, both (HeelsUp).
    Optional,
    /// Either leg; with none named, the front leg.
    Any,
    /// Only the leg in front when the move starts (StepBack, LongStep).
    Front,
    /// Only the leg behind when the move starts (StepForward, SlideBehindStep).
    Back,
}

/// The motion of one primitive. `apply` reads the dancer's state at the move's start
/// from the context and appends motions to the control tracks; an `Err` skips the move
/// (its slot is kept) with that message as a warning.
pub trait PrimitiveMotion: Send + Sync {
    /// Which leg it takes.
    fn legs(&self) -> LegRule;
    /// Moves the whole body (jumps): among moves starting at the same moment these are
    /// laid down first, so the others can place feet relative to where it carries them.
    fn carries_body(&self) -> bool {
        false
    }
    /// Slides its leg's foot along the floor by design (a planted foot that moves is a fault
    /// in every other move).
    fn slides_foot(&self) -> bool {
        false
    }
    /// Lays the move down: reads the state at its start from `ctx`, appends its motions to
    /// `ctx.tracks` and updates `ctx.state`. An `Err` message skips the move with a warning.
    fn apply(&self, ctx: &mut MoveContext<'_>) -> Result<(), String>;
}

/// Primitive motions by canonical (upper-case) name.
#[derive(Clone, Default)]
pub struct PrimitiveRegistry {
    motions: HashMap<String, Arc<dyn PrimitiveMotion>>,
}

impl PrimitiveRegistry {
    /// A registry with no primitives.
    pub fn empty() -> Self {
        Self::default()
    }

    /// The Celtic style's primitives (thesis §5.6) and its routines' internal ones.
    pub fn celtic() -> Self {
        let mut registry = Self::empty();
        celtic::register(&mut registry);
        registry
    }

    /// Registers (or replaces) the motion for a canonical name.
    pub fn register(&mut self, name: &str, motion: impl PrimitiveMotion + 'static) {
        self.motions.insert(name.to_ascii_uppercase(), Arc::new(motion));
    }

    /// The motion registered under `name` (case-insensitive).
    pub fn get(&self, name: &str) -> Option<&dyn PrimitiveMotion> {
        match self.motions.get(name) {
            Some(m) => Some(m.as_ref()),
            None => self.motions.get(&name.to_ascii_uppercase()).map(|m| m.as_ref()),
        }
    }

    /// Every registered name, sorted.
    pub fn names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.motions.keys().map(String::as_str).collect();
        names.sort_unstable();
        names
    }
}

impl std::fmt::Debug for PrimitiveRegistry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PrimitiveRegistry").field("names", &self.names()).finish()
    }
}
