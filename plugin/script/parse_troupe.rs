//! Parser of master scripts (`.troupe`, thesis §5.2.1 and §5.2.3, SPEC §5.1).

use super::ast::{Binding, CharacterDecl, MappingEntry, Spanned, TroupeAst};
use super::diagnostic::{Diagnostic, Span};
use super::lexer::TokenKind;
use super::parser::Parser;

/// Parses a master script: `CHARACTER n KEY: value, …;` declarations and `MAPPING …;` lists,
/// in any order. Values are scene or file names and may contain `:`. Never panics.
pub fn parse_troupe(file: &str, text: &str) -> (TroupeAst, Vec<Diagnostic>) {
    let mut p = Parser::new(file, text);
    let mut ast = TroupeAst::default();
    loop {
        let t = p.peek();
        match t.kind {
            TokenKind::End => break,
            TokenKind::Semicolon => {
                p.next();
            }
            TokenKind::Word if p.at_keyword("CHARACTER") => {
                p.next();
                let Some(id) = p.number("a character number after CHARACTER") else {
                    p.recover();
                    continue;
                };
                let span = t.span.to(id.span);
                let mut bindings = Vec::new();
                list(&mut p, |p| {
                    let key = p.expect(TokenKind::Word, "a body part or setting such as LEFTLEG")?;
                    p.expect(TokenKind::Colon, "`:` after the body part")?;
                    let value = p.scene_name("a scene name or setting value")?;
                    bindings.push(Binding { key: Spanned::new(p.text(key).to_string(), key.span), value });
                    Some(())
                });
                ast.characters.push(CharacterDecl { id, bindings, span });
            }
            TokenKind::Word if p.at_keyword("MAPPING") => {
                p.next();
                list(&mut p, |p| {
                    let entry = if p.at_keyword("CHARACTER") {
                        p.next();
                        let id = p.number("a character number")?;
                        p.expect(TokenKind::Colon, "`:` after the character number")?;
                        MappingEntry::Character { id, file: p.scene_name("the name of the character's dance file")? }
                    } else {
                        let name = p.expect(TokenKind::Word, "CHARACTER n or a routine name")?;
                        p.expect(TokenKind::Colon, "`:` after the routine name")?;
                        let name = Spanned::new(p.text(name).to_string(), name.span);
                        MappingEntry::Routine { name, file: p.scene_name("the name of the routine's file")? }
                    };
                    ast.mappings.push(entry);
                    Some(())
                });
            }
            _ => {
                p.error_expected(t, "CHARACTER or MAPPING");
                p.next();
                p.recover();
            }
        }
    }
    (ast, p.diagnostics)
}

/// `item {, item} ;` where `item` reports its own errors and returns `None` on one (then the rest
/// of the list is skipped). An empty list (`;` straight away) is allowed.
fn list(p: &mut Parser, mut item: impl FnMut(&mut Parser) -> Option<()>) {
    if p.peek().kind == TokenKind::Semicolon {
        p.next();
        return;
    }
    loop {
        if item(p).is_none() {
            p.recover();
            return;
        }
        let next = p.peek();
        match next.kind {
            TokenKind::Comma => {
                p.next();
            }
            TokenKind::Semicolon => {
                p.next();
                return;
            }
            TokenKind::Word if p.lexer.peek2().kind == TokenKind::Colon && !p.at_keyword("MAPPING") => {
                let at = Span::new(p.prev_end, p.prev_end);
                let d = p.file.error(at, "missing `,` between two entries").with_expected("`,`");
                p.diagnostics.push(d);
            }
            _ => {
                p.missing_semicolon(next);
                return;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_characters_and_mapping() {
        let src = "CHARACTER 1 LEFTLEG: EXPORT_June22:LeftLegCtrl, RIGHTLEG: RightLegCtrl,\n\
                   UPPERBODY: upperBodyGroup, LOCATOR: Locator, DYNAMICS: on;\n\
                   CHARACTER 2 LEFTLEG: l2, DYNAMICS: off;\n\
                   MAPPING CHARACTER 1: warriorsLeft_1, CHARACTER 2: warriorsRight_1,\n  DUALCUT: dualCut;";
        let (ast, diags) = parse_troupe("f.troupe", src);
        assert!(diags.is_empty(), "{diags:?}");
        assert_eq!(ast.characters.len(), 2);
        assert_eq!(ast.characters[0].bindings[0].value.value, "EXPORT_June22:LeftLegCtrl");
        assert_eq!(ast.characters[0].bindings[4].key.value, "DYNAMICS");
        assert_eq!(ast.mappings.len(), 3);
        assert!(matches!(&ast.mappings[2], MappingEntry::Routine { name, file }
            if name.value == "DUALCUT" && file.value == "dualCut"));
    }

    #[test]
    fn a_missing_comma_is_reported_and_the_list_goes_on() {
        let (ast, diags) = parse_troupe("f.troupe", "CHARACTER 1 LEFTLEG: a\n RIGHTLEG: b;");
        assert_eq!(ast.characters[0].bindings.len(), 2);
        assert_eq!(diags.len(), 1);
        assert_eq!(
            (diags[0].line, diags[0].column, diags[0].message.as_str()),
            (1, 23, "missing `,` between two entries")
        );
    }
}
