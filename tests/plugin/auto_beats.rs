//! Beat maps that appear by themselves.

use bevy::prelude::*;
use bevy_music_dance::analysis::parse_beat_list;
use bevy_music_dance::prelude::*;
use bevy_music_dance::song::BeatMapOrigin;

use crate::support::{app, wait_until};

#[test]
fn a_song_without_a_sidecar_is_analysed_in_the_background() {
    let mut app = app();
    let song = app.world().resource::<AssetServer>().load("music/reel.wav");
    let entity = app.world_mut().spawn(SongPlayer::new(song)).id();
    let mut ready = None;
    wait_until(&mut app, |app| {
        ready = app.world().resource::<Messages<BeatMapReady>>().iter_current_update_messages().next().cloned();
        ready.is_some()
    });
    let ready = ready.unwrap();
    assert_eq!(ready.song, entity);
    assert!(matches!(ready.origin, BeatMapOrigin::Analysed { .. }), "{:?}", ready.origin);
    let map = app.world().resource::<Assets<BeatMap>>().get(&ready.beat_map).unwrap().clone();
    assert!(matches!(app.world().get::<SongPlayer>(entity).unwrap().beats, BeatSource::Map(_)));
    // The analysed beats match the song's true beats (±70 ms) for nearly every beat.
    let truth = parse_beat_list(include_str!("../../assets/music/reel.beats")).unwrap();
    let hits = truth.iter().filter(|t| map.beats.iter().any(|b| (b.time - t.time).abs() <= 0.07)).count();
    assert!(hits as f64 >= 0.9 * truth.len() as f64, "{hits} of {} beats found", truth.len());
    app.update();
    assert!(app.world().get::<SongClock>(entity).unwrap().beats().is_some());
}
