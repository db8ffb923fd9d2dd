//! A pure Lorentz boost, stored as unit axis + rapidity η (docs/physics.md §0, §4.3).
//!
//! β, γ and 1−β are derived from η on demand and never stored: in f64, β = 1−1e-12 already
//! costs 1e-5 relative error in γ and D if β is the source of truth (docs/physics.md §4.1). Every
//! formula here is the half-angle ("stable") form of docs/physics.md §1.3–§1.4, which stays within a
//! few ulps for every angle, including rays exactly along ±axis, and for every η up to
//! [`MAX_RAPIDITY`].

use super::{ObserverDir, WorldDir};
use glam::DVec3;

/// The largest rapidity accepted: e^η must stay finite in f64 (e^709.78 overflows). It is far
/// beyond any physical interest: 1−β = 2e-304 is reached at η ≈ 350.
pub const MAX_RAPIDITY: f64 = 700.0;

/// Why a speed could not be turned into a [`Boost`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpeedError {
    #[error("expected a finite number, found {0}")]
    NotFinite(f64),
    #[error("beta = v/c must satisfy 0 <= beta < 1 (the speed of light is the limit), found {0}")]
    Beta(f64),
    #[error("gamma must be >= 1 (gamma = 1 is rest), found {0}")]
    Gamma(f64),
    #[error("rapidity must satisfy 0 <= rapidity <= {MAX_RAPIDITY}, found {0}")]
    Rapidity(f64),
    #[error(
        "one_minus_beta must satisfy 0 < one_minus_beta <= 1 (0 would be the speed of light), found {0}"
    )]
    OneMinusBeta(f64),
    #[error("speed must satisfy 0 <= speed < speed_of_light = {c}, found {v}")]
    Speed { v: f64, c: f64 },
    #[error("speed_of_light must be a positive finite number, found {0}")]
    SpeedOfLight(f64),
    #[error("the direction of motion must be a non-zero finite vector, found {0}")]
    Axis(DVec3),
}

/// A pure boost: the velocity of one frame relative to another, as `axis` (unit) and rapidity
/// η ≥ 0 (β = tanh η). Used for the observer: `axis` is the observer's direction of motion in
/// the world frame, and the boost maps world-frame quantities to the observer frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Boost {
    axis: DVec3,
    rapidity: f64,
    /// e^{+η} = γ(1+β), cached because every aberration uses it.
    exp_pos: f64,
    /// e^{−η} = γ(1−β) = sqrt((1−β)/(1+β)).
    exp_neg: f64,
}

impl Boost {
    /// No motion: every transform is the identity, bit for bit.
    pub const IDENTITY: Boost = Boost {
        axis: DVec3::Z,
        rapidity: 0.0,
        exp_pos: 1.0,
        exp_neg: 1.0,
    };

    /// From the rapidity η = atanh β.
    pub fn from_rapidity(axis: DVec3, rapidity: f64) -> Result<Self, SpeedError> {
        if !rapidity.is_finite() {
            return Err(SpeedError::NotFinite(rapidity));
        }
        if !(0.0..=MAX_RAPIDITY).contains(&rapidity) {
            return Err(SpeedError::Rapidity(rapidity));
        }
        let axis = unit_axis(axis)?;
        Ok(Boost {
            axis,
            rapidity,
            exp_pos: rapidity.exp(),
            exp_neg: (-rapidity).exp(),
        })
    }

    /// From β = v/c. For β ≥ ½, 1−β is exact in floating point (Sterbenz), so the boost is built
    /// from it; below ½, atanh is accurate.
    pub fn from_beta(axis: DVec3, beta: f64) -> Result<Self, SpeedError> {
        if !beta.is_finite() {
            return Err(SpeedError::NotFinite(beta));
        }
        if !(0.0..1.0).contains(&beta) {
            return Err(SpeedError::Beta(beta));
        }
        if beta >= 0.5 {
            Self::from_one_minus_beta(axis, 1.0 - beta)
        } else {
            Self::from_rapidity(axis, beta.atanh())
        }
    }

    /// From δ = 1−β given exactly, so that speeds within 1e-15 of c are represented without loss:
    /// η = ½ ln((2−δ)/δ) (docs/physics.md §4.3).
    pub fn from_one_minus_beta(axis: DVec3, one_minus_beta: f64) -> Result<Self, SpeedError> {
        let delta = one_minus_beta;
        if !delta.is_finite() {
            return Err(SpeedError::NotFinite(delta));
        }
        if !(delta > 0.0 && delta <= 1.0) {
            return Err(SpeedError::OneMinusBeta(delta));
        }
        let rapidity = if delta >= 0.5 {
            // β = 1−δ is exact here (Sterbenz), and atanh is accurate for small β.
            (1.0 - delta).atanh()
        } else {
            0.5 * ((2.0 - delta) / delta).ln()
        };
        Self::from_rapidity(axis, rapidity)
    }

    /// From the Lorentz factor γ = cosh η.
    pub fn from_gamma(axis: DVec3, gamma: f64) -> Result<Self, SpeedError> {
        if !gamma.is_finite() {
            return Err(SpeedError::NotFinite(gamma));
        }
        if gamma < 1.0 {
            return Err(SpeedError::Gamma(gamma));
        }
        // std's acosh is ln(γ + sqrt(γ−1)·sqrt(γ+1)): no overflow and no cancellation.
        Self::from_rapidity(axis, gamma.acosh())
    }

    /// From a speed v in scene units and the scene's speed of light c (the thesis lets light be
    /// slowed down). For v ≥ c/2 the difference c−v is exact (Sterbenz), so 1−β = (c−v)/c.
    pub fn from_speed(axis: DVec3, speed: f64, speed_of_light: f64) -> Result<Self, SpeedError> {
        let (v, c) = (speed, speed_of_light);
        if !(c.is_finite() && c > 0.0) {
            return Err(SpeedError::SpeedOfLight(c));
        }
        if !v.is_finite() {
            return Err(SpeedError::NotFinite(v));
        }
        if !(0.0..c).contains(&v) {
            return Err(SpeedError::Speed { v, c });
        }
        if v >= 0.5 * c {
            Self::from_one_minus_beta(axis, (c - v) / c)
        } else {
            Self::from_beta(axis, v / c)
        }
    }

    /// The unit direction of motion.
    pub fn axis(&self) -> DVec3 {
        self.axis
    }
    /// η = atanh β.
    pub fn rapidity(&self) -> f64 {
        self.rapidity
    }
    /// β = tanh η.
    pub fn beta(&self) -> f64 {
        self.rapidity.tanh()
    }
    /// 1−β = 2e^{−η}/(e^{η}+e^{−η}), without cancellation.
    pub fn one_minus_beta(&self) -> f64 {
        2.0 * self.exp_neg / (self.exp_pos + self.exp_neg)
    }
    /// γ = cosh η.
    pub fn gamma(&self) -> f64 {
        self.rapidity.cosh()
    }
    /// True when the boost is the identity, in which case every map returns its input unchanged.
    pub fn is_identity(&self) -> bool {
        self.rapidity == 0.0
    }

    /// The inverse boost (the world's velocity seen from the observer).
    pub fn inverse(&self) -> Boost {
        Boost {
            axis: -self.axis,
            ..*self
        }
    }

    /// Observer → world aberration of a viewing direction, and the Doppler factor
    /// D = ν_obs/ν_world of the light arriving from it (docs/physics.md §1.3, "observer → world";
    /// thesis eq. 2.4 in its stable vector form): with c'², s'² the half-angle terms of d',
    /// Q = e^{−η}c'² + e^{η}s'² = 1/D and d = [d'⊥ + (e^{−η}c'² − e^{η}s'²) n] / Q.
    #[inline]
    pub fn observer_to_world(&self, dir: ObserverDir) -> (WorldDir, f64) {
        if self.is_identity() {
            return (WorldDir::new_unchecked(dir.get()), 1.0);
        }
        // The same half-angle form as `HalfAngles`, with its one division folded into Q's, so
        // the per-pixel map costs one division: with t = 2(1 ± z) the half-angle terms are
        // (t/4, ρ²/t) or (ρ²/t, t/4), and Q·t = e^{∓η}·(t²/4 or ρ²) + e^{±η}·(ρ² or t²/4),
        // a sum of positive terms as before.
        let (z, perp, rho2) = split(self.axis, dir.get());
        let (cos2_t, sin2_t, t) = if z >= 0.0 {
            let t = 2.0 * (1.0 + z);
            (0.25 * t * t, rho2, t)
        } else {
            let t = 2.0 * (1.0 - z);
            (rho2, 0.25 * t * t, t)
        };
        let a = self.exp_neg * cos2_t;
        let b = self.exp_pos * sin2_t;
        let inv = 1.0 / (a + b);
        // D = 1/Q = t/(Q·t); d = [d'⊥ + (e^{−η}c'² − e^{η}s'²) n] · D.
        let doppler = t * inv;
        let world = perp * doppler + self.axis * ((a - b) * inv);
        (WorldDir::new_unchecked(world), doppler)
    }

    /// [`Boost::observer_to_world`] computed entirely in f32, as a GPU shader or an f32 ray
    /// generator would: the same stable formula, only the precision differs. Kept to measure
    /// what f64 buys at extreme speeds (docs/physics.md §4.1); the renderer uses the f64 form.
    pub fn observer_to_world_f32(&self, dir: glam::Vec3) -> (glam::Vec3, f32) {
        let axis = self.axis.as_vec3();
        let (en, ep) = (self.exp_neg as f32, self.exp_pos as f32);
        let z = dir.dot(axis);
        let perp = dir - axis * z;
        let rho2 = perp.length_squared();
        let (cos2_t, sin2_t, t) = if z >= 0.0 {
            let t = 2.0 * (1.0 + z);
            (0.25 * t * t, rho2, t)
        } else {
            let t = 2.0 * (1.0 - z);
            (rho2, 0.25 * t * t, t)
        };
        let (a, b) = (en * cos2_t, ep * sin2_t);
        let inv = 1.0 / (a + b);
        let doppler = t * inv;
        let world = perp * doppler + axis * ((a - b) * inv);
        (world.normalize_or(axis), doppler)
    }

    /// World → observer aberration (docs/physics.md §1.3, stable form; thesis eq. 2.3):
    /// D = e^{η}c² + e^{−η}s², d' = [d⊥ + (e^{η}c² − e^{−η}s²) n] / D.
    #[inline]
    pub fn world_to_observer(&self, dir: WorldDir) -> (ObserverDir, f64) {
        if self.is_identity() {
            return (ObserverDir::new_unchecked(dir.get()), 1.0);
        }
        let h = HalfAngles::of(self.axis, dir.get());
        let doppler = self.exp_pos * h.cos2 + self.exp_neg * h.sin2;
        let along = self.exp_pos * h.cos2 - self.exp_neg * h.sin2;
        let obs = (h.perp + self.axis * along) * (1.0 / doppler);
        (ObserverDir::new_unchecked(obs), doppler)
    }

    /// D for light seen along a world-frame viewing direction: e^{η}cos²(θ/2) + e^{−η}sin²(θ/2),
    /// a sum of positive terms (docs/physics.md §1.4).
    #[inline]
    pub fn doppler_world(&self, dir: WorldDir) -> f64 {
        let h = HalfAngles::of(self.axis, dir.get());
        self.exp_pos * h.cos2 + self.exp_neg * h.sin2
    }

    /// D for light seen along an observer-frame viewing direction:
    /// 1 / (e^{−η}cos²(θ'/2) + e^{η}sin²(θ'/2)) (docs/physics.md §1.4).
    #[inline]
    pub fn doppler_observer(&self, dir: ObserverDir) -> f64 {
        let h = HalfAngles::of(self.axis, dir.get());
        1.0 / (self.exp_neg * h.cos2 + self.exp_pos * h.sin2)
    }

    /// ln D for an observer-frame direction, finite for every η ≤ [`MAX_RAPIDITY`]:
    /// −ln(e^{−η}c'² + e^{η}s'²) as a log-sum-exp, so nothing overflows.
    pub fn log_doppler_observer(&self, dir: ObserverDir) -> f64 {
        let h = HalfAngles::of(self.axis, dir.get());
        let a = -self.rapidity + h.cos2.ln();
        let b = self.rapidity + h.sin2.ln();
        let (hi, lo) = if a >= b { (a, b) } else { (b, a) };
        if lo == f64::NEG_INFINITY {
            return -hi;
        }
        -(hi + (lo - hi).exp().ln_1p())
    }
}

/// cos²(θ/2), sin²(θ/2) and the transverse part of a unit vector about `axis`, computed from
/// the transverse components so that both stay accurate near θ = 0 and θ = π (docs/physics.md §1.3;
/// `|d ∓ n|²/4` would lose everything to one ulp of error in the axial component).
struct HalfAngles {
    cos2: f64,
    sin2: f64,
    perp: DVec3,
}

impl HalfAngles {
    #[inline]
    fn of(axis: DVec3, d: DVec3) -> Self {
        let (z, perp, rho2) = split(axis, d);
        let (cos2, sin2) = if z >= 0.0 {
            ((1.0 + z) * 0.5, rho2 / (2.0 * (1.0 + z)))
        } else {
            (rho2 / (2.0 * (1.0 - z)), (1.0 - z) * 0.5)
        };
        HalfAngles { cos2, sin2, perp }
    }
}

/// The axial component z = d·n, the transverse part d⊥ and |d⊥|² of `d` about unit `axis`.
///
/// After one Gram–Schmidt pass d⊥ keeps an axial residue of about ε·|d|. That is harmless for
/// world → observer (d⊥ is divided by D) but observer → world multiplies d⊥ by D: with η = 17
/// and d exactly along a non-coordinate axis, one pass left 6e-9 of error in the axial
/// component (found by the property tests). Since D ≤ min(4/(e^η ρ²), 2e^η) ≤ 2√2/ρ, the
/// residue costs at most 6e-13 while ρ² ≥ 1e-6; below that (within 1e-3 rad of the axis) a
/// second pass removes it ("twice is enough", Giraud et al. 2005). The branch is rarely taken.
#[inline]
fn split(axis: DVec3, d: DVec3) -> (f64, DVec3, f64) {
    let z = d.dot(axis);
    let perp = d - axis * z;
    let rho2 = perp.length_squared();
    if rho2 >= 1e-6 {
        return (z, perp, rho2);
    }
    let perp = perp - axis * perp.dot(axis);
    (z, perp, perp.length_squared())
}

fn unit_axis(axis: DVec3) -> Result<DVec3, SpeedError> {
    axis.try_normalize().ok_or(SpeedError::Axis(axis))
}
