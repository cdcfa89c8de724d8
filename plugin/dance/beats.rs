//! Beats and dynamics changes from each song's clock.

use bevy::prelude::*;

use super::{DynamicsChanged, SectionStarted, SongBeat};
use crate::analysis::BeatMap;
use crate::announce::announce;
use crate::song::{BeatSource, LiveBeats, SongClock, SongPlayer};

/// The dynamics level a song last reported (0 before the first).
#[derive(Component, Reflect, Clone, Copy, Debug, Default)]
#[reflect(Component, Debug, Clone, Default)]
pub struct ReportedLevel(pub u8);

/// What announcing a song's beats reads (and a live song's tracker, whose played beats it takes).
type AnnouncingSong =
    (Entity, &'static SongPlayer, &'static SongClock, Option<&'static ReportedLevel>, Option<&'static mut LiveBeats>);

/// Announces a [`SongBeat`] for every beat the song played since the last frame (however
/// long the frame; none for the beats a seek skips), a [`SectionStarted`] on the first beat of
/// each section of the song's structure, and a [`DynamicsChanged`] when its level changes.
/// A live song's beats are the ones its tracker heard, announced as they are played.
pub(crate) fn announce_beats(
    mut commands: Commands,
    beat_maps: Res<Assets<BeatMap>>,
    mut songs: Query<AnnouncingSong>,
    mut beats: MessageWriter<SongBeat>,
    mut dynamics: MessageWriter<DynamicsChanged>,
    mut sections: MessageWriter<SectionStarted>,
) {
    for (song, player, clock, reported, live) in &mut songs {
        if let Some(mut live) = live.filter(|_| matches!(player.beats, BeatSource::Live)) {
            for (index, beat) in live.take_played(clock.seconds()) {
                let bar_length = u64::from(beat.beats_per_bar.max(1));
                let beat = SongBeat {
                    song,
                    index: index as usize,
                    time: beat.time,
                    strong: beat.bar_position % 2 == 0,
                    bar: (index / bar_length) as u32,
                    in_bar: beat.bar_position + 1,
                };
                announce(&mut beats, &mut commands, beat);
            }
            let level = live.level();
            report_level(&mut commands, &mut dynamics, song, level, reported);
            continue;
        }
        let BeatSource::Map(handle) = &player.beats else { continue };
        let Some(map) = beat_maps.get(handle) else { continue };
        let (from, to) = (clock.previous_seconds(), clock.seconds());
        if to > from && !clock.jumped() {
            let first = map.beats.partition_point(|b| b.time <= from);
            let last = map.beats.partition_point(|b| b.time <= to);
            for (index, beat) in map.beats.iter().enumerate().take(last).skip(first) {
                // The first beat of a section's first bar starts the section.
                let first_of_bar = index == 0 || map.beats[index - 1].bar != beat.bar;
                let structure = &map.structure;
                if let Some(k) =
                    structure.sections.iter().position(|s| s.first_bar == beat.bar).filter(|_| first_of_bar)
                {
                    let section = &structure.sections[k];
                    let energy = structure.section_energy(section);
                    let started = SectionStarted {
                        song,
                        index: k,
                        label: section.label.clone(),
                        first_bar: section.first_bar,
                        bars: section.bars,
                        energy,
                    };
                    announce(&mut sections, &mut commands, started);
                }
                let beat =
                    SongBeat { song, index, time: beat.time, strong: beat.strong, bar: beat.bar, in_bar: beat.in_bar };
                announce(&mut beats, &mut commands, beat);
            }
        }
        report_level(&mut commands, &mut dynamics, song, Some(map.dynamics.level_at(to.max(0.0))), reported);
    }
}

/// Announces a change of the song's level (not its first).
fn report_level(
    commands: &mut Commands,
    dynamics: &mut MessageWriter<DynamicsChanged>,
    song: Entity,
    level: Option<u8>,
    reported: Option<&ReportedLevel>,
) {
    let Some(level) = level else { return };
    let previous = reported.map_or(0, |r| r.0);
    if level != previous {
        if previous != 0 {
            announce(dynamics, commands, DynamicsChanged { song, level, previous });
        }
        commands.entity(song).insert(ReportedLevel(level));
    }
}
