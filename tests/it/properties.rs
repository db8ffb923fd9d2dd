//! Property tests of the relativity module over its whole range (proptest): speeds from rest
//! to 1−β = 1e-15, given as rapidity or as 1−β; directions random, exactly along ±motion, and
//! within 1e-9 rad of it; motion axes random, not aligned with any coordinate axis.

use glam::DVec3;
use proptest::prelude::*;
use terrell::relativity::{Boost, Event, Lorentz, ObserverDir, WorldDir};

const EPS: f64 = f64::EPSILON;

fn angle(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b))
}

/// A unit axis that is not within 0.05 of any coordinate axis or plane.
fn axis() -> impl Strategy<Value = DVec3> {
    (0.3f64..1.0, 0.3f64..1.0, 0.3f64..1.0, any::<[bool; 3]>()).prop_map(|(x, y, z, s)| {
        let sign = |b: bool, v: f64| if b { -v } else { v };
        DVec3::new(sign(s[0], x), sign(s[1], y), sign(s[2], z)).normalize()
    })
}

/// A boost from rest to 1−β = 1e-15, through either parameter.
fn boost() -> impl Strategy<Value = Boost> {
    prop_oneof![
        (axis(), 0.0f64..17.6).prop_map(|(a, eta)| Boost::from_rapidity(a, eta).unwrap()),
        (axis(), 0.0f64..15.0)
            .prop_map(|(a, e)| Boost::from_one_minus_beta(a, 10f64.powf(-e)).unwrap()),
    ]
}

/// A unit direction relative to the boost's axis: anywhere, exactly along ±axis, within
/// 1e-9 rad of ±axis, or 1e-4 to 1e-2 rad from it.
fn direction(axis: DVec3) -> impl Strategy<Value = DVec3> {
    let (u, v) = axis.any_orthonormal_pair();
    let around = move |sign: f64, tilt: f64, phi: f64| {
        (axis * sign * tilt.cos() + (u * phi.cos() + v * phi.sin()) * tilt.sin()).normalize()
    };
    prop_oneof![
        (-1.0f64..1.0, 0.0..std::f64::consts::TAU).prop_map(move |(z, phi)| {
            let r = (1.0 - z * z).sqrt();
            (axis * z + (u * phi.cos() + v * phi.sin()) * r).normalize()
        }),
        Just(axis),
        Just(-axis),
        (0.0f64..1e-9, 0.0..std::f64::consts::TAU).prop_map(move |(t, p)| around(1.0, t, p)),
        (0.0f64..1e-9, 0.0..std::f64::consts::TAU).prop_map(move |(t, p)| around(-1.0, t, p)),
        // Around 1e-3 rad, where `split` switches between one and two Gram–Schmidt passes.
        (1e-4f64..1e-2, 0.0..std::f64::consts::TAU).prop_map(move |(t, p)| around(1.0, t, p)),
        (1e-4f64..1e-2, 0.0..std::f64::consts::TAU).prop_map(move |(t, p)| around(-1.0, t, p)),
    ]
}

fn boost_and_direction() -> impl Strategy<Value = (Boost, DVec3)> {
    boost().prop_flat_map(|b| (Just(b), direction(b.axis())))
}

proptest! {
    #![proptest_config(ProptestConfig {
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::Direct(
                "tests/it/properties.proptest-regressions",
            ),
        )),
        ..ProptestConfig::with_cases(2000)
    })]

    /// No NaN or Inf anywhere; unit directions; D positive.
    #[test]
    fn finite_unit_and_positive((b, d) in boost_and_direction()) {
        let (w, dw) = b.observer_to_world(ObserverDir::new_unchecked(d));
        let (o, dob) = b.world_to_observer(WorldDir::new_unchecked(d));
        for v in [w.get(), o.get()] {
            prop_assert!(v.is_finite());
            prop_assert!((v.length() - 1.0).abs() < 1e-12);
        }
        for x in [dw, dob, b.doppler_world(WorldDir::new_unchecked(d)), b.doppler_observer(ObserverDir::new_unchecked(d))] {
            prop_assert!(x.is_finite() && x > 0.0);
        }
        prop_assert!(b.log_doppler_observer(ObserverDir::new_unchecked(d)).is_finite());
    }

    /// World → observer → world is the identity within docs/physics.md T1b's bound, ε·e^η·10 in
    /// a generic basis.
    #[test]
    fn round_trip_inverts((b, d) in boost_and_direction()) {
        let (o, d_fwd) = b.world_to_observer(WorldDir::new_unchecked(d));
        let (back, d_back) = b.observer_to_world(o);
        let tol = 10.0 * EPS * b.rapidity().exp();
        prop_assert!(angle(back.get(), d) <= tol, "{} > {tol}", angle(back.get(), d));
        prop_assert!((d_fwd / d_back - 1.0).abs() <= tol);
    }

    /// Both frames' formulas give the same D for the same photon, within the conditioning
    /// bound of a generic basis (docs/physics.md §4.1 item 5, T1b): the observer-frame direction
    /// near the forward axis is stored as components of size ~1 whose transverse part is tiny.
    #[test]
    fn doppler_agrees_in_both_frames((b, d) in boost_and_direction()) {
        let world = WorldDir::new_unchecked(d);
        let (obs, _) = b.world_to_observer(world);
        let from_world = b.doppler_world(world);
        let from_obs = b.doppler_observer(obs);
        let tol = 10.0 * EPS * b.rapidity().exp();
        prop_assert!((from_world / from_obs - 1.0).abs() <= tol, "{from_world} vs {from_obs}");
    }

    /// Aberration is monotone in the angle from the motion: a larger world angle is seen at a
    /// larger observer angle (in the same plane through the axis).
    #[test]
    fn aberration_is_monotone(b in boost(), t1 in 0.0f64..std::f64::consts::PI, t2 in 0.0f64..std::f64::consts::PI, phi in 0.0f64..std::f64::consts::TAU) {
        let (u, v) = b.axis().any_orthonormal_pair();
        let radial = u * phi.cos() + v * phi.sin();
        let at = |t: f64| (b.axis() * t.cos() + radial * t.sin()).normalize();
        let seen = |t: f64| angle(b.world_to_observer(WorldDir::new_unchecked(at(t))).0.get(), b.axis());
        let (lo, hi) = if t1 <= t2 { (t1, t2) } else { (t2, t1) };
        prop_assert!(seen(lo) <= seen(hi) + 1e-15, "θ {lo} → {}, θ {hi} → {}", seen(lo), seen(hi));
    }

    /// Collinear boosts add rapidities, for any pair and any direction (docs/physics.md T1c).
    #[test]
    fn collinear_rapidities_add(a in axis(), e1 in 0.0f64..8.0, e2 in 0.0f64..8.0, z in -1.0f64..1.0, phi in 0.0f64..std::f64::consts::TAU) {
        let (b1, b2) = (Boost::from_rapidity(a, e1).unwrap(), Boost::from_rapidity(a, e2).unwrap());
        let b12 = Boost::from_rapidity(a, e1 + e2).unwrap();
        let (u, v) = a.any_orthonormal_pair();
        let d = (a * z + (u * phi.cos() + v * phi.sin()) * (1.0 - z * z).sqrt()).normalize();
        let (o1, d1) = b1.world_to_observer(WorldDir::new_unchecked(d));
        let (o2, d2) = b2.world_to_observer(WorldDir::new_unchecked(o1.get()));
        let (o12, d12) = b12.world_to_observer(WorldDir::new_unchecked(d));
        let tol = 10.0 * EPS * (e1 + e2).exp();
        prop_assert!(angle(o2.get(), o12.get()) <= tol);
        prop_assert!((d1 * d2 / d12 - 1.0).abs() <= tol);
    }

    /// Speed round trips: 1−β and β read back what was given.
    #[test]
    fn speed_parameters_read_back(a in axis(), e in 0.0f64..15.0) {
        let delta = 10f64.powf(-e);
        let b = Boost::from_one_minus_beta(a, delta).unwrap();
        prop_assert!((b.one_minus_beta() / delta - 1.0).abs() < 1e-13);
        prop_assert!(b.gamma().is_finite() && b.gamma() >= 1.0);
    }

    /// Moving objects (docs/physics.md §5.1): camera → world → object with the stable forms is the
    /// composite Λ_o Λ_c⁻¹ of the 4×4 matrices (Wigner rotation included), and the frequency
    /// ratio ν_camera/ν_object is D_c/D_o either way. Matrices cancel at high speed, so the
    /// comparison stays at η ≤ 4 (β ≤ 0.9993); the stable path alone is checked beyond.
    #[test]
    fn camera_to_object_is_the_composite_lorentz_map(
        ac in axis(), ec in 0.0f64..4.0, ao in axis(), eo in 0.0f64..4.0,
        z in -1.0f64..1.0, phi in 0.0f64..std::f64::consts::TAU,
    ) {
        let cam = Boost::from_rapidity(ac, ec).unwrap();
        let obj = Boost::from_rapidity(ao, eo).unwrap();
        let r = (1.0 - z * z).max(0.0).sqrt();
        let d = DVec3::new(r * phi.cos(), r * phi.sin(), z);
        let (w, dc) = cam.observer_to_world(ObserverDir::new(d).unwrap());
        let (o, d_o) = obj.world_to_observer(w);
        let composite = Lorentz::boost(&obj) * Lorentz::boost(&cam).inverse();
        let (m, ratio) = composite.view(d);
        // Conditioning: each matrix entry is up to e^η, so errors scale like ε·e^{2(ηc+ηo)}.
        let tol = 1e-13 * (2.0 * (ec + eo)).exp();
        prop_assert!(angle(o.get(), m) < tol, "{} vs {m}", o.get());
        prop_assert!(((dc / d_o) * ratio - 1.0).abs() < tol);
    }

    /// Events round-trip through a boost and its inverse, and the interval is invariant.
    #[test]
    fn lorentz_events_round_trip(a in axis(), eta in 0.0f64..6.0, t in -1e3f64..1e3,
                                 x in -1e3f64..1e3, y in -1e3f64..1e3, zz in -1e3f64..1e3) {
        let l = Lorentz::boost(&Boost::from_rapidity(a, eta).unwrap());
        let e = Event::new(t, DVec3::new(x, y, zz));
        let back = l.inverse().apply(l.apply(e));
        let scale = 1e-13 * (2.0 * eta).exp() * (t.abs() + e.x.length() + 1.0);
        prop_assert!((back.t - e.t).abs() < scale && (back.x - e.x).length() < scale);
        let i = |e: Event| e.t * e.t - e.x.length_squared();
        let e2 = l.apply(e);
        prop_assert!((i(e) - i(e2)).abs() < scale * (t.abs() + e.x.length() + 1.0));
    }

    /// The rest-frame ray of a moving object stays finite and unit for every speed up to
    /// 1−β = 1e-15 and any direction, including exactly along ±motion.
    #[test]
    fn object_frame_rays_stay_finite_at_extreme_speeds((b, d) in boost_and_direction(),
                                                       (c, e) in boost_and_direction()) {
        let (w, dc) = c.observer_to_world(ObserverDir::new(e).unwrap());
        let (o, d_o) = b.world_to_observer(w);
        let _ = d;
        prop_assert!(o.get().is_finite() && (o.get().length() - 1.0).abs() < 1e-12);
        prop_assert!(d_o > 0.0 && d_o.is_finite() && dc > 0.0 && dc.is_finite());
        prop_assert!((dc / d_o).is_finite() && dc / d_o > 0.0);
        let (o2, d2) = b.world_to_observer(WorldDir::new(d).unwrap());
        prop_assert!(o2.get().is_finite() && d2 > 0.0 && d2.is_finite());
    }
}

/// Found by `finite_unit_and_positive`: a direction exactly along a non-coordinate axis at
/// η ≈ 17.23 came back 6e-9 short of unit length, because the transverse part kept an axial
/// residue of one ulp that observer → world multiplied by D = 3e7. Fixed by re-orthogonalising.
#[test]
fn regression_axis_aligned_ray_along_a_generic_axis() {
    let a = DVec3::splat(0.5773502691896258);
    let b = Boost::from_rapidity(a, 17.233860606065168).unwrap();
    let (w, d) = b.observer_to_world(ObserverDir::new_unchecked(a));
    assert!(
        (w.get().length() - 1.0).abs() < 1e-15,
        "{}",
        w.get().length() - 1.0
    );
    assert!(angle(w.get(), a) < 1e-15);
    assert!((d / b.rapidity().exp() - 1.0).abs() < 1e-14);
}
