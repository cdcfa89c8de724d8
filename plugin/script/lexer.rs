//! Tokens of the three script languages. Whitespace separates tokens and is otherwise
//! ignored; `#` starts a comment that runs to the end of the line (an extension).
//!
//! Scene names may contain `:` (Maya namespaces), so a parser that expects a scene name asks
//! for [`Lexer::scene_name`], which reads up to the next separator instead of the next token.

use super::diagnostic::Span;

/// What kind of token.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TokenKind {
    /// A name or keyword: letters, digits, `_`, `.`, `-`, `/`, starting with a letter or `_`.
    Word,
    /// Digits, optionally with one decimal point (`2.5`).
    Number,
    Colon,
    Comma,
    Semicolon,
    LParen,
    RParen,
    Caret,
    /// A character no script uses.
    Unexpected,
    /// The end of the text.
    End,
}

/// One token: its kind and where it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Token {
    pub kind: TokenKind,
    pub span: Span,
}

/// A cursor over the source text producing tokens on demand.
#[derive(Clone, Debug)]
pub struct Lexer<'a> {
    source: &'a str,
    pos: usize,
}

fn is_word_start(c: char) -> bool {
    c.is_alphabetic() || c == '_'
}

fn is_word_char(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '.' | '-' | '/')
}

/// Ends a scene name: whitespace or one of the separators.
fn ends_scene_name(c: char) -> bool {
    c.is_whitespace() || matches!(c, ',' | ';' | '(' | ')' | '#' | '^')
}

impl<'a> Lexer<'a> {
    pub fn new(source: &'a str) -> Self {
        Self { source, pos: 0 }
    }

    fn rest(&self) -> &'a str {
        &self.source[self.pos..]
    }

    fn skip_trivia(&mut self) {
        loop {
            let rest = self.rest();
            let trimmed = rest.trim_start();
            self.pos += rest.len() - trimmed.len();
            if trimmed.starts_with('#') {
                self.pos += trimmed.find('\n').unwrap_or(trimmed.len());
            } else {
                return;
            }
        }
    }

    /// The next token, without consuming it.
    pub fn peek(&self) -> Token {
        self.clone().next_token()
    }

    /// The token after the next one, without consuming either.
    pub fn peek2(&self) -> Token {
        let mut l = self.clone();
        l.next_token();
        l.next_token()
    }

    /// Consumes and returns the next token.
    pub fn next_token(&mut self) -> Token {
        self.skip_trivia();
        let start = self.pos;
        let mut chars = self.rest().chars();
        let Some(c) = chars.next() else {
            return Token { kind: TokenKind::End, span: Span::new(start, start) };
        };
        let kind = match c {
            ':' => TokenKind::Colon,
            ',' => TokenKind::Comma,
            ';' => TokenKind::Semicolon,
            '(' => TokenKind::LParen,
            ')' => TokenKind::RParen,
            '^' => TokenKind::Caret,
            c if c.is_ascii_digit() => {
                let digits = |s: &str| s.find(|c: char| !c.is_ascii_digit()).unwrap_or(s.len());
                let mut len = digits(self.rest());
                let after = &self.rest()[len..];
                if after.starts_with('.') && after[1..].starts_with(|c: char| c.is_ascii_digit()) {
                    len += 1 + digits(&after[1..]);
                }
                self.pos += len;
                return Token { kind: TokenKind::Number, span: Span::new(start, self.pos) };
            }
            c if is_word_start(c) => {
                let len = self.rest().find(|c: char| !is_word_char(c)).unwrap_or(self.rest().len());
                self.pos += len;
                return Token { kind: TokenKind::Word, span: Span::new(start, self.pos) };
            }
            _ => TokenKind::Unexpected,
        };
        self.pos += c.len_utf8();
        Token { kind, span: Span::new(start, self.pos) }
    }

    /// Moves to byte `pos` (the end of a token already lexed by [`Lexer::peek`]).
    pub fn seek(&mut self, pos: usize) {
        if self.source.is_char_boundary(pos) {
            self.pos = pos.min(self.source.len());
        }
    }

    /// Reads a scene name: everything up to whitespace, `,`, `;`, brackets, `#` or `^`.
    /// `None` (nothing consumed) when the next character already ends it.
    pub fn scene_name(&mut self) -> Option<Span> {
        self.skip_trivia();
        let start = self.pos;
        let len = self.rest().find(ends_scene_name).unwrap_or(self.rest().len());
        if len == 0 {
            return None;
        }
        self.pos += len;
        Some(Span::new(start, self.pos))
    }

    /// Skips past the next `;` (or to the end), for error recovery.
    pub fn skip_past_semicolon(&mut self) {
        loop {
            match self.next_token().kind {
                TokenKind::Semicolon | TokenKind::End => return,
                _ => {}
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<TokenKind> {
        let mut l = Lexer::new(src);
        let mut out = Vec::new();
        loop {
            let t = l.next_token();
            out.push(t.kind);
            if t.kind == TokenKind::End {
                return out;
            }
        }
    }

    #[test]
    fn tokens_of_a_move_line() {
        use TokenKind::*;
        assert_eq!(
            kinds("^^STAMP^: LeftLeg 2; # comment\n(HOP);"),
            vec![Caret, Caret, Word, Caret, Colon, Word, Number, Semicolon, LParen, Word, RParen, Semicolon, End]
        );
        assert_eq!(kinds("OFFSET: 2.5 3. @"), vec![Word, Colon, Number, Number, Unexpected, Unexpected, End]);
    }

    #[test]
    fn scene_names_keep_namespaces() {
        let src = "  EXPORT_June22:LeftLegCtrl, x";
        let mut l = Lexer::new(src);
        let span = l.scene_name().expect("a name");
        assert_eq!(&src[span.start..span.end], "EXPORT_June22:LeftLegCtrl");
        assert_eq!(l.next_token().kind, TokenKind::Comma);
        assert_eq!(l.scene_name().map(|s| &src[s.start..s.end]), Some("x"));
        assert_eq!(l.scene_name(), None);
    }
}
