//! Dancers from a troupe, driven by the song clock.

use bevy::prelude::*;
use bevy_music_dance::analysis::BeatMap;
use bevy_music_dance::prelude::*;

use crate::support::{app, assert_controls_match_timeline, song_clock, spawn_reel_with_true_beats, wait_until};

/// The bundled song with its true beats, and dancers for characters 1, 2 and 4 of
/// the demo troupe (4 dances 2's dance two beats late); waits until all dance.
fn troupe_scene(app: &mut App) -> (Entity, Vec<Entity>, BeatMap) {
    let (song, map) = spawn_reel_with_true_beats(app);
    let server = app.world().resource::<AssetServer>().clone();
    let troupe: Handle<Troupe> = server.load("troupes/reel.troupe");
    let dancers = [1, 2, 4]
        .into_iter()
        .enumerate()
        .map(|(k, id)| {
            let place = Transform::from_xyz(k as f32 * 1.5, 0.0, 0.0);
            app.world_mut().spawn((Dancer::character(troupe.clone(), id), place)).id()
        })
        .collect::<Vec<_>>();
    wait_until(app, |app| {
        let all = dancers.iter().all(|&d| app.world().get::<Choreography>(d).unwrap().timeline().is_some());
        all && song_clock(app, song).is_playing()
    });
    (song, dancers, map)
}

#[test]
fn troupe_follows_the_song_with_beats_and_moves_reported() {
    let mut app = app();
    let (song, dancers, map) = troupe_scene(&mut app);
    let timelines: Vec<_> =
        dancers.iter().map(|&d| app.world().get::<Choreography>(d).unwrap().timeline().unwrap().clone()).collect();
    assert!(!std::sync::Arc::ptr_eq(&timelines[1], &timelines[2]), "the canon has its own timeline");
    let mut beats_seen = Vec::new();
    let mut started: Vec<Vec<usize>> = vec![Vec::new(); dancers.len()];
    let mut previous = song_clock(&app, song).seconds();
    for _ in 0..1200 {
        app.update();
        let now = song_clock(&app, song).seconds();
        assert_controls_match_timeline(&app, song, &dancers);
        for beat in app.world().resource::<Messages<SongBeat>>().iter_current_update_messages() {
            assert!(
                beat.time > previous && beat.time <= now,
                "beat {} at {} outside ({previous}, {now}]",
                beat.index,
                beat.time
            );
            beats_seen.push(*beat);
        }
        for message in app.world().resource::<Messages<MoveStarted>>().iter_current_update_messages() {
            let k = dancers.iter().position(|&d| d == message.dancer).unwrap();
            let start = message.dance_move.timed_move().start;
            assert!(start > previous - 1e-9 && start <= now, "move {} starts at {start}", message.dance_move.name());
            started[k].push(message.dance_move.index);
        }
        previous = now;
    }
    assert!(previous > 19.9);
    // Once per beat, in order, with the map's strong/weak labels.
    let expected: Vec<usize> =
        map.beats.iter().enumerate().filter(|(_, b)| b.time <= previous).map(|(i, _)| i).collect();
    let got: Vec<usize> = beats_seen.iter().map(|b| b.index).collect();
    assert_eq!(got, expected[expected.len() - got.len()..].to_vec());
    assert!(got.len() >= 36);
    for beat in &beats_seen {
        assert_eq!(beat.strong, map.beats[beat.index].strong);
    }
    // Every move that started in the run was reported once, in timeline order.
    for (k, indices) in started.iter().enumerate() {
        assert!(!indices.is_empty());
        assert!(indices.windows(2).all(|w| w[1] == w[0] + 1), "dancer {k}: {indices:?}");
        let last = timelines[k].move_index_at(previous).unwrap();
        assert_eq!(*indices.last().unwrap(), last);
    }
}

#[test]
fn pausing_freezes_and_seeking_moves_dancers() {
    let mut app = app();
    let (song, dancers, _) = troupe_scene(&mut app);
    for _ in 0..120 {
        app.update();
    }
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().pause();
    app.update();
    let frozen = app.world().get::<DancerControls>(dancers[0]).unwrap().0;
    for _ in 0..60 {
        app.update();
        let now = &app.world().get::<DancerControls>(dancers[0]).unwrap().0;
        assert_eq!(now.left_leg.position, frozen.left_leg.position);
        assert_eq!(now.upper_body.position, frozen.upper_body.position);
    }
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().resume();
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().seek(30.0);
    app.update();
    assert!((song_clock(&app, song).seconds() - 30.0).abs() < 0.05);
    assert_controls_match_timeline(&app, song, &dancers);
}

#[test]
fn joints_carry_the_solved_pose() {
    let mut app = app();
    let (_, dancers, _) = troupe_scene(&mut app);
    for _ in 0..90 {
        app.update();
    }
    let rig = app.world().get::<bevy_music_dance::dance::DancerRig>(dancers[0]).unwrap().clone();
    let pose = app.world().get::<DancerPose>(dancers[0]).unwrap().0.clone();
    assert_eq!(rig.joints.len(), rig.rig.skeleton().joints.len());
    assert_eq!(pose.len(), rig.joints.len());
    // Against an independent solve of the dance at the dancer's time: full transforms, so a
    // pose that lost its IK rotations (most translations are fixed rest offsets) fails.
    let choreography = app.world().get::<Choreography>(dancers[0]).unwrap();
    let expected = rig.rig.solve(&choreography.timeline().unwrap().sample(choreography.time()));
    assert!(expected.local.iter().any(|l| l.rotation.to_array()[3].abs() < 0.999), "some joint is bent");
    for ((joint, local), want) in rig.joints.iter().zip(&pose).zip(&expected.local) {
        let transform = app.world().get::<Transform>(*joint).unwrap();
        assert_eq!(local, want);
        assert!((transform.translation - Vec3::from_array(want.translation.to_array())).length() < 1e-6);
        let rotation = Quat::from_array(want.rotation.to_array());
        assert!(transform.rotation.dot(rotation).abs() > 1.0 - 1e-6, "{transform:?} vs {want:?}");
    }
    let names: Vec<String> = rig.joints.iter().map(|&j| app.world().get::<Name>(j).unwrap().to_string()).collect();
    assert_eq!(names.len(), rig.rig.skeleton().joints.len());
}

#[test]
fn dancers_of_different_sizes_are_each_solved_with_their_own_rig() {
    let mut app = app();
    spawn_reel_with_true_beats(&mut app);
    let troupe: Handle<Troupe> = app.world().resource::<AssetServer>().load("troupes/reel.troupe");
    // Seven dancers, so the solve's groups of four are cut by rig changes and by the end.
    let sizes = [0.8, 0.9, 0.9, 0.8, 1.0, 0.9, 0.9];
    let dancers: Vec<Entity> = sizes
        .iter()
        .enumerate()
        .map(|(k, &leg)| {
            app.world_mut().spawn(Dancer::character(troupe.clone(), [1, 2, 4][k % 3]).with_leg_length(leg)).id()
        })
        .collect();
    wait_until(&mut app, |app| {
        dancers.iter().all(|&d| app.world().get::<Choreography>(d).unwrap().timeline().is_some())
    });
    for _ in 0..30 {
        app.update();
    }
    for (&dancer, leg) in dancers.iter().zip(sizes) {
        let rig = app.world().get::<bevy_music_dance::dance::DancerRig>(dancer).unwrap().rig.clone();
        assert_eq!(rig.skeleton().dims.leg, leg);
        let controls = app.world().get::<DancerControls>(dancer).unwrap().0;
        let mut expected = vec![bevy_music_dance::motion::JointTransform::IDENTITY; rig.skeleton().joints.len()];
        rig.solve_local_into(&controls, &mut expected);
        assert_eq!(app.world().get::<DancerPose>(dancer).unwrap().0, expected, "dancer with {leg} m legs");
    }
}

#[test]
fn a_groove_dancer_moves_on_the_beats_of_its_mapping_script() {
    let mut app = app();
    let (song, map) = spawn_reel_with_true_beats(&mut app);
    let server = app.world().resource::<AssetServer>().clone();
    let dancer = app.world_mut().spawn(Dancer::groove(server.load("grooves/party.groove"))).id();
    wait_until(&mut app, |app| {
        app.world().get::<Choreography>(dancer).unwrap().timeline().is_some() && song_clock(app, song).is_playing()
    });
    let timeline = app.world().get::<Choreography>(dancer).unwrap().timeline().unwrap().clone();
    assert!(timeline.moves.iter().any(|m| m.name == "HEADBOB"));
    // Every major move starts on a beat of the grid.
    for m in timeline.moves.iter().enumerate().filter(|(i, m)| m.main == *i).map(|(_, m)| m) {
        let nearest = map.beats.iter().map(|b| (b.time - m.start).abs()).fold(f64::INFINITY, f64::min);
        assert!(nearest < 1e-3, "{} at {} is {nearest} s off the beat", m.name, m.start);
    }
    for _ in 0..240 {
        app.update();
        assert_controls_match_timeline(&app, song, &[dancer]);
    }
    // The drum and both drumsticks are child entities posed by the dance.
    let props = app.world().get::<bevy_music_dance::dance::DanceProps>(dancer).unwrap().clone();
    let names: Vec<String> = props.entities.iter().map(|&e| app.world().get::<Name>(e).unwrap().to_string()).collect();
    assert_eq!(names, ["drum", "leftDrumStickGroup", "rightDrumStickGroup"]);
    let stick = app.world().get::<Transform>(props.entities[1]).unwrap().translation;
    assert_eq!(stick, Vec3::from_array(props.poses[1].position.to_array()));
    assert!(stick.y > 0.5, "the stick is held in the hand, not on the floor: {stick}");
}

#[test]
fn a_dancer_stands_until_its_dance_is_ready() {
    let mut app = app();
    let troupe: Handle<Troupe> = app.world().resource::<AssetServer>().load("troupes/reel.troupe");
    // No song yet: nothing to dance to.
    let dancer = app.world_mut().spawn(Dancer::character(troupe, 1).with_leg_length(0.8)).id();
    for _ in 0..3 {
        app.update();
    }
    assert!(app.world().get::<Choreography>(dancer).unwrap().timeline().is_none());
    let controls = app.world().get::<DancerControls>(dancer).unwrap().0;
    let dims = bevy_music_dance::motion::BodyDims::from_leg_length(0.8);
    assert!((controls.upper_body.position.y - dims.pelvis_height).abs() < 1e-6);
    let gap = controls.left_leg.position.x - controls.right_leg.position.x;
    assert!(gap > dims.hip_half_width, "feet apart under the hips: {gap}");
    assert!(controls.left_leg.position.y.abs() < 1e-6 && controls.right_leg.position.y.abs() < 1e-6);
}

#[test]
fn a_dancer_on_hold_is_the_game_s_until_released() {
    let mut app = app();
    let (song, dancers, _) = troupe_scene(&mut app);
    let held = dancers[0];
    app.world_mut().entity_mut(held).insert(DanceOnHold);
    let mut controls = app.world().get::<DancerControls>(held).unwrap().0;
    controls.locator.position = glam::Vec3::new(3.0, 0.0, -2.0);
    app.world_mut().get_mut::<DancerControls>(held).unwrap().0 = controls;
    let moves_of_held = |app: &App| {
        app.world()
            .resource::<Messages<MoveStarted>>()
            .iter_current_update_messages()
            .filter(|m| m.dancer == held)
            .count()
    };
    for _ in 0..120 {
        app.update();
        assert_eq!(moves_of_held(&app), 0, "a held dancer reports no moves");
        assert_eq!(app.world().get::<DancerControls>(held).unwrap().0, controls, "the game's controls stay");
    }
    // The others dance on meanwhile.
    assert_controls_match_timeline(&app, song, &dancers[1..]);
    let before = song_clock(&app, song).seconds();
    app.world_mut().entity_mut(held).remove::<DanceOnHold>();
    app.update();
    let now = song_clock(&app, song).seconds();
    assert_controls_match_timeline(&app, song, &dancers);
    // Only moves starting in this frame are reported, not the ones missed while held.
    for message in app.world().resource::<Messages<MoveStarted>>().iter_current_update_messages() {
        if message.dancer == held {
            let start = message.dance_move.timed_move().start;
            assert!(start > before - 1e-9 && start <= now, "missed move {start} reported at {now}");
        }
    }
}

#[test]
fn the_timeline_cache_keeps_only_what_dancers_still_dance() {
    let mut app = app();
    spawn_reel_with_true_beats(&mut app);
    let troupe: Handle<Troupe> = app.world().resource::<AssetServer>().load("troupes/reel.troupe");
    let dancer = app.world_mut().spawn(Dancer::character(troupe.clone(), 1)).id();
    let cached = |app: &App| app.world().resource::<bevy_music_dance::dance::TimelineCache>().len();
    let first = |app: &App| app.world().get::<Choreography>(dancer).unwrap().timeline().cloned();
    wait_until(&mut app, |app| first(app).is_some());
    // Weak references: the test must not keep the old timelines alive itself.
    let lead = std::sync::Arc::downgrade(&first(&app).unwrap());
    // Each switch of the dancer's part compiles a new timeline; the old ones go once the
    // dancer has taken the new one.
    for character in [2, 3, 4, 1] {
        let before = std::sync::Arc::downgrade(&first(&app).unwrap());
        app.world_mut().entity_mut(dancer).insert(Dancer::character(troupe.clone(), character));
        wait_until(&mut app, |app| {
            first(app).is_some_and(|t| !std::ptr::eq(std::sync::Arc::as_ptr(&t), before.as_ptr()))
        });
        // The move messages of the last two frames still carry the old timeline.
        for _ in 0..3 {
            app.update();
        }
        assert_eq!(cached(&app), 1, "after switching to character {character}");
        assert!(before.upgrade().is_none(), "the old timeline is gone");
    }
    assert!(lead.upgrade().is_none(), "character 1 was compiled anew");
}

/// Beats and moves announced in one update: `(beat indices, (dancer, move index) starts)`.
fn announced(app: &App) -> (Vec<usize>, Vec<(Entity, usize)>) {
    let beats = app.world().resource::<Messages<SongBeat>>().iter_current_update_messages().map(|b| b.index).collect();
    let moves = app
        .world()
        .resource::<Messages<MoveStarted>>()
        .iter_current_update_messages()
        .map(|m| (m.dancer, m.dance_move.index))
        .collect();
    (beats, moves)
}

#[test]
fn a_slow_frame_announces_what_it_played_and_a_seek_does_not() {
    use bevy::time::TimeUpdateStrategy;
    use std::time::Duration;

    let mut app = app();
    let (song, dancers, map) = troupe_scene(&mut app);
    for _ in 0..60 {
        app.update();
    }
    // A two-second hitch (a level load, a breakpoint): the song played on meanwhile.
    let before = song_clock(&app, song).seconds();
    app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs(2)));
    app.update();
    app.insert_resource(TimeUpdateStrategy::ManualDuration(Duration::from_secs_f64(crate::support::FRAME)));
    let after = song_clock(&app, song).seconds();
    assert!(after - before > 1.9, "the hitch played {before} -> {after}");
    assert!(!song_clock(&app, song).jumped());
    let (beats, moves) = announced(&app);
    let played: Vec<usize> =
        map.beats.iter().enumerate().filter(|(_, b)| b.time > before && b.time <= after).map(|(i, _)| i).collect();
    assert!(played.len() >= 3, "{played:?}");
    assert_eq!(beats, played, "every beat of the hitch is announced");
    for &dancer in &dancers {
        let timeline = app.world().get::<Choreography>(dancer).unwrap().timeline().unwrap().clone();
        let expected: Vec<(Entity, usize)> = (timeline.move_index_at(before).map_or(0, |i| i + 1)
            ..=timeline.move_index_at(after).unwrap())
            .map(|i| (dancer, i))
            .collect();
        let got: Vec<(Entity, usize)> = moves.iter().copied().filter(|(d, _)| *d == dancer).collect();
        assert_eq!(got, expected, "every move that started in the hitch is announced");
    }
    assert_controls_match_timeline(&app, song, &dancers);

    // A seek of the same length skips what lies between: nothing of it is announced.
    let from = song_clock(&app, song).seconds();
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().seek(from + 1.0);
    app.update();
    assert!(song_clock(&app, song).jumped());
    assert_eq!(announced(&app), (Vec::new(), Vec::new()));
}

/// What the observers saw: beat indices, and (dancer, move index) of moves started and ended.
type Observed = (Vec<usize>, Vec<(Entity, usize)>, Vec<(Entity, usize)>);

#[test]
fn every_moment_is_a_message_and_an_event_on_its_entity() {
    use std::sync::{Arc, Mutex};

    let mut app = app();
    let (song, dancers, _) = troupe_scene(&mut app);
    let observed: Arc<Mutex<Observed>> = Arc::default();
    let seen = observed.clone();
    app.world_mut().entity_mut(song).observe(move |beat: On<SongBeat>| seen.lock().unwrap().0.push(beat.index));
    for &dancer in &dancers {
        let (starts, ends) = (observed.clone(), observed.clone());
        app.world_mut().entity_mut(dancer).observe(move |started: On<MoveStarted>| {
            starts.lock().unwrap().1.push((started.event_target(), started.dance_move.index));
        });
        app.world_mut().entity_mut(dancer).observe(move |ended: On<MoveEnded>| {
            ends.lock().unwrap().2.push((ended.dancer, ended.dance_move.index));
        });
    }
    let (mut beats, mut starts, mut ends) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..300 {
        app.update();
        let (b, s) = announced(&app);
        beats.extend(b);
        starts.extend(s);
        let world = app.world();
        ends.extend(
            world
                .resource::<Messages<MoveEnded>>()
                .iter_current_update_messages()
                .map(|m| (m.dancer, m.dance_move.index)),
        );
    }
    assert!(beats.len() >= 8 && starts.len() >= 8 && ends.len() >= 8);
    let observed = observed.lock().unwrap();
    assert_eq!((&observed.0, &observed.1, &observed.2), (&beats, &starts, &ends));
}

#[test]
fn a_dancer_whose_legs_change_gets_a_skeleton_of_the_new_size() {
    let mut app = app();
    let (song, dancers, _) = troupe_scene(&mut app);
    for _ in 0..10 {
        app.update();
    }
    let rig = |app: &App| app.world().get::<bevy_music_dance::dance::DancerRig>(dancers[0]).unwrap().clone();
    let old = rig(&app);
    app.world_mut().get_mut::<Dancer>(dancers[0]).unwrap().leg_length = 0.6;
    for _ in 0..3 {
        app.update();
    }
    let new = rig(&app);
    assert_eq!(new.rig.skeleton().dims.leg, 0.6);
    assert!(old.joints.iter().all(|&joint| app.world().get_entity(joint).is_err()), "the old joints are gone");
    for (&joint, spec) in new.joints.iter().zip(&new.rig.skeleton().joints) {
        assert_eq!(app.world().get::<Name>(joint).unwrap().as_str(), spec.name);
    }
    // Posed with the new rig, and its joint entities carry that pose.
    let controls = app.world().get::<DancerControls>(dancers[0]).unwrap().0;
    let mut expected = vec![bevy_music_dance::motion::JointTransform::IDENTITY; new.joints.len()];
    new.rig.solve_local_into(&controls, &mut expected);
    assert_eq!(app.world().get::<DancerPose>(dancers[0]).unwrap().0, expected);
    for (&joint, local) in new.joints.iter().zip(&expected) {
        let transform = app.world().get::<Transform>(joint).unwrap();
        assert!((transform.translation - Vec3::from_array(local.translation.to_array())).length() < 1e-6);
    }
    assert!(song_clock(&app, song).is_playing());
}

#[test]
fn each_dancer_follows_its_own_song_and_the_rest_follow_the_first() {
    let mut app = app();
    let server = app.world().resource::<AssetServer>().clone();
    let tempo = |bpm| BeatSource::Tempo { bpm, first_beat: 0.0, beats_per_bar: 4 };
    let first = app.world_mut().spawn(SongPlayer::new(server.load("music/reel.wav")).with_beats(tempo(100.0))).id();
    let second = app.world_mut().spawn(SongPlayer::new(server.load("music/reel.wav")).with_beats(tempo(140.0))).id();
    // The second song starts a second later, so the two clocks differ.
    app.world_mut().get_mut::<SongPlayback>(second).unwrap().pause();
    let troupe: Handle<Troupe> = server.load("troupes/reel.troupe");
    let own = app.world_mut().spawn(Dancer::character(troupe.clone(), 1).with_song(second)).id();
    let followers: Vec<Entity> =
        (0..2).map(|_| app.world_mut().spawn(Dancer::character(troupe.clone(), 1)).id()).collect();
    wait_until(&mut app, |app| {
        song_clock(app, first).is_playing() && song_clock(app, second).state() == SongState::Paused
    });
    for _ in 0..60 {
        app.update();
    }
    app.world_mut().get_mut::<SongPlayback>(second).unwrap().resume();
    let dancers: Vec<Entity> = followers.iter().copied().chain([own]).collect();
    wait_until(&mut app, |app| {
        dancers.iter().all(|&d| app.world().get::<Choreography>(d).unwrap().timeline().is_some())
    });
    for _ in 0..30 {
        app.update();
    }
    let (a, b) = (song_clock(&app, first).seconds(), song_clock(&app, second).seconds());
    assert!(a - b > 0.5, "the clocks differ: {a} {b}");
    for (&dancer, song, bpm) in [(followers[0], first, 100.0), (followers[1], first, 100.0), (own, second, 140.0)]
        .iter()
        .map(|(d, s, b)| (d, *s, *b))
    {
        let choreography = app.world().get::<Choreography>(dancer).unwrap();
        assert_eq!(choreography.time(), song_clock(&app, song).seconds(), "posed at its song's time");
        // Compiled on its song's grid: every move starts on a quarter beat of that tempo.
        let period = 60.0 / bpm;
        for m in choreography.timeline().unwrap().moves.iter().take(8) {
            let beats = m.start / period;
            assert!(
                (4.0 * beats - (4.0 * beats).round()).abs() < 1e-6,
                "a move at {} s ({beats} beats) is on the {bpm} BPM grid",
                m.start
            );
        }
    }
    let timeline = |d: Entity| app.world().get::<Choreography>(d).unwrap().timeline().unwrap().clone();
    assert!(std::sync::Arc::ptr_eq(&timeline(followers[0]), &timeline(followers[1])));
    assert!(!std::sync::Arc::ptr_eq(&timeline(followers[0]), &timeline(own)));
    // The panel lists each dancer under the song it follows, by the same rule.
    let first_song = app.world().resource::<bevy_music_dance::song::SongSpawnOrder>().first();
    assert_eq!(first_song, Some(first));
    let dancer = app.world().get::<Dancer>(own).unwrap();
    assert_eq!(dancer.followed_song(first_song), Some(second));
}

#[test]
fn dancers_with_no_script_dance_what_the_generator_writes_for_their_song() {
    use bevy_music_dance::choreo::generate::{GenerateOptions, Relation, Style};

    let mut app = app();
    let server = app.world().resource::<AssetServer>().clone();
    // No sidecar: the song is analysed (beats and structure), then the dance is written.
    let song = app.world_mut().spawn(SongPlayer::new(server.load("music/reel.wav"))).id();
    let auto: Vec<Entity> = (0..2).map(|_| app.world_mut().spawn(Dancer::auto()).id()).collect();
    let canon = GenerateOptions { dancers: 2, relation: Relation::Canon { beats: 2 }, ..default() };
    let second = app.world_mut().spawn(Dancer::generated(canon, 2)).id();
    let hiphop = GenerateOptions { dancers: 1, style: Style::HipHop, ..default() };
    let groover = app.world_mut().spawn(Dancer::generated(hiphop, 1)).id();
    let all: Vec<Entity> = auto.iter().copied().chain([second, groover]).collect();
    let posed = |app: &App, d: Entity| app.world().get::<Choreography>(d).unwrap().timeline().is_some();
    // The dances are written on the async compute pool: the frame that starts them poses nobody.
    let generating = |app: &App| app.world().resource::<bevy_music_dance::dance::TimelineCache>().is_generating();
    wait_until(&mut app, |app| generating(app));
    assert!(all.iter().all(|&d| !posed(&app, d)), "nobody waits on the main thread");
    wait_until(&mut app, |app| all.iter().all(|&d| posed(app, d)));
    assert!(!generating(&app), "every finished task is taken");
    let timeline = |app: &App, d: Entity| app.world().get::<Choreography>(d).unwrap().timeline().unwrap().clone();
    assert!(std::sync::Arc::ptr_eq(&timeline(&app, auto[0]), &timeline(&app, auto[1])), "one compile for both");
    // It dances the song from its first beat to its last, on the beat map's grid.
    let BeatSource::Map(handle) = app.world().get::<SongPlayer>(song).unwrap().beats.clone() else { panic!() };
    let map = app.world().resource::<Assets<bevy_music_dance::analysis::BeatMap>>().get(&handle).unwrap().clone();
    assert!(!map.structure.sections.is_empty(), "the analysis found the song's structure");
    let dance = timeline(&app, auto[0]);
    let (first, last) = (map.beats[0].time, map.beats.last().unwrap().time);
    assert!((dance.moves[0].start - first).abs() < 1e-6, "{} vs the first beat {first}", dance.moves[0].start);
    let end = dance.moves.iter().map(|m| m.slot_end).fold(0.0, f64::max);
    assert!(end >= last - 1e-6, "the dance ends at {end}, the last beat is at {last}");
    for (_, m) in dance.moves.iter().enumerate().filter(|(i, m)| m.main == *i) {
        let beat = map.beat_at(m.start);
        assert!((2.0 * beat - (2.0 * beat).round()).abs() < 1e-6, "{} at beat {beat}", m.name);
    }
    // The canon's second dancer dances the same dance two beats later.
    let late = timeline(&app, second);
    assert!((map.beat_at(late.moves[0].start) - map.beat_at(dance.moves[0].start) - 2.0).abs() < 1e-6);
    assert!(app.world().resource::<bevy_music_dance::dance::ScriptErrors>().warnings.is_empty());
    // The hip-hop dancer dances the mapping script written for the song, from its first beat,
    // with the props a groove dancer carries.
    let groove = timeline(&app, groover);
    assert!(groove.moves.iter().all(|m| !dance.moves.iter().any(|c| c.name == m.name)), "no Celtic move");
    assert!((groove.moves[0].start - first).abs() < 1e-6);
    assert!(app.world().get::<bevy_music_dance::dance::DanceProps>(groover).is_some());
    // On another song, it dances a dance written for that song.
    let other = app
        .world_mut()
        .spawn(SongPlayer::new(server.load("music/reel.wav")).with_beats(BeatSource::Tempo {
            bpm: 140.0,
            first_beat: 0.0,
            beats_per_bar: 4,
        }))
        .id();
    app.world_mut().get_mut::<Dancer>(auto[1]).unwrap().song = Some(other);
    wait_until(&mut app, |app| !std::sync::Arc::ptr_eq(&timeline(app, auto[1]), &dance));
}

#[test]
fn each_section_of_the_song_is_announced_on_its_first_downbeat() {
    let mut app = app();
    let server = app.world().resource::<AssetServer>().clone();
    let song = app.world_mut().spawn(SongPlayer::new(server.load("music/reel.wav"))).id();
    wait_until(&mut app, |app| {
        matches!(app.world().get::<SongPlayer>(song).unwrap().beats, BeatSource::Map(_))
            && song_clock(app, song).is_playing()
    });
    let BeatSource::Map(handle) = app.world().get::<SongPlayer>(song).unwrap().beats.clone() else { panic!() };
    let map = app.world().resource::<Assets<bevy_music_dance::analysis::BeatMap>>().get(&handle).unwrap().clone();
    // The song played on while it was analysed: from the top.
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().seek(0.0);
    app.update();
    let start = song_clock(&app, song).seconds();
    let mut seen: Vec<(usize, f64)> = Vec::new();
    for _ in 0..1500 {
        app.update();
        let now = song_clock(&app, song).seconds();
        for section in app.world().resource::<Messages<SectionStarted>>().iter_current_update_messages() {
            assert_eq!(section.song, song);
            seen.push((section.index, now));
        }
    }
    let end = song_clock(&app, song).seconds();
    let expected: Vec<usize> = map
        .structure
        .section_starts()
        .iter()
        .enumerate()
        .filter(|&(_, &t)| t > start && t <= end)
        .map(|(k, _)| k)
        .collect();
    assert!(expected.len() >= 2, "{:?} in ({start}, {end}]", map.structure.section_starts());
    assert_eq!(seen.iter().map(|s| s.0).collect::<Vec<_>>(), expected);
    for &(k, at) in &seen {
        let t = map.structure.section_starts()[k];
        assert!(at >= t && at - t < 0.05, "section {k} at {t} announced at {at}");
    }
}
