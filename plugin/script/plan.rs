//! The resolved choreography: what the script layer hands to the choreography
//! compiler. Every movement is flattened (routines expanded, repeats unrolled)
//! and placed in beats relative to the start of its segment. Serde, so tools
//! and tests can write and read it as RON.

use serde::{Deserialize, Serialize};

use super::groove_plan::GroovePlan;

/// Where in which file something was written (1-based line and column).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SourceLocation {
    /// The script's file name.
    pub file: String,
    /// 1-based line.
    pub line: u32,
    /// 1-based column, in characters.
    pub column: u32,
    /// Length of the token or construct in characters.
    pub length: u32,
}

/// A resolved master script: one entry per character.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TroupePlan {
    /// The characters in the order the master script declares them.
    pub characters: Vec<CharacterPlan>,
}

/// One character of a master script.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CharacterPlan {
    /// The number after `CHARACTER`.
    pub id: u32,
    /// Body part → scene (control) name, e.g. `LEFTLEG` → `LeftLegCtrl`, in script order.
    pub controls: Vec<(String, String)>,
    /// `DYNAMICS: on|off`.
    pub dynamics: bool,
    /// `STYLE: name` (extension): the style whose primitives and routines the dance uses.
    #[serde(default = "default_style")]
    pub style: String,
    /// `OFFSET: beats` (extension): the whole dance starts this many beats later (a canon).
    #[serde(default)]
    pub offset_beats: f64,
    /// `MIRROR: on|off` (extension): the dance seen in a mirror, left and right swapped.
    #[serde(default)]
    pub mirror: bool,
    /// The character's sequence script, resolved (no segments when it dances a mapping script).
    pub dance: DancePlan,
    /// The hip-hop mapping script (`.groove`) the character dances instead of a sequence,
    /// resolved (`STYLE: hiphop`).
    #[serde(default)]
    pub groove: Option<GroovePlan>,
}

fn default_style() -> String {
    "celtic".to_string()
}

/// A resolved sequence script (`.dance`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DancePlan {
    /// The file it came from.
    pub file: String,
    /// The segments in script order: the moves before the first `START`, then one per `START`.
    pub segments: Vec<Segment>,
}

/// A run of movements that starts either where the previous segment ended
/// (`start: None`) or where its `START` says.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Segment {
    /// `START f`, `START BEAT n` or `START BAR n`: where this segment begins.
    pub start: Option<StartPoint>,
    /// Movements in time order of their slots; song beats relative to the segment start (a
    /// `HALFTIME` segment's moves already take twice the beats they are written with).
    pub moves: Vec<PlannedMove>,
    /// Length of the segment in song beats (the end of its last slot).
    pub length: f64,
    /// Where its `START` was written (`None` for moves before the first `START`).
    #[serde(default)]
    pub origin: Option<SourceLocation>,
}

/// Where a `START` puts what follows it, as written: an animation frame (the thesis's
/// `START f`, frame 1 = time 0), or a beat or bar of the song's beat map, which follow the
/// music whatever its tempo.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum StartPoint {
    /// `START f`: animation frame `f` (1 = time 0).
    Frame(u32),
    /// `START BEAT n`: the song's `n`-th beat (1 = its first beat).
    Beat(u32),
    /// `START BAR n`: the downbeat of the song's `n`-th bar (1 = its first bar).
    Bar(u32),
}

impl std::fmt::Display for StartPoint {
    /// As a script writes it: `START 505`, `START BEAT 41`, `START BAR 11`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StartPoint::Frame(n) => write!(f, "START {n}"),
            StartPoint::Beat(n) => write!(f, "START BEAT {n}"),
            StartPoint::Bar(n) => write!(f, "START BAR {n}"),
        }
    }
}

/// One primitive movement, placed in time.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlannedMove {
    /// Canonical (upper-case) primitive name, e.g. `HOP`.
    pub name: String,
    /// The body part it is asked of, if any.
    pub part: Option<PartRef>,
    /// The slot the timing table gives, in beats from the segment start.
    pub slot_start: f64,
    /// The end of the slot, in beats from the segment start.
    pub slot_end: f64,
    /// The motion itself after rests (`^` = 1/8 beat each): `slot_start + rests before`,
    /// `slot_end - rests after`.
    pub start: f64,
    /// The end of the motion after rests, in beats from the segment start.
    pub end: f64,
    /// `TURN: Left|Right N`.
    pub turn: Option<TurnSpec>,
    /// Index (within the segment) of the main movement this one belongs to:
    /// its own index for a main movement, the main's for a bracketed sub-movement.
    pub main: usize,
    /// Where it was written, innermost last: the script line, then each routine line
    /// it was expanded through.
    pub origin: Vec<SourceLocation>,
}

/// Which body part a move is asked of.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PartRef {
    /// `LeftLeg`: the left leg.
    LeftLeg,
    /// `RightLeg`: the right leg.
    RightLeg,
    /// The leg in front at the moment the move starts (used by routines).
    FrontLeg,
    /// The leg behind at the moment the move starts (used by routines).
    BackLeg,
    /// Any other named control (arms, head, ears…), as written.
    Control(String),
}

/// A turn: direction and number of 90° quarter turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct TurnSpec {
    /// `Left` or `Right`, as written after `TURN:`.
    pub direction: TurnDirection,
    /// Number of 90° quarter turns (`N` in `TURN: Left N`; 1 when none is written).
    pub quarters: u32,
}

/// Which way a `TURN` rotates the dancer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum TurnDirection {
    /// `TURN: Left`: anticlockwise seen from above (positive yaw about +Y).
    Left,
    /// `TURN: Right`: clockwise seen from above (negative yaw).
    Right,
}
