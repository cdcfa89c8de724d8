//! Dance styles and the choreography compiler: a resolved script plus a beat
//! map become a per-dancer timeline. Pure Rust, no bevy types.

pub mod style;
