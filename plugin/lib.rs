//! # bevy_music_dance
//!
//! A Bevy plugin that turns music into new dance animation: it analyses a song
//! (tempo, beats, strong and weak beats, loudness), reads choreography scripts,
//! and drives dancers so every move lands on a beat.
//!
//! The pure pipeline (no bevy types) is in [`audio`], [`analysis`], [`script`],
//! [`choreo`], [`motion`] and [`synth`]; the ECS side is [`MusicDancePlugin`]
//! with the [`song`], [`dance`] and [`character`] modules. [`export`] bakes dances into
//! BVH and glTF files. `docs/` in the repository explains the architecture.
//!
//! ## Adding the plugin
//!
//! [`MusicDancePlugin`] is a plugin group; add it like one plugin. Without the
//! `audio-output` feature (or with [`AudioOutputMode::Silent`](song::AudioOutputMode)) songs
//! play on a silent output that keeps time, so dancers dance on a server or in a test.
//!
//! ```
//! use bevy::prelude::*;
//! use bevy_music_dance::prelude::*;
//!
//! let mut app = App::new();
//! app.add_plugins((
//!     MinimalPlugins,
//!     AssetPlugin::default(),
//!     MusicDancePlugin { audio_output: AudioOutputMode::Silent, ..default() },
//! ));
//! app.update();
//! assert!(app.world().contains_resource::<MusicDanceSettings>());
//! ```
//!
//! ## Spawning a troupe
//!
//! A song entity ([`SongPlayer`](song::SongPlayer)) and dancers, each dancing one character
//! of a `.troupe` master script. The dance is compiled once the script and the song's beat map
//! are there (its `.beats.ron`, the analysis of the song, or a known tempo as here), and every
//! frame each dancer is posed at the song's time.
//!
//! ```
//! # use bevy::prelude::*;
//! # use bevy_music_dance::prelude::*;
//! fn setup(mut commands: Commands, assets: Res<AssetServer>) {
//!     let beats = BeatSource::Tempo { bpm: 116.0, first_beat: 0.08, beats_per_bar: 4 };
//!     commands.spawn(SongPlayer::new(assets.load("music/reel.wav")).with_beats(beats));
//!     let troupe: Handle<Troupe> = assets.load("troupes/reel.troupe");
//!     for (place, character) in [1, 2, 3, 4].into_iter().enumerate() {
//!         let at = Transform::from_xyz(place as f32 * 1.5 - 2.25, 0.0, 0.0);
//!         commands.spawn((Dancer::character(troupe.clone(), character), at));
//!     }
//! }
//!
//! # let mut app = App::new();
//! # app.add_plugins((
//! #     MinimalPlugins,
//! #     AssetPlugin { file_path: concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into(), ..default() },
//! #     MusicDancePlugin { audio_output: AudioOutputMode::Silent, ..default() },
//! # ))
//! # .add_systems(Startup, setup);
//! # let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
//! # while std::time::Instant::now() < deadline {
//! #     app.update();
//! #     let mut dancers = app.world_mut().query::<&Choreography>();
//! #     if dancers.iter(app.world()).filter(|c| c.timeline().is_some()).count() == 4 { break; }
//! #     std::thread::sleep(std::time::Duration::from_millis(5));
//! # }
//! // Each dancer now has its compiled dance, its controls and its built-in skeleton's pose.
//! let mut dancers = app.world_mut().query::<(&Choreography, &DancerPose)>();
//! for (choreography, pose) in dancers.iter(app.world()) {
//!     assert!(choreography.timeline().is_some());
//!     assert!(!pose.0.is_empty());
//! }
//! ```
//!
//! ## Reacting to beats
//!
//! Every moment (a beat, a loudness change, a move starting or ending, a song ending) is one
//! type, sent as a message for systems and triggered as an event on the song or dancer it
//! concerns, for observers (see [`dance::SongBeat`] and `docs/architecture.md`).
//!
//! ```
//! # use bevy::prelude::*;
//! # use bevy::time::TimeUpdateStrategy;
//! # use bevy_music_dance::prelude::*;
//! /// Counts beats and strong beats, as a game would flash its lights.
//! #[derive(Resource, Default)]
//! struct Pulse {
//!     beats: u32,
//!     strong: u32,
//! }
//!
//! fn flash_on_beats(mut beats: MessageReader<SongBeat>, mut pulse: ResMut<Pulse>) {
//!     for beat in beats.read() {
//!         pulse.beats += 1;
//!         pulse.strong += u32::from(beat.strong);
//!     }
//! }
//!
//! # let mut app = App::new();
//! # app.add_plugins((
//! #     MinimalPlugins,
//! #     AssetPlugin { file_path: concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into(), ..default() },
//! #     MusicDancePlugin { audio_output: AudioOutputMode::Silent, ..default() },
//! # ));
//! app.init_resource::<Pulse>().add_systems(Update, flash_on_beats);
//! let song = app.world().resource::<AssetServer>().load("music/reel.wav");
//! let beats = BeatSource::Tempo { bpm: 120.0, first_beat: 0.0, beats_per_bar: 4 };
//! app.world_mut().spawn(SongPlayer::new(song).with_beats(beats));
//! # let deadline = std::time::Instant::now() + std::time::Duration::from_secs(60);
//! # while std::time::Instant::now() < deadline {
//! #     app.update();
//! #     let mut clocks = app.world_mut().query::<&SongClock>();
//! #     if clocks.single(app.world()).unwrap().is_playing() { break; }
//! #     std::thread::sleep(std::time::Duration::from_millis(5));
//! # }
//! // Three seconds of the song at 60 frames a second: six beats at 120 BPM, three of them strong.
//! app.insert_resource(TimeUpdateStrategy::ManualDuration(std::time::Duration::from_secs_f64(1.0 / 60.0)));
//! for _ in 0..180 {
//!     app.update();
//! }
//! let pulse = app.world().resource::<Pulse>();
//! assert!((5..=7).contains(&pulse.beats), "{} beats", pulse.beats);
//! assert!(pulse.strong * 2 >= pulse.beats - 1);
//! ```
//!
//! ## Reading a beat map
//!
//! [`BeatMap`](analysis::BeatMap) is what analysis finds in a song, and what the dance is timed
//! by: the tempo, every beat with its bar and strength, and the loudness levels. It is plain
//! data (serde, `.beats.ron` files), usable without the ECS.
//!
//! ```
//! use bevy_music_dance::analysis::{AnalysisSettings, analyze};
//! use bevy_music_dance::synth::BeepSignal;
//!
//! // The thesis's first test signal: a beep every beat at 82 BPM.
//! let (audio, true_beats) = BeepSignal::table_3_1(None).render();
//! let map = analyze(&audio, &AnalysisSettings::default()).unwrap();
//! assert!((map.tempo.bpm - 82.0).abs() < 1.0, "{} BPM", map.tempo.bpm);
//! for beat in map.beats.iter().filter(|b| b.in_bar == 1) {
//!     // A downbeat: within 30 ms of a true beat.
//!     assert!(true_beats.iter().any(|t| (t - beat.time).abs() < 0.03));
//! }
//! // The grid as a clock: fractional beats at a time, and back.
//! let beat = map.beat_at(5.0);
//! assert!((map.seconds_at(beat) - 5.0).abs() < 1e-9);
//! assert!((1..=5).contains(&map.dynamics.level_at(5.0)));
//! ```

#![warn(missing_docs)]

pub mod analysis;
mod announce;
mod asset_file;
pub mod audio;
pub mod character;
pub mod choreo;
pub mod clock;
pub mod dance;
pub mod export;
pub mod motion;
#[cfg(feature = "panel")]
mod panel;
mod plugin;
mod reflect_opaque;
pub mod script;
mod settings;
pub mod song;
pub mod synth;

pub use asset_file::AssetReadError;
#[cfg(feature = "panel")]
pub use panel::MusicDancePanelPlugin;
pub use plugin::{MusicDanceCorePlugin, MusicDancePlugin, MusicDanceSystems};
pub use settings::MusicDanceSettings;

/// Everything a game needs to get started.
pub mod prelude {
    pub use crate::analysis::BeatMap;
    pub use crate::character::{CustomCharacter, NamedCharacter};
    pub use crate::choreo::FootState;
    pub use crate::dance::{
        Choreography, DanceOnHold, DanceScript, DanceSource, DanceStyles, Dancer, DancerControls, DancerPose,
        DynamicsChanged, MoveEnded, MoveStarted, MusicDanceAppExt, ScriptError, SectionStarted, SongBeat, Troupe,
    };
    #[cfg(feature = "bevy_kira_audio")]
    pub use crate::song::KiraAudioInstance;
    pub use crate::song::{
        AudioOutputMode, BeatMapReady, BeatSource, LiveBeats, LiveTap, ManualSongTime, PlayedBy, Song, SongClock,
        SongFinished, SongPlayback, SongPlayer, SongSound, SongState,
    };
    pub use crate::{MusicDancePlugin, MusicDanceSettings, MusicDanceSystems};
}
