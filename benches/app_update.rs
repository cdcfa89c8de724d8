//! The dance inside a headless Bevy app, one thread: `app.update()` per 60 Hz frame for 1,
//! 100, 1,000 and 10,000 dancers of the demo troupe (song clock → timelines → controls → IK
//! → joint `Transform`s → Bevy's transform propagation), and — with the
//! `animation-baseline` feature — the same numbers of characters with the same skeleton
//! played by Bevy's own `AnimationPlayer`/`AnimationGraph` from a clip baked from the same
//! dance (what a Bevy user would use instead). Both apps are identical otherwise. The dance
//! is also measured without transform propagation: the plugin's own cost.
//!
//! ```text
//! cargo bench --bench app_update --features animation-baseline
//! ```

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};

#[path = "../tests/common/crowd.rs"]
mod crowd;

const SIZES: [usize; 4] = [1, 100, 1_000, 10_000];

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("app_update");
    group.sample_size(20);
    for size in SIZES {
        group.throughput(Throughput::Elements(size as u64));
        for (name, propagate) in [("music_dance", true), ("music_dance_without_propagation", false)] {
            let mut app = crowd::crowd_app(size, propagate);
            group.bench_function(BenchmarkId::new(name, size), |b| b.iter(|| app.update()));
        }
        #[cfg(feature = "animation-baseline")]
        {
            let mut app = baseline::animation_player_app(size);
            group.bench_function(BenchmarkId::new("animation_player", size), |b| b.iter(|| app.update()));
        }
    }
    #[cfg(not(feature = "animation-baseline"))]
    eprintln!("(run with --features animation-baseline for Bevy's AnimationPlayer on the same skeleton)");
    group.finish();
}

#[cfg(feature = "animation-baseline")]
mod baseline {
    //! Bevy's `AnimationPlayer` on the built-in skeleton, playing the demo troupe's first
    //! character baked at 30 fps (`export::bake`) into one clip (a translation and a rotation curve per joint,
    //! as a glTF import gives), every character at its own place in the clip.

    use bevy::animation::{AnimatedBy, AnimationTargetId, animated_field};
    use bevy::math::curve::UnevenSampleAutoCurve;
    use bevy_music_dance::choreo::Timeline;
    use bevy_music_dance::export::bake;
    use bevy_music_dance::motion::{JointTransform, Rig, Skeleton};
    use bevy_music_dance::prelude::*;

    use bevy::prelude::*;

    use super::*;

    const CLIP_FPS: f64 = 30.0;

    pub fn animation_player_app(characters: usize) -> App {
        let timeline = demo_timeline();
        let rig = Rig::new(Skeleton::built_in(timeline.dims));
        let mut app = crowd::one_thread_app();
        app.add_plugins((TransformPlugin, AnimationPlugin));
        app.finish();
        app.cleanup();
        let clip = app.world_mut().resource_mut::<Assets<AnimationClip>>().add(bake_clip(&timeline));
        let (graph, node) = AnimationGraph::from_clip(clip);
        let graph = app.world_mut().resource_mut::<Assets<AnimationGraph>>().add(graph);
        let length = timeline.end() as f32;
        for k in 0..characters {
            let mut player = AnimationPlayer::default();
            player.play(node).repeat().seek_to((k as f32 * 0.37) % length);
            let place = Transform::from_xyz((k % 100) as f32, 0.0, (k / 100) as f32);
            let character = app.world_mut().spawn((player, AnimationGraphHandle(graph.clone()), place)).id();
            let mut joints: Vec<Entity> = Vec::with_capacity(rig.skeleton().joints.len());
            for joint in &rig.skeleton().joints {
                let name = Name::new(joint.name.clone());
                let target = AnimationTargetId::from_name(&name);
                let parent = joint.parent.map_or(character, |p| joints[p]);
                let rest = Transform::from_translation(Vec3::from_array(joint.rest_offset.to_array()));
                joints.push(app.world_mut().spawn((name, target, AnimatedBy(character), rest, ChildOf(parent))).id());
            }
        }
        for _ in 0..120 {
            app.update();
        }
        app
    }

    /// The first character's timeline, as the plugin compiles it on the true beats.
    fn demo_timeline() -> Timeline {
        let mut app = crowd::crowd_app(1, false);
        let mut query = app.world_mut().query::<&Choreography>();
        query.single(app.world()).unwrap().timeline().unwrap().as_ref().clone()
    }

    /// Every joint's local transform sampled at `CLIP_FPS` over the whole dance (the bake
    /// exporter's frames), as one translation and one rotation curve per joint.
    fn bake_clip(timeline: &Timeline) -> AnimationClip {
        let baked = bake(timeline, timeline.end(), CLIP_FPS).expect("the demo dance bakes");
        let joints = baked.skeleton.joints.len();
        let mut keys: Vec<Vec<(f32, JointTransform)>> = vec![Vec::with_capacity(baked.frames()); joints];
        for frame in 0..baked.frames() {
            for (joint_keys, pose) in keys.iter_mut().zip(baked.frame(frame)) {
                joint_keys.push((baked.time(frame) as f32, *pose));
            }
        }
        let mut clip = AnimationClip::default();
        for (joint, joint_keys) in baked.skeleton.joints.iter().zip(keys) {
            let target = AnimationTargetId::from_name(&Name::new(joint.name.clone()));
            let translations = joint_keys.iter().map(|(t, p)| (*t, Vec3::from_array(p.translation.to_array())));
            let rotations = joint_keys.iter().map(|(t, p)| (*t, Quat::from_array(p.rotation.to_array())));
            clip.add_curve_to_target(
                target,
                AnimatableCurve::new(
                    animated_field!(Transform::translation),
                    UnevenSampleAutoCurve::new(translations).unwrap(),
                ),
            );
            clip.add_curve_to_target(
                target,
                AnimatableCurve::new(
                    animated_field!(Transform::rotation),
                    UnevenSampleAutoCurve::new(rotations).unwrap(),
                ),
            );
        }
        clip
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
