//! The latest error of every script that failed to load or reload, and what compiling each
//! script against its song found, for the game and the panel to show. The asset server logs
//! each failure too; a failed reload leaves the last good version of the script playing.

use bevy::asset::AssetLoadFailedEvent;
use bevy::prelude::*;

use super::{DanceScript, Troupe};

/// Scripts whose latest load failed, with the rendered, located errors, and the warnings of
/// the dances compiled from scripts that loaded.
#[derive(Resource, Clone, Debug, Default)]
pub struct ScriptErrors {
    pub errors: Vec<ScriptError>,
    /// What compiling a script against its song's beat map found: START frames off the beat
    /// grid, spans where a dancer stands still while the song plays, moves the foot rules
    /// left out. One entry per compiled dance that has any; replaced when it compiles again.
    pub warnings: Vec<ScriptWarning>,
}

/// The warnings of one compiled dance.
#[derive(Clone, Debug, PartialEq)]
pub struct ScriptWarning {
    /// The script's asset path.
    pub path: String,
    /// The master script's character, for a troupe.
    pub character: Option<u32>,
    /// Each warning as `file:line:column: message`.
    pub messages: Vec<String>,
}

/// One script's failure.
#[derive(Clone, Debug, PartialEq)]
pub struct ScriptError {
    /// The asset path that failed.
    pub path: String,
    /// Every error, each with file, line, column, the source line and a caret.
    pub message: String,
}

impl ScriptErrors {
    fn set(&mut self, path: String, message: String) {
        self.errors.retain(|e| e.path != path);
        self.errors.push(ScriptError { path, message });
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

pub(crate) fn collect_script_errors(
    mut errors: ResMut<ScriptErrors>,
    server: Res<AssetServer>,
    mut failed_troupes: MessageReader<AssetLoadFailedEvent<Troupe>>,
    mut failed_dances: MessageReader<AssetLoadFailedEvent<DanceScript>>,
    mut troupes: MessageReader<AssetEvent<Troupe>>,
    mut dances: MessageReader<AssetEvent<DanceScript>>,
) {
    let loaded = troupes
        .read()
        .filter_map(|e| match e {
            AssetEvent::Added { id } | AssetEvent::Modified { id } => server.get_path(*id),
            _ => None,
        })
        .chain(dances.read().filter_map(|e| match e {
            AssetEvent::Added { id } | AssetEvent::Modified { id } => server.get_path(*id),
            _ => None,
        }));
    for path in loaded {
        errors.clear(&path.to_string());
    }
    for failure in failed_troupes.read() {
        errors.set(failure.path.to_string(), failure.error.to_string());
    }
    for failure in failed_dances.read() {
        errors.set(failure.path.to_string(), failure.error.to_string());
    }
}
