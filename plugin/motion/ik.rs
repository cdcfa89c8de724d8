//! Analytic two-bone IK (hip–knee–ankle, shoulder–elbow–wrist) with a pole vector
//! and a smooth reach limit, four chains at a time (one per SIMD lane; a single chain
//! runs in one lane).

use glam::{Quat, Vec3};

use wide::{CmpGt, CmpLt, CmpNe};

use super::lanes::{F4, Quatx4, Vec3x4, lane, select};

/// Where the fraction of full reach begins at which the target starts to be eased back
/// (so a leg never snaps straight).
const SOFT_START: f32 = 0.97;
/// The most a chain ever straightens, as a fraction of its full length.
const HARD_LIMIT: f32 = 0.9995;

/// A solved two-bone chain: the middle joint and the end joint positions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TwoBone {
    /// The middle joint (knee, elbow), in the same space as the root and target given.
    pub mid: Vec3,
    /// The end joint (ankle, wrist): the target, or as close to it as the chain reaches.
    pub end: Vec3,
    /// Whether the end reached the target (false when the target was out of reach).
    pub reached: bool,
}

/// Which way a chain's upper bone faces: its local +Z towards the side the middle joint
/// bends to (a knee, bending forward) or away from it (an elbow, bending back).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Front {
    /// The upper bone's +Z points to the bend side (a leg: the knee bends forward).
    Bend,
    /// The upper bone's +Z points away from the bend side (an arm: the elbow bends back).
    AwayFromBend,
}

impl Front {
    /// +1 or −1: the sign of the upper bone's +Z along the bend side.
    pub fn sign(self) -> f32 {
        match self {
            Front::Bend => 1.0,
            Front::AwayFromBend => -1.0,
        }
    }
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

/// [`TwoBoneRotations`] in four lanes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct TwoBoneRotationsx4 {
    pub upper: Quatx4,
    pub hinge: Quatx4,
    pub lower: Quatx4,
}

/// Four chains `root`–mid–end reaching for their targets: each one's plane and triangle.
pub(crate) struct Chainsx4 {
    /// Bone lengths, upper and lower.
    a: F4,
    b: F4,
    /// Unit direction root → target (−Y for a target on the root).
    dir: Vec3x4,
    /// Unit direction perpendicular to `dir` the middle joint bends towards.
    bend: Vec3x4,
    /// The reach used, root to end (the target's distance, eased back near full reach).
    reach: F4,
    /// The target's distance.
    raw: F4,
    /// Cosine and sine of the angle between `dir` and the upper bone.
    cos_root: F4,
    sin_root: F4,
}

impl Chainsx4 {
    /// Targets beyond `SOFT_START` of full reach are eased back smoothly, never reaching
    /// the singular straight pose; targets closer than `|a − b|` are pushed out. The bend
    /// side is `pole` made perpendicular to the chain, turned about it by `twist` radians.
    pub(crate) fn new(root: Vec3x4, target: Vec3x4, (a, b): (F4, F4), pole: Vec3x4, twist: F4) -> Self {
        let full = a + b;
        let to_target = target - root;
        let raw = to_target.length();
        let down = Vec3x4::splat(Vec3::NEG_Y);
        let dir = Vec3x4::select(raw.cmp_gt(F4::splat(1e-6)), to_target * (F4::ONE / raw), down);
        let soft = F4::splat(SOFT_START) * full;
        let span = F4::splat(HARD_LIMIT - SOFT_START) * full;
        let min = (a - b).abs() + F4::splat(1e-3) * full;
        // C1 ease from `soft` towards `hard`: slope 1 at `soft`, asymptote `hard` (most
        // frames no chain is that stretched, and the exponential is skipped).
        let stretched = raw.cmp_gt(soft);
        let reach = if stretched.any() {
            let eased = soft + span * (F4::ONE - (-(raw - soft) / span).exp());
            select(stretched, eased, raw.max(min))
        } else {
            raw.max(min)
        };
        let cos_root = ((a * a + reach * reach - b * b) / (F4::splat(2.0) * a * reach)).max(-F4::ONE).min(F4::ONE);
        let sin_root = (F4::ONE - cos_root * cos_root).max(F4::ZERO).sqrt();
        // Turning the pole about the chain turns its perpendicular part the same way.
        let mut bend = perpendicular_towards(dir, pole);
        if twist.cmp_ne(F4::ZERO).any() {
            let (sin, cos) = twist.sin_cos();
            bend = bend * cos + dir.cross(bend) * sin;
        }
        Self { a, b, dir, bend, reach, raw, cos_root, sin_root }
    }

    /// The middle and end joints.
    fn positions(&self, root: Vec3x4) -> (Vec3x4, Vec3x4) {
        let mid = root + self.dir * (self.a * self.cos_root) + self.bend * (self.a * self.sin_root);
        (mid, root + self.dir * self.reach)
    }

    /// The bones' rotations, each chain's upper bone facing as `front` (±1, see
    /// [`Front::sign`]) says. The bones share the bend plane, so the upper bone's frame
    /// is the plane's frame turned about the hinge axis, and the hinge is the triangle's
    /// angle: one frame to build and half-angles from cosines, no trigonometry.
    pub(crate) fn rotations(&self, front: F4) -> TwoBoneRotationsx4 {
        // The plane's frame: −Y along the chain, +Z to the front, X the hinge axis.
        let z = self.bend * front;
        let plane = Quatx4::from_axes(z.cross(self.dir), -self.dir, z);
        // The upper bone is the root angle off the chain towards the bend; the lower bone
        // the lower angle off it away from the bend (cos = (reach − a·cos_root) / b).
        let (root_s, root_c) = half_angle(self.sin_root, self.cos_root);
        let lower_sin = self.a * self.sin_root / self.b;
        let (low_s, low_c) = half_angle(lower_sin, (self.reach - self.a * self.cos_root) / self.b);
        let upper = plane * Quatx4::x_turn(-root_s * front, root_c);
        // Adding the half-angles: the hinge turns by lower + root angle.
        let hinge = Quatx4::x_turn((low_s * root_c + low_c * root_s) * front, low_c * root_c - low_s * root_s);
        TwoBoneRotationsx4 { upper, hinge, lower: plane * Quatx4::x_turn(low_s * front, low_c) }
    }
}

/// Solves the chain `root`–mid–end with bone lengths `a` and `b` so the end is as close
/// to `target` as it can be, the middle joint bending towards `pole` (a direction).
/// Targets beyond `SOFT_START` of full reach are eased back smoothly, never reaching
/// the singular straight pose; targets closer than `|a − b|` are pushed out.
pub fn solve_two_bone(root: Vec3, target: Vec3, a: f32, b: f32, pole: Vec3) -> TwoBone {
    let root4 = Vec3x4::splat(root);
    let lengths = (F4::splat(a), F4::splat(b));
    let chain = Chainsx4::new(root4, Vec3x4::splat(target), lengths, Vec3x4::splat(pole), F4::ZERO);
    let (mid, end) = chain.positions(root4);
    let (reach, raw) = (lane(chain.reach, 0), lane(chain.raw, 0));
    TwoBone { mid: mid.lane(0), end: end.lane(0), reached: (reach - raw).abs() < 1e-4 }
}

/// [`solve_two_bone`] as bone rotations, with the pole turned about the root–target line
/// by `twist` radians first.
pub fn solve_two_bone_rotations(
    root: Vec3,
    target: Vec3,
    (a, b): (f32, f32),
    pole: Vec3,
    twist: f32,
    front: Front,
) -> TwoBoneRotations {
    let lengths = (F4::splat(a), F4::splat(b));
    let chain =
        Chainsx4::new(Vec3x4::splat(root), Vec3x4::splat(target), lengths, Vec3x4::splat(pole), F4::splat(twist));
    let r = chain.rotations(F4::splat(front.sign()));
    TwoBoneRotations { upper: r.upper.lane(0), hinge: r.hinge.lane(0), lower: r.lower.lane(0) }
}

/// `(sin, cos)` of half the angle whose sine and cosine are given (the angle in 0..=π):
/// `(sin θ, 1 + cos θ)` is the half angle's `(sin, cos)` scaled by `2 cos(θ/2)`; a fully
/// folded angle gives a half-angle of π/2.
fn half_angle(sin: F4, cos: F4) -> (F4, F4) {
    let cos = F4::ONE + cos;
    let length = (sin * sin + cos * cos).sqrt();
    let folded = length.cmp_gt(F4::splat(1e-12));
    (select(folded, sin / length, F4::ONE), select(folded, cos / length, F4::ZERO))
}

/// The unit vector perpendicular to `axis` (unit) closest to `towards`; a stable
/// perpendicular where `towards` is parallel to the axis.
fn perpendicular_towards(axis: Vec3x4, towards: Vec3x4) -> Vec3x4 {
    let p = towards - axis * axis.dot(towards);
    let length_sq = p.dot(p);
    let fallback = Vec3x4::select(axis.z.abs().cmp_lt(F4::splat(0.9)), Vec3x4::splat(Vec3::Z), Vec3x4::splat(Vec3::X));
    let fallback = fallback - axis * axis.dot(fallback);
    let chosen = Vec3x4::select(length_sq.cmp_gt(F4::splat(1e-10)), p, fallback);
    chosen * (F4::ONE / chosen.length())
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
            assert!(off.dot(Vec3::Z - axis * axis.z) >= 0.0);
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
