//! Which rig control a `.groove` body-part name moves. The thesis lets the user call the
//! rig's parts by any name (§4.2.1); the built-in character answers to the thesis rig's
//! names and the common spellings below, and a game adds its own.

use serde::{Deserialize, Serialize};

use crate::motion::ControlId;

/// Body-part names and the controls they move (case-insensitive).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartNames {
    /// Name → control pairs; a later pair for the same name overrides an earlier one.
    pub names: Vec<(String, ControlId)>,
}

impl Default for PartNames {
    /// The thesis rig's control names plus the names its scripts use (`LeftFootCtrl`,
    /// `LeftGround`, `UpperBody`) and plain ones (`Torso`, `LeftHand`, `Head`).
    fn default() -> Self {
        use ControlId::*;
        let mut names: Vec<(String, ControlId)> =
            ControlId::ALL.iter().map(|&c| (c.thesis_name().to_string(), c)).collect();
        let extra = [
            ("Root", Locator),
            ("UpperBody", UpperBody),
            ("UpperBodyCtrl", UpperBody),
            ("Torso", UpperBody),
            ("Hips", UpperBody),
            ("Body", UpperBody),
            ("LeftFootCtrl", LeftLeg),
            ("LeftFoot", LeftLeg),
            ("LeftLeg", LeftLeg),
            ("LeftGround", LeftLeg),
            ("RightFootCtrl", RightLeg),
            ("RightFoot", RightLeg),
            ("RightLeg", RightLeg),
            ("RightGround", RightLeg),
            ("LeftArm", LeftArm),
            ("LeftHand", LeftArm),
            ("RightArm", RightArm),
            ("RightHand", RightArm),
            ("Head", Head),
            ("LeftEar", LeftEar),
            ("RightEar", RightEar),
        ];
        names.extend(extra.into_iter().map(|(n, c)| (n.to_string(), c)));
        Self { names }
    }
}

impl PartNames {
    /// The control a part name moves.
    pub fn control(&self, name: &str) -> Option<ControlId> {
        self.names.iter().rev().find(|(n, _)| n.eq_ignore_ascii_case(name)).map(|&(_, c)| c)
    }

    /// Adds (or overrides) a name.
    pub fn add(&mut self, name: &str, control: ControlId) {
        self.names.push((name.to_string(), control));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_script_names_resolve() {
        let parts = PartNames::default();
        assert_eq!(parts.control("LeftEarCtrl"), Some(ControlId::LeftEar));
        assert_eq!(parts.control("leftground"), Some(ControlId::LeftLeg));
        assert_eq!(parts.control("UpperBody"), Some(ControlId::UpperBody));
        assert_eq!(parts.control("RightArmCtrl"), Some(ControlId::RightArm));
        assert_eq!(parts.control("Tail"), None);
        let mut custom = parts.clone();
        custom.add("Tail", ControlId::Head);
        custom.add("Head", ControlId::UpperBody);
        assert_eq!(custom.control("tail"), Some(ControlId::Head));
        assert_eq!(custom.control("Head"), Some(ControlId::UpperBody));
    }
}
