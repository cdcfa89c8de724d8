//! The hip-hop style (thesis chapter 4; SPEC §6.2): ten major primitives that `.groove`
//! scripts name, and nine minor ones the major ones are built from. One movement takes one beat
//! interval; the two-beat moves go down on one beat and come back up on the next.

use super::{PartRule, Primitive, StyleCatalog};

fn major(name: &str, beats: f64, description: &str) -> Primitive {
    Primitive {
        name: name.to_string(),
        aliases: Vec::new(),
        beats,
        parts: PartRule::Control,
        object: false,
        swaps_feet: false,
        internal: false,
        description: description.to_string(),
    }
}

fn minor(name: &str, beats: f64, description: &str) -> Primitive {
    Primitive { internal: true, ..major(name, beats, description) }
}

pub(super) fn catalog() -> StyleCatalog {
    let primitives = vec![
        major("BEND", 2.0, "rotate a body part forward and down on one beat, back up on the next"),
        Primitive {
            object: true,
            ..major("DRUM", 2.0, "hit the drum object on one beat (raising the body if out of reach), away on the next")
        },
        major("HEADBOB", 2.0, "a small forward nod on one beat, back on the next"),
        major("JUMP", 1.0, "bend the knees, jump, land bending the knees, straighten (phase pi..4pi)"),
        major("LIFT", 1.0, "lift a body part by a height and lower it again"),
        major("SWAY", 1.0, "swing the body part out and up to one side, then to the other"),
        major("TAP", 2.0, "rotate up about the x axis on one beat, back down on the next"),
        Primitive {
            object: true,
            aliases: vec!["THROW".to_string()],
            ..major("THROWOBJECT", 1.0, "toss the object straight up from the hand and catch it with the same hand")
        },
        major("TWIST", 1.0, "rotate the body part 30 degrees about the y axis and back"),
        major("UPDOWN", 2.0, "rise to a height on one beat, go down on the next; pairs move same or alternate"),
        minor("AWAYDRUM", 1.0, "DRUM, second beat: the arm moves back from the drum"),
        minor("DOWNHEAD", 1.0, "HEADBOB, first beat: rotate the head down"),
        minor("LIMBDOWN", 0.5, "THROWOBJECT, second half: the arm gives slightly as it catches"),
        minor("LIMBUP", 0.5, "THROWOBJECT, first half: dip and swing the arm up to release"),
        minor("TAPDOWN", 1.0, "TAP, second beat: bring the foot back down flat"),
        minor("TAPUP", 1.0, "TAP, first beat: rotate the toes up onto the heel"),
        minor(
            "THROWFLIGHT",
            1.0,
            "the thesis's minor Throw: the object's ballistic flight with 1-2 spins, time-scaled to the interval",
        ),
        minor("TOWARDSDRUM", 1.0, "DRUM, first beat: move the arm so the stick in the hand hits the drum"),
        minor("UPHEAD", 1.0, "HEADBOB, second beat: rotate the head back up"),
    ];
    StyleCatalog { name: "hiphop".to_string(), body_parts: Vec::new(), primitives, routines: Vec::new() }
}
