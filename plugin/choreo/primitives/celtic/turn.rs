//! The Turn routine's three internal primitives (thesis §5.5.1): lift the back leg and
//! rise on the front ball, rotate the whole dancer N × 90° about the front foot, lower.

use std::f32::consts::FRAC_PI_2;

use glam::Vec3;

use super::{POINTED, STANCE_FORWARD, planted_at, stance_spot};
use crate::choreo::primitives::MoveContext;
use crate::motion::curve::Progress;
use crate::motion::track::FootMotion;
use crate::script::TurnDirection;

/// How high the back foot comes up, × leg length.
const TURN_LIFT: f32 = 0.14;
/// Heel raise of the turning foot, radians.
const ON_BALL: f32 = 0.35;
/// The torso's lead into the turn, radians.
const TWIST: f32 = 0.25;

/// +1 for a turn to the left (positive yaw), −1 to the right.
fn direction(ctx: &MoveContext<'_>) -> Result<f32, String> {
    match ctx.turn {
        Some(turn) => Ok(match turn.direction {
            TurnDirection::Left => 1.0,
            TurnDirection::Right => -1.0,
        }),
        None => Err("is part of TURN and needs its direction".to_string()),
    }
}

/// TurnLift (the back leg): the back foot comes up, the front foot rises onto its ball
/// and the torso leads into the turn.
pub fn turn_lift(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let back = ctx.leg()?;
    let dir = direction(ctx)?;
    let l = ctx.dims.leg;
    let mut lifted = ctx.foot_settled(back);
    lifted.control.position += Vec3::Y * (TURN_LIFT * l) + ctx.forward() * (0.04 * l);
    lifted.control.pitch = 0.5 * POINTED;
    ctx.move_foot(back, lifted, Progress::EASE, 0.0);
    let mut on_ball = ctx.foot_settled(back.other());
    on_ball.control.pitch = ON_BALL;
    ctx.move_foot(back.other(), on_ball, Progress::EASE, 0.0);
    ctx.twist_to(dir * TWIST, Progress::EASE);
    Ok(())
}

/// TurnPivot (the front foot): the dancer turns N quarter turns about the ball of the
/// front foot; the lifted back leg and the body go round with it.
pub fn turn_pivot(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let front = ctx.leg()?;
    let dir = direction(ctx)?;
    let quarters = ctx.turn.map_or(0, |t| t.quarters);
    let angle = dir * quarters as f32 * FRAC_PI_2;
    let pivot = ctx.foot_settled(front).control.position;
    let pivot = Vec3::new(pivot.x, 0.0, pivot.z);
    for side in [front, front.other()] {
        let now = ctx.foot_now(side);
        let motion = FootMotion::new(ctx.start, ctx.end, now, now, Progress::EASE).orbiting(pivot, angle);
        ctx.push_foot(side, motion);
    }
    ctx.turn_facing(angle, Progress::EASE);
    Ok(())
}

/// TurnLower (the back leg): the back foot comes down into the Celtic position behind
/// the front foot, the front heel comes down and the torso untwists.
pub fn turn_lower(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let back = ctx.leg()?;
    direction(ctx)?;
    let to = planted_at(ctx, back, stance_spot(ctx, back, -STANCE_FORWARD));
    ctx.move_foot(back, to, Progress::EASE, 0.0);
    let front = back.other();
    let mut flat = ctx.foot_settled(front);
    flat.control.pitch = 0.0;
    ctx.move_foot(front, flat, Progress::EASE, 0.0);
    ctx.twist_to(0.0, Progress::EASE);
    Ok(())
}
