//! The CWBVH's leaf triangles regrouped for eight-lane tests. A node's leaf triangles (at most
//! 24, in the contiguous slots from its `primitive_base_idx`) are stored together, coordinate by
//! coordinate: twelve rows (v0.x … ng.z) of one float per triangle, so that the wide traversal
//! loads eight triangles' worth of a coordinate with one instruction, and a node with few
//! triangles occupies few cache lines (48 bytes per triangle, no padding between nodes). The
//! data are obvhs' `RtTriangle` fields (v0, e1 = v0 − v1, e2 = v2 − v0, ng = e1 × e2), so the
//! test can be bit-identical to `RtTriangle::intersect`. Storing ng rather than recomputing it
//! (nine fewer eight-lane operations per block) made bunny camera rays 8 % faster on dev-2c
//! (docs/benchmarks-log.md).

use obvhs::cwbvh::CwBvh;
use obvhs::rt_triangle::RtTriangle;

/// Rows of a node's leaf data: v0.x, v0.y, v0.z, e1.x, …, e2.z, ng.x, …, ng.z.
pub const ROWS: usize = 12;
/// First row of each vector.
pub const V0: usize = 0;
pub const E1: usize = 3;
pub const E2: usize = 6;
pub const NG: usize = 9;

/// Lanes per load: reads may run up to this many floats past a node's last row.
const LANES: usize = 8;

/// Every node's leaf triangles: node `n`'s local triangle `k` (its `primitive_base_idx + k`)
/// has coordinate row `r` at `data[start(n) + r · count(n) + k]`, (start, count) = `nodes[n]`.
pub struct Leaves {
    /// Where each node's rows start in `data`, and its number of triangles (floats per row).
    nodes: Vec<(u32, u32)>,
    data: Vec<f32>,
}

/// One node's rows: `count` floats per row, eight-float loads allowed from any lane start.
pub struct NodeRows<'a> {
    /// From the node's first float to at least `LANES` floats past its last row.
    pub data: &'a [f32],
    pub count: usize,
}

impl Leaves {
    /// Regroups `triangles` (in slot order) by the nodes of `bvh`.
    pub fn new(bvh: &CwBvh, triangles: &[RtTriangle]) -> Self {
        let mut nodes = Vec::with_capacity(bvh.nodes.len());
        // Every slot's triangle once (each node holds its own slots), and the loads' margin.
        let mut data = super::pages::huge_vec(ROWS * triangles.len() + LANES);
        for node in &bvh.nodes {
            let start = data.len() as u32;
            // A leaf child's meta byte: offset in the low five bits, count in unary above.
            let count = (0..8)
                .filter(|&i| node.imask & (1 << i) == 0 && node.child_meta[i] != 0)
                .map(|i| {
                    let meta = node.child_meta[i];
                    (meta & 31) as usize + (meta >> 5).count_ones() as usize
                })
                .max()
                .unwrap_or(0);
            let base = node.primitive_base_idx as usize;
            let local = &triangles[base..base + count];
            for row in 0..ROWS {
                data.extend(local.iter().map(|t| {
                    let v = [t.v0, t.e1, t.e2, t.ng][row / 3];
                    v[row % 3]
                }));
            }
            nodes.push((start, count as u32));
        }
        data.extend([0.0; LANES]);
        Leaves { nodes, data }
    }

    /// No triangles (where the wide traversal cannot run).
    pub fn empty() -> Self {
        Leaves {
            nodes: Vec::new(),
            data: vec![0.0; LANES],
        }
    }

    /// Asks for the first cache lines of node `node`'s rows ahead of use (a hint).
    #[inline(always)]
    pub fn prefetch(&self, node: usize) {
        #[cfg(target_arch = "x86_64")]
        if let Some(&(start, _)) = self.nodes.get(node) {
            use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
            let p = self.data.as_ptr().wrapping_add(start as usize) as *const i8;
            // SAFETY: prefetching reads nothing architecturally and cannot fault.
            unsafe {
                _mm_prefetch::<_MM_HINT_T0>(p);
                _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(64));
            }
        }
    }

    /// The rows of node `node`'s leaf triangles.
    #[inline(always)]
    pub fn node(&self, node: usize) -> NodeRows<'_> {
        let (start, count) = self.nodes[node];
        let (start, count) = (start as usize, count as usize);
        NodeRows {
            data: &self.data[start..start + ROWS * count + LANES],
            count,
        }
    }
}
