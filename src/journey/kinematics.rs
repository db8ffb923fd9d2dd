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

/// A speed profile given as (world time, rapidity) keys: the rapidity is linear in world time
/// between keys and constant before the first and after the last (from rest when the first
/// key is β = 0). Distance and proper time have closed forms on each piece, with
/// η(t) = η_a + b(t − t_a): s = (c/b)[ln cosh η]_a^t, τ = (1/b)[gd η]_a^t, gd η = 2 atan tanh(η/2)
/// the Gudermannian; for b = 0, s = c tanh(η_a)Δt and τ = Δt/cosh η_a.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedKeys {
    /// (world time since the start, s; rapidity), times increasing, the first at t ≥ 0.
    keys: Vec<(f64, f64)>,
    speed_of_light: f64,
    /// World time, distance and proper time at each key, from the start (t = 0).
    knots: Vec<(f64, f64, f64)>,
}

/// ln cosh x without overflow: |x| + ln(1 + e^{−2|x|}) − ln 2.
fn ln_cosh(x: f64) -> f64 {
    let a = x.abs();
    a + (-2.0 * a).exp().ln_1p() - std::f64::consts::LN_2
}

/// The Gudermannian gd x = 2 atan(tanh(x/2)) and its inverse 2 atanh(tan(y/2)).
fn gd(x: f64) -> f64 {
    2.0 * (0.5 * x).tanh().atan()
}
fn gd_inv(y: f64) -> f64 {
    2.0 * (0.5 * y).tan().atanh()
}

impl SpeedKeys {
    /// From (time, rapidity) keys; `None` unless the times increase from t ≥ 0.
    pub fn new(mut keys: Vec<(f64, f64)>, speed_of_light: f64) -> Option<Self> {
        if keys.is_empty() || keys[0].0 < 0.0 || keys.windows(2).any(|w| w[1].0 <= w[0].0) {
            return None;
        }
        if keys[0].0 > 0.0 {
            // Constant at the first key's rapidity from the start.
            keys.insert(0, (0.0, keys[0].1));
        }
        let mut p = SpeedKeys {
            keys,
            speed_of_light,
            knots: vec![(0.0, 0.0, 0.0)],
        };
        for i in 1..p.keys.len() {
            let (_, s, tau) = p.piece_to(i - 1, p.keys[i].0);
            p.knots.push((p.keys[i].0, s, tau));
        }
        Some(p)
    }

    /// Rapidity, distance and proper time at world time `t` on piece `i` (which starts at
    /// key i and runs to key i + 1, or for ever after the last key).
    fn piece_to(&self, i: usize, t: f64) -> (f64, f64, f64) {
        let c = self.speed_of_light;
        let (t_a, eta_a) = self.keys[i];
        let (s_a, tau_a) = self.knots.get(i).map_or((0.0, 0.0), |k| (k.1, k.2));
        let b = match self.keys.get(i + 1) {
            Some(&(t_b, eta_b)) => (eta_b - eta_a) / (t_b - t_a),
            None => 0.0,
        };
        let dt = t - t_a;
        let eta = eta_a + b * dt;
        if b.abs() < 1e-12 {
            (
                eta_a,
                s_a + c * eta_a.tanh() * dt,
                tau_a + dt / eta_a.cosh(),
            )
        } else {
            (
                eta,
                s_a + c / b * (ln_cosh(eta) - ln_cosh(eta_a)),
                tau_a + (gd(eta) - gd(eta_a)) / b,
            )
        }
    }

    /// The piece holding world time `t`.
    fn piece_of(&self, t: f64) -> usize {
        self.keys.partition_point(|k| k.0 <= t).saturating_sub(1)
    }

    /// The instant at world time `t` (≥ 0).
    pub fn at_world_time(&self, t: f64) -> Instant {
        let t = t.max(0.0);
        let (eta, s, tau) = self.piece_to(self.piece_of(t), t);
        Instant {
            world_time: t,
            proper_time: tau,
            distance: s,
            rapidity: eta,
        }
    }

    /// The instant at proper time `tau` (≥ 0).
    pub fn at_proper_time(&self, tau: f64) -> Instant {
        let tau = tau.max(0.0);
        let i = self.knots.partition_point(|k| k.2 <= tau).saturating_sub(1);
        let (t_a, eta_a) = self.keys[i];
        let tau_a = self.knots[i].2;
        let b = match self.keys.get(i + 1) {
            Some(&(t_b, eta_b)) => (eta_b - eta_a) / (t_b - t_a),
            None => 0.0,
        };
        let t = if b.abs() < 1e-12 {
            t_a + (tau - tau_a) * eta_a.cosh()
        } else {
            let eta = gd_inv(gd(eta_a) + b * (tau - tau_a));
            t_a + (eta - eta_a) / b
        };
        self.at_world_time(t)
    }
}

/// The thesis's slowed light: a speed v(t) in scene units per second and a speed of light
/// c(t), both keyed at world times and linear between keys (held outside), so that β = v/c
/// changes as either does. World-frame distance is ∫v dt (exact: trapezoids on linear
/// pieces); proper time ∫√(1 − v²/c²) dt by Simpson's rule on 256 steps per piece.
#[derive(Clone, Debug, PartialEq)]
pub struct SlowLight {
    speeds: Vec<(f64, f64)>,
    light: Vec<(f64, f64)>,
    /// (t, s, τ) at every piece boundary and sub-step, from t = 0.
    table: Vec<(f64, f64, f64)>,
}

/// A keyed value at `t`: linear between keys, held outside.
fn keyed(keys: &[(f64, f64)], t: f64) -> f64 {
    let i = keys.partition_point(|k| k.0 <= t);
    match (i.checked_sub(1).map(|j| keys[j]), keys.get(i)) {
        (Some((ta, a)), Some(&(tb, b))) => a + (b - a) * (t - ta) / (tb - ta),
        (Some((_, a)), None) => a,
        (None, Some(&(_, b))) => b,
        (None, None) => 0.0,
    }
}

impl SlowLight {
    /// From keyed speeds and speeds of light (times increasing from ≥ 0); `None` if the times
    /// do not increase or the speed reaches the speed of light anywhere (it is linear
    /// between the merged keys, so checking them is enough).
    pub fn new(speeds: Vec<(f64, f64)>, light: Vec<(f64, f64)>) -> Option<Self> {
        let increasing = |k: &[(f64, f64)]| {
            !k.is_empty() && k[0].0 >= 0.0 && k.windows(2).all(|w| w[1].0 > w[0].0)
        };
        if !increasing(&speeds) || !increasing(&light) {
            return None;
        }
        let mut knots: Vec<f64> = speeds.iter().chain(&light).map(|k| k.0).collect();
        knots.push(0.0);
        knots.sort_by(f64::total_cmp);
        knots.dedup();
        let beta = |t: f64| keyed(&speeds, t) / keyed(&light, t);
        if knots.iter().any(|&t| {
            let ok = keyed(&light, t) > 0.0 && beta(t).abs() < 1.0 && keyed(&speeds, t) >= 0.0;
            !ok
        }) {
            return None;
        }
        let mut table = vec![(0.0, 0.0, 0.0)];
        let dilation = |t: f64| (1.0 - beta(t).powi(2)).max(0.0).sqrt();
        for w in knots.windows(2) {
            const STEPS: usize = 256;
            let h = (w[1] - w[0]) / STEPS as f64;
            for k in 0..STEPS {
                let (t0, s0, tau0) = *table.last().expect("starts with t = 0");
                let t1 = w[0] + h * (k + 1) as f64;
                let s1 = s0 + 0.5 * h * (keyed(&speeds, t0) + keyed(&speeds, t1));
                let tau1 = tau0
                    + h / 6.0 * (dilation(t0) + 4.0 * dilation(0.5 * (t0 + t1)) + dilation(t1));
                table.push((t1, s1, tau1));
            }
        }
        Some(SlowLight {
            speeds,
            light,
            table,
        })
    }

    /// The speed of light at world time `t`.
    pub fn light_at(&self, t: f64) -> f64 {
        keyed(&self.light, t)
    }

    /// The instant at world time `t` (≥ 0).
    pub fn at_world_time(&self, t: f64) -> Instant {
        let t = t.max(0.0);
        let i = self.table.partition_point(|e| e.0 <= t).max(1);
        let (t0, s0, tau0) = self.table[i - 1];
        let v = |t: f64| keyed(&self.speeds, t);
        let beta = v(t) / self.light_at(t);
        // Within one sub-step (or beyond the table, where v and c are constant).
        let dt = t - t0;
        let s = s0 + 0.5 * dt * (v(t0) + v(t));
        let dil = |t: f64| (1.0 - (v(t) / self.light_at(t)).powi(2)).max(0.0).sqrt();
        let tau = tau0 + 0.5 * dt * (dil(t0) + dil(t));
        Instant {
            world_time: t,
            proper_time: tau,
            distance: s,
            rapidity: beta.atanh(),
        }
    }

    /// The instant at proper time `tau` (≥ 0), by bisection on world time.
    pub fn at_proper_time(&self, tau: f64) -> Instant {
        let (mut lo, mut hi) = (0.0, 1.0);
        while self.at_world_time(hi).proper_time < tau && hi < 1e300 {
            hi *= 2.0;
        }
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if self.at_world_time(mid).proper_time < tau {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        self.at_world_time(0.5 * (lo + hi))
    }
}

/// How the traveller's speed changes: constant proper acceleration, keyed speeds, or keyed
/// speeds with a keyed speed of light.
#[derive(Clone, Debug, PartialEq)]
pub enum Kinematics {
    Accelerate(Profile),
    Keyed(SpeedKeys),
    SlowLight(SlowLight),
}

impl Kinematics {
    /// The speed of light the world times are measured with (scene units per second; for
    /// slowed light, its value at the start).
    pub fn speed_of_light(&self) -> f64 {
        match self {
            Kinematics::Accelerate(p) => p.speed_of_light,
            Kinematics::Keyed(k) => k.speed_of_light,
            Kinematics::SlowLight(l) => l.light_at(0.0),
        }
    }

    /// The speed of light at world time `t` (s): constant unless light is slowed by keys.
    pub fn speed_of_light_at(&self, t: f64) -> f64 {
        match self {
            Kinematics::SlowLight(l) => l.light_at(t),
            _ => self.speed_of_light(),
        }
    }
    pub fn at_world_time(&self, t: f64) -> Instant {
        match self {
            Kinematics::Accelerate(p) => p.at_world_time(t),
            Kinematics::Keyed(k) => k.at_world_time(t),
            Kinematics::SlowLight(l) => l.at_world_time(t),
        }
    }
    pub fn at_proper_time(&self, tau: f64) -> Instant {
        match self {
            Kinematics::Accelerate(p) => p.at_proper_time(tau),
            Kinematics::Keyed(k) => k.at_proper_time(tau),
            Kinematics::SlowLight(l) => l.at_proper_time(tau),
        }
    }
}

#[cfg(test)]
mod keyed_tests {
    use super::*;

    /// Keyed speeds against midpoint integration of ds = c tanh η dt, dτ = dt/cosh η.
    #[test]
    fn keyed_speeds_match_numerical_integration_and_invert() {
        let keys = vec![(0.0, 0.0), (2.0, 1.5), (5.0, 1.5), (6.0, 0.3)];
        let p = SpeedKeys::new(keys.clone(), 3.0).unwrap();
        let eta_at = |t: f64| {
            let i = keys.partition_point(|k| k.0 <= t).saturating_sub(1);
            match keys.get(i + 1) {
                Some(&(tb, eb)) => {
                    keys[i].1 + (eb - keys[i].1) * (t - keys[i].0) / (tb - keys[i].0)
                }
                None => keys[i].1,
            }
        };
        let (mut s, mut tau) = (0.0, 0.0);
        let dt = 1e-5;
        let n = 800_000;
        for i in 0..n {
            let eta = eta_at((i as f64 + 0.5) * dt);
            s += 3.0 * eta.tanh() * dt;
            tau += dt / eta.cosh();
        }
        let at = p.at_world_time(n as f64 * dt);
        assert!(
            (at.distance / s - 1.0).abs() < 1e-8,
            "{} vs {s}",
            at.distance
        );
        assert!(
            (at.proper_time / tau - 1.0).abs() < 1e-8,
            "{} vs {tau}",
            at.proper_time
        );
        assert!((at.rapidity - 0.3).abs() < 1e-12);
        for t in [0.5, 2.0, 3.7, 5.5, 7.0, 20.0] {
            let i = p.at_world_time(t);
            let back = p.at_proper_time(i.proper_time);
            assert!(
                (back.world_time - t).abs() < 1e-9 * t.max(1.0),
                "{t}: {}",
                back.world_time
            );
        }
        assert!(SpeedKeys::new(vec![(1.0, 0.1), (0.5, 0.2)], 1.0).is_none());
    }

    /// Slowed light: constant v and c give β = v/c, s = vt and τ = t/γ exactly; a linear v
    /// gives s = ∫v dt; speeds at or above c are refused.
    #[test]
    fn slowed_light_kinematics() {
        let l = SlowLight::new(vec![(0.0, 6.0)], vec![(0.0, 10.0)]).unwrap();
        let i = l.at_world_time(5.0);
        assert!((i.rapidity - 0.6f64.atanh()).abs() < 1e-12);
        assert!((i.distance - 30.0).abs() < 1e-9 && (i.proper_time - 4.0).abs() < 1e-9);
        // Light slows from 10 to 5 while the speed rises from 0 to 4: β = 0.8 at t = 2.
        let l =
            SlowLight::new(vec![(0.0, 0.0), (2.0, 4.0)], vec![(0.0, 10.0), (2.0, 5.0)]).unwrap();
        let i = l.at_world_time(2.0);
        assert!((i.rapidity - 0.8f64.atanh()).abs() < 1e-12);
        assert!((i.distance - 4.0).abs() < 1e-9);
        let back = l.at_proper_time(i.proper_time);
        assert!((back.world_time - 2.0).abs() < 1e-9);
        assert!(
            SlowLight::new(vec![(0.0, 0.0), (2.0, 5.0)], vec![(0.0, 10.0), (2.0, 5.0)]).is_none()
        );
    }
}
