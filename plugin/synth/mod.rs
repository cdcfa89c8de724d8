//! Procedural music for tests and demos: the bundled song and test signals
//! with exactly known beat times. Pure Rust, no bevy types.
