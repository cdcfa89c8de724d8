//! From a parsed mapping script to a [`GroovePlan`]: move names looked up in the hip-hop style,
//! objects checked, the one-use-per-body-part rule enforced, intervals given their ends.

use std::collections::{BTreeMap, HashMap};

use super::Resolved;
use super::ast::{AttributeBlock, IntervalDecl};
use super::diagnostic::{Diagnostic, SourceFile, suggest};
use super::groove_plan::{AttributeMapping, GrooveInterval, GrooveMove, GroovePlan, MusicAttribute, Pairing};
use super::parse_groove::parse_groove;
use super::plan::{SourceLocation, StartPoint};
use crate::choreo::style::StyleCatalog;

/// Parses and resolves a mapping script against `style` (normally [`StyleCatalog::hiphop`]).
pub fn resolve_groove(file: &str, text: &str, style: &StyleCatalog) -> Resolved<GroovePlan> {
    let (ast, mut diagnostics) = parse_groove(file, text, style);
    let src = SourceFile::new(file, text);
    let mut intervals: Vec<GrooveInterval> = Vec::new();
    for decl in &ast.intervals {
        let interval = interval(&src, decl, style, &mut diagnostics);
        if let Some(prev) = intervals.last_mut() {
            // Frames, beats and bars compare only among themselves; the compiler orders mixed
            // ones on the song's beat map.
            let order = match (interval.start, prev.start) {
                (StartPoint::Frame(a), StartPoint::Frame(b))
                | (StartPoint::Beat(a), StartPoint::Beat(b))
                | (StartPoint::Bar(a), StartPoint::Bar(b)) => Some(a.cmp(&b)),
                _ => None,
            };
            if order.is_some_and(|o| o.is_le()) {
                let msg = format!(
                    "{} is not after the previous {}: the earlier interval gets no time",
                    interval.start, prev.start
                );
                diagnostics.push(src.warning(decl.start.span, msg));
            }
            prev.end = Some(interval.start);
        }
        intervals.push(interval);
    }
    let sources = BTreeMap::from([(file.to_string(), text.to_string())]);
    Resolved { value: GroovePlan { file: file.to_string(), intervals }, diagnostics, sources }
}

fn pairing(
    src: &SourceFile,
    key: &str,
    value: &super::ast::Spanned<String>,
    out: &mut Vec<Diagnostic>,
) -> Option<Pairing> {
    match value.value.to_ascii_lowercase().as_str() {
        "same" => Some(Pairing::Same),
        "alternate" => Some(Pairing::Alternate),
        _ => {
            let d = src
                .error(value.span, format!("{key} must be same or alternate, not `{}`", value.value))
                .with_expected("same or alternate")
                .with_suggestion(suggest(&value.value, ["same", "alternate"]));
            out.push(d);
            None
        }
    }
}

fn interval(src: &SourceFile, decl: &IntervalDecl, style: &StyleCatalog, out: &mut Vec<Diagnostic>) -> GrooveInterval {
    let mut result = GrooveInterval {
        start: decl.start.value,
        end: None,
        mappings: Vec::new(),
        drum_name: None,
        drum_type: None,
        updown_type: None,
        origin: src.location(decl.start.span),
    };
    for setting in &decl.settings {
        let key = setting.key.value.as_str();
        let already = match key {
            "DRUM_NAME" => result.drum_name.replace(setting.value.value.clone()).is_some(),
            "DRUM_TYPE" => pairing(src, key, &setting.value, out).and_then(|p| result.drum_type.replace(p)).is_some(),
            _ => pairing(src, key, &setting.value, out).and_then(|p| result.updown_type.replace(p)).is_some(),
        };
        if already {
            out.push(
                src.warning(setting.key.span, format!("{key} is given twice in this interval; the last one counts")),
            );
        }
    }
    // Which part already moves under which attribute in this interval, and where.
    let mut used: HashMap<(MusicAttribute, String), SourceLocation> = HashMap::new();
    for block in &decl.blocks {
        if let Some(mapping) = attribute_mapping(src, block, style, &result, &mut used, out) {
            result.mappings.push(mapping);
        }
    }
    result
}

fn attribute_mapping(
    src: &SourceFile,
    block: &AttributeBlock,
    style: &StyleCatalog,
    interval: &GrooveInterval,
    used: &mut HashMap<(MusicAttribute, String), SourceLocation>,
    out: &mut Vec<Diagnostic>,
) -> Option<AttributeMapping> {
    let attribute = MusicAttribute::from_keyword(&block.attribute.value)?;
    let mut moves = Vec::new();
    for m in &block.mappings {
        let Some(prim) = style.primitive(&m.name.value).filter(|p| !p.internal) else {
            let d = src
                .error(m.name.span, format!("unknown move {}", m.name.value))
                .with_expected("a hip-hop move")
                .with_suggestion(suggest(&m.name.value, style.script_names()));
            out.push(d);
            continue;
        };
        let at = src.location(m.name.span.to(m.part.span));
        if let Some(first) = used.get(&(attribute, m.part.value.clone())) {
            let msg = format!(
                "{} already moves under {} in this interval (line {}): a body part may be used once per attribute",
                m.part.value,
                attribute.keyword(),
                first.line
            );
            out.push(src.error(m.part.span, msg));
            continue;
        }
        used.insert((attribute, m.part.value.clone()), at.clone());
        let object = match (&m.object, prim.object) {
            (Some(o), true) => Some(o.value.clone()),
            (Some(o), false) => {
                out.push(src.warning(o.span, format!("{} takes no scene object: `{}` is ignored", prim.name, o.value)));
                None
            }
            (None, true) if prim.name == "DRUM" && interval.drum_name.is_some() => interval.drum_name.clone(),
            (None, true) => {
                let msg =
                    format!("{} needs a scene object: `{}: {}, objectName`", prim.name, m.name.value, m.part.value);
                let msg = if prim.name == "DRUM" { format!("{msg} or DRUM_NAME in the interval") } else { msg };
                out.push(src.error(m.part.span, msg).with_expected("`,` and the object's scene name"));
                continue;
            }
            (None, false) => None,
        };
        moves.push(GrooveMove {
            name: prim.name.clone(),
            part: m.part.value.clone(),
            object,
            beats: prim.beats,
            origin: at,
        });
    }
    Some(AttributeMapping {
        attribute,
        random: block.random.is_some(),
        moves,
        origin: src.location(block.attribute.span),
    })
}
