//! Editing a script while the song plays.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_music_dance::choreo::style::StyleCatalog;
use bevy_music_dance::choreo::{LegRule, MoveContext, PrimitiveMotion};
use bevy_music_dance::dance::{GrooveScript, ScriptErrors};
use bevy_music_dance::prelude::*;

use crate::support::{FRAME, wait_until};

const TROUPE: &str = "CHARACTER 1 LEFTLEG: LeftLegCtrl, RIGHTLEG: RightLegCtrl, UPPERBODY: upperBodyGroup,\n\
                      LOCATOR: Locator, DYNAMICS: on;\nMAPPING CHARACTER 1: steps;\n";

/// A fresh asset folder of the test `name` (tests run in parallel: each has its own) with the
/// bundled song and a one-character troupe.
fn asset_folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("bevy_music_dance-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/music/reel.wav"), dir.join("reel.wav")).unwrap();
    std::fs::write(dir.join("show.troupe"), TROUPE).unwrap();
    std::fs::write(dir.join("steps.dance"), "SIDESTEP 60;\n").unwrap();
    dir
}

fn watching_app(dir: &Path) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin {
            file_path: dir.to_string_lossy().into_owned(),
            watch_for_changes_override: Some(true),
            ..default()
        },
        MusicDancePlugin { audio_output: AudioOutputMode::Silent, ..default() },
    ))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(FRAME)));
    app.finish();
    app.cleanup();
    app
}

fn timeline(app: &App, dancer: Entity) -> Option<Arc<bevy_music_dance::choreo::Timeline>> {
    app.world().get::<Choreography>(dancer).unwrap().timeline().cloned()
}

#[test]
fn an_edited_script_changes_the_dance_at_the_next_move_boundary_and_a_broken_one_keeps_it() {
    let dir = asset_folder("hot-reload");
    let mut app = watching_app(&dir);
    let server = app.world().resource::<AssetServer>().clone();
    let tempo = BeatSource::Tempo { bpm: 118.0, first_beat: 0.5, beats_per_bar: 4 };
    app.world_mut().spawn(SongPlayer::new(server.load("reel.wav")).with_beats(tempo));
    let dancer = app.world_mut().spawn(Dancer::character(server.load("show.troupe"), 1)).id();
    wait_until(&mut app, |app| timeline(app, dancer).is_some());
    for _ in 0..60 {
        app.update();
    }
    let original = timeline(&app, dancer).unwrap();
    assert!(original.moves.iter().all(|m| m.name == "CROSS"));

    // Edit: the same length of ZigZags instead of SideSteps.
    std::fs::write(dir.join("steps.dance"), "ZIGZAG 60;\n").unwrap();
    let mut last_time = app.world().get::<Choreography>(dancer).unwrap().time();
    wait_until(&mut app, |app| {
        let choreography = app.world().get::<Choreography>(dancer).unwrap();
        let swapped = !Arc::ptr_eq(choreography.timeline().unwrap(), &original);
        if swapped {
            // The move that was under way last frame had ended when the new dance took over.
            let now = choreography.time();
            if let Some(i) = original.move_index_at(last_time) {
                let m = &original.moves[i];
                assert!(m.end.max(m.slot_end) <= now + 1e-9, "cut {} ({}..{}) at {now}", m.name, m.start, m.end);
            }
        }
        last_time = choreography.time();
        swapped
    });
    let edited = timeline(&app, dancer).unwrap();
    assert!(edited.moves.iter().any(|m| m.name == "SWINGHEELSIN"));

    // Break it: the last good dance keeps playing and the located error is reported.
    std::fs::write(dir.join("steps.dance"), "ZIGZAG 60;\nSHUFLEHOP;\n").unwrap();
    wait_until(&mut app, |app| !app.world().resource::<ScriptErrors>().errors.is_empty());
    let errors = app.world().resource::<ScriptErrors>().errors.clone();
    assert_eq!(errors.len(), 1);
    assert!(errors[0].path.ends_with("show.troupe"), "{errors:?}");
    assert!(errors[0].message.contains("SHUFLEHOP"), "{}", errors[0].message);
    assert!(errors[0].message.contains("steps.dance:2:1"), "{}", errors[0].message);
    for _ in 0..30 {
        app.update();
    }
    assert!(Arc::ptr_eq(&timeline(&app, dancer).unwrap(), &edited));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn errors_in_a_groove_script_reach_script_errors() {
    let dir = asset_folder("groove-errors");
    std::fs::write(dir.join("bad.groove"), "START BAR 1 STRONG_BEAT HEADBOBB: HeadCtrl;\n").unwrap();
    let mut app = watching_app(&dir);
    let _groove: Handle<GrooveScript> = app.world().resource::<AssetServer>().load("bad.groove");
    wait_until(&mut app, |app| !app.world().resource::<ScriptErrors>().errors.is_empty());
    let errors = app.world().resource::<ScriptErrors>().errors.clone();
    assert!(errors[0].path.ends_with("bad.groove"), "{errors:?}");
    assert!(errors[0].message.contains("HEADBOBB") && errors[0].message.contains("bad.groove:1:25"), "{errors:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A stepping box of the third style: a small hop, so the dance shows on the body.
struct BoxStep;

impl PrimitiveMotion for BoxStep {
    fn legs(&self) -> LegRule {
        LegRule::Body
    }
    fn apply(&self, ctx: &mut MoveContext<'_>) -> Result<(), String> {
        let leg = ctx.dims.leg;
        ctx.jump(0.02 * leg, 0.02 * leg)
    }
}

#[test]
fn a_third_style_added_to_the_app_is_known_to_the_loaders_and_the_compiler() {
    let dir = asset_folder("third-style");
    std::fs::write(dir.join("waltz.troupe"), "CHARACTER 1 STYLE: waltz;\nMAPPING CHARACTER 1: boxes;\n").unwrap();
    std::fs::write(dir.join("boxes.dance"), "START BAR 1\nBOX 8;\n").unwrap();
    let mut app = watching_app(&dir);
    // After the plugin is built: the loaders must see it all the same.
    let waltz = "(name: \"waltz\", body_parts: [\"LeftLeg\", \"RightLeg\"], \
                 primitives: [(name: \"BOX\", beats: 1.0, parts: None, description: \"a box step\")], routines: [])";
    app.add_dance_style(StyleCatalog::from_ron(waltz).unwrap(), [("BOX", BoxStep)]);
    let server = app.world().resource::<AssetServer>().clone();
    let tempo = BeatSource::Tempo { bpm: 118.0, first_beat: 0.5, beats_per_bar: 4 };
    app.world_mut().spawn(SongPlayer::new(server.load("reel.wav")).with_beats(tempo));
    let dancer = app.world_mut().spawn(Dancer::character(server.load("waltz.troupe"), 1)).id();
    wait_until(&mut app, |app| {
        timeline(app, dancer).is_some() || !app.world().resource::<ScriptErrors>().errors.is_empty()
    });
    let errors = &app.world().resource::<ScriptErrors>().errors;
    assert!(errors.is_empty(), "{errors:?}");
    let timeline = timeline(&app, dancer).unwrap();
    let boxes: Vec<_> = timeline.moves.iter().filter(|m| m.name == "BOX" && m.performed).collect();
    assert_eq!(boxes.len(), 8);
    assert!((boxes[1].start_beat - boxes[0].start_beat - 1.0).abs() < 1e-9, "a BOX takes one beat");
    let _ = std::fs::remove_dir_all(&dir);
}
