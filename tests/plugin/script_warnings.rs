//! What compiling a script against its song finds reaches `ScriptErrors`: a START frame off
//! the beat grid (snapped onto it unless the plugin says otherwise) and a dancer standing still
//! while the song plays.

use bevy::prelude::*;
use bevy_music_dance::choreo::style::StyleCatalog;
use bevy_music_dance::dance::{DanceScript, ScriptErrors};
use bevy_music_dance::prelude::*;
use bevy_music_dance::script::{ResolveOptions, resolve_dance};

use crate::support::{app, app_with, spawn_reel_with_true_beats, wait_until};

/// Spawns the reel and a dancer of `START 505` (21 s: 0.32 beats after beat 41) and four
/// beats of SIDESTEP; returns the first move's start and the warnings once compiled.
fn off_grid_dancer(app: &mut App) -> (f64, f64, Vec<String>) {
    let (_, map) = spawn_reel_with_true_beats(app);
    let plan =
        resolve_dance("late.dance", "START 505\nSIDESTEP 4;\n", &StyleCatalog::celtic(), ResolveOptions::default());
    let script = app
        .world_mut()
        .resource_mut::<Assets<DanceScript>>()
        .add(DanceScript { plan: plan.value, warnings: Vec::new() });
    let dancer = app.world_mut().spawn(Dancer::dance(script)).id();
    wait_until(app, |app| app.world().get::<Choreography>(dancer).is_some_and(|c| c.timeline().is_some()));
    let start =
        app.world().get::<Choreography>(dancer).and_then(|c| c.timeline()).map_or(f64::NAN, |t| t.moves[0].start);
    let warnings = &app.world().resource::<ScriptErrors>().warnings;
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    (start, map.beats[40].time, warnings[0].messages.clone())
}

#[test]
fn an_off_grid_start_is_snapped_and_reported_with_the_idle_spans_around_it() {
    let mut app = app();
    let (start, beat_41, messages) = off_grid_dancer(&mut app);
    assert!((start - beat_41).abs() < 1e-9, "snapped onto beat 41: {start} vs {beat_41}");
    assert!(messages[0].starts_with("late.dance:1:1: START 505 is 21.000 s, 0.32 beats after beat 41"), "{messages:?}");
    assert!(messages[0].ends_with("write START 501 or START BEAT 41; it is moved onto beat 41"), "{messages:?}");
    // Idle before (beats 1 to 41) and after (beats 45 to 137).
    let idle: Vec<&String> = messages.iter().filter(|m| m.contains("stands still")).collect();
    assert_eq!(idle.len(), 2, "{messages:?}");
    assert!(idle[1].contains("(92 beats: beats 45 to 137, bars 12 to 35) while the song plays"), "{idle:?}");
}

#[test]
fn with_snapping_off_the_thesis_s_exact_frame_is_kept_and_still_reported() {
    let mut app = app_with(MusicDancePlugin { snap_starts: false, ..default() });
    let (start, _, messages) = off_grid_dancer(&mut app);
    assert!((start - 21.0).abs() < 1e-9, "frame 505 at 24 fps: {start}");
    assert!(messages[0].ends_with("write START 501 or START BEAT 41"), "{messages:?}");
}

#[test]
fn changing_the_settings_at_run_time_recompiles_the_dance() {
    let mut app = app();
    let (start, _, _) = off_grid_dancer(&mut app);
    assert!((start - 21.0).abs() > 0.1, "snapped: {start}");
    app.world_mut().resource_mut::<MusicDanceSettings>().snap_starts = false;
    let mut dancers = app.world_mut().query::<&Choreography>();
    wait_until(&mut app, |app| {
        dancers.iter(app.world()).any(|c| c.timeline().is_some_and(|t| (t.moves[0].start - 21.0).abs() < 1e-9))
    });
}
