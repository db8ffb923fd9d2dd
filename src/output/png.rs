//! 8-bit sRGB PNG for viewing: exposure, tone curve and gamut mapping ([`super::tonemap`]),
//! then the sRGB transfer curve.

use super::tonemap::{Display, display};
use super::write_atomically;
use crate::color::linear_to_srgb;
use crate::error::Result;
use crate::film::Film;
use std::path::Path;

/// The film as 8-bit sRGB bytes (RGB, row-major), displayed as `d` says.
pub fn to_srgb8(film: &Film, d: &Display) -> Vec<u8> {
    let (shown, _) = display(&film.color, d);
    shown
        .iter()
        .flat_map(|c| c.to_array())
        .map(|l| (linear_to_srgb(l) * 255.0 + 0.5) as u8)
        .collect()
}

/// Writes the film as a PNG, displayed as `d` says, atomically.
pub fn write_png(film: &Film, d: &Display, path: &Path) -> Result<()> {
    write_rgb8(path, &to_srgb8(film, d), film.width, film.height)
}

/// Writes 8-bit RGB pixels (row-major) of `width` × `height` as a PNG, atomically.
pub fn write_rgb8(path: &Path, pixels: &[u8], width: u32, height: u32) -> Result<()> {
    write_atomically(path, |tmp| {
        image::save_buffer_with_format(
            tmp,
            pixels,
            width,
            height,
            image::ColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .map_err(|e| e.to_string())
    })
}
