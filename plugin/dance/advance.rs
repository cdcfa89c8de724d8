//! Moving every dancer to the song's current time: sample its timeline into its
//! controls, update its foot state, and report moves that started or ended.

use bevy::prelude::*;

use super::{Choreography, DanceOnHold, Dancer, DancerControls, MoveEnded, MoveRef, MoveStarted};
use crate::announce::announce;
use crate::choreo::{FootState, Timeline};
use crate::motion::{BodyDims, Controls};
use crate::song::{SongClock, SongPlayer, SongSpawnOrder};

/// How far a waiting dancer's toes turn out, radians.
const WAITING_TURN_OUT: f32 = 0.25;

/// Dancers on hold pick the dance up where the song is when they are released, without
/// reporting the moves they missed.
pub(crate) fn hold_dancers(mut held: Query<&mut Choreography, With<DanceOnHold>>) {
    for mut choreography in &mut held {
        choreography.fresh = true;
    }
}

/// What advancing a dancer reads and writes (its foot state arrives with its first timeline).
type DancingDancer =
    (Entity, &'static Dancer, &'static mut Choreography, &'static mut DancerControls, Option<&'static mut FootState>);

/// Samples each dancer's timeline at its song's time. Allocates nothing per frame.
pub(crate) fn advance_dancers(
    mut commands: Commands,
    order: Res<SongSpawnOrder>,
    songs: Query<&SongClock, With<SongPlayer>>,
    mut dancers: Query<DancingDancer, Without<DanceOnHold>>,
    mut started: MessageWriter<MoveStarted>,
    mut ended: MessageWriter<MoveEnded>,
) {
    let first_song = order.first();
    for (entity, dancer, mut choreography, mut controls, feet) in &mut dancers {
        let clock = dancer.followed_song(first_song).and_then(|song| songs.get(song).ok());
        // Until it has a song and a compiled dance (the beat map may still be being
        // analysed) a dancer stands.
        let stand = |controls: &mut DancerControls| {
            controls.0 = Controls::standing(&BodyDims::from_leg_length(dancer.leg_length), WAITING_TURN_OUT);
        };
        let Some(clock) = clock else {
            stand(&mut controls);
            continue;
        };
        let (time, previous) = (clock.grid_seconds(), clock.previous_grid_seconds());
        let choreography = &mut *choreography;
        take_pending_at_boundary(choreography, time);
        let Some(timeline) = choreography.timeline.clone() else {
            stand(&mut controls);
            continue;
        };
        if choreography.fresh || clock.jumped() || time < previous {
            // A new dance, or a seek: start counting from here without reporting the past.
            let baseline = if choreography.fresh && !clock.jumped() && time >= previous { previous } else { time };
            set_baseline(choreography, &timeline, baseline);
        }
        let current = timeline.move_index_at(time);
        let first_new = choreography.current.map_or(0, |i| i + 1);
        if let Some(last) = current {
            for index in first_new..=last {
                let dance_move = MoveRef { timeline: timeline.clone(), index };
                announce(&mut started, &mut commands, MoveStarted { dancer: entity, dance_move });
            }
        }
        choreography.current = current;
        // Moves end in timeline order once their end time has passed.
        while let Some(m) = timeline.moves.get(choreography.next_to_end) {
            if m.end > time || current.is_none_or(|c| choreography.next_to_end > c) {
                break;
            }
            let dance_move = MoveRef { timeline: timeline.clone(), index: choreography.next_to_end };
            announce(&mut ended, &mut commands, MoveEnded { dancer: entity, dance_move });
            choreography.next_to_end += 1;
        }
        timeline.sample_with(time, &mut choreography.cursor, &mut controls.0);
        // The foot state arrives with the dancer's first timeline.
        if let Some(mut feet) = feet {
            *feet = timeline.foot_state_at(time);
        }
        choreography.time = time;
    }
}

fn set_baseline(choreography: &mut Choreography, timeline: &Timeline, time: f64) {
    choreography.current = timeline.move_index_at(time);
    choreography.next_to_end = timeline.moves.partition_point(|m| m.start <= time && m.end <= time);
    choreography.fresh = false;
}

/// A recompiled dance (hot reload) replaces the old one once the current move is over,
/// so no move is cut in the middle.
fn take_pending_at_boundary(choreography: &mut Choreography, time: f64) {
    let Some(pending) = choreography.pending.clone() else { return };
    let at_boundary = match (&choreography.timeline, choreography.current) {
        (Some(timeline), Some(index)) => {
            let m = &timeline.moves[index];
            time >= m.end.max(m.slot_end) || time < m.start
        }
        _ => true,
    };
    if at_boundary {
        choreography.timeline = Some(pending);
        choreography.pending = None;
        // Moves of the new dance that started before now are not reported.
        choreography.fresh = true;
    }
}
