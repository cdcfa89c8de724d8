//! [`BeatMap`] as a Bevy asset, loaded from `.beats.ron` files.
//!
//! The type itself lives in the pure `analysis` module; the asset traits are
//! implemented here so that module stays free of bevy.

use bevy::asset::io::Reader;
use bevy::asset::{Asset, AssetLoader, LoadContext, UntypedAssetId, VisitAssetDependencies};
use bevy::reflect::TypePath;

use crate::analysis::BeatMap;
use crate::asset_file::{AssetReadError, read_asset_file};

impl TypePath for BeatMap {
    fn type_path() -> &'static str {
        "bevy_music_dance::analysis::BeatMap"
    }

    fn short_type_path() -> &'static str {
        "BeatMap"
    }
}

impl VisitAssetDependencies for BeatMap {
    fn visit_dependencies(&self, _: &mut impl FnMut(UntypedAssetId)) {}
}

impl Asset for BeatMap {}

/// Loads `.beats.ron` files written by the analyze tool or by [`BeatMap`]'s serde.
#[derive(Default, TypePath)]
pub struct BeatMapLoader;

/// Why a beat map did not load.
#[derive(Debug, thiserror::Error)]
pub enum BeatMapLoadError {
    /// The file could not be read.
    #[error(transparent)]
    Read(#[from] AssetReadError),
    /// The file is not a beat map in RON.
    #[error("invalid beat map '{file}': {source}")]
    Ron {
        /// The file's asset path.
        file: String,
        /// Where and why RON parsing failed.
        source: ron::error::SpannedError,
    },
}

impl AssetLoader for BeatMapLoader {
    type Asset = BeatMap;
    type Settings = ();
    type Error = BeatMapLoadError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _: &(),
        context: &mut LoadContext<'_>,
    ) -> Result<BeatMap, Self::Error> {
        let file = read_asset_file(reader, context).await?;
        ron::de::from_bytes(&file.bytes).map_err(|source| BeatMapLoadError::Ron { file: file.path, source })
    }

    fn extensions(&self) -> &[&str] {
        &["beats.ron"]
    }
}
