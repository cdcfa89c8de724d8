//! The song clock over the silent kira backend.

use bevy::prelude::*;
use bevy_music_dance::analysis::BeatMap;
use bevy_music_dance::prelude::*;
use bevy_music_dance::song::SongSound;

use crate::support::{FRAME, app, clock, spawn_reel_with_true_beats, update_until, wait_until};

/// Spawns the bundled song with its ground-truth beats as the grid and waits until it plays.
fn playing_reel(app: &mut App) -> (Entity, BeatMap) {
    let (entity, map) = spawn_reel_with_true_beats(app);
    wait_until(app, |app| clock(app).is_playing());
    (entity, map)
}

fn audio_position(app: &mut App, song: Entity) -> f64 {
    app.world().get::<SongSound>(song).unwrap().position()
}

#[test]
fn clock_is_monotonic_and_within_a_millisecond_after_ten_seconds() {
    let mut app = app();
    let (song, _) = playing_reel(&mut app);
    let mut previous = clock(&mut app).seconds();
    for _ in 0..600 {
        app.update();
        let now = clock(&mut app).seconds();
        assert!(now >= previous, "clock ran backwards: {previous} -> {now}");
        previous = now;
    }
    let rendered = audio_position(&mut app, song);
    assert!(rendered > 9.9, "only {rendered} s rendered");
    let error = (clock(&mut app).seconds() - rendered).abs();
    assert!(error < 1e-3, "clock {} vs audio {rendered}", clock(&mut app).seconds());
}

#[test]
fn seek_jumps_and_pause_holds() {
    let mut app = app();
    let (song, _) = playing_reel(&mut app);
    for _ in 0..30 {
        app.update();
    }
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().seek(40.0);
    app.update();
    let after_seek = clock(&mut app).seconds();
    assert!((after_seek - 40.0).abs() < 2.0 * FRAME, "after seek: {after_seek}");
    app.update();
    assert!((audio_position(&mut app, song) - clock(&mut app).seconds()).abs() < 0.02);

    app.world_mut().get_mut::<SongPlayback>(song).unwrap().pause();
    app.update();
    let held = clock(&mut app).seconds();
    assert_eq!(clock(&mut app).state(), SongState::Paused);
    for _ in 0..60 {
        app.update();
        assert_eq!(clock(&mut app).seconds(), held);
    }
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().resume();
    for _ in 0..60 {
        app.update();
    }
    let resumed = clock(&mut app).seconds();
    assert!((resumed - (held + 1.0)).abs() < 3.0 * FRAME, "held {held}, a second after resume {resumed}");
}

#[test]
fn beats_follow_the_beat_map_piecewise_linearly() {
    let mut app = app();
    let (_, map) = playing_reel(&mut app);
    let mut checked = 0;
    for _ in 0..900 {
        app.update();
        let clock = clock(&mut app);
        let seconds = clock.seconds();
        let beats = clock.beats().expect("a grid is attached");
        // Independent interpolation between the two surrounding truth beats.
        let Some(i) = map.beats.iter().rposition(|b| b.time <= seconds) else { continue };
        let (t0, t1) = (map.beats[i].time, map.beats[i + 1].time);
        let expected = i as f64 + (seconds - t0) / (t1 - t0);
        assert!((beats - expected).abs() < 1e-9, "at {seconds}: {beats} vs {expected}");
        checked += 1;
    }
    assert!(checked > 800);
    // Integer beat values exactly at the beat times.
    for (i, beat) in map.beats.iter().enumerate() {
        assert_eq!(map.beat_at(beat.time), i as f64);
    }
}

#[test]
fn a_song_that_ends_sends_song_finished_once() {
    let mut app = app();
    let (song, _) = playing_reel(&mut app);
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().seek(70.0);
    let mut finished = 0;
    update_until(&mut app, 400, |app| {
        finished += app.world().resource::<Messages<SongFinished>>().iter_current_update_messages().count();
        clock(app).state() == SongState::Finished
    });
    for _ in 0..10 {
        app.update();
        finished += app.world().resource::<Messages<SongFinished>>().iter_current_update_messages().count();
    }
    assert_eq!(finished, 1);
}
