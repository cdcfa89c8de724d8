//! Compiling a whole master script: each character with the compiler its script needs (a
//! sequence script with the Celtic compiler, a mapping script with the hip-hop one), each with
//! its own `DYNAMICS`, `OFFSET` and `MIRROR`.

use std::sync::Arc;

use super::compile::{CompileSettings, Warning, compile};
use super::groove::{GrooveSettings, SceneMotion, compile_groove};
use super::primitives::PrimitiveRegistry;
use super::primitives::hiphop::GrooveRegistry;
use super::timeline::Timeline;
use crate::analysis::BeatMap;
use crate::script::{CharacterPlan, TroupePlan};

/// The primitives both compilers read: the Celtic ones for sequence scripts, the hip-hop ones
/// for mapping scripts. Cheap to clone (shared).
#[derive(Clone)]
pub struct Compilers {
    /// The Celtic compiler's primitives.
    pub primitives: Arc<PrimitiveRegistry>,
    /// The hip-hop compiler's primitives.
    pub grooves: Arc<GrooveRegistry>,
}

impl Compilers {
    /// The built-in primitives of both styles.
    pub fn builtin() -> Self {
        Self { primitives: Arc::new(PrimitiveRegistry::celtic()), grooves: Arc::new(GrooveRegistry::hiphop()) }
    }
}

impl Default for Compilers {
    fn default() -> Self {
        Self::builtin()
    }
}

/// One compiled character of a troupe.
#[derive(Clone, Debug, PartialEq)]
pub struct CompiledCharacter {
    /// The number after `CHARACTER` in the master script.
    pub id: u32,
    /// The character's compiled dance.
    pub timeline: Timeline,
    /// What the compiler could not do as written for this character.
    pub warnings: Vec<Warning>,
    /// The scene objects (drum, drumsticks) of a character dancing a mapping script.
    pub scene: Option<SceneMotion>,
}

/// Compiles one character: `settings` with the character's own `DYNAMICS`, `OFFSET` (added)
/// and `MIRROR` (a mirrored character in mirrored settings is as written); `seed` is the seed of
/// a mapping script's RANDOM blocks.
pub fn compile_character(
    character: &CharacterPlan,
    beats: &BeatMap,
    compilers: &Compilers,
    settings: &CompileSettings,
    seed: u64,
) -> CompiledCharacter {
    let settings = CompileSettings {
        dynamics: character.dynamics,
        offset_beats: settings.offset_beats + character.offset_beats,
        mirror: settings.mirror != character.mirror,
        ..settings.clone()
    };
    let id = character.id;
    match &character.groove {
        Some(groove) => {
            let groove_settings = GrooveSettings { compile: settings, seed, ..GrooveSettings::default() };
            let (compiled, warnings) = compile_groove(groove, beats, &compilers.grooves, &groove_settings);
            CompiledCharacter { id, timeline: compiled.timeline, warnings, scene: Some(compiled.scene) }
        }
        None => {
            let (timeline, warnings) = compile(&character.dance, beats, &compilers.primitives, &settings);
            CompiledCharacter { id, timeline, warnings, scene: None }
        }
    }
}

/// Compiles every character of a troupe ([`compile_character`]).
pub fn compile_troupe(
    troupe: &TroupePlan,
    beats: &BeatMap,
    compilers: &Compilers,
    settings: &CompileSettings,
    seed: u64,
) -> Vec<CompiledCharacter> {
    troupe.characters.iter().map(|c| compile_character(c, beats, compilers, settings, seed)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::choreo::style::StyleRegistry;
    use crate::script::{MemorySource, ResolveOptions, resolve_troupe};

    fn troupe(master: &str, files: &[(&str, &str)]) -> TroupePlan {
        let source = files.iter().fold(MemorySource::new(), |s, (path, text)| s.with(*path, *text));
        let resolved =
            resolve_troupe("t.troupe", master, &source, &StyleRegistry::builtin(), ResolveOptions::default());
        assert!(resolved.diagnostics.is_empty(), "{}", resolved.render_diagnostics());
        resolved.value
    }

    #[test]
    fn characters_use_their_own_dynamics_and_offset() {
        let mut map = BeatMap::constant_tempo(120.0, 10.0, 0.0, 4);
        map.dynamics.levels.iter_mut().for_each(|l| *l = 5);
        let plan = troupe(
            "CHARACTER 1 DYNAMICS: on; CHARACTER 2 DYNAMICS: off, OFFSET: 2;\nMAPPING CHARACTER 1: hop, CHARACTER 2: hop;",
            &[("hop.dance", "HOP;")],
        );
        let compiled = compile_troupe(&plan, &map, &Compilers::builtin(), &CompileSettings::default(), 1);
        assert_eq!(compiled.len(), 2);
        assert_eq!((compiled[0].id, compiled[0].timeline.moves[0].level), (1, 5));
        assert_eq!(compiled[1].timeline.moves[0].level, 3);
        assert!((compiled[1].timeline.moves[0].start - 1.0).abs() < 1e-9, "two beats later at 120 BPM");
        assert!(compiled.iter().all(|c| c.scene.is_none()));
    }

    #[test]
    fn a_hiphop_character_dances_its_mapping_script_with_its_offset_and_mirror() {
        let map = BeatMap::constant_tempo(120.0, 10.0, 0.0, 4);
        let groove = "START BAR 1 STRONG_BEAT LIFT: LeftFootCtrl; WEAK_BEAT SWAY: UpperBody;";
        let plan = troupe(
            "CHARACTER 1 STYLE: hiphop; CHARACTER 2 STYLE: hiphop, OFFSET: 1, MIRROR: on;\n\
             MAPPING CHARACTER 1: steps, CHARACTER 2: steps;",
            &[("steps.groove", groove)],
        );
        assert!(plan.characters.iter().all(|c| c.groove.is_some() && c.dance.file == "steps.groove"));
        let compiled = compile_troupe(&plan, &map, &Compilers::builtin(), &CompileSettings::default(), 1);
        assert!(compiled.iter().all(|c| c.warnings.is_empty() && c.scene.is_some()), "{:?}", compiled[1].warnings);
        let (first, second) = (&compiled[0].timeline, &compiled[1].timeline);
        assert_eq!((first.moves[0].name.as_str(), first.moves[0].start), ("LIFT", 0.0));
        // One beat later: the strong-beat lift falls on the weak beat, half a second on.
        assert_eq!((second.moves[0].name.as_str(), second.moves[0].start), ("LIFT", 0.5));
        assert!(second.mirrored && !first.mirrored);
        // The mirrored voice, half a second later, is the first one's mirror image.
        for k in 0..12 {
            let t = 1.0 + 0.3 * f64::from(k);
            assert_eq!(second.sample(t + 0.5), first.sample(t).mirrored(), "at {t} s");
        }
    }
}
