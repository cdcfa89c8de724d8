//! Body proportions of a dancer, all derived from one number, the leg length
//! (hip to ankle, metres), so tall and short dancers move in proportion.

use serde::{Deserialize, Serialize};

/// The leg length of the built-in character, in metres.
pub const DEFAULT_LEG_LENGTH: f32 = 0.9;

/// Lengths the motion and the rig need, in metres. Build with [`BodyDims::from_leg_length`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyDims {
    /// Hip to ankle with a straight leg (`thigh + shin`).
    pub leg: f32,
    /// Hip to knee.
    pub thigh: f32,
    /// Knee to ankle.
    pub shin: f32,
    /// Ankle joint above the floor when the foot is flat.
    pub ankle_height: f32,
    /// Horizontal distance from the ankle forward to the ball of the foot.
    pub ball_forward: f32,
    /// Horizontal distance from the ankle back to the heel.
    pub heel_back: f32,
    /// Half the distance between the hip joints.
    pub hip_half_width: f32,
    /// Pelvis (hip joints) above the floor when standing with nearly straight legs.
    pub pelvis_height: f32,
    /// The most a leg is asked to stretch, as a fraction of `leg` (keeps the IK off its
    /// singular straight pose).
    pub max_reach: f32,
}

impl BodyDims {
    /// Proportions of an adult dancer scaled to `leg` metres of leg (clamped to 0.2..=3 m).
    pub fn from_leg_length(leg: f32) -> Self {
        let leg = if leg.is_finite() { leg.clamp(0.2, 3.0) } else { DEFAULT_LEG_LENGTH };
        let ankle_height = 0.08 * leg;
        let max_reach = 0.965;
        Self {
            leg,
            thigh: 0.52 * leg,
            shin: 0.48 * leg,
            ankle_height,
            ball_forward: 0.15 * leg,
            heel_back: 0.06 * leg,
            hip_half_width: 0.1 * leg,
            pelvis_height: ankle_height + 0.94 * leg,
            max_reach,
        }
    }

    /// The furthest the pelvis lets an ankle be from its hip.
    pub fn reach(&self) -> f32 {
        self.max_reach * self.leg
    }
}

impl Default for BodyDims {
    fn default() -> Self {
        Self::from_leg_length(DEFAULT_LEG_LENGTH)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proportions_scale_with_leg_length() {
        let a = BodyDims::from_leg_length(0.9);
        let b = BodyDims::from_leg_length(1.8);
        assert!((a.thigh + a.shin - a.leg).abs() < 1e-6);
        assert!((b.pelvis_height / a.pelvis_height - 2.0).abs() < 1e-5);
        assert!((b.ball_forward / a.ball_forward - 2.0).abs() < 1e-5);
        assert_eq!(BodyDims::from_leg_length(f32::NAN), a);
        assert!(a.pelvis_height - a.ankle_height < a.reach());
    }
}
