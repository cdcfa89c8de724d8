//! The checker's text report: per character each line's start and end in beats (and seconds
//! when the tempo is known), the totals, the spans where a character stands still while the
//! song plays, and a sync report across characters. Used by the `check` example; pure text, so
//! it is tested here.

use std::fmt::Write;

use super::Diagnostic;
use super::diagnostic::Severity;
use super::groove_plan::GroovePlan;
use super::plan::{DancePlan, TroupePlan};
use super::timing::{IdleSpan, LineSpan, StartGrid, idle_spans, line_spans, place_segments, sync_report};

/// How frames, beats and seconds relate for a report.
pub struct Timebase<'a> {
    /// The beat map START points are placed on, and how.
    pub grid: StartGrid<'a>,
    /// The tempo is known (not assumed): reports show seconds too.
    pub seconds: bool,
    /// The map is the whole song: spans where a character stands still while it plays are
    /// reported.
    pub idle: bool,
}

impl Timebase<'_> {
    fn columns(&self, start: f64, end: f64) -> String {
        let at = |b: f64| self.grid.map.seconds_at(b);
        if self.seconds {
            format!("{start:>11.3}{end:>11.3}{:>11.3}{:>11.3}", at(start), at(end))
        } else {
            format!("{start:>11.3}{end:>11.3}")
        }
    }

    fn beat_and_seconds(&self, beat: f64) -> String {
        if self.seconds {
            format!("beat {beat:.3}, {:.3} s", self.grid.map.seconds_at(beat))
        } else {
            format!("beat {beat:.3}")
        }
    }
}

/// A dance's lines on the beat axis, shifted by `offset` beats, and the warnings about its
/// START points (cuts, frames off the beat grid, beats or bars past the song).
pub fn dance_lines(plan: &DancePlan, offset: f64, time: &Timebase) -> (Vec<LineSpan>, Vec<Diagnostic>) {
    let (placed, warnings) = place_segments(plan, &time.grid);
    let mut spans = line_spans(plan, &placed);
    for s in &mut spans {
        s.start += offset;
        s.end += offset;
    }
    (spans, warnings)
}

/// Where a dancer whose lines are `spans` stands still while the song plays (nothing where the
/// map is not the song), each with a warning for `who` located at the line before it.
fn idle(who: &str, plan: &DancePlan, spans: &[LineSpan], time: &Timebase) -> (Vec<IdleSpan>, Vec<Diagnostic>) {
    if !time.idle {
        return (Vec::new(), Vec::new());
    }
    let idle = idle_spans(spans.iter().map(|s| (s.start, s.end)), time.grid.map);
    let warnings = idle
        .iter()
        .map(|span| {
            let line = span.neighbour(spans, |s| (s.start, s.end)).map_or(1, |s| s.line);
            let at = super::plan::SourceLocation { file: plan.file.clone(), line, column: 1, length: 1 };
            Diagnostic::at(Severity::Warning, &at, format!("{who} {}", span.describe(time.grid.map)))
        })
        .collect();
    (idle, warnings)
}

fn write_lines(out: &mut String, title: &str, spans: &[LineSpan], idle: &[IdleSpan], time: &Timebase) {
    let _ = writeln!(out, "{title}");
    let seconds = if time.seconds { format!("{:>11}{:>11}", "start s", "end s") } else { String::new() };
    let _ = writeln!(out, "  {:>5}{:>11}{:>11}{seconds}", "line", "start", "end");
    for s in spans {
        let _ = writeln!(out, "  {:>5}{}", s.line, time.columns(s.start, s.end));
    }
    let total = spans.iter().map(|s| s.end).fold(0.0, f64::max);
    if time.seconds {
        let _ = writeln!(out, "  total {total:.3} beats, {:.3} s", time.grid.map.seconds_at(total));
    } else {
        let _ = writeln!(out, "  total {total:.3} beats");
    }
    for span in idle {
        let _ = writeln!(out, "  idle {}", span.describe(time.grid.map));
    }
}

/// Adds `new` to `all`, leaving out what is already there (characters sharing a dance share
/// its warnings).
fn add_new(all: &mut Vec<Diagnostic>, new: Vec<Diagnostic>) {
    for d in new {
        if !all.contains(&d) {
            all.push(d);
        }
    }
}

/// The report for one sequence script.
pub fn dance_report(plan: &DancePlan, time: &Timebase) -> (String, Vec<Diagnostic>) {
    let (spans, mut warnings) = dance_lines(plan, 0.0, time);
    let (idle, idle_warnings) = idle("the dance", plan, &spans, time);
    warnings.extend(idle_warnings);
    let mut out = String::new();
    write_lines(&mut out, &plan.file, &spans, &idle, time);
    (out, warnings)
}

/// The report for a master script: every character's lines and the sync report.
pub fn troupe_report(plan: &TroupePlan, time: &Timebase) -> (String, Vec<Diagnostic>) {
    let mut out = String::new();
    let mut all_warnings: Vec<Diagnostic> = Vec::new();
    // The sync report compares the lines of the characters dancing sequence scripts.
    let (mut ids, mut dancers): (Vec<u32>, Vec<Vec<LineSpan>>) = (Vec::new(), Vec::new());
    for c in &plan.characters {
        let mut title = format!("CHARACTER {} ({}, style {}", c.id, c.dance.file, c.style);
        if c.offset_beats != 0.0 {
            let _ = write!(title, ", offset {} beats", c.offset_beats);
        }
        if c.mirror {
            title.push_str(", mirrored");
        }
        title.push(')');
        if let Some(groove) = &c.groove {
            // A mapping script's moves fall where the music has its attributes: its intervals
            // are what the script says (where it stands still, only the compiler knows).
            let _ = writeln!(out, "{title}");
            groove_report(groove, time).lines().skip(1).for_each(|line| {
                let _ = writeln!(out, "{line}");
            });
            out.push('\n');
            continue;
        }
        let (spans, warnings) = dance_lines(&c.dance, c.offset_beats, time);
        add_new(&mut all_warnings, warnings);
        let (idle, idle_warnings) = idle(&format!("character {}", c.id), &c.dance, &spans, time);
        add_new(&mut all_warnings, idle_warnings);
        write_lines(&mut out, &title, &spans, &idle, time);
        out.push('\n');
        ids.push(c.id);
        dancers.push(spans);
    }
    if dancers.len() > 1 {
        write_sync(&mut out, &ids, &dancers);
    }
    (out, all_warnings)
}

fn write_sync(out: &mut String, ids: &[u32], dancers: &[Vec<LineSpan>]) {
    let report = sync_report(dancers);
    let names: Vec<String> = ids.iter().map(|id| format!("CHARACTER {id}")).collect();
    let _ = writeln!(out, "sync, row by row (line: end beat):");
    let _ = writeln!(out, "  row  {}", names.iter().map(|n| format!("{n:>16}")).collect::<String>());
    for row in &report.rows {
        let cells: String = row
            .ends
            .iter()
            .map(|e| e.map_or(format!("{:>16}", "-"), |(line, end)| format!("{:>16}", format!("{line}: {end:.3}"))))
            .collect();
        let verdict = if row.in_sync {
            "in sync".to_string()
        } else {
            let present: Vec<(usize, f64)> =
                row.ends.iter().enumerate().filter_map(|(i, e)| e.map(|(_, end)| (i, end))).collect();
            match (present.iter().min_by(|a, b| a.1.total_cmp(&b.1)), present.iter().max_by(|a, b| a.1.total_cmp(&b.1)))
            {
                (Some(first), Some(last)) if present.len() == row.ends.len() => {
                    format!("{} runs ahead of {} by {:.3} beats", names[first.0], names[last.0], last.1 - first.1)
                }
                _ => "not every character has this row".to_string(),
            }
        };
        let _ = writeln!(out, "  {:>3}  {cells}  {verdict}", row.row + 1);
    }
    let common: Vec<String> = report.common_ends.iter().map(|b| format!("{b:.3}")).collect();
    let _ = writeln!(out, "all characters finish a line together at beats: {}", common.join(", "));
    let totals: Vec<String> = names.iter().zip(&report.totals).map(|(n, t)| format!("{n} {t:.3}")).collect();
    let _ = writeln!(out, "totals (beats): {}", totals.join(", "));
}

/// The report for a mapping script: each interval's frames and beats and its mappings.
pub fn groove_report(plan: &GroovePlan, time: &Timebase) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{}", plan.file);
    for i in &plan.intervals {
        let start = time.beat_and_seconds(time.grid.place(i.start, None).0);
        let end = i.end.map_or("the end of the song".to_string(), |e| {
            format!("{e} ({})", time.beat_and_seconds(time.grid.place(e, None).0))
        });
        let _ = writeln!(out, "  {} ({start}) to {end}", i.start);
        for m in &i.mappings {
            let moves: Vec<String> = m
                .moves
                .iter()
                .map(|mv| match &mv.object {
                    Some(o) => format!("{}: {}, {o}", mv.name, mv.part),
                    None => format!("{}: {}", mv.name, mv.part),
                })
                .collect();
            let random = if m.random { " RANDOM" } else { "" };
            let _ = writeln!(out, "    {}{random}: {}", m.attribute.keyword(), moves.join(", "));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::{MemorySource, ResolveOptions, resolve_troupe};
    use super::*;
    use crate::choreo::style::StyleRegistry;

    #[test]
    fn troupe_report_lists_lines_totals_and_sync() {
        let files = MemorySource::new()
            .with("a.dance", "START 1\nSHUFFLEHOPBACK;\nSIDESTEP 2;")
            .with("b.dance", "START 1\nWAIT 3;\nSIDESTEP;\nHOP;");
        let text = "CHARACTER 1; CHARACTER 2 OFFSET: 1;\nMAPPING CHARACTER 1: a, CHARACTER 2: b;";
        let plan = resolve_troupe("t.troupe", text, &files, &StyleRegistry::builtin(), ResolveOptions::default());
        assert!(plan.diagnostics.is_empty(), "{:?}", plan.diagnostics);
        let map = crate::analysis::BeatMap::constant_tempo(120.0, 600.0, 0.0, 4);
        let time =
            Timebase { grid: StartGrid { map: &map, fps: 24.0, snap: true, warn: true }, seconds: true, idle: false };
        let (text, warnings) = troupe_report(&plan.value, &time);
        assert!(warnings.is_empty());
        assert!(text.contains("CHARACTER 2 (b.dance, style celtic, offset 1 beats)"), "{text}");
        assert!(text.contains("total 3.500 beats, 1.750 s"), "{text}");
        assert!(text.contains("      3      1.500      3.500      0.750      1.750\n"), "{text}");
        assert!(text.contains("CHARACTER 1 runs ahead of CHARACTER 2 by 1.000 beats"), "{text}");
        assert!(text.contains("totals (beats): CHARACTER 1 3.500, CHARACTER 2 4.000"), "{text}");
    }
}
