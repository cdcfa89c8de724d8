//! Beats and dynamics changes from each song's clock.

use bevy::prelude::*;

use super::{DynamicsChanged, SongBeat};
use crate::analysis::BeatMap;
use crate::announce::announce;
use crate::song::{BeatSource, SongClock, SongPlayer};

/// The dynamics level a song last reported (0 before the first).
#[derive(Component, Reflect, Clone, Copy, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct ReportedLevel(pub u8);

/// Announces a [`SongBeat`] for every beat the song played since the last frame (however
/// long the frame; none for the beats a seek skips) and a [`DynamicsChanged`] when its level
/// changes.
pub(crate) fn announce_beats(
    mut commands: Commands,
    beat_maps: Res<Assets<BeatMap>>,
    songs: Query<(Entity, &SongPlayer, &SongClock, Option<&ReportedLevel>)>,
    mut beats: MessageWriter<SongBeat>,
    mut dynamics: MessageWriter<DynamicsChanged>,
) {
    for (song, player, clock, reported) in &songs {
        let BeatSource::Map(handle) = &player.beats else { continue };
        let Some(map) = beat_maps.get(handle) else { continue };
        let (from, to) = (clock.previous_seconds(), clock.seconds());
        if to > from && !clock.jumped() {
            let first = map.beats.partition_point(|b| b.time <= from);
            let last = map.beats.partition_point(|b| b.time <= to);
            for (index, beat) in map.beats.iter().enumerate().take(last).skip(first) {
                let beat =
                    SongBeat { song, index, time: beat.time, strong: beat.strong, bar: beat.bar, in_bar: beat.in_bar };
                announce(&mut beats, &mut commands, beat);
            }
        }
        let level = map.dynamics.level_at(to.max(0.0));
        let previous = reported.map_or(0, |r| r.0);
        if level != previous {
            if previous != 0 {
                announce(&mut dynamics, &mut commands, DynamicsChanged { song, level, previous });
            }
            commands.entity(song).insert(ReportedLevel(level));
        }
    }
}
