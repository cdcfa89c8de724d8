//! The hip-hop style's motion code (thesis §4.4, SPEC §6.2): ten major primitives and the
//! nine minor ones they are built from, on any named control. A primitive is asked for one
//! performance (its beat interval, the dynamics level fixed at its start, where its layer
//! is now) and answers with offset segments for the part's layer, plus a whole-body jump or
//! an object's flight where it has one. The groove compiler (`choreo::groove`) decides when
//! moves happen and lays the answers down.

mod flight;
mod gestures;
mod moves;

use std::collections::HashMap;
use std::sync::Arc;

pub use flight::Flight;
pub use gestures::PartKind;
pub use moves::{Major, Minor};

use crate::motion::offset::{OffsetMotion, PoseOffset};
use crate::motion::{BodyDims, ControlId};

/// One performance asked of a primitive.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MoveRequest<'a> {
    /// The control the script's body part moves.
    pub control: ControlId,
    /// Start, the beat between the two halves of a two-beat move (`end` for a one-beat
    /// move), and end, in song seconds.
    pub start: f64,
    /// The beat between the two halves of a two-beat move, song seconds (`end` for a one-beat move).
    pub mid: f64,
    /// The end of the performance, song seconds.
    pub end: f64,
    /// Dynamics level 1..=5, fixed at the move's start: distances scale by `level / 3`.
    pub level: u8,
    /// The dancer's body lengths, metres.
    pub dims: &'a BodyDims,
    /// The second of an alternating pair (`UPDOWNTYPE alternate`): the opposite phase.
    pub inverted: bool,
    /// The side the part sways towards in this Sway (+1 left, −1 right).
    pub sway_to: f32,
    /// DRUM: the hand offset that puts the stick tip on the drum (the compiler aims it).
    pub drum_hit: Option<PoseOffset>,
}

impl MoveRequest<'_> {
    /// Distances scale with dynamics: 1 at level 3 (thesis §4.4: loud is grand, soft subtle).
    pub fn scale(&self) -> f32 {
        f32::from(self.level.clamp(1, 5)) / 3.0
    }

    /// What kind of control this is.
    pub fn kind(&self) -> PartKind {
        PartKind::of(self.control)
    }
}

/// One piece of a performance on the part's layer; `minor` names the minor primitive it
/// is, if any (TowardsDrum, TapUp…).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// The minor primitive's canonical name (`TOWARDSDRUM`); `None` for a major's own piece (Bend, UpDown…).
    pub minor: Option<&'static str>,
    /// The offset the piece moves the part's layer through, and when.
    pub motion: OffsetMotion,
}

/// A primitive's answer.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Performance {
    /// The part's layer motion, in time order, back to back.
    pub segments: Vec<Segment>,
    /// A whole-body jump over the move (`height`, knee `dip`), for Jump on the body.
    pub body_jump: Option<(f32, f32)>,
    /// The thrown object's flight (ThrowObject, Throw).
    pub flight: Option<Flight>,
}

/// The motion code of one hip-hop primitive.
pub trait GroovePrimitive: Send + Sync {
    /// Whether a performance takes two beats (down on one, back on the next).
    fn two_beats(&self) -> bool;
    /// Whether it needs a scene object (DRUM, THROW).
    fn needs_object(&self) -> bool {
        false
    }
    /// Whether it hits a drum (the compiler aims the stick and raises the body first).
    fn hits_drum(&self) -> bool {
        false
    }
    /// One performance; an `Err` skips it with that message as a warning.
    fn perform(&self, request: &MoveRequest<'_>) -> Result<Performance, String>;
}

/// Hip-hop primitives by canonical (upper-case) name.
#[derive(Clone, Default)]
pub struct GrooveRegistry {
    motions: HashMap<String, Arc<dyn GroovePrimitive>>,
}

impl GrooveRegistry {
    /// A registry with no primitives.
    pub fn empty() -> Self {
        Self::default()
    }

    /// The hip-hop style: the ten major primitives and the nine minor ones, under their
    /// names in [`StyleCatalog::hiphop`](crate::choreo::style::StyleCatalog::hiphop).
    pub fn hiphop() -> Self {
        let mut registry = Self::empty();
        for major in Major::ALL {
            registry.register(major.name(), major);
        }
        for minor in Minor::ALL {
            registry.register(minor.name(), minor);
        }
        registry
    }

    /// Registers (or replaces) the motion for a canonical name.
    pub fn register(&mut self, name: &str, motion: impl GroovePrimitive + 'static) {
        self.motions.insert(name.to_ascii_uppercase(), Arc::new(motion));
    }

    /// The motion registered under `name` (case-insensitive).
    pub fn get(&self, name: &str) -> Option<&dyn GroovePrimitive> {
        self.motions.get(&name.to_ascii_uppercase()).map(|m| m.as_ref())
    }

    /// Every registered name, sorted.
    pub fn names(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.motions.keys().map(String::as_str).collect();
        names.sort_unstable();
        names
    }
}

impl std::fmt::Debug for GrooveRegistry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("GrooveRegistry").field("names", &self.names()).finish()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::choreo::style::StyleCatalog;

    #[test]
    fn registry_has_every_hiphop_primitive_of_the_catalog() {
        let registry = GrooveRegistry::hiphop();
        let catalog = StyleCatalog::hiphop();
        let mut names: Vec<&str> = catalog.primitives.iter().map(|p| p.name.as_str()).collect();
        names.sort_unstable();
        assert_eq!(registry.names(), names);
        for p in &catalog.primitives {
            let m = registry.get(&p.name).unwrap();
            assert_eq!(m.two_beats(), p.beats == 2.0, "{}", p.name);
            if !p.internal {
                assert_eq!(m.needs_object(), p.object, "{}", p.name);
            }
        }
        assert!(registry.get("throwobject").is_some() && registry.get("NOPE").is_none());
    }
}
