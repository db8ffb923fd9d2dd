//! OpenEXR for science: one part, linear f32 channels, ZIP-compressed scanlines
//! (`SMALL_LOSSLESS`, which every reader tested handles; the crate's tiled RLE default crashes
//! some). Channels:
//! - `R`, `G`, `B`: linear radiance (linear sRGB primaries), unscaled by the PNG exposure;
//! - `Z`: world-frame distance to the visible surface (3.4e38 for sky);
//! - `D`: Doppler factor ν_observed/ν_emitted;
//! - `dir.X`, `dir.Y`, `dir.Z`: world-frame viewing direction (camera toward scene);
//! - `id`: the object seen by the pixel's first sample (−1 for sky);
//! - `albedo.R/G/B`: mean base colour of the surfaces seen;
//! - `N.X/Y/Z`: mean shading normal, in the seen surface's own rest frame.
//!
//! The scene's parameters go into the header as `terrell.*` text attributes.

use super::write_atomically;
use crate::error::{Error, Result};
use crate::film::Film;
use crate::film::NO_OBJECT;
use exr::prelude::*;
use std::path::Path;

/// Writes the film and its layers to `path`, atomically, with `metadata` in the header.
pub fn write_exr(film: &Film, metadata: &[(String, String)], path: &Path) -> Result<()> {
    let size = (film.width as usize, film.height as usize);
    let channel = |name: &str, values: Vec<f32>| AnyChannel::new(name, FlatSamples::F32(values));
    let rgb = |k: usize| film.color.iter().map(|c| c[k]).collect::<Vec<f32>>();
    let pick = |v: &[glam::Vec3], k: usize| v.iter().map(|d| d[k]).collect::<Vec<f32>>();
    let dir = |k: usize| pick(&film.direction, k);
    let channels = AnyChannels::sort(SmallVec::from_vec(vec![
        channel("R", rgb(0)),
        channel("G", rgb(1)),
        channel("B", rgb(2)),
        channel("Z", film.depth.clone()),
        channel("D", film.doppler.clone()),
        channel("dir.X", dir(0)),
        channel("dir.Y", dir(1)),
        channel("dir.Z", dir(2)),
        // Object ids as floats (exact below 2^24); sky is -1.
        channel(
            "id",
            film.object
                .iter()
                .map(|&o| if o == NO_OBJECT { -1.0 } else { o as f32 })
                .collect(),
        ),
        channel("albedo.R", pick(&film.albedo, 0)),
        channel("albedo.G", pick(&film.albedo, 1)),
        channel("albedo.B", pick(&film.albedo, 2)),
        channel("N.X", pick(&film.normal, 0)),
        channel("N.Y", pick(&film.normal, 1)),
        channel("N.Z", pick(&film.normal, 2)),
        // The variance of each colour channel's estimate (the error estimate).
        channel("variance.R", pick(&film.variance, 0)),
        channel("variance.G", pick(&film.variance, 1)),
        channel("variance.B", pick(&film.variance, 2)),
        channel("spp", film.samples.iter().map(|&n| n as f32).collect()),
    ]));
    let mut attributes = LayerAttributes::named("terrell");
    for (key, value) in metadata {
        let latin1: String = value
            .chars()
            .map(|c| if (c as u32) < 256 { c } else { '?' })
            .collect();
        if let (Some(k), Some(v)) = (
            Text::new_or_none(format!("terrell.{key}")),
            Text::new_or_none(latin1),
        ) {
            attributes.other.insert(k, AttributeValue::Text(v));
        }
    }
    let layer = Layer::new(size, attributes, Encoding::SMALL_LOSSLESS, channels);
    let image = Image::from_layer(layer);
    write_atomically(path, |tmp| {
        image.write().to_file(tmp).map_err(|e| e.to_string())
    })
}

/// The channels (name, values; sorted by name) and text header attributes of an EXR layer.
pub struct ExrLayers {
    pub channels: Vec<(String, Vec<f32>)>,
    pub attributes: Vec<(String, String)>,
}

impl ExrLayers {
    /// The values of channel `name`.
    pub fn channel(&self, name: &str) -> Option<&[f32]> {
        self.channels
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| &v[..])
    }
}

/// Reads every channel of the first layer of an EXR written by [`write_exr`], with its text
/// header attributes. Used by tests and tools.
pub fn read_layers(path: &Path) -> Result<ExrLayers> {
    let image =
        read_all_flat_layers_from_file(path).map_err(|e| Error::file(path, e.to_string()))?;
    let layer = image
        .layer_data
        .first()
        .ok_or_else(|| Error::file(path, "the file has no layer"))?;
    let channels = layer
        .channel_data
        .list
        .iter()
        .map(|c| {
            let values = match &c.sample_data {
                FlatSamples::F32(v) => v.clone(),
                FlatSamples::F16(v) => v.iter().map(|x| x.to_f32()).collect(),
                FlatSamples::U32(v) => v.iter().map(|&x| x as f32).collect(),
            };
            (c.name.to_string(), values)
        })
        .collect();
    let mut attributes: Vec<(String, String)> = layer
        .attributes
        .other
        .iter()
        .filter_map(|(k, v)| match v {
            AttributeValue::Text(t) => Some((k.to_string(), t.to_string())),
            _ => None,
        })
        .collect();
    attributes.sort();
    Ok(ExrLayers {
        channels,
        attributes,
    })
}
