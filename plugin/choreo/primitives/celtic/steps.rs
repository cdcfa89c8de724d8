//! Travelling steps: Cross, StepForward, StepBack, LongStep, SlideBehindStep.

use super::{STANCE_FORWARD, planted_at, stance_spot};
use crate::choreo::primitives::MoveContext;
use crate::motion::curve::Progress;

/// How high a stepping foot lifts, × leg length.
const STEP_LIFT: f32 = 0.08;
/// Cross: sideways distance per dynamics level, × leg length (thesis fig. 5.7: 0.6 × level).
pub const CROSS_PER_LEVEL: f32 = 0.05;
const CROSS_LIFT: f32 = 0.05;
/// LongStep: forward and outward distance per dynamics level, × leg length.
pub const LONG_STEP_FORWARD_PER_LEVEL: f32 = 0.09;
const LONG_STEP_SIDE_PER_LEVEL: f32 = 0.03;
const LONG_STEP_LIFT: f32 = 0.06;

/// Cross (thesis fig. 5.7): the leg steps towards the front foot's side by
/// `CROSS_PER_LEVEL × level`; x follows a quarter sine (c = π/2T), y a half sine. The
/// torso goes half as far because it stays between the feet. A Cross back the way the foot's
/// earlier Crosses went takes the level of the latest of them, as DropLeg takes its LiftLeg's:
/// with dynamics on, a step out at one level and back at another would leave the dancer a
/// little further over each time.
pub fn cross(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let towards = ctx.left() * ctx.state.front.sign();
    ctx.level = ctx.state.crosses_out[side.index()].step(towards, ctx.level);
    let base = ctx.foot_settled(side).base + towards * (CROSS_PER_LEVEL * f32::from(ctx.level) * ctx.dims.leg);
    let to = planted_at(ctx, side, base);
    ctx.move_foot(side, to, Progress::SINE_RISE, CROSS_LIFT * ctx.dims.leg);
    Ok(())
}

/// StepForward (back foot only): the back foot steps in front of the front foot.
pub fn step_forward(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let to = planted_at(ctx, side, stance_spot(ctx, side, STANCE_FORWARD));
    ctx.move_foot(side, to, Progress::EASE, STEP_LIFT * ctx.dims.leg);
    Ok(())
}

/// StepBack (front foot only): the front foot steps behind the back foot.
pub fn step_back(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let to = planted_at(ctx, side, stance_spot(ctx, side, -STANCE_FORWARD));
    ctx.move_foot(side, to, Progress::EASE, STEP_LIFT * ctx.dims.leg);
    Ok(())
}

/// LongStep (front foot only): a long step forward and out to the foot's side,
/// `LONG_STEP_FORWARD_PER_LEVEL × level`; its level is kept for the SlideBehindStep.
pub fn long_step(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let level = f32::from(ctx.level);
    let l = ctx.dims.leg;
    let reach = ctx.forward() * (LONG_STEP_FORWARD_PER_LEVEL * level * l)
        + ctx.left() * (side.sign() * LONG_STEP_SIDE_PER_LEVEL * level * l);
    let to = planted_at(ctx, side, ctx.foot_settled(side).base + reach);
    ctx.move_foot(side, to, Progress::EASE, LONG_STEP_LIFT * l);
    ctx.state.long_step_level = Some(ctx.level);
    Ok(())
}

/// SlideBehindStep (back foot only): the back foot slides along the floor in behind the
/// front foot, as far as its LongStep went (it takes that LongStep's level).
pub fn slide_behind_step(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    if let Some(level) = ctx.state.long_step_level.take() {
        ctx.level = level;
    }
    let to = planted_at(ctx, side, stance_spot(ctx, side, -STANCE_FORWARD));
    ctx.move_foot(side, to, Progress::EASE, 0.0);
    Ok(())
}
