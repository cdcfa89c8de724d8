//! The resolved hip-hop mapping script: what the hip-hop compiler consumes. Serde, like the
//! rest of the plan.

use serde::{Deserialize, Serialize};

use super::plan::{SourceLocation, StartPoint};

/// A resolved `.groove` script: its intervals in the order written.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GroovePlan {
    /// The file it came from.
    pub file: String,
    /// One entry per `START`, in script order, each with its end filled in.
    pub intervals: Vec<GrooveInterval>,
}

/// `START …`: the mappings in force from `start` to the next interval's start (`end`), the
/// last one to the end of the song (`end: None`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GrooveInterval {
    /// An animation frame (1 = time 0), a beat or a bar of the song.
    pub start: StartPoint,
    /// The next interval's start; `None` for the last interval, which runs to the song's end.
    pub end: Option<StartPoint>,
    /// One entry per attribute block (`STRONG_BEAT …;`) of the interval, in script order.
    pub mappings: Vec<AttributeMapping>,
    /// `DRUM_NAME x`: the drum object DRUM moves hit when they name none.
    pub drum_name: Option<String>,
    /// `DRUM_TYPE same|alternate`: two drumming arms hit together or take turns.
    pub drum_type: Option<Pairing>,
    /// `UPDOWNTYPE same|alternate`: two UPDOWN parts move together or in opposition.
    pub updown_type: Option<Pairing>,
    /// Where its `START` was written.
    pub origin: SourceLocation,
}

/// The moves performed on one musical attribute within an interval.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AttributeMapping {
    /// The attribute whose occurrences start the moves.
    pub attribute: MusicAttribute,
    /// `RANDOM`: the interval is split into as many random-length subintervals as there are
    /// moves and one move (with repetition) is picked per subinterval, from a seed.
    pub random: bool,
    /// The block's moves, in script order (the candidates when `random`).
    pub moves: Vec<GrooveMove>,
    /// Where the attribute keyword was written.
    pub origin: SourceLocation,
}

/// A musical attribute a move can be mapped to (thesis §4.2.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum MusicAttribute {
    /// `STRONG_BEAT`: the beats the beat map labels strong (1 and 3 of a 4/4 bar).
    StrongBeat,
    /// `WEAK_BEAT`: the beats the beat map labels weak (2 and 4 of a 4/4 bar).
    WeakBeat,
    /// `LOUD_DYNAMICS`: the loudest positions of the dynamics analysis.
    LoudDynamics,
    /// `SOFT_DYNAMICS`: the softest positions of the dynamics analysis.
    SoftDynamics,
}

impl MusicAttribute {
    /// The script keyword (`STRONG_BEAT`).
    pub fn keyword(self) -> &'static str {
        match self {
            MusicAttribute::StrongBeat => "STRONG_BEAT",
            MusicAttribute::WeakBeat => "WEAK_BEAT",
            MusicAttribute::LoudDynamics => "LOUD_DYNAMICS",
            MusicAttribute::SoftDynamics => "SOFT_DYNAMICS",
        }
    }

    /// The attribute of a script keyword (case-insensitive).
    pub fn from_keyword(word: &str) -> Option<Self> {
        [Self::StrongBeat, Self::WeakBeat, Self::LoudDynamics, Self::SoftDynamics]
            .into_iter()
            .find(|a| a.keyword().eq_ignore_ascii_case(word))
    }
}

/// `MOVE: part [, object]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GrooveMove {
    /// Canonical primitive name (`THROWOBJECT` for `THROW`).
    pub name: String,
    /// Scene name of the body part (control) that performs it.
    pub part: String,
    /// The scene object DRUM hits (its own or the interval's DRUM_NAME) or THROW tosses.
    pub object: Option<String>,
    /// One performance in beats, from the style (two-beat moves take 2).
    pub beats: f64,
    /// Where `MOVE: part` was written.
    pub origin: SourceLocation,
}

/// Whether a pair of parts moves together or takes turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Pairing {
    /// `same`: the two parts move at the same time.
    Same,
    /// `alternate`: the two parts take turns (or, for UPDOWN, move in opposition).
    Alternate,
}
