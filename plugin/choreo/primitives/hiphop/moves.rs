//! The hip-hop primitives themselves (thesis §4.4): the minor ones as single segments, the
//! major ones as one beat interval or two (down on one beat, back on the next).

use super::gestures::{self, PartKind};
use super::{Flight, GroovePrimitive, MoveRequest, Performance, Segment};
use crate::motion::offset::{Bump, OffsetMotion, PoseOffset};

/// Where ThrowObject lets go and catches, as fractions of its interval: LimbUp before, the
/// flight between, LimbDown after.
const THROW_RELEASE: f64 = 0.2;
const THROW_CATCH: f64 = 0.8;
/// Where TowardsDrum turns from rising above the drum to the stroke down onto it.
const DRUM_STROKE: f64 = 0.6;

/// The minor primitives: pieces of the major ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Minor {
    /// Drum, second beat: back from the drum to rest.
    AwayDrum,
    /// HeadBob, first beat: a small nod down.
    DownHead,
    /// ThrowObject, the catch: the hand gives downwards and comes back to rest.
    LimbDown,
    /// ThrowObject, the toss: the hand dips, then swings up to the release point.
    LimbUp,
    /// Tap, second beat: back down flat.
    TapDown,
    /// Tap, first beat: rotated up (a foot onto its heel).
    TapUp,
    /// The object's flight; the hand waits at the release point.
    ThrowFlight,
    /// Drum, first beat: the stick in the hand onto the drum.
    TowardsDrum,
    /// HeadBob, second beat: back up from the nod.
    UpHead,
}

impl Minor {
    /// Every minor primitive, in alphabetical order.
    pub const ALL: [Minor; 9] = [
        Minor::AwayDrum,
        Minor::DownHead,
        Minor::LimbDown,
        Minor::LimbUp,
        Minor::TapDown,
        Minor::TapUp,
        Minor::ThrowFlight,
        Minor::TowardsDrum,
        Minor::UpHead,
    ];

    /// The canonical name in the style catalog.
    pub fn name(self) -> &'static str {
        match self {
            Minor::AwayDrum => "AWAYDRUM",
            Minor::DownHead => "DOWNHEAD",
            Minor::LimbDown => "LIMBDOWN",
            Minor::LimbUp => "LIMBUP",
            Minor::TapDown => "TAPDOWN",
            Minor::TapUp => "TAPUP",
            Minor::ThrowFlight => "THROWFLIGHT",
            Minor::TowardsDrum => "TOWARDSDRUM",
            Minor::UpHead => "UPHEAD",
        }
    }

    /// The minor's motion over `t0..t1`.
    fn perform_in(self, r: &MoveRequest<'_>, t0: f64, t1: f64) -> Result<Performance, String> {
        let (s, dims, kind) = (r.scale(), r.dims, r.kind());
        let arm_only = || match kind {
            PartKind::Arm(_) => Ok(()),
            _ => Err("needs an arm (a hand holding the stick or the object)".to_string()),
        };
        let ease = |from, to| OffsetMotion::ease(t0, t1, from, to);
        let mut flight = None;
        let motion = match self {
            Minor::TowardsDrum => {
                // Up above the hit point, then the stroke down onto the drum.
                arm_only()?;
                let hit = r.drum_hit.ok_or("has no drum to aim at")?;
                let above = hit + gestures::drum_wind_up(s, dims);
                let turn = t0 + DRUM_STROKE * (t1 - t0);
                let segments =
                    [OffsetMotion::ease(t0, turn, PoseOffset::ZERO, above), OffsetMotion::ease(turn, t1, above, hit)];
                let segments = segments.map(|motion| Segment { minor: Some(self.name()), motion }).to_vec();
                return Ok(Performance { segments, body_jump: None, flight: None });
            }
            Minor::AwayDrum => {
                arm_only()?;
                let hit = r.drum_hit.ok_or("has no drum to aim at")?;
                ease(hit, PoseOffset::ZERO).with_bump(gestures::drum_wind_up(s, dims), Bump::Arc)
            }
            Minor::DownHead => ease(PoseOffset::ZERO, gestures::bow(kind, s, false)),
            Minor::UpHead => ease(gestures::bow(kind, s, false), PoseOffset::ZERO),
            Minor::TapUp => ease(PoseOffset::ZERO, gestures::tap(kind, s)),
            Minor::TapDown => ease(gestures::tap(kind, s), PoseOffset::ZERO),
            Minor::LimbUp | Minor::LimbDown | Minor::ThrowFlight => {
                arm_only()?;
                let (release, dip) = gestures::throw_release(dims);
                match self {
                    Minor::LimbUp => ease(PoseOffset::ZERO, release).with_bump(dip, Bump::Arc),
                    Minor::LimbDown => ease(release, PoseOffset::ZERO).with_bump(dip, Bump::Arc),
                    _ => {
                        let height = gestures::throw_height(s, dims);
                        // Whole turns, so the object is caught the way it left: two when loud.
                        let spins = if r.level >= 4 { 2.0 } else { 1.0 };
                        flight = Some(Flight { start: t0, end: t1, height, spins });
                        ease(release, release)
                    }
                }
            }
        };
        Ok(Performance { segments: vec![Segment { minor: Some(self.name()), motion }], body_jump: None, flight })
    }
}

impl GroovePrimitive for Minor {
    fn two_beats(&self) -> bool {
        false
    }
    fn needs_object(&self) -> bool {
        *self == Minor::ThrowFlight
    }
    fn hits_drum(&self) -> bool {
        *self == Minor::TowardsDrum
    }
    fn perform(&self, r: &MoveRequest<'_>) -> Result<Performance, String> {
        self.perform_in(r, r.start, r.end)
    }
}

/// The major primitives a `.groove` script names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Major {
    /// `BEND`, two beats: forward and down over the first beat, back up over the second.
    Bend,
    /// `DRUM: arm, drum`, two beats: TowardsDrum (the stick tip lands on the drum on the second
    /// beat), then AwayDrum. Arms only.
    Drum,
    /// `HEADBOB`, two beats: a small nod, DownHead then UpHead.
    HeadBob,
    /// `JUMP`, one beat: knee dip, flight, landing dip. On the body a whole-body jump; on
    /// another part a hop of that part.
    Jump,
    /// `LIFT`, one beat: the part raised and back down in an arc (rotational parts tip up).
    Lift,
    /// `SWAY`, one beat: from one side to the other, dipping through the middle; each sway goes
    /// the other way.
    Sway,
    /// `TAP`, two beats: TapUp (a foot rocks back onto its heel), then TapDown.
    Tap,
    /// `THROW: arm, object`, one beat: LimbUp, the object's flight, LimbDown. Arms only.
    ThrowObject,
    /// `TWIST`, one beat: turned about +Y by 30° at level 3 and back, outwards for a sided part.
    Twist,
    /// `UPDOWN`, two beats: from the low pose up over the first beat, down over the second
    /// (`UPDOWNTYPE alternate`: the second part starts high).
    UpDown,
}

impl Major {
    /// Every major primitive, in alphabetical order.
    pub const ALL: [Major; 10] = [
        Major::Bend,
        Major::Drum,
        Major::HeadBob,
        Major::Jump,
        Major::Lift,
        Major::Sway,
        Major::Tap,
        Major::ThrowObject,
        Major::Twist,
        Major::UpDown,
    ];

    /// The canonical name in the style catalog.
    pub fn name(self) -> &'static str {
        match self {
            Major::Bend => "BEND",
            Major::Drum => "DRUM",
            Major::HeadBob => "HEADBOB",
            Major::Jump => "JUMP",
            Major::Lift => "LIFT",
            Major::Sway => "SWAY",
            Major::Tap => "TAP",
            Major::ThrowObject => "THROWOBJECT",
            Major::Twist => "TWIST",
            Major::UpDown => "UPDOWN",
        }
    }
}

/// Two minors back to back: the first over `start..mid`, the second over `mid..end`.
fn pair(r: &MoveRequest<'_>, first: Minor, second: Minor) -> Result<Performance, String> {
    let mut p = first.perform_in(r, r.start, r.mid)?;
    let q = second.perform_in(r, r.mid, r.end)?;
    p.segments.extend(q.segments);
    Ok(p)
}

/// A single segment with no minor name.
fn single(motion: OffsetMotion) -> Performance {
    Performance { segments: vec![Segment { minor: None, motion }], body_jump: None, flight: None }
}

impl GroovePrimitive for Major {
    fn two_beats(&self) -> bool {
        matches!(self, Major::Bend | Major::Drum | Major::HeadBob | Major::Tap | Major::UpDown)
    }
    fn needs_object(&self) -> bool {
        matches!(self, Major::Drum | Major::ThrowObject)
    }
    fn hits_drum(&self) -> bool {
        *self == Major::Drum
    }
    fn perform(&self, r: &MoveRequest<'_>) -> Result<Performance, String> {
        let (s, dims, kind) = (r.scale(), r.dims, r.kind());
        let zero = PoseOffset::ZERO;
        let whole = |from, to| OffsetMotion::ease(r.start, r.end, from, to);
        Ok(match self {
            Major::Bend => {
                let down = gestures::bow(kind, s, true);
                let first = OffsetMotion::ease(r.start, r.mid, zero, down);
                let second = OffsetMotion::ease(r.mid, r.end, down, zero);
                let segments = [first, second].map(|motion| Segment { minor: None, motion }).to_vec();
                Performance { segments, ..Performance::default() }
            }
            Major::UpDown => {
                let (low, high) = gestures::updown(kind, s, dims);
                let (a, b) = if r.inverted { (high, low) } else { (low, high) };
                let first = OffsetMotion::ease(r.start, r.mid, a, b);
                let second = OffsetMotion::ease(r.mid, r.end, b, a);
                let segments = [first, second].map(|motion| Segment { minor: None, motion }).to_vec();
                Performance { segments, ..Performance::default() }
            }
            Major::Drum => pair(r, Minor::TowardsDrum, Minor::AwayDrum)?,
            Major::HeadBob => pair(r, Minor::DownHead, Minor::UpHead)?,
            Major::Tap => pair(r, Minor::TapUp, Minor::TapDown)?,
            Major::Jump if kind == PartKind::Body => {
                Performance { body_jump: Some(gestures::body_jump(s, dims)), ..single(whole(zero, zero)) }
            }
            Major::Jump => {
                let (peak, dip) = gestures::hop(kind, s, dims);
                single(whole(zero, zero).with_bump(peak, Bump::Jump { dip }))
            }
            Major::Lift => single(whole(zero, zero).with_bump(gestures::lift(kind, s, dims), Bump::Arc)),
            Major::Twist => single(whole(zero, zero).with_bump(gestures::twist(kind, s), Bump::Arc)),
            Major::Sway => {
                let (to, dip) = gestures::sway(kind, s, r.sway_to, dims);
                let (from, _) = gestures::sway(kind, s, -r.sway_to, dims);
                single(whole(from, to).with_bump(dip, Bump::Arc))
            }
            Major::ThrowObject => {
                let at = |f: f64| r.start + f * (r.end - r.start);
                let (release, catch) = (at(THROW_RELEASE), at(THROW_CATCH));
                let mut p = Minor::LimbUp.perform_in(r, r.start, release)?;
                let flight = Minor::ThrowFlight.perform_in(r, release, catch)?;
                let down = Minor::LimbDown.perform_in(r, catch, r.end)?;
                p.flight = flight.flight;
                p.segments.extend(flight.segments);
                p.segments.extend(down.segments);
                p
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::{BodyDims, ControlId};

    fn request(control: ControlId, dims: &BodyDims) -> MoveRequest<'_> {
        MoveRequest {
            control,
            start: 1.0,
            mid: 1.5,
            end: 2.0,
            level: 3,
            dims,
            inverted: false,
            sway_to: 1.0,
            drum_hit: None,
        }
    }

    #[test]
    fn two_beat_moves_turn_back_on_the_middle_beat() {
        let dims = BodyDims::default();
        for major in [Major::Bend, Major::HeadBob, Major::Tap] {
            let p = major.perform(&request(ControlId::Head, &dims)).unwrap();
            assert_eq!(p.segments.len(), 2, "{major:?}");
            assert_eq!(p.segments[0].motion.end, 1.5);
            assert_eq!(p.segments[0].motion.eval(1.0), p.segments[1].motion.from);
            assert_eq!(p.segments[1].motion.eval(1.0), PoseOffset::ZERO);
        }
        let names: Vec<_> =
            Major::Tap.perform(&request(ControlId::LeftLeg, &dims)).unwrap().segments.iter().map(|s| s.minor).collect();
        assert_eq!(names, [Some("TAPUP"), Some("TAPDOWN")]);
    }

    #[test]
    fn updown_pairs_move_in_opposition_when_inverted() {
        let dims = BodyDims::default();
        let a = Major::UpDown.perform(&request(ControlId::LeftArm, &dims)).unwrap();
        let b = Major::UpDown.perform(&MoveRequest { inverted: true, ..request(ControlId::RightArm, &dims) }).unwrap();
        let ya = a.segments[0].motion.eval(1.0).translation.y;
        let yb = b.segments[0].motion.eval(1.0).translation.y;
        assert!(ya > 0.0 && yb < 0.0 && (ya + yb).abs() < 1e-6);
    }

    #[test]
    fn throw_and_drum_need_an_arm_and_jump_on_the_body_jumps() {
        let dims = BodyDims::default();
        assert!(Major::ThrowObject.perform(&request(ControlId::Head, &dims)).is_err());
        assert!(Major::Drum.perform(&request(ControlId::LeftArm, &dims)).is_err());
        let p = Major::ThrowObject.perform(&request(ControlId::LeftArm, &dims)).unwrap();
        let f = p.flight.unwrap();
        assert!((f.start - 1.2).abs() < 1e-9 && (f.end - 1.8).abs() < 1e-9 && (1.0..=2.0).contains(&f.spins));
        assert_eq!(p.segments.len(), 3);
        let j = Major::Jump.perform(&request(ControlId::UpperBody, &dims)).unwrap();
        assert!(j.body_jump.is_some_and(|(h, d)| h > d && d > 0.0));
    }
}
