//! The top-level structure over moving objects for rays from one event (the camera's).
//!
//! From a fixed event E = (t, x) every moving object is seen where its world tube meets E's
//! past light cone: its *retarded image*. For an anchor on c(t′) = p + v(t′ − t_p) the
//! light-cone delay τ solves |c(t − τ) − x| = τ (docs/physics.md §5.4, in its branch-stable form).
//! A point y of the object (|y| ≤ R about the anchor) changes the delay by at most R/(1−β)
//! (the light-cone equation's slope in τ lies in [−1−β, −1+β]), so the whole retarded image
//! lies in the ball of radius R/(1−β) about c(t − τ). An obvhs CWBVH over those balls, built
//! once per camera event, hands each camera ray only the objects it can hit; their exact
//! rest-frame test runs inside the traversal, which prunes by world distance μ (the latest
//! emission wins, so the closest μ is what closest-hit traversal already finds).

use super::{Mover, Piece};
use crate::relativity::Event;
use glam::{DVec3, Vec3A};
use obvhs::{BvhBuildParams, aabb::Aabb, cwbvh::CwBvh, cwbvh::builder::build_cwbvh};
use std::time::Duration;

/// The movers' retarded images seen from one event, in a BVH.
pub struct Tlas {
    pub(super) bvh: CwBvh,
    /// (mover, piece) of each input box.
    pub(super) entries: Vec<(u32, u32)>,
}

/// The light-cone delay τ > 0 of the world line x(t′) = `r0` + v(t′ − t) seen from the origin
/// at time t: |r0 − vτ| = τ, with 1−β² given exactly (docs/physics.md §5.4, branch-stable form).
pub fn light_cone_delay(r0: DVec3, v: DVec3, one_minus_beta2: f64) -> f64 {
    let q = r0.dot(v);
    let r2 = r0.length_squared();
    let root = (q * q + one_minus_beta2 * r2).sqrt();
    if q > 0.0 {
        r2 / (q + root)
    } else {
        (root - q) / one_minus_beta2
    }
}

/// The ball (centre, radius) holding the retarded image of piece `p` of `m` seen from `from`,
/// or `None` when the piece's time interval cannot be on `from`'s past light cone (without
/// light-travel time: where it is at `from`'s time).
fn retarded_ball(
    m: &Mover,
    p: &Piece,
    from: Event,
    light_travel_time: bool,
) -> Option<(DVec3, f64)> {
    if !light_travel_time {
        // Seen "now": where the anchor is at the event's time, if this piece holds it.
        return p.covers(from.t).then(|| (p.anchor_at(from.t), m.radius));
    }
    let omb = p.boost.one_minus_beta();
    // 1 − β² = (1−β)(1+β), with 1−β from the rapidity (never by subtraction).
    let omb2 = omb * (2.0 - omb);
    let r0 = p.anchor_at(from.t) - from.x;
    let tau = light_cone_delay(r0, p.velocity, omb2);
    let spread = m.radius / omb;
    let (t_lo, t_hi) = (from.t - tau - spread, from.t - tau + spread);
    if t_hi < p.from || t_lo >= p.to {
        return None;
    }
    Some((
        p.anchor_at(from.t - tau),
        m.radius + spread * p.boost.beta(),
    ))
}

impl Tlas {
    /// The structure for rays from `from`; `None` if no moving object can be seen from it.
    pub fn build(
        movers: &[Mover],
        from: Event,
        light_travel_time: bool,
        hide_models: bool,
    ) -> Option<Tlas> {
        let mut boxes = Vec::new();
        let mut entries = Vec::new();
        for (i, m) in movers.iter().enumerate() {
            if hide_models && m.traveller_model {
                continue;
            }
            for (j, p) in m.line.pieces.iter().enumerate() {
                let Some((centre, radius)) = retarded_ball(m, p, from, light_travel_time) else {
                    continue;
                };
                // In f32, padded by its rounding and capped to stay finite.
                let pad = radius * (1.0 + 1e-5) + 1e-5 * (centre - from.x).abs().max_element();
                let c = centre.as_vec3a();
                let r = Vec3A::splat(pad.min(1e30) as f32);
                boxes.push(Aabb::new(c - r, c + r));
                entries.push((i as u32, j as u32));
            }
        }
        if boxes.is_empty() {
            return None;
        }
        let bvh = build_cwbvh(
            &boxes,
            BvhBuildParams::fast_build(),
            &mut Duration::default(),
        );
        Some(Tlas { bvh, entries })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_delay_solves_the_light_cone_equation_on_both_branches() {
        for (r0, v) in [
            (DVec3::new(3.0, 1.0, -10.0), DVec3::new(0.9, 0.0, 0.0)),
            (DVec3::new(-3.0, 1.0, -10.0), DVec3::new(0.9, 0.0, 0.0)),
            (DVec3::new(0.0, 0.0, -10.0), DVec3::new(0.0, 0.0, 0.6)),
        ] {
            let omb2 = 1.0 - v.length_squared();
            let tau = light_cone_delay(r0, v, omb2);
            assert!(tau > 0.0);
            assert!(((r0 - v * tau).length() - tau).abs() < 1e-12 * tau);
        }
    }
}
