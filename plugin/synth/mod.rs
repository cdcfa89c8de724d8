//! Procedural music for tests and demos: the bundled song and test signals
//! with exactly known beat times. Pure Rust, no bevy types.

mod noise;
mod reel;
mod voices;

pub use noise::Noise;
pub use reel::{Composition, reel_beats, render_reel};
pub use voices::Mix;
