//! obvhs' CWBVH nodes with their children's boxes as floats, for the wide traversal.
//!
//! A CWBVH node keeps its eight children's boxes as bytes q on a per-axis power-of-two grid
//! from the node's corner p (80 bytes a node): plane = p + q·2^e. A ray tested against them
//! first widens the bytes to floats and scales them, which on a tree that stays in the cache
//! (the Stanford bunny's) was most of the node test. Here each plane is stored as the float it
//! stands for, computed once and rounded outward, so that every stored box holds the quantised
//! one (which holds the child's true box). A node takes 256 bytes (four cache lines) instead
//! of 80; the tree structure, leaves and order of children are obvhs'.

use obvhs::cwbvh::{CwBvh, node::CwBvhNode};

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

impl WideNode {
    /// The node `node` of a CWBVH with its planes decompressed.
    pub fn new(node: &CwBvhNode) -> Self {
        let q = [
            &node.child_min_x,
            &node.child_max_x,
            &node.child_min_y,
            &node.child_max_y,
            &node.child_min_z,
            &node.child_max_z,
        ];
        let mut planes = [[0.0f32; 8]; 6];
        for (k, plane) in planes.iter_mut().enumerate() {
            let a = k / 2;
            for (i, x) in plane.iter_mut().enumerate() {
                let max = k % 2 == 1;
                *x = match (node.child_meta[i] == 0, max) {
                    (true, false) => f32::INFINITY,
                    (true, true) => f32::NEG_INFINITY,
                    (false, up) => outward(node.p[a], q[k][i], node.e[a], up),
                };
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

/// The plane p + q·2^(e − 127) as an f32 rounded outward (down for a minimum, up for a
/// maximum, `up`), so that the stored box holds the quantised one exactly, and with it the
/// child's true box.
fn outward(p: f32, q: u8, e: u8, up: bool) -> f32 {
    // Exact in f64: q has eight bits, the power of two and p fit its exponent range.
    let exact = p as f64 + q as f64 * 2f64.powi(e as i32 - 127);
    let x = exact as f32;
    match (up, (x as f64).partial_cmp(&exact)) {
        (true, Some(std::cmp::Ordering::Less)) | (false, Some(std::cmp::Ordering::Greater)) => {
            next_float(x, up)
        }
        _ => x,
    }
}

/// The neighbouring f32 of finite `x`, above it (`up`) or below (`f32::next_up` and
/// `next_down`, which are newer than this crate's minimum Rust).
fn next_float(x: f32, up: bool) -> f32 {
    if x == 0.0 {
        let tiny = f32::from_bits(1);
        return if up { tiny } else { -tiny };
    }
    // Away from zero is one more in the bits' magnitude, toward zero one less.
    let bits = x.to_bits();
    f32::from_bits(if (x > 0.0) == up { bits + 1 } else { bits - 1 })
}

/// Every node of `bvh`, in its order.
pub fn wide_nodes(bvh: &CwBvh) -> Vec<WideNode> {
    bvh.nodes.iter().map(WideNode::new).collect()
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

    /// Each stored box holds the quantised box it stands for (p + q·2^e, exactly, in f64), and
    /// every leaf triangle's vertices lie within its child's stored planes.
    #[test]
    #[allow(clippy::needless_range_loop)] // lane i of six parallel plane arrays
    fn float_planes_hold_the_quantised_boxes_and_their_triangles() {
        let tris = triangles(20_000);
        // As `Accel` builds it: without pre-splits, so that a leaf holds whole triangles.
        let params = BvhBuildParams {
            pre_split: false,
            ..BvhBuildParams::slow_build()
        };
        let bvh = build_cwbvh_from_tris(&tris, params, &mut Default::default());
        let nodes = wide_nodes(&bvh);
        let (mut leaf_triangles, mut empty) = (0, 0);
        for (node, wide) in bvh.nodes.iter().zip(&nodes) {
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
                for k in 0..6 {
                    let a = k / 2;
                    let exact =
                        node.p[a] as f64 + q[k][i] as f64 * 2f64.powi(node.e[a] as i32 - 127);
                    let stored = wide.planes[k][i] as f64;
                    assert!(
                        if k % 2 == 0 {
                            stored <= exact
                        } else {
                            stored >= exact
                        },
                        "node plane {k} lane {i}: {stored} vs {exact}"
                    );
                }
                if node.imask & (1 << i) == 0 {
                    let meta = node.child_meta[i];
                    let first = node.primitive_base_idx as usize + (meta & 31) as usize;
                    for slot in first..first + (meta >> 5).count_ones() as usize {
                        let t = &tris[bvh.primitive_indices[slot] as usize];
                        for v in [t.v0, t.v1, t.v2] {
                            for a in 0..3 {
                                let (lo, hi) = (wide.planes[2 * a][i], wide.planes[2 * a + 1][i]);
                                assert!(
                                    lo <= v[a] && v[a] <= hi,
                                    "slot {slot} axis {a}: {} not in [{lo}, {hi}], e {}, p {}",
                                    v[a],
                                    node.e[a],
                                    node.p[a]
                                );
                            }
                        }
                        leaf_triangles += 1;
                    }
                }
            }
        }
        assert_eq!(leaf_triangles, tris.len());
        assert!(empty > 0, "some nodes have empty slots");
    }

    /// The neighbours of 1, −1 and 0, from the f32 format: ulp(1) = 2⁻²³ above 1, 2⁻²⁴ below
    /// it, and the smallest subnormal 2⁻¹⁴⁹ beside 0.
    #[test]
    fn next_float_steps_one_float() {
        let (a, b, tiny) = (2f64.powi(-23), 2f64.powi(-24), 2f64.powi(-149));
        for (x, up, down) in [
            (1.0f32, 1.0 + a, 1.0 - b),
            (-1.0, -1.0 + b, -1.0 - a),
            (0.0, tiny, -tiny),
        ] {
            assert_eq!(next_float(x, true) as f64, up, "above {x}");
            assert_eq!(next_float(x, false) as f64, down, "below {x}");
        }
    }
}
