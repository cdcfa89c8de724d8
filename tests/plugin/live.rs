//! Live beats: a song whose beats nobody wrote down, tracked from its audio as it plays, with
//! the dancers dancing on the beats heard.

use bevy::prelude::*;
use bevy_music_dance::analysis::eval::f_measure;
use bevy_music_dance::analysis::live::LiveTracker;
use bevy_music_dance::analysis::parse_beat_list;
use bevy_music_dance::prelude::*;
use bevy_music_dance::song::LiveBeats;
use bevy_music_dance::synth::render_medley;

use crate::support::{FRAME, app, assert_controls_match_timeline, song_clock, wait_until};

/// A dancer of the demo troupe following `song`.
fn dancer_for(app: &mut App, song: Entity) -> Entity {
    let troupe: Handle<Troupe> = app.world().resource::<AssetServer>().load("troupes/reel.troupe");
    app.world_mut().spawn(Dancer::character(troupe, 1).with_song(song)).id()
}

/// The beats announced this frame.
fn beats_now(app: &App) -> Vec<SongBeat> {
    app.world().resource::<Messages<SongBeat>>().iter_current_update_messages().copied().collect()
}

/// The F-measure (±70 ms) of the beats heard against the truth, both after `from` seconds.
fn score(heard: &[f64], truth: &[f64], from: f64, to: f64) -> f64 {
    let window = |beats: &[f64]| beats.iter().copied().filter(|&t| t > from && t < to).collect::<Vec<_>>();
    f_measure(&window(truth), &window(heard), 0.07)
}

#[test]
fn a_song_the_plugin_plays_with_live_beats_is_danced_on_the_beats_its_output_plays() {
    let mut app = app();
    let song = app.world().resource::<AssetServer>().load("music/reel.wav");
    let song = app.world_mut().spawn(SongPlayer::new(song).with_beats(BeatSource::Live)).id();
    let dancer = dancer_for(&mut app, song);
    wait_until(&mut app, |app| song_clock(app, song).is_playing());
    let mut heard = Vec::new();
    let mut danced_from = None;
    while song_clock(&app, song).seconds() < 30.0 {
        app.update();
        heard.extend(beats_now(&app).iter().map(|beat| beat.time));
        if app.world().get::<Choreography>(dancer).unwrap().timeline().is_some() {
            assert_controls_match_timeline(&app, song, &[dancer]);
            if song_clock(&app, song).beats().is_some() {
                danced_from.get_or_insert(song_clock(&app, song).seconds());
            }
        }
    }
    let truth: Vec<f64> =
        parse_beat_list(include_str!("../../assets/music/reel.beats")).unwrap().iter().map(|b| b.time).collect();
    let f = score(&heard, &truth, 8.0, 29.0);
    assert!(f >= 0.8, "F {f:.2} on the beats heard between 8 and 29 s");
    let started = danced_from.expect("the dancer never got beats");
    assert!(started < 8.0, "the dance began only at {started:.1} s");
    let live = app.world().get::<LiveBeats>(song).unwrap();
    let tempo = live.tempo().expect("locked");
    assert!((tempo - 116.0).abs() < 3.0, "tempo {tempo:.1}");
}

#[test]
fn music_no_file_describes_is_tracked_from_the_samples_the_game_pushes() {
    let mut app = app();
    let medley = render_medley(3, 45.0, 22_050);
    let song = app
        .world_mut()
        .spawn((
            SongPlayer::without_file().with_beats(BeatSource::Live),
            ManualSongTime::default(),
            LiveBeats::pushed(),
        ))
        .id();
    let dancer = dancer_for(&mut app, song);
    let rate = medley.audio.sample_rate;
    let samples = &medley.audio.samples;
    let mut played = 0;
    let mut heard = Vec::new();
    let mut levels = Vec::new();
    // The game's music engine: each frame it plays a frame of audio and tells the plugin.
    while played + 1 < samples.len() {
        let next = (((played as f64 / f64::from(rate)) + FRAME) * f64::from(rate)) as usize;
        let block = &samples[played..next.min(samples.len())];
        played += block.len();
        {
            let mut song_entity = app.world_mut().entity_mut(song);
            song_entity.get_mut::<LiveBeats>().unwrap().push(block, rate);
            song_entity.get_mut::<ManualSongTime>().unwrap().seconds = played as f64 / f64::from(rate);
        }
        app.update();
        heard.extend(beats_now(&app).iter().map(|beat| beat.time));
        if let Some(level) = app.world().get::<LiveBeats>(song).unwrap().level() {
            levels.push(level);
        }
        if app.world().get::<Choreography>(dancer).unwrap().timeline().is_some() {
            assert_controls_match_timeline(&app, song, &[dancer]);
        }
    }
    // The beats announced are the tracker's, at the times it gave them: the same audio in the
    // same blocks through a tracker of its own gives the same beats (those played by the end).
    let mut tracker = LiveTracker::new(rate);
    let mut own = Vec::new();
    let mut start = 0;
    while start + 1 < samples.len() {
        let next = (((start as f64 / f64::from(rate)) + FRAME) * f64::from(rate)) as usize;
        let block = &samples[start..next.min(samples.len())];
        start += block.len();
        tracker.push(block, &mut own);
    }
    let own: Vec<f64> = own.iter().map(|beat| beat.time).filter(|&t| t <= played as f64 / f64::from(rate)).collect();
    assert_eq!(heard, own);
    // And they are this music's beats (the tracker's accuracy is measured on whole
    // development sets by the live_beats example; see docs/analysis.md).
    let truth: Vec<f64> = medley.beats.iter().map(|b| b.time).collect();
    let f = score(&heard, &truth, 8.0, 44.0);
    assert!(f >= 0.6, "F {f:.2} on the beats heard");
    // Dancing on the grid, the dancer moved as far in its dance as beats were heard.
    let clock = song_clock(&app, song);
    let grid_beats = clock.grid_seconds() * 2.0;
    assert!((grid_beats - clock.beats().unwrap()).abs() < 1e-9);
    assert!(levels.iter().all(|level| (1..=5).contains(level)) && !levels.is_empty());
    assert!(!app.world().resource::<bevy_music_dance::song::AudioOutput>().is_open());
}
