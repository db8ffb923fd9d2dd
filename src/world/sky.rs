//! The sky: world-frame radiance arriving from infinitely far away along a viewing direction.
//! World convention: +Y is up (as in glTF).

use super::light::Emitter;
use super::texture::{Wrap, wrap_index};
use crate::sampling::Distribution2D;
use crate::spectrum::upsample::UpsampledRgb;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;
use std::path::Path;

/// An equirectangular (latitude–longitude) radiance map, linear RGB, top row = zenith,
/// repeating in longitude and clamped at the poles, with the distribution that importance-
/// samples it (texel luminance × sin θ, so that samples follow the light per solid angle).
#[derive(Clone, Debug)]
pub struct EnvMap {
    width: u32,
    height: u32,
    texels: Vec<Vec3>,
    distribution: Distribution2D,
}

/// Where sky light comes from.
#[derive(Clone, Debug)]
pub enum Sky {
    Uniform(UpsampledRgb),
    /// Blend from `horizon` (at the horizon) to `zenith` above, constant `ground` below; in
    /// spectrum, the same blend of the two colours' spectra ([`Emitter::Mix`]).
    Gradient {
        zenith: UpsampledRgb,
        horizon: UpsampledRgb,
        ground: UpsampledRgb,
    },
    Map {
        map: EnvMap,
        /// Rotation about +Y, radians.
        rotation: f32,
        intensity: f32,
    },
    /// A uniform spectrum: a blackbody, e.g. a star's photosphere or (at 2.725 K) the cosmic
    /// microwave background, which only a large Doppler factor makes visible (docs/physics.md
    /// §3.3), or a given spectrum.
    Spectral(Emitter),
}

impl Sky {
    /// Feeds the sky to `d` (see [`super::digest`]); a map by its texels.
    pub fn digest(&self, d: &mut super::digest::Digest) {
        match self {
            Sky::Map {
                map,
                rotation,
                intensity,
            } => {
                d.debug(&(map.width, map.height, rotation, intensity));
                for t in &map.texels {
                    d.f32s(&t.to_array());
                }
            }
            other => d.debug(other),
        }
    }

    /// Radiance seen along the world-frame viewing direction `dir` (unit).
    pub fn radiance(&self, dir: Vec3) -> Vec3 {
        match self {
            Sky::Uniform(l) => l.rgb,
            Sky::Gradient {
                zenith,
                horizon,
                ground,
            } => {
                if dir.y >= 0.0 {
                    horizon.rgb.lerp(zenith.rgb, Sky::gradient_t(dir))
                } else {
                    ground.rgb
                }
            }
            Sky::Map {
                map,
                rotation,
                intensity,
            } => map.lookup(dir, *rotation) * *intensity,
            Sky::Spectral(e) => e.rgb(),
        }
    }

    /// What the sky emits along `dir`: its RGB radiance, or its blackbody spectrum.
    #[inline]
    pub fn emitter(&self, dir: Vec3) -> Emitter {
        match self {
            Sky::Spectral(e) => *e,
            Sky::Uniform(l) => Emitter::Upsampled(*l),
            Sky::Gradient {
                zenith, horizon, ..
            } if dir.y >= 0.0 => Emitter::Mix {
                a: *horizon,
                b: *zenith,
                t: Sky::gradient_t(dir),
            },
            Sky::Gradient { ground, .. } => Emitter::Upsampled(*ground),
            _ => Emitter::Rgb(self.radiance(dir)),
        }
    }

    /// A gradient's blend from the horizon (0) to the zenith (1) along `dir` (above the
    /// horizon): sqrt keeps the horizon band narrow, like a clear sky.
    #[inline]
    fn gradient_t(dir: Vec3) -> f32 {
        dir.y.clamp(0.0, 1.0).sqrt()
    }
}

impl EnvMap {
    /// A map from `width × height` linear RGB texels (top row first); non-finite or negative
    /// texels become black, since they would poison every pixel that sees them.
    pub fn new(width: u32, height: u32, texels: Vec<Vec3>) -> Result<EnvMap, String> {
        if width == 0 || height == 0 || texels.len() != width as usize * height as usize {
            return Err("the image is empty".into());
        }
        if let Some(i) = texels.iter().position(|t| !t.is_finite()) {
            let (x, y) = (i % width as usize, i / width as usize);
            return Err(format!(
                "texel ({x}, {y}) (column, row from the top) is {}; a sky map must hold finite \
                 radiance",
                texels[i]
            ));
        }
        // Small negative values are common in processed HDR images (ringing of resampling
        // filters): no radiance is negative, so they are read as zero.
        let texels: Vec<Vec3> = texels.into_iter().map(|t| t.max(Vec3::ZERO)).collect();
        let weights: Vec<f32> = texels
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let theta = PI * ((i / width as usize) as f32 + 0.5) / height as f32;
                crate::color::luminance(*t) * theta.sin()
            })
            .collect();
        let distribution = Distribution2D::new(&weights, width as usize, height as usize);
        Ok(EnvMap {
            width,
            height,
            texels,
            distribution,
        })
    }

    /// Bilinear lookup of direction `dir`. The map's horizontal centre looks along −Z; `u`
    /// increases toward +X (seen from inside), `v` from the zenith (top row) to the nadir.
    pub fn lookup(&self, dir: Vec3, rotation: f32) -> Vec3 {
        self.texel_bilinear(Self::uv_of(dir, rotation))
    }

    /// The map coordinates of direction `dir` (unit).
    fn uv_of(dir: Vec3, rotation: f32) -> Vec2 {
        let phi = dir.x.atan2(-dir.z) - rotation;
        Vec2::new(
            (0.5 + phi / (2.0 * PI)).rem_euclid(1.0),
            dir.y.clamp(-1.0, 1.0).acos() / PI,
        )
    }

    /// The direction of map coordinates `uv`, inverse of [`Self::uv_of`], and sin θ.
    fn dir_of(uv: Vec2, rotation: f32) -> (Vec3, f32) {
        let phi = (uv.x - 0.5) * 2.0 * PI + rotation;
        let (st, ct) = (uv.y * PI).sin_cos();
        let (sp, cp) = phi.sin_cos();
        (Vec3::new(st * sp, ct, -st * cp), st)
    }

    /// A direction drawn in proportion to the map's luminance per solid angle, its radiance and
    /// its density per unit solid angle (pdf_uv / (2π² sin θ)).
    pub fn sample(&self, u: Vec2, rotation: f32) -> (Vec3, f32) {
        let (uv, pdf_uv) = self.distribution.sample(u);
        let (dir, sin_theta) = Self::dir_of(uv, rotation);
        if sin_theta <= 1e-6 {
            return (dir, 0.0);
        }
        (dir, pdf_uv / (2.0 * PI * PI * sin_theta))
    }

    /// The density of [`Self::sample`] at direction `dir`.
    pub fn pdf(&self, dir: Vec3, rotation: f32) -> f32 {
        let uv = Self::uv_of(dir, rotation);
        let sin_theta = (uv.y * PI).sin();
        if sin_theta <= 1e-6 {
            return 0.0;
        }
        self.distribution.density(uv) / (2.0 * PI * PI * sin_theta)
    }

    fn texel_bilinear(&self, uv: Vec2) -> Vec3 {
        let (w, h) = (self.width as i64, self.height as i64);
        let x = uv.x * self.width as f32 - 0.5;
        let y = uv.y * self.height as f32 - 0.5;
        if !(x.is_finite() && y.is_finite()) {
            return self.texels[0];
        }
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let at = |xi: i64, yi: i64| {
            let xi = wrap_index(xi, w, Wrap::Repeat);
            let yi = wrap_index(yi, h, Wrap::ClampToEdge);
            self.texels[(yi * w + xi) as usize]
        };
        let top = at(x0, y0).lerp(at(x0 + 1, y0), fx);
        let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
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

/// Bytes a decoded sky map of `width × height` texels may take at its peak: the decoder's
/// image, our texels and the sampling distribution, each about one f32 RGB texel.
fn sky_bytes(width: u64, height: u64) -> u64 {
    width
        .saturating_mul(height)
        .saturating_mul(3 * std::mem::size_of::<Vec3>() as u64)
}

/// The size of the first layer in the file's header, refused before any pixel is allocated
/// when it is empty or beyond the memory budget.
fn check_exr_header(path: &Path) -> Result<(), String> {
    let meta = exr::meta::MetaData::read_from_file(path, false)
        .map_err(|e| format!("cannot read the OpenEXR header: {e}"))?;
    let header = meta
        .headers
        .first()
        .ok_or("the OpenEXR file has no image layer")?;
    // Quoted with escapes: a name is bytes from the file and may hold a line break.
    let names: Vec<String> = header
        .channels
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    let quoted: Vec<String> = names.iter().map(|n| format!("{n:?}")).collect();
    if !["R", "G", "B"].iter().all(|c| names.iter().any(|n| n == c)) {
        return Err(format!(
            "the OpenEXR image has no R, G and B channels (its first layer has {}); a sky map \
             must be colour",
            quoted.join(", ")
        ));
    }
    if let Some(c) = header
        .channels
        .list
        .iter()
        .find(|c| ["R", "G", "B"].contains(&c.name.to_string().as_str()))
        .filter(|c| c.sample_type == exr::meta::attribute::SampleType::U32)
    {
        return Err(format!(
            "the OpenEXR image's channel {:?} holds unsigned integers; a sky map's radiance \
             must be half or float",
            c.name.to_string()
        ));
    }
    let size = header.layer_size;
    let (w, h) = (size.width() as u64, size.height() as u64);
    if w == 0 || h == 0 {
        return Err(format!("the OpenEXR image is empty ({w} × {h} pixels)"));
    }
    crate::memory::check(&format!("the {w} × {h} sky map"), sky_bytes(w, h))
}

fn load_exr(path: &Path) -> Result<EnvMap, String> {
    use exr::prelude::*;
    check_exr_header(path)?;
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
    let reader = || {
        image::ImageReader::open(path)
            .and_then(|r| r.with_guessed_format())
            .map_err(|e| format!("cannot read Radiance HDR image: {e}"))
    };
    let (w, h) = reader()?
        .into_dimensions()
        .map_err(|e| format!("cannot read the Radiance HDR header: {e}"))?;
    if w == 0 || h == 0 {
        return Err(format!(
            "the Radiance HDR image is empty ({w} × {h} pixels)"
        ));
    }
    crate::memory::check(
        &format!("the {w} × {h} sky map"),
        sky_bytes(w as u64, h as u64),
    )?;
    let img = reader()?
        .decode()
        .map_err(|e| format!("cannot read Radiance HDR image: {e}"))?;
    let rgb = img.to_rgb32f();
    let texels = rgb.pixels().map(|p| Vec3::from(p.0)).collect();
    finish(rgb.width() as usize, rgb.height() as usize, texels)
}

fn finish(width: usize, height: usize, texels: Vec<Vec3>) -> Result<EnvMap, String> {
    let (Ok(w), Ok(h)) = (u32::try_from(width), u32::try_from(height)) else {
        return Err("the image is too large".into());
    };
    EnvMap::new(w, h, texels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equirect_axes() {
        // 4×2 map: each texel its own value, so the looked-up texel is identifiable.
        let texels = (0..8).map(|i| Vec3::splat(i as f32)).collect();
        let m = EnvMap::new(4, 2, texels).unwrap();
        // −Z lies at u = 0.5, between texels 1 and 2 of the top row at the horizon's edge.
        let l = m.lookup(Vec3::new(0.0, 0.0, -1.0), 0.0);
        assert!((l.x - 3.5).abs() < 1e-5, "{l}");
        // Zenith is the top row, nadir the bottom row.
        assert!(m.lookup(Vec3::Y, 0.0).x < 4.0);
        assert!(m.lookup(-Vec3::Y, 0.0).x >= 4.0);
    }

    /// Importance sampling is unbiased: E[L/pdf] over the map's samples is ∫ L dω, computed
    /// independently by midpoint quadrature in (θ, φ); and `pdf` agrees with `sample`.
    #[test]
    fn importance_sampling_integrates_the_map() {
        // A dim map with one bright texel off the equator, rotated.
        let (w, h) = (16, 8);
        let mut texels = vec![Vec3::splat(0.1); w * h];
        texels[2 * w + 5] = Vec3::splat(50.0);
        let m = EnvMap::new(w as u32, h as u32, texels).unwrap();
        let rot = 0.7;
        let (nt, np) = (400, 800);
        let mut exact = 0.0f64;
        for i in 0..nt {
            let theta = (i as f32 + 0.5) / nt as f32 * PI;
            for j in 0..np {
                let phi = (j as f32 + 0.5) / np as f32 * 2.0 * PI;
                let d = Vec3::new(
                    theta.sin() * phi.sin(),
                    theta.cos(),
                    -theta.sin() * phi.cos(),
                );
                exact += (m.lookup(d, rot).x * theta.sin()) as f64;
            }
        }
        exact *= (PI as f64 / nt as f64) * (2.0 * PI as f64 / np as f64);
        let n = 200_000;
        let (mut est, mut mismatched) = (0.0f64, 0);
        for k in 0..n {
            let u = Vec2::new(
                ((k as f64 + 0.5) / n as f64) as f32,
                ((k as f64 * 0.618_033_988_7).fract()) as f32,
            );
            let (d, pdf) = m.sample(u, rot);
            if pdf > 0.0 {
                // (On a cell's edge, rounding may put the direction back in its neighbour.)
                if (m.pdf(d, rot) / pdf - 1.0).abs() > 1e-2 {
                    mismatched += 1;
                }
                est += (m.lookup(d, rot).x / pdf) as f64;
            }
        }
        est /= n as f64;
        assert!((est / exact - 1.0).abs() < 0.02, "{est} vs {exact}");
        assert!(mismatched < n / 1000, "{mismatched} densities disagree");
    }

    /// A Radiance HDR file (written here with the `image` crate's encoder) loads with its
    /// values, orientation (top row = zenith) and a brightness far above 1.
    #[test]
    fn radiance_hdr_loads() {
        use image::ImageEncoder;
        let (w, h) = (8u32, 4u32);
        let texels: Vec<f32> = (0..w * h)
            .flat_map(|i| {
                let top = i / w == 0;
                if top {
                    [50.0f32, 40.0, 30.0]
                } else {
                    [0.5, 0.25, 0.125]
                }
            })
            .collect();
        let path = std::env::temp_dir().join(format!("terrell-sky-{}.hdr", std::process::id()));
        // The encoder takes the f32 texels as native-endian bytes.
        let raw: Vec<u8> = texels.iter().flat_map(|x| x.to_ne_bytes()).collect();
        let mut bytes = Vec::new();
        image::codecs::hdr::HdrEncoder::new(&mut bytes)
            .write_image(&raw, w, h, image::ExtendedColorType::Rgb32F)
            .unwrap();
        std::fs::write(&path, bytes).unwrap();
        let map = EnvMap::load(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        let zenith = map.lookup(Vec3::Y, 0.0);
        assert!(
            (zenith - Vec3::new(50.0, 40.0, 30.0)).abs().max_element() < 1.0,
            "{zenith}"
        );
        let nadir = map.lookup(-Vec3::Y, 0.0);
        assert!(
            (nadir - Vec3::new(0.5, 0.25, 0.125)).abs().max_element() < 0.01,
            "{nadir}"
        );
    }

    #[test]
    fn gradient_is_continuous_at_the_horizon() {
        let s = Sky::Gradient {
            zenith: UpsampledRgb::new(Vec3::Z),
            horizon: UpsampledRgb::new(Vec3::X),
            ground: UpsampledRgb::new(Vec3::Y),
        };
        assert_eq!(s.radiance(Vec3::new(1.0, 0.0, 0.0)), Vec3::X);
        assert_eq!(s.radiance(Vec3::Y), Vec3::Z);
        assert_eq!(s.radiance(-Vec3::Y), Vec3::Y);
    }
}
