//! Heel moves: HeelsUp, HeelsDown, SwingHeelsIn/Out, ClickHeelsIn/Out and the
//! ClickZigZag routine's closing RestoreFeet.

use glam::Vec3;

use super::{STANCE_FORWARD, STANCE_SIDE, planted_at, stance_yaw};
use crate::choreo::primitives::MoveContext;
use crate::motion::Side;
use crate::motion::curve::Progress;
use crate::motion::track::{FootKey, FootMotion};

/// Heel raise of HeelsUp, radians.
const HEELS_UP: f32 = 0.5;
/// SwingHeelsIn: extra turn-out (the heels swing in) and heel raise, radians.
const SWING_YAW: f32 = 0.35;
const SWING_PITCH: f32 = 0.35;
/// ClickHeelsIn: the feet's turn-out at the click, heel raise, and the gap left between
/// the heels (× leg length).
const CLICK_YAW: f32 = 0.75;
const CLICK_PITCH: f32 = 0.45;
const CLICK_GAP: f32 = 0.015;
const CLICK_LIFT: f32 = 0.04;

/// The feet a heel move works on: the named leg, or both.
fn feet(ctx: &MoveContext<'_>) -> &'static [Side] {
    match ctx.leg {
        Some(Side::Left) => &[Side::Left],
        Some(Side::Right) => &[Side::Right],
        None => &Side::BOTH,
    }
}

/// Pivots the given feet on their balls to `yaw_out` (extra turn-out) and `pitch`.
fn pivot_on_balls(ctx: &mut MoveContext<'_>, feet: &[Side], yaw_out: Option<f32>, pitch: f32) {
    for &side in feet {
        let mut to: FootKey = ctx.foot_settled(side);
        if let Some(out) = yaw_out {
            to.control.yaw = stance_yaw(ctx, side) + side.sign() * out;
        }
        to.control.pitch = pitch;
        // The ankle swings round the ball, and the body stays over the ankles.
        let ball = to.control.position;
        to.base = Vec3::new(ball.x, 0.0, ball.z) - to.control.forward() * ctx.dims.ball_forward;
        ctx.move_foot(side, to, Progress::EASE, 0.0);
    }
}

/// The centre of the Celtic position before the feet were lined up, if it is still
/// near (a stale one, left by a ClickHeelsIn that was never restored, is forgotten).
fn remembered_centre(ctx: &MoveContext<'_>, here: Vec3) -> Vec3 {
    match ctx.state.stance_centre {
        Some(centre) if (centre - here).length() < 0.3 * ctx.dims.leg => centre,
        _ => here,
    }
}

/// HeelsUp: onto the balls of the feet (the named foot, or both).
pub fn heels_up(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    pivot_on_balls(ctx, feet(ctx), None, HEELS_UP);
    Ok(())
}

/// HeelsDown: from the balls down onto the whole foot.
pub fn heels_down(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    pivot_on_balls(ctx, feet(ctx), None, 0.0);
    Ok(())
}

/// SwingHeelsIn: both heels swing in towards each other (the feet pivot on their balls,
/// which stay put), rising a little.
pub fn swing_heels_in(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    pivot_on_balls(ctx, &Side::BOTH, Some(SWING_YAW), SWING_PITCH);
    Ok(())
}

/// SwingHeelsOut: the heels swing back out to the Celtic position and come down.
pub fn swing_heels_out(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    pivot_on_balls(ctx, &Side::BOTH, Some(0.0), 0.0);
    Ok(())
}

/// ClickHeelsIn: the feet line up side by side (a small spring if they must move), rise
/// onto the balls and turn in until the heels click.
pub fn click_heels_in(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let d = *ctx.dims;
    let here = (ctx.foot_settled(Side::Left).base + ctx.foot_settled(Side::Right).base) * 0.5;
    let centre = remembered_centre(ctx, here);
    ctx.state.stance_centre = Some(centre);
    let heel_to_ball = (d.ball_forward + d.heel_back) * CLICK_PITCH.cos();
    let half_gap = CLICK_GAP * d.leg + heel_to_ball * CLICK_YAW.sin();
    for side in Side::BOTH {
        let yaw = ctx.facing() + side.sign() * CLICK_YAW;
        // Balls placed so the ankles stay centred where the feet were.
        let ball = centre + ctx.left() * (side.sign() * half_gap) + ctx.forward() * (d.ball_forward * CLICK_YAW.cos());
        let mut to = ctx.planted(ball, yaw);
        to.control.pitch = CLICK_PITCH;
        let travel = (to.control.position - ctx.foot_settled(side).control.position).length();
        let lift = if travel > 1e-3 { CLICK_LIFT * d.leg } else { 0.0 };
        ctx.move_foot(side, to, Progress::EASE, lift);
    }
    Ok(())
}

/// ClickHeelsOut: after the click the feet turn apart again and the heels come down;
/// the feet stay side by side.
pub fn click_heels_out(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    pivot_on_balls(ctx, &Side::BOTH, Some(0.0), 0.0);
    Ok(())
}

/// RestoreFeet (ClickZigZag's last half beat): from side by side back to the Celtic
/// position where it was before the heel clicks, the front foot in the first half, the back foot in
/// the second.
pub fn restore_feet(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let l = ctx.dims.leg;
    let here = (ctx.foot_settled(Side::Left).base + ctx.foot_settled(Side::Right).base) * 0.5;
    let centre = remembered_centre(ctx, here);
    ctx.state.stance_centre = None;
    let front = ctx.state.front;
    for (side, window) in [(front, (0.0, 0.5)), (front.other(), (0.5, 1.0))] {
        let along = if side == front { 0.5 } else { -0.5 };
        let base =
            centre + ctx.forward() * (along * STANCE_FORWARD * l) + ctx.left() * (side.sign() * 0.5 * STANCE_SIDE * l);
        let to = planted_at(ctx, side, Vec3::new(base.x, 0.0, base.z));
        let from = ctx.foot_now(side);
        let travel = (to.control.position - from.control.position).length();
        let lift = if travel > 1e-3 { CLICK_LIFT * l } else { 0.0 };
        let motion = FootMotion::new(ctx.start, ctx.end, from, to, Progress::ease_within(window.0, window.1))
            .lifted(lift, window);
        ctx.push_foot(side, motion);
    }
    Ok(())
}
