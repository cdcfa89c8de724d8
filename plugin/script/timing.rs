//! A dance plan on one beat axis: START points placed on the song's beat map (frames, beats
//! and bars; frames off the beat grid warned about and, by default, snapped onto it), a START
//! that comes before the previous segment ends cutting that segment there, each script line's
//! start and end, the spans where a dancer stands still while the music plays, and a sync
//! report comparing several dancers line by line.

use std::collections::HashMap;

use super::diagnostic::{Diagnostic, Severity};
use super::plan::{DancePlan, SourceLocation, StartPoint};
use crate::analysis::BeatMap;

/// Two beat positions closer than this are the same moment.
const SAME_BEAT: f64 = 1e-6;

/// A START frame further than this from a beat (in beats) is off the beat grid.
pub const OFF_GRID_BEATS: f64 = 1.0 / 16.0;

/// How START points become beats: the song's beat map and the frame rate of `START f`.
/// Beats here are the map's beat numbers ([`BeatMap::beat_at`]: 0 is the song's first beat).
#[derive(Clone, Copy, Debug)]
pub struct StartGrid<'a> {
    /// The song's beat map (or one assumed from a tempo, with `warn` off).
    pub map: &'a BeatMap,
    /// Animation frames per second of `START f` (frame 1 = time 0).
    pub fps: f64,
    /// Move each START frame onto the song's nearest beat (the thesis keeps the exact frame).
    pub snap: bool,
    /// The map is the song's own: warn about frames off its grid and beats or bars past its
    /// end. Off where the map is only an assumed tempo.
    pub warn: bool,
}

impl StartGrid<'_> {
    /// The frame rate, 24 where the one given is not a positive number.
    fn fps(&self) -> f64 {
        if self.fps.is_finite() && self.fps > 0.0 { self.fps } else { 24.0 }
    }

    /// The song time of animation frame `frame` (frame 1 is time 0).
    pub fn frame_seconds(&self, frame: u32) -> f64 {
        f64::from(frame.max(1) - 1) / self.fps()
    }

    /// The beat at which `start` falls, and a warning (located at `at`) where a frame is off
    /// the beat grid or a beat or bar is past the song's end.
    pub fn place(&self, start: StartPoint, at: Option<&SourceLocation>) -> (f64, Option<Diagnostic>) {
        let count = self.map.beats.len();
        let (beat, message) = match start {
            StartPoint::Frame(frame) => {
                let seconds = self.frame_seconds(frame);
                let beat = self.map.beat_at(seconds);
                let nearest = beat.round();
                // Only the song's own beats make the grid: a frame before the first beat (the
                // thesis's `START 1` in a song with a lead-in) or past the last is kept as it is.
                let on_a_beat = beat >= -OFF_GRID_BEATS && nearest < count as f64;
                let off = beat - nearest;
                let message = (on_a_beat && off.abs() > OFF_GRID_BEATS).then(|| {
                    let beat_seconds = self.map.seconds_at(nearest);
                    let frame_there = (beat_seconds * self.fps()).round() as i64 + 1;
                    let number = nearest as u64 + 1;
                    let side = if off > 0.0 { "after" } else { "before" };
                    let fix = if self.snap { format!("; it is moved onto beat {number}") } else { String::new() };
                    format!(
                        "{start} is {seconds:.3} s, {:.2} beats {side} beat {number} ({beat_seconds:.3} s); \
                         write START {frame_there} or START BEAT {number}{fix}",
                        off.abs()
                    )
                });
                (if self.snap && on_a_beat { nearest } else { beat }, message)
            }
            StartPoint::Beat(n) => {
                let index = f64::from(n.max(1) - 1);
                let past = index >= count as f64;
                (index, past.then(|| format!("{start} is after the song's last beat (beat {count})")))
            }
            StartPoint::Bar(n) => {
                let bars = self.map.bar_count();
                let past = n > bars;
                (
                    self.map.bar_start(n.max(1) - 1),
                    past.then(|| format!("{start} is after the song's last bar (bar {bars})")),
                )
            }
        };
        let warning = match (message, at) {
            (Some(message), Some(at)) if self.warn => Some(Diagnostic::at(Severity::Warning, at, message)),
            _ => None,
        };
        (beat, warning)
    }
}

/// One segment of a plan placed on the dance's beat axis.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedSegment {
    /// Where the segment begins, in beats of the song's beat map.
    pub start: f64,
    /// Where it ends: `start + length`, or earlier when a later START cuts it.
    pub end: f64,
    /// A later START came before the segment's own end.
    pub cut: bool,
}

/// Places every segment of `plan` on `grid`. Moves before the first START begin at frame 1,
/// like `START 1`; a segment without START follows the one before. A START before the end of
/// an earlier segment cuts that segment there (warned about at the START), and START points
/// off the grid or past the song are warned about too.
pub fn place_segments(plan: &DancePlan, grid: &StartGrid) -> (Vec<PlacedSegment>, Vec<Diagnostic>) {
    let mut placed: Vec<PlacedSegment> = Vec::new();
    let mut diagnostics = Vec::new();
    for seg in &plan.segments {
        let start = match (seg.start, placed.last()) {
            (Some(point), _) => {
                let (beat, warning) = grid.place(point, seg.origin.as_ref());
                diagnostics.extend(warning);
                beat
            }
            (None, Some(previous)) => previous.end,
            (None, None) => grid.place(StartPoint::Frame(1), None).0,
        };
        if let Some(prev) = placed.last()
            && start < prev.end - SAME_BEAT
            && let Some(at) = &seg.origin
        {
            let msg = format!(
                "this START begins at beat {start:.3}, before the previous segment ends at beat {:.3}: \
                 the START wins and the previous segment is cut there",
                prev.end
            );
            diagnostics.push(Diagnostic::at(Severity::Warning, at, msg));
        }
        // The START wins over every earlier segment: what they had not begun is cut.
        for prev in &mut placed {
            if start < prev.end - SAME_BEAT {
                prev.end = start.max(prev.start);
                prev.cut = true;
            }
        }
        placed.push(PlacedSegment { start, end: start + seg.length, cut: false });
    }
    (placed, diagnostics)
}

/// A span of the song where a dancer has no move although the music has beats.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdleSpan {
    /// From and to, in beats of the song's beat map.
    pub start: f64,
    /// Where the span ends, in beats of the song's beat map.
    pub end: f64,
}

impl IdleSpan {
    /// Of `items`, each with its span in beats, the one ending last at or before this span
    /// starts, else the first starting at or after it ends: where a warning about it is put.
    pub fn neighbour<'a, T>(&self, items: &'a [T], span_of: impl Fn(&T) -> (f64, f64)) -> Option<&'a T> {
        let before = items
            .iter()
            .filter(|item| span_of(item).1 <= self.start + SAME_BEAT)
            .max_by(|a, b| span_of(a).1.total_cmp(&span_of(b).1));
        before.or_else(|| items.iter().find(|item| span_of(item).0 >= self.end - SAME_BEAT))
    }

    /// `stands still from 35.24 s to 68.87 s (68 beats: beats 69 to 137, bars 18 to 35) while
    /// the song plays`, for a subject the caller puts first.
    pub fn describe(&self, map: &BeatMap) -> String {
        let beat_number = |b: f64| b.round() as i64 + 1;
        let bar_number = |b: f64| {
            let index = b.round().max(0.0) as usize;
            map.beats.get(index).or(map.beats.last()).map_or(1, |beat| i64::from(beat.bar) + 1)
        };
        format!(
            "stands still from {:.2} s to {:.2} s ({:.0} beats: beats {} to {}, bars {} to {}) while the song plays",
            map.seconds_at(self.start),
            map.seconds_at(self.end),
            self.end - self.start,
            beat_number(self.start),
            beat_number(self.end),
            bar_number(self.start),
            bar_number(self.end),
        )
    }
}

/// Every span longer than one bar, between the song's first and last beat, that no busy span
/// (a move's slot, in map beats; an explicit WAIT is a move) covers.
pub fn idle_spans(busy: impl IntoIterator<Item = (f64, f64)>, map: &BeatMap) -> Vec<IdleSpan> {
    let Some(last) = map.beats.len().checked_sub(1).filter(|&l| l > 0) else { return Vec::new() };
    let (first, last) = (0.0, last as f64);
    let bar = f64::from(map.beats_per_bar());
    let mut busy: Vec<(f64, f64)> = busy.into_iter().filter(|(a, b)| a.is_finite() && b.is_finite()).collect();
    busy.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut spans = Vec::new();
    let mut free_from = first;
    let mut note = |from: f64, to: f64| {
        let (from, to) = (from.max(first), to.min(last));
        if to - from > bar + SAME_BEAT {
            spans.push(IdleSpan { start: from, end: to });
        }
    };
    for (a, b) in busy {
        if a > free_from {
            note(free_from, a);
        }
        free_from = free_from.max(b);
    }
    note(free_from, last);
    spans
}

/// When one line of a dance script is performed.
#[derive(Clone, Debug, PartialEq)]
pub struct LineSpan {
    /// The dance file and its 1-based line.
    pub file: String,
    /// The 1-based line in `file`.
    pub line: u32,
    /// Beats from the start of the dance (segment placement included).
    pub start: f64,
    /// Where the line's last slot ends, in beats from the start of the dance.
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
    /// The row's index: 0 is each dancer's first line.
    pub row: usize,
    /// Per dancer: its `row`-th line (line number and end beat), if it has that many.
    pub ends: Vec<Option<(u32, f64)>>,
    /// Every dancer has this row and all end on the same beat.
    pub in_sync: bool,
}

/// How several dancers' timings line up.
#[derive(Clone, Debug, PartialEq)]
pub struct SyncReport {
    /// One row per line index, as many as the longest dance has lines.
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
