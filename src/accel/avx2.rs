//! terrell's own traversal of obvhs' CWBVH for processors with AVX2 (chosen at run time).
//!
//! The tree, its node format and its build are obvhs'; what changes is how a ray walks it:
//! - a node's eight children are tested in one 8-lane pass, against their exact boxes stored
//!   as float planes (`super::nodes`, in place of obvhs' byte-quantised ones), so a plane
//!   costs a load, a subtraction and a multiplication (on the bunny 13 % fewer instructions
//!   per camera ray than widening the bytes in every test);
//! - the walk is compiled once per ray octant, so the plane a ray meets first on each axis is
//!   read at a fixed offset and a node costs no min and max to order them (on the bunny 11 %
//!   fewer instructions, 3–10 % less time on the three benchmark meshes);
//! - closest-hit rays take the children nearest first: the nearest is visited next, the others
//!   wait on a stack sorted by entry distance and are dropped once a nearer hit is found, where
//!   obvhs' loop takes them in a fixed order per ray octant (`traverse`);
//! - a node's leaf triangles are tested eight per pass from rows packed per node
//!   (`super::leaves`), operation for operation obvhs' Möller–Trumbore test, so the distances
//!   are bit-identical and the hits are the same (`tests/traversal.rs`);
//! - shadow rays take the farthest child first (`visited_before`), stop at the first accepted
//!   hit and skip the distance checks closest hits need;
//! - the stack lives in the function's frame, uninitialised (the heap only for degenerate
//!   trees deeper than 35 levels), and the next nodes' cache lines are prefetched.
//!
//! On the 1.05M-triangle benchmark scene this traces camera rays about 2.6× and shadow rays
//! about 2.4× as fast as obvhs' own traversal (before the exact boxes), and at about Embree's
//! rate (docs/benchmarks-log.md, *The Embree anchor*).

use super::leaves::{E1, E2, Leaves, NG, NodeRows, V0};
use super::nodes::{WideNode, min_plane};
use super::{Hit, NO_SLOT, replaces};
use obvhs::ray::Ray;
use std::arch::x86_64::*;
use std::mem::MaybeUninit;

/// Whether this processor can run the AVX2 traversal (detected once; std caches it).
#[inline]
pub fn available() -> bool {
    is_x86_feature_detected!("avx2")
        && is_x86_feature_detected!("fma")
        && is_x86_feature_detected!("popcnt")
        && is_x86_feature_detected!("bmi1")
        && is_x86_feature_detected!("bmi2")
        && is_x86_feature_detected!("lzcnt")
}

/// The slab test of the ray against a node's eight children, eight lanes at a time, with the
/// ray's far limit `tmax`: t = (plane − origin) · (1/direction) per plane, from the planes as
/// floats ([`WideNode`]). Returns the local indices (bits) of the triangles in the leaf children
/// the ray enters, the lanes of all children it enters, and each lane's entry distance.
#[inline]
#[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
fn intersect_node<const OCTANT: usize>(
    node: &WideNode,
    ray: &Lanes,
    tmax: f32,
) -> (u32, u32, __m256) {
    // SAFETY: a plane is eight f32 in a 64-byte aligned node (32-byte aligned rows).
    let plane = |k: usize| unsafe { _mm256_load_ps(node.planes[k].as_ptr()) };
    let mut near = _mm256_set1_ps(1e-4); // obvhs' EPSILON as the near bound
    let mut far = _mm256_set1_ps(tmax * FAR_SLACK);
    for a in 0..3 {
        let (o, inv, inv_far) = (ray.origin[a], ray.inv_direction[a], ray.inv_far[a]);
        // The ray's octant says which of an axis's two planes it meets first: the minimum
        // where the reciprocal direction is positive, the maximum where it is negative.
        // Subtraction and multiplication round monotonically, so the distance to that plane is
        // the smaller of the two bit for bit. An empty slot's planes (+∞ minimum, −∞
        // maximum) put +∞ first and −∞ last on every axis, so no ray enters it.
        let first = min_plane(a) + (OCTANT >> a & 1);
        let t_near = _mm256_mul_ps(_mm256_sub_ps(plane(first), o), inv);
        let t_far = _mm256_mul_ps(_mm256_sub_ps(plane(first ^ 1), o), inv_far);
        near = _mm256_max_ps(near, t_near);
        far = _mm256_min_ps(far, t_far);
    }
    let tmin = near;
    let hit = _mm256_cmp_ps::<_CMP_LE_OQ>(tmin, far);
    let hit_lanes = _mm256_movemask_ps(hit) as u32;
    if hit_lanes & !node.imask == 0 {
        return (0, hit_lanes, tmin);
    }
    // A leaf child's meta byte holds its first triangle's offset (low five bits) and its
    // triangle count in unary (high three): each hit leaf contributes count bits at offset.
    let meta = _mm256_cvtepu8_epi32(_mm_cvtsi64_si128(u64::from_le_bytes(node.child_meta) as i64));
    let leaf = _mm256_andnot_si256(
        // Lanes of inner children: imask bit i → all ones in lane i.
        _mm256_cmpeq_epi32(
            _mm256_and_si256(
                _mm256_set1_epi32(node.imask as i32),
                _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128),
            ),
            _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128),
        ),
        _mm256_castps_si256(hit),
    );
    let bits = _mm256_and_si256(
        _mm256_sllv_epi32(
            _mm256_srli_epi32::<5>(meta),
            _mm256_and_si256(meta, _mm256_set1_epi32(31)),
        ),
        leaf,
    );
    let four = _mm_or_si128(
        _mm256_castsi256_si128(bits),
        _mm256_extracti128_si256::<1>(bits),
    );
    let two = _mm_or_si128(four, _mm_unpackhi_epi64(four, four));
    let one = _mm_or_si128(two, _mm_shuffle_epi32::<0b01>(two));
    (_mm_cvtsi128_si32(one) as u32, hit_lanes, tmin)
}

/// What the wide traversal reads: obvhs' nodes, the leaves packed per node, and how deep a
/// stack the tree can need.
#[derive(Clone, Copy)]
pub struct Tree<'a> {
    pub nodes: &'a [WideNode],
    pub leaves: &'a Leaves,
    pub stack_len: usize,
}

/// The boxes are exact (`super::nodes`), so the rounding of t must not lose a ray that
/// touches one: the far distances are taken × (1 + 2γ₃), which keeps the slab test
/// conservative (Ize 2013, "Robust BVH Ray Traversal"; γ₃ = 3u/(1 − 3u), u = 2⁻²⁴; 4ε = 8u
/// covers it and the rounding of the product). The factor is folded into the reciprocal
/// direction of the far planes ([`Lanes::inv_far`]) and into the ray's far limit, so a node
/// test costs no multiplication for it (the same hits, 1.5–2.8 % faster with the two cuts
/// beside it, docs/benchmarks-log.md).
const FAR_SLACK: f32 = 1.0 + 4.0 * f32::EPSILON;

/// The ray broadcast to eight lanes, for the node and triangle tests.
struct Lanes {
    origin: [__m256; 3],
    direction: [__m256; 3],
    inv_direction: [__m256; 3],
    /// The reciprocal direction × [`FAR_SLACK`], for the distances to the far planes.
    inv_far: [__m256; 3],
    tmin: __m256,
    /// Bit a set: the reciprocal direction's component a is negative (the ray's octant).
    octant: usize,
}

impl Lanes {
    #[inline]
    #[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
    fn new(ray: &Ray) -> Self {
        let (o, d, inv) = (ray.origin, ray.direction, ray.inv_direction);
        Lanes {
            origin: [o.x, o.y, o.z].map(|c| _mm256_set1_ps(c)),
            direction: [d.x, d.y, d.z].map(|c| _mm256_set1_ps(c)),
            inv_direction: [inv.x, inv.y, inv.z].map(|c| _mm256_set1_ps(c)),
            inv_far: [inv.x, inv.y, inv.z].map(|c| _mm256_set1_ps(c * FAR_SLACK)),
            tmin: _mm256_set1_ps(ray.tmin),
            octant: (0..3)
                .map(|a| (inv[a].is_sign_negative() as usize) << a)
                .sum(),
        }
    }
}

/// obvhs' Möller–Trumbore test (`RtTriangle::intersect`) on eight triangles of a node (local
/// indices `8b .. 8b + 8`; lanes past the node's last triangle hold other data and must be
/// masked by the caller),
/// operation for operation (products and sums in the same order, no fused multiply-add), so each
/// lane's distance is bit-identical to the scalar test's. Returns the distances and the mask of
/// lanes that hit within [tmin, tmax).
#[inline]
#[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
fn intersect_block(rows: &NodeRows, b: u32, ray: &Lanes, tmax: f32) -> (__m256, u32) {
    let start = 8 * b as usize;
    // Callers test only blocks holding a triangle, so 8b < count, and `rows.data` runs eight
    // floats past its last row: every eight-float read below stays inside it.
    assert!(start < rows.count);
    let row = |r: usize| {
        let at = r * rows.count + start;
        debug_assert!(at + 8 <= rows.data.len());
        // SAFETY: as argued above; an unaligned load.
        unsafe { _mm256_loadu_ps(rows.data.as_ptr().add(at)) }
    };
    let (mul, add, sub) = (_mm256_mul_ps, _mm256_add_ps, _mm256_sub_ps);
    // (a·b) = (a.x b.x + a.y b.y) + a.z b.z, as glam's dot3.
    let dot = |a: [__m256; 3], b: [__m256; 3]| {
        add(add(mul(a[0], b[0]), mul(a[1], b[1])), mul(a[2], b[2]))
    };
    let vec = |r: usize| [row(r), row(r + 1), row(r + 2)];
    let (o, d) = (ray.origin, ray.direction);
    let v0 = vec(V0);
    let c = [sub(v0[0], o[0]), sub(v0[1], o[1]), sub(v0[2], o[2])];
    // r = d × c
    let r = [
        sub(mul(d[1], c[2]), mul(d[2], c[1])),
        sub(mul(d[2], c[0]), mul(d[0], c[2])),
        sub(mul(d[0], c[1]), mul(d[1], c[0])),
    ];
    let (e1, e2, ng) = (vec(E1), vec(E2), vec(NG));
    let inv_det = _mm256_div_ps(_mm256_set1_ps(1.0), dot(ng, d));
    let u = mul(dot(r, e2), inv_det);
    let v = mul(dot(r, e1), inv_det);
    let w = sub(sub(_mm256_set1_ps(1.0), u), v);
    // Inside: no sign bit among u, v, w (so −0 counts as outside, as in obvhs).
    let outside = _mm256_movemask_ps(_mm256_or_ps(_mm256_or_ps(u, v), w)) as u32;
    let t = mul(dot(ng, c), inv_det);
    let ok = _mm256_and_ps(
        _mm256_cmp_ps::<_CMP_NEQ_UQ>(inv_det, _mm256_setzero_ps()),
        _mm256_and_ps(
            _mm256_cmp_ps::<_CMP_GE_OQ>(t, ray.tmin),
            _mm256_cmp_ps::<_CMP_LT_OQ>(t, _mm256_set1_ps(tmax)),
        ),
    );
    (t, _mm256_movemask_ps(ok) as u32 & !outside)
}

/// The distances and the mask of hits in block `b` (local indices `8b .. 8b + 8`) of a node's
/// triangles, among the lanes whose bits are set in `primitives`.
#[inline]
#[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
fn block_hits(rows: &NodeRows, primitives: u32, b: u32, ray: &Lanes, tmax: f32) -> ([f32; 8], u32) {
    let lanes = (primitives >> (8 * b)) & 0xff;
    let mut ts = [0f32; 8];
    if lanes == 0 {
        return (ts, 0);
    }
    let (t, hits) = intersect_block(rows, b, ray, tmax);
    let hits = hits & lanes;
    if hits != 0 {
        // SAFETY: `ts` holds eight f32.
        unsafe { _mm256_storeu_ps(ts.as_mut_ptr(), t) };
    }
    (ts, hits)
}

/// The nearest accepted hit so far: its distance (the ray's current far limit) and slot
/// ([`NO_SLOT`] before the first).
struct Nearest {
    t: f32,
    slot: u32,
}

/// The smallest f32 above `t` (`t` itself if infinite or NaN): `x < above(t)` is `x ≤ t`.
#[inline(always)]
fn above(t: f32) -> f32 {
    let bits = t.to_bits();
    if !t.is_finite() {
        t
    } else if t == 0.0 {
        f32::from_bits(1) // from either zero, the smallest subnormal
    } else if t > 0.0 {
        f32::from_bits(bits + 1)
    } else {
        f32::from_bits(bits - 1)
    }
}

/// Tests the triangles whose bits (local indices) are set in `primitives` against the ray; the
/// closest one nearer than `nearest` that `keep(slot, t)` accepts becomes `nearest`. Of hits at
/// one distance the higher slot wins, here as in the portable traversal (`super::Hit`), so
/// hits at `nearest`'s own distance are tested too.
#[inline]
#[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
fn closest_in_node(
    leaves: &Leaves,
    node: usize,
    base: u32,
    primitives: u32,
    ray: &Lanes,
    nearest: &mut Nearest,
    keep: &impl Fn(u32, f32) -> bool,
) {
    let limit = above(nearest.t);
    let rows = leaves.node(node);
    for b in (0..3u32).rev() {
        let (ts, mut hits) = block_hits(&rows, primitives, b, ray, limit);
        while hits != 0 {
            let lane = 31 - hits.leading_zeros();
            hits &= !(1 << lane);
            let (t, hit_slot) = (ts[lane as usize], base + 8 * b + lane);
            if replaces(t, hit_slot, nearest.t, nearest.slot) && keep(hit_slot, t) {
                *nearest = Nearest { t, slot: hit_slot };
            }
        }
    }
}

/// Whether any triangle whose bit is set in `primitives` blocks the ray before `tmax` with an
/// intersection `keep(slot, t)` accepts.
#[inline]
#[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
fn any_in_node(
    leaves: &Leaves,
    node: usize,
    base: u32,
    primitives: u32,
    ray: &Lanes,
    tmax: f32,
    keep: &impl Fn(u32, f32) -> bool,
) -> bool {
    let rows = leaves.node(node);
    (0..3u32).any(|b| {
        let (ts, mut hits) = block_hits(&rows, primitives, b, ray, tmax);
        while hits != 0 {
            let lane = hits.trailing_zeros();
            hits &= hits - 1;
            if keep(base + 8 * b + lane, ts[lane as usize]) {
                return true;
            }
        }
        false
    })
}

/// Entries of the traversal stack kept in the function's frame. Each level of the tree pushes
/// at most seven, so trees of up to 35 levels (any sensible scene) never need more; deeper ones
/// (degenerate input: thousands of identical boxes) get a heap stack of [`stack_len`] entries.
const STACK: usize = 256;

/// The stack a tree of `levels` levels can need: seven entries per level.
pub fn stack_len(levels: usize) -> usize {
    7 * (levels + 1)
}

/// Asks for the cache lines of `items[index]` ahead of use (a hint; nothing if out of range).
#[inline(always)]
fn prefetch<T>(items: &[T], index: usize) {
    if let Some(item) = items.get(index) {
        let p = item as *const T as *const i8;
        // SAFETY: prefetching has no effect on memory; `p` points into `items`.
        // Every cache line of the item (a node spans four).
        for offset in (0..std::mem::size_of::<T>()).step_by(64) {
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(offset)) };
        }
    }
}

/// A node waiting on the stack with the distance at which the ray enters its box.
#[derive(Clone, Copy)]
struct Pending {
    node: u32,
    t: f32,
}

/// Whether a child the ray enters at distance `a` is visited before one it enters at `b`.
/// Closest hits go nearest first: a near hit lets the traversal drop everything behind it. Any
/// hit goes farthest first: a shadow ray leaves a surface, so the boxes it enters first are
/// those around its own origin, whose triangles rarely block it, while a blocker is usually
/// farther along (on the million-triangle benchmark +18 % shadow rays against lane order;
/// nearest first was 5–10 % slower than lane order).
#[inline(always)]
fn visited_before<const CLOSEST: bool>(a: f32, b: f32) -> bool {
    if CLOSEST { a < b } else { a > b }
}

/// Visits the BVH for `ray`. A node's leaf triangles are handed to `leaves_hit(node index,
/// node, primitive bits, tmax)` as soon as the node is (before its children); it may shorten
/// `tmax`, and returns true to stop. The children the ray enters are taken in the order of
/// [`visited_before`]: the first is visited next, the others wait on a stack sorted the same
/// way. For a closest hit (`CLOSEST`) children entered beyond the current `tmax` are skipped,
/// on the stack too, once a nearer hit is found; an any-hit ray stops at its first hit, so its
/// `tmax` never shortens and needs no such checks.
#[inline]
#[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
fn traverse<const CLOSEST: bool>(
    tree: Tree,
    ray: &Lanes,
    tmax: &mut f32,
    leaves_hit: impl FnMut(usize, &WideNode, u32, &mut f32) -> bool,
) {
    // Uninitialised: only entries below the stack's depth are ever read (zeroing 2 KiB per
    // ray showed in the profile). `walk` has one call site, so it is inlined into the ray's
    // function: called through a closure for each of the frame's and the heap's stacks, it
    // was not, and the call cost 74 of 556 instructions per bunny shadow ray (docs/benchmarks-log.md).
    // An empty Vec does not allocate.
    let mut frame = [const { MaybeUninit::<Pending>::uninit() }; STACK];
    let mut heap = Vec::new();
    let stack = if tree.stack_len <= STACK {
        &mut frame[..]
    } else {
        heap.reserve_exact(tree.stack_len);
        &mut heap.spare_capacity_mut()[..tree.stack_len]
    };
    let (nodes, leaves) = (tree.nodes, tree.leaves);
    // One loop per ray octant, so that a node's planes are read at fixed offsets.
    match ray.octant {
        0 => walk::<CLOSEST, 0>(nodes, leaves, ray, tmax, stack, leaves_hit),
        1 => walk::<CLOSEST, 1>(nodes, leaves, ray, tmax, stack, leaves_hit),
        2 => walk::<CLOSEST, 2>(nodes, leaves, ray, tmax, stack, leaves_hit),
        3 => walk::<CLOSEST, 3>(nodes, leaves, ray, tmax, stack, leaves_hit),
        4 => walk::<CLOSEST, 4>(nodes, leaves, ray, tmax, stack, leaves_hit),
        5 => walk::<CLOSEST, 5>(nodes, leaves, ray, tmax, stack, leaves_hit),
        6 => walk::<CLOSEST, 6>(nodes, leaves, ray, tmax, stack, leaves_hit),
        _ => walk::<CLOSEST, 7>(nodes, leaves, ray, tmax, stack, leaves_hit),
    }
}

/// [`traverse`] with its stack.
#[inline]
#[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
fn walk<const CLOSEST: bool, const OCTANT: usize>(
    nodes: &[WideNode],
    leaves: &Leaves,
    ray: &Lanes,
    tmax: &mut f32,
    stack: &mut [MaybeUninit<Pending>],
    mut leaves_hit: impl FnMut(usize, &WideNode, u32, &mut f32) -> bool,
) {
    if nodes.is_empty() {
        return;
    }
    let read = |stack: &[MaybeUninit<Pending>], k: usize| {
        // SAFETY: callers read only below `depth`, and every entry below it was written.
        unsafe { stack[k].assume_init() }
    };
    let mut depth = 0usize;
    let mut current = 0u32;
    loop {
        let node = &nodes[current as usize];
        let (primitives, hit_lanes, t_enter) = intersect_node::<OCTANT>(node, ray, *tmax);
        if primitives != 0 && leaves_hit(current as usize, node, primitives, tmax) {
            return;
        }
        let mut inner = hit_lanes & node.imask;
        if CLOSEST && primitives != 0 {
            // Only inner children entered before tmax, which the leaves may have shortened
            // (the node test itself held them to the tmax before).
            let nearer = _mm256_cmp_ps::<_CMP_LE_OQ>(t_enter, _mm256_set1_ps(*tmax));
            inner &= _mm256_movemask_ps(nearer) as u32;
        }
        // Inner children are stored consecutively in lane order.
        let child = |i: u32| node.child_base_idx + (node.imask & ((1 << i) - 1)).count_ones();
        if inner != 0 && inner & (inner - 1) == 0 {
            // One child: descend without touching the stack (the common case near the leaves).
            current = child(inner.trailing_zeros());
            leaves.prefetch(current as usize);
            continue;
        }
        if inner != 0 {
            let mut ts = [0f32; 8];
            // SAFETY: `ts` holds eight f32.
            unsafe { _mm256_storeu_ps(ts.as_mut_ptr(), t_enter) };
            let bottom = depth;
            let first = inner.trailing_zeros();
            inner &= inner - 1;
            let mut next = Pending {
                node: child(first),
                t: ts[first as usize],
            };
            while inner != 0 {
                let i = inner.trailing_zeros();
                inner &= inner - 1;
                let mut entry = Pending {
                    node: child(i),
                    t: ts[i as usize],
                };
                if visited_before::<CLOSEST>(entry.t, next.t) {
                    std::mem::swap(&mut entry, &mut next);
                }
                // Insert below the entries this node pushed that go first (the first on top).
                let mut k = depth;
                while k > bottom && visited_before::<CLOSEST>(read(stack, k - 1).t, entry.t) {
                    stack[k] = stack[k - 1];
                    k -= 1;
                }
                stack[k] = MaybeUninit::new(entry);
                depth += 1;
                // It will be needed after the nearer subtree: ask for it now.
                prefetch(nodes, entry.node as usize);
                leaves.prefetch(entry.node as usize);
            }
            current = next.node;
            leaves.prefetch(current as usize);
            continue;
        }
        // Nothing to descend into: the nearest waiting node the ray still reaches in time.
        loop {
            if depth == 0 {
                return;
            }
            depth -= 1;
            let pending = read(stack, depth);
            if !CLOSEST || pending.t <= *tmax {
                current = pending.node;
                break;
            }
        }
    }
}

/// The closest hit along `ray` among the intersections `keep(slot, t)` accepts (the triangle
/// and distance obvhs' `ray_traverse` finds with the same filter, up to the order in which two
/// hits at exactly the same distance are met).
///
/// # Safety
/// The processor must have what [`available`] checks (AVX2, FMA and the bit-manipulation sets).
#[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
pub unsafe fn closest_hit(tree: Tree, ray: Ray, keep: impl Fn(u32, f32) -> bool) -> Option<Hit> {
    let lanes = Lanes::new(&ray);
    let mut slot = NO_SLOT;
    let mut tmax = ray.tmax;
    traverse::<true>(tree, &lanes, &mut tmax, |index, node, primitives, tmax| {
        let mut nearest = Nearest { t: *tmax, slot };
        let base = node.primitive_base_idx;
        closest_in_node(
            tree.leaves,
            index,
            base,
            primitives,
            &lanes,
            &mut nearest,
            &keep,
        );
        (*tmax, slot) = (nearest.t, nearest.slot);
        false
    });
    (tmax < ray.tmax).then_some(Hit { slot, t: tmax })
}

/// Whether an intersection that `keep(slot, t)` accepts blocks `ray` (any hit), as obvhs'
/// `ray_traverse_miss` decides it with the same filter.
///
/// # Safety
/// As for [`closest_hit`].
#[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
pub unsafe fn occluded(tree: Tree, ray: Ray, keep: impl Fn(u32, f32) -> bool) -> bool {
    let lanes = Lanes::new(&ray);
    let mut blocked = false;
    let mut tmax = ray.tmax;
    traverse::<false>(tree, &lanes, &mut tmax, |index, node, primitives, tmax| {
        let base = node.primitive_base_idx;
        blocked = any_in_node(tree.leaves, index, base, primitives, &lanes, *tmax, &keep);
        blocked
    });
    blocked
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3A;

    /// [`intersect_node`] for the ray's octant, with no far limit.
    #[target_feature(enable = "avx2,fma,popcnt,bmi1,bmi2,lzcnt")]
    fn node_test(node: &WideNode, ray: &Lanes) -> (u32, u32, __m256) {
        let tmax = f32::INFINITY;
        match ray.octant {
            0 => intersect_node::<0>(node, ray, tmax),
            1 => intersect_node::<1>(node, ray, tmax),
            2 => intersect_node::<2>(node, ray, tmax),
            3 => intersect_node::<3>(node, ray, tmax),
            4 => intersect_node::<4>(node, ray, tmax),
            5 => intersect_node::<5>(node, ray, tmax),
            6 => intersect_node::<6>(node, ray, tmax),
            _ => intersect_node::<7>(node, ray, tmax),
        }
    }

    /// Rays aimed at points on a box's edges (two coordinates on its planes) from near and far,
    /// in every direction: every one that enters the box, by the slab test in f64 on the
    /// ray's own f32 origin and direction, must enter it in the f32 test too, though the box
    /// is exact and t is rounded (without the 1 + 2γ₃ factor, 1,353 of them were lost).
    #[test]
    fn rays_at_an_exact_box_edge_enter_it() {
        if !available() {
            return;
        }
        let f = |k: u64, a: f64| ((k as f64 * a).fract() * 2.0 - 1.0) as f32;
        let (mut missed, mut entering) = (0, 0);
        for k in 0..200_000u64 {
            let lo = Vec3A::new(f(k, 0.618_034), f(k, 0.414_214), f(k, 0.732_051)) * 50.0;
            let size = Vec3A::new(f(k, 0.302_776), f(k, 0.236_068), f(k, 0.645_751)).abs()
                * 20.0
                * (k % 3) as f32;
            let hi = lo + size;
            // A point on the edge along axis `free`, the others at a min or a max plane.
            let free = (k % 3) as usize;
            let mut target = Vec3A::ZERO;
            for a in 0..3 {
                target[a] = if a == free {
                    lo[a] + (hi[a] - lo[a]) * (0.5 + 0.5 * f(k, 0.169_03))
                } else if (k >> (a + 2)) & 1 == 0 {
                    lo[a]
                } else {
                    hi[a]
                };
            }
            let reach = 10f32.powf(3.0 * (0.5 + 0.5 * f(k, 0.887_1)));
            let dir = Vec3A::new(f(k, 0.123_457), f(k, 0.771_2), f(k, 0.5551)).normalize();
            let origin = target - dir * reach;
            let ray = Ray::new(origin, dir, 0.0, f32::INFINITY);
            let mut planes = [[f32::INFINITY; 8]; 6];
            for p in planes.iter_mut().skip(1).step_by(2) {
                *p = [f32::NEG_INFINITY; 8];
            }
            for a in 0..3 {
                planes[min_plane(a)][0] = lo[a];
                planes[min_plane(a) + 1][0] = hi[a];
            }
            let node = WideNode {
                planes,
                child_base_idx: 0,
                primitive_base_idx: 0,
                imask: 1,
                child_meta: [0b0010_0000, 0, 0, 0, 0, 0, 0, 0],
            };
            // SAFETY: `available` checked the processor.
            let (_, lanes, _) = unsafe { node_test(&node, &Lanes::new(&ray)) };
            assert_eq!(lanes & !1, 0, "an empty slot is never entered");
            let (mut near, mut far) = (1e-4f64, f64::INFINITY);
            for a in 0..3 {
                let (o, d) = (origin[a] as f64, dir[a] as f64);
                let (t0, t1) = ((lo[a] as f64 - o) / d, (hi[a] as f64 - o) / d);
                near = near.max(t0.min(t1));
                far = far.min(t0.max(t1));
            }
            if near <= far {
                entering += 1;
                missed += (lanes & 1 == 0) as u32;
            }
        }
        assert!(entering > 50_000, "{entering} rays enter");
        assert_eq!(missed, 0, "rays that enter the box (f64) and miss it (f32)");
    }
}
