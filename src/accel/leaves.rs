//! The CWBVH's leaf triangles regrouped for eight-lane tests: each node's leaf triangles (at
//! most 24, in the contiguous slots from its `primitive_base_idx`) are copied into blocks of
//! eight, coordinate by coordinate (a structure of arrays per block, one block = six cache
//! lines), so that the wide traversal tests all of a node's hit leaves with a few vector
//! instructions instead of one triangle at a time. The data are obvhs' `RtTriangle` fields
//! (v0, e1 = v0 − v1, e2 = v2 − v0; ng = e1 × e2 is recomputed), so the test can be bit-identical to
//! `RtTriangle::intersect`.

use obvhs::cwbvh::CwBvh;
use obvhs::rt_triangle::RtTriangle;

/// Eight triangles, each of the twelve coordinates in its own row of eight lanes.
#[repr(C, align(64))]
#[derive(Clone, Copy, Default)]
pub struct Block {
    /// v0.x, v0.y, v0.z, e1.x, …, e2.z, each for lanes 0..8 (ng = e1 × e2 is recomputed:
    /// a quarter less memory to wait for).
    pub rows: [[f32; 8]; 9],
}

/// Row indices into [`Block::rows`].
pub const V0: usize = 0;
pub const E1: usize = 3;
pub const E2: usize = 6;

/// Every node's leaf triangles in blocks of eight: node `n`'s local triangle `k` (its
/// `primitive_base_idx + k`) is lane `k % 8` of block `first[n] + k / 8`.
pub struct Leaves {
    first: Vec<u32>,
    blocks: Vec<Block>,
}

impl Leaves {
    /// Regroups `triangles` (in slot order) by the nodes of `bvh`.
    pub fn new(bvh: &CwBvh, triangles: &[RtTriangle]) -> Self {
        let mut first = Vec::with_capacity(bvh.nodes.len());
        let mut blocks = Vec::new();
        for node in &bvh.nodes {
            first.push(blocks.len() as u32);
            // A leaf child's meta byte: offset in the low five bits, count in unary above.
            let count = (0..8)
                .filter(|&i| node.imask & (1 << i) == 0 && node.child_meta[i] != 0)
                .map(|i| {
                    let meta = node.child_meta[i];
                    (meta & 31) as usize + (meta >> 5).count_ones() as usize
                })
                .max()
                .unwrap_or(0);
            for k in 0..count {
                if k % 8 == 0 {
                    blocks.push(Block::default());
                }
                let t = &triangles[node.primitive_base_idx as usize + k];
                let block = blocks.last_mut().expect("pushed above");
                let lane = k % 8;
                for (row, v) in [(V0, t.v0), (E1, t.e1), (E2, t.e2)] {
                    block.rows[row][lane] = v.x;
                    block.rows[row + 1][lane] = v.y;
                    block.rows[row + 2][lane] = v.z;
                }
            }
        }
        Leaves { first, blocks }
    }

    /// No triangles (where the wide traversal cannot run).
    pub fn empty() -> Self {
        Leaves {
            first: Vec::new(),
            blocks: Vec::new(),
        }
    }

    /// Block `b` (0, 1 or 2) of node `node`'s leaf triangles.
    #[inline(always)]
    pub fn block(&self, node: usize, b: u32) -> &Block {
        &self.blocks[(self.first[node] + b) as usize]
    }
}
