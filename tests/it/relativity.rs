//! The relativity module against the analytic cases of docs/physics.md §6 (T1–T3) and at the edges
//! of the parameter space (speeds within 1e-15 of c, rays exactly along ±motion).

use glam::DVec3;
use proptest::prelude::*;
use terrell::relativity::{Boost, ObserverDir, SpeedError, WorldDir};

const EPS: f64 = f64::EPSILON;

fn wdir(v: DVec3) -> WorldDir {
    WorldDir::new(v).unwrap()
}
fn odir(v: DVec3) -> ObserverDir {
    ObserverDir::new(v).unwrap()
}

/// The angle between two unit vectors, accurate for tiny angles (atan2 of |a×b| and a·b).
fn angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// A small deterministic generator (splitmix64) so statistical tests cannot flake.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// A uniformly distributed unit vector (Archimedes: z uniform, azimuth uniform).
    fn sphere(&mut self) -> DVec3 {
        let z = 2.0 * self.next() - 1.0;
        let phi = std::f64::consts::TAU * self.next();
        let r = (1.0 - z * z).max(0.0).sqrt();
        DVec3::new(r * phi.cos(), r * phi.sin(), z)
    }
}

fn boost(beta: f64) -> Boost {
    Boost::from_beta(DVec3::new(0.3, -0.5, 0.8), beta).unwrap()
}

// ---- T1: identity, round trip, rapidity addition ----

#[test]
fn t1a_rest_is_the_identity_bit_for_bit() {
    let b = Boost::from_beta(DVec3::X, 0.0).unwrap();
    assert!(b.is_identity());
    let mut rng = Rng(1);
    for _ in 0..1000 {
        let d = rng.sphere();
        let (w, dd) = b.observer_to_world(odir(d));
        assert_eq!(w.get(), odir(d).get());
        assert_eq!(dd, 1.0);
        let (o, dd) = b.world_to_observer(wdir(d));
        assert_eq!(o.get(), wdir(d).get());
        assert_eq!(dd, 1.0);
    }
}

#[test]
fn t1b_round_trip_inverts() {
    let mut rng = Rng(2);
    for &eta in &[0.5, 3.0, 14.0] {
        let b = Boost::from_rapidity(DVec3::new(1.0, 2.0, -0.5), eta).unwrap();
        // Generic basis: conditioning allows ε·e^η (docs/physics.md §6 T1b).
        let tol = 10.0 * EPS * eta.exp();
        for _ in 0..2000 {
            let d = wdir(rng.sphere());
            let (o, d_fwd) = b.world_to_observer(d);
            let (back, d_back) = b.observer_to_world(o);
            assert!(
                angle(back.get(), d.get()) <= tol,
                "η={eta}: {}",
                angle(back.get(), d.get())
            );
            // The Doppler factors are reciprocal views of the same photon: D_fwd = D_back.
            assert!((d_fwd / d_back - 1.0).abs() <= tol, "η={eta}");
        }
    }
}

#[test]
fn t1b_round_trip_in_the_velocity_aligned_basis_is_exact_to_ulps() {
    let b = Boost::from_rapidity(DVec3::Z, 14.0).unwrap();
    for k in 0..=400 {
        let theta = std::f64::consts::PI * k as f64 / 400.0;
        let d = DVec3::new(theta.sin(), 0.0, theta.cos());
        let (o, _) = b.world_to_observer(wdir(d));
        let (back, _) = b.observer_to_world(o);
        // Relative to the angle's own size near the axes (transverse precision is kept).
        let err = angle(back.get(), d);
        assert!(
            err <= 10.0 * EPS * theta.min(std::f64::consts::PI - theta).max(1.0),
            "θ={theta}: {err}"
        );
    }
}

#[test]
fn t1c_collinear_boosts_add_rapidities() {
    let axis = DVec3::new(-0.2, 0.9, 0.4);
    let (e1, e2) = (0.7, 1.9);
    let b1 = Boost::from_rapidity(axis, e1).unwrap();
    let b2 = Boost::from_rapidity(axis, e2).unwrap();
    let b12 = Boost::from_rapidity(axis, e1 + e2).unwrap();
    let mut rng = Rng(3);
    for _ in 0..2000 {
        let d = wdir(rng.sphere());
        let (o1, d1) = b1.world_to_observer(d);
        let (o2, d2) = b2.world_to_observer(WorldDir::new_unchecked(o1.get()));
        let (o12, d12) = b12.world_to_observer(d);
        assert!(angle(o2.get(), o12.get()) < 1e-13);
        assert!((d1 * d2 / d12 - 1.0).abs() < 1e-14);
    }
}

// ---- T2: fixed points, world 90°, the D = 1 ring ----

#[test]
fn t2a_axis_directions_are_fixed_points() {
    for &eta in &[0.1, 2.0, 17.6, 300.0] {
        let b = Boost::from_rapidity(DVec3::Y, eta).unwrap();
        let (fwd, d_fwd) = b.world_to_observer(wdir(DVec3::Y));
        let (back, d_back) = b.world_to_observer(wdir(-DVec3::Y));
        assert_eq!(fwd.get(), DVec3::Y);
        assert_eq!(back.get(), -DVec3::Y);
        assert!((d_fwd / eta.exp() - 1.0).abs() <= 4.0 * EPS, "η={eta}");
        assert!((d_back / (-eta).exp() - 1.0).abs() <= 4.0 * EPS, "η={eta}");
        // And the pixel map: looking exactly along ±motion.
        let (w, d) = b.observer_to_world(odir(DVec3::Y));
        assert_eq!(w.get(), DVec3::Y);
        assert!((d / eta.exp() - 1.0).abs() <= 4.0 * EPS);
        let (w, d) = b.observer_to_world(odir(-DVec3::Y));
        assert_eq!(w.get(), -DVec3::Y);
        assert!((d / (-eta).exp() - 1.0).abs() <= 4.0 * EPS);
    }
}

#[test]
fn t2b_world_ninety_degrees_is_seen_at_cos_theta_prime_beta_with_d_gamma() {
    for &beta in &[0.5, 0.9, 0.99, 1.0 - 1e-6] {
        let b = Boost::from_beta(DVec3::Z, beta).unwrap();
        let (o, d) = b.world_to_observer(wdir(DVec3::X));
        let eta = b.rapidity();
        let expected_theta = 2.0 * (-eta).exp().atan();
        let theta = angle(o.get(), DVec3::Z);
        assert!((theta / expected_theta - 1.0).abs() < 1e-13, "β={beta}");
        assert!((d / eta.cosh() - 1.0).abs() <= 4.0 * EPS, "β={beta}: D={d}");
    }
}

#[test]
fn t2c_ring_of_zero_doppler_shift() {
    // docs/physics.md T2c: β = 0.5 → θ'₁ = 74.4577°; β = 0.9 → 51.1864°; 1−1e-6 → 3.0464°.
    for &(beta, published_deg) in &[(0.5, 74.4577), (0.9, 51.1864), (1.0 - 1e-6, 3.0464)] {
        let b = Boost::from_beta(DVec3::Z, beta).unwrap();
        let theta1 = 2.0 * (-0.5 * b.rapidity()).exp().atan();
        assert!(
            (theta1.to_degrees() - published_deg).abs() < 1e-4,
            "β={beta}"
        );
        let dir = DVec3::new(theta1.sin(), 0.0, theta1.cos());
        assert!((b.doppler_observer(odir(dir)) - 1.0).abs() <= 4.0 * EPS);
        // The same photons in the world frame lie at π − θ'₁.
        let world = DVec3::new(theta1.sin(), 0.0, -theta1.cos());
        assert!((b.doppler_world(wdir(world)) - 1.0).abs() <= 4.0 * EPS);
        let (o, _) = b.observer_to_world(odir(dir));
        assert!(angle(o.get(), world) < 1e-13);
    }
}

// ---- T3: a uniform star field seen from a moving observer ----

/// Kolmogorov's asymptotic p-value for the KS statistic `d` of `n` samples.
fn ks_p_value(d: f64, n: usize) -> f64 {
    let lambda = (n as f64).sqrt() * d;
    let p: f64 = (1..100)
        .map(|k| {
            let k = k as f64;
            2.0 * (-1f64).powf(k - 1.0) * (-2.0 * k * k * lambda * lambda).exp()
        })
        .sum();
    p.clamp(0.0, 1.0)
}

/// KS test of observer-frame μ' = cos θ' of isotropic world directions against `cdf`.
fn ks_of_star_field(beta: f64, seed: u64, cdf: impl Fn(f64) -> f64) -> f64 {
    let b = Boost::from_beta(DVec3::new(1.0, 1.0, 0.0), beta).unwrap();
    let mut rng = Rng(seed);
    let n = 100_000;
    let mut mu: Vec<f64> = (0..n)
        .map(|_| {
            b.world_to_observer(wdir(rng.sphere()))
                .0
                .get()
                .dot(b.axis())
        })
        .collect();
    mu.sort_by(f64::total_cmp);
    let d = mu
        .iter()
        .enumerate()
        .map(|(i, &m)| {
            let f = cdf(m);
            (f - i as f64 / n as f64)
                .abs()
                .max(((i + 1) as f64 / n as f64 - f).abs())
        })
        .fold(0.0, f64::max);
    ks_p_value(d, n)
}

#[test]
fn t3_star_field_density_follows_d_squared() {
    for (k, &beta) in [0.5, 0.9, 0.99].iter().enumerate() {
        // pdf of μ' is D²/2 = 1/(2γ²(1−βμ')²) (docs/physics.md T3); its CDF from −1:
        let g2 = 1.0 / (1.0 - beta * beta);
        let cdf = |x: f64| (1.0 / (1.0 - beta * x) - 1.0 / (1.0 + beta)) / (2.0 * g2 * beta);
        let p = ks_of_star_field(beta, 10 + k as u64, cdf);
        assert!(p > 1e-3, "β={beta}: KS p = {p}");
        // Negative control: the same sample is far from isotropic, so the test can fail.
        let p_iso = ks_of_star_field(beta, 10 + k as u64, |x| 0.5 * (x + 1.0));
        assert!(p_iso < 1e-6, "β={beta}: isotropy not rejected, p = {p_iso}");
    }
}

// ---- Speeds: every way of giving one agrees, and invalid ones are refused ----

#[test]
fn speed_parameters_agree() {
    let axis = DVec3::X;
    for &beta in &[0.1f64, 0.5, 0.9, 0.999_999] {
        let eta = beta.atanh();
        let all = [
            Boost::from_beta(axis, beta).unwrap(),
            Boost::from_one_minus_beta(axis, 1.0 - beta).unwrap(),
            Boost::from_gamma(axis, 1.0 / (1.0 - beta * beta).sqrt()).unwrap(),
            Boost::from_rapidity(axis, eta).unwrap(),
            Boost::from_speed(axis, beta * 30.0, 30.0).unwrap(),
        ];
        for b in all {
            // γ from β by subtraction carries ~1e-10 of its own error at 1−1e-6.
            assert!(
                (b.rapidity() / eta - 1.0).abs() < 1e-9,
                "β={beta}: {}",
                b.rapidity()
            );
            assert!((b.beta() / beta - 1.0).abs() < 1e-12);
        }
    }
    // Slow light: 25 m/s with c = 30 m/s is β = 5/6 exactly.
    let slow = Boost::from_speed(axis, 25.0, 30.0).unwrap();
    assert!((slow.beta() - 5.0 / 6.0).abs() < 1e-15);
}

#[test]
fn one_minus_beta_is_kept_exactly_near_c() {
    for &delta in &[1e-6, 1e-12, 1e-15, 1e-300] {
        let b = Boost::from_one_minus_beta(DVec3::Z, delta).unwrap();
        assert!(
            (b.one_minus_beta() / delta - 1.0).abs() < 1e-13,
            "δ={delta}: {}",
            b.one_minus_beta()
        );
        // e^η = sqrt((2−δ)/δ) straight ahead.
        let d = b.doppler_observer(odir(DVec3::Z));
        assert!((d / ((2.0 - delta) / delta).sqrt() - 1.0).abs() < 1e-13);
        assert!(d.is_finite() && b.gamma().is_finite());
    }
}

#[test]
fn invalid_speeds_are_refused() {
    let a = DVec3::X;
    assert!(matches!(Boost::from_beta(a, 1.0), Err(SpeedError::Beta(_))));
    assert!(matches!(
        Boost::from_beta(a, -0.1),
        Err(SpeedError::Beta(_))
    ));
    assert!(matches!(
        Boost::from_beta(a, f64::NAN),
        Err(SpeedError::NotFinite(_))
    ));
    assert!(matches!(
        Boost::from_gamma(a, 0.5),
        Err(SpeedError::Gamma(_))
    ));
    assert!(matches!(
        Boost::from_gamma(a, f64::INFINITY),
        Err(SpeedError::NotFinite(_))
    ));
    assert!(matches!(
        Boost::from_one_minus_beta(a, 0.0),
        Err(SpeedError::OneMinusBeta(_))
    ));
    assert!(matches!(
        Boost::from_one_minus_beta(a, 1.5),
        Err(SpeedError::OneMinusBeta(_))
    ));
    assert!(matches!(
        Boost::from_rapidity(a, 1e4),
        Err(SpeedError::Rapidity(_))
    ));
    assert!(matches!(
        Boost::from_speed(a, 30.0, 30.0),
        Err(SpeedError::Speed { .. })
    ));
    assert!(matches!(
        Boost::from_speed(a, 1.0, 0.0),
        Err(SpeedError::SpeedOfLight(_))
    ));
    assert!(matches!(
        Boost::from_beta(DVec3::ZERO, 0.5),
        Err(SpeedError::Axis(_))
    ));
}

// ---- Stability at the edges ----

#[test]
fn extreme_speeds_stay_finite_and_unit() {
    let mut rng = Rng(4);
    for &delta in &[1e-12, 1e-15, 1e-100] {
        let b = Boost::from_one_minus_beta(DVec3::new(0.0, 0.0, -1.0), delta).unwrap();
        let mut dirs: Vec<DVec3> = (0..2000).map(|_| rng.sphere()).collect();
        dirs.extend([
            DVec3::Z,
            -DVec3::Z,
            DVec3::X,
            DVec3::new(1e-300, 0.0, -1.0).normalize(),
        ]);
        for d in dirs {
            let (w, dd) = b.observer_to_world(odir(d));
            assert!(
                w.get().is_finite() && (w.get().length() - 1.0).abs() < 1e-12,
                "{d} → {}",
                w.get()
            );
            assert!(dd.is_finite() && dd > 0.0);
            let (o, dd) = b.world_to_observer(wdir(d));
            assert!(o.get().is_finite() && (o.get().length() - 1.0).abs() < 1e-12);
            assert!(dd.is_finite() && dd > 0.0);
            assert!(b.log_doppler_observer(odir(d)).is_finite());
        }
    }
}

#[test]
fn log_doppler_matches_doppler_and_survives_huge_rapidity() {
    let b = boost(0.9);
    let mut rng = Rng(5);
    for _ in 0..1000 {
        let d = odir(rng.sphere());
        assert!((b.log_doppler_observer(d) - b.doppler_observer(d).ln()).abs() < 1e-13);
    }
    let huge = Boost::from_rapidity(DVec3::Z, 690.0).unwrap();
    assert!((huge.log_doppler_observer(odir(DVec3::Z)) - 690.0).abs() < 1e-10);
    assert!((huge.log_doppler_observer(odir(-DVec3::Z)) + 690.0).abs() < 1e-10);
}

#[test]
fn aberration_matches_the_angle_formula() {
    // tan(θ'/2) = e^{−η} tan(θ/2) (docs/physics.md §1.2; thesis eq. 2.3), azimuth unchanged.
    let b = Boost::from_beta(DVec3::Z, 0.9).unwrap();
    for k in 1..90 {
        let theta = std::f64::consts::PI * k as f64 / 90.0;
        let phi = 0.37 * k as f64;
        let d = DVec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        );
        let (o, dd) = b.world_to_observer(wdir(d));
        let expected = 2.0 * ((-b.rapidity()).exp() * (theta / 2.0).tan()).atan();
        let got = o.get().z.clamp(-1.0, 1.0).acos();
        assert!((got - expected).abs() < 1e-12, "θ={theta}");
        assert!((o.get().y.atan2(o.get().x) - d.y.atan2(d.x)).abs() < 1e-12);
        // D = γ(1 + β cos θ) away from cancellation.
        assert!((dd - b.gamma() * (1.0 + 0.9 * theta.cos())).abs() < 1e-12 * dd.max(1.0));
    }
}

proptest! {
    #[test]
    fn round_trip_property(eta in 0.0f64..8.0, x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0,
                           ax in -1.0f64..1.0, ay in -1.0f64..1.0, az in -1.0f64..1.0) {
        let d = DVec3::new(x, y, z);
        let axis = DVec3::new(ax, ay, az);
        prop_assume!(d.length() > 1e-3 && axis.length() > 1e-3);
        let b = Boost::from_rapidity(axis, eta).unwrap();
        let (w, dd) = b.observer_to_world(odir(d));
        prop_assert!((w.get().length() - 1.0).abs() < 1e-12);
        let (back, dd2) = b.world_to_observer(w);
        prop_assert!(angle(back.get(), d.normalize()) < 1e-12 * eta.exp().max(1.0));
        prop_assert!((dd / dd2 - 1.0).abs() < 1e-12);
    }
}
