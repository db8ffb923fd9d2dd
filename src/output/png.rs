//! 8-bit sRGB PNG for viewing: exposure, tone curve and gamut mapping ([`super::tonemap`]),
//! then the sRGB transfer curve.

use super::annotate;
use super::srgb8;
use super::tonemap::{Display, display, display_into, false_colour_map};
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
    let pixels: Vec<[u8; 3]> = shown.par_iter().map(encode_colour).collect();
    pixels.into_flattened()
}

/// A displayed colour's three sRGB codes. Written out: `to_array().map(..)` went through
/// a closure call per channel, 2 % of a viewer's moving frame.
#[inline]
fn encode_colour(c: &glam::Vec3) -> [u8; 3] {
    [srgb8::encode(c.x), srgb8::encode(c.y), srgb8::encode(c.z)]
}

/// [`encode`] into `bytes`, three per colour of `shown` (the lengths agree).
fn encode_into(shown: &[glam::Vec3], bytes: &mut [u8]) {
    use rayon::prelude::*;
    bytes
        .par_chunks_exact_mut(3)
        .zip(shown.par_iter())
        .for_each(|(px, c)| px.copy_from_slice(&encode_colour(c)));
}

/// What the false-colour bar says its values are.
pub const FALSE_COLOUR_TITLE: &str = "log10 luminance (scene units)";

/// The film as its PNG shows it, displayed as `d` says; a false-colour image gets its colour
/// bar below (the log₁₀ luminance range shown, [`annotate::with_colour_bar`]).
pub fn display_image(film: &Film, d: &Display) -> RgbImage {
    display_image_reusing(film, d, &mut Vec::new(), Vec::new())
}

/// [`display_image`] in memory that is reused: `shown` for the displayed colours, and `bytes`
/// (a previous image's, say) for the pixels, so that a viewer's frame of the same size as the
/// last one allocates nothing.
pub fn display_image_reusing(
    film: &Film,
    d: &Display,
    shown: &mut Vec<glam::Vec3>,
    mut bytes: Vec<u8>,
) -> RgbImage {
    let range = display_into(&film.color, d, shown);
    if bytes.len() == 3 * shown.len() {
        encode_into(shown, &mut bytes);
    } else {
        bytes = encode(shown);
    }
    let img =
        RgbImage::from_raw(film.width, film.height, bytes).expect("one display colour per pixel");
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::tonemap::{Exposure, ToneMap};
    use glam::Vec3;

    /// Reused memory holding another image's values (larger, then of the same size) gives the
    /// same picture as fresh memory, for every tone map.
    #[test]
    fn reused_buffers_give_the_fresh_picture() {
        let mut film = Film::new(37, 11);
        for (i, c) in film.color.iter_mut().enumerate() {
            let x = i as f32;
            *c = Vec3::new(
                (x * 0.37).sin().abs() * 4.0,
                (x * 0.11).fract(),
                -0.1 + x * 1e-3,
            );
        }
        for tone_map in [ToneMap::Clip, ToneMap::Reinhard, ToneMap::FalseColour] {
            let d = Display {
                tone_map,
                exposure: Exposure::Auto(0.0),
            };
            let fresh = display_image(&film, &d);
            let mut shown = vec![Vec3::splat(7.0); 2000];
            let same_size = vec![0xab; 3 * film.color.len()];
            for bytes in [vec![0x5a; 10_000], same_size] {
                let again = display_image_reusing(&film, &d, &mut shown, bytes);
                assert_eq!(again, fresh, "{tone_map:?}");
            }
        }
    }
}
