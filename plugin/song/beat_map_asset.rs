//! [`BeatMap`] as a Bevy asset, loaded from `.beats.ron` files.
//!
//! The type itself lives in the pure `analysis` module; the asset traits are
//! implemented here so that module stays free of bevy.

use bevy::asset::io::Reader;
use bevy::asset::{Asset, AssetLoader, LoadContext, UntypedAssetId, VisitAssetDependencies};
use bevy::reflect::TypePath;

use crate::analysis::BeatMap;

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
    #[error("cannot read beat map '{file}': {source}")]
    Io { file: String, source: std::io::Error },
    #[error("invalid beat map '{file}': {source}")]
    Ron { file: String, source: ron::error::SpannedError },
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
        let file = context.path().to_string();
        let mut bytes = Vec::new();
        reader.read_to_end(&mut bytes).await.map_err(|source| BeatMapLoadError::Io { file: file.clone(), source })?;
        ron::de::from_bytes(&bytes).map_err(|source| BeatMapLoadError::Ron { file, source })
    }

    fn extensions(&self) -> &[&str] {
        &["beats.ron"]
    }
}
