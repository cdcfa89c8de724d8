//! Headless integration tests of the plugin: `MinimalPlugins`, the asset
//! server on the project's `assets/` folder, the silent kira backend stepped by
//! a manual clock. One test binary, since each binary links bevy.

mod auto_beats;
mod clock;
mod dancers;
mod hot_reload;
mod live;
mod named_character;
mod reflection;
mod script_warnings;
mod sources;
mod support;
