//! Compiling dancers' timelines, shared: every dancer with the same script,
//! character, song grid, offset and settings gets the same `Arc<Timeline>`, so
//! a troupe of a thousand copies costs one compile and no per-dancer clones.

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};

use super::props::attach_props;
use super::script_errors::ScriptWarning;
use super::{
    Choreography, DanceProps, DanceScript, DanceSource, DanceStyles, Dancer, GrooveScript, ScriptErrors, Troupe,
};
use crate::MusicDanceSettings;
use crate::analysis::BeatMap;
use crate::choreo::generate::{GenerateOptions, Relation, Style, generate};
use crate::choreo::groove::SceneMotion;
use crate::choreo::primitives::hiphop::GrooveRegistry;
use crate::choreo::style::StyleRegistry;
use crate::choreo::{
    CompileSettings, GrooveSettings, PrimitiveRegistry, Timeline, Warning, compile, compile_groove, idle_warnings,
};
use crate::script::{CharacterPlan, DancePlan, GroovePlan};
use crate::song::{LiveBeats, SongPlayer, SongSpawnOrder};

/// What a timeline was compiled from.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct TimelineKey {
    script: ScriptId,
    beat_map: AssetId<BeatMap>,
    /// `f64::to_bits` of the offset and of the leg length, so the key can hash.
    offset_bits: u64,
    leg_bits: u32,
    dynamics: Option<bool>,
    /// The settings compiling reads (`f64::to_bits` of the START frame rate).
    fps_bits: u64,
    snap_starts: bool,
    seed: u64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum ScriptId {
    Character(AssetId<Troupe>, u32),
    Dance(AssetId<DanceScript>),
    Groove(AssetId<GrooveScript>),
    /// A generated troupe's character: the options that decide its scripts, and the character.
    Generated((u64, u32, Relation, Style), u32),
}

/// A plan to compile: a sequence (Celtic compiler) or a mapping (groove compiler).
enum Plan<'a> {
    Dance(&'a DancePlan),
    Groove(&'a GroovePlan),
}

impl<'a> Plan<'a> {
    /// What a character of a master script dances: its mapping script, else its sequence.
    fn of(c: &'a CharacterPlan) -> Self {
        c.groove.as_ref().map_or(Plan::Dance(&c.dance), Plan::Groove)
    }
}

/// Where a dancer's plan comes from: a loaded script (with its `DYNAMICS:` and `OFFSET:`), or
/// the generator, which writes it only when no compiled timeline matches.
enum PlanSource<'a> {
    Script(Plan<'a>, ScriptSettings),
    Generated(&'a GenerateOptions, u32),
}

/// Compiled timelines by what they were compiled from, kept while a dancer uses them.
#[derive(Resource, Default)]
pub struct TimelineCache {
    timelines: HashMap<TimelineKey, Arc<Timeline>>,
    /// The props' motion of groove dances, by the same key.
    scenes: HashMap<TimelineKey, Arc<SceneMotion>>,
    /// Dances being written for their songs on the async compute pool (`None`: the troupe
    /// has no such character).
    generating: HashMap<TimelineKey, Task<Option<Compiled>>>,
}

/// A timeline as the compiler made it, with its warnings and a groove's scene objects.
struct Compiled {
    timeline: Timeline,
    warnings: Vec<Warning>,
    scene: Option<SceneMotion>,
}

/// The dancer's and the plugin's settings a compile takes.
#[derive(Clone, Copy)]
struct CompileFor {
    fps: f64,
    dynamics: Option<bool>,
    leg_length: f32,
    offset_beats: f64,
    snap_starts: bool,
    seed: u64,
}

/// What a master script says of one character (a lone script: dynamics on, no offset, no
/// mirror).
#[derive(Clone, Copy)]
struct ScriptSettings {
    dynamics: bool,
    offset_beats: f64,
    mirror: bool,
}

impl ScriptSettings {
    const ALONE: Self = Self { dynamics: true, offset_beats: 0.0, mirror: false };

    fn of(c: &CharacterPlan) -> Self {
        Self { dynamics: c.dynamics, offset_beats: c.offset_beats, mirror: c.mirror }
    }
}

/// Compiles `plan` on `beat_map`; `script` is what the script says of the character.
fn compile_plan(
    plan: Plan<'_>,
    script: ScriptSettings,
    beat_map: &BeatMap,
    primitives: &PrimitiveRegistry,
    grooves: &GrooveRegistry,
    own: CompileFor,
) -> Compiled {
    let compile_settings = CompileSettings {
        fps: own.fps,
        dynamics: own.dynamics.unwrap_or(script.dynamics),
        leg_length: own.leg_length,
        offset_beats: own.offset_beats + script.offset_beats,
        mirror: script.mirror,
        snap_starts: own.snap_starts,
        ..default()
    };
    let (timeline, mut warnings, scene) = match plan {
        Plan::Dance(plan) => {
            let (timeline, warnings) = compile(plan, beat_map, primitives, &compile_settings);
            (timeline, warnings, None)
        }
        Plan::Groove(plan) => {
            let groove_settings = GrooveSettings { compile: compile_settings, seed: own.seed, ..default() };
            let (groove, warnings) = compile_groove(plan, beat_map, grooves, &groove_settings);
            info!("groove compiled with RANDOM seed {}", groove.seed);
            (groove.timeline, warnings, Some(groove.scene))
        }
    };
    warnings.extend(idle_warnings(&timeline, beat_map));
    Compiled { timeline, warnings, scene }
}

/// The registries a compile reads, shared with the tasks that compile off the main thread.
#[derive(Clone)]
struct Registries {
    styles: Arc<StyleRegistry>,
    primitives: Arc<PrimitiveRegistry>,
    grooves: Arc<GrooveRegistry>,
}

/// Writes the troupe `options` describe for `beat_map` and compiles dancer `character`'s part.
fn generate_and_compile(
    beat_map: &BeatMap,
    options: &GenerateOptions,
    character: u32,
    registries: &Registries,
    own: CompileFor,
) -> Option<Compiled> {
    let troupe = generate(beat_map, "generated", options).resolve(&registries.styles).value;
    let c = troupe.characters.iter().find(|c| c.id == character)?;
    Some(compile_plan(Plan::of(c), ScriptSettings::of(c), beat_map, &registries.primitives, &registries.grooves, own))
}

impl TimelineCache {
    /// How many distinct timelines are compiled.
    pub fn len(&self) -> usize {
        self.timelines.len()
    }

    /// Whether no timeline is compiled.
    pub fn is_empty(&self) -> bool {
        self.timelines.is_empty()
    }

    /// Whether a dance is being written on the async compute pool.
    pub fn is_generating(&self) -> bool {
        !self.generating.is_empty()
    }
}

/// Drops compiled timelines of scripts that changed, so dancers pick up the new dance.
pub(crate) fn forget_changed_scripts(
    mut cache: ResMut<TimelineCache>,
    mut troupes: MessageReader<AssetEvent<Troupe>>,
    mut dances: MessageReader<AssetEvent<DanceScript>>,
    mut grooves: MessageReader<AssetEvent<GrooveScript>>,
) {
    for event in grooves.read() {
        if let AssetEvent::Modified { id } | AssetEvent::Removed { id } = event {
            cache.timelines.retain(|key, _| key.script != ScriptId::Groove(*id));
            cache.scenes.retain(|key, _| key.script != ScriptId::Groove(*id));
        }
    }
    for event in troupes.read() {
        if let AssetEvent::Modified { id } | AssetEvent::Removed { id } = event {
            cache.timelines.retain(|key, _| !matches!(key.script, ScriptId::Character(t, _) if t == *id));
        }
    }
    for event in dances.read() {
        if let AssetEvent::Modified { id } | AssetEvent::Removed { id } = event {
            cache.timelines.retain(|key, _| key.script != ScriptId::Dance(*id));
        }
    }
}

/// Whether anything a timeline depends on changed this frame (scripts, beat maps,
/// dancers, songs' beat sources, the plugin's settings): otherwise, unless a dance is being
/// written ([`dances_being_written`]), assigning timelines is skipped.
pub(crate) fn timelines_may_change(
    settings: Res<MusicDanceSettings>,
    mut troupes: MessageReader<AssetEvent<Troupe>>,
    mut dances: MessageReader<AssetEvent<DanceScript>>,
    mut grooves: MessageReader<AssetEvent<GrooveScript>>,
    mut beat_maps: MessageReader<AssetEvent<BeatMap>>,
    dancers: Query<(), Changed<Dancer>>,
    songs: Query<(), Changed<SongPlayer>>,
) -> bool {
    // Read every reader (no short-circuit), so old events are not seen again next frame.
    let events = troupes.read().count() + dances.read().count() + grooves.read().count() + beat_maps.read().count();
    events > 0 || !dancers.is_empty() || !songs.is_empty() || settings.is_changed()
}

/// Whether a generated dance is being written on the async compute pool (its dancers wait
/// for it).
pub(crate) fn dances_being_written(cache: Res<TimelineCache>) -> bool {
    cache.is_generating()
}

/// Gives every dancer the timeline for its current key, compiling it once if needed (a
/// generated dance is written and compiled on the async compute pool: the dancer waits in
/// its first pose, or dances on, until it is ready). A dancer already dancing gets the new one
/// as `pending` (taken at its next move boundary).
#[allow(clippy::too_many_arguments)]
pub(crate) fn assign_timelines(
    mut commands: Commands,
    mut cache: ResMut<TimelineCache>,
    mut errors: ResMut<ScriptErrors>,
    server: Res<AssetServer>,
    settings: Res<MusicDanceSettings>,
    styles: Res<DanceStyles>,
    troupes: Res<Assets<Troupe>>,
    dances: Res<Assets<DanceScript>>,
    grooves: Res<Assets<GrooveScript>>,
    beat_maps: Res<Assets<BeatMap>>,
    order: Res<SongSpawnOrder>,
    songs: Query<(&SongPlayer, Option<&LiveBeats>)>,
    mut dancers: Query<(Entity, &Dancer, &mut Choreography, Option<&DanceProps>)>,
) {
    let first_song = order.first();
    // The keys of the dances being written that a dancer still wants.
    let mut waiting: HashSet<TimelineKey> = HashSet::new();
    for (entity, dancer, mut choreography, props) in &mut dancers {
        let song = dancer.followed_song(first_song).and_then(|song| songs.get(song).ok());
        let Some(grid) = song.and_then(|(player, live)| player.dance_grid(live)) else { continue };
        let Some(beat_map) = beat_maps.get(grid) else { continue };
        let (script, source) = match &dancer.script {
            DanceSource::Troupe { troupe, character } => {
                let Some(troupe_asset) = troupes.get(troupe) else { continue };
                let Some(c) = troupe_asset.plan.characters.iter().find(|c| c.id == *character) else { continue };
                let plan = PlanSource::Script(Plan::of(c), ScriptSettings::of(c));
                (ScriptId::Character(troupe.id(), *character), plan)
            }
            DanceSource::Dance(dance) => {
                let Some(asset) = dances.get(dance) else { continue };
                (ScriptId::Dance(dance.id()), PlanSource::Script(Plan::Dance(&asset.plan), ScriptSettings::ALONE))
            }
            DanceSource::Groove(groove) => {
                let Some(asset) = grooves.get(groove) else { continue };
                (ScriptId::Groove(groove.id()), PlanSource::Script(Plan::Groove(&asset.plan), ScriptSettings::ALONE))
            }
            DanceSource::Generated { options, character } => {
                (ScriptId::Generated(options.script_key(), *character), PlanSource::Generated(options, *character))
            }
        };
        let key = TimelineKey {
            script,
            beat_map: grid.id(),
            offset_bits: dancer.offset_beats.to_bits(),
            leg_bits: dancer.leg_length.to_bits(),
            dynamics: dancer.dynamics,
            fps_bits: settings.start_frame_rate.to_bits(),
            snap_starts: settings.snap_starts,
            seed: settings.seed,
        };
        let cached = cache.timelines.contains_key(&key);
        if cached && choreography.key.as_ref() == Some(&key) {
            continue;
        }
        let timeline = if let Some(timeline) = cache.timelines.get(&key) {
            timeline.clone()
        } else {
            // Compiled here, on a miss only: every dancer of the same key shares it.
            let own = CompileFor {
                fps: settings.start_frame_rate,
                dynamics: dancer.dynamics,
                leg_length: dancer.leg_length,
                offset_beats: dancer.offset_beats,
                snap_starts: settings.snap_starts,
                seed: settings.seed,
            };
            let Compiled { timeline, warnings, scene } = match source {
                PlanSource::Script(plan, script) => {
                    compile_plan(plan, script, beat_map, &styles.primitives, &styles.grooves, own)
                }
                PlanSource::Generated(options, character) => {
                    waiting.insert(key.clone());
                    let Some(task) = cache.generating.get_mut(&key) else {
                        let (map, options) = (beat_map.clone(), options.clone());
                        let registries = Registries {
                            styles: styles.styles(),
                            primitives: styles.primitives.clone(),
                            grooves: styles.grooves.clone(),
                        };
                        let task = AsyncComputeTaskPool::get()
                            .spawn(async move { generate_and_compile(&map, &options, character, &registries, own) });
                        cache.generating.insert(key.clone(), task);
                        continue;
                    };
                    let Some(done) = check_ready(task) else { continue };
                    cache.generating.remove(&key);
                    let Some(compiled) = done else {
                        warn!("a generated troupe of {} dancers has no character {character}", options.dancers);
                        continue;
                    };
                    compiled
                }
            };
            if let Some(scene) = scene {
                cache.scenes.insert(key.clone(), Arc::new(scene));
            }
            let asset_path = |path: Option<bevy::asset::AssetPath>| {
                path.map_or_else(|| "(a script added in code)".to_string(), |p| p.to_string())
            };
            let (path, character) = match dancer.script {
                DanceSource::Troupe { ref troupe, character } => {
                    (asset_path(server.get_path(troupe.id())), Some(character))
                }
                DanceSource::Dance(ref dance) => (asset_path(server.get_path(dance.id())), None),
                DanceSource::Groove(ref groove) => (asset_path(server.get_path(groove.id())), None),
                DanceSource::Generated { character, .. } => ("(generated for the song)".to_string(), Some(character)),
            };
            let who = character.map(|c| format!("character {c}: ")).unwrap_or_default();
            let messages: Vec<String> = warnings
                .iter()
                .map(|w| {
                    let place = w.origin.first().map(|o| format!("{}:{}:{}: ", o.file, o.line, o.column));
                    format!("{}{who}{}", place.unwrap_or_default(), w.message)
                })
                .collect();
            for message in &messages {
                warn!("{message}");
            }
            errors.set_warnings(ScriptWarning { path, character, messages });
            let timeline = Arc::new(timeline);
            cache.timelines.insert(key.clone(), timeline.clone());
            timeline
        };
        if let Some(scene) = cache.scenes.get(&key)
            && props.is_none_or(|p| !Arc::ptr_eq(&p.scene, scene))
        {
            attach_props(&mut commands, entity, scene.clone(), props);
        }
        if choreography.timeline.is_none() {
            commands.entity(entity).insert(timeline.foot_state_at(f64::NEG_INFINITY));
            choreography.timeline = Some(timeline);
            choreography.fresh = true;
        } else {
            choreography.pending = Some(timeline);
        }
        choreography.key = Some(key);
    }
    // A dance no dancer waits for any more (its song or options changed) is not finished.
    cache.generating.retain(|key, _| waiting.contains(key));
}

/// Drops the timelines no dancer dances any more or takes at its next move boundary (the
/// cache holds the only `Arc`): a game that changes songs and scripts for hours keeps no more
/// than its dancers use. A few map entries a frame; allocates nothing.
pub(crate) fn forget_unused_timelines(mut cache: ResMut<TimelineCache>) {
    if cache.timelines.values().all(|timeline| Arc::strong_count(timeline) > 1) {
        return;
    }
    cache.timelines.retain(|_, timeline| Arc::strong_count(timeline) > 1);
    let TimelineCache { timelines, scenes, .. } = &mut *cache;
    scenes.retain(|key, _| timelines.contains_key(key));
}
