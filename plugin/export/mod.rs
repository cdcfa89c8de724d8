//! Baking dances into files for Blender and Maya: a compiled timeline sampled at a frame
//! rate and solved by the rig ([`bake`](fn@bake)), written as BVH ([`write_bvh`]) and as glTF binary
//! with the built-in character's skinned mesh ([`write_glb`]). The thesis baked its IK
//! keys inside Maya; this does the same without it. Pure Rust, no bevy types.
//!
//! The built-in character's look ([`body_shapes`]) lives here too: the renderer and the
//! glTF mesh draw the same solids.

pub mod bake;
pub mod body_mesh;
pub mod body_shape;
pub mod bvh;
pub mod glb;
pub mod measure;

#[cfg(test)]
mod tests;

pub use bake::{BakeError, BakedClip, bake, frame_count, translates};
pub use body_mesh::{BodyMesh, MeshPart, body_mesh};
pub use body_shape::{BodyMaterial, BodyShape, ShapeKind, body_shapes};
pub use bvh::write_bvh;
pub use glb::{GlbError, write_glb};
pub use measure::{DanceMeasures, measure};
