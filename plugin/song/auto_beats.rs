//! Beat maps that appear by themselves: for a song with [`BeatSource::Auto`],
//! the plugin reads the `.beats.ron` file beside the song if there is one, and
//! otherwise analyses the decoded audio on the async compute pool. The song
//! plays meanwhile; [`BeatMapReady`] tells the game when the grid is there.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use bevy::asset::io::AssetSourceId;
use bevy::prelude::*;
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};

use super::{BeatSource, Song, SongPlayer};
use crate::MusicDanceSettings;
use crate::analysis::{AnalysisSettings, BeatMap, analyze};
use crate::announce::announce;
use crate::audio::Audio;

/// A song's beat map is ready (read from its `.beats.ron`, or analysed): a message, and an
/// event on the song entity.
#[derive(Message, EntityEvent, Reflect, Clone, Debug)]
#[reflect(Debug, Clone)]
pub struct BeatMapReady {
    /// The song entity.
    #[event_target]
    pub song: Entity,
    /// The map, now also the song's [`BeatSource::Map`].
    pub beat_map: Handle<BeatMap>,
    /// Where it came from.
    pub origin: BeatMapOrigin,
}

/// Where a [`BeatMapReady`] map came from.
#[derive(Reflect, Clone, Debug, PartialEq)]
#[reflect(Debug, PartialEq, Clone)]
pub enum BeatMapOrigin {
    /// The `.beats.ron` file beside the song.
    File(PathBuf),
    /// Analysed from the audio, taking this many seconds.
    Analysed {
        /// How long the analysis took, wall-clock seconds.
        seconds: f64,
    },
}

/// The running search for one song's beat map.
#[derive(Component)]
pub(crate) struct BeatMapTask(Task<Result<(BeatMap, BeatMapOrigin), String>>);

/// Starts a task for every loaded song that wants automatic beats.
pub(crate) fn start_beat_map_tasks(
    mut commands: Commands,
    server: Res<AssetServer>,
    songs: Res<Assets<Song>>,
    settings: Res<MusicDanceSettings>,
    mut players: Query<(Entity, &mut SongPlayer), Without<BeatMapTask>>,
) {
    for (entity, mut player) in &mut players {
        if !matches!(player.beats, BeatSource::Auto) {
            continue;
        }
        let Some(handle) = &player.song else {
            warn!("a song with no file cannot be analysed: give it a tempo, a beat map or live beats");
            player.beats = BeatSource::None;
            continue;
        };
        let Some(song) = songs.get(handle) else { continue };
        let sidecar = server.get_path(handle).map(|path| path.path().with_extension("beats.ron"));
        let task = AsyncComputeTaskPool::get().spawn(find_beat_map(
            server.clone(),
            sidecar,
            Arc::clone(&song.audio),
            settings.analysis.clone(),
        ));
        commands.entity(entity).insert(BeatMapTask(task));
    }
}

/// Reads the sidecar file if it exists and parses, else analyses the audio.
async fn find_beat_map(
    server: AssetServer,
    sidecar: Option<PathBuf>,
    audio: Arc<Audio>,
    settings: AnalysisSettings,
) -> Result<(BeatMap, BeatMapOrigin), String> {
    if let Some(path) = sidecar
        && let Some(map) = read_sidecar(&server, &path).await?
    {
        return Ok((map, BeatMapOrigin::File(path)));
    }
    let started = Instant::now();
    let map = analyze(&audio, &settings).map_err(|error| format!("beat analysis failed: {error}"))?;
    Ok((map, BeatMapOrigin::Analysed { seconds: started.elapsed().as_secs_f64() }))
}

/// `Ok(None)` when there is no sidecar file; an error when there is one but it is broken.
async fn read_sidecar(server: &AssetServer, path: &std::path::Path) -> Result<Option<BeatMap>, String> {
    let Ok(source) = server.get_source(AssetSourceId::Default) else { return Ok(None) };
    let Ok(mut reader) = source.reader().read(path).await else { return Ok(None) };
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes).await.map_err(|e| format!("cannot read '{}': {e}", path.display()))?;
    ron::de::from_bytes(&bytes).map(Some).map_err(|e| format!("invalid beat map '{}': {e}", path.display()))
}

/// Hands finished maps to their songs.
pub(crate) fn finish_beat_map_tasks(
    mut commands: Commands,
    mut beat_maps: ResMut<Assets<BeatMap>>,
    mut ready: MessageWriter<BeatMapReady>,
    mut players: Query<(Entity, &mut SongPlayer, &mut BeatMapTask)>,
) {
    for (entity, mut player, mut task) in &mut players {
        let Some(result) = check_ready(&mut task.0) else { continue };
        commands.entity(entity).remove::<BeatMapTask>();
        match result {
            Ok((map, origin)) => {
                match &origin {
                    BeatMapOrigin::File(path) => info!("beat map read from {}", path.display()),
                    BeatMapOrigin::Analysed { seconds } => {
                        info!("song analysed in {seconds:.2} s: {:.1} BPM, {} beats", map.tempo.bpm, map.beats.len())
                    }
                }
                let handle = beat_maps.add(map);
                player.beats = BeatSource::Map(handle.clone());
                announce(&mut ready, &mut commands, BeatMapReady { song: entity, beat_map: handle, origin });
            }
            Err(message) => {
                error!("{message}");
                player.beats = BeatSource::None;
            }
        }
    }
}
