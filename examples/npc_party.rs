//! A small game scene: a dance hall with low walls and coloured lights. The player walks
//! in (arrow keys or WASD) and the music starts; four NPCs waiting outside walk in and join
//! the dance, each flashing the floor under it whenever it starts a move (the plugin's
//! `MoveStarted` event), while the hall's lights pulse on the beats (`SongBeat`). Three
//! other NPCs keep strolling around the hall. Everyone walks with the same built-in
//! character that dances: the game writes a walking gait into its rig controls.
//!
//! ```text
//! cargo run --release --features render --example npc_party              # a window: walk in yourself
//! cargo run --release --features render --example npc_party -- --frames out/npc_party --from 0 --to 20 --fps 12
//! ```
//! Windowless (`--frames`, or no display) the player's walk is scripted and `--from`/`--to`
//! count seconds of the scene, so the frames show the whole story. Built without the
//! `render` feature the same scene plays headless and prints who does what.

#[path = "support/mod.rs"]
mod support;
#[path = "npc_party/walk.rs"]
mod walk;

use bevy::prelude::*;
use bevy_music_dance::motion::BodyDims;
use bevy_music_dance::prelude::*;
use support::{Example, Presentation, Timebase};
use walk::Gait;

const EXAMPLE: Example = Example { name: "npc_party", from: 0.0, to: 20.0, timebase: Timebase::Scene };

/// The hall's floor: x from -HALL_X to HALL_X, z from HALL_BACK to HALL_FRONT.
const HALL_X: f32 = 4.0;
const HALL_BACK: f32 = -4.0;
const HALL_FRONT: f32 = 2.0;
/// Just outside and just inside the door.
const DOOR_OUT: Vec2 = Vec2::new(0.0, 2.8);
const DOOR_IN: Vec2 = Vec2::new(0.0, 1.0);

fn main() -> AppExit {
    support::main(EXAMPLE, |app| {
        app.add_systems(Startup, setup)
            .add_systems(Update, (follow_routes, steer, start_party, join_dance).chain())
            // The walk replaces the dance's controls after the dance systems wrote them.
            .add_systems(
                PostUpdate,
                pose_walkers.after(MusicDanceSystems::Choreography).before(MusicDanceSystems::Pose),
            );
        #[cfg(feature = "render")]
        {
            app.add_systems(Startup, show::stage)
                .add_systems(Update, show::drive_player.before(steer).run_if(show::played_by_hand))
                .add_systems(Update, (show::pulse_lights, show::add_flash_discs, show::show_flashes));
        }
    })
}

/// The one the keyboard (or the script) moves.
#[derive(Component)]
struct Player;

/// A non-player character; a party-goer has a place on the dance floor.
#[derive(Component)]
struct Npc {
    name: &'static str,
    spot: Option<Vec2>,
}

/// Whether the game or the dance moves the character's body.
#[derive(Component, Clone, Copy, PartialEq)]
enum Mode {
    Walking,
    /// Dancing, `blend` (0..1) of the way from the walk into the dance; `anchor` is where
    /// the dance had taken the dancer when it joined (it joins where it stands).
    Dancing {
        blend: f32,
        anchor: Option<Vec3>,
    },
}

/// Where a character wants to go now (metres per second on the floor), and which way to
/// face when it stands.
#[derive(Component, Default)]
struct Steering {
    velocity: Vec2,
    face: Option<Vec2>,
}

/// Points on the floor to walk through.
#[derive(Component)]
struct Route {
    points: Vec<Vec2>,
    next: usize,
    looping: bool,
    speed: f32,
    /// Seconds to wait before setting off.
    wait: f32,
    /// The way to face at the end.
    face: Option<Vec2>,
}

impl Route {
    fn new(points: Vec<Vec2>, speed: f32) -> Self {
        Self { points, next: 0, looping: false, speed, wait: 0.0, face: None }
    }

    fn done(&self) -> bool {
        !self.looping && self.next >= self.points.len()
    }
}

/// When an NPC's latest move started (song seconds; its floor flashes then, fading), and
/// the flash's colour.
#[derive(Component, Default)]
#[cfg_attr(not(feature = "render"), allow(dead_code))] // shown only with `render`
struct Flash {
    since: f64,
    hue: f32,
}

/// Set when the player has walked in and the music plays.
#[derive(Resource)]
struct PartyStarted;

/// The party-goers dance what the plugin writes for the song (`Dancer::auto`: no script), two
/// of them a canon some beats late.
const PARTY_GOERS: [(&str, f64, Vec2, Vec2, [f32; 3]); 4] = [
    // name, beats late, waiting outside, place on the floor, colour
    ("Aoife", 0.0, Vec2::new(2.1, 2.8), Vec2::new(-1.9, -0.5), [0.8, 0.2, 0.3]),
    ("Brendan", 2.0, Vec2::new(2.9, 3.4), Vec2::new(1.9, -0.5), [0.2, 0.45, 0.85]),
    ("Ciara", 0.0, Vec2::new(3.6, 2.7), Vec2::new(-0.8, -1.9), [0.25, 0.7, 0.35]),
    ("Declan", 2.0, Vec2::new(2.5, 3.9), Vec2::new(0.8, -1.9), [0.9, 0.6, 0.15]),
];

const STROLLERS: [(&str, f32, [f32; 3]); 3] =
    [("Eimear", 1.0, [0.55, 0.4, 0.7]), ("Fionn", 1.15, [0.45, 0.55, 0.55]), ("Gráinne", 0.9, [0.7, 0.5, 0.4])];

/// The strollers' loop around the hall.
const LOOP: [Vec2; 4] = [Vec2::new(-5.4, 4.6), Vec2::new(5.4, 4.6), Vec2::new(5.4, -5.4), Vec2::new(-5.4, -5.4)];

fn setup(
    mut commands: Commands,
    assets: Res<AssetServer>,
    presentation: Res<Presentation>,
    options: Res<support::Options>,
) {
    // The music waits for the player: spawned paused, resumed when the player walks in. Any
    // song will do (`--song music/medley.wav`): the dance is written for it.
    let mut playback = SongPlayback::default();
    playback.pause();
    let song = options.song.clone().unwrap_or_else(|| "music/reel.wav".into());
    commands.spawn((SongPlayer::new(assets.load(song)), playback));
    // Everyone is a dancer, so everyone has the built-in character; the walk drives it
    // (the dance on hold) until the dance does.
    let character = |commands: &mut Commands, late: f64, at: Vec2, rgb: [f32; 3]| {
        commands
            .spawn((
                Dancer::auto().with_offset_beats(late),
                DanceOnHold,
                support::look(rgb),
                Transform::from_xyz(at.x, 0.0, at.y),
                Mode::Walking,
                Gait::default(),
                Steering::default(),
            ))
            .id()
    };
    let start = Vec2::new(-3.4, 3.4);
    let player = character(&mut commands, 0.0, start, [0.95, 0.95, 0.9]);
    commands.entity(player).insert(Player);
    if presentation.is_scripted() {
        // Nobody at the keyboard: the player walks in by itself, then steps aside.
        let points = vec![Vec2::new(-0.5, 3.1), Vec2::new(0.0, 2.5), Vec2::new(0.0, 1.4), Vec2::new(-2.5, 1.1)];
        commands.entity(player).insert(Route { face: Some(Vec2::new(0.2, -1.0)), ..Route::new(points, 1.4) });
    } else {
        info!("you are the one in white: walk into the hall with the arrow keys or WASD");
    }
    for (name, late, waiting, spot, rgb) in PARTY_GOERS {
        let npc = character(&mut commands, late, waiting, rgb);
        commands
            .entity(npc)
            .insert((Npc { name, spot: Some(spot) }, Flash::default(), Steering { face: Some(-waiting), ..default() }))
            .observe(react_to_move);
    }
    for (k, (name, speed, rgb)) in STROLLERS.into_iter().enumerate() {
        // Spread along the loop, each starting on a different side.
        let at = LOOP[k].lerp(LOOP[(k + 1) % LOOP.len()], 0.5);
        let npc = character(&mut commands, 0.0, at, rgb);
        let route = Route { looping: true, next: (k + 1) % LOOP.len(), ..Route::new(LOOP.to_vec(), speed) };
        commands.entity(npc).insert((Npc { name, spot: None }, route));
    }
}

/// Turns each route into the velocity towards its next point.
fn follow_routes(time: Res<Time>, mut walkers: Query<(&Transform, &mut Route, &mut Steering)>) {
    let dt = time.delta_secs();
    for (transform, mut route, mut steering) in &mut walkers {
        steering.face = route.face.or(steering.face);
        if route.wait > 0.0 {
            route.wait -= dt;
            steering.velocity = Vec2::ZERO;
            continue;
        }
        if route.done() {
            steering.velocity = Vec2::ZERO;
            continue;
        }
        let here = transform.translation.xz();
        let last = !route.looping && route.next + 1 == route.points.len();
        let to = route.points[route.next] - here;
        if to.length() < if last { 0.05 } else { 0.4 } {
            route.next = if route.looping { (route.next + 1) % route.points.len() } else { route.next + 1 };
            continue;
        }
        // Slow down into the last point.
        let speed = if last { route.speed * (to.length() / 0.8).min(1.0) } else { route.speed };
        steering.velocity = to.normalize() * speed;
    }
}

/// Moves and turns every walker, and moves its gait on by the distance walked.
fn steer(time: Res<Time>, mut walkers: Query<(&Steering, &Dancer, &mut Transform, &mut Gait)>) {
    const ACCELERATION: f32 = 3.0;
    const TURN_RATE: f32 = 5.0;
    let dt = time.delta_secs();
    for (steering, dancer, mut transform, mut gait) in &mut walkers {
        let wanted = steering.velocity.length();
        gait.speed += (wanted - gait.speed).clamp(-ACCELERATION * dt, ACCELERATION * dt);
        let facing = if wanted > 1e-3 { Some(steering.velocity) } else { steering.face };
        if let Some(direction) = facing.filter(|d| d.length() > 1e-3) {
            let turn = forward(&transform).angle_to(direction);
            transform.rotate_y(-turn.clamp(-TURN_RATE * dt, TURN_RATE * dt));
        }
        let step = gait.speed * dt;
        let ahead = forward(&transform);
        transform.translation += Vec3::new(ahead.x, 0.0, ahead.y) * step;
        gait.advance(step, &BodyDims::from_leg_length(dancer.leg_length));
    }
}

/// Where a dancer faces (its +Z) on the floor.
fn forward(transform: &Transform) -> Vec2 {
    (transform.rotation * Vec3::Z).xz().normalize_or(Vec2::Y)
}

/// When the player is inside the hall, the music starts and the party-goers go in.
fn start_party(
    mut commands: Commands,
    time: Res<Time>,
    started: Option<Res<PartyStarted>>,
    player: Single<&Transform, With<Player>>,
    mut songs: Query<&mut SongPlayback>,
    party_goers: Query<(Entity, &Npc, &Transform)>,
) {
    let at = player.translation.xz();
    let inside = at.x.abs() < HALL_X - 0.2 && at.y > HALL_BACK && at.y < HALL_FRONT - 0.2;
    if started.is_some() || !inside {
        return;
    }
    for mut playback in &mut songs {
        playback.resume();
    }
    commands.insert_resource(PartyStarted);
    info!("{:.2} s: the player is in, music!", time.elapsed_secs());
    // One after another through the door, nearest first, then to their places, facing the front.
    let mut goers: Vec<_> = party_goers
        .iter()
        .filter_map(|(entity, npc, transform)| Some((entity, npc.spot?, transform.translation.xz().distance(DOOR_OUT))))
        .collect();
    goers.sort_by(|a, b| a.2.total_cmp(&b.2));
    for (k, (entity, spot, _)) in goers.into_iter().enumerate() {
        let route =
            Route { wait: 0.9 * k as f32, face: Some(Vec2::Y), ..Route::new(vec![DOOR_OUT, DOOR_IN, spot], 1.3) };
        commands.entity(entity).insert(route);
    }
}

/// A party-goer that has reached its place starts dancing.
fn join_dance(mut commands: Commands, time: Res<Time>, mut npcs: Query<(Entity, &Npc, &Route, &Gait, &mut Mode)>) {
    for (entity, npc, route, gait, mut mode) in &mut npcs {
        if npc.spot.is_some() && *mode == Mode::Walking && route.done() && gait.speed < 0.05 {
            info!("{:.2} s: {} joins the dance", time.elapsed_secs(), npc.name);
            *mode = Mode::Dancing { blend: 0.0, anchor: None };
            commands.entity(entity).remove::<DanceOnHold>();
        }
    }
}

/// Seconds from the walk into the dance.
const BLEND_SECONDS: f32 = 0.6;

/// Writes the walk into the rig controls of everyone walking, and blends a new dancer
/// from its last walking pose into the dance (which the plugin has just sampled).
fn pose_walkers(time: Res<Time>, mut walkers: Query<(&Gait, &Dancer, &Choreography, &mut Mode, &mut DancerControls)>) {
    for (gait, dancer, choreography, mut mode, mut controls) in &mut walkers {
        let walking = gait.controls(&BodyDims::from_leg_length(dancer.leg_length));
        match &mut *mode {
            Mode::Dancing { blend, anchor } if choreography.timeline().is_some() => {
                // The song is well under way when a dancer joins: its dance may have
                // travelled; it carries on from the dancer's place.
                let travelled = controls.0.locator.position * Vec3::new(1.0, 0.0, 1.0);
                let dance = walk::shifted(&controls.0, -*anchor.get_or_insert(travelled));
                *blend = (*blend + time.delta_secs() / BLEND_SECONDS).min(1.0);
                let w = *blend * *blend * (3.0 - 2.0 * *blend);
                controls.0 = walk::blend(&walking, &dance, w);
            }
            // Walking, or at its place before the song's beats are known.
            _ => controls.0 = walking,
        }
    }
}

/// A dancing NPC starting a move (the plugin's `MoveStarted` event on its entity): its floor
/// flashes in the move's colour.
fn react_to_move(
    started: On<MoveStarted>,
    mut npcs: Query<(&Npc, &Mode, &Choreography, &mut Flash)>,
    presentation: Res<Presentation>,
) {
    let Ok((npc, mode, choreography, mut flash)) = npcs.get_mut(started.dancer) else { return };
    if !matches!(mode, Mode::Dancing { .. }) {
        return;
    }
    let name = started.dance_move.name();
    // The same move, the same colour.
    let hue = name.bytes().fold(0u32, |h, b| h.wrapping_mul(31).wrapping_add(b as u32)) % 360;
    *flash = Flash { since: started.dance_move.timed_move().start, hue: hue as f32 };
    if *presentation == Presentation::Print {
        println!("{:7.3} s  {} starts {name}", choreography.time(), npc.name);
    }
}

/// The scene's looks and the keyboard (the `render` feature).
#[cfg(feature = "render")]
mod show {
    use super::*;
    use crate::walk::WALK_SPEED;

    /// The door is the gap in the front wall, |x| < DOOR.
    const DOOR: f32 = 0.9;

    /// Set on the hall's lights: their colour's brightness between beats.
    #[derive(Component)]
    pub struct BeatLight {
        base: f32,
    }

    /// The floor disc under a party-goer that shows its [`Flash`].
    #[derive(Component)]
    pub struct FlashDisc(Handle<StandardMaterial>);

    pub fn played_by_hand(presentation: Res<Presentation>) -> bool {
        !presentation.is_scripted()
    }

    /// Arrows or WASD walk the player, relative to the camera (up = away from it).
    pub fn drive_player(keys: Res<ButtonInput<KeyCode>>, mut player: Single<&mut Steering, With<Player>>) {
        let pressed = |a: KeyCode, b: KeyCode| keys.pressed(a) || keys.pressed(b);
        let mut direction = Vec2::ZERO;
        if pressed(KeyCode::ArrowUp, KeyCode::KeyW) {
            direction.y -= 1.0;
        }
        if pressed(KeyCode::ArrowDown, KeyCode::KeyS) {
            direction.y += 1.0;
        }
        if pressed(KeyCode::ArrowLeft, KeyCode::KeyA) {
            direction.x -= 1.0;
        }
        if pressed(KeyCode::ArrowRight, KeyCode::KeyD) {
            direction.x += 1.0;
        }
        player.velocity = direction.normalize_or_zero() * 1.2 * WALK_SPEED;
    }

    /// The ground, the hall (floor, low walls, a door frame), the lights and the camera.
    pub fn stage(
        mut commands: Commands,
        mut meshes: ResMut<Assets<Mesh>>,
        mut materials: ResMut<Assets<StandardMaterial>>,
    ) {
        let mut matte = |rgb: [f32; 3]| {
            materials.add(StandardMaterial {
                base_color: Color::srgb(rgb[0], rgb[1], rgb[2]),
                perceptual_roughness: 0.9,
                ..default()
            })
        };
        let ground = matte([0.18, 0.24, 0.16]);
        let floor = matte([0.5, 0.36, 0.22]);
        let wall = matte([0.78, 0.74, 0.66]);
        let mut block = |size: Vec3, at: Vec3, material: &Handle<StandardMaterial>| {
            commands.spawn((
                Mesh3d(meshes.add(Cuboid::from_size(size))),
                MeshMaterial3d(material.clone()),
                Transform::from_translation(at),
            ));
        };
        block(Vec3::new(40.0, 0.02, 40.0), Vec3::new(0.0, -0.02, -6.0), &ground);
        let (width, depth) = (2.0 * HALL_X, HALL_FRONT - HALL_BACK);
        let middle = 0.5 * (HALL_FRONT + HALL_BACK);
        block(Vec3::new(width, 0.02, depth), Vec3::new(0.0, -0.005, middle), &floor);
        // Low walls, so the camera sees in; the front one has the door.
        let (high, thick) = (0.7, 0.15);
        block(Vec3::new(width, high, thick), Vec3::new(0.0, high / 2.0, HALL_BACK), &wall);
        for side in [-1.0, 1.0] {
            block(Vec3::new(thick, high, depth), Vec3::new(side * HALL_X, high / 2.0, middle), &wall);
            let piece = HALL_X - DOOR;
            block(Vec3::new(piece, high, thick), Vec3::new(side * (DOOR + piece / 2.0), high / 2.0, HALL_FRONT), &wall);
            block(Vec3::new(0.25, 1.1, 0.25), Vec3::new(side * DOOR, 0.55, HALL_FRONT), &wall);
        }
        // An evening: a dim moon, and the hall's coloured lights that pulse on the beats.
        commands.spawn((
            DirectionalLight { illuminance: 1_200.0, shadow_maps_enabled: true, ..default() },
            Transform::from_xyz(-4.0, 9.0, 5.0).looking_at(Vec3::ZERO, Vec3::Y),
        ));
        commands.insert_resource(GlobalAmbientLight { brightness: 150.0, ..default() });
        for (x, z, rgb) in [(-2.5, -2.8, [1.0, 0.35, 0.7]), (2.5, -2.8, [0.35, 0.7, 1.0]), (0.0, 0.3, [1.0, 0.8, 0.4])]
        {
            commands.spawn((
                PointLight { color: Color::srgb(rgb[0], rgb[1], rgb[2]), range: 12.0, ..default() },
                BeatLight { base: 1_500_000.0 },
                Transform::from_xyz(x, 2.6, z),
            ));
        }
        commands.spawn(support::stage::camera(Vec3::new(0.0, 6.0, 9.5), Vec3::new(0.0, 0.3, -0.8)));
    }

    /// Gives every NPC that flashes a disc under its feet to flash.
    pub fn add_flash_discs(
        mut commands: Commands,
        mut meshes: ResMut<Assets<Mesh>>,
        mut materials: ResMut<Assets<StandardMaterial>>,
        npcs: Query<Entity, Added<Flash>>,
        mut disc: Local<Option<Handle<Mesh>>>,
    ) {
        for entity in &npcs {
            let disc = disc.get_or_insert_with(|| meshes.add(Cylinder::new(0.5, 0.01)));
            let material = materials.add(StandardMaterial {
                base_color: Color::NONE,
                alpha_mode: AlphaMode::Blend,
                unlit: true,
                ..default()
            });
            commands.spawn((
                Mesh3d(disc.clone()),
                MeshMaterial3d(material.clone()),
                FlashDisc(material),
                Transform::from_xyz(0.0, 0.01, 0.0),
                ChildOf(entity),
            ));
        }
    }

    /// Every beat brightens the hall's lights, strong beats most; between beats they fade.
    pub fn pulse_lights(
        time: Res<Time>,
        mut beats: MessageReader<SongBeat>,
        mut pulse: Local<f32>,
        mut lights: Query<(&BeatLight, &mut PointLight)>,
    ) {
        *pulse *= (-6.0 * time.delta_secs()).exp();
        for beat in beats.read() {
            *pulse = pulse.max(if beat.strong { 1.0 } else { 0.55 });
        }
        for (light, mut point) in &mut lights {
            point.intensity = light.base * (0.4 + 1.6 * *pulse);
        }
    }

    /// Shows each flash on its disc, fading over the second after the move started.
    pub fn show_flashes(
        npcs: Query<(&Flash, &Choreography, &Children)>,
        discs: Query<&FlashDisc>,
        mut materials: ResMut<Assets<StandardMaterial>>,
    ) {
        for (flash, choreography, children) in &npcs {
            let age = (choreography.time() - flash.since).max(0.0) as f32;
            let level = if flash.since > 0.0 { (-3.0 * age).exp() } else { 0.0 };
            for disc in discs.iter_many(children) {
                if let Some(mut material) = materials.get_mut(&disc.0) {
                    material.base_color = Color::hsla(flash.hue, 0.9, 0.6, 0.85 * level);
                }
            }
        }
    }
}
