//! What one camera sample sees: the relativistic camera map, the trace, and direct lighting.
//!
//! For a static scene the world-frame light field is static, so tracing the aberrated world
//! direction from the observer's position is exact (physics.md §5.4): light-travel time is
//! already built into "what the ray hits first". Colour is world-frame radiance; the headlight
//! factor is applied once, at the camera.

use super::brdf::Surface;
use super::film::PixelSum;
use super::sampler::{Dimension, PixelSampler};
use crate::accel::Hit;
use crate::relativity::{Boost, ObserverDir, radiance};
use crate::scene::{Scene, Shading};
use glam::{Vec3, Vec3A};
use obvhs::ray::Ray;
use std::f32::consts::TAU;

/// How an observer-frame viewing direction becomes a world-frame one. Decided once per render,
/// so a scene without aberration (or an observer at rest) runs the classical camera exactly.
#[derive(Clone, Copy, Debug)]
pub enum CameraMap {
    /// d_world = d_obs: the classical camera (observer at rest, or aberration switched off).
    Classical,
    /// d_world from the exact inverse aberration (physics.md §1.3, observer → world).
    Aberrated(Boost),
}

/// Everything the per-sample code needs, derived once from the scene.
pub struct Integrator<'a> {
    scene: &'a Scene,
    map: CameraMap,
    /// The observer's boost when it moves (for D and the headlight), else `None`.
    moving: Option<Boost>,
    headlight: bool,
    origin: Vec3A,
}

impl<'a> Integrator<'a> {
    pub fn new(scene: &'a Scene) -> Self {
        let moving = (!scene.observer.is_identity()).then_some(scene.observer);
        let map = match moving {
            Some(b) if scene.effects.aberration => CameraMap::Aberrated(b),
            _ => CameraMap::Classical,
        };
        Integrator {
            scene,
            map,
            moving,
            headlight: scene.effects.headlight && moving.is_some(),
            origin: scene.camera.position.as_vec3a(),
        }
    }

    /// Traces camera sample `s` along observer-frame direction `dir_obs` and adds what it sees
    /// to `sum`.
    #[inline]
    pub fn sample(&self, dir_obs: ObserverDir, sampler: &PixelSampler, s: u32, sum: &mut PixelSum) {
        // Observer frame → world frame (f64), and the Doppler factor of the light received.
        let (dir_world, doppler) = match self.map {
            CameraMap::Classical => (
                dir_obs.get(),
                self.moving.map_or(1.0, |b| b.doppler_observer(dir_obs)),
            ),
            CameraMap::Aberrated(boost) => {
                let (w, d) = boost.observer_to_world(dir_obs);
                (w.get(), d)
            }
        };
        let dir = dir_world.as_vec3a();
        let ray = Ray::new(self.origin, dir, 0.0, f32::INFINITY);
        let hit = self.scene.world.accel.closest_hit(ray);
        let mut radiance = match (self.scene.settings.shading, hit) {
            (Shading::None, _) => Vec3::ZERO,
            (Shading::Direct, None) => self.scene.sky.radiance(dir.into()),
            (Shading::Direct, Some(h)) => self.shade(&ray, &h, sampler, s),
        };
        if self.headlight {
            // Bolometric searchlight on an unshifted spectrum: L' = D⁴ L (physics.md §2).
            radiance *= radiance::bolometric_factor(doppler) as f32;
        }
        sum.color += radiance;
        sum.doppler += doppler;
        sum.direction += Vec3::from(dir);
        if let Some(h) = hit {
            sum.depth += h.t as f64;
            sum.hits += 1;
        }
    }

    /// World-frame radiance leaving the hit point toward the camera: emission, sun and point
    /// lights with shadow rays, and sky light from cosine-weighted directions with occlusion.
    fn shade(&self, ray: &Ray, hit: &Hit, sampler: &PixelSampler, s: u32) -> Vec3 {
        let world = &self.scene.world;
        let attr = &world.attributes[hit.slot as usize];
        let material = &world.materials[attr.material as usize];
        let dir = ray.direction;
        let bary = world.accel.barycentric(hit.slot, ray);
        let (u, v) = (bary.x, bary.y);
        let w = 1.0 - u - v;
        let p = self.origin + dir * hit.t;
        let wo = -dir;
        // Surfaces are double-sided: face both normals toward the viewer.
        let mut n_geo = world.accel.geometric_normal(hit.slot).normalize_or_zero();
        if n_geo.dot(wo) < 0.0 {
            n_geo = -n_geo;
        }
        let mut n =
            (attr.normals[0] * w + attr.normals[1] * u + attr.normals[2] * v).normalize_or(n_geo);
        if n.dot(n_geo) < 0.0 {
            n = -n;
        }
        let uv = attr.uvs[0] * w + attr.uvs[1] * u + attr.uvs[2] * v;
        let surface = Surface {
            normal: n.into(),
            albedo: material.albedo_at(uv, &world.textures),
            roughness: material.roughness,
            specular: material.specular,
        };
        // Offset shadow-ray origins off the surface, relative to the f32 precision at p.
        let eps = 2e-5 * (1.0 + p.abs().max_element());
        let p_off = p + n_geo * eps;

        let mut radiance = material.emission;
        for light in &self.scene.lights {
            let Some(inc) = light.incidence(p.into()) else {
                continue;
            };
            let wi = Vec3A::from(inc.to_light);
            let cos = n.dot(wi);
            if cos <= 0.0 || n_geo.dot(wi) <= 0.0 {
                continue;
            }
            let tmax = if inc.distance.is_finite() {
                inc.distance * (1.0 - 1e-4)
            } else {
                f32::INFINITY
            };
            if !world.accel.occluded(Ray::new(p_off, wi, 0.0, tmax)) {
                radiance += surface.eval(wo.into(), wi.into()) * inc.irradiance * cos;
            }
        }

        let k = self.scene.settings.sky_samples;
        if k > 0 {
            // Cosine-weighted sampling makes the Lambert estimator albedo·L_sky (pdf = cos/π).
            let (t, b) = orthonormal_basis(n);
            let mut sky = Vec3::ZERO;
            for j in 0..k {
                let (u1, u2) = sampler.get_2d(s, Dimension::SkyLight as u32 + j);
                let r = u1.sqrt();
                let phi = TAU * u2;
                let wi = t * (r * phi.cos()) + b * (r * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt();
                if n_geo.dot(wi) <= 0.0 {
                    continue;
                }
                if !world
                    .accel
                    .occluded(Ray::new(p_off, wi, 0.0, f32::INFINITY))
                {
                    sky += self.scene.sky.radiance(wi.into());
                }
            }
            radiance += surface.albedo * sky / k as f32;
        }
        radiance
    }
}

/// Two unit tangents completing `n` to an orthonormal basis (Duff et al. 2017, "Building an
/// Orthonormal Basis, Revisited", JCGT 6(1)).
fn orthonormal_basis(n: Vec3A) -> (Vec3A, Vec3A) {
    let sign = 1f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3A::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3A::new(b, sign + n.y * n.y * a, -n.y),
    )
}
