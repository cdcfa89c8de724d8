//! Decoded audio: the mono buffer analysis reads and the stereo sound kira plays.
//! Pure Rust, no bevy types.

mod decode;
mod pcm;

pub use decode::{DecodeError, DecodedSong, decode_song};
pub use pcm::Audio;
