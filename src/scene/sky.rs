//! The sky: world-frame radiance arriving from infinitely far away along a viewing direction.
//! World convention: +Y is up (as in glTF).

use super::light::Emitter;
use super::material::{Texture, Wrap};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;
use std::path::Path;

/// An equirectangular (latitude–longitude) radiance map, linear RGB, top row = zenith:
/// a texture that repeats in longitude and clamps at the poles.
#[derive(Clone, Debug)]
pub struct EnvMap(pub Texture);

/// Where sky light comes from.
#[derive(Clone, Debug)]
pub enum Sky {
    Uniform(Vec3),
    /// Blend from `horizon` (at the horizon) to `zenith` above, constant `ground` below.
    Gradient {
        zenith: Vec3,
        horizon: Vec3,
        ground: Vec3,
    },
    Map {
        map: EnvMap,
        /// Rotation about +Y, radians.
        rotation: f32,
        intensity: f32,
    },
    /// A uniform blackbody, e.g. a star's photosphere or (at 2.725 K) the cosmic microwave
    /// background, which only a large Doppler factor makes visible (physics.md §3.3).
    Blackbody(Emitter),
}

impl Sky {
    /// Radiance seen along the world-frame viewing direction `dir` (unit).
    pub fn radiance(&self, dir: Vec3) -> Vec3 {
        match self {
            Sky::Uniform(l) => *l,
            Sky::Gradient {
                zenith,
                horizon,
                ground,
            } => {
                if dir.y >= 0.0 {
                    // sqrt keeps the horizon band narrow, like a clear sky.
                    horizon.lerp(*zenith, dir.y.clamp(0.0, 1.0).sqrt())
                } else {
                    *ground
                }
            }
            Sky::Map {
                map,
                rotation,
                intensity,
            } => map.lookup(dir, *rotation) * *intensity,
            Sky::Blackbody(e) => e.rgb(),
        }
    }

    /// What the sky emits along `dir`: its RGB radiance, or its blackbody spectrum.
    #[inline]
    pub fn emitter(&self, dir: Vec3) -> Emitter {
        match self {
            Sky::Blackbody(e) => *e,
            _ => Emitter::Rgb(self.radiance(dir)),
        }
    }
}

impl EnvMap {
    /// Bilinear lookup of direction `dir`. The map's horizontal centre looks along −Z; `u`
    /// increases toward +X (seen from inside), `v` from the zenith (top row) to the nadir.
    pub fn lookup(&self, dir: Vec3, rotation: f32) -> Vec3 {
        let phi = dir.x.atan2(-dir.z) - rotation;
        let u = 0.5 + phi / (2.0 * PI);
        let v = dir.y.clamp(-1.0, 1.0).acos() / PI;
        self.0.sample(Vec2::new(u, v))
    }

    /// Reads an equirectangular map from OpenEXR (first RGBA layer) or Radiance HDR.
    pub fn load(path: &Path) -> Result<EnvMap, String> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("exr") => load_exr(path),
            Some("hdr") => load_hdr(path),
            _ => Err("expected an .exr or .hdr equirectangular image".into()),
        }
    }
}

fn load_exr(path: &Path) -> Result<EnvMap, String> {
    use exr::prelude::*;
    let image = read_first_rgba_layer_from_file(
        path,
        |resolution, _| {
            (
                resolution.width(),
                vec![Vec3::ZERO; resolution.width() * resolution.height()],
            )
        },
        |(width, texels), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            texels[pos.y() * *width + pos.x()] = Vec3::new(r, g, b);
        },
    )
    .map_err(|e| format!("cannot read OpenEXR image: {e}"))?;
    let size = image.layer_data.size;
    let (_, texels) = image.layer_data.channel_data.pixels;
    finish(size.width(), size.height(), texels)
}

fn load_hdr(path: &Path) -> Result<EnvMap, String> {
    let img = image::open(path).map_err(|e| format!("cannot read Radiance HDR image: {e}"))?;
    let rgb = img.to_rgb32f();
    let texels = rgb.pixels().map(|p| Vec3::from(p.0)).collect();
    finish(rgb.width() as usize, rgb.height() as usize, texels)
}

fn finish(width: usize, height: usize, texels: Vec<Vec3>) -> Result<EnvMap, String> {
    if width == 0 || height == 0 {
        return Err("the image is empty".into());
    }
    // Non-finite texels would poison every pixel that sees them.
    let texels = texels
        .into_iter()
        .map(|t| {
            if t.is_finite() {
                t.max(Vec3::ZERO)
            } else {
                Vec3::ZERO
            }
        })
        .collect();
    Ok(EnvMap(Texture {
        width: width as u32,
        height: height as u32,
        texels,
        wrap: [Wrap::Repeat, Wrap::ClampToEdge],
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equirect_axes() {
        // 4×2 map: each texel its own value, so the looked-up texel is identifiable.
        let texels = (0..8).map(|i| Vec3::splat(i as f32)).collect();
        let m = EnvMap(Texture {
            width: 4,
            height: 2,
            texels,
            wrap: [Wrap::Repeat, Wrap::ClampToEdge],
        });
        // −Z lies at u = 0.5, between texels 1 and 2 of the top row at the horizon's edge.
        let l = m.lookup(Vec3::new(0.0, 0.0, -1.0), 0.0);
        assert!((l.x - 3.5).abs() < 1e-5, "{l}");
        // Zenith is the top row, nadir the bottom row.
        assert!(m.lookup(Vec3::Y, 0.0).x < 4.0);
        assert!(m.lookup(-Vec3::Y, 0.0).x >= 4.0);
    }

    #[test]
    fn gradient_is_continuous_at_the_horizon() {
        let s = Sky::Gradient {
            zenith: Vec3::Z,
            horizon: Vec3::X,
            ground: Vec3::Y,
        };
        assert_eq!(s.radiance(Vec3::new(1.0, 0.0, 0.0)), Vec3::X);
        assert_eq!(s.radiance(Vec3::Y), Vec3::Z);
        assert_eq!(s.radiance(-Vec3::Y), Vec3::Y);
    }
}
