//! A walk made with the dance controls: the same built-in character that dances walks
//! when the game writes a gait into its [`DancerControls`](bevy_music_dance::prelude::DancerControls)
//! after the dance systems and before the pose is solved.

use std::f32::consts::{PI, TAU};

use bevy::prelude::*;
use bevy_music_dance::motion::{BodyDims, Controls, FootControl, Side};

/// Full walking speed, metres per second.
pub const WALK_SPEED: f32 = 1.3;
/// The fraction of a cycle each foot is on the floor.
const DUTY: f32 = 0.6;
/// Below this fraction of full speed the steps shorten but keep their pace.
const SLOWEST_CADENCE: f32 = 0.3;

/// Where a walker is in its two-step cycle, and how fast it goes.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct Gait {
    /// Metres per second (0 = standing).
    pub speed: f32,
    /// 0..1: the left foot touches down at 0, the right at 0.5.
    phase: f32,
}

impl Gait {
    /// Two steps at full speed, for a dancer of `dims`.
    fn stride(dims: &BodyDims) -> f32 {
        1.15 * dims.leg
    }

    /// 0 standing .. 1 walking at full speed.
    fn amount(&self) -> f32 {
        (self.speed / WALK_SPEED).clamp(0.0, 1.0)
    }

    /// Moves the cycle on by `distance` walked, so planted feet stay where they are.
    pub fn advance(&mut self, distance: f32, dims: &BodyDims) {
        let cycle = Self::stride(dims) * self.amount().max(SLOWEST_CADENCE);
        self.phase = (self.phase + distance / cycle).fract();
    }

    /// The rig's controls at this moment of the walk (standing when stopped), facing +Z.
    pub fn controls(&self, dims: &BodyDims) -> Controls {
        let k = self.amount();
        let leg = dims.leg;
        // A planted foot moves back under the body by DUTY of the cycle's distance.
        let half_step = 0.5 * DUTY * Self::stride(dims) * k;
        let mut c = Controls::standing(dims, 0.0);
        let mut along = [0.0; 2];
        for side in Side::BOTH {
            let p = (self.phase + 0.5 * side.index() as f32).fract();
            let (n, lift, heel) = foot_cycle(p);
            along[side.index()] = n;
            let position = Vec3::new(side.sign() * dims.hip_half_width, 0.13 * leg * k * lift, half_step * n);
            // The ball of the foot leads the ankle, which stays under the stride.
            let ball = position + Vec3::Z * dims.ball_forward;
            *c.foot_mut(side) = FootControl { position: ball, yaw: 0.0, pitch: 0.45 * k * heel, knee_out: 0.0 };
        }
        // The pelvis rides as high as the legs reach (standing height at most): it dips
        // when the feet are apart and rises over each planted foot, as the dance's does.
        let reach = 0.985 * dims.reach();
        let mut pelvis = dims.pelvis_height;
        for side in Side::BOTH {
            let ankle = c.foot(side).ankle(dims);
            if ankle.z.abs() < reach {
                pelvis = pelvis.min(ankle.y + (reach * reach - ankle.z * ankle.z).sqrt());
            }
        }
        c.upper_body.position.y = pelvis;
        c.upper_body.pitch = 0.06 * k;
        c.upper_body.yaw = 0.05 * k * (TAU * self.phase).cos();
        // Each arm swings with the other leg.
        for side in Side::BOTH {
            let n = along[side.other().index()];
            let hand = Controls::relaxed_hand(side, dims) + Vec3::new(0.0, 0.05 * leg * k * n.abs(), 0.2 * leg * k * n);
            match side {
                Side::Left => c.left_arm.hand = hand,
                Side::Right => c.right_arm.hand = hand,
            }
        }
        c
    }
}

/// One foot at `p` of its cycle: where it is along the step (-1 back .. 1 forward), how
/// high it is lifted (0..1), and how far its heel is raised (0..1).
fn foot_cycle(p: f32) -> (f32, f32, f32) {
    if p < DUTY {
        // On the floor, from heel strike in front to toe-off behind; the heel rises late.
        let u = p / DUTY;
        (1.0 - 2.0 * u, 0.0, ((u - 0.7) / 0.3).max(0.0))
    } else {
        // In the air: a cycloid in the world (still at lift-off and touch-down), seen from
        // the body, which moves on meanwhile.
        let s = (p - DUTY) / (1.0 - DUTY);
        let n = -1.0 + 2.0 * s - (TAU * s).sin() / (PI * DUTY);
        (n, 0.5 * (1.0 - (TAU * s).cos()), (1.0 - s).powi(3))
    }
}

/// `c` moved by `by` on the floor: every control that is a place in the dancer's frame.
pub fn shifted(c: &Controls, by: Vec3) -> Controls {
    let mut moved = *c;
    moved.locator.position += by;
    moved.upper_body.position += by;
    moved.left_leg.position += by;
    moved.right_leg.position += by;
    moved
}

/// `a` moved `w` (0..1) of the way to `b`, control by control.
pub fn blend(a: &Controls, b: &Controls, w: f32) -> Controls {
    let f = |x: f32, y: f32| x + (y - x) * w;
    let foot = |x: &FootControl, y: &FootControl| FootControl {
        position: x.position.lerp(y.position, w),
        yaw: f(x.yaw, y.yaw),
        pitch: f(x.pitch, y.pitch),
        knee_out: f(x.knee_out, y.knee_out),
    };
    let mut c = *b;
    c.locator.position = a.locator.position.lerp(b.locator.position, w);
    c.locator.yaw = f(a.locator.yaw, b.locator.yaw);
    c.upper_body.position = a.upper_body.position.lerp(b.upper_body.position, w);
    c.upper_body.yaw = f(a.upper_body.yaw, b.upper_body.yaw);
    c.upper_body.pitch = f(a.upper_body.pitch, b.upper_body.pitch);
    c.left_leg = foot(&a.left_leg, &b.left_leg);
    c.right_leg = foot(&a.right_leg, &b.right_leg);
    c.left_arm.hand = a.left_arm.hand.lerp(b.left_arm.hand, w);
    c.right_arm.hand = a.right_arm.hand.lerp(b.right_arm.hand, w);
    c.head.yaw = f(a.head.yaw, b.head.yaw);
    c.head.pitch = f(a.head.pitch, b.head.pitch);
    c.head.roll = f(a.head.roll, b.head.roll);
    c
}
