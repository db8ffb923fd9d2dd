//! The film's layers as files hold them: one table, [`LAYERS`], that every writer, reader and
//! copier of films iterates (the EXR writer, tile assembly, side-by-side journey frames, the
//! memory budget, the docs test). A new layer is a field of [`Film`] and one row here; a test
//! (`tests/it/layers.rs`) fails if a field does not survive every path.

use super::{Film, NO_OBJECT};
use glam::Vec3;

/// One layer of a film: its EXR channels and how one pixel's values are read and written.
pub struct Layer {
    /// The layer's name in docs and messages.
    pub name: &'static str,
    /// Its OpenEXR channel names, one to three, in the order of [`Layer::get`]'s values.
    pub channels: &'static [&'static str],
    /// What it holds, in one line (the EXR writer's docs, `docs` tables).
    pub meaning: &'static str,
    /// Pixel `i`'s values as f32 channels (the unused ones 0).
    pub get: fn(&Film, usize) -> [f32; 3],
    /// Sets pixel `i` from values that [`Layer::get`] made: `set(get(f, i))` is the identity.
    pub set: fn(&mut Film, usize, [f32; 3]),
}

/// A vector layer's three values.
fn v3(v: Vec3) -> [f32; 3] {
    v.to_array()
}

/// Every layer of a film, in the order files list them.
pub const LAYERS: &[Layer] = &[
    Layer {
        name: "color",
        channels: &["R", "G", "B"],
        meaning: "linear radiance (linear sRGB primaries), unscaled by the PNG exposure",
        get: |f, i| v3(f.color[i]),
        set: |f, i, v| f.color[i] = Vec3::from_array(v),
    },
    Layer {
        name: "depth",
        channels: &["Z"],
        meaning: "world-frame distance to the visible surface (3.4e38 for sky)",
        get: |f, i| [f.depth[i], 0.0, 0.0],
        set: |f, i, v| f.depth[i] = v[0],
    },
    Layer {
        name: "doppler",
        channels: &["D"],
        meaning: "Doppler factor D = ν_observed/ν_emitted",
        get: |f, i| [f.doppler[i], 0.0, 0.0],
        set: |f, i, v| f.doppler[i] = v[0],
    },
    Layer {
        name: "direction",
        channels: &["dir.X", "dir.Y", "dir.Z"],
        meaning: "world-frame viewing direction (camera toward scene)",
        get: |f, i| v3(f.direction[i]),
        set: |f, i, v| f.direction[i] = Vec3::from_array(v),
    },
    Layer {
        name: "object",
        channels: &["id"],
        meaning: "the object seen by the pixel's first sample (−1 for sky; exact below 2^24)",
        get: |f, i| {
            let o = f.object[i];
            [if o == NO_OBJECT { -1.0 } else { o as f32 }, 0.0, 0.0]
        },
        set: |f, i, v| f.object[i] = if v[0] < 0.0 { NO_OBJECT } else { v[0] as u32 },
    },
    Layer {
        name: "albedo",
        channels: &["albedo.R", "albedo.G", "albedo.B"],
        meaning: "mean base colour of the surfaces seen",
        get: |f, i| v3(f.albedo[i]),
        set: |f, i, v| f.albedo[i] = Vec3::from_array(v),
    },
    Layer {
        name: "normal",
        channels: &["N.X", "N.Y", "N.Z"],
        meaning: "mean shading normal, in the seen surface's own rest frame",
        get: |f, i| v3(f.normal[i]),
        set: |f, i, v| f.normal[i] = Vec3::from_array(v),
    },
    Layer {
        name: "variance",
        channels: &["variance.R", "variance.G", "variance.B"],
        meaning: "the variance of each colour channel's estimate (the error estimate)",
        get: |f, i| v3(f.variance[i]),
        set: |f, i, v| f.variance[i] = Vec3::from_array(v),
    },
    Layer {
        name: "samples",
        channels: &["spp"],
        meaning: "samples taken in the pixel (all equal unless sampling was adaptive)",
        get: |f, i| [f.samples[i] as f32, 0.0, 0.0],
        set: |f, i, v| f.samples[i] = v[0] as u32,
    },
];

/// The number of f32 channels of [`LAYERS`].
pub const fn channel_count() -> u64 {
    let mut n = 0;
    let mut k = 0;
    while k < LAYERS.len() {
        n += LAYERS[k].channels.len() as u64;
        k += 1;
    }
    n
}

impl Film {
    /// Copies every layer of pixel `i` of `from` into pixel `o` of `self`.
    pub fn copy_pixel(&mut self, o: usize, from: &Film, i: usize) {
        for layer in LAYERS {
            (layer.set)(self, o, (layer.get)(from, i));
        }
    }

    /// Channel `k` of `layer` for every pixel, in pixel order.
    pub fn channel(&self, layer: &Layer, k: usize) -> Vec<f32> {
        (0..self.color.len())
            .map(|i| (layer.get)(self, i)[k])
            .collect()
    }
}
