//! The exporters on the bundled troupe: `troupes/reel.troupe` on `music/reel.wav` with its
//! true beats (`music/reel.beats`), baked at 30 fps, written and read back.

mod bvh_file;
mod bvh_reader;
mod glb_file;
mod reel_measures;
mod validator;

use std::sync::OnceLock;

use super::bake::{BakedClip, bake};
use crate::analysis::{BeatMap, parse_beat_list};
use crate::choreo::style::StyleRegistry;
use crate::choreo::{CompileSettings, Compilers, Timeline, compile_troupe};
use crate::script::{FsSource, ResolveOptions, resolve_troupe};

/// One dancer of the show: its compiled dance and the baked clip.
pub struct Dancer {
    pub id: u32,
    pub timeline: Timeline,
    pub clip: BakedClip,
}

/// The bundled troupe baked for the whole song.
pub struct Show {
    /// The song's length, seconds.
    pub duration: f64,
    /// Its true beats.
    pub beats: BeatMap,
    pub fps: f64,
    pub dancers: Vec<Dancer>,
}

/// A file of the repository.
pub fn asset(path: &str) -> String {
    format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))
}

/// The bundled show, compiled and baked once for all tests.
pub fn reel() -> &'static Show {
    static SHOW: OnceLock<Show> = OnceLock::new();
    SHOW.get_or_init(|| {
        let wav = hound::WavReader::open(asset("assets/music/reel.wav")).expect("the bundled song");
        let duration = f64::from(wav.duration()) / f64::from(wav.spec().sample_rate);
        let beats = std::fs::read_to_string(asset("assets/music/reel.beats")).expect("its beats");
        let beats = BeatMap::from_listed_beats(&parse_beat_list(&beats).expect("a beat list"), duration);
        let path = asset("assets/troupes/reel.troupe");
        let text = std::fs::read_to_string(&path).expect("the bundled troupe");
        let plan = resolve_troupe(&path, &text, &FsSource, &StyleRegistry::builtin(), ResolveOptions::default());
        assert!(!plan.has_errors(), "{}", plan.render_diagnostics());
        let fps = 30.0;
        let characters = compile_troupe(&plan.value, &beats, &Compilers::builtin(), &CompileSettings::default(), 1);
        let dancers = characters
            .into_iter()
            .map(|c| {
                let clip = bake(&c.timeline, duration, fps).expect("bakes");
                Dancer { id: c.id, timeline: c.timeline, clip }
            })
            .collect();
        Show { duration, beats, fps, dancers }
    })
}
