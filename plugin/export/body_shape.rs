//! The built-in character's look as data: which bones get a capsule, how thick, the head,
//! the feet, and the two materials. The renderer (`character::visuals`, `render` feature)
//! spawns one mesh per shape; the glTF exporter triangulates the same shapes into a
//! skinned mesh, so a baked file looks like the dancer on screen.

use glam::{Quat, Vec3};

use crate::motion::{JointId, Skeleton};

/// Which of the two materials a shape is drawn with.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BodyMaterial {
    /// The torso (the dancer's colour).
    Body,
    /// Limbs, head and feet.
    Limbs,
}

impl BodyMaterial {
    /// Both materials, in the order exporters write them.
    pub const ALL: [BodyMaterial; 2] = [BodyMaterial::Body, BodyMaterial::Limbs];

    /// The default colour, sRGB components in 0..=1.
    pub fn srgb(self) -> [f32; 3] {
        match self {
            BodyMaterial::Body => [0.8, 0.25, 0.2],
            BodyMaterial::Limbs => [0.9, 0.8, 0.7],
        }
    }

    /// The same colour in linear light (what glTF's `baseColorFactor` takes).
    pub fn linear(self) -> [f32; 3] {
        self.srgb().map(|c| if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) })
    }

    /// Perceptual roughness (non-metallic).
    pub fn roughness(self) -> f32 {
        match self {
            BodyMaterial::Body => 0.7,
            BodyMaterial::Limbs => 0.8,
        }
    }

    /// The name exporters give the material.
    pub fn name(self) -> &'static str {
        match self {
            BodyMaterial::Body => "Body",
            BodyMaterial::Limbs => "Limbs",
        }
    }
}

/// A solid, centred on its placement's origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ShapeKind {
    /// A cylinder of `2 * half_length` along local Y with hemispheres on both ends
    /// (bevy's `Capsule3d`).
    Capsule {
        /// The radius of the cylinder and its hemispheres, metres.
        radius: f32,
        /// Half the cylinder's length, not counting the hemispheres, metres.
        half_length: f32,
    },
    /// A box of `size` (full extents along local X, Y, Z).
    Cuboid {
        /// Full extents along local X, Y and Z, metres.
        size: Vec3,
    },
    /// A ball.
    Sphere {
        /// Its radius, metres.
        radius: f32,
    },
}

/// One solid of the character, rigidly attached to a joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyShape {
    /// The joint it moves with.
    pub joint: JointId,
    /// The solid and its size.
    pub kind: ShapeKind,
    /// Its placement in the joint's frame.
    pub translation: Vec3,
    /// Its orientation in the joint's frame (a capsule's local Y turned onto its bone).
    pub rotation: Quat,
    /// The material it is drawn with.
    pub material: BodyMaterial,
}

/// The built-in character's solids for `skeleton`: a capsule along every bone (from a
/// joint's parent to the joint, in the parent's frame; thick for the torso, thin for the
/// ears), a flat box for each foot (ankle to ball), a sphere for the head. Bones hanging
/// from the root are skipped (the root is the dancer's spot on the floor, not a body part),
/// and so are the ears unless `ears` is set (the thesis's rabbit).
pub fn body_shapes(skeleton: &Skeleton, ears: bool) -> Vec<BodyShape> {
    let scale = skeleton.dims.leg;
    let mut shapes = Vec::with_capacity(skeleton.joints.len() + 1);
    for (joint, id) in skeleton.joints.iter().zip(JointId::ALL) {
        let Some(parent) = joint.parent else { continue };
        let parent = JointId::ALL[parent];
        let is_ear = matches!(id, JointId::LeftEar | JointId::RightEar);
        if parent == JointId::Root || (is_ear && !ears) {
            continue;
        }
        let offset = joint.rest_offset;
        let length = offset.length();
        if length < 1e-4 {
            continue;
        }
        let torso = matches!(id, JointId::Spine | JointId::Chest | JointId::Neck);
        let material = if torso { BodyMaterial::Body } else { BodyMaterial::Limbs };
        let shape = if matches!(id, JointId::LeftToes | JointId::RightToes) {
            // A flat foot on the sole, from behind the ankle to past the ball.
            BodyShape {
                joint: parent,
                kind: ShapeKind::Cuboid { size: Vec3::new(0.09 * scale, 0.05 * scale, length + 0.05 * scale) },
                translation: Vec3::new(0.0, offset.y + 0.025 * scale, offset.z * 0.5),
                rotation: Quat::from_rotation_arc(Vec3::Z, Vec3::new(0.0, 0.0, offset.z.signum())),
                material,
            }
        } else {
            let radius = if torso {
                0.11 * scale
            } else if is_ear {
                0.025 * scale
            } else {
                0.045 * scale
            };
            BodyShape {
                joint: parent,
                kind: ShapeKind::Capsule { radius, half_length: (length - radius).max(0.0) / 2.0 },
                translation: offset * 0.5,
                rotation: Quat::from_rotation_arc(Vec3::Y, offset / length),
                material,
            }
        };
        shapes.push(shape);
    }
    shapes.push(BodyShape {
        joint: JointId::Head,
        kind: ShapeKind::Sphere { radius: 0.12 * scale },
        translation: Vec3::new(0.0, 0.12 * scale, 0.0),
        rotation: Quat::IDENTITY,
        material: BodyMaterial::Limbs,
    });
    shapes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::BodyDims;

    #[test]
    fn every_bone_but_the_root_stick_gets_one_solid_and_the_head_a_sphere() {
        let skeleton = Skeleton::built_in(BodyDims::default());
        let shapes = body_shapes(&skeleton, false);
        // 22 joints: none for the root, the pelvis (it hangs from the root) and the ears;
        // plus the head's sphere.
        assert_eq!(shapes.len(), 22 - 4 + 1);
        assert!(shapes.iter().all(|s| s.joint != JointId::Root));
        let feet = shapes.iter().filter(|s| matches!(s.kind, ShapeKind::Cuboid { .. })).count();
        assert_eq!(feet, 2);
        let torso = shapes.iter().filter(|s| s.material == BodyMaterial::Body).count();
        assert_eq!(torso, 3, "spine, chest and neck");
        assert_eq!(body_shapes(&skeleton, true).len(), shapes.len() + 2, "the ears");
    }

    #[test]
    fn capsules_span_their_bone_and_scale_with_the_leg() {
        let short = Skeleton::built_in(BodyDims::from_leg_length(0.9));
        let tall = Skeleton::built_in(BodyDims::from_leg_length(1.8));
        for (a, b) in body_shapes(&short, true).iter().zip(&body_shapes(&tall, true)) {
            assert!((b.translation - 2.0 * a.translation).length() < 1e-5);
            if let (ShapeKind::Capsule { radius, half_length }, ShapeKind::Capsule { radius: r2, .. }) =
                (a.kind, b.kind)
            {
                assert!((r2 - 2.0 * radius).abs() < 1e-5);
                // Along the bone: the capsule's axis points from the parent to the child.
                let axis = a.rotation * Vec3::Y;
                assert!((axis - a.translation.normalize()).length() < 1e-5);
                let bone = 2.0 * a.translation.length();
                assert!((2.0 * (half_length + radius) - (bone + radius)).abs() < 1e-5 || half_length == 0.0);
            }
        }
        let knee = body_shapes(&short, false).into_iter().find(|s| s.joint == JointId::LeftKnee).unwrap();
        assert!((2.0 * knee.translation.length() - short.dims.shin).abs() < 1e-5, "the shin hangs from the knee");
    }

    #[test]
    fn linear_colours_are_darker_than_srgb() {
        for m in BodyMaterial::ALL {
            for (l, s) in m.linear().into_iter().zip(m.srgb()) {
                assert!(l <= s && l >= 0.0);
            }
        }
        assert!((BodyMaterial::Limbs.linear()[0] - 0.7874).abs() < 1e-3);
    }
}
