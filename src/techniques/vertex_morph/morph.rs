//! The thesis's vertex-morph technique (thesis §7.4, eq. 2.3), emulated.
//!
//! Every vertex is moved, around the camera, to its aberrated direction at its original
//! distance: x′ = x_c + |x − x_c| · aberrate((x − x_c)/|x − x_c|). The morphed mesh is then
//! seen by an ordinary pinhole camera. Ray tracing the morphed triangles from the camera is
//! exactly what rasterising them with perspective-correct interpolation shows; so straight
//! edges stay straight between vertices although the true image of an edge is a curve (the
//! aberration is conformal, not projective: docs/physics.md §5.4). Attributes are interpolated as a
//! rasteriser would: the point shaded is the one on the *original* triangle with the same
//! barycentric coordinates, lit and shadowed in the world as the ground truth is.
//!
//! Optional tessellation splits every edge longer than `max_edge` (world units) at its
//! midpoint, recursively; the decision depends on the edge alone, so neighbours agree and no
//! cracks open.

use crate::accel::{Accel, Hit, check_coordinate};
use crate::relativity::{Boost, Event, Lorentz, WorldDir};
use crate::spacetime::{Frame, Mover, SpacetimeHit, light_cone_delay};
use crate::world::Geometry;
use glam::{DVec3, Vec3A};
use obvhs::ray::Ray;
use obvhs::triangle::Triangle;

/// How long an edge may be before tessellation splits it.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EdgeLimit {
    /// In world units.
    World(f64),
    /// In degrees as seen from the camera (screen-space tessellation: fine near, coarse far).
    Degrees(f64),
}

impl EdgeLimit {
    /// Whether the edge (a, b) is too long, seen from `camera`.
    fn exceeded(&self, a: DVec3, b: DVec3, camera: DVec3) -> bool {
        match *self {
            EdgeLimit::World(l) => (a - b).length() > l,
            EdgeLimit::Degrees(deg) => {
                let (u, v) = (a - camera, b - camera);
                u.cross(v).length().atan2(u.dot(v)) > deg.to_radians()
            }
        }
    }
}

impl std::fmt::Display for EdgeLimit {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            EdgeLimit::World(l) => write!(f, "edges of at most {l} world units"),
            EdgeLimit::Degrees(d) => write!(f, "edges of at most {d}° seen from the camera"),
        }
    }
}

/// How many triangles tessellating `world`'s and `moving`'s triangles to `max_edge`, seen
/// from `camera`, makes — counted without building anything, and stopping once past
/// [`MAX_TRIANGLES`] — so that a specification can be refused before anything renders.
pub fn tessellated_triangles(
    world: &Geometry,
    moving: &[Mover],
    camera: Event,
    max_edge: EdgeLimit,
) -> usize {
    let mut count = 0usize;
    let sources = std::iter::once((world, camera.x)).chain(
        moving
            .iter()
            .map(|m| (&m.geometry, m.line.pieces[0].to_rest(camera, m.anchor).x)),
    );
    for (geometry, eye) in sources {
        let limit = |a: DVec3, b: DVec3| max_edge.exceeded(a, b, eye);
        let (_, tris) = geometry.accel.raw_parts();
        for t in tris {
            let c = |p: Vec3A, bary: glam::DVec2| Corner {
                p: p.as_dvec3(),
                bary,
            };
            let corners = [
                c(t.v0, glam::DVec2::ZERO),
                c(t.v0 - t.e1, glam::DVec2::X),
                c(t.v0 + t.e2, glam::DVec2::Y),
            ];
            let within = tessellate(corners, &limit, 0, &mut |_| {
                count += 1;
                count <= MAX_TRIANGLES
            });
            if !within {
                return count;
            }
        }
    }
    count
}

/// The most triangles tessellation may create (about 400 bytes each once built).
pub const MAX_TRIANGLES: usize = 20_000_000;

/// How moving objects' vertices are morphed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum MoverMorph {
    /// Per vertex, solve the past light cone of the camera event for the vertex's world line
    /// (docs/physics.md §5.4, branch-stable form), then aberrate into the camera frame: exact at
    /// every vertex (what later real-time systems do). The default.
    #[default]
    LightCone,
    /// The thesis's way: the object's vertices, relative to the camera in the object's rest
    /// frame, aberrated by the camera's velocity relative to the object as if the object were
    /// a static scene — exact for collinear motions, but without the Wigner rotation of the
    /// composite boost (docs/physics.md §5.2).
    Thesis,
}

/// The scene's triangles morphed for one camera event and velocity, in a BVH.
pub struct MorphedWorld {
    accel: Accel,
    /// Per morphed input triangle: its source (0: the static world, 1 + i: mover i), the
    /// source's BVH slot, and the barycentric coordinates (of v1, v2) of its three corners on
    /// the original triangle.
    corners: Vec<(u32, u32, [glam::Vec2; 3])>,
    /// Original triangles of each source in slot order: v0, v1, v2 (rest-frame coordinates
    /// for movers).
    original: Vec<Vec<[Vec3A; 3]>>,
    origin: Vec3A,
    camera: Event,
}

/// Where the light of rest point `p_rest` of mover `m` that reaches camera event `camera`
/// left it: the world event, the piece it lies on, the world viewing direction toward it and
/// the rest-frame time there (docs/physics.md §5.4).
fn emission(m: &Mover, camera: Event, p_rest: DVec3) -> (Event, usize, DVec3, f64) {
    let mut j = m.line.piece_index(camera.t);
    let mut result = None;
    for _ in 0..3 {
        let p = &m.line.pieces[j];
        // The world position of the rest point at the camera's time: rest event (τ, y) with
        // t(τ, y) = t_c, then its straight world line with the piece's velocity.
        // In the world at time t the object is contracted about its anchor: a rest point y
        // from the anchor is at anchor(t) + y − (1 − 1/γ)(n·y)n.
        let y = p_rest - m.anchor;
        let n = p.boost.axis();
        let x_now = p.anchor_at(camera.t) + y - n * ((1.0 - 1.0 / p.boost.gamma()) * n.dot(y));
        let r0 = x_now - camera.x;
        let omb = p.boost.one_minus_beta();
        let delay = light_cone_delay(r0, p.velocity, omb * (2.0 - omb));
        let x_emit = x_now - p.velocity * delay;
        let event = Event::new(camera.t - delay, x_emit);
        let dir = (x_emit - camera.x) / delay.max(f64::MIN_POSITIVE);
        let rest = p.to_rest(event, m.anchor);
        result = Some((event, j, dir, rest.t));
        match m.line.piece_index(event.t) {
            k if k != j => j = k,
            _ => break,
        }
    }
    result.expect("a world line has at least one piece")
}

/// One sub-triangle during tessellation: world corners and their barycentrics.
#[derive(Clone, Copy)]
struct Corner {
    p: DVec3,
    bary: glam::DVec2,
}

fn mid(a: Corner, b: Corner) -> Corner {
    Corner {
        p: (a.p + b.p) * 0.5,
        bary: (a.bary + b.bary) * 0.5,
    }
}

/// Splits the triangle (a, b, c) until no edge is longer than `max_edge`, calling `emit` for
/// each piece. An edge is split at its midpoint iff it is too long, a decision that depends
/// on the edge alone.
fn tessellate(
    t: [Corner; 3],
    limit: &dyn Fn(DVec3, DVec3) -> bool,
    depth: u32,
    emit: &mut dyn FnMut([Corner; 3]) -> bool,
) -> bool {
    let [a, b, c] = t;
    let long = |x: Corner, y: Corner| depth < 24 && limit(x.p, y.p);
    match (long(a, b), long(b, c), long(c, a)) {
        (false, false, false) => emit(t),
        (true, true, true) => {
            let (ab, bc, ca) = (mid(a, b), mid(b, c), mid(c, a));
            [[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]
                .into_iter()
                .all(|t| tessellate(t, limit, depth + 1, emit))
        }
        // One or two long edges: rotate so that the long ones come first, then fan.
        (ab, bc, ca) => {
            let (a, b, c, first, second) = match (ab, bc, ca) {
                (true, false, false) => (a, b, c, true, false),
                (false, true, false) => (b, c, a, true, false),
                (false, false, true) => (c, a, b, true, false),
                (true, true, false) => (a, b, c, true, true),
                (false, true, true) => (b, c, a, true, true),
                _ => (c, a, b, true, true), // (true, false, true)
            };
            debug_assert!(first);
            let m1 = mid(a, b);
            let pieces: Vec<[Corner; 3]> = if second {
                let m2 = mid(b, c);
                vec![[a, m1, m2], [m1, b, m2], [a, m2, c]]
            } else {
                vec![[a, m1, c], [m1, b, c]]
            };
            pieces
                .into_iter()
                .all(|t| tessellate(t, limit, depth + 1, emit))
        }
    }
}

impl MorphedWorld {
    /// Morphs the scene for its camera event and observer velocity (thesis eq. 2.3 per vertex,
    /// in its stable vector form; moving objects as `movers` says), after tessellating to
    /// `max_edge` if given. Errors if the tessellation would exceed [`MAX_TRIANGLES`].
    pub fn new(
        world: &Geometry,
        moving: &[Mover],
        camera: Event,
        boost: Boost,
        max_edge: Option<EdgeLimit>,
        movers: MoverMorph,
    ) -> Result<Self, String> {
        let triangles = |w: &Geometry| -> Vec<[Vec3A; 3]> {
            let (_, tris) = w.accel.raw_parts();
            tris.iter()
                .map(|t| [t.v0, t.v0 - t.e1, t.v0 + t.e2])
                .collect()
        };
        let mut original = vec![triangles(world)];
        original.extend(moving.iter().map(|m| triangles(&m.geometry)));
        let aberrate = |b: &Boost, u: DVec3| -> Option<DVec3> {
            WorldDir::new(u).map(|d| b.world_to_observer(d).0.get())
        };
        let static_morph = |p: DVec3| -> Vec3A {
            let u = p - camera.x;
            match aberrate(&boost, u) {
                Some(d) => (camera.x + d * u.length()).as_vec3a(),
                None => p.as_vec3a(),
            }
        };
        let mut morphed = Vec::new();
        let mut corners = Vec::new();
        // The first morphed vertex the BVH cannot hold, which stops the tessellation.
        let mut far = None;
        for (source, tris) in original.iter().enumerate() {
            let mover = source.checked_sub(1).map(|i| &moving[i]);
            // The camera's position in the source's frame, for the tessellation's angles.
            let eye = match mover {
                None => camera.x,
                Some(m) => m.line.pieces[0].to_rest(camera, m.anchor).x,
            };
            let thesis = mover.map(|m| {
                // The camera's velocity relative to the object, in the object's frame.
                let p = &m.line.pieces[0];
                let cam_u = Lorentz::boost(&boost)
                    .inverse()
                    .apply(Event::new(1.0, DVec3::ZERO));
                let u = Lorentz::boost(&p.boost).apply(cam_u);
                let v = u.x / u.t;
                let rel =
                    Boost::from_beta(v, v.length().min(1.0 - 1e-16)).unwrap_or(Boost::IDENTITY);
                (rel, p.to_rest(camera, m.anchor).x)
            });
            let morph = |p: DVec3| -> Vec3A {
                match (mover, movers) {
                    (None, _) => static_morph(p),
                    (Some(m), MoverMorph::LightCone) => {
                        let (event, _, dir, _) = emission(m, camera, p);
                        match aberrate(&boost, dir) {
                            Some(d) => (camera.x + d * (camera.t - event.t)).as_vec3a(),
                            None => event.x.as_vec3a(),
                        }
                    }
                    (Some(m), MoverMorph::Thesis) => {
                        // The direction by the relative velocity alone; the distance as in the
                        // exact mode (world distance, as for static vertices), so that depth
                        // order between frames is not what is measured.
                        let (rel, eye) = thesis.expect("set for movers");
                        let (event, ..) = emission(m, camera, p);
                        match aberrate(&rel, p - eye) {
                            Some(d) => (camera.x + d * (camera.t - event.t)).as_vec3a(),
                            None => event.x.as_vec3a(),
                        }
                    }
                }
            };
            let limit = |a: DVec3, b: DVec3| max_edge.is_some_and(|l| l.exceeded(a, b, eye));
            for (slot, tri) in tris.iter().enumerate() {
                let c = |k: usize, bary: glam::DVec2| Corner {
                    p: tri[k].as_dvec3(),
                    bary,
                };
                let t = [
                    c(0, glam::DVec2::ZERO),
                    c(1, glam::DVec2::X),
                    c(2, glam::DVec2::Y),
                ];
                let ok = tessellate(t, &limit, 0, &mut |piece| {
                    if morphed.len() >= MAX_TRIANGLES {
                        return false;
                    }
                    let [a, b, c] = piece.map(|k| morph(k.p));
                    if let Some(e) = [a, b, c]
                        .into_iter()
                        .find_map(|v| check_coordinate(v).err())
                    {
                        far = Some(e);
                        return false;
                    }
                    morphed.push(Triangle {
                        v0: a,
                        v1: b,
                        v2: c,
                    });
                    corners.push((source as u32, slot as u32, piece.map(|k| k.bary.as_vec2())));
                    true
                });
                if let Some(e) = far.take() {
                    return Err(format!("the morphed geometry: {e}"));
                }
                if !ok {
                    return Err(format!(
                        "tessellating to {} would make more than {MAX_TRIANGLES} triangles; use a larger edge length",
                        max_edge.map_or("no limit".into(), |l| l.to_string())
                    ));
                }
            }
        }
        let accel = Accel::build(&morphed);
        let corners = accel
            .slot_to_input()
            .iter()
            .map(|&i| corners[i as usize])
            .collect();
        Ok(MorphedWorld {
            accel,
            corners,
            original,
            origin: camera.x.as_vec3a(),
            camera,
        })
    }

    /// Number of morphed triangles.
    pub fn len(&self) -> usize {
        self.accel.len()
    }

    /// True when there is nothing to see.
    pub fn is_empty(&self) -> bool {
        self.accel.is_empty()
    }

    /// What the pinhole camera sees along `dir_obs` (observer frame, unaberrated) on the
    /// morphed mesh, as a hit on the original triangle at the interpolated point — as a
    /// rasteriser interpolates attributes — with a ray toward it for shading in its frame.
    pub fn trace(&self, dir_obs: DVec3, movers: &[Mover]) -> Option<SpacetimeHit> {
        let ray = Ray::new(self.origin, dir_obs.as_vec3a(), 0.0, f32::INFINITY);
        let hit = self.accel.closest_hit(ray)?;
        let uv = self.accel.barycentric(hit.slot, &ray);
        let (source, slot, [b0, b1, b2]) = self.corners[hit.slot as usize];
        let w = 1.0 - uv.x - uv.y;
        let bary = b0 * w + b1 * uv.x + b2 * uv.y;
        let [v0, v1, v2] = self.original[source as usize][slot as usize];
        let p = v0 * (1.0 - bary.x - bary.y) + v1 * bary.x + v2 * bary.y;
        if source == 0 {
            let to = p - self.origin;
            let t = to.length();
            let dir = if t > 0.0 { to / t } else { Vec3A::Z };
            return Some(SpacetimeHit {
                frame: Frame::Static,
                hit: Hit { slot, t },
                ray: Ray::new(self.origin, dir, 0.0, f32::INFINITY),
                mu: t as f64,
                doppler: 1.0,
                time: self.camera.t - t as f64,
                emission: None,
            });
        }
        // A moving surface: shaded in its rest frame, seen along the direction its light
        // really arrives from (the exact emission of that rest point).
        let mover = source - 1;
        let m = &movers[mover as usize];
        let (event, piece, dir, time) = emission(m, self.camera, p.as_dvec3());
        let pc = &m.line.pieces[piece];
        let (d_rest, doppler) = pc.boost.world_to_observer(WorldDir::new(dir)?);
        let back = 1.0 + m.radius;
        let origin = p.as_dvec3() - d_rest.get() * back;
        Some(SpacetimeHit {
            frame: Frame::Moving {
                mover,
                piece: piece as u32,
            },
            hit: Hit {
                slot,
                t: back as f32,
            },
            ray: Ray::new(
                origin.as_vec3a(),
                d_rest.get().as_vec3a(),
                0.0,
                f32::INFINITY,
            ),
            mu: self.camera.t - event.t,
            doppler,
            time,
            emission: Some(event),
        })
    }
}

/// The morphed triangles alone, seen with an unaberrated pinhole camera.
impl crate::render::TechniqueGeometry for MorphedWorld {
    fn trace(
        &self,
        dir_obs: DVec3,
        _dir_world: DVec3,
        movers: &[Mover],
        _exact_static: &dyn Fn(DVec3) -> Option<SpacetimeHit>,
    ) -> Option<SpacetimeHit> {
        MorphedWorld::trace(self, dir_obs, movers)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(max_edge: f64) -> usize {
        let t = [
            Corner {
                p: DVec3::ZERO,
                bary: glam::DVec2::ZERO,
            },
            Corner {
                p: DVec3::X * 4.0,
                bary: glam::DVec2::X,
            },
            Corner {
                p: DVec3::Y,
                bary: glam::DVec2::Y,
            },
        ];
        let mut n = 0;
        let mut longest: f64 = 0.0;
        tessellate(
            t,
            &|a: DVec3, b: DVec3| (a - b).length() > max_edge,
            0,
            &mut |p| {
                n += 1;
                for (a, b) in [(0, 1), (1, 2), (2, 0)] {
                    longest = longest.max((p[a].p - p[b].p).length());
                }
                // Barycentrics reproduce the corner positions.
                for c in p {
                    let q = DVec3::X * 4.0 * c.bary.x + DVec3::Y * c.bary.y;
                    assert!((q - c.p).length() < 1e-12);
                }
                true
            },
        );
        if max_edge < 4.2 {
            assert!(longest <= max_edge, "{longest} > {max_edge}");
        }
        n
    }

    #[test]
    fn tessellation_splits_long_edges_only() {
        assert_eq!(count(10.0), 1);
        // Only the 4-long edge (and the 4.12 one) exceed 3: split into pieces.
        assert!(count(3.0) > 1);
        assert!(count(0.5) > count(1.0));
    }
}
