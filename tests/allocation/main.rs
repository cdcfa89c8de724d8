//! Per-frame heap allocations of a headless app with many dancers, counted by a
//! global allocator. Its own test binary, since the counting allocator is global.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;
use bevy_music_dance::analysis::{BeatMap, parse_beat_list};
use bevy_music_dance::prelude::*;

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded unchanged to the system allocator; we only count.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// A headless app with `dancers` dancers of the demo troupe, every schedule single-threaded
/// (so the count is the app's own work, not the task pool's), warmed up until all dance.
fn app_with(dancers: usize) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins,
        AssetPlugin { file_path: concat!(env!("CARGO_MANIFEST_DIR"), "/assets").into(), ..default() },
        MusicDancePlugin { audio_output: AudioOutputMode::Silent, ..default() },
    ))
    .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(1.0 / 60.0)));
    for schedule in [PreUpdate.intern(), Update.intern(), PostUpdate.intern()] {
        app.edit_schedule(schedule, |s| {
            s.set_executor(SingleThreadedExecutor::new());
        });
    }
    app.finish();
    app.cleanup();
    let truth = parse_beat_list(include_str!("../../assets/music/reel.beats")).unwrap();
    let grid = app.world_mut().resource_mut::<Assets<BeatMap>>().add(BeatMap::from_listed_beats(&truth, 71.0));
    let server = app.world().resource::<AssetServer>().clone();
    app.world_mut().spawn(SongPlayer::new(server.load("music/reel.wav")).with_beats(BeatSource::Map(grid)));
    let troupe: Handle<Troupe> = server.load("troupes/reel.troupe");
    for k in 0..dancers {
        let place = Transform::from_xyz((k % 40) as f32, 0.0, (k / 40) as f32);
        app.world_mut().spawn((Dancer::character(troupe.clone(), 1 + (k % 4) as u32), place));
    }
    let deadline = Instant::now() + Duration::from_secs(120);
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
    // Warm-up: buffers reach their steady size (messages, poses, queues).
    for _ in 0..120 {
        app.update();
    }
    app
}

fn allocations_per_frame(app: &mut App, frames: usize) -> f64 {
    let before = ALLOCATIONS.load(Ordering::Relaxed);
    for _ in 0..frames {
        app.update();
    }
    (ALLOCATIONS.load(Ordering::Relaxed) - before) as f64 / frames as f64
}

#[test]
fn a_thousand_dancers_cost_no_more_allocations_per_frame_than_one() {
    let mut one = app_with(1);
    let baseline = allocations_per_frame(&mut one, 120);
    let mut thousand = app_with(1000);
    let crowd = allocations_per_frame(&mut thousand, 120);
    println!("heap allocations per frame: 1 dancer {baseline:.1}, 1000 dancers {crowd:.1}");
    // Whatever Bevy's own frame costs, the dance adds nothing that grows with the dancers.
    assert!(crowd <= baseline + 1.0, "1 dancer: {baseline:.1} allocations per frame, 1000 dancers: {crowd:.1}");
}
