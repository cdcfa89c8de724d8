//! Additive pose offsets on named controls: what hip-hop primitives animate. A layer is one
//! body part as a script names it; it moves one rig control by an offset from wherever the
//! rest of the timeline puts that control. With no layers, nothing changes (the Celtic
//! style uses none).

use std::ops::{Add, Mul, Sub};

use glam::{Quat, Vec3};
use serde::{Deserialize, Serialize};

use super::controls::{ControlId, Controls, Side, yaw_pitch};
use super::curve::{ease, jump, sine_arc};
use super::dims::BodyDims;
use super::track::{Motion, Retime, Track, TrackCursor, unit_time};

/// A control's displacement. Translations are in the control's own frame: the dancer's
/// (x left, y up, z forward) for the locator and the upper body, the foot's (z along the
/// toes) for a foot, the chest's for a hand. Angles are radians: `pitch` about x (forward
/// and down is positive for the torso, head and ears and for a foot's heel raise; for an
/// arm it swings the hand forward and up about the shoulder), `yaw` about y (to the left),
/// `roll` about z (the top to the dancer's right). A control takes the parts it has (the
/// head and ears have no position, a hand no orientation: its angles turn the hand about
/// the shoulder).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoseOffset {
    /// Displacement in the control's own frame, metres.
    pub translation: Vec3,
    /// Radians about x (see above for the sign on each control).
    pub pitch: f32,
    /// Radians about y, positive to the left.
    pub yaw: f32,
    /// Radians about z, positive tips the top to the dancer's right; on a foot it turns the knee out.
    pub roll: f32,
}

impl PoseOffset {
    /// No displacement and no rotation: adding it changes nothing.
    pub const ZERO: Self = Self { translation: Vec3::ZERO, pitch: 0.0, yaw: 0.0, roll: 0.0 };

    /// A pure translation.
    pub fn moved(translation: Vec3) -> Self {
        Self { translation, ..Self::ZERO }
    }

    /// A pure rotation.
    pub fn turned(pitch: f32, yaw: f32, roll: f32) -> Self {
        Self { translation: Vec3::ZERO, pitch, yaw, roll }
    }

    /// The largest component, metres or radians (how far two offsets are apart).
    pub fn max_abs(&self) -> f32 {
        self.translation.abs().max_element().max(self.pitch.abs()).max(self.yaw.abs()).max(self.roll.abs())
    }
}

impl Add for PoseOffset {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self {
            translation: self.translation + o.translation,
            pitch: self.pitch + o.pitch,
            yaw: self.yaw + o.yaw,
            roll: self.roll + o.roll,
        }
    }
}

impl Sub for PoseOffset {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        self + o * -1.0
    }
}

impl Mul<f32> for PoseOffset {
    type Output = Self;
    fn mul(self, k: f32) -> Self {
        Self { translation: self.translation * k, pitch: self.pitch * k, yaw: self.yaw * k, roll: self.roll * k }
    }
}

/// How an offset motion travels from `from` to `to`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Path {
    /// Ease-in-ease-out (eq. 4.1–4.2).
    Ease,
    /// Straight-line interpolation (the thesis's look-ahead between moves).
    Linear,
}

/// A detour added on the way, scaled by the motion's `bump` offset.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Bump {
    /// No detour: `bump` is ignored.
    None,
    /// Half a sine period (eq. 4.3, `c = π / total`): 0 → 1 → 0.
    Arc,
    /// The Jump curve, eq. 4.3 from π to 4π (thesis fig. 4.4, 4.6): a knee dip of `dip`
    /// (a fraction of the bump), the flight, a dip on landing.
    Jump {
        /// Depth of each knee dip as a fraction of the bump (the dips go the other way).
        dip: f32,
    },
}

/// One segment of a layer's motion: `from → to` along `path`, plus `bump · shape(u)`, plus
/// `blend · (1 − ease(u))` which fades out a difference between where the control was and
/// where the segment starts (so a move that follows another with no free frames does not
/// jump).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OffsetMotion {
    /// Start time, seconds.
    pub start: f64,
    /// End time, seconds.
    pub end: f64,
    /// The offset at `start` (before `blend` and the bump).
    pub from: PoseOffset,
    /// The offset at `end`, held after it.
    pub to: PoseOffset,
    /// How the offset travels from `from` to `to`.
    pub path: Path,
    /// The detour at its peak (where `shape` is 1); zero for none.
    pub bump: PoseOffset,
    /// The curve `bump` is scaled by over the segment; 0 at both ends.
    pub shape: Bump,
    /// A difference added in full at `start` and eased out to zero by `end`; zero for none.
    pub blend: PoseOffset,
}

impl OffsetMotion {
    /// An eased move from `from` to `to`.
    pub fn ease(start: f64, end: f64, from: PoseOffset, to: PoseOffset) -> Self {
        Self {
            start,
            end,
            from,
            to,
            path: Path::Ease,
            bump: PoseOffset::ZERO,
            shape: Bump::None,
            blend: PoseOffset::ZERO,
        }
    }

    /// A straight-line move from `from` to `to`.
    pub fn linear(start: f64, end: f64, from: PoseOffset, to: PoseOffset) -> Self {
        Self { path: Path::Linear, ..Self::ease(start, end, from, to) }
    }

    /// The same motion with a detour of `bump` shaped by `shape`.
    pub fn with_bump(self, bump: PoseOffset, shape: Bump) -> Self {
        Self { bump, shape, ..self }
    }

    /// The offset at normalised time `u`.
    pub fn eval(&self, u: f32) -> PoseOffset {
        // Every bump and the blend are 0 at the end: a finished motion holds `to` (the
        // common case when sampling: most parts rest most of the time).
        if u >= 1.0 {
            return self.to;
        }
        let p = match self.path {
            Path::Ease => ease(u),
            Path::Linear => u.clamp(0.0, 1.0),
        };
        let b = match self.shape {
            Bump::None => 0.0,
            Bump::Arc => sine_arc(u),
            Bump::Jump { dip } => jump(u, 1.0, dip).0,
        };
        let mut value = self.from + (self.to - self.from) * p;
        if b != 0.0 {
            value = value + self.bump * b;
        }
        if self.blend != PoseOffset::ZERO {
            value = value + self.blend * (1.0 - ease(u));
        }
        value
    }
}

impl Motion for OffsetMotion {
    type Value = PoseOffset;
    fn start(&self) -> f64 {
        self.start
    }
    fn end(&self) -> f64 {
        self.end
    }
    fn at(&self, t: f64) -> PoseOffset {
        self.eval(unit_time(t, self.start, self.end))
    }
    fn last(&self) -> PoseOffset {
        self.eval(1.0)
    }
}

impl Retime for OffsetMotion {
    fn retime(&mut self, start: f64) {
        self.start = start;
        self.end = self.end.max(start);
    }
}

/// One body part as a script names it, moving one control.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OffsetLayer {
    /// The script's name for it (`LeftFootCtrl`, `LeftGround`…).
    pub name: String,
    /// The control the layer moves.
    pub control: ControlId,
    /// The layer's offset over time (zero at rest).
    pub track: Track<OffsetMotion>,
}

/// Every offset layer of a dancer; layers on the same control add up.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OffsetTracks {
    /// The layers in the order they were created (the order [`OffsetTracks::offsets_at`] takes cursors in).
    pub layers: Vec<OffsetLayer>,
}

impl OffsetTracks {
    /// The layer named `name` (case-insensitive) on `control`, created at rest if new.
    pub fn layer_mut(&mut self, name: &str, control: ControlId) -> &mut OffsetLayer {
        let found = self.layers.iter().position(|l| l.control == control && l.name.eq_ignore_ascii_case(name));
        let i = found.unwrap_or_else(|| {
            let track = Track::new(PoseOffset::ZERO);
            self.layers.push(OffsetLayer { name: name.to_string(), control, track });
            self.layers.len() - 1
        });
        &mut self.layers[i]
    }

    /// The summed offset of every control at `t`, indexed like [`ControlId::ALL`]. Layer
    /// `k` is sampled with `cursors[k]` (searched where there is none).
    pub fn offsets_at(&self, t: f64, cursors: &mut [TrackCursor]) -> [PoseOffset; 9] {
        let mut sum = [PoseOffset::ZERO; 9];
        let mut cursors = cursors.iter_mut();
        for layer in &self.layers {
            let i = control_index(layer.control);
            let value = match cursors.next() {
                Some(cursor) => layer.track.value_with(t, cursor),
                None => layer.track.value(t),
            };
            sum[i] = sum[i] + value;
        }
        sum
    }

    /// Adds every layer's offset at `t` to `controls` (which hold the pose without them),
    /// sampling with `cursors` as [`OffsetTracks::offsets_at`] does. A body raised higher
    /// than the legs reach rises onto the balls of the feet.
    pub fn apply(&self, t: f64, controls: &mut Controls, dims: &BodyDims, cursors: &mut [TrackCursor]) {
        if self.layers.is_empty() {
            return;
        }
        let o = self.offsets_at(t, cursors);
        let (locator, body) = (o[control_index(ControlId::Locator)], o[control_index(ControlId::UpperBody)]);
        let facing = Quat::from_rotation_y(controls.locator.yaw);
        controls.locator.position += facing * locator.translation;
        controls.locator.yaw += locator.yaw;
        let ub = &mut controls.upper_body;
        ub.position += facing * (locator.translation + body.translation);
        ub.yaw += locator.yaw + body.yaw;
        ub.pitch += locator.pitch + body.pitch;
        for side in Side::BOTH {
            let f = o[control_index(ControlId::leg(side))];
            let foot = controls.foot_mut(side);
            foot.position += Quat::from_rotation_y(foot.yaw) * (f.translation + onto_heel(f.pitch, dims));
            foot.yaw += f.yaw;
            foot.pitch += f.pitch;
            foot.knee_out += f.roll;
            let a = o[control_index(arm(side))];
            let hand = &mut match side {
                Side::Left => &mut controls.left_arm,
                Side::Right => &mut controls.right_arm,
            }
            .hand;
            *hand = swing(a) * *hand + a.translation;
        }
        let h = o[control_index(ControlId::Head)];
        controls.head.pitch += h.pitch;
        controls.head.yaw += h.yaw;
        controls.head.roll += h.roll;
        for (ear, id) in [(&mut controls.left_ear, ControlId::LeftEar), (&mut controls.right_ear, ControlId::RightEar)]
        {
            let e = o[control_index(id)];
            ear.pitch += e.pitch;
            ear.roll += e.roll + e.yaw;
        }
        if (locator.translation + body.translation).y > 0.0 {
            rise_onto_toes(controls, dims);
        }
    }
}

/// Where a foot's ball goes, in the foot's frame, when the foot is tipped by `pitch`: a foot
/// tipped toes up (`pitch < 0`) rocks back onto its heel, which stays where it is, at every
/// angle on the way (a heel raise, `pitch > 0`, turns about the ball, which stays put).
fn onto_heel(pitch: f32, dims: &BodyDims) -> Vec3 {
    if pitch >= 0.0 {
        return Vec3::ZERO;
    }
    let heel_to_ball = dims.heel_back + dims.ball_forward;
    let (sin, cos) = (-pitch).sin_cos();
    Vec3::new(0.0, heel_to_ball * sin, -heel_to_ball * (1.0 - cos))
}

/// The arm control of a side.
fn arm(side: Side) -> ControlId {
    match side {
        Side::Left => ControlId::LeftArm,
        Side::Right => ControlId::RightArm,
    }
}

/// The rotation an arm offset turns the hand by about the shoulder: `pitch` forward and up.
pub fn swing(a: PoseOffset) -> Quat {
    if a.pitch == 0.0 && a.yaw == 0.0 && a.roll == 0.0 {
        return Quat::IDENTITY;
    }
    yaw_pitch(a.yaw, -a.pitch) * Quat::from_rotation_z(a.roll)
}

/// The index of a control in [`ControlId::ALL`].
pub fn control_index(id: ControlId) -> usize {
    match id {
        ControlId::Locator => 0,
        ControlId::UpperBody => 1,
        ControlId::LeftLeg => 2,
        ControlId::RightLeg => 3,
        ControlId::LeftArm => 4,
        ControlId::RightArm => 5,
        ControlId::Head => 6,
        ControlId::LeftEar => 7,
        ControlId::RightEar => 8,
    }
}

/// Raises the heels of feet on the floor whose ankle the raised pelvis cannot reach, so the
/// legs stay within reach instead of lifting the feet (a body rising for a drum, UpDown).
fn rise_onto_toes(controls: &mut Controls, dims: &BodyDims) {
    let pelvis = controls.upper_body.position;
    let rot = controls.upper_body.rotation();
    let reach = dims.reach();
    for side in Side::BOTH {
        let hip = pelvis + rot * Vec3::new(side.sign() * dims.hip_half_width, 0.0, 0.0);
        let foot = controls.foot_mut(side);
        if foot.position.y > 1e-4 {
            continue;
        }
        let too_far = |pitch: f32| {
            let f = super::controls::FootControl { pitch, ..*foot };
            f.ankle(dims).distance(hip) > reach
        };
        if !too_far(foot.pitch) {
            continue;
        }
        // Bisection on the heel raise: the ankle rises monotonically with it up to 1.2 rad.
        let (mut lo, mut hi) = (foot.pitch, 1.2_f32.max(foot.pitch));
        for _ in 0..24 {
            let mid = 0.5 * (lo + hi);
            if too_far(mid) { lo = mid } else { hi = mid }
        }
        foot.pitch = hi;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_index_follows_the_order_of_all() {
        for (i, c) in ControlId::ALL.into_iter().enumerate() {
            assert_eq!(control_index(c), i);
        }
    }

    #[test]
    fn no_layers_change_nothing() {
        let dims = BodyDims::default();
        let before = Controls::standing(&dims, 0.2);
        let mut after = before;
        OffsetTracks::default().apply(1.0, &mut after, &dims, &mut []);
        assert_eq!(before, after);
    }

    #[test]
    fn layers_on_one_control_add_and_hold_after_their_motion() {
        let mut tracks = OffsetTracks::default();
        let up = PoseOffset::moved(Vec3::Y * 0.1);
        tracks.layer_mut("LeftFootCtrl", ControlId::LeftLeg).track.push(OffsetMotion::ease(
            0.0,
            1.0,
            PoseOffset::ZERO,
            up,
        ));
        let twist = PoseOffset::turned(0.0, 0.5, 0.0);
        let layer = tracks.layer_mut("LeftGround", ControlId::LeftLeg);
        layer.track.push(OffsetMotion::ease(0.0, 1.0, PoseOffset::ZERO, PoseOffset::ZERO).with_bump(twist, Bump::Arc));
        assert_eq!(tracks.layers.len(), 2);
        let o = tracks.offsets_at(0.5, &mut [])[control_index(ControlId::LeftLeg)];
        assert!((o.translation.y - 0.05).abs() < 1e-6 && (o.yaw - 0.5).abs() < 1e-6);
        let o = tracks.offsets_at(3.0, &mut [])[control_index(ControlId::LeftLeg)];
        assert!((o.translation.y - 0.1).abs() < 1e-6 && o.yaw.abs() < 1e-6);
    }

    #[test]
    fn blend_fades_out_and_jump_bump_follows_the_thesis_curve() {
        let m = OffsetMotion {
            blend: PoseOffset::turned(0.2, 0.0, 0.0),
            ..OffsetMotion::linear(0.0, 1.0, PoseOffset::ZERO, PoseOffset::ZERO)
        };
        assert!((m.eval(0.0).pitch - 0.2).abs() < 1e-6 && m.eval(1.0).pitch.abs() < 1e-6);
        let j = OffsetMotion::ease(0.0, 1.0, PoseOffset::ZERO, PoseOffset::ZERO)
            .with_bump(PoseOffset::moved(Vec3::Y * 0.3), Bump::Jump { dip: 0.2 });
        assert!((j.eval(0.5).translation.y - 0.3).abs() < 1e-5);
        assert!((j.eval(1.0 / 6.0).translation.y + 0.06).abs() < 1e-5);
    }

    #[test]
    fn raised_body_rises_onto_the_toes() {
        let dims = BodyDims::default();
        let mut c = Controls::standing(&dims, 0.0);
        let mut tracks = OffsetTracks::default();
        let up = PoseOffset::moved(Vec3::Y * 0.06);
        tracks.layer_mut("UpperBody", ControlId::UpperBody).track.push(OffsetMotion::ease(0.0, 1.0, up, up));
        tracks.apply(0.5, &mut c, &dims, &mut []);
        for side in Side::BOTH {
            let foot = c.foot(side);
            assert!(foot.pitch > 0.0 && foot.position.y == 0.0);
            let hip = c.upper_body.position + Vec3::new(side.sign() * dims.hip_half_width, 0.0, 0.0);
            assert!(foot.ankle(&dims).distance(hip) <= dims.reach() + 1e-4);
        }
    }
}
