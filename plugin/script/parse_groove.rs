//! Parser of hip-hop mapping scripts (`.groove`, thesis §4.2, SPEC §5.3).

use super::ast::{AttributeBlock, Binding, GrooveAst, GrooveMapping, IntervalDecl, Spanned};
use super::diagnostic::{Diagnostic, suggest};
use super::lexer::TokenKind;
use super::parser::Parser;
use crate::choreo::style::StyleCatalog;

/// The four musical attributes a groove maps moves to.
pub const ATTRIBUTES: [&str; 4] = ["STRONG_BEAT", "WEAK_BEAT", "LOUD_DYNAMICS", "SOFT_DYNAMICS"];
/// The interval settings that follow the mappings.
pub const SETTINGS: [&str; 3] = ["DRUM_NAME", "DRUM_TYPE", "UPDOWNTYPE"];

/// Parses a mapping script. `style` tells which names are moves and which moves take a scene
/// object, so that after a comma `DRUM: arm, drum` reads `drum` as the object and
/// `TAP: foot, TAP: other` reads a second mapping. Never panics.
pub fn parse_groove(file: &str, text: &str, style: &StyleCatalog) -> (GrooveAst, Vec<Diagnostic>) {
    let mut p = Parser::new(file, text);
    let mut intervals: Vec<IntervalDecl> = Vec::new();
    loop {
        let t = p.peek();
        let word = p.text(t).to_ascii_uppercase();
        match t.kind {
            TokenKind::End => break,
            TokenKind::Semicolon => {
                p.next();
            }
            TokenKind::Word if word == "START" => {
                p.next();
                if let Some(start) = p.start_point(t.span) {
                    intervals.push(IntervalDecl { start, blocks: Vec::new(), settings: Vec::new() });
                }
            }
            TokenKind::Word if ATTRIBUTES.contains(&word.as_str()) || SETTINGS.contains(&word.as_str()) => {
                let Some(interval) = intervals.last_mut() else {
                    p.error_expected(t, "START and a frame number before the first mapping");
                    p.next();
                    p.recover();
                    continue;
                };
                p.next();
                let keyword = Spanned::new(word.clone(), t.span);
                if SETTINGS.contains(&word.as_str()) {
                    if let Some(value) = p.scene_name(&format!("a value after {word}")) {
                        interval.settings.push(Binding { key: keyword, value });
                    }
                } else {
                    interval.blocks.push(attribute_block(&mut p, keyword, style));
                }
            }
            _ => {
                let all = ATTRIBUTES.iter().chain(SETTINGS.iter()).copied().chain(["START"]);
                let suggestion = (t.kind == TokenKind::Word).then(|| suggest(p.text(t), all)).flatten();
                p.error_expected(
                    t,
                    "START, an attribute (STRONG_BEAT, WEAK_BEAT, LOUD_DYNAMICS, SOFT_DYNAMICS) or a drum setting",
                );
                if let Some(d) = p.diagnostics.last_mut() {
                    d.suggestion = suggestion;
                }
                p.next();
                p.recover();
            }
        }
    }
    (GrooveAst { intervals }, p.diagnostics)
}

/// `[RANDOM] MOVE: part [, object] {, MOVE: part [, object]} ;`
fn attribute_block(p: &mut Parser, attribute: Spanned<String>, style: &StyleCatalog) -> AttributeBlock {
    let random = p.at_keyword("RANDOM").then(|| p.next().span);
    let mut mappings: Vec<GrooveMapping> = Vec::new();
    loop {
        let Some(name) = p.expect(TokenKind::Word, "a move name such as HEADBOB") else {
            p.recover();
            break;
        };
        let name = Spanned::new(p.text(name).to_string(), name.span);
        if p.expect(TokenKind::Colon, "`:` and the body part after the move").is_none() {
            p.recover();
            break;
        }
        let Some(part) = p.scene_name("the scene name of a body part") else {
            p.recover();
            break;
        };
        let mut mapping = GrooveMapping { name, part, object: None };
        let next = p.peek();
        match next.kind {
            TokenKind::Semicolon => {
                p.next();
                mappings.push(mapping);
                break;
            }
            TokenKind::Comma => {
                p.next();
                if reads_object(p, &mapping, style) {
                    mapping.object = p.scene_name("a scene object");
                    mappings.push(mapping);
                    match p.peek().kind {
                        TokenKind::Comma => {
                            p.next();
                        }
                        TokenKind::Semicolon => {
                            p.next();
                            break;
                        }
                        _ => {
                            let next = p.peek();
                            p.missing_semicolon(next);
                            break;
                        }
                    }
                } else {
                    mappings.push(mapping);
                }
            }
            _ => {
                mappings.push(mapping);
                p.missing_semicolon(next);
                break;
            }
        }
    }
    AttributeBlock { attribute, random, mappings }
}

/// After `MOVE: part,` — is the next name the move's scene object or the next mapping?
/// `word:` of a known move is a mapping; anything else is the object of a move that takes one.
fn reads_object(p: &Parser, mapping: &GrooveMapping, style: &StyleCatalog) -> bool {
    let t = p.peek();
    let mapping_follows = t.kind == TokenKind::Word && p.lexer.peek2().kind == TokenKind::Colon;
    let takes_object = style.primitive(&mapping.name.value).is_some_and(|m| m.object);
    if mapping_follows && style.primitive(p.text(t)).is_some() {
        return false;
    }
    takes_object || !mapping_follows
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_figure_4_2() {
        let src = "START 1200 STRONG_BEAT DRUM: RightArmCtrl, DRUM: LeftArmCtrl; WEAK_BEAT RANDOM TAP: LeftFootCtrl, TAP: RightFootCtrl; DRUM_NAME drum DRUM_TYPE alternate\n\
                   START 1660 STRONG_BEAT THROW: LeftArmCtrl, leftDrumStickGroup; WEAK_BEAT THROW: RightArmCtrl, rightDrumStickGroup; LOUD_DYNAMICS TWIST: LeftGround; SOFT_DYNAMICS TWIST: RightGround;";
        let (ast, diags) = parse_groove("f.groove", src, &StyleCatalog::hiphop());
        assert!(diags.is_empty(), "{diags:?}");
        assert_eq!(ast.intervals.len(), 2);
        let first = &ast.intervals[0];
        assert_eq!(first.blocks[0].mappings.len(), 2);
        assert!(first.blocks[1].random.is_some());
        assert_eq!(first.settings.len(), 2);
        let throw = &ast.intervals[1].blocks[0].mappings[0];
        assert_eq!(throw.object.as_ref().map(|o| o.value.as_str()), Some("leftDrumStickGroup"));
        assert_eq!(ast.intervals[1].blocks.len(), 4);
    }
}
