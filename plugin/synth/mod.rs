//! Procedural music for tests and demos: the bundled song and test signals
//! with exactly known beat times. Pure Rust, no bevy types.

mod noise;
mod voices;

pub use noise::Noise;
pub use voices::Mix;
