//! 8-bit sRGB PNG for viewing: linear radiance × 2^exposure, clipped to [0, 1], sRGB-encoded.

use super::write_atomically;
use crate::color::linear_to_srgb;
use crate::error::Result;
use crate::render::Film;
use std::path::Path;

/// The film as 8-bit sRGB bytes (RGB, row-major) at `exposure` stops.
pub fn to_srgb8(film: &Film, exposure: f32) -> Vec<u8> {
    let scale = exposure.exp2();
    film.color
        .iter()
        .flat_map(|c| (*c * scale).to_array())
        .map(|l| (linear_to_srgb(l) * 255.0 + 0.5) as u8)
        .collect()
}

/// Writes the film as a PNG at `exposure` stops, atomically.
pub fn write_png(film: &Film, exposure: f32, path: &Path) -> Result<()> {
    let bytes = to_srgb8(film, exposure);
    write_atomically(path, |tmp| {
        image::save_buffer_with_format(
            tmp,
            &bytes,
            film.width,
            film.height,
            image::ColorType::Rgb8,
            image::ImageFormat::Png,
        )
        .map_err(|e| e.to_string())
    })
}
