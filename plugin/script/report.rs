//! The checker's text report: per character each line's start and end in beats (and seconds
//! when the tempo is known), the totals, and a sync report across characters. Used by the
//! `check` example; pure text, so it is tested here.

use std::fmt::Write;

use super::Diagnostic;
use super::groove_plan::GroovePlan;
use super::plan::{DancePlan, TroupePlan};
use super::timing::{LineSpan, line_spans, place_segments, sync_report};

/// How frames, beats and seconds relate for a report.
pub struct Timebase<'a> {
    /// Animation frames per second of `START f` (frame 1 = time 0).
    pub fps: f64,
    /// Seconds → beats (a beat map's `beat_at`, or `seconds × bpm / 60`).
    pub beat_at: &'a dyn Fn(f64) -> f64,
    /// Beats → seconds, when the tempo is known; reports then show seconds too.
    pub seconds_at: Option<&'a dyn Fn(f64) -> f64>,
}

impl Timebase<'_> {
    /// The beat at which frame `frame` falls.
    pub fn frame_beat(&self, frame: u32) -> f64 {
        let fps = if self.fps.is_finite() && self.fps > 0.0 { self.fps } else { 24.0 };
        (self.beat_at)(f64::from(frame.saturating_sub(1)) / fps)
    }

    fn columns(&self, start: f64, end: f64) -> String {
        match self.seconds_at {
            Some(at) => format!("{start:>11.3}{end:>11.3}{:>11.3}{:>11.3}", at(start), at(end)),
            None => format!("{start:>11.3}{end:>11.3}"),
        }
    }

    fn beat_and_seconds(&self, beat: f64) -> String {
        match self.seconds_at {
            Some(at) => format!("beat {beat:.3}, {:.3} s", at(beat)),
            None => format!("beat {beat:.3}"),
        }
    }
}

/// A dance's lines on the beat axis, shifted by `offset` beats, and the START cut warnings.
pub fn dance_lines(plan: &DancePlan, offset: f64, time: &Timebase) -> (Vec<LineSpan>, Vec<Diagnostic>) {
    let (placed, warnings) = place_segments(plan, &|f| time.frame_beat(f));
    let mut spans = line_spans(plan, &placed);
    for s in &mut spans {
        s.start += offset;
        s.end += offset;
    }
    (spans, warnings)
}

fn write_lines(out: &mut String, title: &str, spans: &[LineSpan], time: &Timebase) {
    let _ = writeln!(out, "{title}");
    let seconds = if time.seconds_at.is_some() { format!("{:>11}{:>11}", "start s", "end s") } else { String::new() };
    let _ = writeln!(out, "  {:>5}{:>11}{:>11}{seconds}", "line", "start", "end");
    for s in spans {
        let _ = writeln!(out, "  {:>5}{}", s.line, time.columns(s.start, s.end));
    }
    let total = spans.iter().map(|s| s.end).fold(0.0, f64::max);
    match time.seconds_at {
        Some(at) => _ = writeln!(out, "  total {total:.3} beats, {:.3} s", at(total)),
        None => _ = writeln!(out, "  total {total:.3} beats"),
    }
}

/// The report for one sequence script.
pub fn dance_report(plan: &DancePlan, time: &Timebase) -> (String, Vec<Diagnostic>) {
    let (spans, warnings) = dance_lines(plan, 0.0, time);
    let mut out = String::new();
    write_lines(&mut out, &plan.file, &spans, time);
    (out, warnings)
}

/// The report for a master script: every character's lines and the sync report.
pub fn troupe_report(plan: &TroupePlan, time: &Timebase) -> (String, Vec<Diagnostic>) {
    let mut out = String::new();
    let mut all_warnings: Vec<Diagnostic> = Vec::new();
    let mut dancers = Vec::new();
    for c in &plan.characters {
        let (spans, warnings) = dance_lines(&c.dance, c.offset_beats, time);
        for w in warnings {
            if !all_warnings.contains(&w) {
                all_warnings.push(w);
            }
        }
        let mut title = format!("CHARACTER {} ({}, style {}", c.id, c.dance.file, c.style);
        if c.offset_beats != 0.0 {
            let _ = write!(title, ", offset {} beats", c.offset_beats);
        }
        title.push(')');
        write_lines(&mut out, &title, &spans, time);
        out.push('\n');
        dancers.push(spans);
    }
    if plan.characters.len() > 1 {
        write_sync(&mut out, plan, &dancers);
    }
    (out, all_warnings)
}

fn write_sync(out: &mut String, plan: &TroupePlan, dancers: &[Vec<LineSpan>]) {
    let report = sync_report(dancers);
    let names: Vec<String> = plan.characters.iter().map(|c| format!("CHARACTER {}", c.id)).collect();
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
        let start = time.beat_and_seconds(time.frame_beat(i.start_frame));
        let end = i.end_frame.map_or("the end of the song".to_string(), |f| {
            format!("frame {f} ({})", time.beat_and_seconds(time.frame_beat(f)))
        });
        let _ = writeln!(out, "  START {} ({start}) to {end}", i.start_frame);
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
        let beat_at = |s: f64| s * 2.0;
        let seconds_at = |b: f64| b / 2.0;
        let time = Timebase { fps: 24.0, beat_at: &beat_at, seconds_at: Some(&seconds_at) };
        let (text, warnings) = troupe_report(&plan.value, &time);
        assert!(warnings.is_empty());
        assert!(text.contains("CHARACTER 2 (b.dance, style celtic, offset 1 beats)"), "{text}");
        assert!(text.contains("total 3.500 beats, 1.750 s"), "{text}");
        assert!(text.contains("      3      1.500      3.500      0.750      1.750\n"), "{text}");
        assert!(text.contains("CHARACTER 1 runs ahead of CHARACTER 2 by 1.000 beats"), "{text}");
        assert!(text.contains("totals (beats): CHARACTER 1 3.500, CHARACTER 2 4.000"), "{text}");
    }
}
