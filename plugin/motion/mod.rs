//! Curves, rig controls, primitive evaluation and inverse kinematics. Pure
//! Rust, no bevy types.

pub mod control_pose;
pub mod controls;
pub mod curve;
pub mod dims;
pub mod ik;
pub(crate) mod lanes;
pub mod offset;
pub mod rig;
pub mod skeleton;
pub mod track;

pub use control_pose::control_transform;
pub use controls::{
    ArmControl, ControlId, Controls, EarControl, FootControl, HeadControl, LocatorControl, Side, UpperBodyControl,
};
pub use dims::{BodyDims, DEFAULT_LEG_LENGTH};
pub use rig::{JointTransform, Pose, Rig};
pub use skeleton::{Joint, JointDrive, JointId, Skeleton};
pub use track::TrackCursor;
