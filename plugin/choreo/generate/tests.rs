use super::*;
use crate::choreo::{PrimitiveRegistry, compile_troupe};

/// A minute at 120 BPM in 4/4 with no structure: phrases of four bars, one section.
fn song() -> BeatMap {
    BeatMap::constant_tempo(120.0, 60.0, 0.5, 4)
}

fn options(relation: Relation, dancers: u32, seed: u64) -> GenerateOptions {
    GenerateOptions { dancers, seed, relation, ..GenerateOptions::default() }
}

#[test]
fn the_same_seed_writes_the_same_bytes_and_another_seed_another_dance() {
    let map = song();
    let write = |seed| generate(&map, "song", &options(Relation::Variation, 3, seed));
    let (a, b, c) = (write(7), write(7), write(8));
    assert_eq!((&a.troupe, &a.dances), (&b.troupe, &b.dances));
    assert_ne!(a.dances, c.dances);
}

#[test]
fn the_mirrored_half_of_the_troupe_dances_the_mirror_image() {
    let map = song();
    let generated = generate(&map, "song", &options(Relation::Mirror, 5, 3));
    // Five dancers: the middle one and those before it as written, the last two mirrored.
    let mirrored: Vec<bool> =
        generated.troupe.lines().filter(|l| l.contains("LOCATOR")).map(|l| l.contains("MIRROR: on")).collect();
    assert_eq!(mirrored, [false, false, false, true, true]);
    let resolved = generated.resolve(&StyleRegistry::builtin());
    assert!(resolved.diagnostics.is_empty(), "{:?}", resolved.diagnostics);
    let characters = compile_troupe(&resolved.value, &map, &PrimitiveRegistry::celtic(), &Default::default());
    assert!(characters.iter().all(|c| c.warnings.is_empty()));
    let (written, mirror) = (&characters[0].timeline, &characters[4].timeline);
    let mut asymmetric = 0;
    for k in 0..240 {
        let t = 0.5 + f64::from(k) * 0.25;
        let (a, b) = (written.sample(t), mirror.sample(t));
        assert_eq!(b, a.mirrored(), "at {t} s");
        let (feet, mirrored_feet) = (written.foot_state_at(t), mirror.foot_state_at(t));
        assert_eq!(mirrored_feet, feet.mirrored(), "at {t} s");
        assert_eq!(mirrored_feet.front, feet.front.other());
        asymmetric += usize::from(a.mirrored() != a);
    }
    // One foot in front, steps to a side: most of the time a pose is not its own mirror image.
    assert!(asymmetric > 120, "{asymmetric} of 240 poses differ from their mirror image");
}
