//! One-leg moves: LiftLeg, DropLeg, DropLegBehind, KneeBend, CutBend, Stamp, StampDown,
//! TapOut, TapBack.

use glam::Vec3;

use super::{POINTED, STANCE_FORWARD, foot_with_ankle, planted_at, stance_spot, stance_yaw, straight_leg_ankle};
use crate::choreo::primitives::MoveContext;
use crate::motion::curve::Progress;

/// LiftLeg: foot height above standing per dynamics level, × leg length.
pub const LIFT_PER_LEVEL: f32 = 0.09;
/// KneeBend: the ankle's height and reach in front of the pelvis, × leg length.
const KNEE_BEND_HEIGHT: f32 = 0.42;
const KNEE_BEND_FORWARD: f32 = 0.14;
/// CutBend: the ankle at the other leg's knee height, just in front of it; knee turned out.
const CUT_HEIGHT: f32 = 0.4;
const CUT_FORWARD: f32 = 0.12;
const CUT_KNEE_OUT: f32 = 0.9;
/// Stamp: how high the foot comes up, × leg length.
const STAMP_LIFT: f32 = 0.14;
/// TapOut: how far forward the foot taps, and the arc's height, × leg length.
const TAP_OUT_FORWARD: f32 = 0.16;
const TAP_LIFT: f32 = 0.05;
/// TapBack ends with the foot this high behind the other leg, × leg length.
const TAP_BACK_RAISE: f32 = 0.06;

/// LiftLeg: the leg swings out straight in front until the foot is
/// `LIFT_PER_LEVEL × level` above standing; its level is kept for the DropLeg.
pub fn lift_leg(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let height = LIFT_PER_LEVEL * f32::from(ctx.level) * ctx.dims.leg;
    let ankle = straight_leg_ankle(ctx, side, height);
    let to = foot_with_ankle(ctx, side, ankle, stance_yaw(ctx, side), POINTED, 0.0);
    ctx.move_foot(side, to, Progress::EASE, 0.0);
    ctx.state.lift_level[side.index()] = Some(ctx.level);
    Ok(())
}

/// The level of the LiftLeg that raised this leg, if any (DropLeg pairs with it).
fn take_lift_level(ctx: &mut MoveContext<'_>, side: crate::motion::Side) {
    if let Some(level) = ctx.state.lift_level[side.index()].take() {
        ctx.level = level;
    }
}

/// DropLeg: lowers a leg from wherever it is straight down to its own spot.
pub fn drop_leg(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    take_lift_level(ctx, side);
    let to = planted_at(ctx, side, ctx.foot_settled(side).base);
    ctx.move_foot(side, to, Progress::EASE, 0.0);
    Ok(())
}

/// DropLegBehind: lowers a leg from in front to the floor behind the other leg; the
/// feet swap.
pub fn drop_leg_behind(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    take_lift_level(ctx, side);
    let to = planted_at(ctx, side, stance_spot(ctx, side, -STANCE_FORWARD));
    ctx.move_foot(side, to, Progress::EASE, 0.0);
    Ok(())
}

/// KneeBend: the foot comes up close in front of the body, the knee bent and pointing up.
pub fn knee_bend(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let l = ctx.dims.leg;
    let pelvis = super::pelvis_over_bases(ctx);
    let ankle = Vec3::new(pelvis.x, 0.0, pelvis.z)
        + ctx.forward() * (KNEE_BEND_FORWARD * l)
        + ctx.left() * (side.sign() * 0.8 * ctx.dims.hip_half_width)
        + Vec3::Y * (KNEE_BEND_HEIGHT * l);
    let to = foot_with_ankle(ctx, side, ankle, stance_yaw(ctx, side), 0.5 * POINTED, 0.0);
    ctx.move_foot(side, to, Progress::EASE, 0.0);
    Ok(())
}

/// CutBend: the foot comes up in front of the other leg's knee, the knee turned out to
/// the side away from the other leg (thesis fig. 6.1).
pub fn cut_bend(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let l = ctx.dims.leg;
    let other = ctx.foot_settled(side.other()).base;
    let ankle =
        other + ctx.forward() * (CUT_FORWARD * l) + ctx.left() * (side.sign() * 0.02 * l) + Vec3::Y * (CUT_HEIGHT * l);
    let to = foot_with_ankle(ctx, side, ankle, stance_yaw(ctx, side), POINTED, CUT_KNEE_OUT);
    ctx.move_foot(side, to, Progress::EASE, 0.0);
    Ok(())
}

/// Stamp (thesis fig. 5.6): the foot comes up a little, knee bent, and stamps down on
/// its spot (a half sine).
pub fn stamp(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let to = planted_at(ctx, side, ctx.foot_settled(side).base);
    ctx.move_foot(side, to, Progress::EASE, STAMP_LIFT * ctx.dims.leg);
    Ok(())
}

/// StampDown: a raised foot comes down onto its spot.
pub fn stamp_down(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let to = planted_at(ctx, side, ctx.foot_settled(side).base);
    ctx.move_foot(side, to, Progress::EASE, 0.0);
    Ok(())
}

/// TapOut: the foot brushes forward in a low arc and taps the floor ahead of its spot
/// (its spot, and so the body, stays).
pub fn tap_out(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let l = ctx.dims.leg;
    let base = ctx.foot_settled(side).base;
    let tap = planted_at(ctx, side, base + ctx.forward() * (TAP_OUT_FORWARD * l));
    ctx.move_foot(side, MoveContext::with_control(base, tap.control), Progress::EASE, TAP_LIFT * l);
    Ok(())
}

/// TapBack: from the tap in front the foot arcs back behind the other leg and stays a
/// little raised there; its spot is now behind, so the feet swap.
pub fn tap_back(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let side = ctx.leg()?;
    let l = ctx.dims.leg;
    let mut to = planted_at(ctx, side, stance_spot(ctx, side, -STANCE_FORWARD));
    to.control.position.y += TAP_BACK_RAISE * l;
    to.control.pitch = 0.5 * POINTED;
    ctx.move_foot(side, to, Progress::EASE, TAP_LIFT * l);
    Ok(())
}
