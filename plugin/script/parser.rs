//! What the three parsers share: a token cursor that collects diagnostics.

use std::cell::Cell;

use super::ast::Spanned;
use super::diagnostic::{Diagnostic, SourceFile, Span};
use super::lexer::{Lexer, Token, TokenKind};
use super::plan::StartPoint;

/// Largest number a script may write (frames, repeats, quarter turns).
pub const MAX_NUMBER: u32 = 1_000_000_000;

pub struct Parser<'a> {
    /// Positioned before [`Parser::peek`]'s token: consuming goes through the parser, which keeps
    /// the lookahead in step.
    pub lexer: Lexer<'a>,
    /// The next token, once looked at (each token is lexed once).
    peeked: Cell<Option<Token>>,
    pub file: SourceFile<'a>,
    pub diagnostics: Vec<Diagnostic>,
    /// End of the last token consumed.
    pub prev_end: usize,
}

/// How a token reads in "expected X, found Y".
pub fn describe(kind: TokenKind, text: &str) -> String {
    match kind {
        TokenKind::End => "the end of the file".to_string(),
        TokenKind::Word | TokenKind::Number => format!("`{text}`"),
        TokenKind::Unexpected => format!("the character `{text}`"),
        _ => format!("`{text}`"),
    }
}

impl<'a> Parser<'a> {
    pub fn new(file_name: &'a str, text: &'a str) -> Self {
        Self {
            lexer: Lexer::new(text),
            file: SourceFile::new(file_name, text),
            diagnostics: Vec::new(),
            prev_end: 0,
            peeked: Cell::new(None),
        }
    }

    pub fn peek(&self) -> Token {
        if let Some(t) = self.peeked.get() {
            return t;
        }
        let t = self.lexer.peek();
        self.peeked.set(Some(t));
        t
    }

    pub fn next(&mut self) -> Token {
        let t = match self.peeked.take() {
            Some(t) => {
                self.lexer.seek(t.span.end);
                t
            }
            None => self.lexer.next_token(),
        };
        self.prev_end = t.span.end;
        t
    }

    pub fn text(&self, token: Token) -> &'a str {
        self.file.slice(token.span)
    }

    /// The next token is this keyword (case-insensitive).
    pub fn at_keyword(&self, keyword: &str) -> bool {
        let t = self.peek();
        t.kind == TokenKind::Word && self.text(t).eq_ignore_ascii_case(keyword)
    }

    /// Consumes a token of `kind`, or reports "expected …" at the next token (not consumed).
    pub fn expect(&mut self, kind: TokenKind, what: &str) -> Option<Token> {
        let t = self.peek();
        if t.kind == kind {
            return Some(self.next());
        }
        self.error_expected(t, what);
        None
    }

    /// Reports that `what` was expected where `found` is.
    pub fn error_expected(&mut self, found: Token, what: &str) {
        let message = format!("expected {what}, found {}", describe(found.kind, self.text(found)));
        let d = self.file.error(found.span, message).with_expected(what);
        self.diagnostics.push(d);
    }

    /// A whole number from a `Number` token, reporting fractions and numbers that are too large.
    pub fn number(&mut self, what: &str) -> Option<Spanned<u32>> {
        let t = self.expect(TokenKind::Number, what)?;
        let text = self.text(t);
        match text.parse::<u64>() {
            Ok(n) if n <= u64::from(MAX_NUMBER) => Some(Spanned::new(n as u32, t.span)),
            _ if text.bytes().all(|b| b.is_ascii_digit()) => {
                let d = self.file.error(t.span, format!("{text} is too large (at most {MAX_NUMBER})"));
                self.diagnostics.push(d);
                None
            }
            _ => {
                let d = self.file.error(t.span, format!("expected a whole number, found `{text}`")).with_expected(what);
                self.diagnostics.push(d);
                None
            }
        }
    }

    /// What follows `START` (already consumed, at `start`): a frame number, `BEAT n` or
    /// `BAR n`. Frames, beats and bars count from 1: a 0 is read as 1, with a warning.
    pub fn start_point(&mut self, start: Span) -> Option<Spanned<StartPoint>> {
        let unit = ["BEAT", "BAR"].into_iter().find(|k| self.at_keyword(k));
        if unit.is_some() {
            self.next();
        }
        let what = match unit {
            Some("BEAT") => "a beat number after START BEAT",
            Some(_) => "a bar number after START BAR",
            None => "a frame number, BEAT or BAR after START",
        };
        let n = self.number(what)?;
        let span = start.to(n.span);
        if n.value == 0 {
            let (counted, written) = match unit {
                Some("BEAT") => ("beats", "START BEAT"),
                Some(_) => ("bars", "START BAR"),
                None => ("frames", "START"),
            };
            let d = self.file.warning(span, format!("{counted} count from 1: {written} 0 is read as {written} 1"));
            self.diagnostics.push(d);
        }
        let n = n.value.max(1);
        let point = match unit {
            Some("BEAT") => StartPoint::Beat(n),
            Some(_) => StartPoint::Bar(n),
            None => StartPoint::Frame(n),
        };
        Some(Spanned::new(point, span))
    }

    /// A scene name (may contain `:`), or "expected …".
    pub fn scene_name(&mut self, what: &str) -> Option<Spanned<String>> {
        self.peeked.set(None);
        match self.lexer.scene_name() {
            Some(span) => {
                self.prev_end = span.end;
                Some(Spanned::new(self.file.slice(span).to_string(), span))
            }
            None => {
                let t = self.peek();
                self.error_expected(t, what);
                None
            }
        }
    }

    /// A missing `;` before `next`: reports it just after the previous token. When `next` is on a
    /// later line the statement is kept (a forgotten `;` at a line end) and `true` is returned;
    /// otherwise the rest of the statement is skipped.
    pub fn missing_semicolon(&mut self, next: Token) -> bool {
        let gap = self.file.text.get(self.prev_end..next.span.start).unwrap_or("");
        if next.kind != TokenKind::End && gap.contains('\n') {
            let at = Span::new(self.prev_end, self.prev_end);
            let d = self.file.error(at, "missing `;` at the end of the statement").with_expected("`;`");
            self.diagnostics.push(d);
            true
        } else {
            self.error_expected(next, "`;`");
            if next.kind != TokenKind::End {
                self.recover();
            }
            next.kind == TokenKind::End
        }
    }

    /// Skips to just past the next `;` after an error.
    pub fn recover(&mut self) {
        self.peeked.set(None);
        self.lexer.skip_past_semicolon();
    }
}
