//! Syntax trees of the three script kinds, as written (names not yet looked up).

use super::diagnostic::Span;
use super::plan::StartPoint;

/// A value and where it was written.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Spanned<T> {
    pub value: T,
    pub span: Span,
}

impl<T> Spanned<T> {
    pub fn new(value: T, span: Span) -> Self {
        Self { value, span }
    }
}

/// A sequence script (`.dance`) or a user routine file.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct DanceAst {
    pub items: Vec<DanceItem>,
}

/// One statement of a sequence script.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum DanceItem {
    /// `START f`, `START BEAT n`, `START BAR n`: a new segment.
    Start(Spanned<StartPoint>),
    /// `NAME;`, `(NAME);` and their variants.
    Move(MoveStmt),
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
    pub characters: Vec<CharacterDecl>,
    pub mappings: Vec<MappingEntry>,
}

/// `CHARACTER n KEY: value, …;`
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CharacterDecl {
    pub id: Spanned<u32>,
    pub bindings: Vec<Binding>,
    /// From `CHARACTER` to its number.
    pub span: Span,
}

/// `KEY: value` inside a character declaration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Binding {
    pub key: Spanned<String>,
    pub value: Spanned<String>,
}

/// One entry of `MAPPING …;`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum MappingEntry {
    /// `CHARACTER n: file`: the character's sequence script.
    Character { id: Spanned<u32>, file: Spanned<String> },
    /// `NAME: file`: a user routine.
    Routine { name: Spanned<String>, file: Spanned<String> },
}

/// A hip-hop mapping script (`.groove`).
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct GrooveAst {
    pub intervals: Vec<IntervalDecl>,
}

/// `START …` and everything up to the next `START`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct IntervalDecl {
    pub start: Spanned<StartPoint>,
    pub blocks: Vec<AttributeBlock>,
    /// `DRUM_NAME x`, `DRUM_TYPE same|alternate`, `UPDOWNTYPE same|alternate`.
    pub settings: Vec<Binding>,
}

/// `ATTRIBUTE [RANDOM] MOVE: part [, object], …;`
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AttributeBlock {
    /// The attribute keyword as written (`STRONG_BEAT`).
    pub attribute: Spanned<String>,
    pub random: Option<Span>,
    pub mappings: Vec<GrooveMapping>,
}

/// `MOVE: part` with the scene object DRUM and THROW take after a comma.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GrooveMapping {
    pub name: Spanned<String>,
    pub part: Spanned<String>,
    pub object: Option<Spanned<String>>,
}
