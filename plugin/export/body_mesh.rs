//! The built-in character's solids ([`body_shapes`]) as one triangle mesh in the rest
//! (bind) pose, each vertex bound with full weight to the joint its solid hangs from: what
//! the glTF exporter skins to the skeleton.

use glam::Vec3;

use super::body_shape::{BodyMaterial, BodyShape, ShapeKind, body_shapes};
use crate::motion::{JointId, Skeleton};

/// Vertices around a capsule or sphere.
const SEGMENTS: usize = 16;
/// Rings from a pole to the equator of a capsule's or sphere's hemisphere.
const RINGS: usize = 6;

/// The triangles drawn with one material.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MeshPart {
    /// Positions in the skeleton's rest pose (the bind pose), metres.
    pub positions: Vec<Vec3>,
    /// Unit normals, one per position.
    pub normals: Vec<Vec3>,
    /// The joint each vertex moves with, one per position.
    pub joints: Vec<JointId>,
    /// Triangles, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
}

/// The character's mesh: one part per material.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyMesh {
    /// Each material with its triangles, in [`BodyMaterial::ALL`]'s order.
    pub parts: Vec<(BodyMaterial, MeshPart)>,
}

/// Every joint's position in the rest pose (rotations are the identity there).
pub fn rest_positions(skeleton: &Skeleton) -> Vec<Vec3> {
    let mut world: Vec<Vec3> = Vec::with_capacity(skeleton.joints.len());
    for joint in &skeleton.joints {
        let base = joint.parent.map_or(Vec3::ZERO, |p| world[p]);
        world.push(base + joint.rest_offset);
    }
    world
}

/// The built-in character's look for `skeleton` (see [`body_shapes`]) as a skinned mesh.
pub fn body_mesh(skeleton: &Skeleton, ears: bool) -> BodyMesh {
    let rest = rest_positions(skeleton);
    let shapes = body_shapes(skeleton, ears);
    let parts = BodyMaterial::ALL
        .into_iter()
        .map(|material| {
            let mut part = MeshPart::default();
            for shape in shapes.iter().filter(|s| s.material == material) {
                add_shape(&mut part, shape, rest[shape.joint.index()]);
            }
            (material, part)
        })
        .collect();
    BodyMesh { parts }
}

/// Triangulates `shape` into `part`, placed under a joint standing at `joint_rest`.
fn add_shape(part: &mut MeshPart, shape: &BodyShape, joint_rest: Vec3) {
    let first = part.positions.len() as u32;
    let (positions, normals, indices) = match shape.kind {
        ShapeKind::Capsule { radius, half_length } => capsule(radius, half_length),
        ShapeKind::Sphere { radius } => capsule(radius, 0.0),
        ShapeKind::Cuboid { size } => cuboid(size),
    };
    let place = |p: Vec3| joint_rest + shape.translation + shape.rotation * p;
    part.positions.extend(positions.into_iter().map(place));
    part.normals.extend(normals.into_iter().map(|n| (shape.rotation * n).normalize()));
    part.joints.resize(part.positions.len(), shape.joint);
    part.indices.extend(indices.into_iter().map(|i| first + i));
}

type Triangles = (Vec<Vec3>, Vec<Vec3>, Vec<u32>);

/// A capsule along Y (a sphere when `half_length` is 0): a pole, rings down the upper
/// hemisphere, the cylinder, rings down the lower hemisphere, the other pole. Fans at the
/// poles, so no triangle is degenerate.
fn capsule(radius: f32, half_length: f32) -> Triangles {
    // Each ring: its height and the direction of its normals' latitude.
    let step = std::f32::consts::FRAC_PI_2 / RINGS as f32;
    let mut rings: Vec<(f32, f32)> = (1..=RINGS).map(|k| (half_length, k as f32 * step)).collect();
    let lower = if half_length > 0.0 { 0..RINGS } else { 1..RINGS };
    rings.extend(lower.map(|k| (-half_length, std::f32::consts::FRAC_PI_2 + k as f32 * step)));

    let mut positions = vec![Vec3::new(0.0, half_length + radius, 0.0)];
    let mut normals = vec![Vec3::Y];
    for &(centre, theta) in &rings {
        for s in 0..SEGMENTS {
            let phi = std::f32::consts::TAU * s as f32 / SEGMENTS as f32;
            let n = Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
            positions.push(Vec3::new(0.0, centre, 0.0) + n * radius);
            normals.push(n);
        }
    }
    positions.push(Vec3::new(0.0, -half_length - radius, 0.0));
    normals.push(Vec3::NEG_Y);

    let seg = SEGMENTS as u32;
    let ring = |r: usize, s: u32| 1 + r as u32 * seg + s % seg;
    let bottom = positions.len() as u32 - 1;
    let mut indices = Vec::with_capacity(6 * SEGMENTS * rings.len());
    for s in 0..seg {
        indices.extend([0, ring(0, s + 1), ring(0, s)]);
        let last = rings.len() - 1;
        indices.extend([bottom, ring(last, s), ring(last, s + 1)]);
        for r in 0..last {
            let (a, b, c, d) = (ring(r, s), ring(r, s + 1), ring(r + 1, s), ring(r + 1, s + 1));
            indices.extend([a, b, d, a, d, c]);
        }
    }
    (positions, normals, indices)
}

/// A box centred on the origin: four vertices per face with the face's normal.
fn cuboid(size: Vec3) -> Triangles {
    let half = size * 0.5;
    let (mut positions, mut normals, mut indices) = (Vec::new(), Vec::new(), Vec::new());
    for (n, u) in [(Vec3::X, Vec3::Y), (Vec3::Y, Vec3::Z), (Vec3::Z, Vec3::X)] {
        for n in [n, -n] {
            let v = n.cross(u);
            let first = positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                positions.push((n + u * a + v * b) * half);
                normals.push(n);
            }
            indices.extend([first, first + 1, first + 2, first, first + 2, first + 3]);
        }
    }
    (positions, normals, indices)
}

/// A triangle's (unnormalised) normal by the right-hand rule.
#[cfg(test)]
fn triangle_normal(p: &[Vec3], tri: &[u32]) -> Vec3 {
    let [a, b, c] = [0, 1, 2].map(|k| p[tri[k] as usize]);
    (b - a).cross(c - a)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::BodyDims;

    #[test]
    fn triangles_face_outwards_and_none_is_degenerate() {
        let skeleton = Skeleton::built_in(BodyDims::default());
        let mesh = body_mesh(&skeleton, true);
        for (_, part) in &mesh.parts {
            assert_eq!(part.positions.len(), part.normals.len());
            assert_eq!(part.positions.len(), part.joints.len());
            assert_eq!(part.indices.len() % 3, 0);
            for tri in part.indices.chunks(3) {
                let face = triangle_normal(&part.positions, tri);
                assert!(face.length() > 1e-9, "degenerate triangle {tri:?}");
                let normal: Vec3 = tri.iter().map(|&i| part.normals[i as usize]).sum();
                assert!(face.dot(normal) > 0.0, "triangle {tri:?} faces inwards");
            }
            assert!(part.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-5));
        }
    }

    #[test]
    fn the_rest_pose_mesh_stands_on_the_floor_around_its_skeleton() {
        let skeleton = Skeleton::built_in(BodyDims::default());
        let mesh = body_mesh(&skeleton, false);
        let all = || mesh.parts.iter().flat_map(|(_, p)| p.positions.iter());
        let lowest = all().map(|p| p.y).fold(f32::INFINITY, f32::min);
        let highest = all().map(|p| p.y).fold(f32::NEG_INFINITY, f32::max);
        assert!(lowest.abs() < 1e-5, "the soles are on the floor: {lowest}");
        let rest = rest_positions(&skeleton);
        let head = rest[JointId::Head.index()].y;
        assert!((highest - (head + 0.24 * skeleton.dims.leg)).abs() < 1e-4, "the top of the head: {highest}");
        // Each vertex stays near the joint it is bound to (within a bone's length).
        for (_, part) in &mesh.parts {
            for (p, j) in part.positions.iter().zip(&part.joints) {
                assert!((*p - rest[j.index()]).length() < 0.6 * skeleton.dims.leg);
            }
        }
        let body = &mesh.parts.iter().find(|(m, _)| *m == BodyMaterial::Body).unwrap().1;
        assert!(body.joints.iter().all(|j| matches!(j, JointId::Pelvis | JointId::Spine | JointId::Chest)));
    }

    #[test]
    fn a_sphere_has_one_equator_and_a_capsule_two() {
        let (sphere, ..) = capsule(1.0, 0.0);
        let (long, ..) = capsule(1.0, 0.5);
        assert_eq!(sphere.len(), 2 + SEGMENTS * (2 * RINGS - 1));
        assert_eq!(long.len(), 2 + SEGMENTS * 2 * RINGS);
    }
}
