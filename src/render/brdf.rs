//! The surface reflection model: Lambert diffuse plus a GGX microfacet specular lobe with the
//! height-correlated Smith visibility term and Schlick's Fresnel approximation (the standard
//! real-time/offline "metallic-roughness" core; Walter et al. 2007, Heitz 2014, Schlick 1994).

use glam::Vec3;
use std::f32::consts::PI;

/// BRDF inputs at a shading point; all vectors unit length, world frame.
pub struct Surface {
    pub normal: Vec3,
    pub albedo: Vec3,
    /// Perceptual roughness; the GGX α is its square.
    pub roughness: f32,
    /// Normal-incidence Fresnel reflectance F0.
    pub specular: f32,
}

/// Schlick's Fresnel: F = F0 + (1 − F0)(1 − cos θ)⁵.
#[inline]
fn fresnel_schlick(f0: f32, cos: f32) -> f32 {
    f0 + (1.0 - f0) * (1.0 - cos).clamp(0.0, 1.0).powi(5)
}

impl Surface {
    /// f(wo, wi), for `wo` toward the viewer and `wi` toward the light.
    #[cfg(test)]
    pub fn eval(&self, wo: Vec3, wi: Vec3) -> Vec3 {
        let (diffuse, specular) = self.lobes(wo, wi);
        self.albedo * diffuse + Vec3::splat(specular)
    }

    /// The BRDF as f = albedo·`diffuse` + `specular`: both lobes' weights, wavelength-free
    /// (Fresnel F0 is grey), so a spectral renderer multiplies only the first by ρ(λ).
    #[inline]
    pub fn lobes(&self, wo: Vec3, wi: Vec3) -> (f32, f32) {
        let n = self.normal;
        let nl = n.dot(wi);
        if nl <= 0.0 {
            return (0.0, 0.0);
        }
        // Interpolated normals can put the viewer slightly below the shading horizon.
        let nv = n.dot(wo).max(1e-4);
        let h = (wo + wi).normalize_or_zero();
        let nh = n.dot(h).max(0.0);
        let f = fresnel_schlick(self.specular, wo.dot(h).max(0.0));
        let a = self.roughness * self.roughness;
        let a2 = (a * a).max(1e-7);
        // GGX normal distribution D(h) = α² / (π ((n·h)²(α²−1) + 1)²).
        let denom = nh * nh * (a2 - 1.0) + 1.0;
        let ndf = a2 / (PI * denom * denom);
        // Height-correlated Smith: V = G / (4 n·l n·v) = 0.5 / (n·l √(n·v²(1−α²)+α²) + n·v √(n·l²(1−α²)+α²)).
        let vis = 0.5
            / (nl * (nv * nv * (1.0 - a2) + a2).sqrt() + nv * (nl * nl * (1.0 - a2) + a2).sqrt());
        ((1.0 - f) * (1.0 / PI), ndf * vis * f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Helmholtz reciprocity f(wo, wi) = f(wi, wo), and nothing below the horizon.
    #[test]
    fn reciprocal_and_one_sided() {
        let s = Surface {
            normal: Vec3::Y,
            albedo: Vec3::new(0.5, 0.2, 0.9),
            roughness: 0.35,
            specular: 0.04,
        };
        let wo = Vec3::new(0.3, 0.8, 0.1).normalize();
        let wi = Vec3::new(-0.5, 0.6, 0.2).normalize();
        let (a, b) = (s.eval(wo, wi), s.eval(wi, wo));
        assert!((a - b).abs().max_element() < 1e-6, "{a} vs {b}");
        assert!(a.min_element() > 0.0);
        assert_eq!(
            s.eval(wo, Vec3::new(0.2, -0.3, 0.1).normalize()),
            Vec3::ZERO
        );
    }

    /// White-furnace-style bound: a smooth-ish lobe reflects no more than it receives
    /// (directional albedo ≤ 1), estimated by midpoint quadrature over the hemisphere.
    #[test]
    fn energy_is_not_created() {
        for &rough in &[0.2f32, 0.5, 1.0] {
            let s = Surface {
                normal: Vec3::Z,
                albedo: Vec3::ONE,
                roughness: rough,
                specular: 0.04,
            };
            let wo = Vec3::new(0.5, 0.0, 0.866).normalize();
            let (nt, np) = (400, 400);
            let mut sum = 0.0;
            for i in 0..nt {
                let theta = (i as f32 + 0.5) / nt as f32 * PI / 2.0;
                for j in 0..np {
                    let phi = (j as f32 + 0.5) / np as f32 * 2.0 * PI;
                    let wi = Vec3::new(
                        theta.sin() * phi.cos(),
                        theta.sin() * phi.sin(),
                        theta.cos(),
                    );
                    let dw = theta.sin() * (PI / 2.0 / nt as f32) * (2.0 * PI / np as f32);
                    sum += s.eval(wo, wi).x * wi.z * dw;
                }
            }
            assert!(
                sum <= 1.0 + 1e-2 && sum > 0.8,
                "roughness {rough}: albedo {sum}"
            );
        }
    }
}
