//! Path tracing in the world frame (and each moving object's rest frame), under the
//! relativistic camera.
//!
//! For a static scene the world-frame light field is static, so classical global illumination
//! computed in the world frame, seen through the exact camera map, is exact: the camera's
//! wavelength packet (λ = D·λ′) is carried unchanged through the bounces and D⁵ applies once,
//! at the camera ([`super::Integrator::record`]). A bounce off a moving object happens in its
//! rest frame: the path's radiometry is re-expressed there on the way in (λ scaled by
//! ν_world/ν_object, radiance by its fifth power with the headlight) and back in the world on
//! the way out, the wavelength chain of docs/physics.md §5.3 at each vertex.
//!
//! Each vertex adds its emission (surfaces are only found by BSDF sampling, so with weight 1),
//! the sun and point lights (next-event estimation with shadow rays; they are deltas), and the
//! environment map by next-event estimation weighted against BSDF sampling with the balance
//! heuristic; the path continues by BSDF sampling, with Russian roulette from the fourth
//! vertex on.

use super::Integrator;
use super::shade::{Reflectances, Seen};
use crate::relativity::Event;
use crate::render::bsdf::Bsdf;
use crate::render::radiometry::{Colour, Incoming, Radiometry};
use crate::sampling::balance;
use crate::spacetime::{Frame, SpacetimeHit, offset_origin};
use glam::{DVec3, Vec2, Vec3A};
use obvhs::ray::Ray;

/// Sampler pairs of one path vertex (each bounce scrambles them anew).
mod pair {
    pub const BSDF: u32 = 0;
    pub const ENVIRONMENT: u32 = 1;
    pub const ROULETTE: u32 = 2;
}

/// Vertices after which Russian roulette may end a path.
const ROULETTE_AFTER: u32 = 3;

impl<'a> Integrator<'a> {
    /// Radiance leaving the camera's hit `first` toward the camera, in the hit's rest frame,
    /// with global illumination (up to `max_bounces` surface interactions).
    pub(super) fn path<R: Radiometry>(&self, r: &R, seen: &Seen, first: &SpacetimeHit) -> R::C {
        let max_bounces = self.shot.settings().max_bounces;
        let mut r = r.clone();
        let mut radiance = R::C::ZERO;
        let mut throughput = r.grey(1.0);
        let mut hit = *first;
        let (mut from, mut dir) = (self.event, seen.dir_world);
        let mut width = seen.spread * first.mu as f32;
        for bounce in 0..max_bounces {
            let v = self.vertex(&hit, from, dir, width);
            if bounce == 0 {
                seen.aov.set((v.point.base, v.n.into()));
            }
            let u = |p: u32| {
                seen.dims
                    .sampler()
                    .get_2d_bounce(seen.dims.index(), p, bounce)
            };
            let refl = Reflectances::new(&r, &v.point);
            radiance +=
                throughput * (super::shade::emitted(&r, &v.point) + self.lights(&r, &v, &refl));
            if let Some(nee) = self.env_sample(&r, &v, &refl, u(pair::ENVIRONMENT)) {
                radiance += throughput * nee;
            }
            if bounce + 1 == max_bounces {
                break;
            }
            // Continue by BSDF sampling; one stratified coordinate picks the lobe too.
            let (u1, u2) = u(pair::BSDF);
            let Some(s) = v.bsdf.sample(v.wo, Vec2::new(u1, u2)) else {
                break;
            };
            let (wi, pdf) = (s.wi, s.pdf);
            // |n·wi|: a transmitted direction is below the shading normal.
            let cos = v.n.dot(wi).abs();
            if !s.on_its_side(v.n_geo) || pdf.is_nan() || pdf <= 0.0 {
                break;
            }
            throughput = throughput * refl.eval(s.f) * (cos / pdf);
            let env_pdf = self.env_map(&v).map(|(m, rot)| m.pdf(wi.into(), rot));
            // Leaving a moving object: its light came from the world direction `wi_world`,
            // received with ν_object/ν_world = `ratio`.
            let (wi_world, ratio) = v.to_world(wi);
            if v.moving.is_some() {
                let (rl, factor) = r.incoming(ratio, Incoming::Radiance);
                r = rl;
                throughput = throughput * factor;
            }
            let Some(next) = self.trace_from(&v, wi, wi_world) else {
                let mis = env_pdf.map_or(1.0, |e| balance(pdf, e));
                let sky = r.emitter(&self.world.sky.emitter(wi_world.into()));
                radiance += throughput * sky * mis;
                break;
            };
            if next.frame != Frame::Static {
                // Arriving at a moving object from the world: its light, in its frame, reaches
                // the world with ν_world/ν_object = 1/D_object.
                let (rl, factor) = r.incoming(1.0 / next.doppler, Incoming::Radiance);
                r = rl;
                throughput = throughput * factor;
            }
            if bounce + 1 >= ROULETTE_AFTER {
                let q = throughput.max_value().min(0.95);
                if q.is_nan() || q <= 0.0 || u(pair::ROULETTE).0 >= q {
                    break;
                }
                throughput = throughput * (1.0 / q);
            }
            (from, dir, hit) = (v.event, wi_world.as_dvec3(), next);
            // Past the first bounce textures are read at their finest level (the cone's width
            // after a glossy or diffuse bounce is not tracked).
            width = 0.0;
        }
        radiance
    }

    /// What a ray leaving vertex `v` along its local direction `wi` (world `wi_world`) meets
    /// first: the static world from just off the surface, and with moving objects the whole
    /// spacetime from the vertex's event.
    fn trace_from(
        &self,
        v: &super::shade::Vertex,
        wi: Vec3A,
        wi_world: Vec3A,
    ) -> Option<SpacetimeHit> {
        // A transmitted ray leaves from below the surface.
        let p_off = if v.n_geo.dot(wi) > 0.0 {
            v.p_off
        } else {
            offset_origin(v.p, -v.n_geo)
        };
        if self.movers.is_empty() {
            let ray = Ray::new(p_off, wi, 0.0, f32::INFINITY);
            let time = |t: f32| self.spacetime().emission_time(v.event, t as f64);
            return self
                .world
                .geometry
                .closest_hit(ray)
                .map(|hit| SpacetimeHit::on_static(hit, ray, time(hit.t)));
        }
        // From a moving surface the world position is nudged along the ray (its own geometry
        // is then found only past the surface it leaves).
        let origin = match v.moving {
            None => p_off.as_dvec3(),
            Some(_) => {
                let p = v.event.x;
                p + wi_world.as_dvec3() * (1e-5 * (1.0 + p.length()))
            }
        };
        let dir: DVec3 = wi_world.as_dvec3().normalize();
        self.spacetime()
            .closest(None, Event::new(v.event.t, origin), dir)
    }
}
