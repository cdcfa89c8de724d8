//! The bundled troupe's `.glb` read back with the `gltf` crate: the skeleton and skin, the
//! mesh, accessor bounds, the animation's length and the posed character.

use glam::{Mat4, Quat, Vec3};
use gltf::animation::util::ReadOutputs;

use super::reel;
use crate::export::{translates, write_glb};
use crate::motion::{JointId, Rig};

/// The parsed document and its binary chunk.
fn read(bytes: &[u8]) -> (gltf::Document, Vec<u8>) {
    let gltf = gltf::Gltf::from_slice(bytes).expect("a valid glTF binary");
    let blob = gltf.blob.clone().expect("a BIN chunk");
    (gltf.document, blob)
}

/// Every node's local transform at each frame: the node's own TRS overridden by the
/// animation's keys.
fn node_keys(document: &gltf::Document, blob: &[u8]) -> Vec<Vec<(Vec3, Quat)>> {
    let animation = document.animations().next().expect("an animation");
    let rest: Vec<(Vec3, Quat)> = document
        .nodes()
        .map(|n| {
            let (t, r, _) = n.transform().decomposed();
            (Vec3::from_array(t), Quat::from_array(r))
        })
        .collect();
    let frames = animation.channels().next().unwrap().reader(|_| Some(blob)).read_inputs().unwrap().count();
    let mut keys = vec![rest; frames];
    for channel in animation.channels() {
        let node = channel.target().node().index();
        match channel.reader(|_| Some(blob)).read_outputs().unwrap() {
            ReadOutputs::Translations(t) => t.enumerate().for_each(|(f, v)| keys[f][node].0 = Vec3::from_array(v)),
            ReadOutputs::Rotations(r) => {
                r.into_f32().enumerate().for_each(|(f, q)| keys[f][node].1 = Quat::from_array(q))
            }
            _ => panic!("only translations and rotations are keyed"),
        }
    }
    keys
}

/// Stage-space matrices of every node from local transforms (parents before children).
fn world(document: &gltf::Document, local: &[(Vec3, Quat)]) -> Vec<Mat4> {
    let mut parent = vec![None; local.len()];
    for node in document.nodes() {
        for child in node.children() {
            parent[child.index()] = Some(node.index());
        }
    }
    let mut world = vec![Mat4::IDENTITY; local.len()];
    for i in 0..local.len() {
        let m = Mat4::from_rotation_translation(local[i].1, local[i].0);
        world[i] = parent[i].map_or(m, |p: usize| world[p] * m);
    }
    world
}

#[test]
fn skeleton_skin_and_mesh_are_complete() {
    let dancer = &reel().dancers[0];
    let (document, blob) = read(&write_glb(&dancer.clip, "reel_1").unwrap());
    let nodes: Vec<_> = document.nodes().collect();
    assert_eq!(nodes.len(), JointId::ALL.len() + 1, "the joints and the mesh's node");
    for (node, id) in nodes.iter().zip(JointId::ALL) {
        assert_eq!(node.name(), Some(id.name()));
    }
    let skin = document.skins().next().expect("a skin");
    assert_eq!(skin.joints().count(), JointId::ALL.len());
    let bind: Vec<_> = skin.reader(|_| Some(&blob)).read_inverse_bind_matrices().unwrap().collect();
    let rest = world(
        &document,
        &nodes
            .iter()
            .map(|n| {
                let (t, r, _) = n.transform().decomposed();
                (Vec3::from_array(t), Quat::from_array(r))
            })
            .collect::<Vec<_>>(),
    );
    for (ibm, joint) in bind.iter().zip(skin.joints()) {
        let product = Mat4::from_cols_array_2d(ibm) * rest[joint.index()];
        assert!(product.abs_diff_eq(Mat4::IDENTITY, 1e-5), "inverse bind of {:?}", joint.name());
    }
    let mesh = document.meshes().next().expect("a mesh");
    assert_eq!(mesh.primitives().count(), 2, "body and limbs");
    for primitive in mesh.primitives() {
        let reader = primitive.reader(|_| Some(&blob));
        let n = reader.read_positions().unwrap().count();
        assert_eq!(reader.read_normals().unwrap().count(), n);
        let joints: Vec<_> = reader.read_joints(0).unwrap().into_u16().collect();
        let weights: Vec<_> = reader.read_weights(0).unwrap().into_f32().collect();
        assert_eq!((joints.len(), weights.len()), (n, n));
        assert!(joints.iter().all(|j| (j[0] as usize) < JointId::ALL.len()));
        assert!(weights.iter().all(|w| (w.iter().sum::<f32>() - 1.0).abs() < 1e-6));
        let indices: Vec<u32> = reader.read_indices().unwrap().into_u32().collect();
        assert!(indices.len().is_multiple_of(3) && indices.iter().all(|&i| (i as usize) < n));
        assert!(primitive.material().pbr_metallic_roughness().base_color_factor()[0] > 0.5);
    }
}

#[test]
fn accessor_bounds_are_the_data_bounds() {
    let dancer = &reel().dancers[1];
    let (document, blob) = read(&write_glb(&dancer.clip, "reel_2").unwrap());
    let mut checked = 0;
    for accessor in document.accessors() {
        let (Some(min), Some(max)) = (accessor.min(), accessor.max()) else { continue };
        assert_eq!(accessor.data_type(), gltf::accessor::DataType::F32);
        let width = accessor.dimensions().multiplicity();
        let view = accessor.view().unwrap();
        let start = view.offset() + accessor.offset();
        let values: Vec<f32> = blob[start..start + 4 * width * accessor.count()]
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            .collect();
        let bound =
            |pick: fn(f32, f32) -> f32, k: usize| values.iter().skip(k).step_by(width).copied().reduce(pick).unwrap();
        let as_f32 = |v: &gltf::json::Value, k: usize| v[k].as_f64().unwrap() as f32;
        for k in 0..width {
            assert_eq!(as_f32(&min, k), bound(f32::min, k), "min of accessor {}", accessor.index());
            assert_eq!(as_f32(&max, k), bound(f32::max, k), "max of accessor {}", accessor.index());
        }
        checked += 1;
    }
    assert_eq!(checked, 3, "both primitives' positions and the animation's times");
}

#[test]
fn the_animation_lasts_the_song_and_keys_every_frame() {
    let show = reel();
    let dancer = &show.dancers[3];
    let (document, blob) = read(&write_glb(&dancer.clip, "reel_4").unwrap());
    let animation = document.animations().next().unwrap();
    assert_eq!(animation.name(), Some("reel_4"));
    let rotations = JointId::ALL.len();
    let translations = JointId::ALL.iter().filter(|j| translates(**j)).count();
    assert_eq!(animation.channels().count(), rotations + translations);
    for channel in animation.channels() {
        let reader = channel.reader(|_| Some(&blob));
        let times: Vec<f32> = reader.read_inputs().unwrap().collect();
        assert_eq!(times.len(), dancer.clip.frames());
        let length = f64::from(*times.last().unwrap());
        assert!(length >= show.duration - 1e-4 && length < show.duration + 1.0 / show.fps, "{length} s");
        assert!(times.windows(2).all(|w| w[1] > w[0]));
    }
}

#[test]
fn the_keys_pose_the_skeleton_and_the_skinned_feet_stand_on_the_floor() {
    let dancer = &reel().dancers[0];
    let clip = &dancer.clip;
    let (document, blob) = read(&write_glb(clip, "reel_1").unwrap());
    let keys = node_keys(&document, &blob);
    let rig = Rig::new(clip.skeleton.clone());
    let mut worst: f32 = 0.0;
    for frame in (0..clip.frames()).step_by(5) {
        let controls = dancer.timeline.sample(clip.time(frame));
        let pose = rig.solve(&controls);
        let world = world(&document, &keys[frame]);
        for (joint, solved) in pose.world.iter().enumerate() {
            worst = worst.max((world[joint].w_axis.truncate() - solved.translation).length());
        }
        assert!((keys[frame][0].0 - controls.locator.position).length() < 1e-5, "the root is on the locator");
    }
    assert!(worst < 1e-3, "{worst} m off the rig");

    // Skin the mesh at the first frame, the dancer standing with both feet flat.
    let world = world(&document, &keys[0]);
    let skin = document.skins().next().unwrap();
    let bind: Vec<Mat4> = skin
        .reader(|_| Some(&blob))
        .read_inverse_bind_matrices()
        .unwrap()
        .map(|m| Mat4::from_cols_array_2d(&m))
        .collect();
    let (mut lowest, mut highest) = (f32::INFINITY, f32::NEG_INFINITY);
    for primitive in document.meshes().next().unwrap().primitives() {
        let reader = primitive.reader(|_| Some(&blob));
        for (p, j) in reader.read_positions().unwrap().zip(reader.read_joints(0).unwrap().into_u16()) {
            let j = j[0] as usize;
            let y = (world[j] * bind[j]).transform_point3(Vec3::from_array(p)).y;
            (lowest, highest) = (lowest.min(y), highest.max(y));
        }
    }
    assert!(lowest.abs() < 0.01, "the soles are at {lowest} m");
    let pelvis = world[JointId::Pelvis.index()].w_axis.y;
    assert!(highest > pelvis + 0.5 * clip.skeleton.dims.leg, "the head is above the pelvis: {highest} m");
}
