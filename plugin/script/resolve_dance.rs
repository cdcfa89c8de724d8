//! From a parsed sequence script to a [`DancePlan`]: names looked up in the style catalog and
//! the user routines, routines expanded, repeats unrolled, every move placed in beats.
//!
//! Timing (SPEC §5.2, §6): a primitive takes the beats its catalog entry gives (1/2 for every
//! Celtic one); a routine takes the length of its body; a user routine the length of its file.
//! `^` is a rest of 1/8 beat: before the name it delays the start of the moves that begin with
//! the performance, after it ends those that end with it earlier; the slot is unchanged. A
//! bracketed sub-movement starts with each performance of the previous main movement and takes
//! no time of its own.

use std::collections::{BTreeMap, HashMap};
use std::rc::Rc;

use super::ast::{DanceAst, DanceItem, MoveStmt};
use super::diagnostic::{Diagnostic, Severity, SourceFile, suggest};
use super::parse_dance::parse_dance;
use super::plan::{DancePlan, PartRef, PlannedMove, Segment, SourceLocation, StartPoint, TurnDirection, TurnSpec};
use crate::choreo::style::{CatalogEntry, PartRule, Primitive, Routine, StyleCatalog, StyleRegistry};

/// One rest (`^`) in beats.
pub const REST_BEATS: f64 = 0.125;
/// The thesis's limit on sub-movements per main movement; more is warned about.
pub const MAX_SUB_MOVEMENTS: usize = 20;

/// Limits that keep resolution bounded on any input.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResolveOptions {
    /// Most moves one resolution may produce (all characters and routines together).
    pub max_moves: usize,
}

impl Default for ResolveOptions {
    fn default() -> Self {
        Self { max_moves: 1_000_000 }
    }
}

/// A user routine declared under MAPPING: its name and the file it was read from.
#[derive(Clone, Debug, PartialEq)]
pub struct UserRoutine {
    /// Upper-case routine name.
    pub name: String,
    /// The path the file was read from.
    pub path: String,
    /// The file's text, in the sequence-script grammar (a `START` in it is ignored with a warning).
    pub text: String,
}

/// Moves placed relative to the start of one performance, and its length.
#[derive(Clone, Debug, Default)]
struct Block {
    moves: Vec<PlannedMove>,
    length: f64,
}

impl Block {
    /// Every time in it `factor` times as long (a `HALFTIME` segment: 2).
    fn stretch(&mut self, factor: f64) {
        for m in &mut self.moves {
            for t in [&mut m.slot_start, &mut m.slot_end, &mut m.start, &mut m.end] {
                *t *= factor;
            }
        }
        self.length *= factor;
    }
}

/// A routine's expansion: one performance and what follows the last of a run.
#[derive(Debug, Default)]
struct RoutineBlocks {
    body: Block,
    after_last: Block,
}

/// Resolves sequence scripts against one style and one set of user routines; expanded routines
/// are cached, so several characters sharing routines pay for them once.
pub struct DanceResolver<'a> {
    style: &'a StyleCatalog,
    registry: Option<&'a StyleRegistry>,
    user_routines: BTreeMap<String, UserRoutine>,
    cache: HashMap<String, Rc<RoutineBlocks>>,
    /// Routines being expanded, outermost first (for cycle reports).
    expanding: Vec<String>,
    moves_left: usize,
    /// Set once the move limit was hit, so it is reported once.
    over_limit: bool,
    /// Errors and warnings of every script resolved so far, in the order found (not sorted).
    pub diagnostics: Vec<Diagnostic>,
}

/// Is `a` the same time as `b` (slot boundaries are sums of catalog lengths)?
fn same_time(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-9
}

/// The body part a `.dance` move names, in a style's vocabulary.
fn part_ref(style: &StyleCatalog, name: &str) -> Option<PartRef> {
    let upper = name.to_ascii_uppercase();
    match upper.as_str() {
        "LEFTLEG" => Some(PartRef::LeftLeg),
        "RIGHTLEG" => Some(PartRef::RightLeg),
        "FRONT" | "FRONTLEG" => Some(PartRef::FrontLeg),
        "BACK" | "BACKLEG" => Some(PartRef::BackLeg),
        _ if style.body_parts.is_empty() => Some(PartRef::Control(name.to_string())),
        _ => style.body_part(name).map(|p| PartRef::Control(p.to_string())),
    }
}

impl<'a> DanceResolver<'a> {
    /// A resolver for `style`. `registry`, when given, lets "unknown move" name the style that
    /// has it. `user_routines` are the MAPPING routines of the master script.
    pub fn new(
        style: &'a StyleCatalog,
        registry: Option<&'a StyleRegistry>,
        user_routines: impl IntoIterator<Item = UserRoutine>,
        options: ResolveOptions,
    ) -> Self {
        Self {
            style,
            registry,
            user_routines: user_routines.into_iter().map(|r| (r.name.to_ascii_uppercase(), r)).collect(),
            cache: HashMap::new(),
            expanding: Vec::new(),
            moves_left: options.max_moves,
            over_limit: false,
            diagnostics: Vec::new(),
        }
    }

    /// Parses and resolves one sequence script.
    pub fn resolve(&mut self, file: &str, text: &str) -> DancePlan {
        let (ast, diags) = parse_dance(file, text);
        self.diagnostics.extend(diags);
        self.resolve_ast(file, text, &ast)
    }

    /// Resolves a parsed sequence script (`text` is its source, for locations).
    pub fn resolve_ast(&mut self, file: &str, text: &str, ast: &DanceAst) -> DancePlan {
        let src = SourceFile::new(file, text);
        let mut segments = Vec::new();
        // The START's point, where it was written, whether it is HALFTIME, and its movements.
        type Pending<'s> = (Option<StartPoint>, Option<SourceLocation>, bool, Vec<&'s MoveStmt>);
        let mut current: Pending = (None, None, false, Vec::new());
        let mut flush = |this: &mut Self, (start, origin, half_time, stmts): Pending| {
            if start.is_none() && stmts.is_empty() {
                return;
            }
            if stmts.is_empty()
                && let Some(at) = &origin
            {
                this.diagnostics.push(Diagnostic::at(Severity::Warning, at, "START with no movements after it"));
            }
            let mut block = this.sequence(&src, &stmts, false);
            if half_time {
                block.stretch(2.0);
            }
            // A sub-movement longer than its main movement may end after the last main slot.
            let length = block.moves.iter().map(|m| m.slot_end).fold(block.length, f64::max);
            segments.push(Segment { start, moves: sorted(block.moves), length, origin });
        };
        for item in &ast.items {
            match item {
                DanceItem::Start(start) => {
                    let next =
                        (Some(start.point.value), Some(src.location(start.point.span)), start.half_time, Vec::new());
                    flush(self, std::mem::replace(&mut current, next));
                }
                DanceItem::Move(stmt) => current.3.push(stmt),
            }
        }
        flush(self, current);
        if segments.iter().all(|s| s.moves.is_empty()) && !self.diagnostics.iter().any(|d| d.file == file) {
            self.diagnostics.push(src.warning(Default::default(), "this dance has no movements"));
        }
        DancePlan { file: file.to_string(), segments }
    }

    /// Expands a list of statements one after the other into a block. Its length is the time
    /// the main movements take (sub-movements take none of their own).
    fn sequence(&mut self, src: &SourceFile, stmts: &[&MoveStmt], builtin: bool) -> Block {
        let mut out = Block::default();
        // Start times and first-move indices of each performance of the last main movement.
        let mut performances: Option<Vec<(f64, usize)>> = None;
        let mut subs = 0usize;
        for stmt in stmts {
            let at = src.location(stmt.span);
            if !stmt.sub {
                performances = None;
                subs = 0;
            }
            let Some((perf, after, repeats)) = self.performance(src, stmt, builtin) else { continue };
            if repeats == 0 {
                let what = if stmt.sub { "sub-movement" } else { "movement" };
                self.diagnostics.push(src.warning(stmt.span, format!("repeat count 0: this {what} is left out")));
                continue;
            }
            if !stmt.sub {
                if !self.take_budget(&at, repeats, perf.moves.len()) || !self.take_budget(&at, 1, after.moves.len()) {
                    continue;
                }
                let mut starts = Vec::new();
                if perf.moves.is_empty() {
                    out.length += perf.length * repeats as f64;
                } else {
                    for _ in 0..repeats {
                        starts.push((out.length, out.moves.len()));
                        place(&mut out.moves, &perf, out.length, None, &at);
                        out.length += perf.length;
                    }
                }
                place(&mut out.moves, &after, out.length, None, &at);
                out.length += after.length;
                performances = (!starts.is_empty()).then_some(starts);
                continue;
            }
            subs += 1;
            if subs == MAX_SUB_MOVEMENTS + 1 {
                let msg = format!("more than {MAX_SUB_MOVEMENTS} sub-movements for one main movement");
                self.diagnostics.push(src.warning(stmt.span, msg));
            }
            let starts: Vec<(f64, Option<usize>)> = match &performances {
                Some(starts) => starts.iter().map(|&(t, main)| (t, Some(main))).collect(),
                None => {
                    let msg = "sub-movement with no main movement before it: it starts here and takes no time";
                    self.diagnostics.push(src.warning(stmt.span, msg));
                    vec![(out.length, None)]
                }
            };
            let per_start = repeats.saturating_mul(perf.moves.len()).saturating_add(after.moves.len());
            if !self.take_budget(&at, starts.len(), per_start) {
                continue;
            }
            for (start, main) in starts {
                sub_run(&mut out.moves, &perf, &after, repeats, start, main, &at);
            }
        }
        out
    }

    /// Reserves room for `runs × per_run` moves; reports the limit once when there is none.
    fn take_budget(&mut self, at: &SourceLocation, runs: usize, per_run: usize) -> bool {
        let need = runs.saturating_mul(per_run);
        if need <= self.moves_left {
            self.moves_left -= need;
            return true;
        }
        if !self.over_limit {
            self.over_limit = true;
            let msg = "this movement expands to more moves than the limit of one resolution; it is left out";
            self.diagnostics.push(Diagnostic::at(Severity::Error, at, msg));
        }
        false
    }

    /// One performance of a statement (rests applied), what follows the last repeat, and the
    /// repeat count. `None` after an error.
    fn performance(&mut self, src: &SourceFile, stmt: &MoveStmt, builtin: bool) -> Option<(Block, Block, usize)> {
        let name = &stmt.name.value;
        let at = src.location(stmt.span);
        let mut repeats = stmt.count.as_ref().map_or(1, |c| c.value as usize);
        let (mut body, after) = if let Some(user) = self.user_routines.get(&name.to_ascii_uppercase()).cloned() {
            self.ignore_part(src, stmt, "a user routine chooses its own legs");
            let blocks = self.user_routine(&user, &at)?;
            (blocks.body.clone(), blocks.after_last.clone())
        } else {
            match self.style.lookup(name) {
                Some(CatalogEntry::Primitive(p)) => (self.primitive_block(src, stmt, p, builtin)?, Block::default()),
                Some(CatalogEntry::Routine(r)) => {
                    let blocks = self.builtin_routine(r, &at)?;
                    let mut body = blocks.body.clone();
                    if r.turn {
                        let turn = self.turn_spec(src, stmt, r)?;
                        body.moves.iter_mut().for_each(|m| m.turn = Some(turn));
                        repeats = 1;
                    } else {
                        self.ignore_part(src, stmt, "a built-in routine chooses its own legs");
                    }
                    (body, blocks.after_last.clone())
                }
                None => {
                    self.unknown_move(src, stmt);
                    return None;
                }
            }
        };
        self.apply_rests(src, stmt, &mut body);
        Some((body, after, repeats))
    }

    fn ignore_part(&mut self, src: &SourceFile, stmt: &MoveStmt, why: &str) {
        if let Some(part) = &stmt.part {
            let msg = format!("{} takes no body part ({why}): `{}` is ignored", stmt.name.value, part.value);
            self.diagnostics.push(src.warning(part.span, msg));
        }
    }

    fn unknown_move(&mut self, src: &SourceFile, stmt: &MoveStmt) {
        let name = &stmt.name.value;
        let elsewhere = self.registry.and_then(|r| r.lookup(name)).filter(|(s, _)| s.name != self.style.name);
        let d = match elsewhere {
            Some((other, entry)) => src.error(
                stmt.name.span,
                format!("{} is a {} move; this dance uses the {} style", entry.name(), other.name, self.style.name),
            ),
            None => {
                let names = self.style.script_names().chain(self.user_routines.keys().map(String::as_str));
                src.error(stmt.name.span, format!("unknown move {name}"))
                    .with_expected("a primitive or routine name")
                    .with_suggestion(suggest(name, names))
            }
        };
        self.diagnostics.push(d);
    }

    fn primitive_block(&mut self, src: &SourceFile, stmt: &MoveStmt, p: &Primitive, builtin: bool) -> Option<Block> {
        if p.internal && !builtin {
            let msg = format!("{} is part of a built-in routine and cannot be named in a script", p.name);
            self.diagnostics.push(src.error(stmt.name.span, msg));
            return None;
        }
        let written = match &stmt.part {
            Some(part) => match part_ref(self.style, &part.value) {
                Some(r) => Some(r),
                None => {
                    let names = self.style.body_parts.iter().map(String::as_str).chain(["Front", "Back"]);
                    let d = src
                        .error(part.span, format!("unknown body part {}", part.value))
                        .with_expected(format!("one of {}, Front, Back", self.style.body_parts.join(", ")))
                        .with_suggestion(suggest(&part.value, names));
                    self.diagnostics.push(d);
                    return None;
                }
            },
            None => None,
        };
        let part = match (p.parts, written) {
            (PartRule::None, Some(_)) => {
                self.ignore_part(src, stmt, "it moves the whole body");
                None
            }
            (PartRule::Foot(role), None) => Some(match role {
                crate::choreo::style::FootRole::Front => PartRef::FrontLeg,
                crate::choreo::style::FootRole::Back => PartRef::BackLeg,
            }),
            (PartRule::Required | PartRule::Control, None) => {
                let msg = format!("{} needs a body part (`{}: RightLeg`); it has none", p.name, stmt.name.value);
                self.diagnostics.push(src.warning(stmt.name.span, msg));
                None
            }
            (_, written) => written,
        };
        let at = src.location(stmt.span);
        let mv = PlannedMove {
            name: p.name.clone(),
            part,
            slot_start: 0.0,
            slot_end: p.beats,
            start: 0.0,
            end: p.beats,
            turn: None,
            main: 0,
            origin: vec![at],
        };
        Some(Block { moves: vec![mv], length: p.beats })
    }

    fn turn_spec(&mut self, src: &SourceFile, stmt: &MoveStmt, r: &Routine) -> Option<TurnSpec> {
        let direction = match stmt.part.as_ref().map(|p| (p, p.value.to_ascii_uppercase())) {
            Some((_, d)) if d == "LEFT" => TurnDirection::Left,
            Some((_, d)) if d == "RIGHT" => TurnDirection::Right,
            other => {
                let span = other.as_ref().map_or(stmt.name.span, |(p, _)| p.span);
                let written = other.as_ref().map(|(p, _)| p.value.as_str());
                let d = src
                    .error(span, format!("{} needs a direction: `{}: Left 1` or `{}: Right 2`", r.name, r.name, r.name))
                    .with_expected("Left or Right")
                    .with_suggestion(written.and_then(|w| suggest(w, ["Left", "Right"])));
                self.diagnostics.push(d);
                return None;
            }
        };
        let quarters = stmt.count.as_ref().map_or(1, |c| c.value);
        if quarters == 0 {
            self.diagnostics.push(src.warning(stmt.span, format!("{} of 0 quarter turns does not turn", r.name)));
        }
        Some(TurnSpec { direction, quarters })
    }

    /// Rests before delay the moves that start with the performance; rests after end those that
    /// end with it earlier. A move left with no time gets a warning.
    fn apply_rests(&mut self, src: &SourceFile, stmt: &MoveStmt, block: &mut Block) {
        if stmt.rests_before == 0 && stmt.rests_after == 0 {
            return;
        }
        let before = f64::from(stmt.rests_before) * REST_BEATS;
        let after = f64::from(stmt.rests_after) * REST_BEATS;
        let mut squeezed = false;
        for m in &mut block.moves {
            if same_time(m.slot_start, 0.0) {
                m.start += before;
            }
            if same_time(m.slot_end, block.length) {
                m.end -= after;
            }
            if m.start > m.end {
                squeezed = true;
                m.start = m.start.min(m.slot_end);
                m.end = m.start;
            }
        }
        if squeezed {
            self.diagnostics.push(src.warning(stmt.span, "the rests leave no time for the movement"));
        }
    }

    fn cycle_error(&mut self, name: &str, at: &SourceLocation) {
        let start = self.expanding.iter().position(|n| n == name).unwrap_or(0);
        let mut chain: Vec<&str> = self.expanding[start..].iter().map(String::as_str).collect();
        chain.push(name);
        let msg = format!("routine {name} uses itself: {}", chain.join(" → "));
        self.diagnostics.push(Diagnostic::at(Severity::Error, at, msg));
    }

    fn builtin_routine(&mut self, r: &Routine, at: &SourceLocation) -> Option<Rc<RoutineBlocks>> {
        let key = format!("{}/{}", self.style.name, r.name);
        if let Some(b) = self.cache.get(&key) {
            return Some(b.clone());
        }
        if self.expanding.contains(&r.name) {
            self.cycle_error(&r.name, at);
            return None;
        }
        self.expanding.push(r.name.clone());
        let body = self.routine_text(&key, &r.body, true);
        let after_last = self.routine_text(&format!("{key}/after_last"), &r.after_last, true);
        self.expanding.pop();
        let blocks = Rc::new(RoutineBlocks { body, after_last });
        self.cache.insert(key, blocks.clone());
        Some(blocks)
    }

    fn user_routine(&mut self, user: &UserRoutine, at: &SourceLocation) -> Option<Rc<RoutineBlocks>> {
        let key = format!("user/{}", user.name);
        if let Some(b) = self.cache.get(&key) {
            return Some(b.clone());
        }
        if self.expanding.contains(&user.name) {
            self.cycle_error(&user.name, at);
            return None;
        }
        self.expanding.push(user.name.clone());
        let body = self.routine_text(&user.path, &user.text, false);
        self.expanding.pop();
        let blocks = Rc::new(RoutineBlocks { body, after_last: Block::default() });
        self.cache.insert(key, blocks.clone());
        Some(blocks)
    }

    /// A routine file or catalog body: a list of movements, no START.
    fn routine_text(&mut self, file: &str, text: &str, builtin: bool) -> Block {
        let (ast, diags) = parse_dance(file, text);
        self.diagnostics.extend(diags);
        let src = SourceFile::new(file, text);
        let mut stmts = Vec::new();
        for item in &ast.items {
            match item {
                DanceItem::Start(start) => {
                    let msg = "START has no meaning in a routine and is ignored";
                    self.diagnostics.push(src.warning(start.point.span, msg));
                }
                DanceItem::Move(m) => stmts.push(m),
            }
        }
        self.sequence(&src, &stmts, builtin)
    }
}

/// Copies `block` into `out` starting at `offset`. Main indices are shifted to their new
/// place, or all set to `main` (the moves of a sub-movement belong to the enclosing main
/// movement). `outer` is prepended to each move's origin.
fn place(out: &mut Vec<PlannedMove>, block: &Block, offset: f64, main: Option<usize>, outer: &SourceLocation) {
    let base = out.len();
    out.extend(block.moves.iter().map(|m| {
        let mut origin = Vec::with_capacity(m.origin.len() + 1);
        origin.push(outer.clone());
        origin.extend(m.origin.iter().cloned());
        // A primitive's own location is the statement itself: keep it once.
        if origin.len() == 2 && origin[0] == origin[1] {
            origin.pop();
        }
        PlannedMove {
            slot_start: m.slot_start + offset,
            slot_end: m.slot_end + offset,
            start: m.start + offset,
            end: m.end + offset,
            main: main.unwrap_or(m.main + base),
            origin,
            ..m.clone()
        }
    }));
}

/// A sub-movement: `repeats` performances back to back from `start`, then its `after` block,
/// all belonging to main move `main`.
fn sub_run(
    out: &mut Vec<PlannedMove>,
    perf: &Block,
    after: &Block,
    repeats: usize,
    start: f64,
    main: Option<usize>,
    at: &SourceLocation,
) {
    let mut t = start;
    if !perf.moves.is_empty() {
        for _ in 0..repeats {
            place(out, perf, t, main, at);
            t += perf.length;
        }
    } else {
        t += perf.length * repeats as f64;
    }
    place(out, after, t, main, at);
}

/// Moves in time order of their slots (stable), with main indices following the moves.
fn sorted(moves: Vec<PlannedMove>) -> Vec<PlannedMove> {
    let mut order: Vec<usize> = (0..moves.len()).collect();
    order.sort_by(|&a, &b| moves[a].slot_start.total_cmp(&moves[b].slot_start));
    let mut new_index = vec![0; moves.len()];
    for (new, &old) in order.iter().enumerate() {
        new_index[old] = new;
    }
    let mut slots: Vec<Option<PlannedMove>> = moves.into_iter().map(Some).collect();
    order
        .iter()
        .filter_map(|&old| slots[old].take())
        .map(|mut m| {
            m.main = new_index.get(m.main).copied().unwrap_or(0);
            m
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(text: &str) -> DancePlan {
        let celtic = StyleCatalog::celtic();
        let mut r = DanceResolver::new(&celtic, None, Vec::new(), ResolveOptions::default());
        let plan = r.resolve("t.dance", text);
        assert!(r.diagnostics.is_empty(), "{:?}", r.diagnostics);
        plan
    }

    fn timeline(plan: &DancePlan) -> Vec<(&str, f64, f64, usize)> {
        plan.segments[0].moves.iter().map(|m| (m.name.as_str(), m.start, m.end, m.main)).collect()
    }

    #[test]
    fn a_sub_movement_goes_with_each_performance_of_its_main_movement() {
        let p = plan("STEPFORWARD 2;\n(^HOP);\nWAIT;");
        assert_eq!(
            timeline(&p),
            vec![
                ("STEPFORWARD", 0.0, 0.5, 0),
                ("HOP", 0.125, 0.5, 0),
                ("STEPFORWARD", 0.5, 1.0, 2),
                ("HOP", 0.625, 1.0, 2),
                ("WAIT", 1.0, 1.5, 4),
            ]
        );
        assert_eq!(p.segments[0].length, 1.5);
        assert_eq!(p.segments[0].moves[0].part, Some(PartRef::BackLeg), "STEPFORWARD goes to the back foot");
    }

    #[test]
    fn rests_on_a_routine_touch_its_first_and_last_moves() {
        let p = plan("^JUMPBACK^;");
        assert_eq!(
            timeline(&p),
            vec![("LIFTLEG", 0.125, 0.5, 0), ("DROPLEGBEHIND", 0.5, 0.875, 1), ("HOPFORWARD", 0.5, 0.875, 1)]
        );
        let origins: Vec<usize> = p.segments[0].moves.iter().map(|m| m.origin.len()).collect();
        assert_eq!(origins, vec![2, 2, 2], "the script line, then the routine's body");
        assert_eq!(p.segments[0].moves[0].origin[1].file, "celtic/JUMPBACK");
    }

    #[test]
    fn a_sub_movement_longer_than_its_main_overhangs_without_taking_time() {
        let p = plan("LIFTLEG: LeftLeg;\n(HOP 3);\nWAIT;");
        let wait = p.segments[0].moves.iter().find(|m| m.name == "WAIT").expect("WAIT");
        assert_eq!(wait.slot_start, 0.5);
        assert_eq!(p.segments[0].length, 1.5, "the segment lasts to the last hop");
    }

    #[test]
    fn segments_start_where_their_start_says() {
        let p = plan("HOP;\nSTART 25\nTURN: Right 2;");
        assert_eq!(p.segments.len(), 2);
        assert_eq!((p.segments[0].start, p.segments[1].start), (None, Some(StartPoint::Frame(25))));
        assert_eq!(p.segments[1].origin.as_ref().map(|o| o.line), Some(2));
        let turn = TurnSpec { direction: TurnDirection::Right, quarters: 2 };
        assert!(p.segments[1].moves.iter().all(|m| m.turn == Some(turn)));
    }

    #[test]
    fn a_halftime_segment_takes_two_song_beats_for_each_of_its_beats() {
        let written = plan("START BAR 1\n^HOP; (^SHORTHOP); STAMP: LeftLeg^;\nSTART BAR 2\nHOP;");
        let slow = plan("START BAR 1 HALFTIME\n^HOP; (^SHORTHOP); STAMP: LeftLeg^;\nSTART BAR 2\nHOP;");
        assert_eq!(slow.segments[0].length, 2.0 * written.segments[0].length);
        for (a, b) in written.segments[0].moves.iter().zip(&slow.segments[0].moves) {
            let times = |m: &PlannedMove| [m.slot_start, m.slot_end, m.start, m.end];
            assert_eq!(times(a).map(|t| 2.0 * t), times(b), "{} (rests stretch too)", a.name);
        }
        assert_eq!(slow.segments[1], written.segments[1], "only the segment its START marks");
    }

    #[test]
    fn user_routines_come_before_builtins_of_the_same_name() {
        let celtic = StyleCatalog::celtic();
        let user = UserRoutine { name: "CUT".into(), path: "cut.dance".into(), text: "HOP; HOP; HOP;".into() };
        let mut r = DanceResolver::new(&celtic, None, [user], ResolveOptions::default());
        let plan = r.resolve("t.dance", "CUT 2;");
        assert_eq!(plan.segments[0].length, 3.0);
        assert!(plan.segments[0].moves.iter().all(|m| m.name == "HOP"));
    }
}
