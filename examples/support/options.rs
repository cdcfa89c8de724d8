//! The command line every scene example takes.

use std::path::PathBuf;

use bevy::prelude::*;

use super::Example;

/// `--frames DIR --from S --to S --fps N --seconds N --song PATH --troupe PATH`.
#[derive(Resource, Clone, Debug)]
pub struct Options {
    /// Write PNG frames here (windowless).
    pub frames: Option<PathBuf>,
    /// The span of frames to write, seconds of the example's [`Timebase`](super::Timebase).
    pub from: f64,
    pub to: f64,
    pub fps: f64,
    /// Exit after this many seconds.
    pub seconds: Option<f64>,
    /// The song to play instead of the example's own, an asset path (`music/medley.wav`).
    pub song: Option<String>,
    /// The master script to dance instead of the example's own, an asset path
    /// (`generated/medley.troupe`).
    pub troupe: Option<String>,
}

impl Options {
    /// Reads the process's arguments, with the example's default span.
    pub fn parse(example: &Example) -> Result<Self, String> {
        let mut args = std::env::args().skip(1);
        let mut options = Self {
            frames: None,
            from: example.from,
            to: example.to,
            fps: 24.0,
            seconds: None,
            song: None,
            troupe: None,
        };
        while let Some(flag) = args.next() {
            let mut value = || args.next().ok_or_else(|| format!("{flag} needs a value"));
            let number = |v: String| {
                v.parse::<f64>().ok().filter(|x| x.is_finite() && *x >= 0.0).ok_or(format!("bad number '{v}'"))
            };
            match flag.as_str() {
                "--frames" => options.frames = Some(PathBuf::from(value()?)),
                "--from" => options.from = number(value()?)?,
                "--to" => options.to = number(value()?)?,
                "--fps" => options.fps = number(value()?)?,
                "--seconds" => options.seconds = Some(number(value()?)?),
                "--song" => options.song = Some(value()?),
                "--troupe" => options.troupe = Some(value()?),
                other => return Err(format!("unknown option '{other}'")),
            }
        }
        if options.to < options.from {
            return Err("--to must not be before --from".into());
        }
        // Frames more than a second apart would skip whole beats, and 0 would never step.
        if options.fps < 1.0 {
            return Err(format!("--fps must be at least 1 (got {})", options.fps));
        }
        Ok(options)
    }

    /// The one-line usage message.
    pub fn usage(example: &Example) -> String {
        format!(
            "usage: {} [--frames DIR] [--from S] [--to S] [--fps N] [--seconds N] [--song PATH] [--troupe PATH]",
            example.name
        )
    }
}
