//! 8-bit sRGB PNG for viewing: exposure, tone curve and gamut mapping ([`super::tonemap`]),
//! then the sRGB transfer curve.

use super::annotate;
use super::srgb8;
use super::tonemap::{Display, display, false_colour_map};
use super::write_atomically;
use crate::error::Result;
use crate::film::Film;
use image::RgbImage;
use std::path::Path;

/// The film as 8-bit sRGB bytes (RGB, row-major), displayed as `d` says.
pub fn to_srgb8(film: &Film, d: &Display) -> Vec<u8> {
    encode(&display(&film.color, d).0)
}

fn encode(shown: &[glam::Vec3]) -> Vec<u8> {
    use rayon::prelude::*;
    // An indexed collect writes each pixel in place (no serial zeroing of the buffer first).
    let pixels: Vec<[u8; 3]> = shown
        .par_iter()
        .map(|c| c.to_array().map(srgb8::encode))
        .collect();
    pixels.into_flattened()
}

/// What the false-colour bar says its values are.
pub const FALSE_COLOUR_TITLE: &str = "log10 luminance (scene units)";

/// The film as its PNG shows it, displayed as `d` says; a false-colour image gets its colour
/// bar below (the log₁₀ luminance range shown, [`annotate::with_colour_bar`]).
pub fn display_image(film: &Film, d: &Display) -> RgbImage {
    let (shown, range) = display(&film.color, d);
    let img = RgbImage::from_raw(film.width, film.height, encode(&shown))
        .expect("one display colour per pixel");
    match range {
        Some((lo, hi)) => {
            annotate::with_colour_bar(&img, lo, hi, &false_colour_map, FALSE_COLOUR_TITLE)
        }
        None => img,
    }
}

/// Writes the film as a PNG, displayed as `d` says ([`display_image`]), atomically.
pub fn write_png(film: &Film, d: &Display, path: &Path) -> Result<()> {
    let img = display_image(film, d);
    write_rgb8(path, img.as_raw(), img.width(), img.height())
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
