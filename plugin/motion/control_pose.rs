//! Where each rig control is, as a transform in the dancer's stage space: what a scene
//! node named after the control (a glTF character's `LeftLegCtrl`, say) is set to.

use super::controls::{ControlId, Controls, Side};
use super::rig::JointTransform;
use super::skeleton::{JointId, Skeleton};

impl ControlId {
    /// The control a master script's body-part key drives (`LEFTLEG` and `LEFTFOOT` → the
    /// left leg control, `UPPERBODY`, `LOCATOR`, `LEFTARM`, `HEAD`, `LEFTEAR`, …); `None` for
    /// a key that is not a body part.
    pub fn from_body_key(key: &str) -> Option<Self> {
        let id = match key.to_ascii_uppercase().as_str() {
            "LOCATOR" => ControlId::Locator,
            "UPPERBODY" => ControlId::UpperBody,
            "LEFTLEG" | "LEFTFOOT" => ControlId::LeftLeg,
            "RIGHTLEG" | "RIGHTFOOT" => ControlId::RightLeg,
            "LEFTARM" => ControlId::LeftArm,
            "RIGHTARM" => ControlId::RightArm,
            "HEAD" => ControlId::Head,
            "LEFTEAR" => ControlId::LeftEar,
            "RIGHTEAR" => ControlId::RightEar,
            _ => return None,
        };
        Some(id)
    }
}

/// The control's transform in the dancer's stage space. The locator, upper body and feet
/// are the controls themselves (a foot at its ball, turned by its yaw and heel raise); a
/// hand is the solved wrist, the head and ears their solved joints, from `local` (the
/// joints' local transforms, as [`Rig::solve_local_into`](super::Rig::solve_local_into)
/// writes them for `controls`).
pub fn control_transform(
    control: ControlId,
    controls: &Controls,
    skeleton: &Skeleton,
    local: &[JointTransform],
) -> JointTransform {
    let joint = |id: JointId| skeleton.world_transform(id.index(), local);
    match control {
        ControlId::Locator => {
            JointTransform::new(controls.locator.position, super::controls::yaw_only(controls.locator.yaw))
        }
        ControlId::UpperBody => JointTransform::new(controls.upper_body.position, controls.upper_body.rotation()),
        ControlId::LeftLeg | ControlId::RightLeg => {
            let side = if control == ControlId::LeftLeg { Side::Left } else { Side::Right };
            let foot = controls.foot(side);
            JointTransform::new(foot.position, foot.rotation())
        }
        ControlId::LeftArm => joint(JointId::LeftWrist),
        ControlId::RightArm => joint(JointId::RightWrist),
        ControlId::Head => joint(JointId::Head),
        ControlId::LeftEar => joint(JointId::LeftEar),
        ControlId::RightEar => joint(JointId::RightEar),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Rig;
    use glam::Vec3;

    #[test]
    fn controls_sit_where_the_solved_pose_puts_them() {
        let rig = Rig::default();
        let mut controls = Controls::standing(&rig.skeleton().dims, 0.3);
        controls.locator.yaw = 0.4;
        controls.left_leg.pitch = 0.3;
        controls.left_arm.hand = Vec3::new(0.2, -0.2, 0.25);
        let pose = rig.solve(&controls);
        let at = |id| control_transform(id, &controls, rig.skeleton(), &pose.local);
        // The ball of a foot is the toes joint; the upper body is the pelvis.
        let toes = pose.world(JointId::LeftToes).translation;
        assert!((at(ControlId::LeftLeg).translation - toes).length() < 1e-4);
        assert!((at(ControlId::UpperBody).translation - pose.world(JointId::Pelvis).translation).length() < 1e-5);
        assert!(at(ControlId::UpperBody).rotation.abs_diff_eq(pose.world(JointId::Pelvis).rotation, 1e-5));
        assert!(at(ControlId::Locator).rotation.abs_diff_eq(pose.world(JointId::Root).rotation, 1e-5));
        let wrist = pose.world(JointId::LeftWrist);
        assert!((at(ControlId::LeftArm).translation - wrist.translation).length() < 1e-5);
        assert!(at(ControlId::Head).rotation.abs_diff_eq(pose.world(JointId::Head).rotation, 1e-5));
    }

    #[test]
    fn body_keys_name_controls() {
        assert_eq!(ControlId::from_body_key("leftleg"), Some(ControlId::LeftLeg));
        assert_eq!(ControlId::from_body_key("RIGHTFOOT"), Some(ControlId::RightLeg));
        assert_eq!(ControlId::from_body_key("UPPERBODY"), Some(ControlId::UpperBody));
        assert_eq!(ControlId::from_body_key("DYNAMICS"), None);
    }
}
