//! From a master script to a [`TroupePlan`]: characters with their controls and settings, each
//! with its sequence script read (relative to the master script) and resolved.

use std::collections::{BTreeMap, HashMap, HashSet};

use super::Resolved;
use super::ast::{CharacterDecl, MappingEntry, Spanned};
use super::diagnostic::{Diagnostic, SourceFile, suggest};
use super::groove_plan::GroovePlan;
use super::parse_troupe::parse_troupe;
use super::plan::{CharacterPlan, DancePlan, TroupePlan};
use super::resolve_dance::{DanceResolver, ResolveOptions, UserRoutine};
use super::resolve_groove::resolve_groove;
use super::source::{SourceProvider, read_sibling, sibling_candidates};
use crate::choreo::style::StyleRegistry;

/// Body-part keys of a character declaration (thesis §5.2.1 plus the built-in rig's other
/// controls). Other keys are kept as controls with a warning.
pub const BODY_KEYS: [&str; 11] = [
    "LEFTLEG",
    "RIGHTLEG",
    "UPPERBODY",
    "LOCATOR",
    "LEFTARM",
    "RIGHTARM",
    "HEAD",
    "LEFTEAR",
    "RIGHTEAR",
    "LEFTFOOT",
    "RIGHTFOOT",
];
/// Setting keys of a character declaration: `DYNAMICS: on|off`, and the extensions
/// `STYLE: name`, `OFFSET: beats` and `MIRROR: on|off`.
pub const SETTING_KEYS: [&str; 4] = ["DYNAMICS", "STYLE", "OFFSET", "MIRROR"];
/// The style a character dances when it names none.
pub const DEFAULT_STYLE: &str = "celtic";
/// The style whose characters dance a mapping script (`.groove`) instead of a sequence.
pub const HIPHOP_STYLE: &str = "hiphop";

/// Whether a file a master script maps is a hip-hop mapping script.
fn is_mapping(path: &str) -> bool {
    path.ends_with(".groove")
}

/// Parses and resolves a master script. Files it names are read through `provider`, relative
/// to `file` (`NAME.dance`, then `NAME.txt`, then `NAME.groove`, then `NAME`); a character of
/// the hip-hop style may map a `.groove` mapping script. Every file read is in
/// [`Resolved::sources`], for rendering diagnostics.
pub fn resolve_troupe(
    file: &str,
    text: &str,
    provider: &dyn SourceProvider,
    registry: &StyleRegistry,
    options: ResolveOptions,
) -> Resolved<TroupePlan> {
    let (ast, mut diagnostics) = parse_troupe(file, text);
    let src = SourceFile::new(file, text);
    let mut sources = BTreeMap::from([(file.to_string(), text.to_string())]);

    let mut dances: HashMap<u32, Spanned<String>> = HashMap::new();
    let mut routines: BTreeMap<String, UserRoutine> = BTreeMap::new();
    let declared: HashSet<u32> = ast.characters.iter().map(|c| c.id.value).collect();
    for entry in &ast.mappings {
        match entry {
            MappingEntry::Character { id, file: dance } => {
                if !declared.contains(&id.value) {
                    diagnostics.push(
                        src.error(id.span, format!("MAPPING names CHARACTER {}, which is not declared", id.value)),
                    );
                } else if dances.insert(id.value, dance.clone()).is_some() {
                    diagnostics.push(src.error(dance.span, format!("CHARACTER {} is mapped twice", id.value)));
                }
            }
            MappingEntry::Routine { name, file: routine_file } => {
                let key = name.value.to_ascii_uppercase();
                if routines.contains_key(&key) {
                    diagnostics.push(src.error(name.span, format!("routine {key} is mapped twice")));
                    continue;
                }
                match read_sibling(provider, file, &routine_file.value) {
                    Some((path, _)) if is_mapping(&path) => diagnostics.push(src.error(
                        routine_file.span,
                        format!("{path} is a mapping script: a routine is a sequence script (.dance or .txt)"),
                    )),
                    Some((path, body)) => {
                        sources.insert(path.clone(), body.clone());
                        routines.insert(key.clone(), UserRoutine { name: key, path, text: body });
                    }
                    None => diagnostics.push(missing_file(&src, file, routine_file, "routine")),
                }
            }
        }
    }

    let mut resolvers: HashMap<String, DanceResolver> = HashMap::new();
    let mut resolved: HashMap<(String, String), DancePlan> = HashMap::new();
    let mut grooves: HashMap<String, GroovePlan> = HashMap::new();
    let mut characters = Vec::new();
    let mut seen = HashSet::new();
    for decl in &ast.characters {
        if !seen.insert(decl.id.value) {
            diagnostics.push(src.error(decl.id.span, format!("CHARACTER {} is declared twice", decl.id.value)));
            continue;
        }
        let Some(mut character) = character_settings(&src, decl, registry, &mut diagnostics) else { continue };
        let Some(dance_name) = dances.get(&decl.id.value) else {
            let msg = format!(
                "CHARACTER {} has no dance: add `CHARACTER {}: file` under MAPPING",
                decl.id.value, decl.id.value
            );
            diagnostics.push(src.error(decl.span, msg));
            continue;
        };
        let Some((path, body)) = read_sibling(provider, file, &dance_name.value) else {
            diagnostics.push(missing_file(&src, file, dance_name, "dance"));
            continue;
        };
        if is_mapping(&path) {
            let hiphop = registry.get(HIPHOP_STYLE).filter(|_| character.style == HIPHOP_STYLE);
            let Some(style) = hiphop else {
                let msg = format!(
                    "{path} is a hip-hop mapping script: give CHARACTER {} `STYLE: {HIPHOP_STYLE}` to dance it",
                    decl.id.value
                );
                diagnostics.push(src.error(dance_name.span, msg));
                continue;
            };
            let groove = grooves.entry(path.clone()).or_insert_with(|| {
                let r = resolve_groove(&path, &body, style);
                diagnostics.extend(r.diagnostics);
                sources.insert(path.clone(), body);
                r.value
            });
            character.dance.file = path;
            character.groove = Some(groove.clone());
            characters.push(character);
            continue;
        }
        let key = (path.clone(), character.style.clone());
        if !resolved.contains_key(&key) {
            let Some(style) = registry.get(&character.style) else { continue };
            let resolver = resolvers
                .entry(character.style.clone())
                .or_insert_with(|| DanceResolver::new(style, Some(registry), routines.values().cloned(), options));
            let plan = resolver.resolve(&path, &body);
            sources.insert(path.clone(), body);
            resolved.insert(key.clone(), plan);
        }
        character.dance = resolved[&key].clone();
        characters.push(character);
    }
    if ast.characters.is_empty() && !diagnostics.iter().any(|d| d.file == file) {
        diagnostics.push(src.warning(Default::default(), "this master script declares no CHARACTER"));
    }
    for resolver in resolvers.into_values() {
        diagnostics.extend(resolver.diagnostics);
    }
    diagnostics.sort_by(|a, b| (&a.file, a.line, a.column).cmp(&(&b.file, b.line, b.column)));
    diagnostics.dedup();
    Resolved { value: TroupePlan { characters }, diagnostics, sources }
}

fn missing_file(src: &SourceFile, referrer: &str, name: &Spanned<String>, what: &str) -> Diagnostic {
    let tried = sibling_candidates(referrer, &name.value).join(", ");
    src.error(name.span, format!("cannot find the {what} file {} (tried {tried})", name.value))
}

/// Controls and settings of one character; its dance is filled in later.
fn character_settings(
    src: &SourceFile,
    decl: &CharacterDecl,
    registry: &StyleRegistry,
    diagnostics: &mut Vec<Diagnostic>,
) -> Option<CharacterPlan> {
    let mut plan = CharacterPlan {
        id: decl.id.value,
        controls: Vec::new(),
        dynamics: true,
        style: DEFAULT_STYLE.to_string(),
        offset_beats: 0.0,
        mirror: false,
        dance: DancePlan { file: String::new(), segments: Vec::new() },
        groove: None,
    };
    let mut keys = HashSet::new();
    let mut ok = true;
    for b in &decl.bindings {
        let key = b.key.value.to_ascii_uppercase();
        if !keys.insert(key.clone()) {
            diagnostics.push(src.error(b.key.span, format!("{key} is given twice for CHARACTER {}", decl.id.value)));
            continue;
        }
        let value = &b.value.value;
        match key.as_str() {
            "DYNAMICS" | "MIRROR" => match value.to_ascii_lowercase().as_str() {
                on @ ("on" | "off") => {
                    let flag = if key == "DYNAMICS" { &mut plan.dynamics } else { &mut plan.mirror };
                    *flag = on == "on";
                }
                _ => diagnostics.push(
                    src.error(b.value.span, format!("{key} must be on or off, not `{value}`"))
                        .with_expected("on or off")
                        .with_suggestion(suggest(value, ["on", "off"])),
                ),
            },
            "STYLE" => match registry.get(value) {
                Some(style) => plan.style = style.name.clone(),
                None => {
                    ok = false;
                    let names = registry.styles().iter().map(|s| s.name.as_str());
                    diagnostics.push(
                        src.error(b.value.span, format!("unknown style {value}"))
                            .with_expected(
                                registry.styles().iter().map(|s| s.name.as_str()).collect::<Vec<_>>().join(", "),
                            )
                            .with_suggestion(suggest(value, names)),
                    );
                }
            },
            "OFFSET" => match value.parse::<f64>() {
                Ok(beats) if beats.is_finite() && beats >= 0.0 => plan.offset_beats = beats,
                _ => diagnostics.push(
                    src.error(b.value.span, format!("OFFSET must be a number of beats ≥ 0, not `{value}`"))
                        .with_expected("a number of beats such as 4 or 1.5"),
                ),
            },
            _ => {
                if !BODY_KEYS.contains(&key.as_str()) {
                    let msg = format!("unknown body part {key}: kept as a control name");
                    let all = BODY_KEYS.iter().chain(SETTING_KEYS.iter()).copied();
                    diagnostics.push(src.warning(b.key.span, msg).with_suggestion(suggest(&key, all)));
                }
                plan.controls.push((key, value.clone()));
            }
        }
    }
    if plan.style == DEFAULT_STYLE && registry.get(DEFAULT_STYLE).is_none() {
        diagnostics.push(src.error(decl.span, format!("the default style {DEFAULT_STYLE} is not registered")));
        ok = false;
    }
    ok.then_some(plan)
}
