//! Scene objects of the hip-hop system (thesis §4.2.1, §4.4): drums a Drum hits and the
//! objects (drumstick groups) the hands hold and ThrowObject tosses. In pure code they are
//! named positions and poses: a drum stands still, a held object follows its hand, a thrown
//! one flies.

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

use crate::choreo::primitives::hiphop::Flight;
use crate::motion::{BodyDims, Controls, JointId, Side, Skeleton};

/// The fraction of an arm's full length a hand is sent to at most (inside the IK's soft
/// limit, so the wrist lands exactly on its target).
const ARM_REACH: f32 = 0.96;

/// A drum: the centre of its head (the surface hit), stage space, and the head's radius.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DrumObject {
    /// The scene name a DRUM mapping or `DRUM_NAME` gives (matched case-insensitively).
    pub name: String,
    /// The centre of the drum head, stage space in metres.
    pub top: Vec3,
    /// The drum head's radius, metres.
    pub radius: f32,
}

impl DrumObject {
    /// Where the stick of `side` hits: left or right of the centre as the dancer faces
    /// (`left` is the dancer's left on the floor).
    pub fn hit_point(&self, side: Side, left: Vec3) -> Vec3 {
        self.top + left * (side.sign() * 0.35 * self.radius)
    }
}

/// An object held in a hand at the start (a drumstick group).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeldObject {
    /// The scene name a THROW mapping gives (matched case-insensitively).
    pub name: String,
    /// The hand holding it at the start.
    pub side: Side,
}

/// The objects of a scene. Objects a THROW names that are not listed start in the
/// throwing hand.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneObjects {
    /// The drums standing in the scene.
    pub drums: Vec<DrumObject>,
    /// The objects in the dancer's hands at the start.
    pub held: Vec<HeldObject>,
    /// From the grip to the tip of a drumstick, metres.
    pub stick_length: f32,
}

impl SceneObjects {
    /// The thesis scene for a dancer of `dims` standing at `position` facing `facing`: a
    /// drum named `drum` within reach in front, and `leftDrumStickGroup` /
    /// `rightDrumStickGroup` in the hands.
    pub fn standard(dims: &BodyDims, position: Vec3, facing: f32) -> Self {
        let l = dims.leg;
        let forward = Vec3::new(facing.sin(), 0.0, facing.cos());
        let top = Vec3::new(position.x, 0.95 * l, position.z) + forward * (0.55 * l);
        Self {
            drums: vec![DrumObject { name: "drum".to_string(), top, radius: 0.2 * l }],
            held: vec![
                HeldObject { name: "leftDrumStickGroup".to_string(), side: Side::Left },
                HeldObject { name: "rightDrumStickGroup".to_string(), side: Side::Right },
            ],
            stick_length: 0.45 * l,
        }
    }

    /// The drum named `name` (case-insensitive).
    pub fn drum(&self, name: &str) -> Option<&DrumObject> {
        self.drums.iter().find(|d| d.name.eq_ignore_ascii_case(name))
    }
}

/// Where hands and sticks are for a pose: the shoulders on the chest and the stick in the
/// hand, from the built-in skeleton's proportions.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Grip {
    /// Each shoulder joint from the pelvis, in the torso's frame, `[left, right]`.
    pub shoulders: [Vec3; 2],
    /// The farthest a hand is sent from its shoulder.
    pub reach: f32,
    /// From the grip to the tip of a drumstick, metres.
    pub stick_length: f32,
    /// A held object's orientation in the torso's frame (+Z along the stick), `[left, right]`.
    pub held: [Quat; 2],
}

impl Grip {
    /// The grip of the built-in skeleton for a body of `dims` holding sticks `stick_length` metres long.
    pub fn new(dims: &BodyDims, stick_length: f32) -> Self {
        let skeleton = Skeleton::built_in(*dims);
        let rest = |j: JointId| skeleton.joints[j.index()].rest_offset;
        let chest = rest(JointId::Spine) + rest(JointId::Chest);
        let shoulders = Side::BOTH.map(|side| chest + rest(JointId::arm(side)[0]));
        let held = Side::BOTH.map(|side| Quat::from_rotation_arc(Vec3::Z, Self::stick_direction(side)));
        Self { shoulders, reach: ARM_REACH * (skeleton.upper_arm + skeleton.forearm), stick_length, held }
    }

    /// Which way a drumstick in the hand of `side` points in the torso's frame: forward,
    /// down and a little inwards.
    fn stick_direction(side: Side) -> Vec3 {
        Vec3::new(-side.sign() * 0.15, -0.55, 1.0).normalize()
    }

    /// The shoulder joint of `side` in stage space.
    pub fn shoulder(&self, c: &Controls, side: Side) -> Vec3 {
        c.upper_body.position + c.upper_body.rotation() * self.shoulders[side.index()]
    }

    /// The hand (wrist) of `side` in stage space.
    pub fn hand(&self, c: &Controls, side: Side) -> Vec3 {
        self.shoulder(c, side) + c.upper_body.rotation() * c.arm(side).hand
    }

    /// A drumstick in the hand of `side`, grip to tip, in the torso's frame.
    pub fn stick(&self, side: Side) -> Vec3 {
        Self::stick_direction(side) * self.stick_length
    }

    /// The tip of the drumstick in the hand of `side`, stage space.
    pub fn stick_tip(&self, c: &Controls, side: Side) -> Vec3 {
        self.hand(c, side) + c.upper_body.rotation() * self.stick(side)
    }

    /// The orientation of an object held in the hand of `side`: its +Z along the stick.
    pub fn held_rotation(&self, c: &Controls, side: Side) -> Quat {
        c.upper_body.rotation() * self.held[side.index()]
    }

    /// How far the body must rise (negative: lower) for the hand of `side` to put its stick
    /// tip on `point`, and whether it can at all (a point too far away horizontally cannot
    /// be reached by rising).
    pub fn rise_to_reach(&self, c: &Controls, side: Side, point: Vec3) -> (f32, bool) {
        let hand = point - c.upper_body.rotation() * self.stick(side);
        let d = hand - self.shoulder(c, side);
        let (h2, v) = (d.x * d.x + d.z * d.z, d.y);
        let r2 = self.reach * self.reach;
        if h2 + v * v <= r2 {
            return (0.0, true);
        }
        if h2 >= r2 {
            return (0.0, false);
        }
        (v - v.signum() * (r2 - h2).sqrt(), true)
    }

    /// The hand target (relative to the shoulder, in the torso's frame, as an arm control
    /// takes it) putting the stick tip of `side` on `point`, pulled in to the arm's reach.
    pub fn aim(&self, c: &Controls, side: Side, point: Vec3) -> Vec3 {
        let rot = c.upper_body.rotation();
        let hand = point - rot * self.stick(side);
        let local = rot.inverse() * (hand - self.shoulder(c, side));
        local.clamp_length_max(self.reach)
    }
}

/// A flight laid down: the object leaves the hand of `side` at `release` and is caught at
/// `catch` (stage space, where the hand is at those moments).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ThrownFlight {
    /// When it flies (song seconds), how high and how many turns it spins.
    pub flight: Flight,
    /// The hand that throws and catches it.
    pub side: Side,
    /// Where the hand is at release, stage space in metres.
    pub release: Vec3,
    /// Where the hand is at the catch, stage space in metres.
    pub catch: Vec3,
    /// The object's orientation as it leaves the hand, stage space.
    pub release_rotation: Quat,
    /// The axis it spins about (the dancer's left at release: end over end).
    pub spin_axis: Vec3,
}

/// What an object is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ObjectKind {
    /// A drum, standing still.
    Drum {
        /// The centre of the drum head, stage space in metres.
        top: Vec3,
        /// The drum head's radius, metres.
        radius: f32,
    },
    /// In a hand (`side` at the start) except while thrown.
    Held {
        /// The hand holding it at the start.
        side: Side,
    },
}

/// One scene object and its flights, in time order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectTrack {
    /// The object's scene name.
    pub name: String,
    /// A drum or a held object.
    pub kind: ObjectKind,
    /// Its throws, sorted by start time; empty for a drum.
    pub flights: Vec<ThrownFlight>,
}

/// An object's pose at one moment, stage space.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectPose {
    /// Where the object is, metres: a drum's head centre, the hand (wrist) holding it, or along its flight.
    pub position: Vec3,
    /// Its orientation; a held object's +Z points along the stick.
    pub rotation: Quat,
    /// The object is thrown and in the air.
    pub in_flight: bool,
}

/// Every scene object of a compiled groove.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneMotion {
    /// Where hands and sticks are, to put held objects in the hands.
    pub grip: Grip,
    /// The drums first, then the held objects (including those a THROW added).
    pub objects: Vec<ObjectTrack>,
}

impl SceneMotion {
    /// The scene's objects before any move: drums where they stand, held objects in hand.
    pub fn new(scene: &SceneObjects, dims: &BodyDims) -> Self {
        let drums = scene.drums.iter().map(|d| ObjectTrack {
            name: d.name.clone(),
            kind: ObjectKind::Drum { top: d.top, radius: d.radius },
            flights: Vec::new(),
        });
        let held = scene.held.iter().map(|h| ObjectTrack {
            name: h.name.clone(),
            kind: ObjectKind::Held { side: h.side },
            flights: Vec::new(),
        });
        Self { grip: Grip::new(dims, scene.stick_length), objects: drums.chain(held).collect() }
    }

    /// The index of the object named `name` (case-insensitive).
    pub fn find(&self, name: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.name.eq_ignore_ascii_case(name))
    }

    /// The held object named `name`, added to the hand of `side` if the scene lacks it.
    pub fn held_index(&mut self, name: &str, side: Side) -> Option<usize> {
        match self.find(name) {
            Some(i) => matches!(self.objects[i].kind, ObjectKind::Held { .. }).then_some(i),
            None => {
                let kind = ObjectKind::Held { side };
                self.objects.push(ObjectTrack { name: name.to_string(), kind, flights: Vec::new() });
                Some(self.objects.len() - 1)
            }
        }
    }

    /// The pose of object `index` at `t` for a dancer whose controls at `t` are `c`.
    pub fn pose(&self, index: usize, t: f64, c: &Controls) -> ObjectPose {
        let object = &self.objects[index];
        let side = match object.kind {
            ObjectKind::Drum { top, .. } => {
                return ObjectPose { position: top, rotation: Quat::IDENTITY, in_flight: false };
            }
            ObjectKind::Held { side } => side,
        };
        let started = object.flights.partition_point(|f| f.flight.start <= t);
        let Some(last) = started.checked_sub(1).map(|i| &object.flights[i]) else {
            return self.in_hand(c, side);
        };
        if t >= last.flight.end {
            return self.in_hand(c, last.side);
        }
        let f = &last.flight;
        let position = last.release.lerp(last.catch, f.progress(t)) + Vec3::Y * f.height_at(t);
        let rotation = Quat::from_axis_angle(last.spin_axis, f.spin_at(t)) * last.release_rotation;
        ObjectPose { position, rotation, in_flight: true }
    }

    fn in_hand(&self, c: &Controls, side: Side) -> ObjectPose {
        ObjectPose { position: self.grip.hand(c, side), rotation: self.grip.held_rotation(c, side), in_flight: false }
    }

    /// Every object's pose at `t` (in [`SceneMotion::objects`] order) into `out`.
    pub fn sample_into(&self, t: f64, c: &Controls, out: &mut Vec<ObjectPose>) {
        out.clear();
        out.extend((0..self.objects.len()).map(|i| self.pose(i, t, c)));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Rig;

    #[test]
    fn hand_matches_the_rig_wrist_and_the_standard_drum_is_in_reach() {
        let dims = BodyDims::default();
        let grip = Grip::new(&dims, 0.4);
        let rig = Rig::default();
        let mut c = Controls::standing(&dims, 0.0);
        c.upper_body.yaw = 0.4;
        c.upper_body.pitch = 0.2;
        c.left_arm.hand = Vec3::new(0.1, -0.3, 0.3);
        let pose = rig.solve(&c);
        for side in Side::BOTH {
            let wrist = pose.world(JointId::arm(side)[2]).translation;
            assert!(wrist.distance(grip.hand(&c, side)) < 1e-3, "{side:?}");
        }
        let scene = SceneObjects::standard(&dims, Vec3::ZERO, 0.0);
        let c = Controls::standing(&dims, 0.0);
        let drum = scene.drum("DRUM").unwrap();
        for side in Side::BOTH {
            assert_eq!(grip.rise_to_reach(&c, side, drum.hit_point(side, Vec3::X)), (0.0, true));
        }
        let high = drum.top + Vec3::Y * 1.0;
        let (rise, ok) = grip.rise_to_reach(&c, Side::Left, high);
        assert!(ok && rise > 0.0);
        let far = drum.top + Vec3::Z * 3.0;
        assert!(!grip.rise_to_reach(&c, Side::Left, far).1);
    }
}
