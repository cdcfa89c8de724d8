//! glTF 2.0 binary (`.glb`): the built-in character as a skinned mesh with its skeleton and
//! one animation holding every baked frame. The JSON is built with `gltf-json`'s types and
//! packed with the `gltf` crate's GLB writer.
//!
//! Units are metres and the axes glTF's, which are the stage's: Y up, the dancer faces +Z,
//! its left is +X. Nodes 0.. are the joints in skeleton order (named as the joints, their
//! rest offsets as translations); the last node holds the mesh and the skin. The animation
//! keys every joint's rotation and the root's and pelvis's translations at every frame,
//! linearly interpolated, from time 0 to the clip's length.

use std::borrow::Cow;
use std::collections::BTreeMap;

use glam::{Mat4, Quat, Vec3};
use gltf::binary::{Glb, Header};
use gltf::json::{self, Index, validation::Checked::Valid, validation::USize64};

use super::bake::{BakedClip, translates};
use super::body_mesh::{BodyMesh, MeshPart, body_mesh, rest_positions};
use crate::motion::JointId;

/// Why a clip could not be written as GLB.
#[derive(Debug, thiserror::Error)]
pub enum GlbError {
    /// The file would be this many bytes, more than a GLB's 32-bit lengths allow.
    #[error("the file would be {0} bytes, more than the 4 GiB a GLB can hold")]
    TooLarge(usize),
    /// The glTF JSON could not be serialised; the message says why.
    #[error("cannot write the glTF JSON: {0}")]
    Json(String),
}

/// The `.glb` file for `clip`: the skeleton, the built-in character's mesh skinned to it
/// (without ears), and one animation called `name`.
pub fn write_glb(clip: &BakedClip, name: &str) -> Result<Vec<u8>, GlbError> {
    let mut file = GlbBuilder::default();
    let skeleton = &clip.skeleton;
    let joints: Vec<Index<json::Node>> = (0..skeleton.joints.len() as u32).map(Index::new).collect();
    for (i, joint) in skeleton.joints.iter().enumerate() {
        let children: Vec<_> = skeleton.joints.iter().enumerate().filter(|(_, j)| j.parent == Some(i)).collect();
        file.root.push(json::Node {
            name: Some(joint.name.clone()),
            translation: Some(joint.rest_offset.to_array()),
            children: (!children.is_empty()).then(|| children.iter().map(|(c, _)| joints[*c]).collect()),
            ..Default::default()
        });
    }

    let mesh = file.mesh(&body_mesh(skeleton, false));
    let inverse_bind: Vec<f32> =
        rest_positions(skeleton).iter().flat_map(|p| Mat4::from_translation(-*p).to_cols_array()).collect();
    let inverse_bind = file.floats(&inverse_bind, json::accessor::Type::Mat4, None, false);
    let skin = file.root.push(json::Skin {
        extensions: None,
        extras: Default::default(),
        inverse_bind_matrices: Some(inverse_bind),
        joints: joints.clone(),
        name: Some("Skeleton".to_owned()),
        skeleton: Some(joints[0]),
    });
    let body = file.root.push(json::Node {
        name: Some(name.to_owned()),
        mesh: Some(mesh),
        skin: Some(skin),
        ..Default::default()
    });
    let scene = file.root.push(json::Scene {
        extensions: None,
        extras: Default::default(),
        name: Some(name.to_owned()),
        nodes: vec![joints[0], body],
    });
    file.root.scene = Some(scene);
    file.animation(clip, &joints, name);
    file.finish()
}

/// The JSON document and the binary chunk being filled.
#[derive(Default)]
struct GlbBuilder {
    root: json::Root,
    bin: Vec<u8>,
}

impl GlbBuilder {
    /// Appends `bytes` as a buffer view starting on a 4-byte boundary.
    fn view(&mut self, bytes: &[u8], target: Option<json::buffer::Target>) -> Index<json::buffer::View> {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: target.map(Valid),
            extensions: None,
            extras: Default::default(),
        })
    }

    /// An accessor over a new view of `count` elements.
    fn accessor(
        &mut self,
        bytes: &[u8],
        count: usize,
        component: json::accessor::ComponentType,
        type_: json::accessor::Type,
        target: Option<json::buffer::Target>,
        bounds: Option<(Vec<f32>, Vec<f32>)>,
    ) -> Index<json::Accessor> {
        let view = self.view(bytes, target);
        let (min, max) = bounds.map_or((None, None), |(min, max)| (Some(min.into()), Some(max.into())));
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// Float elements of `type_` (flattened in `values`); with `bounds`, the accessor gets
    /// each component's minimum and maximum.
    fn floats(
        &mut self,
        values: &[f32],
        type_: json::accessor::Type,
        target: Option<json::buffer::Target>,
        bounds: bool,
    ) -> Index<json::Accessor> {
        let width = type_.multiplicity();
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let bounds = bounds.then(|| component_bounds(values, width));
        self.accessor(&bytes, values.len() / width, json::accessor::ComponentType::F32, type_, target, bounds)
    }

    /// The mesh: one primitive per material, with its material.
    fn mesh(&mut self, mesh: &BodyMesh) -> Index<json::Mesh> {
        let primitives = mesh
            .parts
            .iter()
            .map(|(material, part)| {
                let linear = material.linear();
                let material = self.root.push(json::Material {
                    name: Some(material.name().to_owned()),
                    pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                        base_color_factor: json::material::PbrBaseColorFactor([linear[0], linear[1], linear[2], 1.0]),
                        metallic_factor: json::material::StrengthFactor(0.0),
                        roughness_factor: json::material::StrengthFactor(material.roughness()),
                        ..Default::default()
                    },
                    ..Default::default()
                });
                self.primitive(part, material)
            })
            .collect();
        self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some("Body".to_owned()),
            primitives,
            weights: None,
        })
    }

    fn primitive(&mut self, part: &MeshPart, material: Index<json::Material>) -> json::mesh::Primitive {
        use json::accessor::{ComponentType, Type};
        use json::buffer::Target::{ArrayBuffer, ElementArrayBuffer};
        use json::mesh::Semantic;
        let flat = |v: &[Vec3]| v.iter().flat_map(|p| p.to_array()).collect::<Vec<f32>>();
        let positions = self.floats(&flat(&part.positions), Type::Vec3, Some(ArrayBuffer), true);
        let normals = self.floats(&flat(&part.normals), Type::Vec3, Some(ArrayBuffer), false);
        // Rigid skinning: each vertex follows one joint with full weight.
        let joint_bytes: Vec<u8> = part.joints.iter().flat_map(|j| [j.index() as u8, 0, 0, 0]).collect();
        let n = part.joints.len();
        let joints = self.accessor(&joint_bytes, n, ComponentType::U8, Type::Vec4, Some(ArrayBuffer), None);
        let weights: Vec<f32> = (0..n).flat_map(|_| [1.0, 0.0, 0.0, 0.0]).collect();
        let weights = self.floats(&weights, Type::Vec4, Some(ArrayBuffer), false);
        let index_bytes: Vec<u8> = part.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let indices = self.accessor(
            &index_bytes,
            part.indices.len(),
            ComponentType::U32,
            Type::Scalar,
            Some(ElementArrayBuffer),
            None,
        );
        json::mesh::Primitive {
            attributes: BTreeMap::from([
                (Valid(Semantic::Positions), positions),
                (Valid(Semantic::Normals), normals),
                (Valid(Semantic::Joints(0)), joints),
                (Valid(Semantic::Weights(0)), weights),
            ]),
            extensions: None,
            extras: Default::default(),
            indices: Some(indices),
            material: Some(material),
            mode: Valid(json::mesh::Mode::Triangles),
            targets: None,
        }
    }

    /// One animation: a rotation sampler per joint and a translation sampler for the joints
    /// the rig moves, all on one time accessor (with the bounds glTF requires).
    fn animation(&mut self, clip: &BakedClip, joints: &[Index<json::Node>], name: &str) {
        use json::accessor::Type;
        use json::animation::{Channel, Interpolation, Property, Sampler, Target};
        let times: Vec<f32> = (0..clip.frames()).map(|f| clip.time(f) as f32).collect();
        let input = self.floats(&times, Type::Scalar, None, true);
        let (mut samplers, mut channels) = (Vec::new(), Vec::new());
        let mut key = |file: &mut Self, joint: usize, path: Property, values: Vec<f32>, type_: Type| {
            let output = file.floats(&values, type_, None, false);
            channels.push(Channel {
                sampler: Index::new(samplers.len() as u32),
                target: Target { node: joints[joint], path: Valid(path), extensions: None, extras: Default::default() },
                extensions: None,
                extras: Default::default(),
            });
            samplers.push(Sampler {
                input,
                interpolation: Valid(Interpolation::Linear),
                output,
                extensions: None,
                extras: Default::default(),
            });
        };
        for id in JointId::ALL.into_iter().take(clip.skeleton.joints.len()) {
            let j = id.index();
            if translates(id) {
                let values = clip.track(id).flat_map(|t| t.translation.to_array()).collect();
                key(self, j, Property::Translation, values, Type::Vec3);
            }
            let values = continuous(clip.track(id).map(|t| t.rotation)).flat_map(|q| q.to_array()).collect();
            key(self, j, Property::Rotation, values, Type::Vec4);
        }
        self.root.push(json::Animation {
            extensions: None,
            extras: Default::default(),
            channels,
            name: Some(name.to_owned()),
            samplers,
        });
    }

    /// The document with its one buffer, packed as GLB.
    fn finish(mut self) -> Result<Vec<u8>, GlbError> {
        self.bin.resize(self.bin.len().next_multiple_of(4), 0);
        self.root.push(json::Buffer {
            byte_length: USize64::from(self.bin.len()),
            name: None,
            uri: None,
            extensions: None,
            extras: Default::default(),
        });
        self.root.asset = json::Asset {
            generator: Some(format!("bevy_music_dance {} bake", env!("CARGO_PKG_VERSION"))),
            ..Default::default()
        };
        let text = json::serialize::to_string(&self.root).map_err(|e| GlbError::Json(e.to_string()))?;
        // 12-byte header, two 8-byte chunk headers, the JSON padded to 4 bytes.
        let length = 28 + text.len().next_multiple_of(4) + self.bin.len();
        let header_length = u32::try_from(length).map_err(|_| GlbError::TooLarge(length))?;
        let glb = Glb {
            header: Header { magic: *b"glTF", version: 2, length: header_length },
            json: Cow::Owned(text.into_bytes()),
            bin: Some(Cow::Owned(self.bin)),
        };
        glb.to_vec().map_err(|e| GlbError::Json(e.to_string()))
    }
}

/// Each component's minimum and maximum over elements of `width` components.
fn component_bounds(values: &[f32], width: usize) -> (Vec<f32>, Vec<f32>) {
    let mut min = vec![f32::INFINITY; width];
    let mut max = vec![f32::NEG_INFINITY; width];
    for element in values.chunks_exact(width) {
        for (k, v) in element.iter().enumerate() {
            min[k] = min[k].min(*v);
            max[k] = max[k].max(*v);
        }
    }
    (min, max)
}

/// Unit quaternions with each one's sign chosen nearest the previous one, so interpolating
/// between keys turns the short way (q and −q are the same rotation).
fn continuous(rotations: impl Iterator<Item = Quat>) -> impl Iterator<Item = Quat> {
    let mut previous = Quat::IDENTITY;
    rotations.map(move |q| {
        let q = q.normalize();
        let q = if q.dot(previous) < 0.0 { -q } else { q };
        previous = q;
        q
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotations_keep_to_one_hemisphere() {
        let q = Quat::from_rotation_y(3.0);
        let keys: Vec<Quat> = continuous([q, -q, q].into_iter()).collect();
        assert!(keys.windows(2).all(|w| w[0].dot(w[1]) > 0.99));
    }

    #[test]
    fn bounds_are_per_component() {
        let (min, max) = component_bounds(&[1.0, -2.0, 3.0, 0.5, 4.0, -1.0], 3);
        assert_eq!((min, max), (vec![0.5, -2.0, -1.0], vec![1.0, 4.0, 3.0]));
    }
}
