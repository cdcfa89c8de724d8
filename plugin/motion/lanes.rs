//! Vectors and quaternions four at a time, one per SIMD lane: the rig solves four dancers
//! per instruction (and a single dancer in one lane, with the same code). Only what IK
//! needs; the lanes convert to and from glam's types.

use std::ops::{Add, Mul, Neg, Sub};

use glam::{Quat, Vec3};
use wide::{CmpLe, CmpNe, f32x4};

/// How many lanes the solve runs in.
pub const LANES: usize = 4;

/// Four `f32`s, one per lane.
pub type F4 = f32x4;

/// Four 3-vectors.
#[derive(Clone, Copy, Debug)]
pub struct Vec3x4 {
    pub x: F4,
    pub y: F4,
    pub z: F4,
}

/// Four quaternions.
#[derive(Clone, Copy, Debug)]
pub struct Quatx4 {
    pub x: F4,
    pub y: F4,
    pub z: F4,
    pub w: F4,
}

/// `yes` where `mask` is set, else `no`, lane by lane (masks come from wide's comparisons).
pub fn select(mask: F4, yes: F4, no: F4) -> F4 {
    mask.blend(yes, no)
}

/// Lane `i` of `v`.
pub fn lane(v: F4, i: usize) -> f32 {
    v.as_array_ref()[i]
}

/// A value per lane, from `f(lane)`.
pub fn gather(f: impl Fn(usize) -> f32) -> F4 {
    F4::new([f(0), f(1), f(2), f(3)])
}

/// Sine and cosine of half of each lane's angle; no trigonometry when every angle is 0
/// (a dancer's lean and heel raises mostly are).
fn half_sin_cos(angle: F4) -> (F4, F4) {
    if angle.cmp_ne(F4::ZERO).none() {
        return (F4::ZERO, F4::ONE);
    }
    (angle * F4::splat(0.5)).sin_cos()
}

impl Vec3x4 {
    pub fn splat(v: Vec3) -> Self {
        Self { x: F4::splat(v.x), y: F4::splat(v.y), z: F4::splat(v.z) }
    }

    /// A vector per lane, from `f(lane)`.
    pub fn gather(f: impl Fn(usize) -> Vec3) -> Self {
        let v = [f(0), f(1), f(2), f(3)];
        Self { x: gather(|i| v[i].x), y: gather(|i| v[i].y), z: gather(|i| v[i].z) }
    }

    pub fn lane(&self, i: usize) -> Vec3 {
        Vec3::new(lane(self.x, i), lane(self.y, i), lane(self.z, i))
    }

    /// Every lane's vector (one transpose in registers, cheaper than four
    /// [`Vec3x4::lane`] calls).
    pub fn lanes(&self) -> [Vec3; LANES] {
        F4::transpose([self.x, self.y, self.z, F4::ZERO]).map(|v| {
            let [x, y, z, _] = v.to_array();
            Vec3::new(x, y, z)
        })
    }

    pub fn dot(self, o: Self) -> F4 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    pub fn cross(self, o: Self) -> Self {
        Self { x: self.y * o.z - self.z * o.y, y: self.z * o.x - self.x * o.z, z: self.x * o.y - self.y * o.x }
    }

    pub fn length(self) -> F4 {
        self.dot(self).sqrt()
    }

    /// `yes` where `mask` is set, else `no`.
    pub fn select(mask: F4, yes: Self, no: Self) -> Self {
        Self { x: select(mask, yes.x, no.x), y: select(mask, yes.y, no.y), z: select(mask, yes.z, no.z) }
    }
}

impl Add for Vec3x4 {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self { x: self.x + o.x, y: self.y + o.y, z: self.z + o.z }
    }
}

impl Sub for Vec3x4 {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self { x: self.x - o.x, y: self.y - o.y, z: self.z - o.z }
    }
}

impl Neg for Vec3x4 {
    type Output = Self;
    fn neg(self) -> Self {
        Self { x: -self.x, y: -self.y, z: -self.z }
    }
}

impl Mul<F4> for Vec3x4 {
    type Output = Self;
    fn mul(self, k: F4) -> Self {
        Self { x: self.x * k, y: self.y * k, z: self.z * k }
    }
}

impl Quatx4 {
    /// A quaternion per lane, from `f(lane)`.
    #[cfg(test)]
    pub fn gather(f: impl Fn(usize) -> Quat) -> Self {
        let q = [f(0), f(1), f(2), f(3)];
        Self { x: gather(|i| q[i].x), y: gather(|i| q[i].y), z: gather(|i| q[i].z), w: gather(|i| q[i].w) }
    }

    pub fn lane(&self, i: usize) -> Quat {
        Quat::from_xyzw(lane(self.x, i), lane(self.y, i), lane(self.z, i), lane(self.w, i))
    }

    /// Every lane's quaternion (one transpose in registers, cheaper than four
    /// [`Quatx4::lane`] calls).
    pub fn lanes(&self) -> [Quat; LANES] {
        F4::transpose([self.x, self.y, self.z, self.w]).map(|v| Quat::from_array(v.to_array()))
    }

    /// A turn of `angle` radians about X.
    pub fn about_x(angle: F4) -> Self {
        let (sin, cos) = half_sin_cos(angle);
        Self::x_turn(sin, cos)
    }

    /// A turn of `angle` radians about Y.
    pub fn about_y(angle: F4) -> Self {
        let (sin, cos) = half_sin_cos(angle);
        Self { x: F4::ZERO, y: sin, z: F4::ZERO, w: cos }
    }

    /// A turn about X by the angle whose half-angle sine and cosine are given.
    pub fn x_turn(sin_half: F4, cos_half: F4) -> Self {
        Self { x: sin_half, y: F4::ZERO, z: F4::ZERO, w: cos_half }
    }

    pub fn conjugate(self) -> Self {
        Self { x: -self.x, y: -self.y, z: -self.z, w: self.w }
    }

    /// `self` turned by `v`: `self * v * self⁻¹` for unit quaternions.
    pub fn rotate(self, v: Vec3x4) -> Vec3x4 {
        let axis = Vec3x4 { x: self.x, y: self.y, z: self.z };
        let two = F4::splat(2.0);
        let t = axis.cross(v) * two;
        v + t * self.w + axis.cross(t)
    }

    /// The rotation of an orthonormal, right-handed frame with these axes (glam's
    /// `Quat::from_mat3`, its four cases chosen lane by lane).
    pub fn from_axes(x: Vec3x4, y: Vec3x4, z: Vec3x4) -> Self {
        let one = F4::ONE;
        let (m00, m01, m02) = (x.x, x.y, x.z);
        let (m10, m11, m12) = (y.x, y.y, y.z);
        let (m20, m21, m22) = (z.x, z.y, z.z);
        let (dif10, sum10) = (m11 - m00, m11 + m00);
        let (omm22, opm22) = (one - m22, one + m22);
        // Which component is largest: x, y (when m22 ≤ 0), z or w.
        let x_or_y = m22.cmp_le(F4::ZERO);
        let first = select(x_or_y, dif10, sum10).cmp_le(F4::ZERO);
        let pick = |xc: F4, yc: F4, zc: F4, wc: F4| select(x_or_y, select(first, xc, yc), select(first, zc, wc));
        let four_sq = pick(omm22 - dif10, omm22 + dif10, opm22 - sum10, opm22 + sum10);
        let inv = F4::splat(0.5) / four_sq.sqrt();
        let (p01, p02, p12) = (m01 + m10, m02 + m20, m12 + m21);
        let (d12, d20, d01) = (m12 - m21, m20 - m02, m01 - m10);
        Self {
            x: pick(four_sq, p01, p02, d12) * inv,
            y: pick(p01, four_sq, p12, d20) * inv,
            z: pick(p02, p12, four_sq, d01) * inv,
            w: pick(d12, d20, d01, four_sq) * inv,
        }
    }
}

impl Mul for Quatx4 {
    type Output = Self;
    /// The Hamilton product: `self` after `o`.
    fn mul(self, o: Self) -> Self {
        Self {
            x: self.w * o.x + self.x * o.w + self.y * o.z - self.z * o.y,
            y: self.w * o.y - self.x * o.z + self.y * o.w + self.z * o.x,
            z: self.w * o.z + self.x * o.y - self.y * o.x + self.z * o.w,
            w: self.w * o.w - self.x * o.x - self.y * o.y - self.z * o.z,
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Mat3;

    use super::*;

    fn quats() -> [Quat; 4] {
        [
            Quat::from_rotation_y(2.5) * Quat::from_rotation_x(-0.4),
            Quat::from_rotation_z(3.0),
            Quat::from_rotation_x(3.1) * Quat::from_rotation_y(0.2),
            Quat::from_axis_angle(Vec3::new(1.0, 2.0, -0.5).normalize(), -2.9),
        ]
    }

    #[test]
    fn lanes_do_what_glam_does() {
        let q = quats();
        let v = [Vec3::X, Vec3::new(0.3, -1.0, 2.0), Vec3::new(-4.0, 0.5, 0.1), Vec3::new(0.0, 0.2, -0.7)];
        let (q4, v4) = (Quatx4::gather(|i| q[i]), Vec3x4::gather(|i| v[i]));
        let (r4, p4) = (q4.rotate(v4), q4 * Quatx4::gather(|i| q[3 - i]));
        for i in 0..LANES {
            assert!((r4.lane(i) - q[i] * v[i]).length() < 1e-5);
            assert!(p4.lane(i).abs_diff_eq(q[i] * q[3 - i], 1e-6));
            assert_eq!((q4.lanes()[i], v4.lanes()[i]), (q4.lane(i), v4.lane(i)));
            let frame = Mat3::from_quat(q[i]);
            let back = Quatx4::from_axes(
                Vec3x4::splat(frame.x_axis),
                Vec3x4::splat(frame.y_axis),
                Vec3x4::splat(frame.z_axis),
            );
            let back = back.lane(0);
            assert!(back.abs_diff_eq(q[i], 1e-5) || back.abs_diff_eq(-q[i], 1e-5), "{back} vs {}", q[i]);
        }
        let yp = Quatx4::about_y(gather(|i| i as f32 - 1.5)) * Quatx4::about_x(gather(|i| 0.3 * i as f32));
        assert_eq!(Quatx4::about_x(F4::ZERO).lanes(), [Quat::IDENTITY; LANES]);
        for i in 0..LANES {
            let expected = Quat::from_rotation_y(i as f32 - 1.5) * Quat::from_rotation_x(0.3 * i as f32);
            assert!(yp.lane(i).abs_diff_eq(expected, 1e-6));
        }
    }
}
