//! obvhs' CWBVH nodes with their children's exact boxes as floats, for the wide traversal.
//!
//! A CWBVH node keeps its eight children's boxes as bytes q on a per-axis power-of-two grid
//! from the node's corner p (80 bytes a node): plane = p + q·2^e, rounded outward from the true
//! box by up to one grid step, 1/255 of the node's extent. Where a node is much larger than
//! some of its children that step is coarse: the root of a scene with a ground plane 100 km
//! across has a grid of 512 m, so a 40 m building's box grows to 512 m or more, and every ray
//! that starts near it enters it. The wide traversal reads its own node format instead, with
//! each child's box the exact bounds of its triangles (an inner child's, the union of its
//! children's), stored as f32 planes: 256 bytes a node (four cache lines) instead of 80, a
//! plane costs a load, a subtraction and a multiplication, and a box is never larger than the
//! triangles in it need. The tree structure, leaves and order of children are obvhs'.

use obvhs::cwbvh::{CwBvh, node::CwBvhNode};
use obvhs::triangle::Triangle;

/// One node: its children's planes, eight lanes per plane, and obvhs' links and leaf layout.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct WideNode {
    /// Planes per axis, minimum then maximum: min x, max x, min y, max y, min z, max z; lane i
    /// is child i. An empty child slot holds an inverted box (+∞ … −∞), which no ray enters.
    pub planes: [[f32; 8]; 6],
    /// Index of the first inner child node (inner children are consecutive, in lane order).
    pub child_base_idx: u32,
    /// Slot of the node's first leaf triangle.
    pub primitive_base_idx: u32,
    /// Bit i set: child i is an inner node.
    pub imask: u32,
    /// obvhs' per-child meta bytes (a leaf's first triangle offset and count in unary).
    pub child_meta: [u8; 8],
}

/// Index into [`WideNode::planes`] of axis `a`'s minimum (its maximum is the next one).
pub const fn min_plane(a: usize) -> usize {
    2 * a
}

/// An axis-aligned box, f32 corners; [`Bounds::EMPTY`] is inverted and holds nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Bounds {
    min: [f32; 3],
    max: [f32; 3],
}

impl Bounds {
    const EMPTY: Self = Bounds {
        min: [f32::INFINITY; 3],
        max: [f32::NEG_INFINITY; 3],
    };

    /// The smallest box holding both (min and max of f32 values: exact).
    fn union(self, o: Self) -> Self {
        let pick = |f: fn(f32, f32) -> f32, a: [f32; 3], b: [f32; 3]| {
            [f(a[0], b[0]), f(a[1], b[1]), f(a[2], b[2])]
        };
        Bounds {
            min: pick(f32::min, self.min, o.min),
            max: pick(f32::max, self.max, o.max),
        }
    }

    /// The bounds of a triangle's three vertices.
    fn of(t: &Triangle) -> Self {
        [t.v0, t.v1, t.v2].iter().fold(Self::EMPTY, |b, v| {
            b.union(Bounds {
                min: v.to_array(),
                max: v.to_array(),
            })
        })
    }
}

impl WideNode {
    /// obvhs' node `node` with its children's boxes `boxes` (lane i: child i; empty slots
    /// [`Bounds::EMPTY`]).
    fn new(node: &CwBvhNode, boxes: &[Bounds; 8]) -> Self {
        let mut planes = [[0.0f32; 8]; 6];
        for (i, b) in boxes.iter().enumerate() {
            for a in 0..3 {
                planes[min_plane(a)][i] = b.min[a];
                planes[min_plane(a) + 1][i] = b.max[a];
            }
        }
        WideNode {
            planes,
            child_base_idx: node.child_base_idx,
            primitive_base_idx: node.primitive_base_idx,
            imask: node.imask as u32,
            child_meta: node.child_meta,
        }
    }
}

/// Every node of `bvh`, in its order, with its children's exact boxes; `triangles` are the
/// triangles the tree was built from (`bvh.primitive_indices` maps slots to them).
pub fn wide_nodes(bvh: &CwBvh, triangles: &[Triangle]) -> Vec<WideNode> {
    let boxes = child_bounds(bvh, triangles);
    super::pages::huge_collect(
        bvh.nodes
            .iter()
            .zip(&boxes)
            .map(|(node, b)| WideNode::new(node, b)),
    )
}

/// Index of inner child `i` of `node` (inner children are consecutive, in lane order).
fn inner_child(node: &CwBvhNode, i: usize) -> usize {
    node.child_base_idx as usize + (node.imask as u32 & ((1 << i) - 1)).count_ones() as usize
}

/// Per node, its eight children's exact boxes: a leaf child's, the bounds of its triangles; an
/// inner child's, the union of that node's children's. Nodes are taken children first (the
/// reverse of a preorder from the root), so nothing is assumed of the order of obvhs' array.
fn child_bounds(bvh: &CwBvh, triangles: &[Triangle]) -> Vec<[Bounds; 8]> {
    let nodes = &bvh.nodes;
    let mut preorder = Vec::with_capacity(nodes.len());
    let mut stack = Vec::new();
    if !nodes.is_empty() {
        stack.push(0);
    }
    while let Some(k) = stack.pop() {
        preorder.push(k);
        let node: &CwBvhNode = &nodes[k];
        stack.extend(
            (0..8)
                .filter(|i| node.imask & (1 << i) != 0)
                .map(|i| inner_child(node, i)),
        );
    }
    let mut boxes = vec![[Bounds::EMPTY; 8]; nodes.len()];
    let mut whole = vec![Bounds::EMPTY; nodes.len()];
    for &k in preorder.iter().rev() {
        let node = &nodes[k];
        let mut b = [Bounds::EMPTY; 8];
        for (i, child) in b.iter_mut().enumerate() {
            let meta = node.child_meta[i];
            *child = if meta == 0 {
                Bounds::EMPTY
            } else if node.imask & (1 << i) != 0 {
                whole[inner_child(node, i)]
            } else {
                let first = node.primitive_base_idx as usize + (meta & 31) as usize;
                let slots = first..first + (meta >> 5).count_ones() as usize;
                bvh.primitive_indices[slots]
                    .iter()
                    .fold(Bounds::EMPTY, |b, &t| {
                        b.union(Bounds::of(&triangles[t as usize]))
                    })
            };
        }
        whole[k] = b.iter().fold(Bounds::EMPTY, |u, c| u.union(*c));
        boxes[k] = b;
    }
    boxes
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3A;
    use obvhs::{BvhBuildParams, cwbvh::builder::build_cwbvh_from_tris, triangle::Triangle};

    /// Triangles of every size and orientation, far from the origin too (a deterministic
    /// golden-ratio spread).
    fn triangles(n: usize) -> Vec<Triangle> {
        let f = |k: usize, a: f64| ((k as f64 * a).fract() * 2.0 - 1.0) as f32;
        (0..n)
            .map(|k| {
                let c = Vec3A::new(f(k, 0.618_034), f(k, 0.414_214), f(k, 0.732_051)) * 1000.0
                    + Vec3A::new(3.0e4, -7.0, 0.5);
                let size = 10f32.powf(2.0 * f(k, 0.302_776));
                let v = |j: usize| {
                    c + Vec3A::new(
                        f(3 * k + j, 0.236_068),
                        f(3 * k + j, 0.645_751),
                        f(3 * k + j, 0.169_03),
                    ) * size
                };
                Triangle {
                    v0: v(0),
                    v1: v(1),
                    v2: v(2),
                }
            })
            .collect()
    }

    /// The slots of every triangle in the subtree of child `i` of node `k`, walked
    /// recursively (independently of `child_bounds`' order).
    fn subtree_slots(bvh: &obvhs::cwbvh::CwBvh, k: usize, i: usize, out: &mut Vec<usize>) {
        let node = &bvh.nodes[k];
        let meta = node.child_meta[i];
        if meta == 0 {
            return;
        }
        if node.imask & (1 << i) != 0 {
            let child = node.child_base_idx as usize
                + (node.imask as u32 & ((1u32 << i) - 1)).count_ones() as usize;
            for j in 0..8 {
                subtree_slots(bvh, child, j, out);
            }
        } else {
            let first = node.primitive_base_idx as usize + (meta & 31) as usize;
            out.extend(first..first + (meta >> 5).count_ones() as usize);
        }
    }

    /// Each stored box is exactly the bounds of the triangles below it (every vertex inside,
    /// and each plane touched by one), lies within obvhs' quantised box (p + q·2^e, exactly,
    /// in f64), and empty slots are inverted.
    #[test]
    fn stored_boxes_are_the_exact_bounds_of_their_triangles() {
        let tris = triangles(20_000);
        // terrell's tree, and obvhs' PLOC one as `Accel` builds it: without pre-splits, so
        // that a leaf holds whole triangles.
        let params = BvhBuildParams {
            pre_split: false,
            ..BvhBuildParams::slow_build()
        };
        let ploc = build_cwbvh_from_tris(&tris, params, &mut Default::default());
        for bvh in [super::super::sah_cwbvh(&tris), ploc] {
            check_boxes(&bvh, &tris);
        }
    }

    #[allow(clippy::needless_range_loop)] // lane i of six parallel plane arrays
    fn check_boxes(bvh: &CwBvh, tris: &[Triangle]) {
        let nodes = wide_nodes(bvh, tris);
        let (mut leaf_triangles, mut empty, mut tighter) = (0, 0, 0);
        for (k, (node, wide)) in bvh.nodes.iter().zip(&nodes).enumerate() {
            let q = [
                node.child_min_x,
                node.child_max_x,
                node.child_min_y,
                node.child_max_y,
                node.child_min_z,
                node.child_max_z,
            ];
            for i in 0..8 {
                if node.child_meta[i] == 0 {
                    empty += 1;
                    assert!((0..3).all(|a| wide.planes[2 * a][i] > wide.planes[2 * a + 1][i]));
                    continue;
                }
                let mut slots = Vec::new();
                subtree_slots(bvh, k, i, &mut slots);
                assert!(!slots.is_empty());
                if node.imask & (1 << i) == 0 {
                    leaf_triangles += slots.len();
                }
                for a in 0..3 {
                    let coords = slots.iter().flat_map(|&s| {
                        let t = &tris[bvh.primitive_indices[s] as usize];
                        [t.v0[a], t.v1[a], t.v2[a]]
                    });
                    let lo = coords.clone().fold(f32::INFINITY, f32::min);
                    let hi = coords.fold(f32::NEG_INFINITY, f32::max);
                    assert_eq!(wide.planes[2 * a][i], lo, "node {k} lane {i} min axis {a}");
                    assert_eq!(
                        wide.planes[2 * a + 1][i],
                        hi,
                        "node {k} lane {i} max axis {a}"
                    );
                    let quantised = |k: usize| {
                        node.p[a] as f64 + q[k][i] as f64 * 2f64.powi(node.e[a] as i32 - 127)
                    };
                    assert!(quantised(2 * a) <= lo as f64 && hi as f64 <= quantised(2 * a + 1));
                    tighter += (quantised(2 * a) < lo as f64) as usize;
                }
            }
        }
        assert_eq!(leaf_triangles, tris.len());
        assert!(empty > 0, "some nodes have empty slots");
        assert!(
            tighter > 0,
            "some exact boxes are tighter than the quantised ones"
        );
    }
}
