//! Script languages: `.troupe` master scripts, `.dance` sequence scripts and
//! user routines, `.groove` hip-hop mapping scripts. Pure Rust, no bevy types.
//!
//! Text goes through a parser ([`parse_troupe`], [`parse_dance`], [`parse_groove`]) to a syntax
//! tree and [`Diagnostic`]s, and through a resolver ([`resolve_troupe`], [`resolve_dance`],
//! [`resolve_groove`]) to the plan the choreography compiler consumes ([`TroupePlan`],
//! [`DancePlan`], [`GroovePlan`]). Names come from a [`StyleRegistry`](crate::choreo::style::StyleRegistry);
//! files named by a master script come through a [`SourceProvider`]. Nothing here panics on
//! any input; every problem is a located diagnostic. The language is documented in
//! `docs/script-language.md`.

mod ast;
mod diagnostic;
mod groove_plan;
mod lexer;
mod parse_dance;
mod parse_groove;
mod parse_troupe;
mod parser;
mod plan;
mod report;
mod resolve_dance;
mod resolve_groove;
mod resolve_troupe;
mod source;
mod timing;

#[cfg(test)]
mod error_tests;
#[cfg(test)]
mod fixture_tests;
#[cfg(test)]
mod fuzz_tests;

use std::collections::BTreeMap;

pub use ast::{
    AttributeBlock, Binding, CharacterDecl, DanceAst, DanceItem, GrooveAst, GrooveMapping, IntervalDecl, MappingEntry,
    MoveStmt, Spanned, TroupeAst,
};
pub use diagnostic::{Diagnostic, Severity, SourceFile, Span, suggest};
pub use groove_plan::{AttributeMapping, GrooveInterval, GrooveMove, GroovePlan, MusicAttribute, Pairing};
pub use parse_dance::parse_dance;
pub use parse_groove::parse_groove;
pub use parse_troupe::parse_troupe;
pub use plan::{
    CharacterPlan, DancePlan, PartRef, PlannedMove, Segment, SourceLocation, StartPoint, TroupePlan, TurnDirection,
    TurnSpec,
};
pub use report::{Timebase, dance_lines, dance_report, groove_report, troupe_report};
pub use resolve_dance::{DanceResolver, MAX_SUB_MOVEMENTS, REST_BEATS, ResolveOptions, UserRoutine};
pub use resolve_groove::resolve_groove;
pub use resolve_troupe::{BODY_KEYS, DEFAULT_STYLE, HIPHOP_STYLE, SETTING_KEYS, resolve_troupe};
pub use source::{FsSource, MemorySource, SourceProvider, read_sibling, sibling_candidates};
pub use timing::{
    IdleSpan, LineSpan, OFF_GRID_BEATS, PlacedSegment, StartGrid, SyncReport, SyncRow, idle_spans, line_spans,
    place_segments, sync_report,
};

use crate::choreo::style::StyleCatalog;

/// A resolved script with everything said about it. `value` is the best the resolver could
/// make: statements with errors are left out of it.
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved<T> {
    /// The resolved plan ([`TroupePlan`], [`DancePlan`] or [`GroovePlan`]).
    pub value: T,
    /// Errors and warnings of every file involved, ordered by file and position.
    pub diagnostics: Vec<Diagnostic>,
    /// Path → text of every file read, to render the diagnostics with.
    pub sources: BTreeMap<String, String>,
}

impl<T> Resolved<T> {
    /// Any diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }

    /// The value when there are no errors (warnings allowed), else the diagnostics.
    pub fn into_result(self) -> Result<T, Vec<Diagnostic>> {
        if self.has_errors() { Err(self.diagnostics) } else { Ok(self.value) }
    }

    /// Every diagnostic rendered with its source line and caret.
    pub fn render_diagnostics(&self) -> String {
        self.diagnostics
            .iter()
            .map(|d| d.render(self.sources.get(&d.file).map_or("", String::as_str)))
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// Parses and resolves one sequence script on its own (no user routines).
pub fn resolve_dance(file: &str, text: &str, style: &StyleCatalog, options: ResolveOptions) -> Resolved<DancePlan> {
    let mut resolver = DanceResolver::new(style, None, Vec::new(), options);
    let value = resolver.resolve(file, text);
    let mut diagnostics = resolver.diagnostics;
    diagnostics.sort_by(|a, b| (&a.file, a.line, a.column).cmp(&(&b.file, b.line, b.column)));
    Resolved { value, diagnostics, sources: BTreeMap::from([(file.to_string(), text.to_string())]) }
}
