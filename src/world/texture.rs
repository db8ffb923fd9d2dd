//! Image textures as glTF 2.0 defines them: 8-bit RGBA texels in sRGB (colours) or linear
//! (data: normals, roughness/metallic, occlusion) encoding, the sampler's wrap and filter
//! modes, a mip pyramid so that distant textures do not alias, and `KHR_texture_transform`.
//!
//! Texels stay 8-bit (a 2048² map costs 16 MiB plus a third for its mips, not 64) and are
//! decoded at lookup: a table for sRGB, a scale for linear. Mip levels are box-filtered in
//! *linear* values and re-encoded, as GPUs do for sRGB formats.

use crate::color::linear_to_srgb;
use glam::{Vec2, Vec4};
use std::sync::LazyLock;

/// Texture coordinate wrapping (glTF sampler modes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    Repeat,
    MirroredRepeat,
    ClampToEdge,
}

/// How texel codes become values (glTF: base colour, emissive and specular colour are sRGB;
/// everything else is linear).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Encoding {
    Srgb,
    Linear,
}

/// The sampler's filters: glTF's `magFilter` and `minFilter` (mipmapped or not).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Filter {
    /// Magnification picks the nearest texel instead of interpolating.
    pub nearest: bool,
    /// Minification blends between mip levels (trilinear); otherwise level 0 is always used.
    pub mipmaps: bool,
}

impl Default for Filter {
    /// Bilinear within a level, trilinear between levels: glTF's recommendation when a file
    /// leaves the sampler undefined.
    fn default() -> Self {
        Filter {
            nearest: false,
            mipmaps: true,
        }
    }
}

/// One level of the pyramid, row-major, top row first (glTF's UV origin is the top-left).
#[derive(Clone, Debug, PartialEq)]
struct Level {
    width: u32,
    height: u32,
    texels: Vec<[u8; 4]>,
}

/// An RGBA image texture with its sampler.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    levels: Vec<Level>,
    pub encoding: Encoding,
    pub wrap: [Wrap; 2],
    pub filter: Filter,
}

/// The 256 linear values of 8-bit sRGB codes.
static SRGB8: LazyLock<[f32; 256]> = LazyLock::new(crate::color::srgb8_table);

impl Texture {
    /// Feeds the sampler and every level's texels to `d` (see [`super::digest`]).
    pub fn digest(&self, d: &mut super::digest::Digest) {
        d.debug(&(self.encoding, self.wrap, self.filter));
        for l in &self.levels {
            d.debug(&(l.width, l.height));
            d.bytes(l.texels.as_flattened());
        }
    }

    /// A texture from `width × height` RGBA texels (top row first). Builds the mip pyramid
    /// when the filter asks for one. `texels.len()` must be `width·height`.
    pub fn new(
        width: u32,
        height: u32,
        texels: Vec<[u8; 4]>,
        encoding: Encoding,
        wrap: [Wrap; 2],
        filter: Filter,
    ) -> Texture {
        assert_eq!(texels.len(), width as usize * height as usize);
        let mut levels = vec![Level {
            width,
            height,
            texels,
        }];
        if filter.mipmaps {
            while let Some(next) = levels.last().and_then(|l| downsample(l, encoding)) {
                levels.push(next);
            }
        }
        Texture {
            levels,
            encoding,
            wrap,
            filter,
        }
    }

    /// Width and height of level 0.
    pub fn size(&self) -> (u32, u32) {
        (self.levels[0].width, self.levels[0].height)
    }

    /// Number of mip levels (1 without mipmaps).
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// The linear value of texel code `c` in channel `channel` (alpha is always linear).
    #[inline]
    fn decode(&self, c: [u8; 4]) -> Vec4 {
        match self.encoding {
            Encoding::Srgb => {
                let t = &*SRGB8;
                Vec4::new(
                    t[c[0] as usize],
                    t[c[1] as usize],
                    t[c[2] as usize],
                    c[3] as f32 / 255.0,
                )
            }
            Encoding::Linear => Vec4::from(c.map(|v| v as f32)) / 255.0,
        }
    }

    /// The filtered linear RGBA at `uv` for a footprint of 2^`lod_uv` texture-coordinate units
    /// (the ray cone's width projected into UV space; −∞ for a point): trilinear between the
    /// two mip levels around log2(footprint in texels), bilinear or nearest within a level.
    pub fn sample(&self, uv: Vec2, lod_uv: f32) -> Vec4 {
        if !uv.is_finite() {
            return self.decode(self.levels[0].texels[0]);
        }
        let (w, h) = self.size();
        let lod = lod_uv + 0.5 * ((w as f32) * (h as f32)).log2();
        let top = (self.levels.len() - 1) as f32;
        if !self.filter.mipmaps || lod.is_nan() || lod <= 0.0 {
            return self.sample_level(0, uv);
        }
        let lod = lod.min(top);
        let (l0, f) = (lod.floor(), lod.fract());
        let a = self.sample_level(l0 as usize, uv);
        if f == 0.0 {
            return a;
        }
        a.lerp(self.sample_level(l0 as usize + 1, uv), f)
    }

    fn sample_level(&self, level: usize, uv: Vec2) -> Vec4 {
        let l = &self.levels[level];
        let (w, h) = (l.width as i64, l.height as i64);
        let at = |xi: i64, yi: i64| {
            let xi = wrap_index(xi, w, self.wrap[0]);
            let yi = wrap_index(yi, h, self.wrap[1]);
            self.decode(l.texels[(yi * w + xi) as usize])
        };
        let (x, y) = (uv.x * l.width as f32, uv.y * l.height as f32);
        if self.filter.nearest && level == 0 {
            return at(x.floor() as i64, y.floor() as i64);
        }
        // Texel centres at half-integers.
        let (x, y) = (x - 0.5, y - 0.5);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let top = at(x0, y0).lerp(at(x0 + 1, y0), fx);
        let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }
}

/// The next mip level (half size, each side at least 1, box filter over the 2×2 — or 2×1 —
/// block in linear values), or `None` at 1 × 1.
fn downsample(l: &Level, encoding: Encoding) -> Option<Level> {
    if l.width == 1 && l.height == 1 {
        return None;
    }
    let (w, h) = ((l.width / 2).max(1), (l.height / 2).max(1));
    let (sx, sy) = (l.width / w, l.height / h);
    let decode = |c: u8| match encoding {
        Encoding::Srgb => SRGB8[c as usize],
        Encoding::Linear => c as f32 / 255.0,
    };
    let encode = |v: f32| {
        let e = match encoding {
            Encoding::Srgb => linear_to_srgb(v),
            Encoding::Linear => v.clamp(0.0, 1.0),
        };
        (e * 255.0).round() as u8
    };
    let mut texels = Vec::with_capacity((w * h) as usize);
    for y in 0..h {
        for x in 0..w {
            let mut sum = [0f32; 4];
            for dy in 0..sy {
                for dx in 0..sx {
                    let c = l.texels[((y * sy + dy) * l.width + x * sx + dx) as usize];
                    for k in 0..3 {
                        sum[k] += decode(c[k]);
                    }
                    sum[3] += c[3] as f32 / 255.0;
                }
            }
            let n = (sx * sy) as f32;
            texels.push([
                encode(sum[0] / n),
                encode(sum[1] / n),
                encode(sum[2] / n),
                (sum[3] / n * 255.0).round() as u8,
            ]);
        }
    }
    Some(Level {
        width: w,
        height: h,
        texels,
    })
}

/// Where integer texel coordinate `i` lands in `0..n` under `wrap`.
pub fn wrap_index(i: i64, n: i64, wrap: Wrap) -> i64 {
    match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::ClampToEdge => i.clamp(0, n - 1),
        Wrap::MirroredRepeat => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    }
}

/// `KHR_texture_transform`: uv′ = T(offset) · R(rotation) · S(scale) · uv, with the rotation
/// matrix [[cos, sin], [−sin, cos]] of the extension's specification (counter-clockwise in the
/// image, whose v axis points down).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    pub offset: Vec2,
    pub rotation: f32,
    pub scale: Vec2,
}

impl UvTransform {
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let (s, c) = self.rotation.sin_cos();
        let p = uv * self.scale;
        Vec2::new(c * p.x + s * p.y, -s * p.x + c * p.y) + self.offset
    }

    /// How much the transform scales areas (|det|), for the texture footprint.
    pub fn area_scale(&self) -> f32 {
        (self.scale.x * self.scale.y).abs()
    }
}

/// A material's use of a texture: which image, which texture coordinate set, which transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureRef {
    pub texture: u32,
    /// TEXCOORD_0 or TEXCOORD_1.
    pub texcoord: u8,
    pub transform: Option<UvTransform>,
}

impl TextureRef {
    /// The filtered linear RGBA this reference reads at the shading point's coordinate sets
    /// `uv`, for a footprint of 2^`lod_uv` (in coordinate units, before the transform).
    #[inline]
    pub fn sample(&self, uv: [Vec2; 2], lod_uv: f32, textures: &[Texture]) -> Vec4 {
        let mut p = uv[self.texcoord.min(1) as usize];
        let mut lod = lod_uv;
        if let Some(t) = &self.transform {
            p = t.apply(p);
            lod += 0.5 * t.area_scale().max(1e-12).log2();
        }
        textures[self.texture as usize].sample(p, lod)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::color::srgb_to_linear;

    fn grey(codes: &[u8], width: u32, encoding: Encoding, filter: Filter) -> Texture {
        let texels = codes.iter().map(|&c| [c, c, c, 255]).collect();
        let height = codes.len() as u32 / width;
        Texture::new(
            width,
            height,
            texels,
            encoding,
            [Wrap::ClampToEdge; 2],
            filter,
        )
    }

    const BILINEAR: Filter = Filter {
        nearest: false,
        mipmaps: false,
    };

    #[test]
    fn srgb_codes_decode_to_the_standard_values() {
        // Hand-computed from IEC 61966-2-1: code 128 → ((128/255 + 0.055)/1.055)^2.4.
        let t = grey(&[128], 1, Encoding::Srgb, BILINEAR);
        let v = t.sample(Vec2::splat(0.5), f32::NEG_INFINITY);
        assert!((v.x - 0.215_861).abs() < 1e-5, "{v}");
        assert_eq!(v.w, 1.0);
        // Code 10 is on the linear toe: 10/255/12.92.
        assert!((srgb_to_linear(10.0 / 255.0) - 0.003_035_27).abs() < 1e-7);
        // The same code read as data is 128/255.
        let l = grey(&[128], 1, Encoding::Linear, BILINEAR);
        assert!((l.sample(Vec2::splat(0.5), 0.0).x - 128.0 / 255.0).abs() < 1e-6);
    }

    #[test]
    fn bilinear_between_texel_centres_and_nearest_snaps() {
        let t = grey(&[0, 255], 2, Encoding::Linear, BILINEAR);
        assert_eq!(t.sample(Vec2::new(0.25, 0.5), 0.0).x, 0.0);
        assert_eq!(t.sample(Vec2::new(0.75, 0.5), 0.0).x, 1.0);
        assert!((t.sample(Vec2::new(0.5, 0.5), 0.0).x - 0.5).abs() < 1e-6);
        let n = grey(
            &[0, 255],
            2,
            Encoding::Linear,
            Filter {
                nearest: true,
                mipmaps: false,
            },
        );
        assert_eq!(n.sample(Vec2::new(0.49, 0.5), 0.0).x, 0.0);
        assert_eq!(n.sample(Vec2::new(0.51, 0.5), 0.0).x, 1.0);
    }

    #[test]
    fn wrap_modes() {
        assert_eq!(wrap_index(-1, 4, Wrap::Repeat), 3);
        assert_eq!(wrap_index(-1, 4, Wrap::ClampToEdge), 0);
        assert_eq!(wrap_index(-1, 4, Wrap::MirroredRepeat), 0);
        assert_eq!(wrap_index(5, 4, Wrap::MirroredRepeat), 2);
        let mut t = grey(&[0, 255], 2, Encoding::Linear, BILINEAR);
        t.wrap = [Wrap::Repeat; 2];
        // Repeat wraps the right edge onto the left texel.
        assert!((t.sample(Vec2::new(1.0, 0.5), 0.0).x - 0.5).abs() < 1e-6);
    }

    #[test]
    fn mip_levels_average_in_linear_light_and_far_lookups_use_them() {
        // A 4×4 checker of black and white sRGB codes: its average is linear 0.5, which is
        // sRGB code 188, not the 128 a naive average of codes would give.
        let codes: Vec<u8> = (0..16)
            .map(|i| if (i % 4 + i / 4) % 2 == 0 { 0 } else { 255 })
            .collect();
        let t = grey(&codes, 4, Encoding::Srgb, Filter::default());
        assert_eq!(t.levels(), 3);
        let far = t.sample(Vec2::splat(0.3), 0.0); // footprint = the whole texture
        assert!((far.x - 0.5).abs() < 0.01, "{far}");
        // A point footprint reads level 0 (a black or white texel, or a blend of neighbours).
        let near = t.sample(Vec2::new(0.125, 0.125), f32::NEG_INFINITY);
        assert_eq!(near.x, 0.0);
        // Halfway (in log2) between levels 1 and 2 blends them.
        let mid = t.sample(Vec2::splat(0.3), -0.5);
        assert!((mid.x - 0.5).abs() < 0.01);
    }

    #[test]
    fn texture_transform_matches_the_specification() {
        // Scale, then rotate by 90° (u → −v), then offset — worked by hand from the
        // extension's matrices.
        let t = UvTransform {
            offset: Vec2::new(0.5, 1.0),
            rotation: std::f32::consts::FRAC_PI_2,
            scale: Vec2::new(2.0, 3.0),
        };
        let p = t.apply(Vec2::new(1.0, 0.0)); // S → (2, 0); R → (0, −2); T → (0.5, −1)
        assert!((p - Vec2::new(0.5, -1.0)).length() < 1e-6, "{p}");
        let q = t.apply(Vec2::new(0.0, 1.0)); // S → (0, 3); R → (3, 0); T → (3.5, 1)
        assert!((q - Vec2::new(3.5, 1.0)).length() < 1e-6, "{q}");
        assert_eq!(t.area_scale(), 6.0);
        // A reference on coordinate set 1 reads the second set.
        let tex = grey(&[0, 255], 2, Encoding::Linear, BILINEAR);
        let r = TextureRef {
            texture: 0,
            texcoord: 1,
            transform: None,
        };
        let uv = [Vec2::new(0.25, 0.5), Vec2::new(0.75, 0.5)];
        assert_eq!(r.sample(uv, 0.0, std::slice::from_ref(&tex)).x, 1.0);
    }
}
