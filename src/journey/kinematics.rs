//! Motion along a journey: constant proper acceleration from rest up to a top rapidity, then
//! coasting — the hyperbolic motion of relativity in closed form (c in scene units):
//! rapidity η = ατ/c grows linearly with proper time τ, world time t = (c/α) sinh η and
//! distance s = (c²/α)(cosh η − 1) (e.g. Rindler, *Relativity: Special, General and
//! Cosmological*, §3.8). After η reaches η_max the traveller coasts at β = tanh η_max.

/// One instant of the traveller's motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Instant {
    /// World (scene-frame) time since the start, s.
    pub world_time: f64,
    /// The traveller's proper time since the start, s.
    pub proper_time: f64,
    /// Distance travelled along the path, scene units.
    pub distance: f64,
    /// Rapidity η = atanh β.
    pub rapidity: f64,
}

/// Constant proper acceleration `acceleration` from rest to `max_rapidity`, then coasting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Profile {
    pub acceleration: f64,
    pub max_rapidity: f64,
    pub speed_of_light: f64,
}

impl Profile {
    /// Proper time at which the top speed is reached.
    fn tau1(&self) -> f64 {
        self.speed_of_light * self.max_rapidity / self.acceleration
    }

    /// The instant at proper time `tau` (≥ 0).
    pub fn at_proper_time(&self, tau: f64) -> Instant {
        let (a, c) = (self.acceleration, self.speed_of_light);
        let tau1 = self.tau1();
        let eta = (a * tau / c).min(self.max_rapidity);
        let (t1, s1) = (
            c / a * self.max_rapidity.sinh(),
            c * c / a * (self.max_rapidity.cosh() - 1.0),
        );
        if tau <= tau1 {
            // cosh η − 1 = 2 sinh²(η/2): no cancellation at small η.
            let s = c * c / a * 2.0 * (eta / 2.0).sinh().powi(2);
            Instant {
                world_time: c / a * eta.sinh(),
                proper_time: tau,
                distance: s,
                rapidity: eta,
            }
        } else {
            let dt = (tau - tau1) * self.max_rapidity.cosh();
            Instant {
                world_time: t1 + dt,
                proper_time: tau,
                distance: s1 + c * self.max_rapidity.tanh() * dt,
                rapidity: self.max_rapidity,
            }
        }
    }

    /// The instant at world time `t` (≥ 0).
    pub fn at_world_time(&self, t: f64) -> Instant {
        let (a, c) = (self.acceleration, self.speed_of_light);
        let t1 = c / a * self.max_rapidity.sinh();
        let tau = if t <= t1 {
            c / a * (a * t / c).asinh()
        } else {
            self.tau1() + (t - t1) / self.max_rapidity.cosh()
        };
        self.at_proper_time(tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Integrates dt = γ dτ, ds = cβ dt, dη = (α/c) dτ numerically (midpoint rule) and compares
    /// with the closed forms.
    #[test]
    fn closed_forms_match_numerical_integration() {
        let p = Profile {
            acceleration: 9.81,
            max_rapidity: 2.0,
            speed_of_light: 30.0,
        };
        let (mut t, mut s, mut eta) = (0.0, 0.0, 0.0f64);
        let dtau = 1e-4;
        for i in 0..100_000 {
            let tau = i as f64 * dtau;
            let mid = ((tau + 0.5 * dtau) * p.acceleration / p.speed_of_light).min(p.max_rapidity);
            t += mid.cosh() * dtau;
            s += p.speed_of_light * mid.sinh() * dtau; // cβγ dτ = c sinh η dτ
            eta = ((tau + dtau) * p.acceleration / p.speed_of_light).min(p.max_rapidity);
        }
        let exact = p.at_proper_time(100_000.0 * dtau);
        assert!(
            (exact.world_time / t - 1.0).abs() < 1e-6,
            "{} vs {t}",
            exact.world_time
        );
        assert!(
            (exact.distance / s - 1.0).abs() < 1e-6,
            "{} vs {s}",
            exact.distance
        );
        assert!((exact.rapidity - eta).abs() < 1e-12);
    }

    #[test]
    fn rapidity_grows_linearly_with_proper_time_and_world_time_inverts() {
        let p = Profile {
            acceleration: 2.0,
            max_rapidity: 5.3,
            speed_of_light: 1.0,
        };
        for tau in [0.0, 0.1, 1.0, 2.0, 2.6] {
            let i = p.at_proper_time(tau);
            assert!((i.rapidity - 2.0 * tau).abs() < 1e-12);
            let back = p.at_world_time(i.world_time);
            assert!((back.proper_time - tau).abs() < 1e-9 * tau.max(1.0));
        }
        // Coasting at the top speed after τ₁ = 2.65.
        let late = p.at_proper_time(10.0);
        assert_eq!(late.rapidity, 5.3);
        assert!((p.at_world_time(late.world_time).distance / late.distance - 1.0).abs() < 1e-12);
    }
}
