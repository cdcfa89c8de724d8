//! Syntax trees of the three script kinds, as written (names not yet looked up).

use super::diagnostic::Span;
use super::plan::StartPoint;

/// A value and where it was written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Spanned<T> {
    /// The value read from the script.
    pub value: T,
    /// Where in the file the value was written.
    pub span: Span,
}

impl<T> Spanned<T> {
    /// Pairs a value with the span it was read from.
    pub fn new(value: T, span: Span) -> Self {
        Self { value, span }
    }
}

/// A sequence script (`.dance`) or a user routine file.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct DanceAst {
    /// The statements in script order: `START` points and movements.
    pub items: Vec<DanceItem>,
}

/// One statement of a sequence script.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DanceItem {
    /// `START f`, `START BEAT n`, `START BAR n`, each may be followed by `HALFTIME`: a new
    /// segment.
    Start(StartStmt),
    /// `NAME;`, `(NAME);` and their variants.
    Move(MoveStmt),
}

/// `START point [HALFTIME]`: where a segment begins, and whether its beats are two of the song's.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StartStmt {
    /// Where the segment begins, as written.
    pub point: Spanned<StartPoint>,
    /// `HALFTIME` was written: each beat of the segment's moves lasts two beats of the song.
    pub half_time: bool,
}

/// `{^} NAME {^} [: PART {^}] [N] {^} ;`, or the same in brackets (a sub-movement).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MoveStmt {
    /// Written in brackets: performed at the same time as the previous main movement.
    pub sub: bool,
    /// The move name as written.
    pub name: Spanned<String>,
    /// `^` before the name: each delays the start by 1/8 beat.
    pub rests_before: u32,
    /// `^` after the name, part or count: each ends the move 1/8 beat earlier.
    pub rests_after: u32,
    /// `: Part` (for `TURN`, the direction).
    pub part: Option<Spanned<String>>,
    /// The number after the name or part: repeats (for `TURN`, quarter turns).
    pub count: Option<Spanned<u32>>,
    /// The whole statement.
    pub span: Span,
}

/// A master script (`.troupe`).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct TroupeAst {
    /// Every `CHARACTER n …;` declaration, in script order.
    pub characters: Vec<CharacterDecl>,
    /// The entries of every `MAPPING …;` list, in script order.
    pub mappings: Vec<MappingEntry>,
}

/// `CHARACTER n KEY: value, …;`
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CharacterDecl {
    /// The character number `n` after `CHARACTER`.
    pub id: Spanned<u32>,
    /// The `KEY: value` pairs after the number, in script order.
    pub bindings: Vec<Binding>,
    /// From `CHARACTER` to its number.
    pub span: Span,
}

/// `KEY: value` inside a character declaration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Binding {
    /// The key: a body part (`LEFTLEG`), a setting (`DYNAMICS`, `STYLE`, `OFFSET`) or, in a mapping
    /// script, `DRUM_NAME`, `DRUM_TYPE` or `UPDOWNTYPE`. As written in a master script, upper-cased in a
    /// mapping script.
    pub key: Spanned<String>,
    /// The value after the key: a scene name (may contain `:`) or a setting's value (`on`, `2`, `alternate`).
    pub value: Spanned<String>,
}

/// One entry of `MAPPING …;`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MappingEntry {
    /// `CHARACTER n: file`: the character's sequence script.
    Character {
        /// The character number `n`.
        id: Spanned<u32>,
        /// The dance file's name as written, looked up as `NAME.dance`, `NAME.txt`, then `NAME`.
        file: Spanned<String>,
    },
    /// `NAME: file`: a user routine.
    Routine {
        /// The routine's name, as sequence scripts call it.
        name: Spanned<String>,
        /// The routine file's name as written, looked up as `NAME.dance`, `NAME.txt`, then `NAME`.
        file: Spanned<String>,
    },
}

/// A hip-hop mapping script (`.groove`).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct GrooveAst {
    /// The intervals in script order, one per `START`.
    pub intervals: Vec<IntervalDecl>,
}

/// `START …` and everything up to the next `START`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IntervalDecl {
    /// Where the interval starts: `START f`, `START BEAT n` or `START BAR n`.
    pub start: Spanned<StartPoint>,
    /// The attribute blocks (`STRONG_BEAT …;` and the like), in script order.
    pub blocks: Vec<AttributeBlock>,
    /// `DRUM_NAME x`, `DRUM_TYPE same|alternate`, `UPDOWNTYPE same|alternate`.
    pub settings: Vec<Binding>,
}

/// `ATTRIBUTE [RANDOM] MOVE: part [, object], …;`
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AttributeBlock {
    /// The attribute keyword as written (`STRONG_BEAT`).
    pub attribute: Spanned<String>,
    /// Where `RANDOM` was written after the attribute; `None` without it.
    pub random: Option<Span>,
    /// The `MOVE: part` mappings of the block, in script order.
    pub mappings: Vec<GrooveMapping>,
}

/// `MOVE: part` with the scene object DRUM and THROW take after a comma.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GrooveMapping {
    /// The move name as written (`HEADBOB`, `DRUM`, `THROW`).
    pub name: Spanned<String>,
    /// The scene name of the body part's control that does the move (`LeftEarCtrl`).
    pub part: Spanned<String>,
    /// The scene object after the comma (`leftDrumStickGroup`); `None` when none was written.
    pub object: Option<Spanned<String>>,
}
