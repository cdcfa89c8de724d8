//! The main scene: sixteen Celtic dancers on a lit floor dance to the bundled
//! song, in four groups of four — two groups in sync with each other, one with
//! dynamics off, one a canon two beats behind.
//!
//! ```text
//! cargo run --release --example troupe                      # a window where there is a display
//! cargo run --release --example troupe -- --frames out/troupe --from 10 --to 14 --fps 24
//! cargo run --release --example troupe -- --seconds 20
//! ```
//! Without a display it renders windowless and writes PNG frames (default
//! `out/troupe/`, song seconds 10 to 14). With no GPU driver it says how to get
//! one (Mesa's software Vulkan works). Built without the `render` feature it
//! plays the song silently and prints the clock instead.

use std::path::PathBuf;

use bevy::prelude::*;
use bevy_music_dance::prelude::*;

/// Command-line options.
#[derive(Resource, Clone, Debug)]
struct Options {
    /// Write PNG frames here (windowless).
    frames: Option<PathBuf>,
    from: f64,
    to: f64,
    fps: f64,
    /// Exit after this many seconds of song.
    seconds: Option<f64>,
}

impl Options {
    fn parse() -> Result<Self, String> {
        let mut options = Self { frames: None, from: 10.0, to: 14.0, fps: 24.0, seconds: None };
        let mut args = std::env::args().skip(1);
        while let Some(flag) = args.next() {
            let mut value = || args.next().ok_or_else(|| format!("{flag} needs a value"));
            let number = |v: String| {
                v.parse::<f64>().ok().filter(|x| x.is_finite() && *x >= 0.0).ok_or(format!("bad number '{v}'"))
            };
            match flag.as_str() {
                "--frames" => options.frames = Some(PathBuf::from(value()?)),
                "--from" => options.from = number(value()?)?,
                "--to" => options.to = number(value()?)?,
                "--fps" => options.fps = number(value()?)?.max(1.0),
                "--seconds" => options.seconds = Some(number(value()?)?),
                other => return Err(format!("unknown option '{other}'")),
            }
        }
        if options.to < options.from {
            return Err("--to must not be before --from".into());
        }
        Ok(options)
    }
}

fn main() -> AppExit {
    let options = match Options::parse() {
        Ok(options) => options,
        Err(message) => {
            eprintln!("{message}\nusage: troupe [--frames DIR] [--from S] [--to S] [--fps N] [--seconds N]");
            return AppExit::error();
        }
    };
    scene::run(options)
}

/// The troupe: which character of `troupes/reel.troupe` each group dances, and its colour.
#[cfg(feature = "render")]
const GROUPS: [(u32, [f32; 3]); 4] =
    [(1, [0.75, 0.2, 0.2]), (2, [0.2, 0.45, 0.8]), (3, [0.25, 0.65, 0.3]), (4, [0.85, 0.65, 0.15])];

fn spawn_song(commands: &mut Commands, assets: &AssetServer) {
    // Beats come from music/reel.beats.ron beside the song when there is one, else the
    // plugin analyses the song in the background.
    commands.spawn(SongPlayer::new(assets.load("music/reel.wav")));
}

fn stop_after(options: Res<Options>, clocks: Query<&SongClock>, mut exit: MessageWriter<AppExit>) {
    let Ok(clock) = clocks.single() else { return };
    let time_up = options.seconds.is_some_and(|s| clock.seconds() >= s);
    if clock.state() == SongState::Finished || time_up {
        exit.write(AppExit::Success);
    }
}

#[cfg(not(feature = "render"))]
mod scene {
    //! Without rendering: the song plays silently and the clock is printed per beat.
    use super::*;

    pub fn run(options: Options) -> AppExit {
        eprintln!("built without the `render` feature: printing the song clock instead of drawing the troupe");
        App::new()
            .add_plugins((
                MinimalPlugins
                    .set(bevy::app::ScheduleRunnerPlugin::run_loop(std::time::Duration::from_secs_f64(1.0 / 60.0))),
                AssetPlugin::default(),
                bevy::log::LogPlugin::default(),
                MusicDancePlugin::default(),
            ))
            .insert_resource(options)
            .add_systems(Startup, |mut commands: Commands, assets: Res<AssetServer>| spawn_song(&mut commands, &assets))
            .add_systems(Update, (print_beats, stop_after))
            .run()
    }

    fn print_beats(mut beats: MessageReader<BeatMessage>, clocks: Query<&SongClock>) {
        let Ok(clock) = clocks.single() else { return };
        for beat in beats.read() {
            let kind = if beat.strong { "strong" } else { "weak" };
            println!(
                "{:7.3} s  beat {:4}  bar {:3} beat {}  {kind}",
                clock.seconds(),
                beat.index,
                beat.bar + 1,
                beat.in_bar
            );
        }
    }
}

#[cfg(feature = "render")]
mod scene {
    //! The 3D scene, in a window or windowless writing frames.
    use std::time::Duration;

    use bevy::app::ScheduleRunnerPlugin;
    use bevy::asset::RenderAssetUsages;
    use bevy::camera::RenderTarget;
    use bevy::core_pipeline::tonemapping::Tonemapping;
    use bevy::render::RenderPlugin;
    use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat, TextureUsages};
    use bevy::render::view::screenshot::{Screenshot, save_to_disk};
    use bevy::time::TimeUpdateStrategy;
    use bevy::window::ExitCondition;
    use bevy::winit::WinitPlugin;
    use bevy_music_dance::character::CharacterLook;

    use super::*;

    const WIDTH: u32 = 1280;
    const HEIGHT: u32 = 720;

    pub fn run(mut options: Options) -> AppExit {
        if let Err(message) = check_gpu() {
            eprintln!("{message}");
            return AppExit::error();
        }
        let has_display = std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
        if options.frames.is_none() && !has_display {
            eprintln!(
                "no display: rendering windowless to out/troupe/ (song seconds {} to {})",
                options.from, options.to
            );
            options.frames = Some(PathBuf::from("out/troupe"));
        }
        let mut app = App::new();
        if let Some(dir) = &options.frames {
            if let Err(error) = std::fs::create_dir_all(dir) {
                eprintln!("cannot create {}: {error}", dir.display());
                return AppExit::error();
            }
            // Windowless: one update per output frame, the song clock stepped exactly 1/fps.
            app.add_plugins((
                DefaultPlugins
                    .set(WindowPlugin { primary_window: None, exit_condition: ExitCondition::DontExit, ..default() })
                    // Every pipeline ready before the first frame, so no frame is written half-drawn.
                    .set(RenderPlugin { synchronous_pipeline_compilation: true, ..default() })
                    .disable::<WinitPlugin>(),
                ScheduleRunnerPlugin::run_loop(Duration::ZERO),
                MusicDancePlugin { audio_output: AudioOutputMode::Silent, ..default() },
            ))
            .insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(1.0 / options.fps)))
            .init_resource::<FrameWriter>()
            .add_systems(Update, (seek_to_start, write_frames).chain());
        } else {
            app.add_plugins((
                DefaultPlugins.set(WindowPlugin {
                    primary_window: Some(Window { title: "bevy_music_dance — troupe".into(), ..default() }),
                    ..default()
                }),
                MusicDancePlugin::default(),
            ));
            #[cfg(feature = "panel")]
            app.add_plugins(bevy_music_dance::MusicDancePanelPlugin);
        }
        app.insert_resource(options)
            .insert_resource(ClearColor(Color::srgb(0.05, 0.05, 0.08)))
            .add_systems(Startup, setup)
            .add_systems(Update, stop_after)
            .run()
    }

    /// Looks for a GPU adapter before bevy does, to explain a missing driver instead of panicking.
    fn check_gpu() -> Result<(), String> {
        let instance = wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle());
        match bevy::tasks::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions::default())) {
            Ok(_) => Ok(()),
            Err(error) => Err(format!(
                "No GPU driver was found ({error}).\n\
                 The troupe needs Vulkan (or Metal/DirectX). Without a GPU, Mesa's software renderer works:\n  \
                 Debian/Ubuntu: sudo apt-get install mesa-vulkan-drivers libvulkan1\n  \
                 Fedora:        sudo dnf install mesa-vulkan-drivers vulkan-loader\n\
                 then run this example again (windowless: --frames out/troupe)."
            )),
        }
    }

    /// Where the windowless camera renders.
    #[derive(Resource)]
    struct Target(Handle<Image>);

    #[derive(Resource, Default)]
    struct FrameWriter {
        started: bool,
        written: u32,
        /// Updates left after the last frame, for the GPU readbacks to land on disk.
        draining: Option<u32>,
    }

    fn setup(
        mut commands: Commands,
        assets: Res<AssetServer>,
        options: Res<Options>,
        mut meshes: ResMut<Assets<Mesh>>,
        mut materials: ResMut<Assets<StandardMaterial>>,
        mut images: ResMut<Assets<Image>>,
    ) {
        spawn_song(&mut commands, &assets);
        let troupe: Handle<Troupe> = assets.load("troupes/reel.troupe");
        // Four rows of four, one group per row, facing the camera (+Z).
        for (row, (character, rgb)) in GROUPS.into_iter().enumerate() {
            for column in 0..4 {
                let x = (column as f32 - 1.5) * 1.6;
                let z = (1.5 - row as f32) * 1.8;
                commands.spawn((
                    Dancer::character(troupe.clone(), character),
                    CharacterLook { body: Color::srgb(rgb[0], rgb[1], rgb[2]), ..default() },
                    Transform::from_xyz(x, 0.0, z),
                ));
            }
        }
        commands.spawn((
            Mesh3d(meshes.add(Plane3d::default().mesh().size(14.0, 12.0))),
            MeshMaterial3d(materials.add(StandardMaterial {
                base_color: Color::srgb(0.45, 0.33, 0.22),
                perceptual_roughness: 0.9,
                ..default()
            })),
        ));
        commands.spawn((
            DirectionalLight { illuminance: 9_000.0, shadow_maps_enabled: true, ..default() },
            Transform::from_xyz(4.0, 9.0, 6.0).looking_at(Vec3::ZERO, Vec3::Y),
        ));
        commands.insert_resource(GlobalAmbientLight { brightness: 350.0, ..default() });
        let camera = (
            Camera3d::default(),
            Tonemapping::AcesFitted,
            Transform::from_xyz(0.0, 4.2, 11.5).looking_at(Vec3::new(0.0, 0.9, 0.0), Vec3::Y),
        );
        if options.frames.is_some() {
            let mut image = Image::new_uninit(
                Extent3d { width: WIDTH, height: HEIGHT, depth_or_array_layers: 1 },
                TextureDimension::D2,
                TextureFormat::Rgba8UnormSrgb,
                RenderAssetUsages::all(),
            );
            image.texture_descriptor.usage |= TextureUsages::RENDER_ATTACHMENT | TextureUsages::COPY_SRC;
            let handle = images.add(image);
            commands.spawn((camera, RenderTarget::from(handle.clone())));
            commands.insert_resource(Target(handle));
        } else {
            commands.spawn(camera);
        }
    }

    /// Holds the song until every dancer has its timeline (the beat map may still be being
    /// analysed), then jumps to `--from` and plays.
    fn seek_to_start(
        options: Res<Options>,
        mut writer: ResMut<FrameWriter>,
        mut songs: Query<(&SongClock, &mut SongPlayback)>,
        dancers: Query<&Choreography>,
    ) {
        let Ok((clock, mut playback)) = songs.single_mut() else { return };
        if writer.started || !clock.is_playing() && !playback.is_paused() {
            return;
        }
        let ready = !dancers.is_empty() && dancers.iter().all(|c| c.timeline().is_some());
        if ready {
            playback.seek(options.from);
            playback.resume();
            writer.started = true;
        } else if !playback.is_paused() {
            playback.pause();
        }
    }

    /// Screenshots every frame from `--from` to `--to` once the dancers dance, then exits.
    fn write_frames(
        mut commands: Commands,
        options: Res<Options>,
        target: Res<Target>,
        mut writer: ResMut<FrameWriter>,
        clocks: Query<&SongClock>,
        mut exit: MessageWriter<AppExit>,
    ) {
        if let Some(left) = &mut writer.draining {
            *left = left.saturating_sub(1);
            if *left == 0 {
                println!("wrote {} frames to {}", writer.written, options.frames.as_ref().unwrap().display());
                exit.write(AppExit::Success);
            }
            return;
        }
        let Ok(clock) = clocks.single() else { return };
        if !writer.started || !clock.is_playing() || clock.seconds() < options.from - 1e-6 {
            return;
        }
        if clock.seconds() > options.to + 1e-6 || clock.state() == SongState::Finished {
            writer.draining = Some(8);
            return;
        }
        let path =
            options.frames.as_ref().unwrap().join(format!("frame_{:05}_{:08.3}s.png", writer.written, clock.seconds()));
        commands.spawn(Screenshot::image(target.0.clone())).observe(save_to_disk(path));
        writer.written += 1;
    }
}
