//! Parser of sequence scripts (`.dance`) and user routine files (thesis §5.2.2, SPEC §5.2).

use super::ast::{DanceAst, DanceItem, MoveStmt, Spanned, StartStmt};
use super::diagnostic::Diagnostic;
use super::lexer::TokenKind;
use super::parser::Parser;

/// Parses a sequence script. Every statement with an error is reported and left out; the rest
/// is kept, so one run reports all the errors of a file. Never panics.
pub fn parse_dance(file: &str, text: &str) -> (DanceAst, Vec<Diagnostic>) {
    let mut p = Parser::new(file, text);
    let mut items = Vec::new();
    loop {
        let t = p.peek();
        match t.kind {
            TokenKind::End => break,
            TokenKind::Semicolon => {
                p.next();
            }
            TokenKind::Word if p.at_keyword("START") => {
                p.next();
                // On a bad number nothing more is skipped: what follows is read as usual.
                if let Some(point) = p.start_point(t.span) {
                    let half_time = p.at_keyword("HALFTIME");
                    if half_time {
                        p.next();
                    }
                    items.push(DanceItem::Start(StartStmt { point, half_time }));
                }
                if p.peek().kind == TokenKind::Semicolon {
                    p.next();
                }
            }
            TokenKind::LParen => {
                p.next();
                if let Some(stmt) = parse_move(&mut p, true, t.span.start) {
                    items.push(DanceItem::Move(stmt));
                }
            }
            TokenKind::Word | TokenKind::Caret => {
                if let Some(stmt) = parse_move(&mut p, false, t.span.start) {
                    items.push(DanceItem::Move(stmt));
                }
            }
            _ => {
                p.error_expected(t, "a move, `(` or START");
                p.next();
                p.recover();
            }
        }
    }
    (DanceAst { items }, p.diagnostics)
}

fn carets(p: &mut Parser) -> u32 {
    let mut n = 0u32;
    while p.peek().kind == TokenKind::Caret {
        p.next();
        n = n.saturating_add(1);
    }
    n
}

/// One movement up to and including its `;` (and `)` for a sub-movement). `None` after an
/// error (already reported; the statement skipped).
fn parse_move(p: &mut Parser, sub: bool, start: usize) -> Option<MoveStmt> {
    let rests_before = carets(p);
    let Some(name_tok) = p.expect(TokenKind::Word, "a move name") else {
        p.recover();
        return None;
    };
    let name = Spanned::new(p.text(name_tok).to_string(), name_tok.span);
    let mut rests_after = carets(p);
    let mut part = None;
    if p.peek().kind == TokenKind::Colon {
        p.next();
        let Some(part_tok) = p.expect(TokenKind::Word, "a body part after `:`") else {
            p.recover();
            return None;
        };
        part = Some(Spanned::new(p.text(part_tok).to_string(), part_tok.span));
        rests_after += carets(p);
    }
    let mut count = None;
    if p.peek().kind == TokenKind::Number {
        let Some(n) = p.number("a repeat count") else {
            p.recover();
            return None;
        };
        count = Some(n);
        rests_after += carets(p);
    }
    if sub && p.expect(TokenKind::RParen, "`)` to close the sub-movement").is_none() {
        p.recover();
        return None;
    }
    let end = p.prev_end;
    let next = p.peek();
    if next.kind == TokenKind::Semicolon {
        p.next();
    } else if !p.missing_semicolon(next) {
        return None;
    }
    let span = super::diagnostic::Span::new(start, end);
    Some(MoveStmt { sub, name, rests_before, rests_after, part, count, span })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::script::StartPoint;

    fn parse_ok(text: &str) -> DanceAst {
        let (ast, diags) = parse_dance("t.dance", text);
        assert!(diags.is_empty(), "{diags:?}");
        ast
    }

    fn moves(ast: &DanceAst) -> Vec<&MoveStmt> {
        ast.items
            .iter()
            .filter_map(|i| match i {
                DanceItem::Move(m) => Some(m),
                DanceItem::Start(_) => None,
            })
            .collect()
    }

    #[test]
    fn parses_the_spec_example() {
        let ast = parse_ok(
            "START 1\nWAIT 3;\nSIDESTEP 10;\nLIFTLEG: RightLeg;\n(^^HOP);\nDROPLEG: RightLeg;\nTURN: Left 4;\n^^STAMP^: LeftLeg;",
        );
        let point = Spanned::new(StartPoint::Frame(1), super::super::diagnostic::Span::new(0, 7));
        assert_eq!(ast.items[0], DanceItem::Start(StartStmt { point, half_time: false }));
        let m = moves(&ast);
        assert_eq!(m.len(), 7);
        assert_eq!((m[0].name.value.as_str(), m[0].count.as_ref().map(|c| c.value)), ("WAIT", Some(3)));
        assert!(m[3].sub && m[3].rests_before == 2);
        assert_eq!(m[5].part.as_ref().map(|p| p.value.as_str()), Some("Left"));
        assert_eq!(m[5].count.as_ref().map(|c| c.value), Some(4));
        assert_eq!((m[6].rests_before, m[6].rests_after), (2, 1));
    }

    #[test]
    fn rests_after_the_part_and_count_count_too() {
        let ast = parse_ok("STAMP: LeftLeg^ 2^^; # trailing comment\n(HOP 2);");
        let m = moves(&ast);
        assert_eq!(m[0].rests_after, 3);
        assert!(m[1].sub);
    }

    #[test]
    fn start_takes_a_frame_a_beat_or_a_bar_and_halftime() {
        let ast =
            parse_ok("START 505 HOP; start beat 41; HOP; START BAR 11 HALFTIME\nHOP; START BAR 12 halftime; HOP;");
        let starts: Vec<(StartPoint, bool)> = ast
            .items
            .iter()
            .filter_map(|i| match i {
                DanceItem::Start(s) => Some((s.point.value, s.half_time)),
                DanceItem::Move(_) => None,
            })
            .collect();
        let expected = [
            (StartPoint::Frame(505), false),
            (StartPoint::Beat(41), false),
            (StartPoint::Bar(11), true),
            (StartPoint::Bar(12), true),
        ];
        assert_eq!(starts, expected);
        let (ast, diags) = parse_dance("t.dance", "START BAR 0 HOP; START BEAT HOP;");
        assert_eq!(
            ast.items[0],
            DanceItem::Start(StartStmt {
                point: Spanned::new(StartPoint::Bar(1), super::super::diagnostic::Span::new(0, 11)),
                half_time: false
            })
        );
        assert_eq!(diags.len(), 2, "{diags:?}");
        assert!(diags[0].message == "bars count from 1: START BAR 0 is read as START BAR 1" && !diags[0].is_error());
        assert!(diags[1].is_error() && diags[1].expected.as_deref() == Some("a beat number after START BEAT"));
    }

    #[test]
    fn a_forgotten_semicolon_at_a_line_end_keeps_both_statements() {
        let (ast, diags) = parse_dance("t.dance", "HOP\nSTAMP: LeftLeg;");
        assert_eq!(moves(&ast).len(), 2);
        assert_eq!(diags.len(), 1);
        assert_eq!((diags[0].line, diags[0].column), (1, 4));
    }
}
