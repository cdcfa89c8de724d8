//! Errors and warnings about scripts, located by file, line and column, rendered with the
//! source line and a caret, with what was expected and the nearest valid name.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::plan::SourceLocation;

/// A byte range in one source text.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Span {
    /// Byte offset of the first byte.
    pub start: usize,
    /// Byte offset just past the last byte (exclusive).
    pub end: usize,
}

impl Span {
    /// The bytes `start..end`.
    pub fn new(start: usize, end: usize) -> Self {
        Self { start, end }
    }

    /// From the start of `self` to the end of `other`.
    pub fn to(self, other: Span) -> Span {
        Span::new(self.start, other.end.max(self.start))
    }
}

/// How bad it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Severity {
    /// Legal but suspicious; the script still runs.
    Warning,
    /// The script is wrong; the statement is left out.
    Error,
}

/// One located message about a script.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// The script's file name, as given to the parser or named by the master script.
    pub file: String,
    /// 1-based line.
    pub line: u32,
    /// 1-based column, in characters.
    pub column: u32,
    /// Length of the offending text in characters (at least 1).
    pub length: u32,
    /// What is wrong, in one line (`unknown move SHUFLEHOP`).
    pub message: String,
    /// What the parser expected there, if that helps (`";"`, `a move name`).
    pub expected: Option<String>,
    /// The nearest valid name, for unknown names.
    pub suggestion: Option<String>,
}

impl Diagnostic {
    /// Its severity is [`Severity::Error`].
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }

    /// The location as a plan [`SourceLocation`].
    pub fn location(&self) -> SourceLocation {
        SourceLocation { file: self.file.clone(), line: self.line, column: self.column, length: self.length }
    }

    /// A diagnostic at a plan location (used for moves found wrong after expansion).
    pub fn at(severity: Severity, at: &SourceLocation, message: impl Into<String>) -> Self {
        Self {
            severity,
            file: at.file.clone(),
            line: at.line,
            column: at.column,
            length: at.length.max(1),
            message: message.into(),
            expected: None,
            suggestion: None,
        }
    }

    /// Sets what the parser expected there (shown as `= expected …`).
    pub fn with_expected(mut self, expected: impl Into<String>) -> Self {
        self.expected = Some(expected.into());
        self
    }

    /// Sets the nearest valid name (shown as `= help: did you mean …?`); `None` clears it.
    pub fn with_suggestion(mut self, suggestion: Option<String>) -> Self {
        self.suggestion = suggestion;
        self
    }

    /// The report a person reads: a header, the source line with a caret under the offending
    /// text, what was expected and the suggestion. `source` is the text of [`Diagnostic::file`]
    /// (if it is not at hand, pass `""` and the line is left out).
    pub fn render(&self, source: &str) -> String {
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        let mut out = format!("{kind}: {}\n", self.message);
        let number = self.line.to_string();
        let pad = " ".repeat(number.len());
        out += &format!("{pad}--> {}:{}:{}\n", self.file, self.line, self.column);
        if let Some(text) = source.lines().nth(self.line.saturating_sub(1) as usize) {
            let shown: String = text.chars().map(|c| if c == '\t' { ' ' } else { c }).collect();
            let width = shown.chars().count() as u32;
            let col = self.column.clamp(1, width + 1);
            let len = self.length.clamp(1, (width + 1 - col).max(1));
            out += &format!("{pad} |\n{number} | {shown}\n");
            out += &format!("{pad} | {}{}\n", " ".repeat(col as usize - 1), "^".repeat(len as usize));
        }
        if let Some(expected) = &self.expected {
            out += &format!("{pad} = expected {expected}\n");
        }
        if let Some(suggestion) = &self.suggestion {
            out += &format!("{pad} = help: did you mean {suggestion}?\n");
        }
        out
    }
}

/// One line: `file:line:column: error: message — did you mean X?`.
impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let kind = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{}:{}:{}: {kind}: {}", self.file, self.line, self.column, self.message)?;
        if let Some(expected) = &self.expected {
            write!(f, " (expected {expected})")?;
        }
        if let Some(suggestion) = &self.suggestion {
            write!(f, " — did you mean {suggestion}?")?;
        }
        Ok(())
    }
}

/// Turns byte spans of one file into line/column diagnostics.
#[derive(Clone, Debug)]
pub struct SourceFile<'a> {
    /// The file name the diagnostics carry.
    pub name: &'a str,
    /// The whole text of the file.
    pub text: &'a str,
    line_starts: Vec<usize>,
}

impl<'a> SourceFile<'a> {
    /// Indexes the line starts of `text`, named `name`.
    pub fn new(name: &'a str, text: &'a str) -> Self {
        let line_starts = std::iter::once(0).chain(text.match_indices('\n').map(|(i, _)| i + 1)).collect();
        Self { name, text, line_starts }
    }

    /// The location of a span: 1-based line and column (in characters), length in characters.
    pub fn location(&self, span: Span) -> SourceLocation {
        let start = span.start.min(self.text.len());
        let end = span.end.clamp(start, self.text.len());
        let line = self.line_starts.partition_point(|&s| s <= start);
        let line_start = self.line_starts[line - 1];
        let column = self.text.get(line_start..start).map_or(0, |s| s.chars().count()) + 1;
        let length = self.text.get(start..end).map_or(0, |s| s.chars().count()).max(1);
        SourceLocation { file: self.name.to_string(), line: line as u32, column: column as u32, length: length as u32 }
    }

    /// An error at `span`.
    pub fn error(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic::at(Severity::Error, &self.location(span), message)
    }

    /// A warning at `span`.
    pub fn warning(&self, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic::at(Severity::Warning, &self.location(span), message)
    }

    /// The text of a span.
    pub fn slice(&self, span: Span) -> &'a str {
        self.text.get(span.start..span.end).unwrap_or("")
    }
}

/// The candidate closest to `wanted` (case-insensitive), if it is close enough to be a likely
/// typo: Jaro-Winkler similarity ≥ 0.8, which favours a shared beginning (`SHUFLEHOP` →
/// `SHUFFLEHOPBACK`).
pub fn suggest<'c>(wanted: &str, candidates: impl IntoIterator<Item = &'c str>) -> Option<String> {
    let wanted = wanted.to_ascii_uppercase();
    candidates
        .into_iter()
        .map(|c| (strsim::jaro_winkler(&wanted, &c.to_ascii_uppercase()), c))
        .filter(|(score, _)| *score >= 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, c)| c.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn locations_count_lines_and_characters() {
        let f = SourceFile::new("a.dance", "START 1\nWAIT 3;\n  ÉHOP;");
        let at = f.location(Span::new(18, 23));
        assert_eq!((at.line, at.column, at.length), (3, 3, 4));
        assert_eq!(f.location(Span::new(0, 0)).length, 1);
        assert_eq!(f.location(Span::new(999, 1000)).line, 3);
    }

    #[test]
    fn render_shows_the_line_and_a_caret() {
        let src = "START 1\nSHUFLEHOP 2;\n";
        let f = SourceFile::new("show.dance", src);
        let d = f
            .error(Span::new(8, 17), "unknown move SHUFLEHOP")
            .with_expected("a primitive or routine name")
            .with_suggestion(Some("SHUFFLEHOPBACK".into()));
        let text = d.render(src);
        assert!(text.contains("--> show.dance:2:1"));
        assert!(text.contains("2 | SHUFLEHOP 2;\n  | ^^^^^^^^^\n"), "{text}");
        assert!(text.contains("did you mean SHUFFLEHOPBACK?"));
        assert_eq!(d.to_string().lines().count(), 1);
    }

    #[test]
    fn suggestions_favour_shared_prefixes() {
        let names = ["SHUFFLEHOPBACK", "SHORTHOP", "HOP", "STAMP"];
        assert_eq!(suggest("SHUFLEHOP", names).as_deref(), Some("SHUFFLEHOPBACK"));
        assert_eq!(suggest("stmap", names).as_deref(), Some("STAMP"));
        assert_eq!(suggest("XYZZY", names), None);
    }
}
