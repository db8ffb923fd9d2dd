//! Events and full Lorentz transformations (docs/physics.md §5.1–§5.2).
//!
//! Time is measured in length units (c = 1): an event is (t, x) with t in scene units of
//! light-travel distance. A [`Lorentz`] is a 4×4 matrix acting on `DVec4(x, y, z, t)` (glam's
//! w slot holds time), so that boosts compose by multiplication and a boost followed by a boost
//! in another direction shows its Thomas–Wigner rotation ([`Lorentz::decompose`]).
//!
//! The renderer moves *directions* between frames with [`Boost`]'s stable half-angle forms
//! (exact near ±axis for any speed); the matrices here carry *events* (positions and times),
//! where there is no cancellation to fear, and serve as the independent reference that the
//! direction pipeline is tested against.

use super::Boost;
use glam::{DMat3, DMat4, DVec3, DVec4};

/// A spacetime event in some frame: time t (length units, c = 1) and position x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    pub t: f64,
    pub x: DVec3,
}

impl Event {
    pub const ORIGIN: Event = Event {
        t: 0.0,
        x: DVec3::ZERO,
    };

    pub fn new(t: f64, x: DVec3) -> Self {
        Event { t, x }
    }

    /// The event `mu` back along the past light cone in viewing direction `dir` (unit): light
    /// that reaches this event from direction `dir` left (t − μ, x + μ·dir) (docs/physics.md §5.1).
    #[inline]
    pub fn back_along(self, dir: DVec3, mu: f64) -> Event {
        Event {
            t: self.t - mu,
            x: self.x + dir * mu,
        }
    }

    fn to_vec4(self) -> DVec4 {
        self.x.extend(self.t)
    }

    fn from_vec4(v: DVec4) -> Self {
        Event {
            t: v.w,
            x: v.truncate(),
        }
    }
}

impl std::ops::Sub for Event {
    type Output = Event;
    fn sub(self, o: Event) -> Event {
        Event {
            t: self.t - o.t,
            x: self.x - o.x,
        }
    }
}

/// A homogeneous Lorentz transformation: the coordinates of events (or 4-vectors) in one frame
/// from their coordinates in another.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lorentz(pub DMat4);

impl std::ops::Mul for Lorentz {
    type Output = Lorentz;
    /// `a * b` applies `b` first.
    fn mul(self, b: Lorentz) -> Lorentz {
        Lorentz(self.0 * b.0)
    }
}

impl Lorentz {
    pub const IDENTITY: Lorentz = Lorentz(DMat4::IDENTITY);

    /// The coordinates in the frame that moves with `boost`'s velocity β·n (axes parallel):
    /// t′ = γ(t − β n·x), x′ = x + (γ−1)(n·x) n − γβ n t. With β·γ = sinh η and γ = cosh η
    /// the entries are formed from the rapidity, never from 1−β.
    pub fn boost(boost: &Boost) -> Lorentz {
        let n = boost.axis();
        let eta = boost.rapidity();
        let (gamma, gb) = (eta.cosh(), eta.sinh());
        // (γ−1) = 2 sinh²(η/2), without cancellation at small η.
        let gm1 = 2.0 * (0.5 * eta).sinh().powi(2);
        let spatial = DMat3::IDENTITY + DMat3::from_cols(n * n.x, n * n.y, n * n.z) * gm1;
        Lorentz(DMat4::from_cols(
            (spatial.x_axis).extend(-gb * n.x),
            (spatial.y_axis).extend(-gb * n.y),
            (spatial.z_axis).extend(-gb * n.z),
            (-gb * n).extend(gamma),
        ))
    }

    /// A rotation of the spatial axes (`rotation` is orthonormal), time untouched.
    pub fn rotation(rotation: DMat3) -> Lorentz {
        Lorentz(DMat4::from_cols(
            rotation.x_axis.extend(0.0),
            rotation.y_axis.extend(0.0),
            rotation.z_axis.extend(0.0),
            DVec4::W,
        ))
    }

    /// The inverse, Λ⁻¹ = η Λᵀ η with η = diag(−1, −1, −1, 1) in (x, y, z, t) order: exact,
    /// no matrix inversion.
    pub fn inverse(&self) -> Lorentz {
        let eta = DMat4::from_diagonal(DVec4::new(-1.0, -1.0, -1.0, 1.0));
        Lorentz(eta * self.0.transpose() * eta)
    }

    /// Transforms an event (or any 4-vector given as an event).
    pub fn apply(&self, e: Event) -> Event {
        Event::from_vec4(self.0 * e.to_vec4())
    }

    /// Transforms the past-directed null vector ℓ = (−1, d) of viewing direction `dir` and
    /// returns the viewing direction in the new frame with the frequency ratio ν_new/ν_old =
    /// −ℓ′⁰ (docs/physics.md §5.1 steps 3–4).
    pub fn view(&self, dir: DVec3) -> (DVec3, f64) {
        let l = self.apply(Event { t: -1.0, x: dir });
        (l.x / -l.t, -l.t)
    }

    /// Splits Λ = R · B into a pure boost B (the velocity of the new frame relative to the old,
    /// in old coordinates) followed by a spatial rotation R. For a composite of two boosts in
    /// different directions, R is their Thomas–Wigner rotation (docs/physics.md §5.2).
    pub fn decompose(&self) -> (DVec3, DMat3) {
        // The new frame's origin moves with 4-velocity u = Λ⁻¹ (0, 1) in the old frame.
        let u = self.inverse().0.w_axis;
        let velocity = u.truncate() / u.w;
        let speed = velocity.length();
        let boost = if speed > 0.0 {
            Boost::from_beta(velocity, speed.min(1.0 - f64::EPSILON)).unwrap_or(Boost::IDENTITY)
        } else {
            Boost::IDENTITY
        };
        let r = (*self * Lorentz::boost(&boost).inverse()).0;
        let rotation = DMat3::from_cols(
            r.x_axis.truncate(),
            r.y_axis.truncate(),
            r.z_axis.truncate(),
        );
        (velocity, rotation)
    }
}

/// The angle of a rotation matrix, from its trace (cos θ = (tr R − 1)/2), clamped to [0, π].
pub fn rotation_angle(r: DMat3) -> f64 {
    let tr = r.x_axis.x + r.y_axis.y + r.z_axis.z;
    ((tr - 1.0) * 0.5).clamp(-1.0, 1.0).acos()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b(v: DVec3) -> Boost {
        Boost::from_beta(v, v.length()).unwrap()
    }

    #[test]
    fn boost_preserves_the_interval_and_inverts() {
        let l = Lorentz::boost(&b(DVec3::new(0.3, -0.5, 0.6)));
        let e = Event::new(2.0, DVec3::new(1.0, -3.0, 0.5));
        let interval = |e: Event| e.t * e.t - e.x.length_squared();
        let e2 = l.apply(e);
        assert!((interval(e) - interval(e2)).abs() < 1e-12);
        let back = l.inverse().apply(e2);
        assert!((back.t - e.t).abs() < 1e-12 && (back.x - e.x).length() < 1e-12);
    }

    #[test]
    fn boost_moves_the_origin_at_its_velocity() {
        // The new frame's origin x' = 0 is the world line x = v t.
        let v = DVec3::new(0.0, 0.0, 0.8);
        let l = Lorentz::boost(&b(v));
        let e = l.apply(Event::new(5.0, v * 5.0));
        assert!(e.x.length() < 1e-12);
        // Its clock runs slow by γ = 5/3.
        assert!((e.t - 5.0 / (5.0 / 3.0)).abs() < 1e-12);
    }

    #[test]
    fn view_matches_the_stable_aberration() {
        let boost = b(DVec3::new(0.6, 0.0, 0.7));
        let l = Lorentz::boost(&boost);
        for d in [
            DVec3::X,
            DVec3::new(0.3, -0.4, 0.866).normalize(),
            -DVec3::Z,
        ] {
            let (dm, dopm) = l.view(d);
            let (ds, dops) = boost.world_to_observer(crate::relativity::WorldDir::new(d).unwrap());
            assert!((dm - ds.get()).length() < 1e-14, "{dm} vs {}", ds.get());
            assert!((dopm - dops).abs() < 1e-13 * dops);
        }
    }

    #[test]
    fn decompose_recovers_boost_and_rotation() {
        let v = DVec3::new(0.2, 0.5, -0.1);
        let r = DMat3::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.7);
        let l = Lorentz::rotation(r) * Lorentz::boost(&b(v));
        let (v2, r2) = l.decompose();
        assert!((v2 - v).length() < 1e-13);
        assert!((r2 - r).to_cols_array().iter().all(|x| x.abs() < 1e-13));
    }
}
