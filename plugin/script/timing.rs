//! A dance plan on one beat axis: segments placed at their START frames (a START that comes
//! before the previous segment ends cuts that segment there), each script line's start and end,
//! and a sync report comparing several dancers line by line.

use std::collections::HashMap;

use super::diagnostic::{Diagnostic, Severity};
use super::plan::DancePlan;

/// Two beat positions closer than this are the same moment.
const SAME_BEAT: f64 = 1e-6;

/// One segment of a plan placed on the dance's beat axis.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedSegment {
    /// Where the segment begins, in beats from the start of the dance.
    pub start: f64,
    /// Where it ends: `start + length`, or earlier when the next START cuts it.
    pub end: f64,
    /// The next START came before the segment's own end.
    pub cut: bool,
}

/// Places every segment of `plan`. `frame_to_beat` turns a START frame (1 = time 0) into a beat:
/// with a beat map, `|f| map.beat_at((f - 1) as f64 / fps)`. Moves before the first START begin
/// at frame 1, like `START 1`. Warns (at the START) where a segment cuts the one before it.
pub fn place_segments(plan: &DancePlan, frame_to_beat: &dyn Fn(u32) -> f64) -> (Vec<PlacedSegment>, Vec<Diagnostic>) {
    let mut placed: Vec<PlacedSegment> = Vec::new();
    let mut diagnostics = Vec::new();
    for seg in &plan.segments {
        let start = match seg.start_frame {
            Some(frame) => frame_to_beat(frame),
            None => placed.last().map_or_else(|| frame_to_beat(1), |p| p.end),
        };
        if let Some(prev) = placed.last_mut()
            && start < prev.end - SAME_BEAT
        {
            if let Some(at) = &seg.origin {
                let msg = format!(
                    "this START begins at beat {start:.3}, before the previous segment ends at beat {:.3}: \
                     the START wins and the previous segment is cut there",
                    prev.end
                );
                diagnostics.push(Diagnostic::at(Severity::Warning, at, msg));
            }
            prev.end = start.max(prev.start);
            prev.cut = true;
        }
        placed.push(PlacedSegment { start, end: start + seg.length, cut: false });
    }
    (placed, diagnostics)
}

/// When one line of a dance script is performed.
#[derive(Clone, Debug, PartialEq)]
pub struct LineSpan {
    /// The dance file and its 1-based line.
    pub file: String,
    pub line: u32,
    /// Beats from the start of the dance (segment placement included).
    pub start: f64,
    pub end: f64,
}

/// Each line of the dance's own file that produced moves, in order, with the beats its moves
/// occupy (slot boundaries). Moves cut off by a later START are left out.
pub fn line_spans(plan: &DancePlan, placed: &[PlacedSegment]) -> Vec<LineSpan> {
    let mut spans: Vec<LineSpan> = Vec::new();
    let mut index: HashMap<(&str, u32), usize> = HashMap::new();
    for (seg, at) in plan.segments.iter().zip(placed) {
        for m in &seg.moves {
            let (start, end) = (at.start + m.slot_start, at.start + m.slot_end);
            if at.cut && start >= at.end - SAME_BEAT {
                continue;
            }
            let Some(origin) = m.origin.first() else { continue };
            match index.get(&(origin.file.as_str(), origin.line)) {
                Some(&i) => {
                    spans[i].start = spans[i].start.min(start);
                    spans[i].end = spans[i].end.max(end);
                }
                None => {
                    index.insert((origin.file.as_str(), origin.line), spans.len());
                    spans.push(LineSpan { file: origin.file.clone(), line: origin.line, start, end });
                }
            }
        }
    }
    spans.sort_by_key(|s| s.line);
    spans
}

/// The `row`-th line of each dancer, side by side, as the thesis lays out its sync figures.
#[derive(Clone, Debug, PartialEq)]
pub struct SyncRow {
    pub row: usize,
    /// Per dancer: its `row`-th line (line number and end beat), if it has that many.
    pub ends: Vec<Option<(u32, f64)>>,
    /// Every dancer has this row and all end on the same beat.
    pub in_sync: bool,
}

/// How several dancers' timings line up.
#[derive(Clone, Debug, PartialEq)]
pub struct SyncReport {
    pub rows: Vec<SyncRow>,
    /// Beats at which every dancer finishes a line together (the sync points).
    pub common_ends: Vec<f64>,
    /// Each dancer's total: the end of its last line.
    pub totals: Vec<f64>,
}

/// Compares dancers (each given by its [`line_spans`], offsets already added) row by row and
/// finds the beats where all of them finish a line at once.
pub fn sync_report(dancers: &[Vec<LineSpan>]) -> SyncReport {
    let rows = dancers.iter().map(Vec::len).max().unwrap_or(0);
    let rows = (0..rows)
        .map(|row| {
            let ends: Vec<Option<(u32, f64)>> = dancers.iter().map(|d| d.get(row).map(|s| (s.line, s.end))).collect();
            let first = ends.first().copied().flatten();
            let in_sync = ends.iter().all(|e| match (e, first) {
                (Some((_, a)), Some((_, b))) => (a - b).abs() < SAME_BEAT,
                _ => false,
            });
            SyncRow { row, ends, in_sync }
        })
        .collect();
    let sorted_ends: Vec<Vec<f64>> = dancers
        .iter()
        .map(|d| {
            let mut ends: Vec<f64> = d.iter().map(|s| s.end).collect();
            ends.sort_by(f64::total_cmp);
            ends
        })
        .collect();
    let has_end = |ends: &[f64], b: f64| {
        let i = ends.partition_point(|&e| e < b - SAME_BEAT);
        ends.get(i).is_some_and(|&e| (e - b).abs() < SAME_BEAT)
    };
    let mut common_ends: Vec<f64> = sorted_ends.first().cloned().unwrap_or_default();
    common_ends.retain(|&b| sorted_ends.iter().all(|ends| has_end(ends, b)));
    common_ends.dedup_by(|a, b| (*a - *b).abs() < SAME_BEAT);
    let totals = dancers.iter().map(|d| d.iter().map(|s| s.end).fold(0.0, f64::max)).collect();
    SyncReport { rows, common_ends, totals }
}
