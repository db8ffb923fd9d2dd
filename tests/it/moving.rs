//! Moving objects: spacetime ray tracing against the analytic cases of docs/physics.md §5 and §6
//! (T6 Penrose–Terrell, T8 relativity principle, T9 frame independence), the Terrell rotation,
//! the Wigner rotation, the past light cone, and clocks seen at their retarded time.

use crate::common;
use crate::common::builder::SceneText;

use glam::DVec3;
use terrell::relativity::{Boost, Lorentz, ObserverDir, WorldDir, lorentz::rotation_angle};
use terrell::render::Integrator;
use terrell::spacetime::Frame;

/// A deterministic stream of uniform numbers and unit vectors (no RNG dependency needed).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn unit(&mut self) -> DVec3 {
        loop {
            let v = DVec3::new(self.next(), self.next(), self.next()) * 2.0 - 1.0;
            if (1e-3..1.0).contains(&v.length_squared()) {
                return v.normalize();
            }
        }
    }
}

fn angle(a: DVec3, b: DVec3) -> f64 {
    // atan2 of |a×b| and a·b: accurate at small angles.
    a.cross(b).length().atan2(a.dot(b))
}

/// A camera at the origin looking along −Z, in light-travel units (c = 1, so seconds are
/// scene units), one sample per pixel, an empty sky: add what the test looks at.
fn lit_by_nothing() -> SceneText {
    SceneText::looking_down_z()
        .top("speed_of_light", 1.0)
        .set("render", "spp", 1)
        .set("render", "sky_samples", 0)
}

/// A scene in light-travel units (c = 1, so seconds are scene units) with an empty sky.
fn scene(body: &str) -> terrell::Loaded {
    common::scene(&format!(
        "speed_of_light = 1.0\n[render]\nspp = 1\nsky_samples = 0\n{body}"
    ))
}

/// Whether the world direction `d` hits anything, for a camera at rest.
fn hits(int: &Integrator, d: DVec3) -> bool {
    int.trace(d).is_some()
}

/// Rotates `d` by `phi` toward the unit tangent `u` (u ⟂ d): a point on the great circle.
fn toward(d: DVec3, u: DVec3, phi: f64) -> DVec3 {
    d * phi.cos() + u * phi.sin()
}

/// The angular distance from `centre` at which the image boundary lies along tangent `u`,
/// by bisection between a hit (inside) and a miss (outside).
fn boundary(int: &Integrator, centre: DVec3, u: DVec3, outer: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, outer);
    assert!(
        hits(int, centre),
        "the predicted centre must be inside the image"
    );
    assert!(!hits(int, toward(centre, u, hi)));
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if hits(int, toward(centre, u, mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn tangents(d: DVec3) -> (DVec3, DVec3) {
    let a = d.any_orthonormal_vector();
    (a, d.cross(a))
}

/// T6 (docs/physics.md §6): the outline of a sphere moving past a camera at rest is a circle, with
/// the closed-form centre and radius; its centre is not the aberrated direction of the centre.
#[test]
fn t6_a_moving_sphere_is_seen_as_a_circle_of_the_closed_form() {
    let c0 = DVec3::new(3.0, 1.0, -10.0);
    let radius = 1.0;
    for beta in [0.5, 0.9, 0.99] {
        let s = lit_by_nothing()
            .sphere(
                radius,
                400,
                c0.to_array(),
                Some(&format!("beta = {beta}, direction = [1, 0, 0]")),
            )
            .load();
        let int = Integrator::new(&s.world, &s.shot);
        let boost = Boost::from_beta(DVec3::X, beta).unwrap();
        let (n, eta, gamma) = (DVec3::X, boost.rapidity(), boost.gamma());
        // In the sphere's rest frame the camera moves along m = −n; the sphere is at c_s.
        let c_s = c0 + n * ((gamma - 1.0) * c0.dot(n));
        let alpha_s = (radius / c_s.length()).asin();
        let m = -n;
        let theta_s = angle(m, c_s);
        let f = |t: f64| 2.0 * ((-eta).exp() * (0.5 * t).tan()).atan();
        let (lo, hi) = (f(theta_s - alpha_s), f(theta_s + alpha_s));
        let alpha_img = 0.5 * (hi - lo);
        let theta_img = 0.5 * (hi + lo);
        // The centre lies in the (m, c_s) plane at theta_img from m.
        let e = (c_s - m * c_s.dot(m)).normalize();
        let centre = toward(m, e, theta_img);
        let (u, v) = tangents(centre);
        for k in 0..12 {
            let phi = std::f64::consts::TAU * k as f64 / 12.0;
            let dir = u * phi.cos() + v * phi.sin();
            let b = boundary(&int, centre, dir, 2.0 * alpha_img);
            // A polygon of 400 bands is inscribed in the sphere: it is smaller by at most
            // 1 − cos(π/800) ≈ 8e-6 of the radius.
            assert!(
                (b - alpha_img).abs() < 2e-5 * alpha_img + 1e-7,
                "β = {beta}: boundary at {b} rad along {k}, circle radius {alpha_img}"
            );
        }
        // Half a pixel of a 1000-pixel, 60° image is 5e-4 rad; the naive "aberrated centre"
        // is off by more than that at these speeds.
        let naive = toward(m, e, f(theta_s));
        let off = angle(naive, centre);
        assert!(
            off > 5e-4 * (beta / 0.5),
            "β = {beta}: naive centre only {off} rad off"
        );
    }
}

/// The camera map and trace of an integrator: world direction, hit, camera D.
fn probe(int: &Integrator, d_obs: DVec3) -> (Option<terrell::spacetime::SpacetimeHit>, f64) {
    let (w, dc) = int.to_world(ObserverDir::new(d_obs).unwrap());
    let h = int.trace(w);
    let d = match h {
        Some(h) if h.frame != Frame::Static => dc / h.doppler,
        _ => dc,
    };
    (h, d)
}

/// T8: a moving camera in a static scene and a camera at rest with the scene moving at −β
/// see the same thing: same surfaces in the same directions, with the same Doppler factor.
#[test]
fn t8_moving_camera_equals_moving_scene() {
    let beta: f64 = 0.9;
    let gamma = 1.0 / (1.0 - beta * beta).sqrt();
    let p = DVec3::new(4.0, -1.0, -12.0);
    let cam = "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\n";
    let obj = |pos: DVec3, motion: &str| {
        format!(
            "[[sphere]]\nradius = 2\nsegments = 64\ntransform = {{ position = [{}, {}, {}] }}\n{motion}",
            pos.x, pos.y, pos.z
        )
    };
    let a = scene(&format!(
        "{cam}[observer]\nbeta = {beta}\ndirection = [1, 0, 0]\n{}",
        obj(p, "")
    ));
    // In the camera's frame the anchor is at p with its x contracted by γ at t′ = 0.
    let p_b = DVec3::new(p.x / gamma, p.y, p.z);
    let b = scene(&format!(
        "{cam}{}",
        obj(
            p_b,
            &format!("motion = {{ beta = {beta}, direction = [-1, 0, 0] }}\n")
        )
    ));
    assert!(a.world.movers.is_empty() && b.world.movers.len() == 1);
    let (ia, ib) = (
        Integrator::new(&a.world, &a.shot),
        Integrator::new(&b.world, &b.shot),
    );
    let slot_a = a.world.geometry.accel.slot_to_input();
    let slot_b = b.world.movers[0].geometry.accel.slot_to_input();
    let mut rng = Lcg(8);
    let (mut both, mut mismatched) = (0, 0);
    for _ in 0..200_000 {
        let d = rng.unit();
        let ((ha, da), (hb, db)) = (probe(&ia, d), probe(&ib, d));
        match (ha, hb) {
            (Some(x), Some(y)) => {
                both += 1;
                assert!((da - db).abs() < 1e-12 * da, "D {da} vs {db}");
                // The same triangle of the mesh (each tree orders its slots its own way), at the
                // same rest-frame distance.
                if slot_a[x.hit.slot as usize] != slot_b[y.hit.slot as usize] {
                    mismatched += 1;
                }
                let s_b = y.mu * y.doppler;
                assert!((x.mu - s_b).abs() < 1e-4 * x.mu, "{} vs {s_b}", x.mu);
            }
            (None, None) => {}
            _ => mismatched += 1,
        }
    }
    assert!(both > 100, "only {both} rays hit the sphere");
    // Only rays that graze an edge may differ (f32 rounding in two different frames).
    assert!(
        mismatched <= 3,
        "{mismatched} of {both} rays saw different triangles"
    );
}

/// T9: tracing the rest sphere in its own frame agrees with tracing the Lorentz-contracted
/// ellipsoid in the world frame, for a camera at 0.9c along x and an object at 0.9c along y
/// (non-collinear: the camera-to-object map carries a Wigner rotation).
#[test]
fn t9_object_frame_tracing_equals_world_frame_tracing_of_the_contracted_shape() {
    let (bc, bo) = (0.9, 0.9);
    let c0 = DVec3::new(-2.0, 0.5, -8.0);
    let radius = 2.0;
    let bands = 200;
    let s = lit_by_nothing()
        .set("observer", "beta", bc)
        .set("observer", "direction", "[1, 0, 0]")
        .sphere(
            radius,
            bands,
            c0.to_array(),
            Some(&format!("beta = {bo}, direction = [0, 1, 0]")),
        )
        .load();
    let int = Integrator::new(&s.world, &s.shot);
    let cam = Boost::from_beta(DVec3::X, bc).unwrap();
    let obj = Boost::from_beta(DVec3::Y, bo).unwrap();
    let (n, v, g) = (DVec3::Y, DVec3::Y * bo, obj.gamma());
    // World-frame ray against the moving ellipsoid |y|² + (γ²−1)(n·y)² = R², y = q + λw
    // (docs/physics.md §5.2); the smallest λ > 0 (past light cone) or none.
    let ellipsoid = |d: DVec3, r: f64| -> Option<f64> {
        let q = -c0;
        let w = d + v;
        let k = g * g - 1.0;
        let a = w.length_squared() + k * n.dot(w).powi(2);
        let b = q.dot(w) + k * n.dot(q) * n.dot(w);
        let c = q.length_squared() + k * n.dot(q).powi(2) - r * r;
        let disc = b * b - a * c;
        if disc < 0.0 {
            return None;
        }
        let roots = [(-b - disc.sqrt()) / a, (-b + disc.sqrt()) / a];
        roots.into_iter().find(|&l| l > 0.0)
    };
    // The tessellation lies between the inscribed radius and the sphere.
    let r_in = radius * (std::f64::consts::PI / (2 * bands) as f64).cos().powi(2);
    let composite = Lorentz::boost(&obj) * Lorentz::boost(&cam).inverse();
    let mut rng = Lcg(9);
    let (mut hits_n, mut checked) = (0, 0);
    for _ in 0..200_000 {
        let d_obs = rng.unit();
        let (w, _) = cam.observer_to_world(ObserverDir::new(d_obs).unwrap());
        let (h, d) = probe(&int, d_obs);
        let (outer, inner) = (ellipsoid(w.get(), radius), ellipsoid(w.get(), r_in));
        if outer.is_some() != inner.is_some() {
            continue; // grazing the tessellation
        }
        checked += 1;
        assert_eq!(h.is_some(), outer.is_some(), "direction {d_obs}");
        if let (Some(h), Some(lambda)) = (h, outer) {
            hits_n += 1;
            assert!(
                (h.mu - lambda).abs() < 1e-3 * lambda,
                "μ {} vs {lambda}",
                h.mu
            );
            // D = γ_c(1+β_c·d)/(γ_o(1+β_o·d)) (docs/physics.md §5.1) ...
            let wd = w.get();
            let formula = cam.gamma() * (1.0 + bc * wd.x) / (g * (1.0 + bo * wd.y));
            assert!((d - formula).abs() < 1e-13 * formula, "D {d} vs {formula}");
            // ... and ℓ′⁰/ℓ_o⁰ through the composite 4×4 matrix Λ_o Λ_c⁻¹.
            let (_, ratio) = composite.view(d_obs);
            assert!((d - 1.0 / ratio).abs() < 1e-12 * d);
        }
    }
    assert!(
        checked > 199_000 && hits_n > 100,
        "{checked} checked, {hits_n} hits"
    );
}

/// docs/physics.md §5.2: the camera-to-object map for 0.9c x̂ and 0.9c ŷ is a boost by the relative
/// velocity *and* a rotation of 42.90° (cos θ = (γ₁+γ₂)/(1+γ₁γ₂)); the renderer's direction
/// pipeline (camera → world → object, stable forms) is that composite.
#[test]
fn wigner_rotation_of_perpendicular_boosts() {
    let (b1, b2) = (0.9, 0.9);
    let cam = Boost::from_beta(DVec3::X, b1).unwrap();
    let obj = Boost::from_beta(DVec3::Y, b2).unwrap();
    let composite = Lorentz::boost(&obj) * Lorentz::boost(&cam).inverse();
    let (velocity, rotation) = composite.decompose();
    let (g1, g2) = (cam.gamma(), obj.gamma());
    let expected = ((g1 + g2) / (1.0 + g1 * g2)).acos();
    let got = rotation_angle(rotation);
    assert!((got - expected).abs() < 1e-10, "{got} vs {expected}");
    assert!((got.to_degrees() - 42.896).abs() < 1e-3);
    // The pipeline equals the composite; a pure boost by the relative velocity does not.
    let rel = Boost::from_beta(velocity, velocity.length()).unwrap();
    let mut rng = Lcg(3);
    let mut worst_pure: f64 = 0.0;
    for _ in 0..1000 {
        let d = rng.unit();
        let (w, _) = cam.observer_to_world(ObserverDir::new(d).unwrap());
        let (o, _) = obj.world_to_observer(WorldDir::new(w.get()).unwrap());
        let (m, _) = composite.view(d);
        assert!(angle(o.get(), m) < 1e-12);
        let (pure, _) = rel.world_to_observer(WorldDir::new(d).unwrap());
        worst_pure = worst_pure.max(angle(pure.get(), m));
    }
    assert!(
        worst_pure > 0.5,
        "a pure relative boost differs by only {worst_pure}"
    );
}

/// The Terrell rotation: a small cube passing side-on at β shows its trailing face, as if
/// rotated by arcsin β (front face width L/γ, trailing face width Lβ).
#[test]
fn terrell_rotation_of_a_small_cube_is_arcsin_beta() {
    let dist = 2000.0;
    for beta in [0.5f64, 0.9] {
        // Light from the cube's centre reaches the camera (t = 0) from straight ahead: it
        // left at t = −dist, when the centre was at (0, 0, −dist).
        let s = scene(&format!(
            "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\n\
             [[cuboid]]\nsize = [1, 1, 1]\ntransform = {{ position = [0, 0, {}] }}\n\
             motion = {{ beta = {beta}, direction = [1, 0, 0], start = {} }}\n",
            -dist, -dist
        ));
        let int = Integrator::new(&s.world, &s.shot);
        let mover = &s.world.movers[0];
        let (mut front, mut side) = (0usize, 0usize);
        let samples = 40_000;
        let span = 2.0 / dist;
        for i in 0..samples {
            let a = -span + 2.0 * span * (i as f64 + 0.5) / samples as f64;
            let d = DVec3::new(a.sin(), 0.0, -a.cos());
            if let Some(h) = int.trace(d) {
                let nrm = mover
                    .geometry
                    .accel
                    .geometric_normal(h.hit.slot)
                    .normalize();
                if nrm.z.abs() > 0.99 {
                    front += 1;
                } else if nrm.x.abs() > 0.99 {
                    assert!(nrm.x < 0.0 || h.ray.direction.x < 0.0);
                    side += 1;
                }
            }
        }
        let apparent = (side as f64).atan2(front as f64);
        assert!(
            (apparent - beta.asin()).abs() < 5e-3,
            "β = {beta}: apparent rotation {apparent} rad, arcsin β = {}",
            beta.asin()
        );
    }
}

/// Only the past light cone counts: a sphere that will cross the line of sight later is not
/// seen there; it is seen where it was when its light left it (docs/physics.md §5.2, §5.4).
#[test]
fn a_future_light_cone_root_is_never_taken() {
    let beta: f64 = 0.5;
    // The sphere is at (0, 0, −10) at t = +10, i.e. on the camera's future light cone.
    let s = lit_by_nothing()
        .sphere(
            1.0,
            32,
            [0.0, 0.0, -10.0],
            Some(&format!("beta = {beta}, direction = [1, 0, 0], start = 10")),
        )
        .load();
    let int = Integrator::new(&s.world, &s.shot);
    assert!(!hits(&int, -DVec3::Z), "the future position was seen");
    // Its past image: solve |r0 − βτ| = τ for r0 = its position at t = 0 (docs/physics.md §5.4).
    let r0 = DVec3::new(-5.0, 0.0, -10.0);
    let v = DVec3::X * beta;
    let q = r0.dot(v);
    let k = 1.0 - beta * beta;
    let tau = ((q * q + k * r0.length_squared()).sqrt() - q) / k;
    let apparent = (r0 - v * tau).normalize();
    let h = int.trace(apparent).expect("the past image must be seen");
    // Its near surface, within a radius (as the sphere moves, stretched by at most D = √3).
    assert!(h.mu < tau && h.mu > tau - 2.0, "μ = {} for τ = {tau}", h.mu);
}

/// A clock approaching at β is seen running fast by D = sqrt((1+β)/(1−β)), and slow by 1/D
/// while it recedes: its surface is evaluated at its proper time at the emission event.
#[test]
fn an_approaching_clock_runs_fast_by_d() {
    for (beta, dir) in [(0.6f64, 1.0), (0.6, -1.0)] {
        let mut times = Vec::new();
        for t in [0.0, 5.0] {
            let s = scene(&format!(
                "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\ntime = {t}\n\
                 [[clock]]\nradius = 1\nperiod = 12\ntransform = {{ position = [0, 0, -50] }}\n\
                 motion = {{ beta = {beta}, direction = [0, 0, {dir}] }}\n"
            ));
            // Near the centre (not through the fan's shared vertex, an f32 edge case).
            let d = DVec3::new(1e-3, 1.3e-3, -1.0).normalize();
            let h = Integrator::new(&s.world, &s.shot)
                .trace(d)
                .expect("clock centre");
            times.push(h.time);
        }
        let rate = (times[1] - times[0]) / 5.0;
        let expected = ((1.0 + beta) / (1.0 - beta)).sqrt().powf(dir);
        assert!(
            (rate - expected).abs() < 1e-4 * expected,
            "rate {rate}, D = {expected}"
        );
    }
}

/// The clock's painted hand, on a rendered image, moves by the angle its proper time says.
#[test]
fn a_rendered_clock_hand_shows_the_retarded_time() {
    let beta = 0.6;
    let hand_angle = |t: f64| {
        let s = common::scene(&format!(
            "speed_of_light = 1.0\n[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nfov_deg = 4\n\
             width = 96\nheight = 96\ntime = {t}\n\
             [sky]\nuniform = {{ radiance = [1, 1, 1] }}\n\
             [render]\nsky_samples = 4\nspp = 4\n\
             [[clock]]\nradius = 1\nperiod = 12\ntransform = {{ position = [0, 0, -40] }}\n\
             motion = {{ beta = {beta}, direction = [0, 0, 1] }}\n"
        ));
        let film = common::render(&s);
        // The darkest pixels on a ring around the image centre mark the hand.
        let (mut sx, mut sy) = (0.0, 0.0);
        let c = 47.5;
        for y in 0..96 {
            for x in 0..96 {
                let (dx, dy) = (x as f64 - c, c - y as f64);
                let r = (dx * dx + dy * dy).sqrt();
                let lum = film.color[film.index(x, y)].y as f64;
                if (8.0..18.0).contains(&r) && lum < 0.2 {
                    sx += dx / r;
                    sy += dy / r;
                }
            }
        }
        // Clockwise from 12 o'clock, as the clock reads (the face looks at the camera).
        sx.atan2(sy).rem_euclid(std::f64::consts::TAU)
    };
    let (a0, a1) = (hand_angle(0.0), hand_angle(1.5));
    // 1.5 s of camera time is D·1.5 = 3 s of the clock: a quarter turn.
    let turned = (a1 - a0).rem_euclid(std::f64::consts::TAU);
    assert!(
        (turned - std::f64::consts::FRAC_PI_2).abs() < 0.1,
        "hand turned {turned} rad"
    );
}

/// Objects that share a world line share one rest frame (one BVH, one intersection per ray);
/// different motions get their own.
#[test]
fn objects_with_one_world_line_collapse_to_one_frame() {
    let body = |second: &str| {
        scene(&format!(
            "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\n\
             [[sphere]]\nradius = 1\nmotion = {{ beta = 0.9, direction = [1, 0, 0] }}\n\
             [[cuboid]]\nsize = [1, 1, 1]\ntransform = {{ position = [0, 3, 0] }}\n{second}\n\
             [[cuboid]]\nsize = [1, 1, 1]\ntransform = {{ position = [0, 3, 0] }}\n{second}\n"
        ))
    };
    let shared = body("motion = { beta = 0.9, direction = [1, 0, 0] }");
    assert_eq!(shared.world.movers.len(), 2);
    let other = body("motion = { beta = 0.5, direction = [1, 0, 0] }");
    assert_eq!(other.world.movers.len(), 2);
    let still = body("");
    assert_eq!(still.world.movers.len(), 1);
}

/// The headlight on a moving emitter: an emissive sphere approaching a camera at rest at 0.6c
/// (D = 2) is 2⁴ = 16 times brighter (bolometric, docs/physics.md §2); receding, 1/16.
#[test]
fn a_moving_emitter_is_brighter_by_d_to_the_fourth() {
    for (dir, d) in [(1.0, 2.0f64), (-1.0, 0.5)] {
        let s = scene(&format!(
            "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nwidth = 8\nheight = 8\nfov_deg = 1\n\
             [effects]\nheadlight = true\n\
             [[sphere]]\nradius = 1\ntransform = {{ position = [0, 0, -30] }}\n\
             material = {{ albedo = [0, 0, 0], emission = [1, 1, 1] }}\n\
             motion = {{ beta = 0.6, direction = [0, 0, {dir}] }}\n"
        ));
        let film = common::render(&s);
        let centre = film.color[film.index(4, 4)];
        let expected = d.powi(4) as f32;
        assert!(
            (centre - glam::Vec3::splat(expected)).abs().max_element() < 1e-4 * expected,
            "{centre} vs {expected}"
        );
        let dl = film.doppler[film.index(4, 4)];
        assert!((dl as f64 - d).abs() < 1e-3, "D layer {dl}");
    }
}

/// Bad motions are refused with a position.
#[test]
fn bad_motions_are_errors() {
    let base = "speed_of_light = 1.0\n[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\n[[sphere]]\nradius = 1\n";
    for (motion, needle) in [
        ("motion = { beta = 1.0, direction = [1, 0, 0] }", "beta"),
        ("motion = { beta = 0.5 }", "direction"),
        ("motion = { start = 3 }", "needs a speed"),
        (
            "motion = { beta = 0.5, direction = [1, 0, 0], keyframes = [[0, 0, 0, 0]] }",
            "either keyframes",
        ),
        (
            "motion = { keyframes = [[0, 0, 0, 0], [1, 0.5, 0, 0], [2, 2.5, 0, 0]] }",
            "keyframes[1] and keyframes[2]: the object would travel 2 units in 1 s, 2.000000 \
             times the speed of light; it must move slower than light",
        ),
        (
            "motion = { keyframes = [[0, 0, 0, 0], [2, 0, 0, 0], [1, 0, 0, 0]] }",
            "keyframes[1] and keyframes[2]: times must increase, found 2 s then 1 s",
        ),
    ] {
        let e = terrell::Loaded::from_toml(
            &format!("{base}{motion}\n"),
            "bad.toml",
            "bad",
            std::path::Path::new("."),
        )
        .err()
        .unwrap_or_else(|| panic!("{motion} was accepted"))
        .to_string();
        assert!(e.starts_with("bad.toml:7:"), "{e}");
        assert!(e.contains(needle), "{motion}: {e}");
    }
}

/// The top-level structure over the movers' retarded images hands each camera ray exactly the
/// hits that testing every object would find (60 objects in random motions).
#[test]
fn the_top_level_structure_finds_what_testing_every_object_finds() {
    let mut rng = Lcg(60);
    let mut body = String::from("[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\ntime = 3\n");
    for _ in 0..60 {
        let p = DVec3::new(
            rng.next() * 40.0 - 20.0,
            rng.next() * 20.0 - 10.0,
            -rng.next() * 40.0 - 5.0,
        );
        let d = rng.unit();
        let beta = 0.99 * rng.next();
        body += &format!(
            "[[sphere]]\nradius = {}\nsegments = 12\ntransform = {{ position = [{}, {}, {}] }}\n\
             motion = {{ beta = {beta}, direction = [{}, {}, {}], start = {} }}\n",
            0.5 + rng.next() * 2.0,
            p.x,
            p.y,
            p.z,
            d.x,
            d.y,
            d.z,
            -rng.next() * 30.0
        );
    }
    let s = scene(&body);
    assert_eq!(s.world.movers.len(), 60);
    let int = Integrator::new(&s.world, &s.shot);
    let every = terrell::spacetime::Spacetime {
        world: &s.world.geometry,
        movers: &s.world.movers,
        light_travel_time: true,
        hide_models: true,
    };
    let event = terrell::relativity::Event::new(3.0, DVec3::ZERO);
    let (mut seen, mut n) = (std::collections::HashSet::new(), 0);
    for _ in 0..20_000 {
        let d = rng.unit();
        let (a, b) = (int.trace(d), every.closest(None, event, d));
        match (a, b) {
            (Some(a), Some(b)) => {
                assert_eq!((a.frame, a.hit.slot), (b.frame, b.hit.slot));
                assert_eq!(a.mu, b.mu);
                seen.insert(a.frame);
                n += 1;
            }
            (None, None) => {}
            _ => panic!("direction {d}: {a:?} vs {b:?}"),
        }
    }
    assert!(
        n > 1000 && seen.len() > 20,
        "{n} hits on {} objects",
        seen.len()
    );
}

/// With light-travel time switched off (the emulation of renderers without it), a moving
/// sphere is seen "now": the Lorentz-contracted ellipsoid at its current position, whose
/// outline from a point at distance d subtends tan θ = a/√(d² − b²) for the semi-axis a across
/// the view and b along it.
#[test]
fn without_light_travel_time_a_sphere_is_seen_contracted_where_it_is_now() {
    let (beta, radius, d): (f64, f64, f64) = (0.9, 1.0, 10.0);
    let gamma = 1.0 / (1.0 - beta * beta).sqrt();
    let motion = format!("beta = {beta}, direction = [1, 0, 0]");
    let s = lit_by_nothing()
        .set("effects", "light_travel_time", false)
        .sphere(radius, 400, [0.0, 0.0, -d], Some(&motion))
        .load();
    let int = Integrator::new(&s.world, &s.shot);
    // Widths from a centre just off the axis (a ray through the mesh's vertex there is an f32
    // edge case); to first order the sum of both sides does not depend on the offset.
    let c = DVec3::new(1e-5, 1.3e-5, -1.0).normalize();
    let (ux, uy) = (
        (DVec3::X - c * c.x).normalize(),
        (DVec3::Y - c * c.y).normalize(),
    );
    let half_x = 0.5 * (boundary(&int, c, ux, 0.5) + boundary(&int, c, -ux, 0.5));
    let half_y = 0.5 * (boundary(&int, c, uy, 0.5) + boundary(&int, c, -uy, 0.5));
    let b2 = (d * d - radius * radius).sqrt();
    let expect_x = (radius / gamma / b2).atan();
    let expect_y = (radius / b2).atan();
    assert!(
        (half_x - expect_x).abs() < 2e-5 * expect_x,
        "{half_x} vs {expect_x}"
    );
    assert!(
        (half_y - expect_y).abs() < 2e-5 * expect_y,
        "{half_y} vs {expect_y}"
    );
    // With light-travel time it is a circle instead, elsewhere (T6).
    let with = lit_by_nothing()
        .sphere(radius, 64, [0.0, 0.0, -d], Some(&motion))
        .load();
    assert!(!hits(&Integrator::new(&with.world, &with.shot), -DVec3::Z));
}
