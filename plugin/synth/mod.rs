//! Procedural music for tests and demos: the bundled song and test signals
//! with exactly known beat times. Pure Rust, no bevy types.

mod beeps;
mod medley;
mod noise;
mod reel;
mod voices;

pub use beeps::{BEEP_AMPLITUDE, BeepSignal, THESIS_NOISE_DIVISORS};
pub use medley::render_medley;
pub use noise::Noise;
pub use reel::{Composition, KnownSection, reel_beats, render_reel};
pub use voices::Mix;
