//! Jumps: Hop, ShortHop, HopForward: a knee dip, then the flight, landing on the end of the
//! slot so the feet strike the floor on the beat or half-beat ([`hop`](crate::motion::curve::hop)).

use crate::choreo::primitives::MoveContext;
use crate::motion::Side;
use crate::motion::curve::{HOP_TAKE_OFF, Progress};
use crate::motion::track::{FootKey, FootMotion};

/// Hop apex per dynamics level, × leg length (thesis eq. 5.1: 0.6 × level).
pub const HOP_PER_LEVEL: f32 = 0.045;
/// ShortHop apex per level, × leg length.
pub const SHORT_HOP_PER_LEVEL: f32 = 0.025;
/// HopForward apex and forward travel per level, × leg length.
pub const HOP_FORWARD_HEIGHT_PER_LEVEL: f32 = 0.035;
/// HopForward's forward travel of the free feet per level, × leg length.
pub const HOP_FORWARD_DISTANCE_PER_LEVEL: f32 = 0.03;
/// Knee dip before take-off, × leg length.
const DIP: f32 = 0.04;

/// Hop: a jump on the spot, apex `HOP_PER_LEVEL × level`.
pub fn hop(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let l = ctx.dims.leg;
    ctx.jump(HOP_PER_LEVEL * f32::from(ctx.level) * l, DIP * l)
}

/// ShortHop: a lower hop on the spot.
pub fn short_hop(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let l = ctx.dims.leg;
    ctx.jump(SHORT_HOP_PER_LEVEL * f32::from(ctx.level) * l, 0.6 * DIP * l)
}

/// HopForward: a hop that carries every foot not busy with another move forward during
/// the flight, so no foot slides on the floor.
pub fn hop_forward(ctx: &mut MoveContext<'_>) -> Result<(), String> {
    let l = ctx.dims.leg;
    let level = f32::from(ctx.level);
    ctx.jump(HOP_FORWARD_HEIGHT_PER_LEVEL * level * l, DIP * l)?;
    let shift = ctx.forward() * (HOP_FORWARD_DISTANCE_PER_LEVEL * level * l);
    for side in Side::BOTH {
        if ctx.foot_busy(side) {
            continue;
        }
        let from = ctx.foot_now(side);
        let mut to: FootKey = from;
        to.control.position += shift;
        to.base += shift;
        let flight = Progress::ease_within(HOP_TAKE_OFF, 1.0);
        ctx.push_foot(side, FootMotion::new(ctx.start, ctx.end, from, to, flight));
    }
    Ok(())
}
