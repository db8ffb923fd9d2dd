//! What leaves a surface toward the camera, in the surface's rest frame: the sky where
//! nothing is hit, else emission, the sun and lights (with shadow rays through spacetime),
//! the sky's light and the environment map, through the material's BSDF at the shading
//! vertex.

use super::Integrator;
use crate::relativity::{Event, ObserverDir, WorldDir};
use crate::render::bsdf::{Bsdf, Lobes, SurfaceBsdf};
use crate::render::radiometry::{Colour, Incoming, Radiometry};
use crate::render::sampler::{Dimension, SampleDims};
use crate::sampling::balance;
use crate::shot::Shading;
use crate::spacetime::{Frame, Own, SpacetimeHit, offset_origin};
use crate::world::geometry::TriangleAttributes;
use crate::world::material::SurfacePoint;
use crate::world::sky::Sky;
use glam::{DVec3, Vec2, Vec3, Vec3A};
use obvhs::ray::Ray;

impl<'a> Integrator<'a> {
    /// Radiance arriving along the camera ray, in the frame of what it hits: the world's sky,
    /// or what leaves the surface (in the surface's rest frame).
    #[inline]
    pub(super) fn radiance<R: Radiometry>(&self, r: &R, seen: &Seen) -> R::C {
        match seen.hit {
            None => r.emitter(&self.world.sky.emitter(seen.dir_world.as_vec3())),
            Some(h) if self.shot.settings().shading == Shading::Path => self.path(r, seen, h),
            Some(h) => self.shade(r, seen, h),
        }
    }

    /// Radiance leaving the hit point toward the camera, in the surface's rest frame:
    /// emission, sun and point lights with shadow rays, and sky light (BSDF-sampled, and with
    /// an environment map also light-sampled, combined by multiple importance sampling) with
    /// occlusion. On a moving surface every world-frame light is seen with its direction
    /// aberrated, its flux scaled and its spectrum shifted (docs/physics.md §5.3), and shadow rays
    /// are null rays through the moving occluders too.
    pub(super) fn shade<R: Radiometry>(&self, r: &R, seen: &Seen, h: &SpacetimeHit) -> R::C {
        let v = self.vertex(h, self.event, seen.dir_world, seen.spread * h.mu as f32);
        seen.aov.set((v.point.base, v.n.into()));
        let refl = Reflectances::new(r, &v.point);
        let mut radiance = emitted(r, &v.point) + self.lights(r, &v, &refl);
        let k = self.shot.settings().sky_samples;
        if k == 0 {
            return radiance;
        }
        let mut sky = R::C::ZERO;
        // The map's sample pair is drawn only where there is a map to sample (a pure function
        // of the sample, so skipping it changes nothing else).
        let light_samples_map = self.env_map(&v).is_some();
        for j in 0..k {
            let u = seen.dims.get_2d(Dimension::SkyLight as u32 + j);
            let pair =
                Dimension::SkyLight as u32 + *crate::shot::limits::SKY_SAMPLES.end() as u32 + j;
            let e = if light_samples_map {
                seen.dims.get_2d(pair)
            } else {
                (0.0, 0.0)
            };
            sky += self.sky_light(r, &v, &refl, u, e);
        }
        // Occlusion maps darken indirect light only (glTF 2.0 §3.9.3).
        radiance += sky * (v.point.occlusion / k as f32);
        radiance
    }

    /// The surface point `h` that a ray from world event `from` along world direction
    /// `dir_world` met, in its own rest frame, with its BSDF read from the material's maps.
    /// `width` is the ray cone's width there (world units), for texture filtering.
    pub(super) fn vertex(
        &self,
        h: &SpacetimeHit,
        from: Event,
        dir_world: DVec3,
        width: f32,
    ) -> Vertex<'a> {
        let spacetime = self.spacetime();
        let moving = spacetime.piece(h.frame);
        let world = moving.map_or(&self.world.geometry, |(m, _)| &m.geometry);
        let (ray, hit) = (&h.ray, &h.hit);
        let attr = &world.attributes[hit.slot as usize];
        let material = &world.materials[attr.material as usize];
        let bary = world.accel.barycentric(hit.slot, ray);
        let (u, v) = (bary.x, bary.y);
        let w = 1.0 - u - v;
        // The hit point in its own frame, and the event in the world frame.
        let p = ray.origin + ray.direction * hit.t;
        let event = h.emission.unwrap_or_else(|| {
            Event::new(
                spacetime.emission_time(from, h.mu),
                from.x + dir_world * h.mu,
            )
        });
        let wo = -ray.direction;
        // Double-sided surfaces face both normals toward the viewer (a single-sided one is only
        // ever hit from the front).
        let n_raw = world.accel.geometric_normal(hit.slot);
        let mut n_geo = n_raw.normalize_or_zero();
        if n_geo.dot(wo) < 0.0 {
            n_geo = -n_geo;
        }
        let mut n =
            (attr.normals[0] * w + attr.normals[1] * u + attr.normals[2] * v).normalize_or(n_geo);
        if n.dot(n_geo) < 0.0 {
            n = -n;
        }
        let uv = world.uv_at(hit.slot, bary);
        // The footprint only where a texture reads it (a logarithm per hit otherwise).
        let lod = if material.textured() {
            texture_lod(attr, n_raw, width, n_geo.dot(wo))
        } else {
            f32::NEG_INFINITY
        };
        let point = material.at(uv, lod, &world.textures, h.time);
        if let (Some(ts), Some(extras)) = (point.normal_ts, world.extras.get(hit.slot as usize)) {
            let t = extras.tangents;
            n = normal_mapped(n, t[0] * w + t[1] * u + t[2] * v, ts, n_geo);
        }
        Vertex {
            frame: h.frame,
            moving,
            event,
            p,
            p_off: offset_origin(p, n_geo),
            p_world: match moving {
                None => p,
                Some(_) => event.x.as_vec3a(),
            },
            wo,
            n,
            n_geo,
            bsdf: SurfaceBsdf::at(&point, n),
            point,
        }
    }

    /// Whether anything blocks the light arriving at `v` along its local direction `wi`
    /// (world direction `wi_world`, frequency ratio `ratio` = ν_surface/ν_world) within world
    /// distance `tmax` — rest-frame distances are `tmax`·ratio.
    pub(super) fn blocked(
        &self,
        v: &Vertex,
        wi: Vec3A,
        wi_world: Vec3A,
        ratio: f64,
        tmax: f32,
    ) -> bool {
        let own = match v.frame {
            Frame::Static => None,
            Frame::Moving { mover, .. } => Some(Own {
                mover,
                ray: Ray::new(v.p_off, wi, 0.0, (tmax as f64 * ratio) as f32),
            }),
        };
        let static_origin = if own.is_some() { v.p_world } else { v.p_off };
        self.spacetime().occluded(
            v.event,
            wi_world.as_dvec3(),
            tmax as f64,
            Ray::new(static_origin, wi_world, 0.0, tmax),
            own,
        )
    }

    /// Light reflected toward `v.wo` from the sun and point lights, with shadow rays; on a
    /// moving surface each light's direction is aberrated, its flux scaled and its spectrum
    /// shifted (docs/physics.md §5.3).
    pub(super) fn lights<R: Radiometry>(
        &self,
        r: &R,
        v: &Vertex,
        refl: &Reflectances<R::C>,
    ) -> R::C {
        let mut radiance = R::C::ZERO;
        for light in &self.world.lights {
            let Some(inc) = light.incidence(v.p_world.into()) else {
                continue;
            };
            let wi_world = Vec3A::from(inc.to_light);
            let (wi, ratio) = v.to_local(wi_world);
            let cos = v.n.dot(wi);
            if cos <= 0.0 || v.n_geo.dot(wi) <= 0.0 {
                continue;
            }
            let tmax = if inc.distance.is_finite() {
                inc.distance * (1.0 - 1e-4)
            } else {
                f32::INFINITY
            };
            if !self.blocked(v, wi, wi_world, ratio, tmax) {
                let e = match v.moving {
                    None => r.emitter(&inc.emitter),
                    Some(_) => {
                        let (rl, factor) = r.incoming(ratio, Incoming::Flux);
                        rl.emitter(&inc.emitter) * factor
                    }
                };
                radiance += refl.eval(v.bsdf.eval(v.wo, wi)) * e * (inc.attenuation * cos);
            }
        }
        radiance
    }

    /// One sample of sky light reflected toward `v.wo`: a BSDF-sampled direction (from `u`)
    /// and, for a static surface under an environment map, a map-sampled one (from `e`),
    /// weighted by the balance heuristic.
    pub(super) fn sky_light<R: Radiometry>(
        &self,
        r: &R,
        v: &Vertex,
        refl: &Reflectances<R::C>,
        u: (f32, f32),
        e: (f32, f32),
    ) -> R::C {
        let mut sky = R::C::ZERO;
        let env = self.env_map(v);
        if let Some(s) = v.bsdf.sample(v.wo, Vec2::new(u.0, u.1))
            && s.on_its_side(v.n_geo)
        {
            let (wi, pdf) = (s.wi, s.pdf);
            let mis = env.map_or(1.0, |(m, rot)| balance(pdf, m.pdf(wi.into(), rot)));
            let weight = mis * v.n.dot(wi) / pdf;
            if weight > 0.0 && weight.is_finite() {
                sky += refl.eval(s.f) * self.sky_along(r, v, wi) * weight;
            }
        }
        if let Some(nee) = self.env_sample(r, v, refl, e) {
            sky += nee;
        }
        sky
    }

    /// The environment map a vertex light-samples: the sky's map, for static surfaces (a
    /// moving surface sees the map aberrated; BSDF sampling alone stays unbiased there).
    pub(super) fn env_map(&self, v: &Vertex) -> Option<(&'a crate::world::sky::EnvMap, f32)> {
        match (&self.world.sky, v.moving) {
            (Sky::Map { map, rotation, .. }, None) => Some((map, *rotation)),
            _ => None,
        }
    }

    /// Next-event estimation of the environment map at `v` from the uniform pair `e`, weighted
    /// against BSDF sampling by the balance heuristic; `None` without a map.
    pub(super) fn env_sample<R: Radiometry>(
        &self,
        r: &R,
        v: &Vertex,
        refl: &Reflectances<R::C>,
        e: (f32, f32),
    ) -> Option<R::C> {
        let (m, rot) = self.env_map(v)?;
        let (wi, pdf) = m.sample(Vec2::new(e.0, e.1), rot);
        let wi = Vec3A::from(wi);
        let cos = v.n.dot(wi);
        if !(pdf > 0.0 && cos > 0.0 && v.n_geo.dot(wi) > 0.0) {
            return Some(R::C::ZERO);
        }
        let weight = balance(pdf, v.bsdf.pdf(v.wo, wi)) * cos / pdf;
        Some(refl.eval(v.bsdf.eval(v.wo, wi)) * self.sky_along(r, v, wi) * weight)
    }

    /// Sky radiance arriving at `v` along its local direction `wi`, zero if blocked: for a
    /// moving surface from the world direction it comes from, with its frame change.
    #[inline]
    pub(super) fn sky_along<R: Radiometry>(&self, r: &R, v: &Vertex, wi: Vec3A) -> R::C {
        let (wi_world, ratio) = v.to_world(wi);
        if self.blocked(v, wi, wi_world, ratio, f32::INFINITY) {
            return R::C::ZERO;
        }
        match v.moving {
            None => r.emitter(&self.world.sky.emitter(wi.into())),
            Some(_) => {
                let (rl, factor) = r.incoming(ratio, Incoming::Radiance);
                rl.emitter(&self.world.sky.emitter(wi_world.into())) * factor
            }
        }
    }
}

/// A surface point met by a ray, in its own rest frame, ready for shading.
pub(super) struct Vertex<'a> {
    pub(super) frame: Frame,
    pub(super) moving: Option<(&'a crate::spacetime::Mover, &'a crate::spacetime::Piece)>,
    /// Where and when the light left (or scattered at) the point, in the world frame.
    pub(super) event: Event,
    /// The point in its own frame, and nudged off the surface (along `n_geo`) for rays
    /// leaving it.
    pub(super) p: Vec3A,
    pub(super) p_off: Vec3A,
    /// The point in the world frame.
    pub(super) p_world: Vec3A,
    /// Toward the previous vertex (the camera, first), in the point's frame.
    pub(super) wo: Vec3A,
    /// Shading normal (after normal mapping) and geometric normal, both facing `wo`.
    pub(super) n: Vec3A,
    pub(super) n_geo: Vec3A,
    pub(super) bsdf: SurfaceBsdf,
    pub(super) point: SurfacePoint,
}

impl Vertex<'_> {
    /// A world-frame direction in this point's frame, with the frequency ratio ν_surface/
    /// ν_world of light arriving from it (docs/physics.md §5.3).
    #[inline]
    pub(super) fn to_local(&self, wi_world: Vec3A) -> (Vec3A, f64) {
        match self.moving {
            None => (wi_world, 1.0),
            Some((_, piece)) => {
                let world = WorldDir::new_unchecked(wi_world.as_dvec3().normalize());
                let (d, ratio) = piece.boost.world_to_observer(world);
                (d.get().as_vec3a(), ratio)
            }
        }
    }

    /// A direction in this point's frame in the world frame, with ν_surface/ν_world.
    #[inline]
    pub(super) fn to_world(&self, wi: Vec3A) -> (Vec3A, f64) {
        match self.moving {
            None => (wi, 1.0),
            Some((_, piece)) => {
                let local = ObserverDir::new_unchecked(wi.as_dvec3().normalize());
                let (world_dir, ratio) = piece.boost.observer_to_world(local);
                (world_dir.get().as_vec3a(), ratio)
            }
        }
    }
}

/// What a surface point emits: its given spectrum, or its RGB emission.
#[inline]
pub(super) fn emitted<R: Radiometry>(r: &R, p: &SurfacePoint) -> R::C {
    match p.spectra.emission {
        Some(id) => r.spectrum(id, p.emission),
        None => r.emission(p.emission),
    }
}

/// A shading point's two reflectance colours in the render's colour type, so that the BSDF's
/// [`Lobes`] become a colour with two multiplies: base·w_base + F0·w_tint + w_grey.
pub(super) struct Reflectances<C> {
    pub(super) base: C,
    pub(super) tint: C,
}

impl<C: Colour> Reflectances<C> {
    pub(super) fn new<R: Radiometry<C = C>>(r: &R, p: &SurfacePoint) -> Self {
        let tint = if p.f0.x == p.f0.y && p.f0.y == p.f0.z {
            r.grey(p.f0.x)
        } else {
            r.reflectance(p.f0)
        };
        Reflectances {
            base: match p.spectra.albedo {
                Some(id) => r.reflectance_spectrum(id, p.base),
                None if p.base_is_texel => r.texel_reflectance(p.base),
                None => r.reflectance(p.base),
            },
            tint,
        }
    }

    #[inline]
    pub(super) fn eval(&self, l: Lobes) -> C {
        C::weighted_sum(&self.base, l.base, &self.tint, l.tint, l.grey)
    }
}

/// The texture footprint at a hit, as log2 of its width in texture-coordinate units: the ray
/// cone's width `width` there (world units), widened by 1/√cos on a slanted surface, over the
/// triangle's world-to-UV scale (Akenine-Möller et al. 2021, "Improved Shader and Texture
/// Level of Detail Using Ray Cones", JCGT 10(1)). `n_raw` is the unnormalised geometric
/// normal (twice the triangle's area).
#[inline]
pub(super) fn texture_lod(attr: &TriangleAttributes, n_raw: Vec3A, width: f32, cos: f32) -> f32 {
    let [a, b, c] = attr.uvs;
    let uv_area2 = (b - a).perp_dot(c - a).abs();
    let world_area2 = n_raw.length();
    if !(width > 0.0 && uv_area2 > 0.0 && world_area2 > 0.0) {
        return f32::NEG_INFINITY;
    }
    // log2(width) − ½ log2|cos| + ½ log2(uv/world area) as one logarithm, in f64 so that the
    // product neither overflows nor underflows.
    let (w, cos) = (width as f64, cos.abs().max(1e-3) as f64);
    (0.5 * (w * w * (uv_area2 as f64 / world_area2 as f64) / cos).log2()) as f32
}

/// The normal-mapped shading normal: the tangent-space normal `ts` (x along the tangent, y
/// along the bitangent B = w · N × T, z along N; glTF 2.0 §3.9.3) in the frame of the
/// interpolated normal `n` and `tangent` (xyz, handedness w), kept on the viewer's side of the
/// geometric normal `n_geo`. A triangle without tangents keeps `n`.
#[inline]
pub(super) fn normal_mapped(n: Vec3A, tangent: glam::Vec4, ts: Vec3, n_geo: Vec3A) -> Vec3A {
    let t = Vec3A::from(tangent.truncate());
    // Gram–Schmidt: interpolation leaves the tangent slightly off the normal's plane.
    let t = (t - n * n.dot(t)).normalize_or_zero();
    if t == Vec3A::ZERO {
        return n;
    }
    let b = n.cross(t) * tangent.w.signum();
    let mapped = (t * ts.x + b * ts.y + n * ts.z).normalize_or(n);
    if mapped.dot(n_geo) <= 0.0 { n } else { mapped }
}

/// One camera sample's ray and what it hit, for shading; shading leaves the surface's albedo
/// and normal in `aov` for the film.
pub(super) struct Seen<'s> {
    pub(super) dir_world: DVec3,
    /// The world-frame angle the pixel spans along the ray: D × its angle in the observer's
    /// frame (the aberration's local scale is 1/D, docs/physics.md §1.2), for texture filtering.
    pub(super) spread: f32,
    /// Borrowed: a hit is 160 bytes, whose copy was 1 % of a moving frame's instructions.
    pub(super) hit: Option<&'s SpacetimeHit>,
    /// The sample's shading dimensions.
    pub(super) dims: SampleDims<'s>,
    pub(super) aov: std::cell::Cell<(Vec3, Vec3)>,
}
