//! What the scene examples (`troupe`, `npc_party`, `hiphop`) share: the command line,
//! a window or windowless PNG frames (the GPU check first), holding the scene until
//! every dancer has its dance, and exiting. Built without the `render` feature they
//! print the beats instead of drawing.
//!
//! An example includes it with `#[path = "support/mod.rs"] mod support;` and hands
//! [`main`] its scene. Each example uses a part of it.
#![allow(dead_code)]

mod options;
#[cfg(not(feature = "render"))]
mod print;
#[cfg(feature = "render")]
mod render;
#[cfg(feature = "render")]
pub mod stage;

use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_music_dance::prelude::*;
pub use options::Options;

/// An example's name and the defaults of its command line.
pub struct Example {
    /// The example's name: the usage line, the window title, and `out/<name>/` for frames.
    pub name: &'static str,
    /// The default span of frames, in seconds of `timebase`.
    pub from: f64,
    pub to: f64,
    pub timebase: Timebase,
}

/// What `--from`, `--to` and `--seconds` count.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Timebase {
    /// Seconds of the song: windowless, the song waits until every dancer is ready, then
    /// jumps to `--from`.
    Song,
    /// Seconds of the scene (the game's virtual time, when the song starts is up to the
    /// game): windowless, the scene's time stands still until every dancer is ready.
    Scene,
}

/// How the example is shown.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Presentation {
    /// A window, played by a person.
    Window,
    /// Windowless, writing PNG frames.
    Frames,
    /// No renderer (built without `render`): printed.
    Print,
}

impl Presentation {
    /// Nobody is at the keyboard: the scene plays itself.
    pub fn is_scripted(self) -> bool {
        self != Presentation::Window
    }
}

/// Parses the command line, builds the app for it (window, frames or printout), lets
/// `scene` add the example's own systems, and runs.
pub fn main(example: Example, scene: impl FnOnce(&mut App)) -> AppExit {
    let options = match Options::parse(&example) {
        Ok(options) => options,
        Err(message) => {
            eprintln!("{message}\n{}", Options::usage(&example));
            return AppExit::error();
        }
    };
    let mut app = App::new();
    #[cfg(feature = "render")]
    let built = render::build(&mut app, &example, options);
    #[cfg(not(feature = "render"))]
    let built = print::build(&mut app, options);
    if let Err(exit) = built {
        return exit;
    }
    app.insert_resource(example.timebase).init_resource::<SceneStart>().add_systems(Update, stop_after);
    scene(&mut app);
    app.run()
}

/// How a dancer with the built-in character looks: its body colour (meshes come with `render`).
#[cfg(feature = "render")]
pub fn look(rgb: [f32; 3]) -> impl Bundle {
    bevy_music_dance::character::CharacterLook { body: Color::srgb(rgb[0], rgb[1], rgb[2]), ..default() }
}

/// Without `render` a dancer has no meshes to colour.
#[cfg(not(feature = "render"))]
pub fn look(_rgb: [f32; 3]) -> impl Bundle {}

/// The seconds `--from`, `--to` and `--seconds` count, now: the song's, or the scene's
/// since it started (see [`SceneStart`]).
#[derive(SystemParam)]
struct Seconds<'w> {
    timebase: Res<'w, Timebase>,
    time: Res<'w, Time<Virtual>>,
    start: Res<'w, SceneStart>,
}

impl Seconds<'_> {
    fn now(&self, clock: &SongClock) -> f64 {
        match *self.timebase {
            Timebase::Song => clock.seconds(),
            Timebase::Scene => self.time.elapsed_secs_f64() - self.start.0.unwrap_or(0.0),
        }
    }
}

/// The scene's virtual time when it started (after holding for the dancers; 0 when nothing held it).
#[derive(Resource, Default)]
struct SceneStart(Option<f64>);

/// Exits when the song has ended or after `--seconds`. Not while writing frames: the frame
/// writer exits itself once its last screenshots are on disk (exiting here would drop them).
fn stop_after(
    options: Res<Options>,
    presentation: Res<Presentation>,
    seconds: Seconds,
    clocks: Query<&SongClock>,
    mut exit: MessageWriter<AppExit>,
) {
    if *presentation == Presentation::Frames {
        return;
    }
    let Ok(clock) = clocks.single() else { return };
    let time_up = options.seconds.is_some_and(|s| seconds.now(clock) >= s);
    if clock.state() == SongState::Finished || time_up {
        exit.write(AppExit::Success);
    }
}
