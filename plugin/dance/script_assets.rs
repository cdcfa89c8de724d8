//! Choreography scripts as Bevy assets. A `.troupe` loads the `.dance` and
//! routine files its MAPPING names through the asset server, so editing any of
//! them reloads the troupe (hot reload, with the `file_watcher` feature). A
//! script with errors fails to load with every located error rendered; on a
//! reload that keeps the last good version playing.

use std::marker::PhantomData;

use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::prelude::*;

use super::DanceStyles;
use super::styles::SharedStyles;
use crate::asset_file::{AssetReadError, read_asset_file};
use crate::choreo::style::{StyleCatalog, StyleRegistry};
use crate::script::{
    DancePlan, GroovePlan, HIPHOP_STYLE, MappingEntry, MemorySource, ResolveOptions, Resolved, TroupePlan,
    parse_troupe, resolve_dance, resolve_groove, resolve_troupe, sibling_candidates,
};

/// A resolved master script: every character with its resolved dance.
#[derive(Asset, TypePath, Clone, Debug)]
pub struct Troupe {
    /// Every character with its dance, resolved with the routines the MAPPING names.
    pub plan: TroupePlan,
    /// Warnings, rendered with their source lines.
    pub warnings: Vec<String>,
}

/// A resolved sequence script used on its own (no master script, no user routines).
#[derive(Asset, TypePath, Clone, Debug)]
pub struct DanceScript {
    /// The resolved sequence: segments, moves and rests.
    pub plan: DancePlan,
    /// Warnings, rendered with their source lines.
    pub warnings: Vec<String>,
}

/// A resolved hip-hop mapping script (`.groove`).
#[derive(Asset, TypePath, Clone, Debug)]
pub struct GrooveScript {
    /// The resolved mapping: which primitives go on strong and weak beats, per part.
    pub plan: GroovePlan,
    /// Warnings, rendered with their source lines.
    pub warnings: Vec<String>,
}

/// A script that did not resolve: every error, rendered with file, line, column and caret.
#[derive(Debug, thiserror::Error)]
pub enum ScriptLoadError {
    /// The file could not be read.
    #[error(transparent)]
    Read(#[from] AssetReadError),
    /// The file is not UTF-8 text.
    #[error("script '{file}' is not UTF-8 text: {source}")]
    NotText {
        /// The script's asset path.
        file: String,
        /// Where the bytes stop being UTF-8.
        source: std::string::FromUtf8Error,
    },
    /// The script has errors.
    #[error("{rendered}")]
    Invalid {
        /// The script's asset path.
        file: String,
        /// Every error, with file, line, column, the source line and a caret.
        rendered: String,
    },
}

/// Loads `.troupe` master scripts.
#[derive(TypePath)]
pub struct TroupeLoader {
    styles: SharedStyles,
}

/// A script that resolves on its own, with no other files: `.dance` and `.groove`.
pub trait StandaloneScript: Asset + Sized {
    /// What resolving the script gives.
    type Plan;
    /// The file extension the loader claims, without the dot.
    const EXTENSION: &'static str;
    /// Parses and resolves the text of `file` with the app's styles.
    fn resolve(file: &str, text: &str, styles: &StyleRegistry) -> Resolved<Self::Plan>;
    /// The asset, from a resolved plan and its rendered warnings.
    fn new(plan: Self::Plan, warnings: Vec<String>) -> Self;
}

impl StandaloneScript for DanceScript {
    type Plan = DancePlan;
    // The thesis's `.txt` name is left to troupes: `.txt` is too common an extension to claim.
    const EXTENSION: &'static str = "dance";

    fn resolve(file: &str, text: &str, styles: &StyleRegistry) -> Resolved<DancePlan> {
        let style = styles.get(crate::script::DEFAULT_STYLE).cloned().unwrap_or_else(StyleCatalog::celtic);
        resolve_dance(file, text, &style, ResolveOptions::default())
    }

    fn new(plan: DancePlan, warnings: Vec<String>) -> Self {
        Self { plan, warnings }
    }
}

impl StandaloneScript for GrooveScript {
    type Plan = GroovePlan;
    const EXTENSION: &'static str = "groove";

    fn resolve(file: &str, text: &str, styles: &StyleRegistry) -> Resolved<GroovePlan> {
        let style = styles.get(HIPHOP_STYLE).cloned().unwrap_or_else(StyleCatalog::hiphop);
        resolve_groove(file, text, &style)
    }

    fn new(plan: GroovePlan, warnings: Vec<String>) -> Self {
        Self { plan, warnings }
    }
}

/// Loads one kind of [`StandaloneScript`].
#[derive(TypePath)]
pub struct StandaloneScriptLoader<S: StandaloneScript> {
    styles: SharedStyles,
    kind: PhantomData<fn() -> S>,
}

/// Loads `.dance` sequence scripts.
pub type DanceScriptLoader = StandaloneScriptLoader<DanceScript>;
/// Loads `.groove` hip-hop mapping scripts.
pub type GrooveScriptLoader = StandaloneScriptLoader<GrooveScript>;

impl<S: StandaloneScript> FromWorld for StandaloneScriptLoader<S> {
    fn from_world(world: &mut World) -> Self {
        Self { styles: world.resource::<DanceStyles>().shared(), kind: PhantomData }
    }
}

impl FromWorld for TroupeLoader {
    fn from_world(world: &mut World) -> Self {
        Self { styles: world.resource::<DanceStyles>().shared() }
    }
}

/// The script's path and text.
async fn read_script(reader: &mut dyn Reader, context: &LoadContext<'_>) -> Result<(String, String), ScriptLoadError> {
    let file = read_asset_file(reader, context).await?;
    match String::from_utf8(file.bytes) {
        Ok(text) => Ok((file.path, text)),
        Err(source) => Err(ScriptLoadError::NotText { file: file.path, source }),
    }
}

/// Splits a resolution into its value and rendered warnings, or the rendered errors.
fn accept<T>(file: &str, resolved: Resolved<T>) -> Result<(T, Vec<String>), ScriptLoadError> {
    if resolved.has_errors() {
        return Err(ScriptLoadError::Invalid { file: file.to_owned(), rendered: resolved.render_diagnostics() });
    }
    let warnings: Vec<String> = resolved
        .diagnostics
        .iter()
        .map(|d| d.render(resolved.sources.get(&d.file).map_or("", String::as_str)))
        .collect();
    for warning in &warnings {
        warn!("{warning}");
    }
    Ok((resolved.value, warnings))
}

impl AssetLoader for TroupeLoader {
    type Asset = Troupe;
    type Settings = ();
    type Error = ScriptLoadError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _: &(),
        context: &mut LoadContext<'_>,
    ) -> Result<Troupe, Self::Error> {
        let (file, text) = read_script(reader, context).await?;
        // Read every file the MAPPING may mean through the asset server, so each one is a
        // dependency that reloads this troupe when it changes.
        let (ast, _) = parse_troupe(&file, &text);
        let mut files = MemorySource::new();
        for entry in &ast.mappings {
            let name = match entry {
                MappingEntry::Character { file, .. } | MappingEntry::Routine { file, .. } => &file.value,
            };
            for candidate in sibling_candidates(&file, name) {
                if let Ok(bytes) = context.read_asset_bytes(candidate.clone()).await {
                    files = files.with(candidate, String::from_utf8_lossy(&bytes).into_owned());
                    break;
                }
            }
        }
        let resolved = resolve_troupe(&file, &text, &files, &self.styles.current(), ResolveOptions::default());
        let (plan, warnings) = accept(&file, resolved)?;
        Ok(Troupe { plan, warnings })
    }

    fn extensions(&self) -> &[&str] {
        &["troupe"]
    }
}

impl<S: StandaloneScript> AssetLoader for StandaloneScriptLoader<S> {
    type Asset = S;
    type Settings = ();
    type Error = ScriptLoadError;

    async fn load(&self, reader: &mut dyn Reader, _: &(), context: &mut LoadContext<'_>) -> Result<S, Self::Error> {
        let (file, text) = read_script(reader, context).await?;
        let (plan, warnings) = accept(&file, S::resolve(&file, &text, &self.styles.current()))?;
        Ok(S::new(plan, warnings))
    }

    fn extensions(&self) -> &[&str] {
        std::slice::from_ref(&S::EXTENSION)
    }
}
