//! Writing results: a PNG to look at and an OpenEXR for science, each written to a temporary
//! file beside its destination and renamed into place, so a crash or a full disk never leaves
//! a half-written image behind.

pub mod annotate;
pub mod checkpoint;
pub(crate) mod exr;
mod png;
pub mod srgb8;
pub mod tonemap;

pub use self::exr::{ExrLayers, band_channel, read_layers, write_exr, write_spectral_exr};
pub use self::png::{
    FALSE_COLOUR_TITLE, display_image, display_image_reusing, to_srgb8, write_png, write_rgb8,
};

use crate::error::{Error, Result};
use std::path::Path;

/// Writes through `write(tmp)` into a temporary file next to `path`, then renames it onto
/// `path`. On failure the temporary file is removed and `path` is untouched.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&Path) -> std::result::Result<(), String>,
) -> Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| Error::file(dir, format!("cannot create the output folder: {e}")))?;
    }
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("output");
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let result = write(&tmp).and_then(|()| std::fs::rename(&tmp, path).map_err(|e| e.to_string()));
    if let Err(message) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(Error::file(path, format!("cannot write: {message}")));
    }
    Ok(())
}

/// Writes `text` to `path`, atomically.
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    write_atomically(path, |tmp| {
        std::fs::write(tmp, text).map_err(|e| e.to_string())
    })
}
