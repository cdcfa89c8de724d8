//! Reading the file an asset loader was handed, with an error that names it.

use bevy::asset::LoadContext;
use bevy::asset::io::Reader;

/// The asset's path (forward slashes, relative to its asset source) and its bytes.
pub(crate) struct AssetFile {
    pub path: String,
    pub bytes: Vec<u8>,
}

/// An asset file that could not be read.
#[derive(Debug, thiserror::Error)]
#[error("cannot read '{file}': {source}")]
pub struct AssetReadError {
    /// The asset's path (forward slashes, relative to its asset source).
    pub file: String,
    /// The I/O error the reader returned.
    pub source: std::io::Error,
}

pub(crate) async fn read_asset_file(
    reader: &mut dyn Reader,
    context: &LoadContext<'_>,
) -> Result<AssetFile, AssetReadError> {
    let path = context.path().path().to_string_lossy().replace('\\', "/");
    let mut bytes = Vec::new();
    match reader.read_to_end(&mut bytes).await {
        Ok(_) => Ok(AssetFile { path, bytes }),
        Err(source) => Err(AssetReadError { file: path, source }),
    }
}
