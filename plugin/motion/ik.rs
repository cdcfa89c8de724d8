//! Analytic two-bone IK (hip–knee–ankle, shoulder–elbow–wrist) with a pole vector
//! and a smooth reach limit.

use glam::{Mat3, Quat, Vec3};

/// Where the fraction of full reach begins at which the target starts to be eased back
/// (so a leg never snaps straight).
const SOFT_START: f32 = 0.97;
/// The most a chain ever straightens, as a fraction of its full length.
const HARD_LIMIT: f32 = 0.9995;

/// A solved two-bone chain: the middle joint and the end joint positions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBone {
    pub mid: Vec3,
    pub end: Vec3,
    /// Whether the end reached the target (false when the target was out of reach).
    pub reached: bool,
}

/// Which way a chain's upper bone faces: its local +Z towards the side the middle joint
/// bends to (a knee, bending forward) or away from it (an elbow, bending back).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Front {
    Bend,
    AwayFromBend,
}

/// A solved two-bone chain as bone rotations in the chain's parent frame. Each bone's
/// rest direction is −Y with its hinge on local X (see [`super::Skeleton`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBoneRotations {
    /// The upper bone (thigh, upper arm).
    pub upper: Quat,
    /// The middle joint's local rotation: a turn about the upper bone's X axis.
    pub hinge: Quat,
    /// `upper * hinge`: the lower bone's rotation.
    pub lower: Quat,
}

/// The plane and the triangle of a chain `root`–mid–end reaching for `target`.
struct Chain {
    /// Unit direction root → target (−Y for a target on the root).
    dir: Vec3,
    /// Unit direction perpendicular to `dir` the middle joint bends towards.
    bend: Vec3,
    /// The reach used, root to end (the target's distance, eased back near full reach).
    reach: f32,
    /// The target's distance.
    raw: f32,
    /// Cosine and sine of the angle between `dir` and the upper bone.
    cos_root: f32,
    sin_root: f32,
}

impl Chain {
    /// Targets beyond `SOFT_START` of full reach are eased back smoothly, never reaching
    /// the singular straight pose; targets closer than `|a − b|` are pushed out. The bend
    /// side is `pole` made perpendicular to the chain, turned about it by `twist` radians.
    fn new(root: Vec3, target: Vec3, a: f32, b: f32, pole: Vec3, twist: f32) -> Self {
        let full = a + b;
        let to_target = target - root;
        let raw = to_target.length();
        let dir = if raw > 1e-6 { to_target / raw } else { Vec3::NEG_Y };
        let soft = SOFT_START * full;
        let hard = HARD_LIMIT * full;
        let min = (a - b).abs() + 1e-3 * full;
        let reach = if raw > soft {
            // C1 ease from `soft` towards `hard`: slope 1 at `soft`, asymptote `hard`.
            let span = hard - soft;
            soft + span * (1.0 - (-(raw - soft) / span).exp())
        } else {
            raw.max(min)
        };
        let cos_root = ((a * a + reach * reach - b * b) / (2.0 * a * reach)).clamp(-1.0, 1.0);
        let sin_root = (1.0 - cos_root * cos_root).max(0.0).sqrt();
        let mut bend = perpendicular_towards(dir, pole);
        if twist != 0.0 {
            // Turning the pole about the chain turns its perpendicular part the same way.
            let (sin, cos) = twist.sin_cos();
            bend = bend * cos + dir.cross(bend) * sin;
        }
        Self { dir, bend, reach, raw, cos_root, sin_root }
    }
}

/// Solves the chain `root`–mid–end with bone lengths `a` and `b` so the end is as close
/// to `target` as it can be, the middle joint bending towards `pole` (a direction).
/// Targets beyond `SOFT_START` of full reach are eased back smoothly, never reaching
/// the singular straight pose; targets closer than `|a − b|` are pushed out.
pub fn solve_two_bone(root: Vec3, target: Vec3, a: f32, b: f32, pole: Vec3) -> TwoBone {
    let c = Chain::new(root, target, a, b, pole, 0.0);
    let mid = root + c.dir * (a * c.cos_root) + c.bend * (a * c.sin_root);
    TwoBone { mid, end: root + c.dir * c.reach, reached: (c.reach - c.raw).abs() < 1e-4 }
}

/// [`solve_two_bone`] as bone rotations, with the pole turned about the root–target line
/// by `twist` radians first. The bones share the bend plane, so the upper bone's frame
/// is the plane's frame turned about the hinge axis, and the hinge is the triangle's
/// angle: one frame to build and half-angles from cosines, no trigonometry.
pub fn solve_two_bone_rotations(
    root: Vec3,
    target: Vec3,
    (a, b): (f32, f32),
    pole: Vec3,
    twist: f32,
    front: Front,
) -> TwoBoneRotations {
    let c = Chain::new(root, target, a, b, pole, twist);
    let sign = match front {
        Front::Bend => 1.0,
        Front::AwayFromBend => -1.0,
    };
    // The plane's frame: −Y along the chain, +Z to the front, X the hinge axis.
    let z = c.bend * sign;
    let plane = Quat::from_mat3(&Mat3::from_cols(z.cross(c.dir), -c.dir, z));
    // The upper bone is `root_angle` off the chain towards the bend; the lower bone
    // `lower_angle` off it away from the bend (cos = (reach − a·cos_root) / b).
    let root_half = half_angle(c.sin_root, c.cos_root);
    let lower_half = half_angle(a * c.sin_root / b, (c.reach - a * c.cos_root) / b);
    let x_turn = |(s, cos): (f32, f32)| Quat::from_xyzw(sign * s, 0.0, 0.0, cos);
    let upper = plane * x_turn((-root_half.0, root_half.1));
    // Adding the half-angles: the hinge turns by lower + root angle.
    let hinge = x_turn((
        lower_half.0 * root_half.1 + lower_half.1 * root_half.0,
        lower_half.1 * root_half.1 - lower_half.0 * root_half.0,
    ));
    TwoBoneRotations { upper, hinge, lower: plane * x_turn(lower_half) }
}

/// `(sin, cos)` of half the angle whose sine and cosine are given (the angle in 0..=π):
/// `(sin θ, 1 + cos θ)` is the half angle's `(sin, cos)` scaled by `2 cos(θ/2)`.
fn half_angle(sin: f32, cos: f32) -> (f32, f32) {
    let half = glam::Vec2::new(sin, 1.0 + cos).normalize_or(glam::Vec2::X);
    (half.x, half.y)
}

/// The unit vector perpendicular to `axis` (unit) closest to `towards`; falls back to a
/// stable perpendicular when `towards` is parallel to the axis.
pub fn perpendicular_towards(axis: Vec3, towards: Vec3) -> Vec3 {
    let p = towards - axis * axis.dot(towards);
    if p.length_squared() > 1e-10 {
        return p.normalize();
    }
    let fallback = if axis.z.abs() < 0.9 { Vec3::Z } else { Vec3::X };
    (fallback - axis * axis.dot(fallback)).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reachable_target_is_met_with_lengths_kept_and_bend_towards_pole() {
        let root = Vec3::new(0.1, 1.0, 0.0);
        for target in [Vec3::new(0.1, 0.2, 0.2), Vec3::new(0.3, 0.5, 0.4), Vec3::new(0.0, 0.9, 0.5)] {
            let s = solve_two_bone(root, target, 0.47, 0.43, Vec3::Z);
            assert!(s.reached);
            assert!((s.end - target).length() < 1e-5);
            assert!(((s.mid - root).length() - 0.47).abs() < 1e-5);
            assert!(((s.end - s.mid).length() - 0.43).abs() < 1e-5);
            let axis = (target - root).normalize();
            let off = s.mid - root - axis * axis.dot(s.mid - root);
            assert!(off.dot(perpendicular_towards(axis, Vec3::Z)) >= 0.0);
        }
    }

    #[test]
    fn unreachable_targets_clamp_smoothly() {
        let root = Vec3::ZERO;
        let mut prev = 0.5;
        for k in 0..400 {
            let dist = 0.5 + k as f32 * 0.005;
            let s = solve_two_bone(root, Vec3::new(0.0, -dist, 0.0), 0.5, 0.5, Vec3::Z);
            let got = s.end.length();
            assert!(got <= 1.0 * HARD_LIMIT + 1e-6);
            assert!(got >= prev - 1e-6, "monotonic");
            assert!(got - prev <= 0.0051, "no jump");
            prev = got;
            assert!(((s.mid - root).length() - 0.5).abs() < 1e-4);
            assert!(((s.end - s.mid).length() - 0.5).abs() < 1e-4);
            assert!(s.mid.is_finite());
        }
        let s = solve_two_bone(root, root, 0.5, 0.4, Vec3::Z);
        assert!(s.mid.is_finite() && s.end.is_finite());
    }

    #[test]
    fn rotations_put_the_bones_where_the_positions_are() {
        let root = Vec3::new(0.1, 1.0, 0.0);
        let targets =
            [Vec3::new(0.1, 0.2, 0.2), Vec3::new(0.3, 0.5, 0.4), Vec3::new(0.0, 0.9, 0.5), Vec3::new(-0.2, 0.15, -0.1)];
        for (k, target) in targets.into_iter().enumerate() {
            let pole = Quat::from_rotation_y(k as f32 * 0.7) * Vec3::Z;
            for (twist, front) in [(0.0, Front::Bend), (0.4, Front::Bend), (-0.3, Front::AwayFromBend)] {
                let axis = (target - root).normalize();
                let s = solve_two_bone(root, target, 0.47, 0.43, Quat::from_axis_angle(axis, twist) * pole);
                let r = solve_two_bone_rotations(root, target, (0.47, 0.43), pole, twist, front);
                assert!((root + r.upper * Vec3::NEG_Y * 0.47 - s.mid).length() < 1e-5, "{k} {twist}");
                assert!((s.mid + r.lower * Vec3::NEG_Y * 0.43 - s.end).length() < 1e-5, "{k} {twist}");
                assert!(r.lower.abs_diff_eq(r.upper * r.hinge, 1e-5));
                // The hinge turns about X only, and both bones share the hinge axis.
                assert!(r.hinge.y.abs() < 1e-6 && r.hinge.z.abs() < 1e-6);
                assert!((r.upper * Vec3::X - r.lower * Vec3::X).length() < 1e-5);
                // The upper bone's front faces the bend side (or away from it).
                let bend = s.mid - root - axis * axis.dot(s.mid - root);
                let facing = (r.upper * Vec3::Z).dot(bend);
                assert!(if front == Front::Bend { facing > 0.0 } else { facing < 0.0 }, "{k} {twist}");
            }
        }
    }

    #[test]
    fn a_straight_down_chain_bends_about_its_hinge_only() {
        let r =
            solve_two_bone_rotations(Vec3::Y, Vec3::new(0.0, 1.0 - 0.9, 0.0), (0.5, 0.5), Vec3::Z, 0.0, Front::Bend);
        for q in [r.upper, r.hinge, r.lower] {
            assert!(q.is_normalized() && q.y.abs() < 1e-6 && q.z.abs() < 1e-6, "{q}");
        }
        assert!(r.upper.x < 0.0 && r.hinge.x > 0.0, "the thigh swings forward, the shin back");
        let folded = solve_two_bone_rotations(Vec3::ZERO, Vec3::ZERO, (0.5, 0.5), Vec3::Z, 0.0, Front::Bend);
        assert!(folded.upper.is_finite() && folded.hinge.is_finite());
    }
}
