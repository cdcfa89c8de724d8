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

/// Solves the chain `root`–mid–end with bone lengths `a` and `b` so the end is as close
/// to `target` as it can be, the middle joint bending towards `pole` (a direction).
/// Targets beyond `SOFT_START` of full reach are eased back smoothly, never reaching
/// the singular straight pose; targets closer than `|a − b|` are pushed out.
pub fn solve_two_bone(root: Vec3, target: Vec3, a: f32, b: f32, pole: Vec3) -> TwoBone {
    let full = a + b;
    let to_target = target - root;
    let raw = to_target.length();
    let dir = if raw > 1e-6 { to_target / raw } else { Vec3::NEG_Y };
    let soft = SOFT_START * full;
    let hard = HARD_LIMIT * full;
    let min = (a - b).abs() + 1e-3 * full;
    let d = if raw > soft {
        // C1 ease from `soft` towards `hard`: slope 1 at `soft`, asymptote `hard`.
        let span = hard - soft;
        soft + span * (1.0 - (-(raw - soft) / span).exp())
    } else {
        raw.max(min)
    };
    let cos_root = ((a * a + d * d - b * b) / (2.0 * a * d)).clamp(-1.0, 1.0);
    let sin_root = (1.0 - cos_root * cos_root).max(0.0).sqrt();
    let bend = perpendicular_towards(dir, pole);
    let mid = root + dir * (a * cos_root) + bend * (a * sin_root);
    let end = root + dir * d;
    TwoBone { mid, end, reached: (d - raw).abs() < 1e-4 }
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

/// The world rotation of a bone whose rest direction is −Y with its hinge on local X:
/// local −Y points from `from` to `to` (`length` apart), local +Z points along `front`
/// (made perpendicular to the bone).
pub fn bone_rotation(from: Vec3, to: Vec3, length: f32, front: Vec3) -> Quat {
    let y = if length > 1e-6 { (from - to) / length } else { Vec3::Y };
    let z = perpendicular_towards(y, front);
    let x = y.cross(z);
    Quat::from_mat3(&Mat3::from_cols(x, y, z))
}

/// The local rotation of a hinge joint (knee, elbow) below a bone whose rotation is
/// `parent` (see [`bone_rotation`]): a turn about the parent's local X axis that points
/// the child bone's local −Y along `dir` (unit). When `dir` lies in the parent's hinge
/// plane — true of a two-bone solution, whose bones share the pole plane — the child's
/// rotation `parent * hinge` is the one [`bone_rotation`] would give, without a second
/// frame to build.
pub fn hinge_rotation(parent: Quat, dir: Vec3) -> Quat {
    let u = parent.inverse() * dir;
    // Rx(φ) takes −Y to (0, −cos φ, −sin φ); (sin φ, 1 + cos φ) is the half angle's
    // (sin, cos) scaled by 2 cos(φ/2), which is positive short of a fully folded hinge.
    let (sin, cos) = (-u.z, -u.y);
    let half = glam::Vec2::new(sin, 1.0 + cos).normalize_or(glam::Vec2::Y);
    Quat::from_xyzw(half.x, 0.0, 0.0, half.y)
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
    fn hinge_rotation_matches_a_second_bone_frame() {
        let root = Vec3::new(0.1, 1.0, 0.0);
        for (k, target) in
            [Vec3::new(0.1, 0.2, 0.2), Vec3::new(0.3, 0.5, 0.4), Vec3::new(0.0, 0.9, 0.5), Vec3::new(-0.2, 0.15, -0.1)]
                .into_iter()
                .enumerate()
        {
            let pole = Quat::from_rotation_y(k as f32 * 0.7) * Vec3::Z;
            let s = solve_two_bone(root, target, 0.47, 0.43, pole);
            let upper = bone_rotation(root, s.mid, 0.47, pole);
            let lower = bone_rotation(s.mid, s.end, 0.43, pole);
            let hinged = upper * hinge_rotation(upper, (s.end - s.mid) / 0.43);
            assert!(hinged.abs_diff_eq(lower, 1e-5) || hinged.abs_diff_eq(-lower, 1e-5), "{hinged} vs {lower}");
        }
    }

    #[test]
    fn bone_rotation_is_identity_for_a_rest_bone() {
        let q = bone_rotation(Vec3::new(0.0, 1.0, 0.0), Vec3::ZERO, 1.0, Vec3::Z);
        assert!(q.abs_diff_eq(Quat::IDENTITY, 1e-6));
        let q = bone_rotation(Vec3::ZERO, Vec3::new(0.0, 0.0, 1.0), 1.0, Vec3::Y);
        assert!(q.is_normalized());
        assert!((q * Vec3::NEG_Y - Vec3::Z).length() < 1e-6);
    }
}
