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
}

const fn cell(text: &'static str, beats: u32, travels: bool, speed: f32, beat_align: f32) -> Cell {
    Cell { text, beats, speed, travels, beat_align }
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
    cell("HEELSUP; HEELSDOWN;", 1, false, 0.206, 0.493),
    cell("STAMP: Front; STAMP: Back;", 1, false, 0.139, 0.029),
    cell("ZIGZAG 2;", 2, false, 0.186, 0.690),
    cell("CLICKZIGZAG; STAMP: Front;", 2, false, 0.279, 0.006),
    cell("STEPFORWARD; STEPBACK;", 1, true, 0.630, 0.493),
    cell("SIDESTEP; STEPFORWARD; SIDESTEP; STEPBACK;", 3, true, 0.413, 0.345),
    cell("SHUFFLEHOPBACK; STEPFORWARD;", 2, false, 0.480, 0.014),
    cell("CUT; CUTBACK;", 2, false, 0.724, 0.172),
    cell("KNEEBENDHOP 2; HOP 2;", 4, false, 0.713, 0.073),
    cell("KNEEBENDHOP; STAMP: Front;", 2, false, 0.461, 0.013),
    cell("SIDESTEP; STEPFORWARD; SIDESTEP; STEPBACK; HOP 2;", 4, true, 0.597, 0.488),
    cell("FRONTCLICKJUMP 2;", 4, false, 0.602, 0.020),
    cell("TURN: Right 4; HOP;", 2, false, 1.843, 0.029),
    cell("TURN: Left 4; HOP;", 2, false, 1.802, 0.029),
    cell("FRONTCLICKJUMP; CUT; CUTBACK;", 4, false, 0.663, 0.164),
    cell("CUT 2; CUTBACK 2;", 4, false, 0.724, 0.209),
    cell("SHUFFLEHOPBACK; STEPFORWARD; FRONTCLICKJUMP;", 4, false, 0.541, 0.036),
    cell("FRONTCLICKJUMP; TURN: Right 4; HOP;", 4, false, 1.223, 0.222),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::BeatMap;
    use crate::choreo::style::StyleCatalog;
    use crate::choreo::{CompileSettings, PrimitiveRegistry, compile};
    use crate::script::{ResolveOptions, resolve_dance};

    #[test]
    fn every_cell_keeps_the_dancer_on_its_spot_and_within_the_foot_rules() {
        let map = BeatMap::constant_tempo(120.0, 60.0, 0.0, 4);
        let registry = PrimitiveRegistry::celtic();
        for cell in CELTIC {
            // Once (its length and the foot in front), and four times (what it leaves behind).
            for reps in [1, 4] {
                let text = format!("START BAR 1\n{}\n", vec![cell.text; reps].join(" "));
                let plan = resolve_dance("cell.dance", &text, &StyleCatalog::celtic(), ResolveOptions::default());
                assert!(plan.diagnostics.is_empty(), "{}: {:?}", cell.text, plan.diagnostics);
                let settings = CompileSettings { dynamics: false, ..CompileSettings::default() };
                let (timeline, warnings) = compile(&plan.value, &map, &registry, &settings);
                let rules: Vec<_> = warnings.iter().filter(|w| !w.message.contains("stands still")).collect();
                assert!(rules.is_empty(), "{}: {rules:?}", cell.text);
                let end = f64::from(reps as u32 * cell.beats) * 0.5;
                let last = timeline.moves.last().unwrap();
                assert!((last.end.max(last.slot_end) - end).abs() < 1e-9, "{}: {} beats", cell.text, cell.beats);
                let (before, after) = (timeline.initial, timeline.foot_state_at(end + 0.01));
                let centre = |f: &crate::choreo::FootState| (f.planted[0].position + f.planted[1].position) * 0.5;
                assert!((centre(&after) - centre(&before)).length() < 1e-3, "{} drifts", cell.text);
                assert_eq!(after.front, before.front, "{}", cell.text);
                let turns = (after.facing - before.facing) / std::f32::consts::TAU;
                assert!((turns - turns.round()).abs() < 1e-4, "{} turns {turns}", cell.text);
                if reps == 4 {
                    let clip = crate::export::bake(&timeline, end + 0.5, 60.0).unwrap();
                    let slides = |m: &crate::choreo::TimedMove| registry.get(&m.name).is_some_and(|p| p.slides_foot());
                    let m = crate::export::measure(&clip, &timeline, &map, &slides);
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
}
