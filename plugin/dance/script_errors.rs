//! The latest error of every script that failed to load or reload, and what compiling each
//! script against its song found, for the game and the panel to show. Each failure is also
//! sent as a [`ScriptError`] message when it happens, and logged by the asset server; a
//! failed reload leaves the last good version of the script playing.

use bevy::asset::{AssetLoadFailedEvent, UntypedAssetId};
use bevy::prelude::*;

use super::{DanceScript, GrooveScript, Troupe};

/// Scripts whose latest load failed, with the rendered, located errors, and the warnings of
/// the dances compiled from scripts that loaded.
#[derive(Resource, Reflect, Clone, Debug, Default)]
#[reflect(Resource, Debug, Clone, Default)]
pub struct ScriptErrors {
    /// The latest failure of each script that does not load now, oldest first.
    pub errors: Vec<ScriptError>,
    /// What compiling a script against its song's beat map found: START frames off the beat
    /// grid, spans where a dancer stands still while the song plays, moves the foot rules
    /// left out. One entry per compiled dance that has any; replaced when it compiles again.
    pub warnings: Vec<ScriptWarning>,
}

/// The warnings of one compiled dance.
#[derive(Reflect, Clone, Debug, PartialEq)]
#[reflect(Debug, PartialEq, Clone)]
pub struct ScriptWarning {
    /// The script's asset path.
    pub path: String,
    /// The master script's character, for a troupe.
    pub character: Option<u32>,
    /// Each warning as `file:line:column: message`.
    pub messages: Vec<String>,
}

/// A script failed to load or reload: sent as a message when it happens, and kept in
/// [`ScriptErrors`] until the script loads again. (It concerns an asset, not an entity, so
/// it is a message only.)
#[derive(Message, Reflect, Clone, Debug, PartialEq)]
#[reflect(Debug, PartialEq, Clone)]
pub struct ScriptError {
    /// The asset path that failed.
    pub path: String,
    /// Every error, each with file, line, column, the source line and a caret.
    pub message: String,
}

impl ScriptErrors {
    fn set(&mut self, error: ScriptError) {
        self.errors.retain(|e| e.path != error.path);
        self.errors.push(error);
    }

    fn clear(&mut self, path: &str) {
        self.errors.retain(|e| e.path != path);
    }

    /// Replaces the warnings of one compiled dance (none: it has none left).
    pub(crate) fn set_warnings(&mut self, warning: ScriptWarning) {
        self.warnings.retain(|w| (&w.path, w.character) != (&warning.path, warning.character));
        if !warning.messages.is_empty() {
            self.warnings.push(warning);
        }
    }
}

#[allow(clippy::too_many_arguments)]
pub(crate) fn collect_script_errors(
    mut errors: ResMut<ScriptErrors>,
    mut sent: MessageWriter<ScriptError>,
    server: Res<AssetServer>,
    mut failed_troupes: MessageReader<AssetLoadFailedEvent<Troupe>>,
    mut failed_dances: MessageReader<AssetLoadFailedEvent<DanceScript>>,
    mut failed_grooves: MessageReader<AssetLoadFailedEvent<GrooveScript>>,
    mut troupes: MessageReader<AssetEvent<Troupe>>,
    mut dances: MessageReader<AssetEvent<DanceScript>>,
    mut grooves: MessageReader<AssetEvent<GrooveScript>>,
) {
    let path_of = |id: UntypedAssetId| server.get_path(id);
    let loaded: Vec<String> = troupes
        .read()
        .filter_map(|e| loaded_id(e).and_then(|id| path_of(id.untyped())))
        .chain(dances.read().filter_map(|e| loaded_id(e).and_then(|id| path_of(id.untyped()))))
        .chain(grooves.read().filter_map(|e| loaded_id(e).and_then(|id| path_of(id.untyped()))))
        .map(|path| path.to_string())
        .collect();
    for path in loaded {
        errors.clear(&path);
    }
    let failed = failed_troupes
        .read()
        .map(|f| (f.path.to_string(), f.error.to_string()))
        .chain(failed_dances.read().map(|f| (f.path.to_string(), f.error.to_string())))
        .chain(failed_grooves.read().map(|f| (f.path.to_string(), f.error.to_string())));
    for (path, message) in failed.collect::<Vec<_>>() {
        let error = ScriptError { path, message };
        sent.write(error.clone());
        errors.set(error);
    }
}

/// The asset an event says has (re)loaded.
fn loaded_id<A: Asset>(event: &AssetEvent<A>) -> Option<AssetId<A>> {
    match event {
        AssetEvent::Added { id } | AssetEvent::Modified { id } => Some(*id),
        _ => None,
    }
}
