//! Contact sheets: a scene rendered at several speeds, each image written on its own and all
//! of them tiled into one 2-column sheet (left to right, top to bottom), each under its speed,
//! so that the effect of speed can be seen at a glance. `terrell gallery` writes `renders/gallery/`.

use crate::error::Result;
use crate::loader::{Loaded, Overrides, Speed};
use crate::output::{self, annotate, write_atomically};
use std::path::{Path, PathBuf};

/// What a gallery renders.
#[derive(Clone, Debug)]
pub struct Gallery {
    /// Built-in scene names or scene files.
    pub scenes: Vec<String>,
    /// One image per speed.
    pub betas: Vec<f64>,
    /// Applied to every image before the speed (size, samples, effects, display).
    pub base: Overrides,
    pub out_dir: PathBuf,
    /// Appended to every file name (e.g. `_doppler`), so variants can share a folder.
    pub tag: String,
}

impl Gallery {
    /// Renders every scene at every speed; calls `wrote` with each file written, and returns
    /// them all.
    pub fn render(&self, wrote: &dyn Fn(&Path)) -> Result<Vec<PathBuf>> {
        // Every speed is checked before anything renders, so a bad one leaves no files.
        for &beta in &self.betas {
            crate::relativity::Boost::from_beta(glam::DVec3::NEG_Z, beta).map_err(|e| {
                crate::error::Error::Option {
                    option: "--betas",
                    message: e.to_string(),
                }
            })?;
        }
        let mut written = Vec::new();
        for name in &self.scenes {
            let mut tiles = Vec::new();
            for &beta in &self.betas {
                let overrides = Overrides {
                    speed: Some(Speed::Beta(beta)),
                    ..self.base.clone()
                };
                let Loaded { world, shot, .. } = Loaded::open_with(name, &overrides)?;
                let film = crate::render(&world, &shot, &|_, _| {})?;
                let path = self
                    .out_dir
                    .join(format!("{}{}_beta_{beta}.png", world.name, self.tag));
                let display = &shot.settings().display;
                output::write_png(&film, display, &path)?;
                wrote(&path);
                written.push(path);
                let caption = super::still::speed_caption(shot.observer());
                tiles.push((caption, output::display_image(&film, display)));
            }
            let path = self.out_dir.join(format!(
                "{}{}_sheet.png",
                Path::new(name)
                    .file_stem()
                    .and_then(|s| s.to_str())
                    .unwrap_or(name),
                self.tag
            ));
            let (w, h) = tiles.first().map_or((1, 1), |(_, t)| t.dimensions());
            let sheet = annotate::sheet(&tiles, annotate::sheet_columns(w, h));
            write_atomically(&path, |tmp| {
                sheet
                    .save_with_format(tmp, image::ImageFormat::Png)
                    .map_err(|e| e.to_string())
            })?;
            wrote(&path);
            written.push(path);
        }
        Ok(written)
    }
}
