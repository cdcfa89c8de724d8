//! Writing a dance for a song nobody scripted: from a beat map and its structure to a `.troupe`
//! master script and the scripts it maps (`.dance` sequences for the Celtic style, `.groove`
//! mappings for hip-hop), in the notation a person writes, so the result can be read, edited and
//! checked like any other script. Pure: no bevy types.
//!
//! Rules it follows: every phrase of the song gets a figure pinned to its first bar
//! (`START BAR n`), so the dance covers the song from its first beat to its last and stays on
//! the grid through tempo changes; a section that repeats an earlier one (the same label)
//! repeats its figures; each bar's energy picks the tier of its moves (heel work or a head bob
//! when soft, travelling steps or a bounce when steady, jumps, turns or the whole body when
//! loud). A Celtic figure is made of [`cells`] that each leave the dancer on its spot with the
//! same foot in front, so the foot rules hold and the dancers stay in formation; a hip-hop
//! figure of [`grooves`], one a bar, each an interval of the mapping script. No piece
//! follows itself. The same seed gives the same bytes.

pub mod cells;
pub mod grooves;
#[cfg(test)]
mod tests;

use std::fmt::Write as _;
use std::sync::OnceLock;

use serde::{Deserialize, Serialize};

use cells::{CELTIC, Cell, Tier};
use grooves::{Groove, HIPHOP};

use crate::analysis::BeatMap;
use crate::analysis::structure::{PHRASE_BARS, Phrase, Section};
use crate::choreo::style::StyleRegistry;
use crate::script::{MemorySource, ResolveOptions, Resolved, TroupePlan, resolve_troupe};
use crate::synth::Noise;

/// Every piece's share of the choice on top of its Beat Align Score.
const BASE_WEIGHT: f32 = 0.05;
/// How often a bar takes a piece of a neighbouring tier, for variety.
const NEIGHBOUR_TIER: f32 = 0.1;
/// How many bars a hip-hop groove is danced for before the next one (one: the grooves follow
/// each bar's energy, which lifted the energy ρ from 0.68 to 0.77 on the development songs).
const GROOVE_BARS: usize = 1;
/// At most this share of a repeated hip-hop section's bars are drawn anew for their own energy
/// (one in eight: over 88 songs the energy ρ of E3M9, whose repeats come back much louder, rose
/// from 0.59 to 0.73, and the beats danced as the first occurrence fell from 93 % to 88 %; one
/// in five took them to 85 % and put one more song under 80 %).
const REDRAWN_SHARE: f32 = 0.125;
/// … and only bars whose energy differs from the bar they repeat by at least this (0..=1).
const REDRAW_ENERGY: f32 = 0.3;
/// No written move more than this many times in a row, from phrase to phrase too (`HOP 2;` after
/// a cell that ends with a hop would make three).
const MAX_RUN: usize = 4;
/// From this tempo (beats per minute) a Celtic phrase quieter than [`HALF_TIME_BELOW_ENERGY`] is
/// danced half-time (`START BAR n HALFTIME`): a move a beat instead of two, as a step dancer does
/// to a fast reel. Two moves a beat crowd together there, and their accents fall between the
/// beats.
const HALF_TIME_FROM_BPM: f64 = 135.0;
/// A phrase of a fast song is danced half-time below this energy (the mean of its bars', 0..=1):
/// the quieter phrases at half the pace, the louder ones at the song's.
const HALF_TIME_BELOW_ENERGY: f32 = 0.5;

/// The style a generated troupe dances.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Style {
    /// Celtic step dance (thesis ch. 5): `.dance` sequence scripts.
    #[default]
    Celtic,
    /// Hip-hop (thesis ch. 4): `.groove` mapping scripts, the music placing every move.
    HipHop,
}

impl Style {
    /// The names a command line gives the styles.
    pub const NAMES: &'static str = "celtic|hiphop";

    /// The style named `name` ([`Style::NAMES`]).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "celtic" => Some(Style::Celtic),
            "hiphop" => Some(Style::HipHop),
            _ => None,
        }
    }

    /// The joint speeds (m/s) the calmest and the liveliest bars call for: the range of the
    /// style's pieces.
    fn speed_range(self) -> (f32, f32) {
        match self {
            Style::Celtic => (0.15, 1.5),
            Style::HipHop => (0.013, 0.35),
        }
    }

    /// How far (in natural log units) a piece's speed may be from the bar's before it is rarely
    /// chosen. Tighter for hip-hop, whose grooves follow the energy at little cost to their
    /// beat alignment (over 90 songs, 0.3 instead of 0.5: ρ 0.77 → 0.79, BAS 0.656 → 0.638);
    /// the same tightening cost the Celtic cells too much (BAS under 0.30 on 22 songs, not 13).
    fn speed_tolerance(self) -> f32 {
        match self {
            Style::Celtic => 0.5,
            Style::HipHop => 0.3,
        }
    }

    /// The extension of the scripts the troupe maps.
    fn extension(self) -> &'static str {
        match self {
            Style::Celtic => "dance",
            Style::HipHop => "groove",
        }
    }
}

/// One piece of a figure: a Celtic cell, or a hip-hop groove danced for its bars.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    /// A run of Celtic moves.
    Cell(&'static Cell),
    /// A groove's mappings from the first of its bars to the next piece.
    Groove {
        /// The mappings.
        groove: &'static Groove,
        /// How many bars it lasts.
        bars: u32,
        /// How many beats those bars have.
        beats: u32,
    },
}

impl Piece {
    /// Its length in beats.
    pub fn beats(&self) -> u32 {
        match self {
            Piece::Cell(cell) => cell.beats,
            Piece::Groove { beats, .. } => *beats,
        }
    }

    /// Its moves in the script's notation.
    pub fn text(&self) -> &'static str {
        match self {
            Piece::Cell(cell) => cell.text,
            Piece::Groove { groove, .. } => groove.text,
        }
    }

    /// The music it suits.
    pub fn tier(&self) -> Tier {
        match self {
            Piece::Cell(cell) => cell.tier(),
            Piece::Groove { groove, .. } => groove.tier(),
        }
    }

    /// How fast it moves the body (m/s) danced as `danced` says: half-time, every move takes
    /// twice as long.
    fn speed(&self, danced: Danced) -> f32 {
        let speed = match self {
            Piece::Cell(cell) => cell.speed,
            Piece::Groove { groove, .. } => groove.speed,
        };
        if danced.half_time { speed / 2.0 } else { speed }
    }

    /// Its Beat Align Score danced as `danced` says (0 for a cell that is not danced half-time).
    fn beat_align(&self, danced: Danced) -> f32 {
        match self {
            Piece::Cell(cell) if danced.half_time => cell.half_time_align.unwrap_or(0.0),
            Piece::Cell(cell) => cell.beat_align,
            Piece::Groove { groove, .. } if danced.triple => groove.triple_align,
            Piece::Groove { groove, .. } => groove.beat_align,
        }
    }
}

/// How a piece is danced where it is chosen.
#[derive(Clone, Copy, Debug, Default)]
struct Danced {
    /// In a metre whose weak beats follow each other (3/4 and other odd metres).
    triple: bool,
    /// Half-time: a move a beat where it was written for two.
    half_time: bool,
}

/// How the dancers of a troupe relate to each other.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Relation {
    /// Everyone dances the same dance at the same time.
    Unison,
    /// The same dance, each dancer this many beats after the one before, counted round within a
    /// bar (in 4/4 with 2 beats: 0, 2, 0, 2 …), so nobody waits longer than a bar to start.
    Canon {
        /// Beats between one dancer and the next.
        beats: u32,
    },
    /// Dancer 1 leads: it dances each figure a phrase ahead, and the others answer with it in
    /// the next phrase; whoever is not dancing the figure marks time with small steps.
    CallAndResponse,
    /// The same structure and energy, but each dancer's own figures.
    Variation,
    /// Everyone dances the same dance at the same time, and the second half of the troupe (by
    /// number) dances it seen in a mirror (`MIRROR: on`): left and right swapped, so in a line
    /// the dancers on one side of the centre mirror those on the other.
    Mirror,
}

impl Relation {
    /// The names a command line gives the relations (a canon two beats apart).
    pub const NAMES: &'static str = "unison|canon|call|variation|mirror";

    /// The relation named `name` ([`Relation::NAMES`]).
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name {
            "unison" => Relation::Unison,
            "canon" => Relation::Canon { beats: 2 },
            "call" => Relation::CallAndResponse,
            "variation" => Relation::Variation,
            "mirror" => Relation::Mirror,
            _ => return None,
        })
    }
}

/// Where the dancers stand.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Formation {
    /// One line across the stage.
    Line,
    /// Two lines, the second behind the first and offset by half a place.
    TwoLines,
    /// A circle, everyone facing the audience.
    Circle,
    /// Rows of up to four.
    Grid,
}

/// What to generate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerateOptions {
    /// How many dancers (characters of the troupe).
    pub dancers: u32,
    /// The same seed gives the same scripts, byte for byte.
    pub seed: u64,
    /// How the dancers relate.
    pub relation: Relation,
    /// Where they stand.
    pub formation: Formation,
    /// Metres between neighbouring places.
    pub spacing: f32,
    /// The style they dance.
    #[serde(default)]
    pub style: Style,
}

impl GenerateOptions {
    /// What decides the scripts (not the places): equal keys, equal scripts for the same song.
    pub fn script_key(&self) -> (u64, u32, Relation, Style) {
        (self.seed, self.dancers.max(1), self.relation, self.style)
    }
}

impl Default for GenerateOptions {
    fn default() -> Self {
        Self {
            dancers: 4,
            seed: 1,
            relation: Relation::Unison,
            formation: Formation::Line,
            spacing: 1.5,
            style: Style::Celtic,
        }
    }
}

/// A generated troupe: the scripts, where the dancers stand, and what was chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratedTroupe {
    /// The name its files are named after (`<name>.troupe`).
    pub name: String,
    /// The `.troupe` master script, mapping each character to its script.
    pub troupe: String,
    /// Each script the troupe maps: its file name (`x.dance` or `x.groove`, beside the troupe)
    /// and its text.
    pub scripts: Vec<(String, String)>,
    /// Each dancer's place on the stage, metres (x across, z towards the audience).
    pub places: Vec<[f32; 2]>,
    /// What each section got.
    pub sections: Vec<SectionChoice>,
}

/// The moves a section of the song got.
#[derive(Clone, Debug, PartialEq)]
pub struct SectionChoice {
    /// The section as the structure found it.
    pub section: Section,
    /// Its first bar's start, seconds.
    pub start: f64,
    /// The tier of each of its phrases.
    pub tiers: Vec<Tier>,
    /// Whether each of its phrases is danced half-time (Celtic: a move a beat).
    pub half_time: Vec<bool>,
    /// Whether it repeats the figures of an earlier section with its label.
    pub repeat: bool,
    /// Each phrase's figure (the first dance's): its pieces in order.
    pub figures: Vec<Vec<Piece>>,
}

impl GeneratedTroupe {
    /// The troupe resolved as the plugin resolves a `.troupe` file with its scripts beside it:
    /// the plan to compile, with every diagnostic (there should be none).
    pub fn resolve(&self, styles: &StyleRegistry) -> Resolved<TroupePlan> {
        let troupe_file = format!("{}.troupe", self.name);
        let source =
            self.scripts.iter().fold(MemorySource::new(), |source, (file, text)| source.with(file, text.clone()));
        resolve_troupe(&troupe_file, &self.troupe, &source, styles, ResolveOptions::default())
    }
}

/// One phrase's figure: the pieces that fill it.
type Figure = Vec<Piece>;

/// Writes a troupe for `map` (analysed with its structure). `name` names the files.
pub fn generate(map: &BeatMap, name: &str, options: &GenerateOptions) -> GeneratedTroupe {
    let dancers = options.dancers.max(1);
    let style = options.style;
    let layout = Layout::of(map, style);
    let parts: Vec<(String, Vec<Figure>)> = match options.relation {
        Relation::Unison | Relation::Canon { .. } | Relation::Mirror => {
            vec![(format!("{name}_dance"), figures(&layout, style, options.seed))]
        }
        Relation::Variation => (1..=dancers)
            .map(|d| {
                let seed = options.seed.wrapping_add(u64::from(d) * 7919);
                (format!("{name}_dancer{d}"), figures(&layout, style, seed))
            })
            .collect(),
        Relation::CallAndResponse => {
            let lead = figures(&layout, style, options.seed);
            let (call, response) = call_and_response(&lead, &layout, style);
            vec![(format!("{name}_lead"), call), (format!("{name}_group"), response)]
        }
    };
    let scripts = parts
        .iter()
        .map(|(file, figures)| (format!("{file}.{}", style.extension()), script_text(&layout, figures, map, style)))
        .collect();
    let file_of = |dancer: u32| -> String {
        match options.relation {
            Relation::Variation => parts[(dancer - 1) as usize].0.clone(),
            Relation::CallAndResponse if dancer > 1 => parts[1].0.clone(),
            _ => parts[0].0.clone(),
        }
    };
    // Canon voices come back round within a bar, so no dancer waits longer than a bar to start.
    let per_bar = u32::from(map.beats_per_bar());
    let offset = |dancer: u32| match options.relation {
        Relation::Canon { beats } => (dancer - 1) * beats % per_bar.max(1),
        _ => 0,
    };
    let mirrored = |dancer: u32| options.relation == Relation::Mirror && dancer > dancers.div_ceil(2);
    let troupe = troupe_text(name, dancers, style, file_of, offset, mirrored);
    let first_figures = &parts[0].1;
    let sections = layout
        .sections
        .iter()
        .map(|s| SectionChoice {
            section: s.section.clone(),
            start: map.seconds_at(map.bar_start(s.section.first_bar)),
            tiers: s.phrases.iter().map(|&p| tier_of(&first_figures[p])).collect(),
            half_time: s.phrases.iter().map(|&p| layout.phrases[p].half_time).collect(),
            repeat: s.repeats.is_some(),
            figures: s.phrases.iter().map(|&p| first_figures[p].clone()).collect(),
        })
        .collect();
    let places = places(dancers, options.formation, options.spacing);
    GeneratedTroupe { name: name.to_string(), troupe, scripts, places, sections }
}

/// The song's phrases and sections as the generator walks them.
struct Layout {
    phrases: Vec<PhraseSlot>,
    sections: Vec<SectionSlot>,
}

/// One phrase: where it starts, its bars, its tempo (beats per minute) and whether it is danced
/// half-time.
struct PhraseSlot {
    first_bar: u32,
    bars: Vec<BarSlot>,
    bpm: f32,
    half_time: bool,
}

/// One bar: how many beats it has, how much is going on in the music there (0..=1), and
/// whether two of its weak beats follow each other (3/4 and other odd metres).
#[derive(Clone, Copy)]
struct BarSlot {
    beats: u32,
    energy: f32,
    weak_in_a_row: bool,
}

impl PhraseSlot {
    /// The beats its figure fills: the song's, or half as many danced half-time.
    fn beats(&self) -> u32 {
        let beats = self.bars.iter().map(|b| b.beats).sum::<u32>();
        if self.half_time { beats / 2 } else { beats }
    }

    /// The stretches its figure is filled in, each with its beats of the figure and its energy:
    /// a bar each; danced half-time, bars taken together until their beats are even (a bar of
    /// 4/4 gives two beats of the figure, two bars of 3/4 three, danced across the bar line).
    fn stretches(&self) -> Vec<(u32, f32)> {
        if !self.half_time {
            return self.bars.iter().map(|b| (b.beats, b.energy)).collect();
        }
        let mut out = Vec::new();
        let (mut beats, mut energy, mut bars) = (0, 0.0, 0);
        for bar in &self.bars {
            (beats, energy, bars) = (beats + bar.beats, energy + bar.energy, bars + 1);
            if beats % 2 == 0 {
                out.push((beats / 2, energy / bars as f32));
                (beats, energy, bars) = (0, 0.0, 0);
            }
        }
        out
    }
}

/// Whether `bars` have an even number of beats in all, so they can be danced half-time.
fn even_beats(bars: &[BarSlot]) -> bool {
    bars.iter().map(|b| b.beats).sum::<u32>() % 2 == 0
}

/// One section: its phrases (indices into [`Layout::phrases`]) and the earlier section of the
/// same label it repeats.
struct SectionSlot {
    section: Section,
    phrases: Vec<usize>,
    repeats: Option<usize>,
}

impl Layout {
    /// The phrase the `k`th phrase of `section` repeats: the same place in the earlier section
    /// of its label (cycling where that one is shorter); `None` for a new label.
    fn repeated_phrase(&self, section: &SectionSlot, k: usize) -> Option<usize> {
        let earlier = &self.sections[section.repeats?].phrases;
        (!earlier.is_empty()).then(|| earlier[k % earlier.len()])
    }

    fn of(map: &BeatMap, style: Style) -> Self {
        let structure = &map.structure;
        let bar_count = map.bar_count();
        // A map without a structure (a known tempo, no audio): phrases of four bars, one section.
        let phrases: Vec<Phrase> = if structure.phrases.is_empty() {
            (0..bar_count)
                .step_by(PHRASE_BARS as usize)
                .map(|first_bar| Phrase { first_bar, bars: PHRASE_BARS.min(bar_count - first_bar) })
                .collect()
        } else {
            structure.phrases.clone()
        };
        let sections: Vec<Section> = if structure.sections.is_empty() {
            vec![Section { first_bar: 0, bars: bar_count, label: "A".into() }]
        } else {
            structure.sections.clone()
        };
        // The last bar ends with the song's last beat.
        let end = map.beats.len() as f64;
        let bar = |b: u32| {
            let (first, next) = (map.bar_start(b), map.bar_start(b + 1).min(end));
            let weak = |k: usize| map.beats.get(k).is_some_and(|beat| !beat.strong);
            BarSlot {
                beats: (next - first).round().max(1.0) as u32,
                energy: structure.bars.get(b as usize).map_or(0.5, |info| info.energy),
                weak_in_a_row: (first as usize..next as usize).any(|k| weak(k) && weak(k + 1)),
            }
        };
        let mut slots: Vec<PhraseSlot> = phrases
            .iter()
            .map(|p| {
                let bars: Vec<BarSlot> = (p.first_bar..p.first_bar + p.bars).map(bar).collect();
                let (first, next) = (map.bar_start(p.first_bar), map.bar_start(p.first_bar + p.bars).min(end));
                let bpm = 60.0 * (next - first) / (map.seconds_at(next) - map.seconds_at(first));
                let energy = bars.iter().map(|b| b.energy).sum::<f32>() / bars.len().max(1) as f32;
                let half_time = style == Style::Celtic
                    && bpm >= HALF_TIME_FROM_BPM
                    && energy < HALF_TIME_BELOW_ENERGY
                    && even_beats(&bars);
                PhraseSlot { first_bar: p.first_bar, bars, bpm: bpm as f32, half_time }
            })
            .collect();
        let mut section_slots: Vec<SectionSlot> = Vec::new();
        for section in sections {
            let end = section.first_bar + section.bars;
            let phrases: Vec<usize> =
                (0..slots.len()).filter(|&p| (section.first_bar..end).contains(&slots[p].first_bar)).collect();
            let repeats = section_slots.iter().position(|s| s.section.label == section.label);
            // A repeat is danced at the pace of what it repeats, so that it looks the same.
            if let Some(earlier) = repeats.map(|s| &section_slots[s].phrases).filter(|e| !e.is_empty()) {
                for (k, &p) in phrases.iter().enumerate() {
                    let like = &slots[earlier[k % earlier.len()]];
                    let half_time = like.half_time && even_beats(&slots[p].bars);
                    slots[p].half_time = half_time;
                }
            }
            section_slots.push(SectionSlot { section, phrases, repeats });
        }
        Layout { phrases: slots, sections: section_slots }
    }
}

/// A figure for every phrase: new material for a new label, the earlier section's figures for
/// a repeated one (phrase by phrase, cycling if it is longer, [`refit`] where a phrase's length
/// differs).
fn figures(layout: &Layout, style: Style, seed: u64) -> Vec<Figure> {
    let mut dice = Noise::new(seed);
    let mut out: Vec<Figure> = vec![Vec::new(); layout.phrases.len()];
    for section in &layout.sections {
        for (k, &p) in section.phrases.iter().enumerate() {
            let phrase = &layout.phrases[p];
            let before = p.checked_sub(1).map_or(&[][..], |q| &out[q][..]);
            out[p] = match layout.repeated_phrase(section, k) {
                Some(earlier) => refit(&out[earlier], phrase, style, &mut dice),
                None => new_figure(phrase, before, false, style, &mut dice),
            };
        }
        if style == Style::HipHop {
            redraw_changed_bars(&mut out, layout, section, &mut dice);
        }
    }
    out
}

/// In a repeated hip-hop section, the grooves of the bars whose energy moved furthest from the
/// bar they repeat (at least [`REDRAW_ENERGY`]; a chorus that comes back much louder) drawn anew
/// for their own energy, so that at most [`REDRAWN_SHARE`] of the section's bars differ from
/// the first figure, counting the bars a longer phrase adds to the one it repeats. No groove
/// follows itself.
fn redraw_changed_bars(out: &mut [Figure], layout: &Layout, section: &SectionSlot, dice: &mut Noise) {
    let mut changed: Vec<(f32, usize, usize)> = Vec::new();
    let (mut bars, mut added) = (0, 0);
    for (k, &p) in section.phrases.iter().enumerate() {
        let Some(earlier) = layout.repeated_phrase(section, k) else { return };
        let (now, then) = (&layout.phrases[p], &layout.phrases[earlier]);
        bars += now.bars.len();
        added += now.bars.len().saturating_sub(then.bars.len());
        for (b, (bar, was)) in now.bars.iter().zip(&then.bars).enumerate() {
            let moved = (bar.energy - was.energy).abs();
            if moved >= REDRAW_ENERGY {
                changed.push((moved, p, b));
            }
        }
    }
    changed.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));
    changed.truncate(((REDRAWN_SHARE * bars as f32) as usize).saturating_sub(added));
    for (_, p, b) in changed {
        // The groove that starts on bar `b` and covers only it (a longer one is left whole).
        let starts = out[p].iter().scan(0, |bar, piece| {
            let first = *bar;
            *bar += if let Piece::Groove { bars, .. } = piece { *bars as usize } else { 1 };
            Some(first)
        });
        let Some(i) =
            starts.zip(&out[p]).position(|(first, piece)| first == b && matches!(piece, Piece::Groove { bars: 1, .. }))
        else {
            continue;
        };
        let before = match i.checked_sub(1) {
            Some(a) => Some(out[p][a]),
            None => p.checked_sub(1).and_then(|q| out[q].last().copied()),
        };
        let next = out[p].get(i + 1).or_else(|| out.get(p + 1).and_then(|f| f.first())).map(Piece::text);
        let mut drawn: Figure = Vec::new();
        fill_grooves(&mut drawn, before, &layout.phrases[p].bars[b..=b], false, dice);
        let piece = drawn[0];
        if Some(piece.text()) != next {
            out[p][i] = piece;
        }
    }
}

/// An earlier phrase's figure for `phrase`: all of it when the lengths agree; else as much of it
/// as fits, and new pieces for what is left (Celtic cells by beats, grooves by bars, each
/// groove as long as the bars it now covers).
fn refit(earlier: &Figure, phrase: &PhraseSlot, style: Style, dice: &mut Noise) -> Figure {
    let mut figure: Figure = Vec::new();
    match style {
        Style::Celtic => {
            let beats = phrase.beats();
            for &piece in earlier {
                if figure_beats(&figure) + piece.beats() > beats {
                    break;
                }
                figure.push(piece);
            }
            let left = beats - figure_beats(&figure);
            if left > 0 {
                let energy = phrase.bars.last().map_or(0.5, |b| b.energy);
                fill_bar(&mut figure, &[], left, energy, phrase, dice);
            }
        }
        Style::HipHop => {
            let mut bar = 0;
            for piece in earlier {
                let Piece::Groove { groove, bars, .. } = *piece else { continue };
                let taken = &phrase.bars[bar..(bar + bars as usize).min(phrase.bars.len())];
                if taken.is_empty() {
                    break;
                }
                figure.push(groove_piece(groove, taken));
                bar += taken.len();
            }
            fill_grooves(&mut figure, None, &phrase.bars[bar..], false, dice);
        }
    }
    figure
}

/// The tier a phrase's energy calls for.
fn tier_for(energy: f32) -> Tier {
    if energy < 0.35 {
        Tier::Soft
    } else if energy < 0.7 {
        Tier::Steady
    } else {
        Tier::Loud
    }
}

/// The tier most of a figure's beats are in.
fn tier_of(figure: &Figure) -> Tier {
    let beats = |t: Tier| figure.iter().filter(|c| c.tier() == t).map(Piece::beats).sum::<u32>();
    [Tier::Soft, Tier::Steady, Tier::Loud].into_iter().max_by_key(|&t| (beats(t), t)).unwrap_or(Tier::Steady)
}

fn figure_beats(figure: &Figure) -> u32 {
    figure.iter().map(Piece::beats).sum()
}

/// Fills a phrase with pieces of the tier each bar's energy calls for (`calm`: soft pieces
/// throughout) — a piece of a neighbouring tier now and then, and any tier where the bar's own
/// has no piece that fits — never a piece twice in a row: Celtic cells bar by bar, a hip-hop
/// groove every [`GROOVE_BARS`] bars.
fn new_figure(phrase: &PhraseSlot, before: &[Piece], calm: bool, style: Style, dice: &mut Noise) -> Figure {
    let mut figure: Figure = Vec::new();
    match style {
        Style::Celtic => {
            for (beats, energy) in phrase.stretches() {
                let energy = if calm { 0.0 } else { energy };
                fill_bar(&mut figure, before, beats, energy, phrase, dice);
            }
        }
        Style::HipHop => fill_grooves(&mut figure, before.last().copied(), &phrase.bars, calm, dice),
    }
    figure
}

/// Appends cells for a stretch of `beats` beats and `energy` of `phrase` to `figure` (which follows
/// the pieces `before`): only cells whose strikes stay on the grid at the phrase's pace (its
/// tempo, half-time or not), and that make no move run on more than [`MAX_RUN`] times.
fn fill_bar(figure: &mut Figure, before: &[Piece], beats: u32, energy: f32, phrase: &PhraseSlot, dice: &mut Noise) {
    let tier = tier_for(energy);
    let half_time = phrase.half_time;
    let pace_bpm = if half_time { phrase.bpm / 2.0 } else { phrase.bpm };
    let mut left = beats;
    while left > 0 {
        let previous = figure.last().copied();
        let tail = last_moves(before.iter().chain(figure.iter()), MAX_RUN);
        let runs_on = |c: &Cell| runs_longer_than(tail.iter().chain(cell_moves(c)), MAX_RUN);
        let fits = |c: &&Cell| {
            c.beats <= left
                && previous.is_none_or(|p| p.text() != c.text)
                && (!half_time || c.half_time_align.is_some())
                && c.slowest_bpm <= pace_bpm
                && !runs_on(c)
        };
        let wanted = if unit(dice) < NEIGHBOUR_TIER { neighbour(tier, dice) } else { tier };
        let danced = Danced { triple: false, half_time };
        let fitting: Vec<Piece> = CELTIC.iter().filter(fits).map(Piece::Cell).collect();
        // A cell's tier is its speed at the song's pace; half-time it moves at half that, so
        // there any fitting cell may be drawn, by its speed as danced.
        let mut choices: Vec<Piece> = fitting.iter().copied().filter(|c| half_time || c.tier() == wanted).collect();
        if choices.is_empty() {
            choices = fitting;
        }
        let cell = weighted_pick(&choices, Style::Celtic, energy, danced, dice);
        figure.push(cell);
        left -= cell.beats();
    }
}

/// The moves of a cell's text as danced one after another, each repeat counted (`HOP 2;` is two
/// hops; in `TURN: Left 4;` the number counts quarter turns).
fn written_moves(text: &str) -> impl Iterator<Item = &str> {
    text.split(';').map(str::trim).filter(|s| !s.is_empty()).flat_map(|statement| {
        let name = statement.split([' ', ':']).next().unwrap_or(statement);
        let count = if statement.contains(':') {
            1
        } else {
            statement.rsplit(' ').next().and_then(|n| n.parse().ok()).unwrap_or(1)
        };
        std::iter::repeat_n(name, count)
    })
}

/// The written moves of a Celtic cell, read once for all cells: the run check reads them for
/// every candidate at every draw (reading the text each time was most of the generator's time).
fn cell_moves(cell: &Cell) -> &'static [&'static str] {
    static MOVES: OnceLock<Vec<Vec<&'static str>>> = OnceLock::new();
    let moves = MOVES.get_or_init(|| CELTIC.iter().map(|c| written_moves(c.text).collect()).collect());
    CELTIC.iter().position(|c| c.text == cell.text).map_or(&[], |i| &moves[i])
}

/// Whether `moves` has a run of one move longer than `max`.
fn runs_longer_than<'a>(moves: impl Iterator<Item = &'a &'static str>, max: usize) -> bool {
    let mut run: Option<(&str, usize)> = None;
    for &m in moves {
        let length = match run {
            Some((last, length)) if last == m => length + 1,
            _ => 1,
        };
        if length > max {
            return true;
        }
        run = Some((m, length));
    }
    false
}

/// The last `n` written moves of the Celtic cells `pieces` (fewer where they have fewer), in order.
fn last_moves<'a>(pieces: impl DoubleEndedIterator<Item = &'a Piece>, n: usize) -> Vec<&'static str> {
    let mut last: Vec<&'static str> = Vec::with_capacity(n + 8);
    for piece in pieces.rev() {
        let Piece::Cell(cell) = piece else { break };
        last.extend(cell_moves(cell).iter().rev());
        if last.len() >= n {
            break;
        }
    }
    last.truncate(n);
    last.reverse();
    last
}

/// Appends a groove for every [`GROOVE_BARS`] of `bars` to `figure` (which follows the piece
/// `before`), each for the mean energy of its bars (`calm`: the least), judged by how its
/// accents fall in those bars' metre.
fn fill_grooves(figure: &mut Figure, before: Option<Piece>, bars: &[BarSlot], calm: bool, dice: &mut Noise) {
    for chunk in bars.chunks(GROOVE_BARS) {
        let energy = if calm { 0.0 } else { chunk.iter().map(|b| b.energy).sum::<f32>() / chunk.len() as f32 };
        let tier = tier_for(energy);
        let previous = figure.last().copied().or(before);
        // Where weak beats follow each other, two moves take turns on them, so no move runs on.
        let triple = chunk.iter().any(|b| b.weak_in_a_row);
        let fits = |g: &&Groove| previous.is_none_or(|p| p.text() != g.text) && (!triple || g.weak_moves() > 1);
        let wanted = if unit(dice) < NEIGHBOUR_TIER { neighbour(tier, dice) } else { tier };
        let piece = |g: &'static Groove| groove_piece(g, chunk);
        let mut choices: Vec<Piece> = HIPHOP.iter().filter(|g| g.tier() == wanted).filter(fits).map(piece).collect();
        if choices.is_empty() {
            choices = HIPHOP.iter().filter(fits).map(piece).collect();
        }
        figure.push(weighted_pick(&choices, Style::HipHop, energy, Danced { triple, half_time: false }, dice));
    }
}

/// `groove` danced over `bars`.
fn groove_piece(groove: &'static Groove, bars: &[BarSlot]) -> Piece {
    Piece::Groove { groove, bars: bars.len() as u32, beats: bars.iter().map(|b| b.beats).sum() }
}

/// The joint speed (m/s) a bar of `energy` calls for: from the calmest pieces' to the liveliest
/// ones' of the style, on a log scale.
fn target_speed(style: Style, energy: f32) -> f32 {
    let (low, high) = style.speed_range();
    (low.ln() + energy.clamp(0.0, 1.0) * (high.ln() - low.ln())).exp()
}

/// One of `choices`: the more likely the closer its speed is to the one a bar of `energy` calls
/// for in `style` and the better its accents fall on the beats (its speed and Beat Align Score
/// as `danced`; every piece keeps a chance, for variety).
fn weighted_pick(choices: &[Piece], style: Style, energy: f32, danced: Danced, dice: &mut Noise) -> Piece {
    let speed = target_speed(style, energy);
    let weight = |c: &Piece| {
        let off = (c.speed(danced).ln() - speed.ln()) / style.speed_tolerance();
        (c.beat_align(danced) + BASE_WEIGHT) * (-off * off).exp()
    };
    let total: f32 = choices.iter().map(weight).sum();
    let mut at = unit(dice) * total;
    for c in choices {
        at -= weight(c);
        if at <= 0.0 {
            return *c;
        }
    }
    choices[choices.len() - 1]
}

/// A tier next to `tier`.
fn neighbour(tier: Tier, dice: &mut Noise) -> Tier {
    match tier {
        Tier::Soft => Tier::Steady,
        Tier::Loud => Tier::Steady,
        Tier::Steady if unit(dice) < 0.5 => Tier::Soft,
        Tier::Steady => Tier::Loud,
    }
}

/// Uniform in 0..1.
fn unit(dice: &mut Noise) -> f32 {
    0.5 * (dice.next_f32() + 1.0)
}

/// The lead's and the group's dances for call and response: the lead dances phrase `k`'s figure
/// in phrase `k`; the group dances it in phrase `k + 1`; each marks time (soft cells) while the
/// other dances, and both dance together in the last phrase of each section.
fn call_and_response(lead: &[Figure], layout: &Layout, style: Style) -> (Vec<Figure>, Vec<Figure>) {
    let mut dice = Noise::new(0xCA11);
    let marking = |phrase: &PhraseSlot, dice: &mut Noise| new_figure(phrase, &[], true, style, dice);
    let mut call = lead.to_vec();
    let mut response = lead.to_vec();
    for section in &layout.sections {
        for pair in section.phrases.chunks(2) {
            if let [first, second] = *pair {
                let (a, b) = (&layout.phrases[first], &layout.phrases[second]);
                if a.beats() == b.beats() && a.half_time == b.half_time {
                    response[first] = marking(a, &mut dice);
                    response[second] = lead[first].clone();
                    call[second] = marking(b, &mut dice);
                }
            }
        }
    }
    (call, response)
}

/// A script: per phrase, a `.dance` file's `START BAR` line and figure, or a `.groove` file's
/// `START BAR` interval per groove; sections marked by comments.
fn script_text(layout: &Layout, figures: &[Figure], map: &BeatMap, style: Style) -> String {
    let mut text = String::from("# Generated by bevy_music_dance (choreo::generate): edit it like any other script.\n");
    for section in &layout.sections {
        let start = map.seconds_at(map.bar_start(section.section.first_bar));
        let repeat = if section.repeats.is_some() { ", its figures again" } else { "" };
        let _ = writeln!(
            text,
            "\n# Section {} at {start:.2} s, {} bars{repeat}",
            section.section.label, section.section.bars
        );
        for &p in &section.phrases {
            let phrase = &layout.phrases[p];
            match style {
                Style::Celtic => {
                    let cells: Vec<&str> = figures[p].iter().map(Piece::text).collect();
                    let pace = if phrase.half_time { " HALFTIME" } else { "" };
                    let _ = writeln!(text, "START BAR {}{pace}\n{}", phrase.first_bar + 1, cells.join(" "));
                }
                Style::HipHop => {
                    let mut bar = phrase.first_bar + 1;
                    for piece in &figures[p] {
                        let _ = writeln!(text, "START BAR {bar} {}", piece.text());
                        bar += match piece {
                            Piece::Groove { bars, .. } => *bars,
                            Piece::Cell(_) => 0,
                        };
                    }
                }
            }
        }
    }
    text
}

/// The `.troupe` master script: a character per dancer (the Celtic ones with the thesis rig's
/// controls; a hip-hop mapping names its own), each mapped to its script (beside the troupe),
/// with its canon offset and mirror.
fn troupe_text(
    title: &str,
    dancers: u32,
    style: Style,
    file_of: impl Fn(u32) -> String,
    offset: impl Fn(u32) -> u32,
    mirrored: impl Fn(u32) -> bool,
) -> String {
    let mut text = format!("# {title}: generated by bevy_music_dance (choreo::generate).\n");
    for d in 1..=dancers {
        let offset = match offset(d) {
            0 => String::new(),
            beats => format!(", OFFSET: {beats}"),
        };
        let mirror = if mirrored(d) { ", MIRROR: on" } else { "" };
        let controls = match style {
            Style::Celtic => {
                "LEFTLEG: LeftLegCtrl, RIGHTLEG: RightLegCtrl, UPPERBODY: upperBodyGroup,\n            LOCATOR: Locator,"
            }
            Style::HipHop => "STYLE: hiphop,",
        };
        let _ = writeln!(text, "CHARACTER {d} {controls} DYNAMICS: on{offset}{mirror};");
    }
    let mapping: Vec<String> = (1..=dancers).map(|d| format!("CHARACTER {d}: {}", file_of(d))).collect();
    let _ = writeln!(text, "MAPPING {};", mapping.join(",\n        "));
    text
}

/// Each dancer's place: `dancers` places of `formation`, `spacing` metres apart, centred on 0.
fn places(dancers: u32, formation: Formation, spacing: f32) -> Vec<[f32; 2]> {
    let n = dancers as usize;
    let row = |count: usize, z: f32, shift: f32| -> Vec<[f32; 2]> {
        (0..count).map(|k| [(k as f32 - (count as f32 - 1.0) / 2.0) * spacing + shift, z]).collect()
    };
    match formation {
        Formation::Line => row(n, 0.0, 0.0),
        Formation::TwoLines => {
            let front = n.div_ceil(2);
            let mut places = row(front, 0.0, 0.0);
            places.extend(row(n - front, -spacing, spacing / 2.0));
            places
        }
        Formation::Circle => {
            let radius = if n > 1 { spacing / (2.0 * (std::f32::consts::PI / n as f32).sin()) } else { 0.0 };
            (0..n)
                .map(|k| {
                    let angle = std::f32::consts::TAU * k as f32 / n as f32;
                    [radius * angle.sin(), radius * angle.cos() - radius]
                })
                .collect()
        }
        Formation::Grid => (0..n)
            .map(|k| {
                let (r, c) = (k / 4, k % 4);
                let in_row = (n - r * 4).min(4);
                [(c as f32 - (in_row as f32 - 1.0) / 2.0) * spacing, -(r as f32) * spacing]
            })
            .collect(),
    }
}
