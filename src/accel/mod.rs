//! The acceleration structure: one obvhs CWBVH over every triangle of the static scene, in the
//! world frame, built once per scene (the builder runs on rayon's current pool).
//!
//! obvhs is f32 only; rays arrive here already aberrated (in f64) and narrowed. The triangles are
//! stored in BVH *slot* order (`bvh.primitive_indices`), so the traversal closure indexes them
//! directly and a hit's slot also indexes the per-triangle shading attributes (see
//! [`crate::world::geometry::World`]).
//!
//! Two traversals give the same hits: `avx2` (terrell's own walk of the tree, nearest child
//! first, eight triangles per test from `leaves`, chosen at run time where the processor has
//! AVX2) and obvhs' portable one (`*_portable`, everywhere else, and the benchmarks' baseline).
//! The wide one keeps a second copy of the triangles, packed per node (36 bytes a triangle),
//! and of the nodes, with their planes as floats (256 bytes a node).

#[cfg(target_arch = "x86_64")]
mod avx2;
mod leaves;
mod nodes;
mod pages;
mod sah;

use glam::{Vec2, Vec3A};
use obvhs::{
    BvhBuildParams,
    aabb::Aabb,
    bvh2::reinsertion::ReinsertionOptimizer,
    cwbvh::{CwBvh, builder::build_cwbvh_from_tris, bvh2_to_cwbvh::bvh2_to_cwbvh},
    ray::{INVALID_ID, Ray, RayHit},
    rt_triangle::RtTriangle,
    triangle::Triangle,
};
use std::time::Duration;

/// Whether the wide (AVX2) traversal can run here, and is not switched off with
/// `TERRELL_TRAVERSAL=portable` (to check that machines with and without AVX2 make the same
/// images: a cluster mixes processors).
fn wide_available() -> bool {
    if std::env::var_os("TERRELL_TRAVERSAL").is_some_and(|v| v == "portable") {
        return false;
    }
    #[cfg(target_arch = "x86_64")]
    {
        avx2::available()
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// `ray` with any −0 direction component made +0, for obvhs' traversal. obvhs gives −0 the
/// reciprocal −1/ε but orders a node's planes by `direction < 0` (false for −0), so such a ray
/// (an axis-aligned camera ray, say) would miss every box it should enter; +0 is the same
/// direction. (The wide traversal orders planes by the reciprocal's sign instead.)
#[inline(always)]
fn without_negative_zero(ray: Ray) -> Ray {
    let d = ray.direction;
    if d.x.to_bits() == (-0.0f32).to_bits()
        || d.y.to_bits() == (-0.0f32).to_bits()
        || d.z.to_bits() == (-0.0f32).to_bits()
    {
        // Adding +0 turns −0 into +0 and leaves every other value as it is.
        Ray::new(ray.origin, d + Vec3A::ZERO, ray.tmin, ray.tmax)
    } else {
        ray
    }
}

/// The levels of `bvh`: the longest path from the root to a leaf, in nodes (0 if empty).
fn levels(bvh: &CwBvh) -> usize {
    let mut deepest = 0;
    let mut pending = if bvh.nodes.is_empty() {
        vec![]
    } else {
        vec![(0usize, 1usize)]
    };
    while let Some((index, level)) = pending.pop() {
        deepest = deepest.max(level);
        let node = &bvh.nodes[index];
        // Inner children are stored consecutively from `child_base_idx`.
        let first = node.child_base_idx as usize;
        pending.extend((first..first + node.imask.count_ones() as usize).map(|c| (c, level + 1)));
    }
    deepest
}

/// A closest hit: the BVH slot of the triangle and the ray distance. Barycentric coordinates
/// are computed on demand ([`Accel::barycentric`]) so that rays that need none (depth-only
/// renders, shadow rays) do not pay for them. Of triangles hit at the same distance
/// (coincident copies, coplanar overlaps) the one in the highest slot is the hit, in both
/// traversals: each visits the tree in its own order, and the image must not depend on which
/// one the processor runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    pub slot: u32,
    pub t: f32,
}

/// The slot of "no hit yet" in a traversal's nearest hit (obvhs' `INVALID_ID`): no slot is
/// higher, so nothing ties with a ray's own far limit.
const NO_SLOT: u32 = INVALID_ID;

/// Whether an intersection at `t` with the triangle in `slot` replaces the nearest hit so far
/// (in `best_slot`, or [`NO_SLOT`]; `limit` is its distance, or the ray's far limit before
/// any hit): nearer, or as near and in a higher slot ([`Hit`]). Both traversals decide by it.
#[inline(always)]
fn replaces(t: f32, slot: u32, limit: f32, best_slot: u32) -> bool {
    t < limit || (t == limit && best_slot != NO_SLOT && slot > best_slot)
}

/// The static scene's BVH with its triangles in slot order.
pub struct Accel {
    bvh: CwBvh,
    triangles: Vec<RtTriangle>,
    /// The same triangles regrouped by node for the wide traversal (empty without it).
    leaves: leaves::Leaves,
    /// The nodes with their child boxes as floats for the wide traversal (empty without it).
    nodes: Vec<nodes::WideNode>,
    /// Levels of the tree (the root alone is one).
    levels: usize,
    /// Trace with terrell's own traversal (`accel::avx2`): the processor can run it.
    wide: bool,
}

/// The largest coordinate the BVH accepts, scene units. obvhs' surface-area heuristic works in
/// f32: a box much wider than 10¹⁹ has an infinite area, and its build then degenerates (a
/// fuzzed sphere of radius 10²² beside unit boxes made it index out of bounds; 10¹⁹ took 80×
/// longer to build). Areas times triangle counts must stay finite: 10¹⁵ leaves that margin for
/// 10⁷ triangles, and is 40 light-days in metres.
pub const MAX_COORDINATE: f32 = 1e15;

/// Refuses a point the BVH cannot hold: not finite, or beyond ±[`MAX_COORDINATE`].
pub fn check_coordinate(p: Vec3A) -> Result<(), String> {
    if p.is_finite() && p.abs().max_element() <= MAX_COORDINATE {
        return Ok(());
    }
    Err(format!(
        "a vertex is placed at {p}, beyond ±{MAX_COORDINATE:e} scene units (the largest \
         coordinate the BVH holds); use smaller sizes or scales"
    ))
}

/// Triangles up to which the build's reinsertion pass visits every node. Reinsertion over all
/// nodes instead of the preset's fifth traced the bunny's (69k triangles) camera rays 5 % and
/// its shadow rays 11 % faster, and the 888k-triangle rock's 4 % and 2–5 % (dev-2c, one
/// process, interleaved, docs/benchmarks-log.md *Building the tree*), but took the rock's build on two
/// cores from 1.2 s to 3.0–4.4 s: more than a still at 1080p gains. Above this size the
/// fraction falls as 1/n, so the pass costs about what it costs at this size (about 1 s on two
/// cores). (Measured on obvhs' PLOC tree; on terrell's binned-SAH tree the pass adds 1–2 % on
/// the million-triangle scene and the bunny and nothing on the rock, for 0.5–1 s of build.)
pub const REINSERTION_BUDGET: usize = 300_000;

/// The fraction of nodes the build's reinsertion pass visits for `triangles` triangles: 1 up
/// to [`REINSERTION_BUDGET`], then the budget's share, never below obvhs' `slow_build` 0.2.
pub fn reinsertion_ratio(triangles: usize) -> f32 {
    (REINSERTION_BUDGET as f32 / triangles.max(1) as f32).clamp(0.2, 1.0)
}

/// [`Build::Sah`]'s tree of `triangles`.
fn sah_cwbvh(triangles: &[Triangle]) -> CwBvh {
    let boxes: Vec<Aabb> = triangles.iter().map(|t| t.aabb()).collect();
    let mut bvh2 = sah::build(&boxes);
    ReinsertionOptimizer::default().run(&mut bvh2, reinsertion_ratio(triangles.len()), None);
    bvh2_to_cwbvh(&bvh2, 3, true, false)
}

/// Runs a build on a thread with a large stack, on a pool of as many threads as the caller's.
///
/// The stack is reserved, not committed, memory.
fn on_build_thread(build: impl Fn() -> CwBvh + Sync) -> CwBvh {
    const BUILD_STACK: usize = 1 << 30;
    // The builder's parallel parts keep using as many threads as the caller's pool has.
    let threads = rayon::current_num_threads();
    let bvh = std::thread::scope(|scope| {
        std::thread::Builder::new()
            .stack_size(BUILD_STACK)
            .spawn_scoped(scope, || {
                // `install` runs the build on the pool's workers, not on this thread:
                // they need the large stack too.
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .stack_size(BUILD_STACK);
                match pool.build() {
                    Ok(pool) => pool.install(&build),
                    Err(_) => build(),
                }
            })
            .ok()
            // A panic in the build is passed on as it is, never retried (a retry in place,
            // on a small stack, once turned one into a stack overflow).
            .map(|h| {
                h.join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            })
    });
    // Spawning can only fail if the system cannot create a thread; build in place then.
    bvh.unwrap_or_else(build)
}

/// How a tree is built. The image does not depend on it, only the speed (`terrell study`'s
/// BVH sweep compares them).
#[derive(Clone, Copy, Debug)]
pub enum Build {
    /// terrell's own ([`Accel::build`]): a binary tree by the binned surface-area heuristic
    /// (`sah`), obvhs' reinsertion pass over [`reinsertion_ratio`] of its nodes, and obvhs'
    /// collapse to the CWBVH (at most three triangles a leaf).
    Sah,
    /// obvhs' own builder (PLOC, then the same reinsertion and collapse) with these
    /// parameters, its spatial pre-splits always off (slots must be a permutation).
    Ploc(BvhBuildParams),
}

impl Accel {
    /// Builds the CWBVH the renderer uses ([`Build::Sah`]), every slot holding one distinct
    /// triangle (slot order is a permutation of the input).
    ///
    /// Against obvhs' PLOC builder (its `slow_build` preset with the same reinsertion budget,
    /// terrell's build until 2026-12-24) the binned-SAH tree traced camera rays 6.0 % (the
    /// million-triangle scene), 6.7 % (the bunny) and 11.8 % (the rock) faster and shadow
    /// rays 11.2 %, 7.4 % and 9.4 %, for up to 0.7 s more build on two cores (dev-2c, one
    /// process, interleaved, docs/benchmarks-log.md *Building the tree*).
    ///
    /// The reinsertion pass (Meister and Bittner's SAH optimiser) is given a fixed budget
    /// instead of a fixed fraction of the nodes: all of them up to [`REINSERTION_BUDGET`]
    /// triangles, then a fraction that keeps the work about constant, never below obvhs'
    /// `slow_build` 0.2 ([`reinsertion_ratio`]).
    pub fn build(triangles: &[Triangle]) -> Self {
        Self::build_by(triangles, Build::Sah)
    }

    /// Builds the CWBVH of `triangles` by `build`.
    ///
    /// obvhs converts its binary BVH to the 8-wide one recursively, one stack frame per level;
    /// degenerate input (many identical boxes) can make obvhs' PLOC tree as deep as it has
    /// leaves. The build therefore runs on a thread with a large stack ([`on_build_thread`]).
    pub fn build_by(triangles: &[Triangle], build: Build) -> Self {
        let bvh = on_build_thread(|| match build {
            Build::Sah => sah_cwbvh(triangles),
            Build::Ploc(params) => {
                let params = BvhBuildParams {
                    pre_split: false,
                    ..params
                };
                build_cwbvh_from_tris(triangles, params, &mut Duration::default())
            }
        });
        Self::from_cwbvh(bvh, triangles)
    }

    fn from_cwbvh(bvh: CwBvh, triangles: &[Triangle]) -> Self {
        let wide = wide_available();
        let nodes = if wide {
            nodes::wide_nodes(&bvh, triangles)
        } else {
            Vec::new()
        };
        let triangles: Vec<RtTriangle> = pages::huge_collect(
            bvh.primitive_indices
                .iter()
                .map(|&i| RtTriangle::from(&triangles[i as usize])),
        );
        let leaves = if wide {
            leaves::Leaves::new(&bvh, &triangles)
        } else {
            leaves::Leaves::empty()
        };
        Accel {
            levels: levels(&bvh),
            bvh,
            triangles,
            leaves,
            nodes,
            wide,
        }
    }

    /// The obvhs BVH and the triangles in slot order, for benchmarks that measure obvhs' own
    /// traversal rate on the same data.
    pub fn raw_parts(&self) -> (&CwBvh, &[RtTriangle]) {
        (&self.bvh, &self.triangles)
    }

    /// The triangles in slot order, as vertices again (for rebuilding or re-meshing).
    pub fn triangles(&self) -> Vec<Triangle> {
        // RtTriangle keeps v0, e1 = v0 − v1 and e2 = v2 − v0.
        self.triangles
            .iter()
            .map(|t| Triangle {
                v0: t.v0,
                v1: t.v0 - t.e1,
                v2: t.v0 + t.e2,
            })
            .collect()
    }

    /// Levels of the tree: the longest path from the root to a leaf, in nodes.
    pub fn levels(&self) -> usize {
        self.levels
    }

    /// For each BVH slot, the index of the input triangle it holds.
    pub fn slot_to_input(&self) -> &[u32] {
        &self.bvh.primitive_indices
    }

    /// The closest hit along `ray` within [tmin, tmax], if any.
    #[inline]
    pub fn closest_hit(&self, ray: Ray) -> Option<Hit> {
        self.closest_hit_where(ray, |_, _| true)
    }

    /// [`Self::closest_hit`] by obvhs' own (SSE2) traversal, on any processor.
    #[inline]
    pub fn closest_hit_portable(&self, ray: Ray) -> Option<Hit> {
        self.closest_hit_where_portable(ray, |_, _| true)
    }

    /// The closest hit along `ray` among the intersections `keep(slot, t)` accepts (the others
    /// are passed through, as if the triangle were absent at that point).
    #[inline(always)]
    pub fn closest_hit_where(&self, ray: Ray, keep: impl Fn(u32, f32) -> bool) -> Option<Hit> {
        #[cfg(target_arch = "x86_64")]
        if let Some(tree) = self.wide() {
            // SAFETY: `wide()` is `Some` only where `avx2::available()`.
            return unsafe { avx2::closest_hit(tree, ray, keep) };
        }
        self.closest_hit_where_portable(ray, keep)
    }

    /// [`Self::closest_hit_where`] by obvhs' own (SSE2) traversal, on any processor.
    #[inline]
    pub fn closest_hit_where_portable(
        &self,
        ray: Ray,
        keep: impl Fn(u32, f32) -> bool,
    ) -> Option<Hit> {
        let ray = without_negative_zero(ray);
        let intersect = self.filtered(keep);
        // obvhs' `ray_traverse`, with ties at one distance going to the higher slot
        // ([`Hit`]): whichever traversal runs, the same triangle is hit.
        let (bvh, mut nearest, mut traverse_ray) = (&self.bvh, RayHit::none(), ray);
        let mut state = bvh.new_traversal(ray.direction);
        let mut node;
        use glam::UVec2; // named by the macro
        obvhs::traverse!(
            bvh,
            node,
            state,
            node.intersect_ray(&traverse_ray, state.oct_inv4),
            {
                let slot = state.primitive_id;
                let t = intersect(&traverse_ray, slot as usize);
                if replaces(t, slot, traverse_ray.tmax, nearest.primitive_id) {
                    nearest.primitive_id = slot;
                    nearest.t = t;
                    traverse_ray.tmax = t;
                }
            }
        );
        (nearest.t < ray.tmax).then_some(Hit {
            slot: nearest.primitive_id,
            t: nearest.t,
        })
    }

    /// Whether anything blocks `ray` within [tmin, tmax] (any hit; used for shadow rays).
    #[inline]
    pub fn occluded(&self, ray: Ray) -> bool {
        self.occluded_where(ray, |_, _| true)
    }

    /// [`Self::occluded`] by obvhs' own (SSE2) traversal, on any processor.
    #[inline]
    pub fn occluded_portable(&self, ray: Ray) -> bool {
        self.occluded_where_portable(ray, |_, _| true)
    }

    /// Whether an intersection that `keep` accepts blocks `ray`.
    #[inline(always)]
    pub fn occluded_where(&self, ray: Ray, keep: impl Fn(u32, f32) -> bool) -> bool {
        #[cfg(target_arch = "x86_64")]
        if let Some(tree) = self.wide() {
            // SAFETY: `wide()` is `Some` only where `avx2::available()`.
            return unsafe { avx2::occluded(tree, ray, keep) };
        }
        self.occluded_where_portable(ray, keep)
    }

    /// [`Self::occluded_where`] by obvhs' own (SSE2) traversal, on any processor.
    #[inline]
    pub fn occluded_where_portable(&self, ray: Ray, keep: impl Fn(u32, f32) -> bool) -> bool {
        // obvhs returns true for a *miss*.
        !self
            .bvh
            .ray_traverse_miss(without_negative_zero(ray), self.filtered(keep))
    }

    /// The tree as the wide traversal reads it, where the processor can run that.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    fn wide(&self) -> Option<avx2::Tree<'_>> {
        self.wide.then_some(avx2::Tree {
            nodes: &self.nodes,
            leaves: &self.leaves,
            stack_len: avx2::stack_len(self.levels),
        })
    }

    /// The traversal's triangle test with the intersections `keep` rejects turned into misses.
    #[inline]
    fn filtered(&self, keep: impl Fn(u32, f32) -> bool) -> impl Fn(&Ray, usize) -> f32 {
        let triangles = &self.triangles[..];
        move |r: &Ray, slot: usize| {
            let t = triangles[slot].intersect(r);
            if t < f32::INFINITY && !keep(slot as u32, t) {
                f32::INFINITY
            } else {
                t
            }
        }
    }

    /// The barycentric coordinates (u, v) of `ray`'s hit on the triangle in `slot`, such that
    /// p = (1−u−v)·v0 + u·v1 + v·v2.
    #[inline]
    pub fn barycentric(&self, slot: u32, ray: &Ray) -> Vec2 {
        self.triangles[slot as usize].compute_barycentric(ray)
    }

    /// The geometric (unnormalised) normal e1 × e2 of the triangle in `slot`, oriented like
    /// the input winding v0 → v1 → v2.
    #[inline]
    pub fn geometric_normal(&self, slot: u32) -> Vec3A {
        let t = &self.triangles[slot as usize];
        // RtTriangle stores e1 = v0 − v1 and e2 = v2 − v0, so (v1−v0)×(v2−v0) = −e1 × e2.
        -t.e1.cross(t.e2)
    }

    /// Number of triangles.
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// True for a scene without triangles.
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every node up to the budget; above it a work of about budget × 1 (fraction × size),
    /// continuous at the budget; never below the preset's fifth, nor above the whole tree.
    #[test]
    fn the_reinsertion_budget_bounds_the_work() {
        assert_eq!(reinsertion_ratio(0), 1.0);
        assert_eq!(reinsertion_ratio(69_453), 1.0);
        assert_eq!(reinsertion_ratio(REINSERTION_BUDGET), 1.0);
        for n in [400_000, 887_679, 1_051_330, 1_500_000] {
            let work = reinsertion_ratio(n) as f64 * n as f64;
            assert!(
                (work / REINSERTION_BUDGET as f64 - 1.0).abs() < 1e-6,
                "{n}: {work}"
            );
        }
        assert_eq!(reinsertion_ratio(10_000_000), 0.2);
    }
}
