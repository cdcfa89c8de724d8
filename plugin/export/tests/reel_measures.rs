//! The bundled troupe, baked at 60 fps, dances the whole reel on its beats: what
//! `dance_report` checks, held for every character (the reel's true beats, dynamics level 3).

use super::reel;
use crate::choreo::PrimitiveRegistry;
use crate::export::{bake, measure};

#[test]
fn every_character_of_the_bundled_troupe_dances_the_whole_song_on_the_beat() {
    let show = reel();
    let registry = PrimitiveRegistry::celtic();
    let slides = |m: &crate::choreo::TimedMove| registry.get(&m.name).is_some_and(|p| p.slides_foot());
    for dancer in &show.dancers {
        let clip = bake(&dancer.timeline, show.duration, 60.0).expect("bakes");
        let m = measure(&clip, &dancer.timeline, &show.beats, &slides);
        let who = format!("character {}: {m:?}", dancer.id);
        assert_eq!(m.beats, 137, "{who}");
        assert!(m.danced_share() >= 0.95, "{who}");
        assert!(m.beat_align_score >= 0.25, "{who}");
        assert!(m.strikes > 150 && m.strikes_on_grid_share() >= 0.8, "{who}");
        assert!(m.planted_drift <= 0.001 && m.lowest_foot >= -0.001 && m.backward_knee <= 0.01, "{who}");
        assert!(m.idle.is_empty(), "{who}");
    }
}
