//! The generator's vocabulary for the hip-hop style: "grooves", each the mappings of one
//! `.groove` interval (which moves the strong beats and the weak beats start, on which body
//! parts), danced for a bar at a time. The music decides when each move happens; a groove
//! decides what. No part is used under both attributes, so no move waits for a busy part, in
//! any metre (a two-beat move on weak beats that follow each other is danced within its beat).

use super::cells::Tier;

/// One interval's mappings, as the generator places them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Groove {
    /// The attribute blocks in the `.groove` notation.
    pub text: &'static str,
    /// How fast the body moves in it: the mean speed of the joints, metres per second, danced for
    /// four bars at 120 BPM in 4/4 with dynamics off (measured by the probe test, which checks
    /// this value). Its [`Tier`] follows from it.
    pub speed: f32,
    /// Its Beat Align Score danced alone for four bars at 120 BPM (the probe test measures it
    /// again and checks this value).
    pub beat_align: f32,
    /// The same in 3/4, where the weak beats follow each other (so its two-beat moves on weak
    /// beats are danced within a beat, and its strong-beat parts rest on the third beat).
    pub triple_align: f32,
}

const fn groove(text: &'static str, speed: f32, beat_align: f32, triple_align: f32) -> Groove {
    Groove { text, speed, beat_align, triple_align }
}

/// Below this joint speed (m/s) a groove is [`Tier::Soft`].
const SOFT_BELOW: f32 = 0.08;
/// From this joint speed (m/s) a groove is [`Tier::Loud`].
const LOUD_FROM: f32 = 0.25;

impl Groove {
    /// How many different moves its weak beats start: with one, weak beats that follow each
    /// other (in 5/4 or 7/4 several) would repeat one move beat after beat.
    pub fn weak_moves(&self) -> usize {
        let Some((_, weak)) = self.text.split_once("WEAK_BEAT") else { return 0 };
        let mut names: Vec<&str> = weak.split([',', ';']).filter_map(|m| m.split(':').next()).map(str::trim).collect();
        names.retain(|n| !n.is_empty());
        names.sort_unstable();
        names.dedup();
        names.len()
    }

    /// The music it suits, from its speed.
    pub fn tier(&self) -> Tier {
        Tier::of_speed(self.speed, SOFT_BELOW, LOUD_FROM)
    }
}

/// The hip-hop grooves, on the thesis rig's control names.
pub const HIPHOP: &[Groove] = &[
    groove("STRONG_BEAT HEADBOB: HeadCtrl; WEAK_BEAT TAP: LeftFootCtrl;", 0.0141, 0.814, 0.439),
    groove("STRONG_BEAT TAP: LeftFootCtrl; WEAK_BEAT HEADBOB: HeadCtrl;", 0.0141, 0.848, 0.387),
    groove("STRONG_BEAT HEADBOB: HeadCtrl; WEAK_BEAT UPDOWN: RightArmCtrl;", 0.0288, 0.836, 0.551),
    groove("STRONG_BEAT TAP: RightFootCtrl; WEAK_BEAT UPDOWN: LeftArmCtrl;", 0.0319, 0.836, 0.510),
    groove("STRONG_BEAT HEADBOB: HeadCtrl, TAP: LeftArmCtrl; WEAK_BEAT TAP: RightArmCtrl;", 0.0664, 0.837, 0.448),
    groove(
        "STRONG_BEAT BEND: HeadCtrl, UPDOWN: LeftArmCtrl; WEAK_BEAT TAP: LeftFootCtrl, UPDOWN: RightArmCtrl;",
        0.0700,
        0.837,
        0.542,
    ),
    groove("STRONG_BEAT UPDOWN: UpperBody; WEAK_BEAT HEADBOB: HeadCtrl;", 0.0942, 0.854, 0.284),
    groove(
        "STRONG_BEAT UPDOWN: UpperBody, HEADBOB: HeadCtrl; WEAK_BEAT TAP: RightFootCtrl, UPDOWN: LeftArmCtrl;",
        0.1156,
        0.836,
        0.443,
    ),
    groove(
        "STRONG_BEAT TAP: LeftFootCtrl, BEND: RightArmCtrl; WEAK_BEAT TAP: RightFootCtrl, BEND: LeftArmCtrl;",
        0.1269,
        0.837,
        0.438,
    ),
    groove(
        "STRONG_BEAT UPDOWN: UpperBody, TAP: LeftArmCtrl; WEAK_BEAT HEADBOB: HeadCtrl, TAP: RightArmCtrl;",
        0.1387,
        0.848,
        0.340,
    ),
    groove(
        "STRONG_BEAT TAP: LeftFootCtrl, UPDOWN: RightArmCtrl, BEND: LeftArmCtrl; WEAK_BEAT UPDOWN: UpperBody;",
        0.1600,
        0.848,
        0.535,
    ),
    groove(
        "STRONG_BEAT UPDOWN: UpperBody, BEND: RightArmCtrl, HEADBOB: HeadCtrl; WEAK_BEAT BEND: LeftArmCtrl, TAP: RightFootCtrl;",
        0.1957,
        0.837,
        0.373,
    ),
    groove(
        "STRONG_BEAT UPDOWN: UpperBody, LIFT: LeftFootCtrl; WEAK_BEAT BEND: RightArmCtrl, LIFT: RightFootCtrl;",
        0.2151,
        0.773,
        0.075,
    ),
    groove("STRONG_BEAT UPDOWN: UpperBody, HEADBOB: HeadCtrl; WEAK_BEAT LIFT: LeftArmCtrl;", 0.1183, 0.505, 0.170),
    groove(
        "STRONG_BEAT UPDOWN: UpperBody, BEND: LeftArmCtrl, TAP: RightArmCtrl; WEAK_BEAT SWAY: HeadCtrl;",
        0.1674,
        0.864,
        0.299,
    ),
    groove(
        "STRONG_BEAT BEND: UpperBody, UPDOWN: LeftArmCtrl; WEAK_BEAT TAP: RightFootCtrl, UPDOWN: RightArmCtrl;",
        0.2795,
        0.870,
        0.342,
    ),
    groove(
        "STRONG_BEAT BEND: UpperBody, TAP: RightArmCtrl; WEAK_BEAT BEND: LeftArmCtrl, TAP: LeftFootCtrl;",
        0.3213,
        0.864,
        0.325,
    ),
    groove(
        "STRONG_BEAT BEND: UpperBody, UPDOWN: RightArmCtrl, TAP: LeftArmCtrl; WEAK_BEAT TAP: LeftFootCtrl, HEADBOB: HeadCtrl;",
        0.2792,
        0.870,
        0.304,
    ),
    groove(
        "STRONG_BEAT BEND: UpperBody, UPDOWN: RightArmCtrl, HEADBOB: HeadCtrl; WEAK_BEAT TAP: RightFootCtrl, UPDOWN: LeftArmCtrl;",
        0.2849,
        0.870,
        0.342,
    ),
    groove(
        "STRONG_BEAT BEND: UpperBody, LIFT: LeftFootCtrl; WEAK_BEAT TAP: RightArmCtrl, LIFT: RightFootCtrl;",
        0.3473,
        0.870,
        0.295,
    ),
    groove(
        "STRONG_BEAT BEND: UpperBody, TAP: LeftFootCtrl; WEAK_BEAT LIFT: RightArmCtrl, TWIST: HeadCtrl;",
        0.2814,
        0.779,
        0.272,
    ),
    groove(
        "STRONG_BEAT BEND: UpperBody, TAP: LeftArmCtrl; WEAK_BEAT LIFT: RightFootCtrl, SWAY: RightArmCtrl;",
        0.3277,
        0.706,
        0.272,
    ),
    groove("STRONG_BEAT HEADBOB: HeadCtrl; WEAK_BEAT UPDOWN: UpperBody, BEND: RightArmCtrl;", 0.1488, 0.776, 0.453),
    groove("STRONG_BEAT BEND: RightArmCtrl; WEAK_BEAT UPDOWN: UpperBody, TAP: LeftFootCtrl;", 0.1467, 0.836, 0.486),
    groove("STRONG_BEAT UPDOWN: LeftArmCtrl, TAP: RightFootCtrl; WEAK_BEAT BEND: UpperBody;", 0.2731, 0.785, 0.495),
    groove("STRONG_BEAT TAP: LeftFootCtrl; WEAK_BEAT BEND: RightArmCtrl, UPDOWN: LeftArmCtrl;", 0.0868, 0.790, 0.496),
    groove(
        "STRONG_BEAT HEADBOB: HeadCtrl, TAP: RightFootCtrl; WEAK_BEAT BEND: LeftArmCtrl, UPDOWN: UpperBody;",
        0.1592,
        0.784,
        0.453,
    ),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::BeatMap;
    use crate::choreo::primitives::hiphop::GrooveRegistry;
    use crate::choreo::style::StyleCatalog;
    use crate::choreo::{CompileSettings, GrooveSettings, compile_groove};
    use crate::script::resolve_groove;

    #[test]
    fn every_groove_compiles_keeps_the_feet_on_the_floor_and_moves_as_its_table_says() {
        let map = BeatMap::constant_tempo(120.0, 60.0, 0.0, 4);
        // The four bars the groove is danced in.
        let four_bars = BeatMap::constant_tempo(120.0, 8.0, 0.0, 4);
        let registry = GrooveRegistry::hiphop();
        for groove in HIPHOP {
            // Four bars of it, then something else, so its last moves are laid as in a dance.
            let text = format!("START BAR 1 {}\nSTART BAR 5 STRONG_BEAT HEADBOB: HeadCtrl;\n", groove.text);
            let plan = resolve_groove("groove.groove", &text, &StyleCatalog::hiphop());
            assert!(plan.diagnostics.is_empty(), "{}: {:?}", groove.text, plan.diagnostics);
            // One move of a name per attribute, so no move runs on from part to part.
            for mapping in &plan.value.intervals[0].mappings {
                let mut names: Vec<&str> = mapping.moves.iter().map(|m| m.name.as_str()).collect();
                names.sort_unstable();
                assert!(names.windows(2).all(|w| w[0] != w[1]), "{}: a move twice in a block", groove.text);
            }
            let settings = GrooveSettings {
                compile: CompileSettings { dynamics: false, ..CompileSettings::default() },
                ..GrooveSettings::default()
            };
            // In 3/4 too, where the weak beats follow each other.
            let waltz = BeatMap::constant_tempo(120.0, 60.0, 0.0, 3);
            let (triple, warnings) = compile_groove(&plan.value, &waltz, &registry, &settings);
            assert!(warnings.is_empty(), "{} in 3/4: {warnings:?}", groove.text);
            let four_triple_bars = BeatMap::constant_tempo(120.0, 6.0, 0.0, 3);
            let clip = crate::export::bake(&triple.timeline, 6.0, 60.0).unwrap();
            let m = crate::export::measure(&clip, &triple.timeline, &four_triple_bars, &|_| false);
            let bas = m.beat_align_score as f32;
            assert!((bas - groove.triple_align).abs() < 0.01, "{} in 3/4: BAS {bas}", groove.text);
            let (compiled, warnings) = compile_groove(&plan.value, &map, &registry, &settings);
            assert!(warnings.is_empty(), "{}: {warnings:?}", groove.text);
            let timeline = &compiled.timeline;
            let clip = crate::export::bake(timeline, 8.0, 60.0).unwrap();
            let m = crate::export::measure(&clip, timeline, &four_bars, &|_| false);
            assert!(m.planted_drift < 1e-4, "{}: a planted foot slides {} m", groove.text, m.planted_drift);
            assert!(m.lowest_foot > -1e-4, "{}: a foot goes {} m below the floor", groove.text, m.lowest_foot);
            assert!(m.backward_knee < 1e-3, "{}: a knee bends backwards", groove.text);
            assert_eq!(m.strikes_on_grid, m.strikes, "{}: a foot lands off the beat grid", groove.text);
            let speed = m.bar_speed.iter().sum::<f32>() / m.bar_speed.len() as f32;
            assert!((speed / groove.speed - 1.0).abs() < 0.02, "{}: speed {speed}", groove.text);
            assert!(
                (m.beat_align_score as f32 - groove.beat_align).abs() < 0.01,
                "{}: BAS {}",
                groove.text,
                m.beat_align_score
            );
        }
    }
}
