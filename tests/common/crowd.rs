//! A headless app with a crowd of dancers of the demo troupe, shared by the allocation
//! test and the app benchmark: one thread (every schedule single-threaded, one task-pool
//! thread), manual 60 Hz time steps, warmed up until every dancer dances.

use std::time::{Duration, Instant};

use bevy::app::{TaskPoolOptions, TaskPoolPlugin};
use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_music_dance::analysis::{BeatMap, parse_beat_list};
use bevy_music_dance::prelude::*;

/// A one-threaded headless app: `MinimalPlugins` on one task-pool thread, the assets
/// folder, manual 60 Hz steps and single-threaded schedules (so what is measured is the
/// app's own work, on one core).
pub fn one_thread_app() -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins.set(TaskPoolPlugin { task_pool_options: TaskPoolOptions::with_num_threads(1) }),
        AssetPlugin { file_path: concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into(), ..default() },
    ))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(1.0 / 60.0)));
    for schedule in [PreUpdate.intern(), Update.intern(), PostUpdate.intern()] {
        app.edit_schedule(schedule, |s| {
            s.set_executor(SingleThreadedExecutor::new());
        });
    }
    app
}

/// [`one_thread_app`] with the plugin, the bundled song on its true beats and `dancers`
/// dancers of `troupes/reel.troupe` in a grid (its four characters in turn, each a canon
/// 0 to 7 beats late, so neighbours are out of sync), updated until all dance and then
/// 120 more frames, so buffers reach their steady size. With `propagate_transforms` the
/// joints' global transforms are computed too, as in a game (Bevy's `TransformPlugin`).
pub fn crowd_app(dancers: usize, propagate_transforms: bool) -> App {
    let mut app = one_thread_app();
    if propagate_transforms {
        app.add_plugins(TransformPlugin);
    }
    app.add_plugins(MusicDancePlugin { audio_output: AudioOutputMode::Silent, ..default() });
    app.finish();
    app.cleanup();
    let truth = parse_beat_list(include_str!("../../assets/music/reel.beats")).unwrap();
    let grid = app.world_mut().resource_mut::<Assets<BeatMap>>().add(BeatMap::from_listed_beats(&truth, 71.0));
    let server = app.world().resource::<AssetServer>().clone();
    app.world_mut().spawn(SongPlayer::new(server.load("music/reel.wav")).with_beats(BeatSource::Map(grid)));
    let troupe: Handle<Troupe> = server.load("troupes/reel.troupe");
    for k in 0..dancers {
        let place = Transform::from_xyz((k % 100) as f32, 0.0, (k / 100) as f32);
        let dancer = Dancer::character(troupe.clone(), 1 + (k % 4) as u32).with_offset_beats(((k / 4) % 8) as f64);
        app.world_mut().spawn((dancer, place));
    }
    let deadline = Instant::now() + Duration::from_secs(300);
    loop {
        app.update();
        let mut query = app.world_mut().query::<&Choreography>();
        let ready = query.iter(app.world()).filter(|c| c.timeline().is_some()).count();
        if ready == dancers && app.world_mut().query::<&SongClock>().single(app.world()).unwrap().is_playing() {
            break;
        }
        assert!(Instant::now() < deadline, "dancers never got their timelines");
        std::thread::sleep(Duration::from_millis(2));
    }
    for _ in 0..120 {
        app.update();
    }
    app
}
