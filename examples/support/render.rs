//! With the `render` feature: a window where there is a display, else windowless
//! rendering into an image, one PNG per frame of the asked-for span.

use std::path::PathBuf;
use std::time::Duration;

use bevy::app::ScheduleRunnerPlugin;
use bevy::asset::RenderAssetUsages;
use bevy::camera::RenderTarget;
use bevy::prelude::*;
use bevy::render::RenderPlugin;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat, TextureUsages};
use bevy::render::view::screenshot::{Screenshot, save_to_disk};
use bevy::time::TimeUpdateStrategy;
use bevy::window::ExitCondition;
use bevy::winit::WinitPlugin;
use bevy_music_dance::prelude::*;

use super::{Example, Options, Presentation, SceneStart, Seconds, Timebase};

const WIDTH: u32 = 1280;
const HEIGHT: u32 = 720;

pub fn build(app: &mut App, example: &Example, mut options: Options) -> Result<(), AppExit> {
    if let Err(message) = check_gpu(example.name) {
        eprintln!("{message}");
        return Err(AppExit::error());
    }
    let has_display = std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    if options.frames.is_none() && !has_display {
        let dir = PathBuf::from("out").join(example.name);
        eprintln!(
            "no display: rendering windowless to {}/ (seconds {} to {})",
            dir.display(),
            options.from,
            options.to
        );
        options.frames = Some(dir);
    }
    if let Some(dir) = &options.frames {
        // The frame writer ends at `--to` (see `stop_after`), so `--seconds` ends it there.
        if let Some(seconds) = options.seconds {
            options.to = options.to.min(seconds);
        }
        if let Err(error) = std::fs::create_dir_all(dir) {
            eprintln!("cannot create {}: {error}", dir.display());
            return Err(AppExit::error());
        }
        // Windowless: one update per output frame, the clocks stepped exactly 1/fps.
        let frame = Duration::from_secs_f64(1.0 / options.fps);
        app.add_plugins((
            DefaultPlugins
                .set(WindowPlugin { primary_window: None, exit_condition: ExitCondition::DontExit, ..default() })
                // Every pipeline ready before the first frame, so no frame is written half-drawn.
                .set(RenderPlugin { synchronous_pipeline_compilation: true, ..default() })
                .disable::<WinitPlugin>(),
            ScheduleRunnerPlugin::run_loop(Duration::ZERO),
            MusicDancePlugin { audio_output: AudioOutputMode::Silent, ..default() },
        ))
        .insert_resource(TimeUpdateStrategy::ManualDuration(frame))
        .insert_resource(Presentation::Frames)
        .init_resource::<FrameWriter>()
        .add_systems(PreStartup, create_target)
        .add_observer(render_to_target)
        .add_systems(Update, (hold_until_ready, write_frames).chain());
        // The scene's time keeps up with the song's however long a frame is (bevy clamps a
        // virtual step to 250 ms).
        app.world_mut().resource_mut::<Time<Virtual>>().set_max_delta(frame.max(Duration::from_millis(250)));
    } else {
        app.add_plugins((
            DefaultPlugins.set(WindowPlugin {
                primary_window: Some(Window { title: format!("bevy_music_dance — {}", example.name), ..default() }),
                ..default()
            }),
            MusicDancePlugin::default(),
        ))
        .insert_resource(Presentation::Window);
        #[cfg(feature = "panel")]
        app.add_plugins(bevy_music_dance::MusicDancePanelPlugin);
    }
    app.insert_resource(options).insert_resource(ClearColor(Color::srgb(0.05, 0.05, 0.08)));
    Ok(())
}

/// Looks for a GPU adapter before bevy does, to explain a missing driver instead of panicking.
fn check_gpu(name: &str) -> Result<(), String> {
    let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
    match bevy::tasks::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default())) {
        Ok(_) => Ok(()),
        Err(error) => Err(format!(
            "No GPU driver was found ({error}).\n\
             The {name} example needs Vulkan (or Metal/DirectX). Without a GPU, Mesa's software renderer works:\n  \
             Debian/Ubuntu: sudo apt-get install mesa-vulkan-drivers libvulkan1\n  \
             Fedora:        sudo dnf install mesa-vulkan-drivers vulkan-loader\n\
             then run this example again (windowless: --frames out/{name})."
        )),
    }
}

/// The image windowless cameras render into.
#[derive(Resource)]
struct FrameTarget(Handle<Image>);

fn create_target(mut commands: Commands, mut images: ResMut<Assets<Image>>) {
    let mut image = Image::new_uninit(
        Extent3d { width: WIDTH, height: HEIGHT, depth_or_array_layers: 1 },
        TextureDimension::D2,
        TextureFormat::Rgba8UnormSrgb,
        RenderAssetUsages::all(),
    );
    image.texture_descriptor.usage |= TextureUsages::RENDER_ATTACHMENT | TextureUsages::COPY_SRC;
    commands.insert_resource(FrameTarget(images.add(image)));
}

/// Windowless, the example's camera renders into the frame image.
fn render_to_target(add: On<Add, Camera3d>, target: Res<FrameTarget>, mut commands: Commands) {
    commands.entity(add.entity).insert(RenderTarget::from(target.0.clone()));
}

#[derive(Resource, Default)]
struct FrameWriter {
    started: bool,
    written: u32,
    /// Updates left after the last frame, for the GPU readbacks to land on disk.
    draining: Option<u32>,
}

/// Holds the scene until every dancer has its timeline (the beat map may still be being
/// analysed). Then, counting song time, jumps to `--from` and plays; counting scene time,
/// lets the scene's time run from here.
fn hold_until_ready(
    options: Res<Options>,
    timebase: Res<Timebase>,
    mut writer: ResMut<FrameWriter>,
    mut start: ResMut<SceneStart>,
    mut time: ResMut<Time<Virtual>>,
    mut songs: Query<(&SongClock, &mut SongPlayback)>,
    dancers: Query<&Choreography>,
) {
    if writer.started {
        return;
    }
    let ready = !dancers.is_empty() && dancers.iter().all(|c| c.timeline().is_some());
    match *timebase {
        Timebase::Song => {
            let Ok((clock, mut playback)) = songs.single_mut() else { return };
            if !clock.is_playing() && !playback.is_paused() {
                return;
            }
            if ready {
                playback.seek(options.from);
                playback.resume();
                writer.started = true;
            } else if !playback.is_paused() {
                playback.pause();
            }
        }
        Timebase::Scene => {
            if ready {
                time.unpause();
                start.0 = Some(time.elapsed_secs_f64());
                writer.started = true;
            } else {
                time.pause();
            }
        }
    }
}

/// Screenshots every frame from `--from` to `--to` once the scene runs, then exits.
fn write_frames(
    mut commands: Commands,
    options: Res<Options>,
    seconds: Seconds,
    target: Res<FrameTarget>,
    mut writer: ResMut<FrameWriter>,
    clocks: Query<&SongClock>,
    mut exit: MessageWriter<AppExit>,
) {
    let Some(dir) = &options.frames else { return };
    if let Some(left) = &mut writer.draining {
        *left = left.saturating_sub(1);
        if *left == 0 {
            println!("wrote {} frames to {}", writer.written, dir.display());
            exit.write(AppExit::Success);
        }
        return;
    }
    let Ok(clock) = clocks.single() else { return };
    if !writer.started {
        return;
    }
    // A finished song is not playing: ask first, or the writer would wait for ever.
    let finished = clock.state() == SongState::Finished;
    // The frame at `--from` is the one where the song has just jumped there: it starts
    // playing an update later, a frame on.
    let at_from = writer.written == 0 && clock.jumped();
    if !finished && *seconds.timebase == Timebase::Song && !clock.is_playing() && !at_from {
        return;
    }
    let seconds = seconds.now(clock);
    if seconds > options.to + 1e-6 || finished {
        writer.draining = Some(8);
        return;
    }
    if seconds < options.from - 1e-6 {
        return;
    }
    let path = dir.join(format!("frame_{:05}_{seconds:08.3}s.png", writer.written));
    commands.spawn(Screenshot::image(target.0.clone())).observe(save_to_disk(path));
    writer.written += 1;
}
