//! The generator's vocabulary for the Celtic style: short runs of moves ("cells"), each a whole
//! number of beats in the `.dance` notation with `Front`/`Back` legs, so it is right whichever
//! foot is in front, in one of three tiers of energy by how fast it moves the body.

/// How big a cell is: what music it suits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Tier {
    /// Soft music: heel work, clicks, small steps.
    Soft,
    /// Steady music: steps that travel, small jumps.
    Steady,
    /// Loud music: big jumps and turns.
    Loud,
}

impl Tier {
    /// The tier of a piece moving the joints at `speed` (m/s): soft below `soft_below`, loud
    /// from `loud_from`.
    pub fn of_speed(speed: f32, soft_below: f32, loud_from: f32) -> Tier {
        if speed < soft_below {
            Tier::Soft
        } else if speed < loud_from {
            Tier::Steady
        } else {
            Tier::Loud
        }
    }
}

/// A run of moves the generator places as a unit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// The moves, in the `.dance` notation.
    pub text: &'static str,
    /// Its length in beats.
    pub beats: u32,
    /// How fast the body moves in it: the mean speed of the joints, metres per second, danced
    /// four times in a row at 120 BPM with dynamics off (measured by the probe test, which checks
    /// this value). Its [`Tier`] follows from it.
    pub speed: f32,
    /// It moves the dancer across the floor (and back, within the cell).
    pub travels: bool,
    /// How well its motion's accents fall on the beats: its Beat Align Score danced alone, four
    /// times in a row at 120 BPM (the probe test measures it again and checks this value). The
    /// generator prefers cells with a high one.
    pub beat_align: f32,
    /// Its Beat Align Score danced half-time (`HALFTIME`: a move a beat) four times in a row at
    /// 160 BPM; `None` where a foot strike of it leaves the beat grid when danced half-time (at
    /// 140 or 180 BPM, at a loudness level of 1, 3 or 5): a slow lowered leg reaches the floor
    /// too early there. The probe test checks both. Only cells with a score go in half-time
    /// phrases.
    pub half_time_align: Option<f32>,
    /// The slowest tempo it is danced at (beats per minute of its own beats: the song's, or
    /// half of them half-time); 0 for none. Below it, a slow lowered leg reaches the floor too
    /// early for the beat grid (the probe test checks that its strikes are on the grid from it
    /// to 200 BPM and not 10 BPM below it).
    pub slowest_bpm: f32,
}

const fn cell(
    text: &'static str,
    beats: u32,
    travels: bool,
    speed: f32,
    beat_align: f32,
    half_time_align: Option<f32>,
    slowest_bpm: f32,
) -> Cell {
    Cell { text, beats, speed, travels, beat_align, half_time_align, slowest_bpm }
}

/// Below this joint speed (m/s) a cell is [`Tier::Soft`].
const SOFT_BELOW: f32 = 0.35;
/// From this joint speed (m/s) a cell is [`Tier::Loud`].
const LOUD_FROM: f32 = 0.65;

impl Cell {
    /// The music it suits, from its speed.
    pub fn tier(&self) -> Tier {
        Tier::of_speed(self.speed, SOFT_BELOW, LOUD_FROM)
    }
}

/// The Celtic cells. Every one leaves the dancer where it started, facing the same way, with
/// the same foot in front, and no planted foot slides (the probe test measures this), so any
/// sequence of them keeps a dancer on its spot and within the foot rules.
pub const CELTIC: &[Cell] = &[
    cell("HEELSUP; HEELSDOWN;", 1, false, 0.206, 0.493, Some(0.696), 0.0),
    cell("STAMP: Front; STAMP: Back;", 1, false, 0.139, 0.029, Some(0.001), 0.0),
    cell("ZIGZAG 2;", 2, false, 0.186, 0.690, Some(0.828), 0.0),
    cell("CLICKZIGZAG; STAMP: Front;", 2, false, 0.279, 0.006, Some(0.207), 0.0),
    cell("LIFTLEG: Front; DROPLEG: Front;", 1, false, 0.259, 0.493, None, 90.0),
    cell("LIFTLEG: Back; DROPLEG: Back;", 1, false, 0.324, 0.493, None, 90.0),
    cell("LIFTLEG: Front; DROPLEG: Front; LIFTLEG: Back; DROPLEG: Back;", 2, false, 0.292, 0.618, None, 90.0),
    cell("STEPFORWARD; STEPBACK;", 1, true, 0.630, 0.493, Some(0.696), 0.0),
    cell("SHORTHOP 2;", 1, false, 0.651, 0.254, Some(0.110), 0.0),
    cell("HOP 2;", 1, false, 1.151, 0.254, Some(0.110), 0.0),
    cell("SIDESTEP; STEPFORWARD; SIDESTEP; STEPBACK;", 3, true, 0.413, 0.345, Some(0.621), 0.0),
    cell("SHUFFLEHOPBACK; STEPFORWARD;", 2, false, 0.480, 0.014, None, 0.0),
    cell("CUT; CUTBACK;", 2, false, 0.724, 0.172, None, 0.0),
    cell("KNEEBENDHOP 2; HOP 2;", 4, false, 0.713, 0.073, Some(0.180), 0.0),
    cell("KNEEBENDHOP; STAMP: Front;", 2, false, 0.461, 0.013, Some(0.030), 0.0),
    cell("SIDESTEP; STEPFORWARD; SIDESTEP; STEPBACK; HOP 2;", 4, true, 0.597, 0.488, Some(0.529), 0.0),
    cell("FRONTCLICKJUMP 2;", 4, false, 0.602, 0.020, None, 0.0),
    cell("TURN: Right 4; HOP;", 2, false, 1.843, 0.029, None, 0.0),
    cell("TURN: Left 4; HOP;", 2, false, 1.802, 0.029, None, 0.0),
    cell("FRONTCLICKJUMP; CUT; CUTBACK;", 4, false, 0.663, 0.164, None, 0.0),
    cell("CUT 2; CUTBACK 2;", 4, false, 0.724, 0.209, None, 0.0),
    cell("SHUFFLEHOPBACK; STEPFORWARD; FRONTCLICKJUMP;", 4, false, 0.541, 0.036, None, 0.0),
    cell("FRONTCLICKJUMP; TURN: Right 4; HOP;", 4, false, 1.223, 0.222, None, 0.0),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::BeatMap;
    use crate::choreo::style::StyleCatalog;
    use crate::choreo::{CompileSettings, PrimitiveRegistry, Timeline, Warning, compile};
    use crate::export::DanceMeasures;
    use crate::script::{ResolveOptions, resolve_dance};

    /// `cell` danced `reps` times from bar 1 of `map` (half-time where `half_time`) at a constant
    /// loudness `level`, baked at 60 fps: its timeline, compiler warnings, end (seconds) and
    /// measures.
    fn dance(
        cell: &Cell,
        reps: usize,
        map: &BeatMap,
        half_time: bool,
        level: u8,
    ) -> (Timeline, Vec<Warning>, f64, DanceMeasures) {
        let registry = PrimitiveRegistry::celtic();
        let pace = if half_time { " HALFTIME" } else { "" };
        let text = format!("START BAR 1{pace}\n{}\n", vec![cell.text; reps].join(" "));
        let plan = resolve_dance("cell.dance", &text, &StyleCatalog::celtic(), ResolveOptions::default());
        assert!(plan.diagnostics.is_empty(), "{}: {:?}", cell.text, plan.diagnostics);
        let settings = CompileSettings { dynamics: false, constant_level: level, ..CompileSettings::default() };
        let (timeline, warnings) = compile(&plan.value, map, &registry, &settings);
        let end = map.seconds_at(f64::from(reps as u32 * cell.beats) * if half_time { 2.0 } else { 1.0 });
        let clip = crate::export::bake(&timeline, end + 0.5, 60.0).unwrap();
        let slides = |m: &crate::choreo::TimedMove| registry.get(&m.name).is_some_and(|p| p.slides_foot());
        let measures = crate::export::measure(&clip, &timeline, map, &slides);
        (timeline, warnings, end, measures)
    }

    #[test]
    fn every_cell_keeps_the_dancer_on_its_spot_and_within_the_foot_rules() {
        let map = BeatMap::constant_tempo(120.0, 60.0, 0.0, 4);
        for cell in CELTIC {
            // Once (its length and the foot in front), and four times (what it leaves behind).
            for reps in [1, 4] {
                let (timeline, warnings, end, m) = dance(cell, reps, &map, false, 3);
                let rules: Vec<_> = warnings.iter().filter(|w| !w.message.contains("stands still")).collect();
                assert!(rules.is_empty(), "{}: {rules:?}", cell.text);
                let last = timeline.moves.last().unwrap();
                assert!((last.end.max(last.slot_end) - end).abs() < 1e-9, "{}: {} beats", cell.text, cell.beats);
                let (before, after) = (timeline.initial, timeline.foot_state_at(end + 0.01));
                let centre = |f: &crate::choreo::FootState| (f.planted[0].position + f.planted[1].position) * 0.5;
                assert!((centre(&after) - centre(&before)).length() < 1e-3, "{} drifts", cell.text);
                assert_eq!(after.front, before.front, "{}", cell.text);
                let turns = (after.facing - before.facing) / std::f32::consts::TAU;
                assert!((turns - turns.round()).abs() < 1e-4, "{} turns {turns}", cell.text);
                if reps == 4 {
                    assert!(m.planted_drift < 1e-3, "{}: a planted foot slides {} m", cell.text, m.planted_drift);
                    let bars = (reps as u32 * cell.beats / 4) as usize;
                    let speed = m.bar_speed.iter().take(bars).sum::<f32>() / bars as f32;
                    assert!((speed / cell.speed - 1.0).abs() < 0.02, "{}: speed {speed}", cell.text);
                    assert!(
                        (m.beat_align_score as f32 - cell.beat_align).abs() < 0.01,
                        "{}: BAS {}",
                        cell.text,
                        m.beat_align_score
                    );
                }
            }
        }
    }

    #[test]
    fn cells_with_a_slowest_tempo_strike_on_the_grid_from_it_and_not_below_it() {
        let on_grid = |cell: &Cell, bpm: f32| {
            let map = BeatMap::constant_tempo(f64::from(bpm), 80.0, 0.0, 4);
            (1..=5).all(|level| {
                let m = dance(cell, 4, &map, false, level).3;
                m.strikes_on_grid == m.strikes
            })
        };
        for cell in CELTIC.iter().filter(|c| c.slowest_bpm > 0.0) {
            let from = cell.slowest_bpm;
            assert!(!on_grid(cell, from - 10.0), "{} is on the grid at {} BPM", cell.text, from - 10.0);
            let mut bpm = from;
            while bpm <= 200.0 {
                assert!(on_grid(cell, bpm), "{} leaves the grid at {bpm} BPM", cell.text);
                bpm += 10.0;
            }
        }
    }

    #[test]
    fn cells_danced_half_time_strike_on_the_grid_where_they_say_so() {
        let fast = BeatMap::constant_tempo(160.0, 60.0, 0.0, 4);
        for cell in CELTIC {
            let on_grid = [140.0, 180.0].into_iter().all(|bpm| {
                let map = BeatMap::constant_tempo(bpm, 60.0, 0.0, 4);
                [1, 3, 5].into_iter().all(|level| {
                    let (_, warnings, _, m) = dance(cell, 4, &map, true, level);
                    assert!(warnings.iter().all(|w| w.message.contains("stands still")), "{}: {warnings:?}", cell.text);
                    m.strikes_on_grid == m.strikes
                })
            });
            let (_, _, _, m) = dance(cell, 4, &fast, true, 3);
            let measured = on_grid.then_some(m.beat_align_score as f32);
            let close = match (measured, cell.half_time_align) {
                (Some(a), Some(b)) => (a - b).abs() < 0.01,
                (a, b) => a == b,
            };
            assert!(close, "{}: half-time BAS {measured:?}", cell.text);
        }
    }
}
