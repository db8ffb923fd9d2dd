//! A top-down binary BVH by the binned surface-area heuristic (Wald 2007, "On fast
//! Construction of SAH-based Bounding Volume Hierarchies"), as obvhs' `Bvh2`, for obvhs to
//! collapse into its CWBVH.
//!
//! Each node's triangles are split where the heuristic's cost A_L·N_L + A_R·N_R is least
//! among the boundaries of [`BINS`] equal bins of the centroids' extent on each axis
//! ([`FINE_BINS`] from [`FINE`] triangles, all boundaries up to [`SWEEP`]: on the three
//! benchmark meshes that traced 0.3–2.9 % faster than 64 bins everywhere); a node whose
//! centroids all fall in one bin is halved by count. The tree goes down to one triangle
//! per leaf: obvhs' collapse chooses the CWBVH's leaves (up to three triangles) by its own
//! cost. Subtrees above [`PARALLEL`] triangles are built on rayon's pool; the tree does not
//! depend on the thread count (every split is a pure function of its triangles' boxes).

use glam::Vec3A;
use obvhs::aabb::Aabb;
use obvhs::bvh2::{Bvh2, node::Bvh2Node};

/// Bins per axis of a split's search.
const BINS: usize = 64;
/// Triangles from which a split's search has [`FINE_BINS`] bins per axis.
const FINE: usize = 4096;
const FINE_BINS: usize = 256;
/// Triangles up to which a split is searched among all boundaries (the exact heuristic).
const SWEEP: usize = 16;
/// Triangles above which a node's two subtrees are built in parallel.
const PARALLEL: usize = 1 << 14;

/// One triangle's box and its centroid (the box's centre).
#[derive(Clone, Copy)]
struct Item {
    bounds: Aabb,
    centroid: Vec3A,
}

/// The binary BVH of the boxes `boxes` (one per triangle, in input order): one triangle per
/// leaf, `primitive_indices` mapping leaves' slots to input indices, the root at node 0 and
/// an inner node's children at `first_index` and `first_index + 1`.
pub fn build(boxes: &[Aabb]) -> Bvh2 {
    let mut bvh = Bvh2::default();
    if boxes.is_empty() {
        return bvh;
    }
    let items: Vec<Item> = boxes
        .iter()
        .map(|b| Item {
            bounds: *b,
            centroid: (b.min + b.max) * 0.5,
        })
        .collect();
    let mut order: Vec<u32> = (0..boxes.len() as u32).collect();
    let bounds = union(&items, &order);
    bvh.nodes = subtree(&items, &mut order, 0, bounds);
    bvh.primitive_indices = order;
    bvh
}

/// The nodes of the subtree over the triangles `order` (their slots start at `first`), whose
/// boxes' union is `bounds`: its root first, inner nodes' `first_index` into this list.
fn subtree(items: &[Item], order: &mut [u32], first: usize, bounds: Aabb) -> Vec<Bvh2Node> {
    if order.len() < PARALLEL {
        let mut nodes = Vec::with_capacity(2 * order.len() - 1);
        nodes.push(Bvh2Node::new(bounds, 0, 0));
        grow(items, &mut nodes, order, first);
        return nodes;
    }
    let (mid, left_bounds, right_bounds) = split(items, order);
    let (left_order, right_order) = order.split_at_mut(mid);
    let (left, right) = rayon::join(
        || subtree(items, left_order, first, left_bounds),
        || subtree(items, right_order, first + mid, right_bounds),
    );
    // Root, the two children, then the rest of each subtree: left node k ≥ 1 moves to
    // k + 2, right node k ≥ 1 to k + left.len() + 1 (a subtree's root, its node 0, is
    // nobody's child within it, so every child index moves by its side's offset).
    let mut nodes = Vec::with_capacity(left.len() + right.len() + 1);
    nodes.push(Bvh2Node::new(bounds, 0, 1));
    let moved = |n: &Bvh2Node, by: usize| {
        let mut n = *n;
        if !n.is_leaf() {
            n.first_index += by as u32;
        }
        n
    };
    let (by_left, by_right) = (2, left.len() + 1);
    nodes.push(moved(&left[0], by_left));
    nodes.push(moved(&right[0], by_right));
    nodes.extend(left[1..].iter().map(|n| moved(n, by_left)));
    nodes.extend(right[1..].iter().map(|n| moved(n, by_right)));
    nodes
}

/// Splits `nodes[0]`'s triangles `order` (slots from `first`) down to single triangles,
/// appending the nodes below it to `nodes`.
fn grow(items: &[Item], nodes: &mut Vec<Bvh2Node>, order: &mut [u32], first: usize) {
    // (node, its triangles' range in `order`), depth first.
    let mut pending = vec![(0usize, 0usize, order.len())];
    while let Some((node, begin, end)) = pending.pop() {
        if end - begin == 1 {
            nodes[node].prim_count = 1;
            nodes[node].first_index = (first + begin) as u32;
            continue;
        }
        let (mid, left, right) = split(items, &mut order[begin..end]);
        let children = nodes.len();
        nodes[node].first_index = children as u32;
        nodes.push(Bvh2Node::new(left, 0, 0));
        nodes.push(Bvh2Node::new(right, 0, 0));
        pending.push((children + 1, begin + mid, end));
        pending.push((children, begin, begin + mid));
    }
}

/// The union of the boxes of `order`'s triangles.
fn union(items: &[Item], order: &[u32]) -> Aabb {
    order
        .iter()
        .fold(Aabb::empty(), |b, &i| b.union(&items[i as usize].bounds))
}

/// Reorders `order` (at least two triangles) into two non-empty parts at the binned
/// heuristic's best split. Returns the first part's length and both parts' bounds.
fn split(items: &[Item], order: &mut [u32]) -> (usize, Aabb, Aabb) {
    let n = order.len();
    if n <= SWEEP {
        sweep(items, order)
    } else if n < FINE {
        binned::<BINS>(items, order)
    } else {
        binned::<FINE_BINS>(items, order)
    }
}

/// [`split`] among the boundaries of `B` equal bins of the centroids' extent per axis.
fn binned<const B: usize>(items: &[Item], order: &mut [u32]) -> (usize, Aabb, Aabb) {
    let n = order.len();
    debug_assert!(n >= 2);
    let (mut lo, mut hi) = (Vec3A::INFINITY, Vec3A::NEG_INFINITY);
    for &i in order.iter() {
        let c = items[i as usize].centroid;
        lo = lo.min(c);
        hi = hi.max(c);
    }
    let extent = hi - lo;
    // Bin k of axis a holds centroids in [lo + k·extent/B, …).
    let scale = Vec3A::select(
        extent.cmpgt(Vec3A::ZERO),
        Vec3A::splat(B as f32 * (1.0 - f32::EPSILON)) / extent,
        Vec3A::ZERO,
    );
    let bin_of = |c: Vec3A, a: usize| (((c[a] - lo[a]) * scale[a]) as usize).min(B - 1);
    let mut counts = [[0u32; B]; 3];
    let mut boxes = [[Aabb::empty(); B]; 3];
    for &i in order.iter() {
        let item = &items[i as usize];
        for a in 0..3 {
            let k = bin_of(item.centroid, a);
            counts[a][k] += 1;
            boxes[a][k] = boxes[a][k].union(&item.bounds);
        }
    }
    // The cheapest boundary over all axes: (cost, axis, bins on the left).
    let mut best: Option<(f32, usize, usize)> = None;
    for a in 0..3 {
        if scale[a] == 0.0 {
            continue;
        }
        let axis = cheapest::<B>(B, n, |k| (boxes[a][k], counts[a][k]));
        keep_cheaper(&mut best, axis, a);
    }
    let mid = match best {
        Some((_, a, k)) => partition(order, |i| bin_of(items[i as usize].centroid, a) < k),
        // Every centroid in one bin: halve by count.
        None => n / 2,
    };
    let (left, right) = order.split_at(mid);
    (mid, union(items, left), union(items, right))
}

/// The cheapest boundary between `len` (≤ `L`) bins in a row holding `n` triangles in all,
/// `bin(k)` being bin k's box and count: (A_L·N_L + A_R·N_R, bins on the left), among the
/// boundaries with triangles on both sides.
fn cheapest<const L: usize>(
    len: usize,
    n: usize,
    bin: impl Fn(usize) -> (Aabb, u32),
) -> Option<(f32, usize)> {
    // Right to left first: the cost's right half for each boundary.
    let mut right_cost = [0f32; L];
    let (mut b, mut c) = (Aabb::empty(), 0u32);
    for k in (1..len).rev() {
        let (bk, ck) = bin(k);
        b = b.union(&bk);
        c += ck;
        right_cost[k] = b.half_area() * c as f32;
    }
    let mut best: Option<(f32, usize)> = None;
    let (mut b, mut c) = (Aabb::empty(), 0u32);
    for (k, right) in right_cost.iter().enumerate().take(len).skip(1) {
        let (bk, ck) = bin(k - 1);
        b = b.union(&bk);
        c += ck;
        if c == 0 || c as usize == n {
            continue;
        }
        let cost = b.half_area() * c as f32 + right;
        if best.is_none_or(|(least, _)| cost < least) {
            best = Some((cost, k));
        }
    }
    best
}

/// `best` (cost, axis, boundary) replaced by axis `a`'s cheapest boundary if that is cheaper
/// (on equal costs the earlier axis stays).
fn keep_cheaper(best: &mut Option<(f32, usize, usize)>, axis: Option<(f32, usize)>, a: usize) {
    if let Some((cost, k)) = axis
        && best.is_none_or(|(least, ..)| cost < least)
    {
        *best = Some((cost, a, k));
    }
}

/// Moves the items for which `left` holds to the front (in a fixed order, so the tree is the
/// same on every run); returns how many there are.
fn partition(order: &mut [u32], left: impl Fn(u32) -> bool) -> usize {
    let (mut i, mut j) = (0, order.len());
    while i < j {
        if left(order[i]) {
            i += 1;
        } else {
            j -= 1;
            order.swap(i, j);
        }
    }
    i
}

/// [`split`] among every boundary between the triangles sorted by centroid along each axis
/// (ties by index, so the order is fixed): the exact heuristic.
fn sweep(items: &[Item], order: &mut [u32]) -> (usize, Aabb, Aabb) {
    let n = order.len();
    debug_assert!((2..=SWEEP).contains(&n));
    let mut best: Option<(f32, usize, usize)> = None;
    let mut sorted = [[0u32; SWEEP]; 3];
    for (a, s) in sorted.iter_mut().enumerate() {
        let s = &mut s[..n];
        s.copy_from_slice(order);
        s.sort_unstable_by(|&i, &j| {
            items[i as usize].centroid[a]
                .total_cmp(&items[j as usize].centroid[a])
                .then(i.cmp(&j))
        });
        let centroid = |k: usize| items[s[k] as usize].centroid[a];
        if centroid(0) == centroid(n - 1) {
            continue; // no boundary on this axis
        }
        // One triangle a bin.
        let axis = cheapest::<SWEEP>(n, n, |k| (items[s[k] as usize].bounds, 1));
        keep_cheaper(&mut best, axis, a);
    }
    // Every centroid the same: halve by count, as `binned` does.
    let mid = match best {
        Some((_, a, mid)) => {
            order.copy_from_slice(&sorted[a][..n]);
            mid
        }
        None => n / 2,
    };
    let (left, right) = order.split_at(mid);
    (mid, union(items, left), union(items, right))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A box from its corners.
    fn cube(lo: [f32; 3], size: f32) -> Aabb {
        let lo = Vec3A::from(lo);
        Aabb::new(lo, lo + Vec3A::splat(size))
    }

    /// Boxes of every size scattered over a cube of side 100 (a deterministic sequence).
    fn scattered(n: usize) -> Vec<Aabb> {
        (0..n)
            .map(|k| {
                let f = |a: f64| (k as f64 * a).fract() as f32;
                cube(
                    [
                        100.0 * f(0.618_034),
                        100.0 * f(0.414_214),
                        100.0 * f(0.732_051),
                    ],
                    0.01 + 3.0 * f(0.236_068).powi(3),
                )
            })
            .collect()
    }

    /// The leaves' slots below `node`, and the union of their boxes; checks on the way that
    /// every inner node's box is exactly the union of its two children's.
    fn walk(bvh: &Bvh2, boxes: &[Aabb], node: usize, slots: &mut Vec<u32>) -> Aabb {
        let n = &bvh.nodes[node];
        let b = if n.is_leaf() {
            assert_eq!(n.prim_count, 1, "node {node}: one triangle a leaf");
            slots.push(n.first_index);
            boxes[bvh.primitive_indices[n.first_index as usize] as usize]
        } else {
            let first = n.first_index as usize;
            assert!(first > node, "children after their parent");
            let l = walk(bvh, boxes, first, slots);
            let r = walk(bvh, boxes, first + 1, slots);
            l.union(&r)
        };
        assert_eq!((n.aabb().min, n.aabb().max), (b.min, b.max), "node {node}");
        b
    }

    /// Every triangle in exactly one leaf, every node's box exact, all nodes reached.
    fn check_tree(bvh: &Bvh2, boxes: &[Aabb]) {
        let mut slots = Vec::new();
        walk(bvh, boxes, 0, &mut slots);
        slots.sort_unstable();
        assert_eq!(slots, (0..boxes.len() as u32).collect::<Vec<_>>());
        let mut inputs = bvh.primitive_indices.clone();
        inputs.sort_unstable();
        assert_eq!(inputs, (0..boxes.len() as u32).collect::<Vec<_>>());
        assert_eq!(bvh.nodes.len(), 2 * boxes.len() - 1);
    }

    #[test]
    fn every_triangle_is_in_one_leaf_and_every_box_is_exact() {
        for n in [1, 2, 3, 17, 1000, 3 * PARALLEL] {
            let boxes = scattered(n);
            check_tree(&build(&boxes), &boxes);
        }
    }

    /// Boxes with one centroid cannot be told apart: they are halved by count, so the tree
    /// is as shallow as a balanced one (obvhs' PLOC makes a chain of them).
    #[test]
    fn coincident_boxes_are_halved() {
        let boxes = vec![cube([1.0, 2.0, 3.0], 1.0); 4000];
        let bvh = build(&boxes);
        check_tree(&bvh, &boxes);
        // 4000 leaves: 12 levels below the root in a balanced tree.
        assert_eq!(bvh.depth(0), 13);
    }

    /// Where every centroid has a bin of its own (distinct integers along x, fewer than
    /// [`BINS`]), the binned heuristic is the exact one, as the sweep (up to [`SWEEP`]) is:
    /// the root's split is the cheapest of all n − 1 boundaries, A_L·N_L + A_R·N_R, found
    /// here by brute force.
    #[test]
    fn the_root_split_is_the_cheapest_boundary() {
        for (seed, n) in (0..20u32).flat_map(|seed| [(seed, 12), (seed, 40)]) {
            // Sizes varied so that the best split is not the middle one.
            let size = |k: usize| {
                0.2 + 8.0 * ((k as f64 * 0.618_034 + seed as f64 * 0.37).fract() as f32).powi(4)
            };
            let boxes: Vec<Aabb> = (0..n)
                .map(|k| {
                    let s = size(k);
                    let c = k as f32 * 2.0;
                    Aabb::new(Vec3A::new(c - s, -s, -0.5), Vec3A::new(c + s, s, 0.5))
                })
                .collect();
            let cost = |k: usize| {
                let u = |r: &[Aabb]| r.iter().fold(Aabb::empty(), |a, b| a.union(b));
                u(&boxes[..k]).half_area() * k as f32 + u(&boxes[k..]).half_area() * (n - k) as f32
            };
            let best = (1..n).min_by(|&a, &b| cost(a).total_cmp(&cost(b))).unwrap();
            let bvh = build(&boxes);
            let left = &bvh.nodes[bvh.nodes[0].first_index as usize];
            let mut slots = Vec::new();
            walk(&bvh, &boxes, bvh.nodes[0].first_index as usize, &mut slots);
            // Left holds the lower centroids (bins below the boundary).
            assert_eq!(slots.len(), best, "seed {seed}");
            let expected = boxes[..best].iter().fold(Aabb::empty(), |a, b| a.union(b));
            assert_eq!(left.aabb().max, expected.max, "seed {seed}");
        }
    }

    /// The same tree whatever the thread count (subtrees above `PARALLEL` are built in
    /// parallel).
    #[test]
    fn the_tree_does_not_depend_on_the_threads() {
        let boxes = scattered(4 * PARALLEL);
        let on = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| build(&boxes))
        };
        let (one, three) = (on(1), on(3));
        assert_eq!(one.primitive_indices, three.primitive_indices);
        let key = |b: &Bvh2| -> Vec<_> {
            b.nodes
                .iter()
                .map(|n| (n.aabb().min, n.aabb().max, n.prim_count, n.first_index))
                .collect()
        };
        assert_eq!(key(&one), key(&three));
    }

    /// At the largest coordinates the BVH holds (`accel::MAX_COORDINATE`), areas times
    /// counts stay finite, so the heuristic still tells splits apart.
    #[test]
    fn the_largest_coordinates_keep_the_costs_finite() {
        let far = crate::accel::MAX_COORDINATE;
        let mut boxes = scattered(5000);
        boxes.push(Aabb::new(Vec3A::splat(-far), Vec3A::splat(far)));
        boxes.push(cube([far * 0.5; 3], far * 0.5));
        let bvh = build(&boxes);
        check_tree(&bvh, &boxes);
        assert!(bvh.depth(0) < 40, "{} levels", bvh.depth(0));
    }
}
