//! The Celtic style (thesis chapter 5; SPEC §6.1): 24 primitives of 1/2 beat, 11 routines,
//! and four internal primitives that only the ClickZigZag and Turn routines use.

use super::{FootRole, PartRule, Primitive, Routine, StyleCatalog};

/// Every Celtic primitive takes half a beat: two primitives to a beat (thesis §5.3.1).
const HALF: f64 = 0.5;

fn prim(name: &str, parts: PartRule, swaps_feet: bool, description: &str) -> Primitive {
    Primitive {
        name: name.to_string(),
        aliases: Vec::new(),
        beats: HALF,
        parts,
        object: false,
        swaps_feet,
        internal: false,
        description: description.to_string(),
    }
}

fn internal(name: &str, parts: PartRule, description: &str) -> Primitive {
    Primitive { internal: true, ..prim(name, parts, false, description) }
}

fn routine(name: &str, body: &str, description: &str) -> Routine {
    Routine {
        name: name.to_string(),
        aliases: Vec::new(),
        body: body.to_string(),
        after_last: String::new(),
        turn: false,
        description: description.to_string(),
    }
}

pub(super) fn catalog() -> StyleCatalog {
    use FootRole::{Back, Front};
    use PartRule::{Foot, None, Optional, Required};
    let primitives = vec![
        prim("CLICKHEELSIN", None, false, "feet line up side by side, rise onto the balls and click the heels"),
        prim("CLICKHEELSOUT", None, false, "after a heel click, turn the feet apart again"),
        prim(
            "CROSS",
            Required,
            false,
            "sidestep: the leg steps to the side of the front leg; the torso goes half as far",
        ),
        prim("CUTBEND", Required, false, "bend the leg so its foot is in front of the other knee, knee out"),
        prim("DROPLEG", Required, false, "lower a leg stretched out in front straight to the ground"),
        prim("DROPLEGBEHIND", Required, true, "lower a leg stretched out in front to the ground behind the other leg"),
        prim("HEELSUP", Optional, false, "rise onto the balls of the feet"),
        prim("HEELSDOWN", Optional, false, "come down from the balls of the feet onto the whole foot"),
        prim("HOP", None, false, "a jump on the spot"),
        prim("HOPFORWARD", None, false, "a jump that moves the dancer slightly forward"),
        prim("KNEEBEND", Required, false, "lift the leg with the knee bent and pointing up, close to the body"),
        prim("LIFTLEG", Required, false, "lift the leg out straight in front"),
        prim("LONGSTEP", Foot(Front), false, "a long step forward and slightly to the side by the front foot"),
        prim("SHORTHOP", None, false, "a lower jump on the spot than HOP"),
        prim("SLIDEBEHINDSTEP", Foot(Back), false, "slide the back foot in behind the front foot (after LONGSTEP)"),
        prim("STAMP", Required, false, "lift a leg slightly, knee bent, and stamp it down"),
        prim("STAMPDOWN", Required, false, "lower a slightly raised leg to the ground"),
        prim("STEPFORWARD", Foot(Back), true, "the back foot steps forward in front of the front foot"),
        prim("STEPBACK", Foot(Front), true, "the front foot steps back behind the back foot"),
        prim("SWINGHEELSIN", None, false, "turn the heels in towards each other without touching"),
        prim("SWINGHEELSOUT", None, false, "turn the heels back out to the Celtic position"),
        prim("TAPOUT", Required, false, "tap the foot forward along the ground in a convex arc"),
        prim("TAPBACK", Required, true, "tap the foot back behind the other leg in a convex arc"),
        prim("WAIT", None, false, "stand still"),
        internal(
            "RESTOREFEET",
            None,
            "ClickZigZag's last half beat: feet back from side by side to the Celtic position",
        ),
        internal(
            "TURNLIFT",
            Foot(Back),
            "Turn, first half beat: lift the back leg, front foot onto its ball, torso leads",
        ),
        internal(
            "TURNPIVOT",
            Foot(Front),
            "Turn, second half beat: rotate the body N x 90 degrees around the front foot",
        ),
        internal("TURNLOWER", Foot(Back), "Turn, last half beat: torso back, front heel down, lower the back leg"),
    ];
    let routines = vec![
        Routine {
            after_last: "RESTOREFEET;".to_string(),
            ..routine(
                "CLICKZIGZAG",
                "CLICKHEELSIN; CLICKHEELSOUT;",
                "heel clicks, 1 beat each, plus 1/2 beat after the last to restore the feet",
            )
        },
        routine("CUT", "CUTBEND: Front; (HOP); STAMPDOWN: Front;", "cut jump on the front leg, 1 beat"),
        routine("CUTBACK", "CUTBEND: Back; (HOP); STAMPDOWN: Back;", "cut jump on the back leg, 1 beat"),
        routine(
            "FRONTCLICKJUMP",
            "STAMP: Back; LIFTLEG: Front; LIFTLEG: Back; (HOP); (DROPLEG: Front); DROPLEG: Back;",
            "scissor-kick jump with a heel click in mid-air, 2 beats",
        ),
        routine(
            "JUMPBACK",
            "LIFTLEG: Front; DROPLEGBEHIND: Front; (HOPFORWARD);",
            "the front leg swings up and lands behind: the feet swap, 1 beat",
        ),
        routine(
            "KNEEBENDHOP",
            "LIFTLEG: Front; KNEEBEND: Front; (HOP); STAMPDOWN: Front;",
            "lift, bend the knee up while hopping, put the foot down, 1.5 beats",
        ),
        // TAPBACK swaps the feet, so the original front foot is the back one when it stamps down.
        // The thesis's pseudo code starts SHORTHOP 2 steps after TAPBACK: two rests.
        routine(
            "SHUFFLEHOPBACK",
            "TAPOUT: Front; TAPBACK: Front; (^^SHORTHOP); STAMPDOWN: Back;",
            "tap out, tap back behind while hopping, stamp down: the feet swap, 1.5 beats",
        ),
        routine(
            "SIDESTEP",
            "CROSS: Front; CROSS: Back;",
            "the front leg steps to its side and the back leg follows, 1 beat",
        ),
        routine("SLIDINGSTEP", "LONGSTEP: Front; SLIDEBEHINDSTEP: Back;", "a long diagonal step and slide, 1 beat"),
        Routine {
            turn: true,
            ..routine(
                "TURN",
                "TURNLIFT: Back; TURNPIVOT: Front; TURNLOWER: Back;",
                "TURN: Left|Right N: lift the back leg, turn N quarter turns on the front foot, lower, 1.5 beats",
            )
        },
        routine("ZIGZAG", "SWINGHEELSIN; SWINGHEELSOUT;", "heels swing in and out, 1 beat"),
    ];
    StyleCatalog {
        name: "celtic".to_string(),
        body_parts: vec!["LeftLeg".to_string(), "RightLeg".to_string()],
        primitives,
        routines,
    }
}
