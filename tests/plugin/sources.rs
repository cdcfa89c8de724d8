//! Songs the game plays itself: the clock and the dancers follow the game's sound (a position
//! it sets, a sound on its own Kira manager, a bevy_audio sink, a bevy_kira_audio instance)
//! through pause, resume, seek and speed changes, and the plugin opens no output of its own.

use bevy::prelude::*;
use bevy_music_dance::prelude::*;
use bevy_music_dance::song::AudioOutput;

use crate::support::{FRAME, app, assert_controls_match_timeline, song_clock, spawn_reel_played_by, wait_until};

/// The bundled song, played by the game through `sound`, and one dancer of the demo troupe
/// following it; runs until the dancer has its dance.
fn dancing_to(app: &mut App, sound: impl Bundle) -> (Entity, Entity) {
    let (song, _) = spawn_reel_played_by(app, SongPlayer::following);
    app.world_mut().entity_mut(song).insert(sound);
    let troupe: Handle<Troupe> = app.world().resource::<AssetServer>().load("troupes/reel.troupe");
    let dancer = app.world_mut().spawn(Dancer::character(troupe, 1)).id();
    wait_until(app, |app| app.world().get::<Choreography>(dancer).unwrap().timeline().is_some());
    (song, dancer)
}

/// The clock is within one frame of where the game's sound is, and the dancer's controls are
/// its timeline sampled at the clock.
fn assert_follows(app: &App, song: Entity, dancer: Entity, position: f64) {
    let clock = song_clock(app, song);
    assert!((clock.seconds() - position).abs() <= FRAME + 1e-9, "clock {} vs sound {position}", clock.seconds());
    assert_controls_match_timeline(app, song, &[dancer]);
}

fn assert_no_output_opened(app: &App) {
    assert!(!app.world().resource::<AudioOutput>().is_open(), "the plugin opened an output of its own");
}

fn finished_songs(app: &App) -> usize {
    app.world().resource::<Messages<SongFinished>>().iter_current_update_messages().count()
}

#[test]
fn a_position_the_game_sets_is_followed_through_speed_pause_seek_and_the_end() {
    let mut app = app();
    let (song, dancer) = dancing_to(&mut app, ManualSongTime::default());
    // The game's own timeline: advanced by the game every frame, at the speed it sets.
    let step = |app: &mut App| {
        let mut time = app.world_mut().get_mut::<ManualSongTime>(song).unwrap();
        if time.playing {
            time.seconds += FRAME * time.speed;
        }
        let position = time.seconds;
        app.update();
        position
    };
    for _ in 0..120 {
        let position = step(&mut app);
        assert_follows(&app, song, dancer, position);
    }
    assert!(song_clock(&app, song).is_playing());
    app.world_mut().get_mut::<ManualSongTime>(song).unwrap().speed = 1.5;
    for _ in 0..120 {
        let position = step(&mut app);
        assert_follows(&app, song, dancer, position);
    }
    // The game pauses: the clock and the dancer hold.
    app.world_mut().get_mut::<ManualSongTime>(song).unwrap().playing = false;
    let held = step(&mut app);
    assert_eq!(song_clock(&app, song).state(), SongState::Paused);
    let frozen = app.world().get::<DancerControls>(dancer).unwrap().0;
    for _ in 0..30 {
        step(&mut app);
        assert_eq!(song_clock(&app, song).seconds(), held);
        assert_eq!(app.world().get::<DancerControls>(dancer).unwrap().0, frozen);
    }
    app.world_mut().get_mut::<ManualSongTime>(song).unwrap().playing = true;
    for _ in 0..30 {
        let position = step(&mut app);
        assert_follows(&app, song, dancer, position);
    }
    // A seek through SongPlayback reaches the game's timeline, which goes on from there.
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().seek(40.0);
    app.update();
    assert_eq!(app.world().get::<ManualSongTime>(song).unwrap().seconds, 40.0);
    assert!(song_clock(&app, song).jumped());
    for _ in 0..30 {
        let position = step(&mut app);
        assert_follows(&app, song, dancer, position);
    }
    app.world_mut().get_mut::<SongPlayback>(song).unwrap().pause();
    app.update();
    assert!(!app.world().get::<ManualSongTime>(song).unwrap().playing);
    app.world_mut().get_mut::<ManualSongTime>(song).unwrap().finished = true;
    app.update();
    assert_eq!(song_clock(&app, song).state(), SongState::Finished);
    assert_eq!(finished_songs(&app), 1);
    assert_no_output_opened(&app);
}

/// A Kira manager of the game's own on the mock backend, whose audio thread the test plays:
/// a callback of 1 ms at a time, as much audio as real time has passed.
mod own_kira_manager {
    use kira::backend::mock::{MockBackend, MockBackendSettings};
    use kira::sound::static_sound::StaticSoundData;
    use kira::{AudioManager, AudioManagerSettings, Tween};

    use super::*;

    struct GameAudio {
        manager: AudioManager<MockBackend>,
        backlog: f64,
    }

    impl GameAudio {
        fn new() -> Self {
            let settings = AudioManagerSettings {
                backend_settings: MockBackendSettings { sample_rate: 48_000 },
                internal_buffer_size: 48,
                ..Default::default()
            };
            Self { manager: AudioManager::new(settings).unwrap(), backlog: 0.0 }
        }

        fn render(&mut self, seconds: f64) {
            self.backlog += seconds * 1000.0;
            let backend = self.manager.backend_mut();
            while self.backlog >= 1.0 {
                backend.on_start_processing();
                backend.process();
                self.backlog -= 1.0;
            }
            backend.on_start_processing();
        }
    }

    fn position(app: &App, song: Entity) -> f64 {
        app.world().get::<SongSound>(song).unwrap().position()
    }

    #[test]
    fn a_sound_on_the_game_s_own_kira_manager_is_followed_at_its_speed() {
        let mut app = app();
        let mut audio = GameAudio::new();
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/music/reel.wav");
        let mut handle = audio.manager.play(StaticSoundData::from_file(path).unwrap()).unwrap();
        audio.render(0.0);
        // Kira's handles do not say their speed: the clock measures it.
        handle.set_playback_rate(1.25, Tween { duration: std::time::Duration::ZERO, ..Default::default() });
        let (song, dancer) = dancing_to(&mut app, SongSound::from(handle));
        let mut step = |app: &mut App| {
            audio.render(FRAME);
            app.update();
        };
        for frame in 0..300 {
            step(&mut app);
            let sound = position(&app, song);
            // Within a frame once the speed is measured (a quarter second) and the lag it
            // left has been caught up.
            if frame >= 40 {
                assert_follows(&app, song, dancer, sound);
            }
            if frame >= 180 {
                let error = (song_clock(&app, song).seconds() - sound).abs();
                assert!(error < 0.005, "frame {frame}: {error} s behind a sound at 1.25x");
            }
        }
        app.world_mut().get_mut::<SongPlayback>(song).unwrap().pause();
        step(&mut app);
        step(&mut app);
        let held = song_clock(&app, song).seconds();
        for _ in 0..30 {
            step(&mut app);
            assert_eq!(song_clock(&app, song).seconds(), held);
        }
        assert_eq!(song_clock(&app, song).state(), SongState::Paused);
        let playback = app.world_mut().get_mut::<SongPlayback>(song).unwrap().into_inner();
        playback.resume();
        playback.seek(30.0);
        step(&mut app);
        step(&mut app);
        assert!((position(&app, song) - 30.0).abs() < 0.1, "the seek reached the game's sound");
        for _ in 0..60 {
            step(&mut app);
            assert_follows(&app, song, dancer, position(&app, song));
        }
        assert_no_output_opened(&app);
    }
}

/// bevy_audio's sink over a rodio player with no device: a thread of the test pulls its
/// samples the way a device's callback does.
#[cfg(feature = "bevy_audio")]
mod bevy_audio_sink {
    use std::num::NonZero;
    use std::sync::mpsc;

    use bevy::audio::{AudioSink, AudioSinkPlayback};
    use rodio::Source;
    use rodio::buffer::SamplesBuffer;

    use super::*;

    const RATE: u32 = 48_000;

    enum Command {
        /// Play this much real time, then say so.
        Play(f64),
        /// Play on, a millisecond at a time, until told to stop (rodio's seek waits for the
        /// audio thread to carry it out).
        PlayUntilStopped,
        Stop,
    }

    /// The device thread.
    struct Device {
        commands: mpsc::Sender<Command>,
        played: mpsc::Receiver<()>,
    }

    impl Device {
        fn start(mut output: rodio::queue::SourcesQueueOutput) -> Self {
            let (commands, received) = mpsc::channel();
            let (done, played) = mpsc::channel();
            std::thread::spawn(move || {
                // A device resamples what it is given: real time takes samples at the rate
                // the queue says it plays at.
                let mut backlog = 0.0;
                let mut play = |seconds: f64, output: &mut rodio::queue::SourcesQueueOutput| {
                    backlog += seconds * f64::from(output.sample_rate().get());
                    while backlog >= 1.0 {
                        output.next();
                        backlog -= 1.0;
                    }
                };
                while let Ok(command) = received.recv() {
                    match command {
                        Command::Play(seconds) => play(seconds, &mut output),
                        Command::PlayUntilStopped => {
                            while !matches!(received.try_recv(), Ok(Command::Stop)) {
                                play(0.001, &mut output);
                                std::thread::sleep(std::time::Duration::from_millis(1));
                            }
                        }
                        Command::Stop => {}
                    }
                    if done.send(()).is_err() {
                        return;
                    }
                }
            });
            Self { commands, played }
        }

        /// Plays a frame of audio, then runs the app's frame.
        fn step(&self, app: &mut App) {
            self.commands.send(Command::Play(FRAME)).unwrap();
            self.played.recv().unwrap();
            app.update();
        }

        /// Runs the app's frame while the audio plays on (a frame that seeks).
        fn step_playing(&self, app: &mut App) {
            self.commands.send(Command::PlayUntilStopped).unwrap();
            app.update();
            self.commands.send(Command::Stop).unwrap();
            self.played.recv().unwrap();
        }
    }

    #[test]
    fn a_bevy_audio_sink_is_followed_when_the_game_pauses_it_seeks_it_and_speeds_it_up() {
        let mut app = app();
        let (player, output) = rodio::Player::new();
        let silence = vec![0.0_f32; RATE as usize * 71];
        player.append(SamplesBuffer::new(NonZero::new(1).unwrap(), NonZero::new(RATE).unwrap(), silence));
        let device = Device::start(output);
        let (song, dancer) = dancing_to(&mut app, AudioSink::new(player));
        let position = |app: &App| app.world().get::<AudioSink>(song).unwrap().position().as_secs_f64();
        for _ in 0..120 {
            device.step(&mut app);
            assert_follows(&app, song, dancer, position(&app));
        }
        // The game pauses its sink itself: the clock holds.
        app.world().get::<AudioSink>(song).unwrap().pause();
        device.step(&mut app);
        let held = song_clock(&app, song).seconds();
        for _ in 0..30 {
            device.step(&mut app);
            assert_eq!(song_clock(&app, song).seconds(), held);
        }
        assert_eq!(song_clock(&app, song).state(), SongState::Paused);
        // It resumes at one and a half times the speed. rodio counts a sped-up sink's position
        // in played time, and the clock follows the position the sink reports.
        app.world().get::<AudioSink>(song).unwrap().play();
        app.world().get::<AudioSink>(song).unwrap().set_speed(1.5);
        for _ in 0..120 {
            device.step(&mut app);
            assert_follows(&app, song, dancer, position(&app));
        }
        // Back to normal speed (rodio seeks a sped-up sink in played time too), then a seek
        // through SongPlayback.
        app.world().get::<AudioSink>(song).unwrap().set_speed(1.0);
        device.step(&mut app);
        app.world_mut().get_mut::<SongPlayback>(song).unwrap().seek(50.0);
        device.step_playing(&mut app);
        device.step(&mut app);
        // The device played on, in real time, while the frame ran (it was near 4 s before).
        let sought = position(&app);
        assert!((50.0..55.0).contains(&sought), "the seek reached the sink: {sought}");
        for _ in 0..60 {
            device.step(&mut app);
            assert_follows(&app, song, dancer, position(&app));
        }
        // Played to the end: the sink is empty and the song finishes, once.
        let mut finished = 0;
        for _ in 0..60 * 30 {
            device.step(&mut app);
            finished += finished_songs(&app);
        }
        assert_eq!(song_clock(&app, song).state(), SongState::Finished);
        assert_eq!(finished, 1);
        assert_no_output_opened(&app);
    }
}

/// bevy_kira_audio with its own output, on ALSA's null device (`.ci/run` sets
/// `ALSA_CONFIG_PATH=tests/fixtures/alsa-null.conf`), which plays faster than real time: the
/// clock is checked against the instance's position where that holds still (paused, after a
/// seek), and to play on while the instance plays.
#[cfg(feature = "bevy_kira_audio")]
mod kira_audio_instance {
    use bevy_kira_audio::prelude::{Audio, AudioControl, AudioInstance, AudioPlugin, AudioSource, AudioTween};

    use super::*;

    fn instance_position(app: &App, instance: &Handle<AudioInstance>) -> Option<f64> {
        app.world().resource::<Assets<AudioInstance>>().get(instance).and_then(|i| i.state().position())
    }

    #[test]
    fn a_bevy_kira_audio_instance_is_followed_through_pause_seek_resume_and_stop() {
        let mut app = crate::support::app_with_plugins(MusicDancePlugin::default(), AudioPlugin);
        let source: Handle<AudioSource> = app.world().resource::<AssetServer>().load("music/reel.wav");
        wait_until(&mut app, |app| app.world().resource::<Assets<AudioSource>>().get(&source).is_some());
        let instance = app.world().resource::<Audio>().play(source).paused().handle();
        let (song, dancer) = dancing_to(&mut app, KiraAudioInstance(instance.clone()));
        app.update();
        assert!(
            instance_position(&app, &instance).is_some(),
            "bevy_kira_audio opened no output: give it a device (ALSA_CONFIG_PATH=tests/fixtures/alsa-null.conf)"
        );
        // Paused at the start: the clock is where the instance is and holds.
        wait_until(&mut app, |app| song_clock(app, song).state() == SongState::Paused);
        let held = instance_position(&app, &instance).unwrap();
        assert_follows(&app, song, dancer, held);
        // A seek through SongPlayback: the clock is there at once (Kira moves a paused sound
        // when it plays again), and the instance plays on from there once resumed.
        app.world_mut().get_mut::<SongPlayback>(song).unwrap().seek(20.0);
        app.update();
        assert_follows(&app, song, dancer, 20.0);
        app.world_mut().get_mut::<SongPlayback>(song).unwrap().resume();
        wait_until(&mut app, |app| instance_position(app, &instance).is_some_and(|p| p >= 20.0));
        // Playing: the clock plays on (the null device's time is not the test's real time, so
        // only where the instance holds still is the clock compared with it).
        for _ in 0..30 {
            app.update();
            assert!(song_clock(&app, song).is_playing());
            assert_controls_match_timeline(&app, song, &[dancer]);
        }
        assert!(song_clock(&app, song).seconds() > 20.0, "the clock did not play on");
        // Paused by the game through bevy_kira_audio itself: the clock holds where it stopped.
        app.world_mut()
            .resource_mut::<Assets<AudioInstance>>()
            .get_mut(&instance)
            .unwrap()
            .pause(AudioTween::linear(default()));
        wait_until(&mut app, |app| song_clock(app, song).state() == SongState::Paused);
        app.update();
        let stopped_at = instance_position(&app, &instance).unwrap();
        assert_follows(&app, song, dancer, stopped_at);
        // Stopped: the song finishes, once.
        app.world_mut()
            .resource_mut::<Assets<AudioInstance>>()
            .get_mut(&instance)
            .unwrap()
            .stop(AudioTween::linear(default()));
        let mut finished = 0;
        for _ in 0..60 {
            app.update();
            finished += finished_songs(&app);
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        assert_eq!(song_clock(&app, song).state(), SongState::Finished);
        assert_eq!(finished, 1);
        assert_no_output_opened(&app);
    }
}
