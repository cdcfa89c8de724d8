//! The bundled troupe's BVH files read back: the skeleton, the frames, the root's path
//! and the solved pose.

use glam::DVec3;

use super::bvh_reader::{Bvh, Channel};
use super::reel;
use crate::export::{translates, write_bvh};
use crate::motion::{JointId, Rig};

#[test]
fn every_joint_and_every_frame_is_in_the_file() {
    let show = reel();
    for dancer in &show.dancers {
        let clip = &dancer.clip;
        let bvh = Bvh::parse(&write_bvh(clip)).expect("parses");
        assert_eq!(bvh.joints.len(), JointId::ALL.len());
        assert_eq!(bvh.motion.len(), clip.frames());
        assert!((bvh.frame_time - 1.0 / show.fps).abs() < 1e-8);
        let length = bvh.frame_time * (bvh.motion.len() - 1) as f64;
        assert!(length >= show.duration && length < show.duration + bvh.frame_time, "{length} s");
        for (joint, skeleton_joint) in bvh.joints.iter().zip(&clip.skeleton.joints) {
            let id = JointId::ALL[clip.skeleton.find(&joint.name).expect("a skeleton joint")];
            assert_eq!(joint.name, skeleton_joint.name, "joints in skeleton order");
            assert_eq!(joint.parent, skeleton_joint.parent);
            assert!((joint.offset.as_vec3() - skeleton_joint.rest_offset).length() < 1e-6);
            let positions = joint.channels.iter().filter(|c| matches!(c, Channel::Position(_))).count();
            assert_eq!(positions, if translates(id) { 3 } else { 0 }, "{}", joint.name);
            assert_eq!(joint.channels.len() - positions, 3);
        }
        assert_eq!(bvh.joints.iter().filter(|j| j.end_site.is_some()).count(), 6, "ears, wrists and toes");
    }
}

#[test]
fn the_root_follows_the_locator_across_the_stage() {
    let show = reel();
    for dancer in &show.dancers {
        let bvh = Bvh::parse(&write_bvh(&dancer.clip)).expect("parses");
        let mut travelled: f32 = 0.0;
        for frame in (0..bvh.motion.len()).step_by(10) {
            let locator = dancer.timeline.sample(dancer.clip.time(frame)).locator;
            let (position, rotation) = bvh.local(frame, JointId::Root.index());
            assert!((position.as_vec3() - locator.position).length() < 1e-5, "frame {frame}");
            let facing = rotation * DVec3::Z;
            let yaw = facing.x.atan2(facing.z) as f32;
            let turn = (yaw - locator.yaw).rem_euclid(std::f32::consts::TAU);
            assert!(turn.min(std::f32::consts::TAU - turn) < 1e-4, "frame {frame}: {yaw} vs {}", locator.yaw);
            travelled = travelled.max(locator.position.length());
        }
        assert!(travelled > 0.2, "dancer {} stays within {travelled} m of its start", dancer.id);
    }
}

#[test]
fn forward_kinematics_of_the_file_gives_the_rigs_pose_within_a_millimetre() {
    let show = reel();
    for dancer in &show.dancers {
        let clip = &dancer.clip;
        let bvh = Bvh::parse(&write_bvh(clip)).expect("parses");
        let rig = Rig::new(clip.skeleton.clone());
        let mut worst: f32 = 0.0;
        for frame in (0..clip.frames()).step_by(3) {
            let pose = rig.solve(&dancer.timeline.sample(clip.time(frame)));
            for ((position, _), solved) in bvh.world(frame).iter().zip(&pose.world) {
                worst = worst.max((position.as_vec3() - solved.translation).length());
            }
        }
        assert!(worst < 1e-3, "dancer {}: {worst} m off", dancer.id);
    }
}

#[test]
fn angles_turn_no_further_between_frames_than_the_joints_do() {
    // A wrap by 360° or a switch to the other Euler solution would show as a step of 180°
    // or more in a channel while the joint itself turns a few degrees; near gimbal lock the
    // steps would grow far beyond the turn. (A full turn in a quarter of a second is 72° a
    // frame for the root, and its yaw steps just as far.)
    let show = reel();
    for dancer in &show.dancers {
        let clip = &dancer.clip;
        let bvh = Bvh::parse(&write_bvh(clip)).expect("parses");
        let mut worst = (0.0, 0, "");
        for frame in 1..clip.frames() {
            for (j, joint) in bvh.joints.iter().enumerate() {
                let rotation = |f: usize| clip.frame(f)[j].rotation.as_dquat();
                let turned = rotation(frame - 1).angle_between(rotation(frame)).to_degrees();
                for (k, channel) in joint.channels.iter().enumerate() {
                    let Channel::Rotation(_) = channel else { continue };
                    let step = (bvh.value(frame, j, k) - bvh.value(frame - 1, j, k)).abs() - turned;
                    if step > worst.0 {
                        worst = (step, frame, joint.name.as_str());
                    }
                }
            }
        }
        assert!(
            worst.0 < 5.0,
            "dancer {}: {} steps {:.1}° more than it turns at frame {}",
            dancer.id,
            worst.2,
            worst.0,
            worst.1
        );
    }
}
