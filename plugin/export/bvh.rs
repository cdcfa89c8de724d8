//! Biovision Hierarchy (BVH) text: the skeleton with its rest offsets, then one line of
//! channel values per frame. Blender (`File > Import > Motion Capture (.bvh)`) and
//! MotionBuilder read it; Maya reads it through MotionBuilder or a BVH import script.
//!
//! Units are metres and the axes the stage's: Y up, the dancer faces +Z, its left is +X.
//! The root and the pelvis carry position channels (their value replaces the joint's
//! `OFFSET`, as Blender reads it); every joint carries three rotation channels in degrees.
//! A channel order applies the rotations in the order written (`Yrotation Xrotation
//! Zrotation` is `Ry · Rx · Rz`). The order is chosen per joint so that its middle axis is
//! one the joint turns little about, which keeps the angles away from gimbal lock: yaw
//! first for the root, pelvis, spine and head, which turn about Y without limit; for the
//! limbs the anatomical order, swing forward (X), then out to the side (Z), then the twist
//! about the bone (Y). On the bundled reel no middle angle passes 46°.

use std::f64::consts::{PI, TAU};
use std::fmt::Write;

use glam::{DQuat, DVec3, EulerRot, Vec3};

use super::bake::{BakedClip, translates};
use crate::motion::{JointId, Skeleton};

/// The rotation channels of a joint, outermost first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RotationOrder {
    /// `Yrotation Xrotation Zrotation`: `Ry · Rx · Rz`.
    Yxz,
    /// `Xrotation Zrotation Yrotation`: `Rx · Rz · Ry`.
    Xzy,
}

impl RotationOrder {
    /// The BVH channel names, in order.
    pub fn channels(self) -> [&'static str; 3] {
        match self {
            RotationOrder::Yxz => ["Yrotation", "Xrotation", "Zrotation"],
            RotationOrder::Xzy => ["Xrotation", "Zrotation", "Yrotation"],
        }
    }

    /// The same order in glam's terms (intrinsic rotations, outermost first).
    pub fn euler(self) -> EulerRot {
        match self {
            RotationOrder::Yxz => EulerRot::YXZ,
            RotationOrder::Xzy => EulerRot::XZY,
        }
    }
}

/// The channel order the exporter uses for `joint`.
pub fn rotation_order(joint: JointId) -> RotationOrder {
    use JointId::*;
    match joint {
        Root | Pelvis | Spine | Chest | Neck | Head | LeftEar | RightEar => RotationOrder::Yxz,
        _ => RotationOrder::Xzy,
    }
}

/// Where a leaf joint's `End Site` is, in its frame: what gives the last bone of a chain
/// its length in Blender. Ears continue along their own offset by their bone length; the
/// hands hang 8 % of the leg below the wrists; the toes reach 5 % of the leg forward.
pub fn end_site(skeleton: &Skeleton, joint: JointId) -> Vec3 {
    let j = &skeleton.joints[joint.index()];
    let l = skeleton.dims.leg;
    match joint {
        JointId::LeftToes | JointId::RightToes => Vec3::new(0.0, 0.0, 0.05 * l),
        JointId::LeftWrist | JointId::RightWrist => Vec3::new(0.0, -0.08 * l, 0.0),
        _ => j.rest_offset.normalize_or(Vec3::Y) * j.length.max(0.05 * l),
    }
}

/// The whole file for `clip`: `HIERARCHY` with every joint of the skeleton, `MOTION` with
/// every frame.
pub fn write_bvh(clip: &BakedClip) -> String {
    let skeleton = &clip.skeleton;
    let children = children(skeleton);
    let order = depth_first(&children);
    let channels: usize = order.iter().map(|&j| if translates(JointId::ALL[j]) { 6 } else { 3 }).sum();
    let mut out = String::with_capacity(2048 + clip.frames() * channels * 11);
    out.push_str("HIERARCHY\n");
    write_joint(&mut out, skeleton, &children, 0, 0);
    let _ = write!(out, "MOTION\nFrames: {}\nFrame Time: {:.8}\n", clip.frames(), 1.0 / clip.fps);

    // Angles of the previous frame per joint, so each frame picks the equivalent angles
    // nearest to it (no 360° jumps, no flips between the two Euler solutions).
    let mut previous: Vec<Option<DVec3>> = vec![None; skeleton.joints.len()];
    for f in 0..clip.frames() {
        let frame = clip.frame(f);
        let mut first = true;
        for &j in &order {
            let id = JointId::ALL[j];
            let t = frame[j];
            let mut values = |v: &[f64], decimals: usize| {
                for x in v {
                    let x = if x.abs() < 0.5 * 10f64.powi(-(decimals as i32)) { 0.0 } else { *x };
                    let _ = write!(out, "{}{x:.decimals$}", if first { "" } else { " " });
                    first = false;
                }
            };
            if translates(id) {
                values(&t.translation.as_dvec3().to_array(), 6);
            }
            let angles = euler_near(t.rotation.as_dquat(), rotation_order(id), previous[j]);
            previous[j] = Some(angles);
            values(&angles.to_array().map(f64::to_degrees), 5);
        }
        out.push('\n');
    }
    out
}

/// Each joint's children, in index order.
fn children(skeleton: &Skeleton) -> Vec<Vec<usize>> {
    let mut children = vec![Vec::new(); skeleton.joints.len()];
    for (i, joint) in skeleton.joints.iter().enumerate() {
        if let Some(p) = joint.parent {
            children[p].push(i);
        }
    }
    children
}

/// The joints in the order the hierarchy is written (depth first from the root), which is
/// the order of the channel values on each motion line.
fn depth_first(children: &[Vec<usize>]) -> Vec<usize> {
    let mut order = Vec::with_capacity(children.len());
    let mut stack = vec![0];
    while let Some(j) = stack.pop() {
        order.push(j);
        stack.extend(children[j].iter().rev());
    }
    order
}

fn write_joint(out: &mut String, skeleton: &Skeleton, children: &[Vec<usize>], joint: usize, depth: usize) {
    let id = JointId::ALL[joint];
    let tabs = "\t".repeat(depth);
    let keyword = if depth == 0 { "ROOT" } else { "JOINT" };
    let o = skeleton.joints[joint].rest_offset;
    let _ = writeln!(out, "{tabs}{keyword} {}\n{tabs}{{", id.name());
    let _ = writeln!(out, "{tabs}\tOFFSET {:.6} {:.6} {:.6}", o.x, o.y, o.z);
    let [a, b, c] = rotation_order(id).channels();
    if translates(id) {
        let _ = writeln!(out, "{tabs}\tCHANNELS 6 Xposition Yposition Zposition {a} {b} {c}");
    } else {
        let _ = writeln!(out, "{tabs}\tCHANNELS 3 {a} {b} {c}");
    }
    if children[joint].is_empty() {
        let e = end_site(skeleton, id);
        let _ = writeln!(
            out,
            "{tabs}\tEnd Site\n{tabs}\t{{\n{tabs}\t\tOFFSET {:.6} {:.6} {:.6}\n{tabs}\t}}",
            e.x, e.y, e.z
        );
    }
    for &child in &children[joint] {
        write_joint(out, skeleton, children, child, depth + 1);
    }
    let _ = writeln!(out, "{tabs}}}");
}

/// The Euler angles (radians, outermost first) of `rotation` in `order`, choosing among the
/// equivalent sets — the two solutions of a three-axis sequence, each shifted by whole
/// turns — the one nearest to `previous`.
pub fn euler_near(rotation: DQuat, order: RotationOrder, previous: Option<DVec3>) -> DVec3 {
    let (a, b, c) = rotation.normalize().to_euler(order.euler());
    let first = DVec3::new(a, b, c);
    let Some(previous) = previous else { return first };
    let second = DVec3::new(a + PI, PI - b, c + PI);
    let near = |v: DVec3| {
        let wrap = |x: f64, p: f64| x + TAU * ((p - x) / TAU).round();
        DVec3::new(wrap(v.x, previous.x), wrap(v.y, previous.y), wrap(v.z, previous.z))
    };
    let (first, second) = (near(first), near(second));
    let distance = |v: DVec3| (v - previous).abs().element_sum();
    if distance(second) < distance(first) { second } else { first }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::BodyDims;

    fn from_euler(order: RotationOrder, v: DVec3) -> DQuat {
        DQuat::from_euler(order.euler(), v.x, v.y, v.z)
    }

    #[test]
    fn channel_orders_match_the_rotation_products() {
        let (a, b, c) = (0.3, -0.7, 1.1);
        let (x, y, z) = (DQuat::from_rotation_x, DQuat::from_rotation_y, DQuat::from_rotation_z);
        let yxz = from_euler(RotationOrder::Yxz, DVec3::new(a, b, c));
        assert!(yxz.abs_diff_eq(y(a) * x(b) * z(c), 1e-12));
        let xzy = from_euler(RotationOrder::Xzy, DVec3::new(a, b, c));
        assert!(xzy.abs_diff_eq(x(a) * z(b) * y(c), 1e-12));
        assert_eq!(RotationOrder::Xzy.channels()[0], "Xrotation");
    }

    #[test]
    fn angles_follow_the_previous_frame_across_half_turns_and_the_middle_axis_limit() {
        for order in [RotationOrder::Yxz, RotationOrder::Xzy] {
            // A joint turning steadily about the middle axis past 90° and about the first
            // axis past 180°: the angles keep growing instead of jumping.
            let mut previous = None;
            for i in 0..=400 {
                let t = i as f64 / 400.0;
                let truth = DVec3::new(4.0 * t, 2.5 * t, 0.2);
                let q = from_euler(order, truth);
                let v = euler_near(q, order, previous);
                assert!(from_euler(order, v).abs_diff_eq(q, 1e-9) || from_euler(order, v).abs_diff_eq(-q, 1e-9));
                if let Some(p) = previous {
                    assert!((v - p).abs().max_element() < 0.1, "{order:?} step {i}: {p} -> {v}");
                }
                previous = Some(v);
            }
        }
    }

    #[test]
    fn every_leaf_has_an_end_site_with_length() {
        let s = Skeleton::built_in(BodyDims::default());
        for id in [JointId::LeftEar, JointId::LeftWrist, JointId::RightToes] {
            assert!(end_site(&s, id).length() > 0.03);
        }
        assert!(end_site(&s, JointId::LeftToes).z > 0.0, "the toes point forward");
    }
}
