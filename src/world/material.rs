//! Surface materials and their textures (world-frame reflectance, linear RGB).
//!
//! A material is glTF 2.0's: a base colour (constant, a procedural pattern, or a texture times
//! a factor), metallic and roughness or the specular-glossiness workflow, the dielectric
//! specular layer, normal, occlusion and emissive maps, alpha mode and sidedness. The BSDF
//! they feed is `render::bsdf`.

pub use super::texture::{Encoding, Filter, Texture, TextureRef, UvTransform, Wrap};
use crate::spectrum::SpectrumId;
use glam::{Vec2, Vec3, Vec4};

/// How the base colour varies over a surface.
#[derive(Clone, Debug, PartialEq)]
pub enum Albedo {
    Constant(Vec3),
    /// Squares of `size` in texture units, alternating `a` and `b`.
    Checker {
        size: f32,
        a: Vec3,
        b: Vec3,
    },
    /// Lines of `line_width` (colour `b`) every `size` texture units on `a`.
    Grid {
        size: f32,
        line_width: f32,
        a: Vec3,
        b: Vec3,
    },
    /// `factor` × an image texture (its alpha is the material's coverage).
    Texture {
        factor: Vec3,
        texture: TextureRef,
    },
    /// A clock face on the unit disc of texture coordinates (centre 0, 12 o'clock at +v): a
    /// hand of colour `hand` on `face`, turning once per `period` of the surface's own time
    /// (light-travel units, c = 1), plus twelve hour marks. Evaluated at the emission event,
    /// so a clock seen in motion shows its retarded, Doppler-rated time (docs/physics.md §5.1).
    Clock {
        period: f64,
        face: Vec3,
        hand: Vec3,
    },
}

/// Where the hand of a [`Albedo::Clock`] points at `time`: the clockwise angle from 12
/// o'clock, in radians in [0, 2π).
pub fn clock_hand_angle(time: f64, period: f64) -> f64 {
    std::f64::consts::TAU * (time / period).rem_euclid(1.0)
}

/// Whether texture point `uv` of a clock face is on the hand (at `angle`) or an hour mark.
fn on_clock_mark(uv: Vec2, angle: f64) -> bool {
    let (s, c) = angle.sin_cos();
    let along = uv.x * s as f32 + uv.y * c as f32;
    let across = uv.x * c as f32 - uv.y * s as f32;
    if (-0.1..0.8).contains(&along) && across.abs() < 0.05 {
        return true;
    }
    let r = uv.length();
    let nearest_hour = (uv.x.atan2(uv.y) / (std::f32::consts::TAU / 12.0)).round();
    let mark = nearest_hour * std::f32::consts::TAU / 12.0;
    let off = r * (uv.x.atan2(uv.y) - mark).sin().abs();
    (0.85..0.97).contains(&r) && off < 0.03
}

/// How a material's alpha (base colour alpha × factor) is used (glTF `alphaMode`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlphaMode {
    /// Alpha is ignored: the surface is opaque.
    Opaque,
    /// The surface exists where alpha ≥ the cutoff and is absent elsewhere (leaves, fences).
    Mask { cutoff: f32 },
    /// Partial coverage: a ray meets the surface with probability alpha (stochastic
    /// transparency: the mean over samples is alpha·surface + (1 − alpha)·behind, the
    /// ray-traced equivalent of "over" compositing, in any order).
    Blend,
}

/// The two glTF shading workflows. Both end in the same BSDF (`render::bsdf`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Workflow {
    /// Core glTF: base colour, metallic and roughness; the texture's G channel scales
    /// roughness and its B channel metallic.
    MetallicRoughness { texture: Option<TextureRef> },
    /// `KHR_materials_pbrSpecularGlossiness`: the base colour is the diffuse colour, the
    /// specular colour is F0, roughness = 1 − glossiness; the texture holds specular (RGB,
    /// sRGB) and glossiness (A).
    SpecularGlossiness {
        specular: Vec3,
        glossiness: f32,
        texture: Option<TextureRef>,
    },
}

/// The dielectric specular layer: F0 = min(F0(ior) · colour, 1), weighted by `weight`
/// (core glTF with `KHR_materials_ior` and `KHR_materials_specular`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Specular {
    /// F0 at normal incidence before the colour, ((ior − 1)/(ior + 1))² = 0.04 for ior 1.5.
    pub f0: f32,
    pub color: Vec3,
    pub weight: f32,
    /// Specular colour texture (RGB, sRGB).
    pub color_texture: Option<TextureRef>,
    /// Specular weight texture (A channel).
    pub weight_texture: Option<TextureRef>,
}

impl Default for Specular {
    fn default() -> Self {
        Specular {
            f0: 0.04,
            color: Vec3::ONE,
            weight: 1.0,
            color_texture: None,
            weight_texture: None,
        }
    }
}

/// A world-frame surface material: glTF 2.0's, which the procedural objects share.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Base colour (the diffuse colour in the specular-glossiness workflow), linear RGB.
    pub albedo: Albedo,
    /// The base colour factor's alpha.
    pub opacity: f32,
    pub alpha_mode: AlphaMode,
    /// Both faces are visible; otherwise a ray meeting the back face passes through, as back-
    /// face culling makes it in a rasteriser.
    pub double_sided: bool,
    /// Perceptual roughness in [0, 1]; the GGX α is its square.
    pub roughness: f32,
    pub metallic: f32,
    pub workflow: Workflow,
    pub specular: Specular,
    /// Tangent-space normal map and its scale on X and Y.
    pub normal_map: Option<(TextureRef, f32)>,
    /// Ambient occlusion (R channel) and its strength; it darkens indirect light only.
    pub occlusion: Option<(TextureRef, f32)>,
    /// Emitted radiance (linear RGB, strength included), times `emission_texture` if any.
    pub emission: Vec3,
    pub emission_texture: Option<TextureRef>,
    /// Spectra given in the scene file for this material, in place of its RGB colours on the
    /// spectral path.
    pub spectra: MaterialSpectra,
}

/// A material's colours given as spectra (`World::spectra`): the base (diffuse) reflectance
/// and the emitted radiance. On the spectral path they replace the base colour (factor and
/// texture) and the emission (factor and texture); the RGB path uses their colours at rest.
/// A metal's F0 keeps the RGB colour.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MaterialSpectra {
    pub albedo: Option<SpectrumId>,
    pub emission: Option<SpectrumId>,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            albedo: Albedo::Constant(Vec3::splat(0.7)),
            opacity: 1.0,
            alpha_mode: AlphaMode::Opaque,
            double_sided: true,
            roughness: 0.6,
            metallic: 0.0,
            workflow: Workflow::MetallicRoughness { texture: None },
            specular: Specular::default(),
            normal_map: None,
            occlusion: None,
            emission: Vec3::ZERO,
            emission_texture: None,
            spectra: MaterialSpectra::default(),
        }
    }
}

/// Everything shading needs of a material at one point, textures read.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    /// Base (or diffuse) colour.
    pub base: Vec3,
    /// Whether `base` was read from a texture (and so changes from point to point).
    pub base_is_texel: bool,
    pub metallic: f32,
    pub roughness: f32,
    /// The dielectric layer's F0 colour (≤ 1) and weight (its F90).
    pub f0: Vec3,
    pub specular_weight: f32,
    /// Multiplier of indirect light, 1 without an occlusion map.
    pub occlusion: f32,
    pub emission: Vec3,
    /// The normal map's tangent-space normal (scaled, not normalised), if the material has one.
    pub normal_ts: Option<Vec3>,
    pub spectra: MaterialSpectra,
}

impl Material {
    /// Whether a ray can pass through parts of this surface (cut-outs, blending, or culled back
    /// faces), so that its intersections must be filtered.
    pub fn see_through(&self) -> bool {
        !self.double_sided || self.alpha_mode != AlphaMode::Opaque
    }

    /// Alpha at texture coordinates `uv` (base colour alpha × factor).
    pub fn alpha_at(&self, uv: [Vec2; 2], textures: &[Texture]) -> f32 {
        match &self.albedo {
            Albedo::Texture { texture, .. } => {
                self.opacity * texture.sample(uv, f32::NEG_INFINITY, textures).w
            }
            _ => self.opacity,
        }
    }

    /// The emitted radiance at texture coordinates `uv`.
    pub fn emission_at(&self, uv: [Vec2; 2], lod: f32, textures: &[Texture]) -> Vec3 {
        match &self.emission_texture {
            None => self.emission,
            Some(t) => self.emission * t.sample(uv, lod, textures).truncate(),
        }
    }

    /// The base colour at texture coordinates `uv`, with a footprint of 2^`lod` coordinate
    /// units, of a surface seen at its own `time` (light-travel units; only animated patterns
    /// use it).
    pub fn albedo_at(&self, uv: [Vec2; 2], lod: f32, textures: &[Texture], time: f64) -> Vec3 {
        let p = uv[0];
        match &self.albedo {
            Albedo::Constant(c) => *c,
            Albedo::Checker { size, a, b } => {
                let cell = p / *size;
                // Even cells (x + y) take `a`: half of an even integer is whole. (A floor
                // instead of rem_euclid's fmod call; the same choice for every finite cell.)
                let half = 0.5 * (floor(cell.x) + floor(cell.y));
                if half.is_finite() && half == floor(half) {
                    *a
                } else {
                    *b
                }
            }
            Albedo::Grid {
                size,
                line_width,
                a,
                b,
            } => {
                let f = (p / *size).fract_gl() * *size;
                let half = 0.5 * line_width;
                let on = |v: f32| v < half || v > size - half;
                if on(f.x) || on(f.y) { *b } else { *a }
            }
            Albedo::Texture { factor, texture } => {
                *factor * texture.sample(uv, lod, textures).truncate()
            }
            Albedo::Clock { period, face, hand } => {
                if on_clock_mark(p, clock_hand_angle(time, *period)) {
                    *hand
                } else {
                    *face
                }
            }
        }
    }

    /// Whether [`Material::at`] reads a texture (and so needs a filter footprint `lod`).
    pub fn textured(&self) -> bool {
        let workflow = match &self.workflow {
            Workflow::MetallicRoughness { texture }
            | Workflow::SpecularGlossiness { texture, .. } => texture,
        };
        matches!(self.albedo, Albedo::Texture { .. })
            || workflow.is_some()
            || self.specular.color_texture.is_some()
            || self.specular.weight_texture.is_some()
            || self.normal_map.is_some()
            || self.occlusion.is_some()
            || self.emission_texture.is_some()
    }

    /// Reads every map at the shading point (glTF 2.0 §3.9 and the extensions' definitions).
    pub fn at(&self, uv: [Vec2; 2], lod: f32, textures: &[Texture], time: f64) -> SurfacePoint {
        let read = |t: &Option<TextureRef>| t.map(|t| t.sample(uv, lod, textures));
        let base = self.albedo_at(uv, lod, textures, time);
        let s = &self.specular;
        let weight = s.weight * read(&s.weight_texture).map_or(1.0, |t| t.w);
        let colour = s.color * read(&s.color_texture).map_or(Vec3::ONE, |t| t.truncate());
        let (metallic, roughness, f0) = match &self.workflow {
            Workflow::MetallicRoughness { texture } => {
                let mr = read(texture).unwrap_or(Vec4::ONE);
                (
                    self.metallic * mr.z,
                    self.roughness * mr.y,
                    (colour * s.f0).min(Vec3::ONE),
                )
            }
            Workflow::SpecularGlossiness {
                specular,
                glossiness,
                texture,
            } => {
                let sg = read(texture).unwrap_or(Vec4::ONE);
                (
                    0.0,
                    1.0 - glossiness * sg.w,
                    (*specular * sg.truncate()).min(Vec3::ONE),
                )
            }
        };
        let occlusion = self.occlusion.map_or(1.0, |(t, strength)| {
            1.0 + strength * (t.sample(uv, lod, textures).x - 1.0)
        });
        let normal_ts = self.normal_map.map(|(t, scale)| {
            let c = t.sample(uv, lod, textures);
            let n = Vec3::new(c.x, c.y, c.z) * 2.0 - Vec3::ONE;
            Vec3::new(n.x * scale, n.y * scale, n.z)
        });
        SurfacePoint {
            base,
            base_is_texel: matches!(self.albedo, Albedo::Texture { .. }),
            metallic: metallic.clamp(0.0, 1.0),
            roughness: roughness.clamp(0.0, 1.0),
            f0,
            specular_weight: weight.clamp(0.0, 1.0),
            occlusion,
            emission: self.emission_at(uv, lod, textures),
            normal_ts,
            spectra: self.spectra,
        }
    }
}

/// ⌊x⌋ without the libm call that `f32::floor` is on the baseline x86-64 target (a checker
/// takes three per hit, 1 % of a moving frame's instructions): exact for every f32, as every
/// |x| ≥ 2²³ is already whole; ±∞ and NaN come back as they are. (−0.0 gives +0.0, which
/// equals it.)
#[inline]
fn floor(x: f32) -> f32 {
    if x.abs() < 8_388_608.0 {
        let t = x as i32 as f32;
        if t > x { t - 1.0 } else { t }
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each texture slot alone makes a material textured; none, with a constant or a checker
    /// albedo, does not.
    #[test]
    fn textured_sees_every_texture_slot() {
        let t = TextureRef {
            texture: 0,
            texcoord: 0,
            transform: None,
        };
        let with = |f: &dyn Fn(&mut Material)| {
            let mut m = Material::default();
            f(&mut m);
            m.textured()
        };
        let slots: [&dyn Fn(&mut Material); 8] = [
            &|m| {
                m.albedo = Albedo::Texture {
                    factor: Vec3::ONE,
                    texture: t,
                }
            },
            &|m| m.workflow = Workflow::MetallicRoughness { texture: Some(t) },
            &|m| {
                m.workflow = Workflow::SpecularGlossiness {
                    specular: Vec3::ONE,
                    glossiness: 1.0,
                    texture: Some(t),
                }
            },
            &|m| m.specular.color_texture = Some(t),
            &|m| m.specular.weight_texture = Some(t),
            &|m| m.normal_map = Some((t, 1.0)),
            &|m| m.occlusion = Some((t, 1.0)),
            &|m| m.emission_texture = Some(t),
        ];
        for (k, slot) in slots.iter().enumerate() {
            assert!(with(slot), "slot {k}");
        }
        assert!(!with(&|_| {}));
        let checker = Albedo::Checker {
            size: 1.0,
            a: Vec3::ZERO,
            b: Vec3::ONE,
        };
        assert!(!with(&|m| m.albedo = checker.clone()));
    }

    #[test]
    fn checker_alternates() {
        let m = Material {
            albedo: Albedo::Checker {
                size: 1.0,
                a: Vec3::ZERO,
                b: Vec3::ONE,
            },
            ..Material::default()
        };
        assert_eq!(
            m.albedo_at([Vec2::new(0.5, 0.5); 2], 0.0, &[], 0.0),
            Vec3::ZERO
        );
        assert_eq!(
            m.albedo_at([Vec2::new(1.5, 0.5); 2], 0.0, &[], 0.0),
            Vec3::ONE
        );
        assert_eq!(
            m.albedo_at([Vec2::new(-0.5, 0.5); 2], 0.0, &[], 0.0),
            Vec3::ONE
        );
        // Diagonal neighbours share a colour, in every quadrant and far out (cell sums beyond
        // 2²⁴ are all even: the float grid has no odd integers there).
        for (u, v, even) in [
            (-0.5, -0.5, true),
            (-1.5, -0.5, false),
            (-2.5, -1.5, false),
            (3.5, -2.5, true),
            (3.5, -1.5, false),
            (1.0e4 + 0.5, 1.0e4 + 1.5, false),
            (3.0e7, 3.0e7, true),
        ] {
            let want = if even { Vec3::ZERO } else { Vec3::ONE };
            assert_eq!(
                m.albedo_at([Vec2::new(u, v); 2], 0.0, &[], 0.0),
                want,
                "({u}, {v})"
            );
        }
    }

    #[test]
    fn clock_hand_turns_clockwise_once_per_period() {
        let m = Material {
            albedo: Albedo::Clock {
                period: 12.0,
                face: Vec3::ONE,
                hand: Vec3::ZERO,
            },
            ..Material::default()
        };
        // At time 0 the hand points to 12 (+v); a quarter period later to 3 (+u).
        assert_eq!(
            m.albedo_at([Vec2::new(0.0, 0.5); 2], 0.0, &[], 0.0),
            Vec3::ZERO
        );
        assert_eq!(
            m.albedo_at([Vec2::new(0.5, 0.0); 2], 0.0, &[], 0.0),
            Vec3::ONE
        );
        assert_eq!(
            m.albedo_at([Vec2::new(0.5, 0.0); 2], 0.0, &[], 3.0),
            Vec3::ZERO
        );
        assert_eq!(
            m.albedo_at([Vec2::new(0.0, 0.5); 2], 0.0, &[], 3.0),
            Vec3::ONE
        );
        assert_eq!(
            m.albedo_at([Vec2::new(0.0, 0.5); 2], 0.0, &[], 12.0),
            Vec3::ZERO
        );
        assert!((clock_hand_angle(-3.0, 12.0) - 1.5 * std::f64::consts::PI).abs() < 1e-12);
    }

    /// The inline floor equals the standard one for every kind of f32: whole and half
    /// values, either side of zero, the edge of exact integers (2²³), huge, tiny, infinite
    /// and NaN, and a sweep of bit patterns.
    #[test]
    fn the_inline_floor_is_the_floor() {
        let mut xs = vec![
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            1.5,
            -1.5,
            2.0,
            -2.0,
            0.999_999_9,
            -0.999_999_9,
            8_388_607.5,
            -8_388_607.5,
            8_388_608.0,
            -8_388_608.0,
            8_388_609.0,
            1e30,
            -1e30,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            1e-45,
            -1e-45,
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
        ];
        xs.extend((0..200_000u32).map(|i| f32::from_bits(i.wrapping_mul(0x9e37_79b9))));
        for x in xs {
            let (ours, std) = (floor(x), x.floor());
            assert!(
                ours == std || (ours.is_nan() && std.is_nan()),
                "{x}: {ours} vs {std}"
            );
        }
    }
}
