//! The dancer entity: which script it dances, to which song, and the state the
//! systems keep for it.

use std::sync::Arc;

use bevy::ecs::component::{Component, Mutable, StorageType};
use bevy::prelude::*;

use super::{DanceScript, GrooveScript, Troupe};
use crate::choreo::generate::GenerateOptions;
use crate::choreo::{FootState, SampleCursor, TimedMove, Timeline};
use crate::motion::{Controls, JointTransform};

/// Makes an entity dance. Its `Transform` places the dancer on the stage; the
/// choreography moves it from there.
///
/// ```no_run
/// # use bevy::prelude::*;
/// # use bevy_music_dance::prelude::*;
/// fn spawn(mut commands: Commands, assets: Res<AssetServer>) {
///     let troupe = assets.load("troupes/reel.troupe");
///     commands.spawn((Dancer::character(troupe, 1), Transform::from_xyz(-1.0, 0.0, 0.0)));
/// }
/// ```
#[derive(Component, Reflect, Clone, Debug)]
#[reflect(Component, Debug, Clone)]
#[require(Choreography, DancerControls, DancerPose, Transform)]
pub struct Dancer {
    /// The script it dances.
    pub script: DanceSource,
    /// Start this many beats later than the script says (a canon).
    pub offset_beats: f64,
    /// Overrides the script's `DYNAMICS: on|off`.
    pub dynamics: Option<bool>,
    /// The song entity to follow; `None` follows the first [`SongPlayer`](crate::song::SongPlayer)
    /// spawned that is still there ([`SongSpawnOrder`](crate::song::SongSpawnOrder)).
    pub song: Option<Entity>,
    /// Leg length in metres: every distance of the dance scales with it.
    pub leg_length: f32,
}

/// Which script a dancer performs.
#[derive(Reflect, Clone, Debug, PartialEq)]
#[reflect(Debug, PartialEq, Clone)]
pub enum DanceSource {
    /// One character of a master script.
    Troupe {
        /// The `.troupe` master script.
        troupe: Handle<Troupe>,
        /// The number after `CHARACTER` in it.
        character: u32,
    },
    /// A sequence script on its own.
    Dance(Handle<DanceScript>),
    /// A hip-hop mapping script, mapped onto the song's strong and weak beats and dynamics.
    Groove(Handle<GrooveScript>),
    /// A dance the generator writes for the song ([`generate`](crate::choreo::generate::generate))
    /// once its beat map is known, and writes again when the song changes.
    Generated {
        /// What to generate: the troupe's size, how its dancers relate, the seed.
        options: GenerateOptions,
        /// Which dancer of the generated troupe this is (1 = the first; in call and response, the lead).
        character: u32,
    },
}

impl Dancer {
    fn new(script: DanceSource) -> Self {
        Self { script, offset_beats: 0.0, dynamics: None, song: None, leg_length: crate::motion::DEFAULT_LEG_LENGTH }
    }

    /// Character `character` (the number after `CHARACTER`) of a troupe.
    pub fn character(troupe: Handle<Troupe>, character: u32) -> Self {
        Self::new(DanceSource::Troupe { troupe, character })
    }

    /// A `.dance` script on its own.
    pub fn dance(script: Handle<DanceScript>) -> Self {
        Self::new(DanceSource::Dance(script))
    }

    /// A `.groove` hip-hop mapping script.
    pub fn groove(script: Handle<GrooveScript>) -> Self {
        Self::new(DanceSource::Groove(script))
    }

    /// A dancer with no script: it dances what the generator writes for its song (the Celtic
    /// style, every dancer of the app in unison with the same seed).
    pub fn auto() -> Self {
        Self::generated(GenerateOptions { dancers: 1, ..GenerateOptions::default() }, 1)
    }

    /// Dancer `character` (1 = the first) of a troupe the generator writes for the song with
    /// `options`: e.g. the four dancers of a canon each spawn with their own number.
    pub fn generated(options: GenerateOptions, character: u32) -> Self {
        Self::new(DanceSource::Generated { options, character })
    }

    /// The song entity this dancer follows, given the app's first song (see [`Dancer::song`]).
    pub fn followed_song(&self, first_song: Option<Entity>) -> Option<Entity> {
        self.song.or(first_song)
    }

    /// Starts `beats` beats later than the script says (a canon).
    pub fn with_offset_beats(mut self, beats: f64) -> Self {
        self.offset_beats = beats;
        self
    }

    /// Follows the song entity `song` instead of the first one.
    pub fn with_song(mut self, song: Entity) -> Self {
        self.song = Some(song);
        self
    }

    /// Turns dynamics (moves growing with the music's loudness) on or off, whatever the script says.
    pub fn with_dynamics(mut self, on: bool) -> Self {
        self.dynamics = Some(on);
        self
    }

    /// A dancer of this leg length, metres (every distance of the dance scales with it).
    pub fn with_leg_length(mut self, metres: f32) -> Self {
        self.leg_length = metres;
        self
    }
}

/// The compiled dance a dancer follows and where it is in it.
#[derive(Component, Reflect, Clone, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct Choreography {
    #[reflect(ignore)]
    pub(crate) timeline: Option<Arc<Timeline>>,
    /// A newer compile (after a script or beat map changed), taken at the next move boundary.
    #[reflect(ignore)]
    pub(crate) pending: Option<Arc<Timeline>>,
    #[reflect(ignore)]
    pub(crate) key: Option<super::timelines::TimelineKey>,
    /// Index of the latest move that has started.
    pub(crate) current: Option<usize>,
    /// Index of the first started move whose end has not been reported.
    pub(crate) next_to_end: usize,
    /// The timeline was just (re)assigned: moves before the current frame are not reported.
    pub(crate) fresh: bool,
    /// Song time of the last update.
    pub(crate) time: f64,
    /// Where the last sample was in each track (a hint that makes the next one O(1)).
    #[reflect(ignore)]
    pub(crate) cursor: SampleCursor,
}

impl Choreography {
    /// The timeline being danced (none until the script and the beat map are ready).
    pub fn timeline(&self) -> Option<&Arc<Timeline>> {
        self.timeline.as_ref()
    }

    /// The latest move that has started.
    pub fn current_move(&self) -> Option<&TimedMove> {
        Some(&self.timeline.as_ref()?.moves[self.current?])
    }

    /// The song time the dancer was last posed at, seconds.
    pub fn time(&self) -> f64 {
        self.time
    }
}

/// Put this on a dancer to take it over: while it is there the plugin neither samples the
/// dancer's timeline nor reports its moves, and the game writes [`DancerControls`] itself
/// (a walk, a cut-scene pose); the rig is still solved from them. Removed, the dancer
/// dances on from the song's current time, without reporting the moves it missed.
#[derive(Component, Reflect, Clone, Copy, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct DanceOnHold;

/// Every rig control of the dancer at the current song time (the thesis's
/// `LeftLegCtrl`, `upperBodyGroup`, … as sampled from the timeline), in the
/// dancer's own space.
#[derive(Component, Reflect, Clone, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct DancerControls(pub Controls);

/// The built-in skeleton's joints solved from [`DancerControls`] (IK included):
/// each joint's transform in its parent's space, by [`JointId::index`](crate::motion::JointId::index)
/// (what the joint entities' `Transform`s get; transform propagation does the rest).
#[derive(Component, Reflect, Clone, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct DancerPose(pub Vec<JointTransform>);

/// `FootState` is a plain type of the pure choreography layer; on a dancer it is
/// the foot state at the current song time (inserted with the dancer's first timeline).
impl Component for FootState {
    const STORAGE_TYPE: StorageType = StorageType::Table;
    type Mutability = Mutable;
}
