//! The Celtic style's primitive motions (thesis §5.6) and the internal primitives its
//! ClickZigZag and Turn routines use. Every distance is a fraction of the leg length;
//! the dynamics-scaled ones are `base × level` (thesis eq. 5.1).

pub mod heels;
pub mod jumps;
pub mod legs;
pub mod steps;
pub mod turn;

use glam::Vec3;

use super::{LegRule, MoveContext, PrimitiveMotion, PrimitiveRegistry};
use crate::motion::Side;
use crate::motion::track::FootKey;

/// How far each foot's toes turn out from the facing, radians (the Celtic position).
pub const TURN_OUT: f32 = 0.45;
/// Front ankle ahead of the back ankle, × leg length.
pub const STANCE_FORWARD: f32 = 0.16;
/// Ankles apart sideways, × leg length.
pub const STANCE_SIDE: f32 = 0.12;
/// Toes pointed (heel pitch) of a leg stretched out in the air.
pub const POINTED: f32 = 0.6;

/// The motion code of one Celtic primitive.
type Apply = fn(&mut MoveContext<'_>) -> Result<(), String>;

/// A primitive given by a function.
struct FnPrimitive {
    legs: LegRule,
    carries_body: bool,
    slides_foot: bool,
    apply: Apply,
}

/// The primitives that slide their foot along the floor.
const SLIDING: [&str; 1] = ["SLIDEBEHINDSTEP"];

impl PrimitiveMotion for FnPrimitive {
    fn legs(&self) -> LegRule {
        self.legs
    }
    fn carries_body(&self) -> bool {
        self.carries_body
    }
    fn slides_foot(&self) -> bool {
        self.slides_foot
    }
    fn apply(&self, ctx: &mut MoveContext<'_>) -> Result<(), String> {
        (self.apply)(ctx)
    }
}

/// Registers every Celtic primitive under its canonical name.
pub fn register(registry: &mut PrimitiveRegistry) {
    use LegRule::{Any, Back, Body, Front, Optional};
    let table: [(&str, LegRule, bool, Apply); 28] = [
        ("CLICKHEELSIN", Body, false, heels::click_heels_in),
        ("CLICKHEELSOUT", Body, false, heels::click_heels_out),
        ("CROSS", Any, false, steps::cross),
        ("CUTBEND", Any, false, legs::cut_bend),
        ("DROPLEG", Any, false, legs::drop_leg),
        ("DROPLEGBEHIND", Any, false, legs::drop_leg_behind),
        ("HEELSUP", Optional, false, heels::heels_up),
        ("HEELSDOWN", Optional, false, heels::heels_down),
        ("HOP", Body, true, jumps::hop),
        ("HOPFORWARD", Body, true, jumps::hop_forward),
        ("KNEEBEND", Any, false, legs::knee_bend),
        ("LIFTLEG", Any, false, legs::lift_leg),
        ("LONGSTEP", Front, false, steps::long_step),
        ("SHORTHOP", Body, true, jumps::short_hop),
        ("SLIDEBEHINDSTEP", Back, false, steps::slide_behind_step),
        ("STAMP", Any, false, legs::stamp),
        ("STAMPDOWN", Any, false, legs::stamp_down),
        ("STEPFORWARD", Back, false, steps::step_forward),
        ("STEPBACK", Front, false, steps::step_back),
        ("SWINGHEELSIN", Body, false, heels::swing_heels_in),
        ("SWINGHEELSOUT", Body, false, heels::swing_heels_out),
        ("TAPOUT", Any, false, legs::tap_out),
        ("TAPBACK", Any, false, legs::tap_back),
        ("WAIT", Body, false, wait),
        ("RESTOREFEET", Body, false, heels::restore_feet),
        ("TURNLIFT", Back, false, turn::turn_lift),
        ("TURNPIVOT", Front, false, turn::turn_pivot),
        ("TURNLOWER", Back, false, turn::turn_lower),
    ];
    for (name, legs, carries_body, apply) in table {
        registry.register(name, FnPrimitive { legs, carries_body, slides_foot: SLIDING.contains(&name), apply });
    }
}

/// Wait: the dancer holds still for the slot.
fn wait(_: &mut MoveContext<'_>) -> Result<(), String> {
    Ok(())
}

/// The toes' direction of a foot in the Celtic position.
fn stance_yaw(ctx: &MoveContext<'_>, side: Side) -> f32 {
    ctx.facing() + side.sign() * TURN_OUT
}

/// A foot flat on the floor with its ankle over `base`, turned out.
fn planted_at(ctx: &MoveContext<'_>, side: Side, base: Vec3) -> FootKey {
    let yaw = stance_yaw(ctx, side);
    let dir = Vec3::new(yaw.sin(), 0.0, yaw.cos());
    ctx.planted(base + dir * ctx.dims.ball_forward, yaw)
}

/// Where `side`'s base goes in the Celtic position `along` (× leg length; + in front,
/// − behind) of the other foot's settled base.
fn stance_spot(ctx: &MoveContext<'_>, side: Side, along: f32) -> Vec3 {
    let other = side.other();
    let l = ctx.dims.leg;
    ctx.foot_settled(other).base
        + ctx.forward() * (along * l)
        + ctx.left() * ((side.sign() - other.sign()) * 0.5 * STANCE_SIDE * l)
}

/// Where the ankle of a straight leg is when its foot is `height` above its standing
/// height, the leg swung forward from the hip of `side` (the pelvis over the bases).
fn straight_leg_ankle(ctx: &MoveContext<'_>, side: Side, height: f32) -> Vec3 {
    let d = ctx.dims;
    let hip = pelvis_over_bases(ctx) + ctx.left() * (side.sign() * d.hip_half_width);
    let straight = d.pelvis_height - d.ankle_height;
    let cos = ((straight - height) / straight).clamp(0.17, 1.0);
    let sin = (1.0 - cos * cos).sqrt();
    hip + ctx.forward() * (straight * sin) - Vec3::Y * (straight * cos)
}

/// The standing pelvis position over the midpoint of the settled bases.
fn pelvis_over_bases(ctx: &MoveContext<'_>) -> Vec3 {
    let mid = (ctx.foot_settled(Side::Left).base + ctx.foot_settled(Side::Right).base) * 0.5;
    Vec3::new(mid.x, ctx.dims.pelvis_height, mid.z)
}

/// A foot key whose ankle is at `ankle`, toes along `yaw` pitched by `pitch`, base kept.
fn foot_with_ankle(ctx: &MoveContext<'_>, side: Side, ankle: Vec3, yaw: f32, pitch: f32, knee_out: f32) -> FootKey {
    let mut control = crate::motion::FootControl { position: Vec3::ZERO, yaw, pitch, knee_out };
    control.position = ankle + control.rotation() * Vec3::new(0.0, -ctx.dims.ankle_height, ctx.dims.ball_forward);
    FootKey { control, base: ctx.foot_settled(side).base }
}

/// The state's initial Celtic position: `front` ahead, centred on `center`, facing `facing`.
pub fn initial_feet(center: Vec3, facing: f32, front: Side, leg: f32) -> [(Vec3, f32); 2] {
    let fwd = Vec3::new(facing.sin(), 0.0, facing.cos());
    let left = Vec3::new(facing.cos(), 0.0, -facing.sin());
    Side::BOTH.map(|side| {
        let along = if side == front { 0.5 } else { -0.5 };
        let base = center + fwd * (along * STANCE_FORWARD * leg) + left * (side.sign() * 0.5 * STANCE_SIDE * leg);
        (Vec3::new(base.x, 0.0, base.z), facing + side.sign() * TURN_OUT)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::choreo::style::{FootRole, PartRule, StyleCatalog};

    #[test]
    fn every_catalog_primitive_has_its_motion_with_the_catalog_s_foot_rule() {
        let catalog = StyleCatalog::celtic();
        let registry = PrimitiveRegistry::celtic();
        assert_eq!(registry.names().len(), catalog.primitives.len());
        for p in &catalog.primitives {
            let motion = registry.get(&p.name).unwrap_or_else(|| panic!("no motion for {}", p.name));
            let expected = match p.parts {
                PartRule::Foot(FootRole::Front) => LegRule::Front,
                PartRule::Foot(FootRole::Back) => LegRule::Back,
                PartRule::None => LegRule::Body,
                PartRule::Optional => LegRule::Optional,
                PartRule::Required | PartRule::Control => LegRule::Any,
            };
            assert_eq!(motion.legs(), expected, "{}", p.name);
        }
        assert!(registry.get("hop").is_some(), "names are case-insensitive");
    }
}
