//! The hip-hop system (the thesis's mapping scripts): three dancers map moves onto the
//! bundled song's strong and weak beats and loud passages. Two drum and throw their sticks
//! (`grooves/drums.groove`, one of them smaller), one dances the thesis's figure 4.1
//! mapping (`grooves/party.groove`) holding its sticks. The drum and the drumsticks are the
//! plugin's `DanceProp` entities; the example gives them meshes.
//!
//! ```text
//! cargo run --release --features render --example hiphop                     # a window where there is a display
//! cargo run --release --features render --example hiphop -- --frames out/hiphop --from 20 --to 24 --fps 24
//! ```
//! Without a display it renders windowless (`--from`/`--to` are song seconds). Built
//! without the `render` feature it prints the beats and every drum hit and throw instead.

#[path = "support/mod.rs"]
mod support;

use bevy::prelude::*;
use bevy_music_dance::prelude::*;
use support::{Example, Timebase};

const EXAMPLE: Example = Example { name: "hiphop", from: 20.0, to: 24.0, timebase: Timebase::Song };

fn main() -> AppExit {
    support::main(EXAMPLE, |app| {
        app.add_systems(Startup, setup);
        #[cfg(feature = "render")]
        app.add_systems(Startup, props::stage).add_systems(Update, props::dress_props);
        #[cfg(not(feature = "render"))]
        app.add_systems(Update, print_prop_moves);
    })
}

/// The dancers: script, leg length (metres), place on the floor, colour.
const DANCERS: [(&str, f32, f32, [f32; 3]); 3] = [
    ("grooves/drums.groove", 0.75, -2.0, [0.55, 0.25, 0.75]),
    ("grooves/party.groove", 0.9, 0.0, [0.9, 0.55, 0.1]),
    ("grooves/drums.groove", 0.9, 2.0, [0.15, 0.6, 0.65]),
];

fn setup(mut commands: Commands, assets: Res<AssetServer>) {
    commands.spawn(SongPlayer::new(assets.load("music/reel.wav")));
    for (script, leg, x, rgb) in DANCERS {
        commands.spawn((
            Dancer::groove(assets.load(script)).with_leg_length(leg),
            support::look(rgb),
            Transform::from_xyz(x, 0.0, 0.0),
        ));
    }
}

/// Without rendering: who hits the drum and who throws a stick, as it happens.
#[cfg(not(feature = "render"))]
fn print_prop_moves(mut started: MessageReader<MoveStarted>, dancers: Query<(&Dancer, &Choreography)>) {
    for start in started.read() {
        let timed = start.dance_move.timed_move();
        let Ok((dancer, choreography)) = dancers.get(start.dancer) else { continue };
        if matches!(timed.name.as_str(), "DRUM" | "THROWOBJECT") {
            let (time, leg) = (choreography.time(), dancer.leg_length);
            println!("{time:7.3} s  {} with {:?} (the {leg:.2} m dancer)", timed.name, timed.part);
        }
    }
}

/// The stage and the props' meshes (the `render` feature).
#[cfg(feature = "render")]
mod props {
    use std::f32::consts::FRAC_PI_2;

    use bevy::prelude::*;
    use bevy_music_dance::choreo::groove::ObjectKind;
    use bevy_music_dance::dance::{DanceProp, DanceProps};

    /// A lit floor and a camera above and to the right, to see the drum heads.
    pub fn stage(
        mut commands: Commands,
        mut meshes: ResMut<Assets<Mesh>>,
        mut materials: ResMut<Assets<StandardMaterial>>,
    ) {
        super::support::stage::lit_floor(&mut commands, &mut meshes, &mut materials, Vec2::new(24.0, 24.0));
        commands.spawn(super::support::stage::camera(Vec3::new(0.6, 1.9, 3.7), Vec3::new(0.0, 0.7, 0.0)));
    }

    /// Gives each new prop its mesh: a drum on a stand, or a drumstick along the prop's +Z.
    pub fn dress_props(
        mut commands: Commands,
        mut meshes: ResMut<Assets<Mesh>>,
        mut materials: ResMut<Assets<StandardMaterial>>,
        new_props: Query<(Entity, &DanceProp, &ChildOf), Added<DanceProp>>,
        dancers: Query<&DanceProps>,
    ) {
        let mut material = |rgb: [f32; 3], roughness: f32| {
            materials.add(StandardMaterial {
                base_color: Color::srgb(rgb[0], rgb[1], rgb[2]),
                perceptual_roughness: roughness,
                ..default()
            })
        };
        for (entity, prop, child_of) in &new_props {
            let Ok(dance_props) = dancers.get(child_of.parent()) else { continue };
            let Some(object) = dance_props.scene.objects.get(prop.index) else { continue };
            commands.entity(entity).insert(Visibility::default());
            let mut part = |mesh: Mesh, material: Handle<StandardMaterial>, transform: Transform| {
                commands.spawn((Mesh3d(meshes.add(mesh)), MeshMaterial3d(material), transform, ChildOf(entity)));
            };
            match object.kind {
                ObjectKind::Drum { top, radius } => {
                    // The prop is the centre of the drum head; the shell hangs below it on a stand.
                    let depth = 0.45 * radius;
                    let head = Cylinder::new(radius, 0.006);
                    part(head.into(), material([0.92, 0.9, 0.84], 0.6), Transform::from_xyz(0.0, -0.003, 0.0));
                    let shell = Cylinder::new(radius * 0.98, depth);
                    let below_head = Transform::from_xyz(0.0, -0.008 - depth / 2.0, 0.0);
                    part(shell.into(), material([0.75, 0.1, 0.12], 0.3), below_head);
                    let pole = (top.y - depth).max(0.0);
                    let stand = Cylinder::new(0.015, pole);
                    let metal = material([0.6, 0.6, 0.62], 0.35);
                    part(stand.into(), metal.clone(), Transform::from_xyz(0.0, -depth - pole / 2.0, 0.0));
                    let foot = Cylinder::new(0.5 * radius, 0.02);
                    part(foot.into(), metal, Transform::from_xyz(0.0, 0.01 - top.y, 0.0));
                }
                ObjectKind::Held { .. } => {
                    // The grip is the prop's origin; the stick points along +Z, a little of it behind the hand.
                    let length = dance_props.scene.grip.stick_length;
                    let stick = Capsule3d::new(0.012, length);
                    let along_z = Quat::from_rotation_x(FRAC_PI_2);
                    let at = Transform::from_xyz(0.0, 0.0, 0.42 * length).with_rotation(along_z);
                    part(stick.into(), material([0.85, 0.7, 0.45], 0.7), at);
                }
            }
        }
    }
}
