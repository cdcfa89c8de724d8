//! Which foot is in front, where the feet stand, which are in the air and the current
//! dynamics level: the Celtic constraints (thesis §5.4) are checked against this.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use crate::motion::Side;

/// Where a foot stands (or will stand once it is put down): the floor point under its
/// ankle and the direction its toes point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlantedFoot {
    /// The floor point under the ankle, stage space in metres (`y = 0`).
    pub position: Vec3,
    /// Where the toes point, turn-out included: yaw about +Y in radians, 0 points along +Z.
    pub yaw: f32,
}

/// The dancer's feet at a move boundary.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FootState {
    /// The foot in front in the Celtic position.
    pub front: Side,
    /// Each foot's planted spot, `[left, right]`.
    pub planted: [PlantedFoot; 2],
    /// Whether each foot is off the floor, `[left, right]`.
    pub airborne: [bool; 2],
    /// The dynamics level (1..=5) at the latest move start.
    pub level: u8,
    /// The dancer's facing (yaw about +Y; 0 faces +Z).
    pub facing: f32,
    /// The level of the LiftLeg that raised each leg (DropLeg/DropLegBehind reuse it).
    pub lift_level: [Option<u8>; 2],
    /// The level of the latest LongStep (SlideBehindStep reuses it).
    pub long_step_level: Option<u8>,
    /// Each foot's Crosses out, `[left, right]`: a Cross back the other way takes the level
    /// of the latest one (so out and back at two loudness levels end where they began).
    pub crosses_out: [CrossesOut; 2],
    /// Where the Celtic position was centred before ClickHeelsIn lined the feet up side
    /// by side (ClickZigZag's RestoreFeet goes back there).
    pub stance_centre: Option<Vec3>,
}

/// How many Crosses out a foot remembers; a Cross back beyond them uses its own level.
const CROSS_MEMORY: usize = 16;

/// The Crosses a foot has stepped out one way and not yet back: the way and each one's
/// dynamics level, the latest last.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CrossesOut {
    /// The way they went, a unit vector on the floor (zero when there are none).
    towards: Vec3,
    levels: [u8; CROSS_MEMORY],
    count: u8,
}

impl CrossesOut {
    /// The level a Cross `towards` (a unit vector) at `level` steps with: a Cross back takes
    /// the latest Cross out's level; any other is remembered as a Cross out.
    pub fn step(&mut self, towards: Vec3, level: u8) -> u8 {
        if self.count > 0 && self.towards.dot(towards) < 0.0 {
            self.count -= 1;
            return self.levels[usize::from(self.count)];
        }
        if usize::from(self.count) == CROSS_MEMORY {
            self.levels.copy_within(1.., 0);
            self.count -= 1;
        }
        self.towards = towards;
        self.levels[usize::from(self.count)] = level;
        self.count += 1;
        level
    }

    fn mirrored(&self) -> Self {
        Self { towards: Vec3::new(-self.towards.x, self.towards.y, self.towards.z), ..*self }
    }
}

impl FootState {
    /// The foot behind.
    pub fn back(&self) -> Side {
        self.front.other()
    }

    /// The planted spot of a foot.
    pub fn foot(&self, side: Side) -> &PlantedFoot {
        &self.planted[side.index()]
    }

    /// Whether a foot is off the floor.
    pub fn is_airborne(&self, side: Side) -> bool {
        self.airborne[side.index()]
    }

    /// The state seen in a mirror on the dancer's centre plane (`x = 0`), as
    /// [`Controls::mirrored`](crate::motion::Controls::mirrored) sees the pose: the other
    /// foot in front, the feet's places and records swapped, positions' `x` and yaws negated.
    pub fn mirrored(&self) -> Self {
        let flip = |v: Vec3| Vec3::new(-v.x, v.y, v.z);
        let foot = |f: &PlantedFoot| PlantedFoot { position: flip(f.position), yaw: -f.yaw };
        let [left, right] = &self.planted;
        Self {
            front: self.front.other(),
            planted: [foot(right), foot(left)],
            airborne: [self.airborne[1], self.airborne[0]],
            facing: -self.facing,
            lift_level: [self.lift_level[1], self.lift_level[0]],
            crosses_out: [self.crosses_out[1].mirrored(), self.crosses_out[0].mirrored()],
            stance_centre: self.stance_centre.map(flip),
            ..*self
        }
    }
}
