//! Primitive evaluation: each control's motion over time as a sorted track of
//! parametric segments (from/to keys plus the thesis curves). Sampling a track is a
//! lookup (a binary search, or a step from a [`TrackCursor`]) and one curve evaluation;
//! it never allocates.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::controls::{FootControl, yaw_only};
use super::curve::{Progress, hop, jump, mix, sine_arc};

/// One parametric segment of a control's motion.
pub trait Motion {
    /// What the segment moves: a control's pose, an offset, a scalar.
    type Value: Copy;
    /// Start time, seconds.
    fn start(&self) -> f64;
    /// End time, seconds (≥ start).
    fn end(&self) -> f64;
    /// The value at `t` inside `start..end`.
    fn at(&self, t: f64) -> Self::Value;
    /// The value the segment leaves the control at.
    fn last(&self) -> Self::Value;
}

/// Normalised time of `t` in `start..end`, clamped to `0..=1`.
pub fn unit_time(t: f64, start: f64, end: f64) -> f32 {
    if end > start { ((t - start) / (end - start)).clamp(0.0, 1.0) as f32 } else { 1.0 }
}

/// How many motions a cursor steps over before it searches instead.
const CURSOR_STEPS: usize = 4;

/// A place in a [`Track`], kept from one sample to the next so that sampling a moment
/// near the last one starts there instead of searching the whole track. Any cursor gives
/// the right value; one left near `t` gives it sooner.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct TrackCursor(usize);

/// A control's motions sorted by start time. Before the first one the control holds
/// `initial`; after a motion ends it holds that motion's last value until the next
/// starts. A motion that starts while the previous one still runs takes over from there
/// (it should start from [`Track::value`] at its start for the control not to jump).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Track<M: Motion> {
    /// The value the control holds before the first motion starts.
    pub initial: M::Value,
    /// The motions, sorted by start time (see [`Track::push`]).
    pub motions: Vec<M>,
}

impl<M: Motion> Track<M> {
    /// A track holding `initial` with no motions.
    pub fn new(initial: M::Value) -> Self {
        Self { initial, motions: Vec::new() }
    }

    /// The control's value at `t`.
    pub fn value(&self, t: f64) -> M::Value {
        self.value_before(t, self.motions.partition_point(|m| m.start() <= t))
    }

    /// The control's value at `t`, searching from where `cursor` was left and leaving it
    /// at `t`: O(1) when `t` moved on by a frame since the cursor's last use.
    pub fn value_with(&self, t: f64, cursor: &mut TrackCursor) -> M::Value {
        cursor.0 = self.next_from(t, cursor.0);
        self.value_before(t, cursor.0)
    }

    /// The value at `t` given `next`, the index of the first motion starting after `t`.
    fn value_before(&self, t: f64, next: usize) -> M::Value {
        match next.checked_sub(1).map(|i| &self.motions[i]) {
            None => self.initial,
            Some(m) if t < m.end() => m.at(t),
            Some(m) => m.last(),
        }
    }

    /// The index of the first motion starting after `t`: a few steps on from `hint`, or
    /// a binary search on the side of it where `t` lies.
    fn next_from(&self, t: f64, hint: usize) -> usize {
        let motions = &self.motions;
        let mut i = hint.min(motions.len());
        if i > 0 && motions[i - 1].start() > t {
            return motions[..i].partition_point(|m| m.start() <= t);
        }
        for _ in 0..CURSOR_STEPS {
            if i == motions.len() || motions[i].start() > t {
                return i;
            }
            i += 1;
        }
        i + motions[i..].partition_point(|m| m.start() <= t)
    }

    /// The value after every motion so far.
    pub fn final_value(&self) -> M::Value {
        self.motions.last().map_or(self.initial, Motion::last)
    }

    /// When the latest motion ends (−∞ when there is none).
    pub fn busy_until(&self) -> f64 {
        self.motions.last().map_or(f64::NEG_INFINITY, Motion::end)
    }

    /// Appends a motion; motions must come in start order (an earlier start is moved up
    /// to the last start so the track stays sorted).
    pub fn push(&mut self, mut motion: M)
    where
        M: Retime,
    {
        if let Some(last) = self.motions.last()
            && motion.start() < last.start()
        {
            motion.retime(last.start());
        }
        self.motions.push(motion);
    }
}

/// Motions whose start can be moved (used to keep tracks sorted).
pub trait Retime {
    /// Moves the start to `start` (seconds), moving the end up to it if it was earlier.
    fn retime(&mut self, start: f64);
}

/// A foot control plus where the foot "belongs" on the floor (its base: the planted spot
/// the body balances over; unchanged while a leg is only lifted).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct FootKey {
    /// The foot control's pose.
    pub control: FootControl,
    /// The foot's base on the floor, stage space, metres.
    pub base: Vec3,
}

/// A rotation of a whole motion about a vertical axis through `pivot` (Turn).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Orbit {
    /// A point on the vertical axis, stage space, metres.
    pub pivot: Vec3,
    /// Total angle about +Y, radians.
    pub angle: f32,
}

/// A foot moving from one key to another: the horizontal position, yaw, heel pitch, knee
/// pole and base follow `path`, the height follows `rise`; `lift` (a sine arc, eq. 4.3)
/// raises the foot on the way inside `lift_window`; an `orbit` turns everything about a
/// pivot as it goes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootMotion {
    /// Start time, seconds.
    pub start: f64,
    /// End time, seconds.
    pub end: f64,
    /// The key at `start`.
    pub from: FootKey,
    /// The key at `end`, held after it.
    pub to: FootKey,
    /// Progress of everything but the height: horizontal position, yaw, heel pitch, knee pole, base.
    pub path: Progress,
    /// Progress of the height (the same as `path` unless set with [`FootMotion::rising`]).
    pub rise: Progress,
    /// Peak of the sine arc added to the height, metres (0: no lift).
    pub lift: f32,
    /// The part of the move's normalised time 0..=1 the lift spans, `(start, end)`.
    pub lift_window: (f32, f32),
    /// A turn of the whole motion about a vertical axis; `None`: no turn.
    pub orbit: Option<Orbit>,
}

impl FootMotion {
    /// A move from `from` to `to` along `path` (height included) with no lift and no orbit.
    pub fn new(start: f64, end: f64, from: FootKey, to: FootKey, path: Progress) -> Self {
        Self { start, end, from, to, path, rise: path, lift: 0.0, lift_window: (0.0, 1.0), orbit: None }
    }

    /// The same move with the height following `rise` instead of the path.
    pub fn rising(self, rise: Progress) -> Self {
        Self { rise, ..self }
    }

    /// The same move raised by a sine arc of `height` inside `window`.
    pub fn lifted(self, height: f32, window: (f32, f32)) -> Self {
        Self { lift: height, lift_window: window, ..self }
    }

    /// The same move turned about `pivot` by `angle` as it goes.
    pub fn orbiting(self, pivot: Vec3, angle: f32) -> Self {
        Self { orbit: Some(Orbit { pivot, angle }), ..self }
    }

    fn eval(&self, u: f32) -> FootKey {
        let p = self.path.at(u);
        let (a, b) = (&self.from.control, &self.to.control);
        let mut position = a.position.lerp(b.position, p);
        let rise = if self.rise == self.path { p } else { self.rise.at(u) };
        position.y = mix(a.position.y, b.position.y, rise);
        let mut yaw = mix(a.yaw, b.yaw, p);
        let mut base = self.from.base.lerp(self.to.base, p);
        let (w0, w1) = self.lift_window;
        if self.lift != 0.0 && w1 > w0 {
            position.y += self.lift * sine_arc((u - w0) / (w1 - w0));
        }
        if let Some(orbit) = self.orbit
            && orbit.angle != 0.0
        {
            let q = yaw_only(orbit.angle * p);
            position = orbit.pivot + q * (position - orbit.pivot);
            base = orbit.pivot + q * (base - orbit.pivot);
            yaw += orbit.angle * p;
        }
        let control =
            FootControl { position, yaw, pitch: mix(a.pitch, b.pitch, p), knee_out: mix(a.knee_out, b.knee_out, p) };
        FootKey { control, base }
    }
}

impl Motion for FootMotion {
    type Value = FootKey;
    fn start(&self) -> f64 {
        self.start
    }
    fn end(&self) -> f64 {
        self.end
    }
    fn at(&self, t: f64) -> FootKey {
        self.eval(unit_time(t, self.start, self.end))
    }
    fn last(&self) -> FootKey {
        self.eval(1.0)
    }
}

impl Retime for FootMotion {
    fn retime(&mut self, start: f64) {
        self.start = start;
        self.end = self.end.max(start);
    }
}

/// A jump of the whole body (Celtic Hop, ShortHop, HopForward; hip-hop Jump). The value is
/// `(body, feet)`: the pelvis offset (the knee dips) and the offset of every foot (only the
/// flight). Both are 0 outside the jump.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JumpMotion {
    /// Start time, seconds.
    pub start: f64,
    /// End time, seconds: the jump's slot is `start..end`.
    pub end: f64,
    /// Apex of the flight, metres.
    pub height: f32,
    /// Depth of the knee dips, metres.
    pub dip: f32,
    /// Where in the slot the dips and the flight fall.
    pub shape: JumpShape,
}

/// Where in its slot a jump flies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum JumpShape {
    /// The thesis's π..4π sine ([`jump`]): dip, flight, dip, a third each.
    Thesis,
    /// Dip, then the flight, landing on the slot's end ([`hop`]).
    LandsOnTheBeat,
}

impl Motion for JumpMotion {
    type Value = (f32, f32);
    fn start(&self) -> f64 {
        self.start
    }
    fn end(&self) -> f64 {
        self.end
    }
    fn at(&self, t: f64) -> (f32, f32) {
        let u = unit_time(t, self.start, self.end);
        match self.shape {
            JumpShape::Thesis => jump(u, self.height, self.dip),
            JumpShape::LandsOnTheBeat => hop(u, self.height, self.dip),
        }
    }
    fn last(&self) -> (f32, f32) {
        (0.0, 0.0)
    }
}

impl Retime for JumpMotion {
    fn retime(&mut self, start: f64) {
        self.start = start;
        self.end = self.end.max(start);
    }
}

/// A scalar (facing, torso twist, lean…) eased from one value to another.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScalarMotion {
    /// Start time, seconds.
    pub start: f64,
    /// End time, seconds.
    pub end: f64,
    /// The value at `start` (radians for an angle, metres for a length).
    pub from: f32,
    /// The value at `end`, held after it.
    pub to: f32,
    /// How the value runs from `from` to `to`.
    pub path: Progress,
}

impl Motion for ScalarMotion {
    type Value = f32;
    fn start(&self) -> f64 {
        self.start
    }
    fn end(&self) -> f64 {
        self.end
    }
    fn at(&self, t: f64) -> f32 {
        mix(self.from, self.to, self.path.at(unit_time(t, self.start, self.end)))
    }
    fn last(&self) -> f32 {
        self.to
    }
}

impl Retime for ScalarMotion {
    fn retime(&mut self, start: f64) {
        self.start = start;
        self.end = self.end.max(start);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(x: f32) -> FootKey {
        FootKey { control: FootControl { position: Vec3::new(x, 0.0, 0.0), ..Default::default() }, base: Vec3::X * x }
    }

    #[test]
    fn track_holds_between_motions_and_takes_over_mid_motion() {
        let mut track = Track::new(key(0.0));
        track.push(FootMotion::new(1.0, 2.0, key(0.0), key(1.0), Progress::EASE).lifted(0.1, (0.0, 1.0)));
        assert_eq!(track.value(0.5), key(0.0));
        let mid = track.value(1.5);
        assert!((mid.control.position - Vec3::new(0.5, 0.1, 0.0)).length() < 1e-5);
        assert!((track.value(3.0).control.position - Vec3::X).length() < 1e-5);
        // A motion starting at 1.5 from the current value continues without a jump.
        let from = track.value(1.5);
        track.push(FootMotion::new(1.5, 2.5, from, key(-1.0), Progress::EASE));
        assert!((track.value(1.5).control.position - mid.control.position).length() < 1e-6);
        assert_eq!(track.busy_until(), 2.5);
        assert_eq!(track.final_value().control.position, Vec3::NEG_X);
    }

    #[test]
    fn cursors_give_the_values_a_search_gives_from_anywhere() {
        let mut track = Track::new(0.0);
        for k in 0..40 {
            let start = k as f64 * 0.5;
            // Some motions share a start; some overlap the next.
            let start = if k % 7 == 3 { start - 0.5 } else { start };
            track.push(ScalarMotion {
                start,
                end: start + 0.7,
                from: k as f32,
                to: k as f32 + 1.0,
                path: Progress::EASE,
            });
        }
        let mut cursor = TrackCursor::default();
        // Forward a frame at a time, then jumps back and forward, then past the end.
        let times = (0..1300).map(|f| f as f64 / 60.0 - 0.2).chain([3.0, 0.1, 19.0, 2.5, 2.5, 40.0, -1.0]);
        for t in times {
            assert_eq!(track.value_with(t, &mut cursor), track.value(t), "at {t}");
        }
        let mut far = TrackCursor(1000);
        assert_eq!(track.value_with(4.2, &mut far), track.value(4.2));
    }

    #[test]
    fn orbit_turns_position_base_and_yaw() {
        let m = FootMotion::new(0.0, 1.0, key(1.0), key(1.0), Progress::EASE)
            .orbiting(Vec3::ZERO, std::f32::consts::FRAC_PI_2);
        let end = m.last();
        assert!((end.control.position - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-5);
        assert!((end.base - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-5);
        assert!((end.control.yaw - std::f32::consts::FRAC_PI_2).abs() < 1e-6);
    }

    #[test]
    fn jump_is_zero_outside_and_scalars_ease() {
        let mut hops = Track::new((0.0, 0.0));
        hops.push(JumpMotion { start: 1.0, end: 2.0, height: 0.3, dip: 0.05, shape: JumpShape::Thesis });
        assert_eq!(hops.value(0.9), (0.0, 0.0));
        assert!((hops.value(1.5).1 - 0.3).abs() < 1e-5);
        assert_eq!(hops.value(2.0), (0.0, 0.0));
        // A Celtic hop dips through the first half and is in the air until the slot's end.
        let mut celtic = Track::new((0.0, 0.0));
        celtic.push(JumpMotion { start: 1.0, end: 2.0, height: 0.3, dip: 0.05, shape: JumpShape::LandsOnTheBeat });
        assert!((celtic.value(1.25).0 + 0.05).abs() < 1e-5 && celtic.value(1.25).1 == 0.0);
        assert!((celtic.value(1.75).1 - 0.3).abs() < 1e-5);
        assert!(celtic.value(1.99).1 > 0.0 && celtic.value(1.99).1 < 0.03);
        let s = ScalarMotion { start: 0.0, end: 2.0, from: 1.0, to: 3.0, path: Progress::EASE };
        assert!((s.at(1.0) - 2.0).abs() < 1e-5);
        assert_eq!(unit_time(5.0, 1.0, 1.0), 1.0);
    }
}
