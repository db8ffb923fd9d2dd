//! Moving objects: ray tracing in spacetime with light-travel time (docs/physics.md §5).
//!
//! A camera ray is a past-directed null ray: from the camera event E, light arrived along the
//! world viewing direction d from the events E − μ·(1, −d), μ > 0. The static world is traced
//! as before (its light field does not change). Each moving object keeps its triangles and BVH
//! in its own rest frame ([`Mover`]); the null ray is carried there (the event by its Lorentz
//! matrix, the direction by the stable aberration, which is the same map), intersected with the
//! rest geometry, and only hits with s > 0 — the past light cone — are kept. Across objects the
//! hit with the smallest world distance μ, i.e. the latest emission time, wins (docs/physics.md
//! §5.1 step 4). Rest-frame distance and world distance along one null ray are related by the
//! frequency ratio: s = μ·D with D = ν_rest/ν_world.
//!
//! A scene without moving objects never calls into this module.

mod tlas;

use crate::accel::Hit;
pub use crate::relativity::worldline::{Keyframe, Piece, WorldLine};
use crate::relativity::{Event, WorldDir};
use crate::world::Geometry;
pub use crate::world::Mover;
use glam::{DVec3, Vec3A};
use obvhs::ray::Ray;
use obvhs::ray::RayHit;
pub use tlas::{Tlas, light_cone_delay};

/// Which geometry a hit lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Frame {
    /// The static world (world frame).
    Static,
    /// Piece `piece` of the world line of mover `mover` (its rest frame).
    Moving { mover: u32, piece: u32 },
}

/// A hit found in spacetime.
#[derive(Clone, Copy, Debug)]
pub struct SpacetimeHit {
    pub frame: Frame,
    /// The triangle slot and distance along `ray`.
    pub hit: Hit,
    /// The f32 ray the hit was found on, in the hit's frame (for barycentrics and the point).
    pub ray: Ray,
    /// World-frame distance back along the world ray: emission at world time t − μ.
    pub mu: f64,
    /// ν_rest/ν_world for the light of this ray (1 on static geometry).
    pub doppler: f64,
    /// The time of the emission event in the hit's frame: the object's proper time for a
    /// mover, world time for static geometry (what animated surfaces are evaluated at).
    pub time: f64,
    /// The emission event in the world frame, when it does not lie `mu` back along the camera
    /// ray's world direction (emulated techniques that move geometry); `None` otherwise.
    pub emission: Option<Event>,
}

/// The ray a world null ray becomes in one piece's rest frame, clipped to the object's bounds.
struct LocalRay {
    ray: Ray,
    /// Rest-frame distance at which `ray` starts (its origin is moved close to the object, so
    /// that f32 keeps its precision however far away the event is in the rest frame).
    s_start: f64,
    /// ν_rest/ν_world.
    doppler: f64,
    /// Rest-frame distance per world distance along the ray: D on the light cone.
    scale: f64,
    /// Rest-frame time of the event the ray starts from, and its change per rest-frame
    /// distance along the ray (−1 on the past light cone).
    time: f64,
    time_rate: f64,
}

/// A shadow ray's own object, traced in its own frame rather than through the world frame
/// (so that a surface offset in its frame stays offset).
#[derive(Clone, Copy, Debug)]
pub struct Own {
    pub mover: u32,
    pub ray: Ray,
}

/// The static world and the moving objects, for tracing null rays.
pub struct Spacetime<'a> {
    pub world: &'a Geometry,
    pub movers: &'a [Mover],
    /// `false` emulates renderers without light-travel time: rays are lines of constant
    /// world time, so moving objects are seen Lorentz-contracted where they are "now".
    pub light_travel_time: bool,
    /// Leave the traveller's models out (the traveller's own views).
    pub hide_models: bool,
}

impl Mover {
    /// The null ray from world event `from` with world viewing direction `dir`, in piece `p`'s
    /// rest frame, for world distances μ in (0, `mu_max`]; `None` if it cannot reach the
    /// object's bounding sphere on that piece.
    fn local_ray(
        &self,
        p: &Piece,
        from: Event,
        dir: DVec3,
        mu_max: f64,
        light_travel_time: bool,
    ) -> Option<LocalRay> {
        let r = self.radius;
        // Cull in the world frame: relative to the moving anchor, the ray's events (at world
        // times t − μ) lie on the straight line q + μ(d + v); the contracted object stays
        // inside the sphere of its rest radius about the anchor. (Without light-travel time
        // the events are simultaneous: q + μd.)
        let q = from.x - p.anchor_at(from.t);
        let w = if light_travel_time {
            dir + p.velocity
        } else {
            dir
        };
        let (a, b, c) = (w.length_squared(), q.dot(w), q.length_squared() - r * r);
        if a > 0.0 {
            let disc = b * b - a * c;
            if disc < 0.0 || (-b + disc.sqrt()) < 0.0 {
                return None;
            }
        }
        // The exact map into the rest frame: the event by the Lorentz matrix, the direction
        // by the stable aberration (docs/physics.md §1.3), with its frequency ratio D.
        let e = p.to_rest(from, self.anchor);
        let (d_rest, doppler) = p.boost.world_to_observer(WorldDir::new_unchecked(dir));
        let (d_rest, scale, time_rate) = if light_travel_time {
            (d_rest.get(), doppler, -1.0)
        } else {
            // The spacelike line (t, x + μd) in the rest frame: x′ = x + μ[d + (γ−1)(n·d)n],
            // t′ = t − μγβ(n·d).
            let n = p.boost.axis();
            let eta = p.boost.rapidity();
            let u = dir + n * (2.0 * (0.5 * eta).sinh().powi(2) * n.dot(dir));
            let len = u.length();
            (u / len, len, -eta.sinh() * n.dot(dir) / len)
        };
        let o = e.x - self.anchor;
        let pad = 1e-3 * r;
        let (b, c) = (o.dot(d_rest), o.length_squared() - (r + pad) * (r + pad));
        let disc = b * b - c;
        if disc < 0.0 {
            return None;
        }
        let sq = disc.sqrt();
        // s > 0 only: the past light cone (docs/physics.md §5.2, "future light cone"); the piece's
        // time interval bounds it too (on the light cone, world time is t − s/D).
        let (mut s_start, mut s_end) = ((-b - sq).max(0.0), (-b + sq).min(mu_max * scale));
        if light_travel_time {
            s_start = s_start.max((from.t - p.to) * scale);
            s_end = s_end.min((from.t - p.from) * scale);
        }
        if s_end.is_nan() || s_end <= s_start {
            return None;
        }
        let origin = e.x + d_rest * s_start;
        Some(LocalRay {
            ray: Ray::new(
                origin.as_vec3a(),
                d_rest.as_vec3a(),
                0.0,
                (s_end - s_start) as f32,
            ),
            s_start,
            doppler,
            scale,
            time: e.t,
            time_rate,
        })
    }
}

impl SpacetimeHit {
    /// A hit on the static world along `ray` (world frame), whose light left at world `time`.
    pub fn on_static(hit: Hit, ray: Ray, time: f64) -> SpacetimeHit {
        SpacetimeHit {
            frame: Frame::Static,
            hit,
            ray,
            mu: hit.t as f64,
            doppler: 1.0,
            time,
            emission: None,
        }
    }
}

impl Spacetime<'_> {
    /// The hit with the latest emission time along the past-directed null ray from `from`
    /// with world viewing direction `dir` (unit, f64). `tlas`, built for the event `from`,
    /// hands the ray only the moving objects it can reach; without it every object is tested.
    pub fn closest(&self, tlas: Option<&Tlas>, from: Event, dir: DVec3) -> Option<SpacetimeHit> {
        let ray = Ray::new(from.x.as_vec3a(), dir.as_vec3a(), 0.0, f32::INFINITY);
        let mut best = self
            .world
            .closest_hit(ray)
            .map(|hit| SpacetimeHit::on_static(hit, ray, self.emission_time(from, hit.t as f64)));
        match tlas {
            None => {
                for (i, m) in self.movers.iter().enumerate() {
                    if self.hide_models && m.traveller_model {
                        continue;
                    }
                    for j in 0..m.line.pieces.len() {
                        self.test_piece(i, j, from, dir, &mut best);
                    }
                }
            }
            Some(t) => {
                // The traversal prunes by the f32 world distance it is handed back (slightly
                // enlarged, so that rounding never prunes a hit); `best` keeps the f64 result.
                let tmax = best.map_or(f32::INFINITY, |b| (b.mu * (1.0 + 1e-6)) as f32);
                let mut top = RayHit::none();
                let order = &t.bvh.primitive_indices;
                t.bvh.ray_traverse(
                    Ray::new(ray.origin, ray.direction, 0.0, tmax),
                    &mut top,
                    |_, slot| {
                        let (i, j) = t.entries[order[slot] as usize];
                        if self.test_piece(i as usize, j as usize, from, dir, &mut best) {
                            best.map_or(f32::INFINITY, |b| (b.mu * (1.0 + 1e-6)) as f32)
                        } else {
                            f32::INFINITY
                        }
                    },
                );
            }
        }
        best
    }

    /// Tests piece `j` of mover `i`, replacing `best` if it is hit at a smaller world distance
    /// (a later emission); returns whether it was.
    fn test_piece(
        &self,
        i: usize,
        j: usize,
        from: Event,
        dir: DVec3,
        best: &mut Option<SpacetimeHit>,
    ) -> bool {
        let m = &self.movers[i];
        let p = &m.line.pieces[j];
        let mu_max = best.map_or(f64::INFINITY, |b| b.mu);
        let ltt = self.light_travel_time;
        let Some(local) = m.local_ray(p, from, dir, mu_max, ltt) else {
            return false;
        };
        let Some(hit) = m.geometry.closest_hit(local.ray) else {
            return false;
        };
        let s = local.s_start + hit.t as f64;
        let mu = s / local.scale;
        if !(mu < mu_max && p.covers(self.emission_time(from, mu))) {
            return false;
        }
        *best = Some(SpacetimeHit {
            frame: Frame::Moving {
                mover: i as u32,
                piece: j as u32,
            },
            hit,
            ray: local.ray,
            mu,
            doppler: local.doppler,
            time: local.time + local.time_rate * s,
            emission: None,
        });
        true
    }

    /// Whether anything blocks the null ray from world event `from` along world direction
    /// `dir` within world distance `mu_max`. The static world is tested with `static_ray`
    /// (already offset off its surface by the caller); `own`, if given, replaces the general
    /// test for the shading point's own moving object.
    pub fn occluded(
        &self,
        from: Event,
        dir: DVec3,
        mu_max: f64,
        static_ray: Ray,
        own: Option<Own>,
    ) -> bool {
        if self.world.occluded(static_ray) {
            return true;
        }
        self.movers.iter().enumerate().any(|(i, m)| match own {
            _ if self.hide_models && m.traveller_model => false,
            Some(o) if o.mover == i as u32 => m.geometry.occluded(o.ray),
            _ => m.line.pieces.iter().any(|p| {
                m.local_ray(p, from, dir, mu_max, self.light_travel_time)
                    .is_some_and(|l| m.geometry.occluded(l.ray))
            }),
        })
    }

    /// The world time at which light seen from `from` left a point `mu` away.
    #[inline]
    pub fn emission_time(&self, from: Event, mu: f64) -> f64 {
        if self.light_travel_time {
            from.t - mu
        } else {
            from.t
        }
    }
}

impl<'a> Spacetime<'a> {
    /// The piece of mover `mover` a hit lies on.
    pub fn piece(&self, frame: Frame) -> Option<(&'a Mover, &'a Piece)> {
        let movers: &'a [Mover] = self.movers;
        match frame {
            Frame::Static => None,
            Frame::Moving { mover, piece } => {
                let m = &movers[mover as usize];
                Some((m, &m.line.pieces[piece as usize]))
            }
        }
    }
}

/// A point and its offset copy, for rays that must leave a surface: `eps` relative to the f32
/// precision at `p`.
#[inline]
pub fn offset_origin(p: Vec3A, n_geo: Vec3A) -> Vec3A {
    let eps = 2e-5 * (1.0 + p.abs().max_element());
    p + n_geo * eps
}
