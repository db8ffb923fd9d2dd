//! obvhs' CWBVH traversal with its node test widened to AVX2: the eight children's quantised
//! bounds are widened from bytes and tested in one 8-lane pass with fused multiply-adds, where
//! obvhs' portable SSE2 test converts them one by one and tests four at a time. The traversal
//! itself is obvhs' own (`obvhs::traverse!`), so the order of children, the stack and the
//! triangle tests — and therefore the hits — are the same. Chosen at run time, only where the
//! processor has AVX2 and FMA.

use super::Hit;
use glam::Vec3A;
use obvhs::cwbvh::{CwBvh, node::CwBvhNode};
use obvhs::ray::Ray;
use obvhs::rt_triangle::RtTriangle;
use std::arch::x86_64::*;

/// Whether this processor can run the AVX2 traversal (detected once; std caches it).
#[inline]
pub fn available() -> bool {
    is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma")
}

/// The slab test of `ray` against a node's eight children: the traversal's hit mask (obvhs'
/// `CwBvhNode::intersect_ray`, computed eight lanes at a time).
#[inline]
#[target_feature(enable = "avx2,fma")]
fn intersect_node(node: &CwBvhNode, ray: &Ray, oct_inv4: u32) -> u32 {
    let dir_inv = node.compute_extent() * ray.inv_direction;
    let origin = (Vec3A::from(node.p) - ray.origin) * ray.inv_direction;
    // Eight bytes → eight f32 lanes.
    let load = |v: &[u8; 8]| {
        // SAFETY: reads exactly the eight bytes of `v` (an unaligned 64-bit load).
        let bytes = unsafe { _mm_loadl_epi64(v.as_ptr() as *const __m128i) };
        _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(bytes))
    };
    let axis = |lo: &[u8; 8], hi: &[u8; 8], d: f32, o: f32, negative: bool| {
        let (near, far) = if negative { (hi, lo) } else { (lo, hi) };
        let (d, o) = (_mm256_set1_ps(d), _mm256_set1_ps(o));
        (
            _mm256_fmadd_ps(load(near), d, o),
            _mm256_fmadd_ps(load(far), d, o),
        )
    };
    let (tx0, tx1) = axis(
        &node.child_min_x,
        &node.child_max_x,
        dir_inv.x,
        origin.x,
        ray.direction.x < 0.0,
    );
    let (ty0, ty1) = axis(
        &node.child_min_y,
        &node.child_max_y,
        dir_inv.y,
        origin.y,
        ray.direction.y < 0.0,
    );
    let (tz0, tz1) = axis(
        &node.child_min_z,
        &node.child_max_z,
        dir_inv.z,
        origin.z,
        ray.direction.z < 0.0,
    );
    // obvhs' EPSILON as the near bound, the ray's tmax as the far one.
    let tmin = _mm256_max_ps(
        _mm256_max_ps(tx0, ty0),
        _mm256_max_ps(tz0, _mm256_set1_ps(1e-4)),
    );
    let tmax = _mm256_min_ps(
        _mm256_min_ps(tx1, ty1),
        _mm256_min_ps(tz1, _mm256_set1_ps(ray.tmax)),
    );
    let mut lanes = _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(tmin, tmax)) as u32;
    let (child_bits8, bit_index8) = node.get_child_and_index_bits(oct_inv4);
    let mut hit_mask = 0u32;
    while lanes != 0 {
        let i = lanes.trailing_zeros();
        lanes &= lanes - 1;
        let child_bits = ((child_bits8 >> (i * 8)) & 0xff) as u32;
        let bit_index = ((bit_index8 >> (i * 8)) & 0xff) as u32;
        hit_mask |= child_bits << bit_index;
    }
    hit_mask
}

/// The closest hit along `ray`, as obvhs' `ray_traverse` finds it.
///
/// # Safety
/// The processor must have AVX2 and FMA ([`available`]).
#[target_feature(enable = "avx2,fma")]
pub unsafe fn closest_hit(bvh: &CwBvh, triangles: &[RtTriangle], ray: Ray) -> Option<Hit> {
    use glam::UVec2;
    let mut traverse_ray = ray;
    let mut state = bvh.new_traversal(ray.direction);
    let mut node;
    let (mut slot, mut best) = (0u32, f32::INFINITY);
    obvhs::traverse!(
        bvh,
        node,
        state,
        intersect_node(node, &traverse_ray, state.oct_inv4),
        {
            let t = triangles[state.primitive_id as usize].intersect(&traverse_ray);
            if t < traverse_ray.tmax {
                slot = state.primitive_id;
                best = t;
                traverse_ray.tmax = t;
            }
        }
    );
    (best < ray.tmax).then_some(Hit { slot, t: best })
}

/// Whether anything blocks `ray` (any hit), as obvhs' `ray_traverse_miss` decides it.
///
/// # Safety
/// The processor must have AVX2 and FMA ([`available`]).
#[target_feature(enable = "avx2,fma")]
pub unsafe fn occluded(bvh: &CwBvh, triangles: &[RtTriangle], ray: Ray) -> bool {
    use glam::UVec2;
    let mut state = bvh.new_traversal(ray.direction);
    let mut node;
    let mut blocked = false;
    'outer: {
        obvhs::traverse!(
            bvh,
            node,
            state,
            intersect_node(node, &ray, state.oct_inv4),
            {
                if triangles[state.primitive_id as usize].intersect(&ray) < ray.tmax {
                    blocked = true;
                    break 'outer;
                }
            }
        );
    }
    blocked
}
