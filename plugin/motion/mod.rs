//! Curves, rig controls, primitive evaluation and inverse kinematics. Pure
//! Rust, no bevy types.
