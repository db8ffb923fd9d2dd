//! glTF 2.0's metallic-roughness BSDF (its Appendix B, with `KHR_materials_specular`):
//! a Lambert base under a dielectric GGX layer, mixed by metalness with a GGX conductor whose
//! F0 is the base colour. GGX distribution (Walter et al. 2007), height-correlated Smith
//! visibility (Heitz 2014), Schlick's Fresnel; importance sampling by lobe, with the visible-
//! normal sampling of Heitz 2018 for the specular lobes and cosine sampling for the base.
//!
//! The value is returned as [`Lobes`]: weights on the base colour, on the dielectric F0
//! colour and on grey, so that the spectral path multiplies two reflectance spectra by
//! wavelength-free numbers and the RGB path three colours.

use super::{Bsdf, Lobes, Sampled};
use crate::sampling::{cosine_hemisphere, cosine_pdf, orthonormal_basis, split_unit};
use crate::world::material::SurfacePoint;
use glam::{Vec2, Vec3, Vec3A};
use std::f32::consts::{FRAC_1_PI, PI};

/// The smallest GGX α: a perfect mirror has a delta lobe, which light sampling cannot hit.
const MIN_ALPHA: f32 = 1e-3;

/// The BSDF at one shading point; vectors are unit length in the shading point's frame.
#[derive(Clone, Copy, Debug)]
pub struct MetallicRoughness {
    /// The shading normal (after normal mapping), facing the viewer.
    pub normal: Vec3A,
    pub base: Vec3,
    pub metallic: f32,
    /// Perceptual roughness; the GGX α is its square.
    pub roughness: f32,
    /// Dielectric F0 colour (≤ 1) and the layer's weight (its F90).
    pub f0: Vec3,
    pub weight: f32,
}

impl Lobes {
    /// The value in linear RGB for `bsdf`'s colours.
    #[cfg(test)]
    #[inline]
    pub fn rgb(&self, bsdf: &MetallicRoughness) -> Vec3 {
        bsdf.base * self.base + bsdf.f0 * self.tint + Vec3::splat(self.grey)
    }
}

/// Schlick's (1 − cos θ)⁵.
#[inline]
fn schlick_weight(cos: f32) -> f32 {
    (1.0 - cos).clamp(0.0, 1.0).powi(5)
}

impl MetallicRoughness {
    /// The BSDF of surface point `point` with shading normal `normal`.
    pub fn at(point: &SurfacePoint, normal: Vec3A) -> Self {
        MetallicRoughness {
            normal,
            base: point.base,
            metallic: point.metallic,
            roughness: point.roughness,
            f0: point.f0,
            weight: point.specular_weight,
        }
    }

    fn alpha(&self) -> f32 {
        (self.roughness * self.roughness).max(MIN_ALPHA)
    }

    /// The GGX normal distribution D(h) = α² / (π ((n·h)²(α²−1) + 1)²).
    #[inline]
    fn ndf(a2: f32, nh: f32) -> f32 {
        let denom = nh * nh * (a2 - 1.0) + 1.0;
        a2 / (PI * denom * denom)
    }

    /// Smith's G1 for GGX: 2 n·v / (n·v + √(α² + (1−α²)(n·v)²)).
    #[inline]
    fn g1(a2: f32, nv: f32) -> f32 {
        2.0 * nv / (nv + (a2 + (1.0 - a2) * nv * nv).sqrt())
    }

    /// f(wo, wi), for `wo` toward the viewer and `wi` toward the light.
    #[inline]
    pub fn eval(&self, wo: Vec3A, wi: Vec3A) -> Lobes {
        let nl = self.normal.dot(wi);
        if nl <= 0.0 {
            return Lobes::default();
        }
        self.eval_at(&Pair::new(self, wo, wi), nl)
    }

    /// [`Self::eval`] from the pair's shared terms, for n·wi = `nl` > 0.
    #[inline]
    fn eval_at(&self, pair: &Pair, nl: f32) -> Lobes {
        let Pair { nv, a2, .. } = *pair;
        let w5 = schlick_weight(pair.wo_h);
        // Height-correlated Smith: V = G / (4 n·l n·v).
        let vis = 0.5
            / (nl * (nv * nv * (1.0 - a2) + a2).sqrt() + nv * (nl * nl * (1.0 - a2) + a2).sqrt());
        let dv = pair.d * vis;
        let m = self.metallic;
        let f0_max = self.f0.max_element();
        // The base shows through what the dielectric layer does not reflect (the extension's
        // max-component albedo scaling).
        let layer = self.weight * (f0_max + (1.0 - f0_max) * w5);
        Lobes {
            base: (1.0 - m) * (1.0 - layer) * FRAC_1_PI + m * dv * (1.0 - w5),
            tint: (1.0 - m) * dv * self.weight * (1.0 - w5),
            grey: dv * w5 * (m + (1.0 - m) * self.weight),
        }
    }

    /// The probability of sampling the specular lobes: their Fresnel weight at the viewing
    /// angle against the base's, kept in [0.1, 0.9] unless one of them is absent.
    pub fn specular_probability(&self, wo: Vec3A) -> f32 {
        let w5 = schlick_weight(self.normal.dot(wo).max(0.0));
        let lum = crate::color::luminance;
        let m = self.metallic;
        let f0_max = self.f0.max_element();
        let spec = m * (lum(self.base) * (1.0 - w5) + w5)
            + (1.0 - m) * self.weight * (f0_max + (1.0 - f0_max) * w5);
        let diffuse = (1.0 - m) * lum(self.base) * (1.0 - self.weight * f0_max);
        if diffuse <= 0.0 {
            1.0
        } else if spec <= 0.0 {
            0.0
        } else {
            (spec / (spec + diffuse)).clamp(0.1, 0.9)
        }
    }

    /// A direction `wi` drawn with density [`Self::pdf`] (`u_lobe` picks the lobe against
    /// `p`, [`Self::specular_probability`] at `wo`, which the caller has to split its random
    /// number; `u` the direction within it), `None` below the surface; with its density and
    /// the BSDF's value there, bit for bit what [`Self::pdf`] and [`Self::eval`] return for it,
    /// their common terms computed once.
    #[inline]
    pub fn sample_eval(&self, wo: Vec3A, p: f32, u_lobe: f32, u: Vec2) -> Option<Sampled> {
        let n = self.normal;
        let (t, b) = orthonormal_basis(n);
        let wi = if u_lobe < p {
            let local = Vec3A::new(wo.dot(t), wo.dot(b), wo.dot(n).max(1e-4));
            let h = sample_visible_normal(local, self.alpha(), u);
            let h = t * h.x + b * h.y + n * h.z;
            2.0 * wo.dot(h) * h - wo
        } else {
            let l = cosine_hemisphere(u);
            t * l.x + b * l.y + n * l.z
        };
        let nl = n.dot(wi);
        if nl.is_nan() || nl <= 0.0 {
            return None;
        }
        let pair = Pair::new(self, wo, wi);
        Some(Sampled {
            wi,
            pdf: Self::pdf_at(&pair, p, nl),
            f: self.eval_at(&pair, nl),
            transmitted: false,
        })
    }

    /// The density per unit solid angle of [`Self::sample_eval`] drawing `wi`: the lobe mixture
    /// p_s · D(h) G1(wo) / (4 n·wo) + (1 − p_s) · cos θ / π.
    pub fn pdf(&self, wo: Vec3A, wi: Vec3A) -> f32 {
        let cos = self.normal.dot(wi);
        if cos <= 0.0 {
            return 0.0;
        }
        Self::pdf_at(&Pair::new(self, wo, wi), self.specular_probability(wo), cos)
    }

    /// [`Self::pdf`] from the pair's shared terms, with p_s = `p` and cos θ = `cos` > 0.
    #[inline]
    fn pdf_at(pair: &Pair, p: f32, cos: f32) -> f32 {
        let spec = pair.d * Self::g1(pair.a2, pair.nv) / (4.0 * pair.nv);
        p * spec + (1.0 - p) * cosine_pdf(cos)
    }
}

/// Reflection only: light never passes through.
impl Bsdf for MetallicRoughness {
    #[inline]
    fn eval(&self, wo: Vec3A, wi: Vec3A) -> Lobes {
        MetallicRoughness::eval(self, wo, wi)
    }

    /// One coordinate picks the lobe and, rescaled, the direction within it.
    #[inline]
    fn sample(&self, wo: Vec3A, u: Vec2) -> Option<Sampled> {
        let p = self.specular_probability(wo);
        let (lobe, rest) = split_unit(u.x, p);
        self.sample_eval(wo, p, lobe, Vec2::new(rest, u.y))
    }

    #[inline]
    fn pdf(&self, wo: Vec3A, wi: Vec3A) -> f32 {
        MetallicRoughness::pdf(self, wo, wi)
    }
}

/// What the density and the value of a pair of directions (wo, wi) share.
#[derive(Clone, Copy)]
struct Pair {
    /// n·wo, kept above 0 (interpolated or mapped normals can put the viewer slightly below
    /// the horizon).
    nv: f32,
    /// wo·h for the half vector h, and D(h).
    wo_h: f32,
    d: f32,
    /// α².
    a2: f32,
}

impl Pair {
    #[inline]
    fn new(bsdf: &MetallicRoughness, wo: Vec3A, wi: Vec3A) -> Self {
        let n = bsdf.normal;
        let h = (wo + wi).normalize_or_zero();
        let a2 = bsdf.alpha() * bsdf.alpha();
        Pair {
            nv: n.dot(wo).max(1e-4),
            wo_h: wo.dot(h).max(0.0),
            d: MetallicRoughness::ndf(a2, n.dot(h).max(0.0)),
            a2,
        }
    }
}

/// A GGX visible normal about +Z for the local view direction `v` (Heitz 2018, "Sampling the
/// GGX Distribution of Visible Normals", JCGT 7(4), listing 1).
fn sample_visible_normal(v: Vec3A, alpha: f32, u: Vec2) -> Vec3A {
    let vh = Vec3A::new(alpha * v.x, alpha * v.y, v.z).normalize();
    let lensq = vh.x * vh.x + vh.y * vh.y;
    let t1 = if lensq > 0.0 {
        Vec3A::new(-vh.y, vh.x, 0.0) / lensq.sqrt()
    } else {
        Vec3A::X
    };
    let t2 = vh.cross(t1);
    let r = u.x.sqrt();
    let phi = 2.0 * PI * u.y;
    let p1 = r * phi.cos();
    let s = 0.5 * (1.0 + vh.z);
    let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * r * phi.sin();
    let nh = t1 * p1 + t2 * p2 + vh * (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
    Vec3A::new(alpha * nh.x, alpha * nh.y, nh.z.max(0.0)).normalize()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dielectric(roughness: f32) -> MetallicRoughness {
        MetallicRoughness {
            normal: Vec3A::Z,
            base: Vec3::ONE,
            metallic: 0.0,
            roughness,
            f0: Vec3::splat(0.04),
            weight: 1.0,
        }
    }

    /// Midpoint quadrature over the hemisphere of g(wi) dω.
    fn hemisphere(mut g: impl FnMut(Vec3A) -> f64) -> f64 {
        let (nt, np) = (300, 300);
        let mut sum = 0.0;
        for i in 0..nt {
            let theta = (i as f32 + 0.5) / nt as f32 * PI / 2.0;
            for j in 0..np {
                let phi = (j as f32 + 0.5) / np as f32 * 2.0 * PI;
                let wi = Vec3A::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                );
                let dw = theta.sin() * (PI / 2.0 / nt as f32) * (2.0 * PI / np as f32);
                sum += g(wi) * dw as f64;
            }
        }
        sum
    }

    /// Helmholtz reciprocity f(wo, wi) = f(wi, wo), and nothing below the horizon.
    #[test]
    fn reciprocal_and_one_sided() {
        let s = MetallicRoughness {
            base: Vec3::new(0.5, 0.2, 0.9),
            roughness: 0.35,
            metallic: 0.3,
            ..dielectric(0.35)
        };
        let wo = Vec3A::new(0.3, 0.8, 0.1).normalize();
        let wi = Vec3A::new(-0.5, 0.6, 0.2).normalize();
        let (a, b) = (s.eval(wo, wi).rgb(&s), s.eval(wi, wo).rgb(&s));
        assert!((a - b).abs().max_element() < 1e-5, "{a} vs {b}");
        assert!(a.min_element() > 0.0);
        let below = Vec3A::new(0.2, 0.1, -0.3).normalize();
        assert_eq!(s.eval(wo, below), Lobes::default());
    }

    /// The directional albedo ∫ f cos dω stays ≤ 1 (white base, white metal), so the BSDF
    /// never creates energy; a smooth white metal reflects nearly all of it, a rough one less
    /// (single-scattering GGX loses the light that would bounce between microfacets).
    #[test]
    fn energy_is_not_created() {
        for &rough in &[0.1f32, 0.5, 1.0] {
            for metallic in [0.0, 1.0] {
                let s = MetallicRoughness {
                    metallic,
                    ..dielectric(rough)
                };
                let wo = Vec3A::new(0.5, 0.0, 0.866).normalize();
                let albedo = hemisphere(|wi| (s.eval(wo, wi).rgb(&s).x * wi.z) as f64);
                assert!(albedo <= 1.0 + 1e-2, "{rough} {metallic}: {albedo}");
                let floor = if metallic == 1.0 {
                    1.0 - 0.7 * rough
                } else {
                    0.75
                };
                assert!(albedo > floor as f64, "{rough} {metallic}: {albedo}");
            }
        }
    }

    /// The sampling density integrates to at most one over the hemisphere (visible normals can
    /// reflect the view below the horizon: those samples are rejected), and the estimator
    /// f cos / pdf of sampled directions gives the quadrature albedo (so `sample_eval` draws
    /// with density `pdf`), whose density and value are `pdf`'s and `eval`'s.
    #[test]
    fn sampling_density_is_normalised_and_matches_the_samples() {
        for &(rough, metallic) in &[(0.3f32, 0.0f32), (0.6, 0.5), (0.15, 1.0)] {
            let s = MetallicRoughness {
                metallic,
                base: Vec3::new(0.8, 0.5, 0.2),
                ..dielectric(rough)
            };
            let wo = Vec3A::new(0.6, 0.1, 0.79).normalize();
            let total = hemisphere(|wi| s.pdf(wo, wi) as f64);
            assert!(total < 1.01 && total > 0.85, "{rough}: ∫pdf = {total}");
            let exact = hemisphere(|wi| (s.eval(wo, wi).rgb(&s).y * wi.z) as f64);
            let n = 100_000;
            let mut est = 0.0;
            for k in 0..n {
                let u_lobe = ((k as f64 + 0.5) / n as f64) as f32;
                let u = Vec2::new(
                    ((k as f64 * 0.754_877_666).fract()) as f32,
                    ((k as f64 * 0.569_840_291).fract()) as f32,
                );
                let p = s.specular_probability(wo);
                if let Some(drawn) = s.sample_eval(wo, p, u_lobe, u) {
                    let Sampled { wi, pdf, f, .. } = drawn;
                    // A reflection model: every direction is above the surface, on its side.
                    assert!(!drawn.transmitted && drawn.on_its_side(s.normal));
                    // The shared terms change nothing: the separate calls' values, bit for bit.
                    assert_eq!(pdf.to_bits(), s.pdf(wo, wi).to_bits());
                    assert_eq!(f, s.eval(wo, wi));
                    est += (f.rgb(&s).y * wi.dot(s.normal) / pdf) as f64;
                }
            }
            est /= n as f64;
            assert!(
                (est / exact - 1.0).abs() < 0.03,
                "{rough} {metallic}: {est} vs {exact}"
            );
        }
    }
}
