//! The thesis's vertex-morph technique (thesis §7.4, eq. 2.3), emulated.
//!
//! Every vertex is moved, around the camera, to its aberrated direction at its original
//! distance: x′ = x_c + |x − x_c| · aberrate((x − x_c)/|x − x_c|). The morphed mesh is then
//! seen by an ordinary pinhole camera. Ray tracing the morphed triangles from the camera is
//! exactly what rasterising them with perspective-correct interpolation shows; so straight
//! edges stay straight between vertices although the true image of an edge is a curve (the
//! aberration is conformal, not projective: physics.md §5.4). Attributes are interpolated as a
//! rasteriser would: the point shaded is the one on the *original* triangle with the same
//! barycentric coordinates, lit and shadowed in the world as the ground truth is.
//!
//! Optional tessellation splits every edge longer than `max_edge` (world units) at its
//! midpoint, recursively; the decision depends on the edge alone, so neighbours agree and no
//! cracks open.

use crate::accel::{Accel, Hit};
use crate::geometry::World;
use crate::relativity::{Boost, WorldDir};
use crate::spacetime::{Frame, SpacetimeHit};
use glam::{DVec3, Vec3, Vec3A};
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

/// The most triangles tessellation may create (about 400 bytes each once built).
pub const MAX_TRIANGLES: usize = 20_000_000;

/// The static world's triangles morphed for one camera event and velocity, in a BVH.
pub struct MorphedWorld {
    accel: Accel,
    /// Per morphed input triangle: the original BVH slot and the barycentric coordinates
    /// (of v1, v2) of its three corners on the original triangle.
    corners: Vec<(u32, [glam::Vec2; 3])>,
    /// Original triangles in slot order: v0, v1, v2.
    original: Vec<[Vec3A; 3]>,
    origin: Vec3A,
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
    /// Morphs `world` for a camera at `camera` moving with `boost` (thesis eq. 2.3 per vertex,
    /// in its stable vector form), after tessellating to `max_edge` if given. Errors if the
    /// tessellation would exceed [`MAX_TRIANGLES`].
    pub fn new(
        world: &World,
        camera: DVec3,
        boost: Boost,
        max_edge: Option<EdgeLimit>,
    ) -> Result<Self, String> {
        let (_, tris) = world.accel.raw_parts();
        // RtTriangle keeps v0, e1 = v0 − v1 and e2 = v2 − v0.
        let original: Vec<[Vec3A; 3]> = tris
            .iter()
            .map(|t| [t.v0, t.v0 - t.e1, t.v0 + t.e2])
            .collect();
        let morph = |p: DVec3| -> Vec3A {
            let u = p - camera;
            let r = u.length();
            match WorldDir::new(u) {
                Some(d) if r > 0.0 => (camera + boost.world_to_observer(d).0.get() * r).as_vec3a(),
                _ => p.as_vec3a(),
            }
        };
        let mut morphed = Vec::with_capacity(original.len());
        let mut corners = Vec::with_capacity(original.len());
        let limit = |a: DVec3, b: DVec3| max_edge.is_some_and(|l| l.exceeded(a, b, camera));
        for (slot, tri) in original.iter().enumerate() {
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
                morphed.push(Triangle {
                    v0: a,
                    v1: b,
                    v2: c,
                });
                corners.push((slot as u32, piece.map(|k| k.bary.as_vec2())));
                true
            });
            if !ok {
                return Err(format!(
                    "tessellating to {max_edge:?} would make more than {MAX_TRIANGLES} triangles; use a larger edge length"
                ));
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
            origin: camera.as_vec3a(),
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
    /// morphed mesh, as a hit on the original triangle at the interpolated point, with a ray
    /// from the camera to it for shading.
    pub fn trace(&self, dir_obs: DVec3, time: f64) -> Option<SpacetimeHit> {
        let ray = Ray::new(self.origin, dir_obs.as_vec3a(), 0.0, f32::INFINITY);
        let hit = self.accel.closest_hit(ray)?;
        let uv = self.accel.barycentric(hit.slot, &ray);
        let (slot, [b0, b1, b2]) = self.corners[hit.slot as usize];
        // Barycentrics on the original triangle, interpolated as a rasteriser would.
        let w = 1.0 - uv.x - uv.y;
        let bary = b0 * w + b1 * uv.x + b2 * uv.y;
        let [v0, v1, v2] = self.original[slot as usize];
        let p = v0 * (1.0 - bary.x - bary.y) + v1 * bary.x + v2 * bary.y;
        let to = p - self.origin;
        let t = to.length();
        let dir = if t > 0.0 {
            to / t
        } else {
            Vec3A::from(Vec3::Z)
        };
        let ray = Ray::new(self.origin, dir, 0.0, f32::INFINITY);
        Some(SpacetimeHit {
            frame: Frame::Static,
            hit: Hit { slot, t },
            ray,
            mu: t as f64,
            doppler: 1.0,
            time: time - t as f64,
        })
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
