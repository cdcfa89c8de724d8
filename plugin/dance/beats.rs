//! Beat and dynamics messages from each song's clock.

use bevy::prelude::*;

use super::{BeatMessage, DynamicsMessage};
use crate::analysis::BeatMap;
use crate::song::{BeatSource, SongClock, SongPlayer};

/// The dynamics level a song last reported.
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct ReportedLevel(pub u8);

/// Sends a [`BeatMessage`] for every beat the song passed since the last frame
/// (none for the beats a seek skips) and a [`DynamicsMessage`] when its level changes.
pub(crate) fn send_beat_messages(
    mut commands: Commands,
    beat_maps: Res<Assets<BeatMap>>,
    songs: Query<(Entity, &SongPlayer, &SongClock, Option<&ReportedLevel>)>,
    mut beats: MessageWriter<BeatMessage>,
    mut dynamics: MessageWriter<DynamicsMessage>,
) {
    for (song, player, clock, reported) in &songs {
        let BeatSource::Map(handle) = &player.beats else { continue };
        let Some(map) = beat_maps.get(handle) else { continue };
        let (from, to) = (clock.previous_seconds(), clock.seconds());
        if to > from && to - from < 0.3 {
            let first = map.beats.partition_point(|b| b.time <= from);
            let last = map.beats.partition_point(|b| b.time <= to);
            for (index, beat) in map.beats.iter().enumerate().take(last).skip(first) {
                beats.write(BeatMessage {
                    song,
                    index,
                    time: beat.time,
                    strong: beat.strong,
                    bar: beat.bar,
                    in_bar: beat.in_bar,
                });
            }
        }
        let level = map.dynamics.level_at(to.max(0.0));
        let previous = reported.map_or(0, |r| r.0);
        if level != previous {
            if previous != 0 {
                dynamics.write(DynamicsMessage { song, level, previous });
            }
            commands.entity(song).insert(ReportedLevel(level));
        }
    }
}
