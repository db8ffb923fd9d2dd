//! The Embree anchor (issue 7): Embree 3's single-ray closest hit and occlusion against
//! terrell's obvhs CWBVH on identical triangles and identical rays, 1 thread, in one run.
//! Needs libembree3 (Debian: `apt-get install libembree-dev`) and the `embree` feature:
//!
//! ```sh
//! cargo bench --features embree --bench embree
//! TERRELL_BENCH_SCENE=my-mesh.toml cargo bench --features embree --bench embree   # your mesh
//! TERRELL_EMBREE_CHECK=only cargo bench --features embree --bench embree          # check only
//! TERRELL_EMBREE_ISA=avx2 cargo bench --features embree --bench embree           # Embree on AVX2
//! TERRELL_EMBREE_INTERLEAVED=1 cargo bench --features embree --bench embree       # in pairs
//! TERRELL_BENCH_BUILDS=1 cargo bench --features embree --bench embree             # builds
//! ```
//!
//! `TERRELL_BENCH_BUILDS` compares terrell's traversal through trees built in different ways
//! (obvhs' PLOC builder, terrell's binned-SAH one), interleaved in one process ([`builds`]);
//! it times no Embree.
//!
//! `TERRELL_EMBREE_INTERLEAVED` times each case's passes in pairs, Embree's and terrell's back to back, and
//! reports the median of the pairs' ratios: on a shared machine whose speed drifts from second
//! to second, a drift then slows both sides of a pair alike ([`interleaved`]).
//!
//! It times three meshes in one run: the million-triangle scene, the Stanford bunny (with
//! `TERRELL_SHARED`) and a scan-like rock of 887,679 triangles (`scan.rs`: marching
//! tetrahedra of a noisy sphere, dense and irregular, slivers included), and your scene file
//! too with `TERRELL_BENCH_SCENE`. Before timing anything it checks, per ray, that both return
//! the same answer on every scene: for camera rays, the same triangle at the same distance
//! (1e-4 relative) or both a miss; for shadow rays, the same occlusion; on at least 99.9 % of
//! the rays (a ray grazing a shared edge may take either triangle); and it prints both
//! libraries' build times. `.ci/run` runs the check.
//!
//! Embree's settings are fixed: `RTC_BUILD_QUALITY_HIGH`, one thread, single-ray calls
//! (`rtcIntersect1`, `rtcOccluded1`). The renderer never links Embree; only this benchmark
//! does, through the few C functions below (embree3/rtcore.h, 3.13).

#[path = "scan.rs"]
mod scan;
#[path = "scenes.rs"]
mod scenes;
use divan::{Bencher, black_box, counter::ItemsCount};
use glam::{DVec3, Vec3A};
use obvhs::ray::Ray;
use std::ffi::c_void;
use std::sync::LazyLock;
use terrell::Loaded;

fn main() {
    check();
    if std::env::var("TERRELL_EMBREE_CHECK").is_ok_and(|v| v == "only") {
        return;
    }
    if std::env::var_os("TERRELL_BENCH_BUILDS").is_some() {
        return builds();
    }
    if std::env::var_os("TERRELL_EMBREE_INTERLEAVED").is_some() {
        return interleaved();
    }
    divan::main();
}

/// The fraction of rays on which Embree and terrell must agree.
const AGREEMENT: f64 = 0.999;

/// Checks every scene ray by ray, and prints the agreement and the build times; panics below
/// [`AGREEMENT`].
fn check() {
    for t in SCENES.iter() {
        let accel = &t.scene.world.geometry.accel;
        let start = std::time::Instant::now();
        let rebuilt = terrell::accel::Accel::build(&accel.triangles());
        let terrell_build = start.elapsed().as_secs_f64();
        drop(rebuilt);
        let mut line = format!(
            "{} ({}): {} triangles; build: Embree {:.3} s, terrell {:.3} s",
            t.label,
            t.about,
            accel.len(),
            t.embree.build_seconds,
            terrell_build
        );
        for kind in ["primary", "shadow"] {
            let rs = rays_of(&t.scene, kind);
            let e = &t.embree;
            let agree = rs
                .iter()
                .filter(|r| {
                    if kind == "primary" {
                        match (e.closest(r), accel.closest_hit(**r)) {
                            (None, None) => true,
                            (Some((t, prim)), Some(h)) => {
                                prim == h.slot && (t - h.t).abs() <= 1e-4 * t.abs().max(1e-6)
                            }
                            _ => false,
                        }
                    } else {
                        e.occluded(r) == accel.occluded(**r)
                    }
                })
                .count();
            let fraction = agree as f64 / rs.len().max(1) as f64;
            line.push_str(&format!(
                "; {kind}: {agree} of {} rays agree ({:.3} %)",
                rs.len(),
                100.0 * fraction
            ));
            assert!(
                fraction >= AGREEMENT,
                "{}, {kind} rays: Embree and terrell agree on only {:.3} % (need {:.1} %)",
                t.label,
                100.0 * fraction,
                100.0 * AGREEMENT
            );
        }
        println!("{line}");
    }
}

#[repr(C, align(16))]
#[derive(Clone, Copy, Default)]
struct RtcRay {
    org: [f32; 3],
    tnear: f32,
    dir: [f32; 3],
    time: f32,
    tfar: f32,
    mask: u32,
    id: u32,
    flags: u32,
}

#[repr(C, align(16))]
#[derive(Clone, Copy, Default)]
struct RtcHit {
    ng: [f32; 3],
    u: f32,
    v: f32,
    prim_id: u32,
    geom_id: u32,
    inst_id: [u32; 1],
}

#[repr(C)]
#[derive(Clone, Copy, Default)]
struct RtcRayHit {
    ray: RtcRay,
    hit: RtcHit,
}

/// RTCIntersectContext with RTC_MAX_INSTANCE_LEVEL_COUNT = 1 and no min-width (3.13 build).
#[repr(C)]
struct RtcContext {
    flags: u32,
    filter: *const c_void,
    inst_id: [u32; 1],
}

const INVALID: u32 = u32::MAX;

#[link(name = "embree3")]
unsafe extern "C" {
    fn rtcNewDevice(config: *const i8) -> *mut c_void;
    fn rtcNewScene(device: *mut c_void) -> *mut c_void;
    fn rtcSetSceneBuildQuality(scene: *mut c_void, quality: u32);
    fn rtcNewGeometry(device: *mut c_void, kind: u32) -> *mut c_void;
    fn rtcSetNewGeometryBuffer(
        geometry: *mut c_void,
        kind: u32,
        slot: u32,
        format: u32,
        stride: usize,
        count: usize,
    ) -> *mut c_void;
    fn rtcCommitGeometry(geometry: *mut c_void);
    fn rtcAttachGeometry(scene: *mut c_void, geometry: *mut c_void) -> u32;
    fn rtcReleaseGeometry(geometry: *mut c_void);
    fn rtcCommitScene(scene: *mut c_void);
    fn rtcIntersect1(scene: *mut c_void, context: *mut RtcContext, rayhit: *mut RtcRayHit);
    fn rtcOccluded1(scene: *mut c_void, context: *mut RtcContext, ray: *mut RtcRay);
}

/// Embree's ray for an obvhs one.
fn rtc_ray(r: &Ray) -> RtcRay {
    RtcRay {
        org: r.origin.to_array(),
        tnear: r.tmin,
        dir: r.direction.to_array(),
        tfar: r.tmax,
        mask: u32::MAX,
        ..Default::default()
    }
}

/// rtcInitIntersectContext (an inline function in the C header): incoherent, no filter.
fn context() -> RtcContext {
    RtcContext {
        flags: 0,
        filter: std::ptr::null(),
        inst_id: [INVALID],
    }
}

/// Embree's device configuration: one thread, and Embree's own choice of instruction set
/// (its widest: AVX2 on dev-2c, AVX-512 where the processor has it), unless
/// `TERRELL_EMBREE_ISA` names one (`avx2`, `avx512`, ...), to tell the two apart.
fn device_config() -> std::ffi::CString {
    let config = match std::env::var("TERRELL_EMBREE_ISA") {
        Ok(isa) => format!("threads=1,isa={isa}"),
        Err(_) => "threads=1".to_string(),
    };
    std::ffi::CString::new(config).expect("no NUL in the configuration")
}

/// An Embree scene of the same triangles as a terrell world (in the BVH's slot order, so
/// Embree's primitive id is terrell's slot).
struct Embree {
    scene: *mut c_void,
    build_seconds: f64,
}
unsafe impl Send for Embree {}
unsafe impl Sync for Embree {}

impl Embree {
    fn new(s: &Loaded) -> Self {
        let tris = s.world.geometry.accel.triangles();
        let start = std::time::Instant::now();
        unsafe {
            let device = rtcNewDevice(device_config().as_ptr());
            let scene = rtcNewScene(device);
            rtcSetSceneBuildQuality(scene, 2); // RTC_BUILD_QUALITY_HIGH
            let geometry = rtcNewGeometry(device, 0); // RTC_GEOMETRY_TYPE_TRIANGLE
            let vertices = rtcSetNewGeometryBuffer(geometry, 1, 0, 0x9003, 12, tris.len() * 3)
                as *mut [f32; 3];
            let indices =
                rtcSetNewGeometryBuffer(geometry, 0, 0, 0x5003, 12, tris.len()) as *mut [u32; 3];
            for (i, t) in tris.iter().enumerate() {
                for (k, v) in [t.v0, t.v1, t.v2].into_iter().enumerate() {
                    *vertices.add(3 * i + k) = v.to_array();
                }
                *indices.add(i) = [3 * i as u32, 3 * i as u32 + 1, 3 * i as u32 + 2];
            }
            rtcCommitGeometry(geometry);
            rtcAttachGeometry(scene, geometry);
            rtcReleaseGeometry(geometry);
            rtcCommitScene(scene);
            Embree {
                scene,
                build_seconds: start.elapsed().as_secs_f64(),
            }
        }
    }

    /// The closest hit's distance and primitive.
    fn closest(&self, r: &Ray) -> Option<(f32, u32)> {
        let mut rh = RtcRayHit {
            ray: rtc_ray(r),
            hit: RtcHit {
                geom_id: INVALID,
                inst_id: [INVALID],
                ..Default::default()
            },
        };
        unsafe { rtcIntersect1(self.scene, &mut context(), &mut rh) };
        (rh.hit.geom_id != INVALID).then_some((rh.ray.tfar, rh.hit.prim_id))
    }

    fn occluded(&self, r: &Ray) -> bool {
        let mut ray = rtc_ray(r);
        unsafe { rtcOccluded1(self.scene, &mut context(), &mut ray) };
        ray.tfar == f32::NEG_INFINITY
    }
}

use scenes::MILLION;

/// One timed scene: its short label (the benchmarks' argument), what it is, and both
/// libraries' acceleration structures of its triangles.
struct Timed {
    label: String,
    about: String,
    scene: Loaded,
    embree: Embree,
}

/// The timed scenes, all in one run: the million-triangle scene, the Stanford bunny (with
/// `TERRELL_SHARED`), the scan-like rock, and `TERRELL_BENCH_SCENE` (a scene file) if set.
static SCENES: LazyLock<Vec<Timed>> = LazyLock::new(|| {
    let mut scenes = vec![(
        "million".to_string(),
        "sphere, towers and ground".to_string(),
        Loaded::from_toml(MILLION, "million", "million", std::path::Path::new(".")).unwrap(),
    )];
    if std::env::var("TERRELL_SHARED").is_ok() {
        let bunny = Loaded::open("scenes/bunny.toml").expect("scenes/bunny.toml");
        scenes.push(("bunny".into(), "scenes/bunny.toml".into(), bunny));
    }
    scenes.push((
        "rock".into(),
        "scan-like: marching tetrahedra of a noisy sphere".into(),
        scan::scene(&std::env::temp_dir(), 224),
    ));
    if let Ok(path) = std::env::var("TERRELL_BENCH_SCENE") {
        let s = Loaded::open(&path).unwrap_or_else(|e| panic!("TERRELL_BENCH_SCENE: {e}"));
        let stem = std::path::Path::new(&path)
            .file_stem()
            .map(|s| s.to_string_lossy());
        scenes.push((stem.unwrap_or_default().into_owned(), path, s));
    }
    scenes
        .into_iter()
        .map(|(label, about, scene)| Timed {
            embree: Embree::new(&scene),
            label,
            about,
            scene,
        })
        .collect()
});

/// The benchmarks' arguments: "SCENE primary" and "SCENE shadow" for every timed scene.
fn cases() -> Vec<&'static str> {
    SCENES
        .iter()
        .flat_map(|t| ["primary", "shadow"].map(|k| format!("{} {k}", t.label)))
        .map(|c| &*Box::leak(c.into_boxed_str()))
        .collect()
}

/// The scene and the rays (camera rays, or from each camera-ray hit a ray toward the sun) of
/// a case, and whether they are camera rays.
fn case(c: &str) -> (&'static Timed, Vec<Ray>, bool) {
    let (label, kind) = c.rsplit_once(' ').expect("SCENE KIND");
    let t = SCENES
        .iter()
        .find(|t| t.label == label)
        .expect("a timed scene");
    (t, rays_of(&t.scene, kind), kind == "primary")
}

/// [`rays`] of the scene `s`: 256 × 256 camera rays through its camera.
fn rays_of(s: &Loaded, kind: &str) -> Vec<Ray> {
    let mut c = s.shot.camera().clone();
    c.width = 256;
    c.height = 256;
    let r = c.rays();
    let origin = c.position.as_vec3a();
    let primary: Vec<Ray> = (0..256 * 256)
        .map(|i| {
            let d = r
                .direction((i % 256) as f64 + 0.5, (i / 256) as f64 + 0.5)
                .get();
            Ray::new(origin, d.as_vec3a(), 0.0, f32::INFINITY)
        })
        .collect();
    if kind == "primary" {
        return primary;
    }
    let sun = DVec3::new(0.4, 0.8, 0.3).normalize().as_vec3a();
    primary
        .iter()
        .filter_map(|ray| {
            s.world.geometry.accel.closest_hit(*ray).map(|h| {
                let p = ray.origin + ray.direction * h.t;
                Ray::new(p + Vec3A::splat(1e-3) * sun, sun, 0.0, f32::INFINITY)
            })
        })
        .collect()
}

/// Each case's two libraries, one right after the other: "SCENE KIND: embree", then
/// "SCENE KIND: terrell". Divan runs a benchmark's arguments in turn, so each ratio compares
/// runs seconds apart, not the whole of one library's benchmarks against the other's minutes
/// later, while this shared machine's neighbours come and go.
fn pairs() -> Vec<&'static str> {
    cases()
        .into_iter()
        .flat_map(|c| ["embree", "terrell"].map(|l| format!("{c}: {l}")))
        .map(|c| &*Box::leak(c.into_boxed_str()))
        .collect()
}

/// Passes per library and case in [`interleaved`].
const PAIRS: usize = 100;

/// Every case timed in pairs of passes over its rays, one by Embree and one by terrell, back
/// to back (which goes first alternates), after one pass of each to warm the caches. Prints,
/// per case, each library's median and fastest pass, and Embree's time over terrell's: the
/// median over the pairs, then the ratio of the fastest passes. Above 1 terrell is faster.
fn interleaved() {
    let time = |f: &dyn Fn() -> usize| {
        let start = std::time::Instant::now();
        black_box(f());
        start.elapsed().as_secs_f64()
    };
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "Embree / terrell in {PAIRS} pairs of passes, back to back (above 1: terrell is faster)"
    );
    for c in cases() {
        let (t, rs, primary) = case(c);
        let accel = &t.scene.world.geometry.accel;
        let e = &t.embree;
        let embree = || {
            if primary {
                rs.iter().filter(|r| e.closest(r).is_some()).count()
            } else {
                rs.iter().filter(|r| e.occluded(r)).count()
            }
        };
        let terrell = || {
            if primary {
                rs.iter()
                    .filter(|r| accel.closest_hit(**r).is_some())
                    .count()
            } else {
                rs.iter().filter(|r| accel.occluded(**r)).count()
            }
        };
        black_box((embree(), terrell()));
        let (mut te, mut tt, mut ratios) = (vec![], vec![], vec![]);
        for k in 0..PAIRS {
            let (a, b) = if k % 2 == 0 {
                let a = time(&embree);
                (a, time(&terrell))
            } else {
                let b = time(&terrell);
                (time(&embree), b)
            };
            te.push(a);
            tt.push(b);
            ratios.push(a / b);
        }
        // Sorted by `median`, so the fastest pass is then the first.
        let (me, mt, mr) = (median(&mut te), median(&mut tt), median(&mut ratios));
        let (fe, ft) = (te[0], tt[0]);
        println!(
            "{c}: Embree {:.3} ms ({:.3}), terrell {:.3} ms ({:.3}), median (fastest), {} rays; \
             Embree / terrell: **{mr:.2}×** ({:.2}×)",
            me * 1e3,
            fe * 1e3,
            mt * 1e3,
            ft * 1e3,
            rs.len(),
            fe / ft,
        );
    }
}

/// Rounds in [`builds`].
const ROUNDS: usize = 30;

/// terrell's traversal through trees of the same triangles built in different ways: obvhs'
/// PLOC builder (its `slow_build` preset with the build's reinsertion budget,
/// [`terrell::accel::reinsertion_ratio`]; terrell's build until 2026-12-24), PLOC with
/// reinsertion over every node, and terrell's own binned-SAH build ([`Build::Sah`]): per case,
/// each tree's build time (on all threads) and, over [`ROUNDS`] rounds of one pass per tree
/// (the order rotating), the median of each round's time ratio to the first tree's. Above 1
/// the tree is faster.
fn builds() {
    use obvhs::BvhBuildParams;
    use terrell::accel::{Accel, Build, reinsertion_ratio};
    println!("terrell's trees by builder, {ROUNDS} rounds, interleaved");
    for t in SCENES.iter() {
        let triangles = t.scene.world.geometry.accel.triangles();
        let ploc = |fraction: f32| {
            Build::Ploc(BvhBuildParams {
                reinsertion_batch_ratio: fraction,
                ..BvhBuildParams::slow_build()
            })
        };
        let builds = [
            ("ploc, budget", ploc(reinsertion_ratio(triangles.len()))),
            ("ploc, all nodes", ploc(1.0)),
            ("sah", Build::Sah),
        ];
        let trees: Vec<(&str, Accel, f64)> = builds
            .iter()
            .map(|&(name, build)| {
                let start = std::time::Instant::now();
                let accel = Accel::build_by(&triangles, build);
                (name, accel, start.elapsed().as_secs_f64())
            })
            .collect();
        for kind in ["primary", "shadow"] {
            let rs = rays_of(&t.scene, kind);
            let pass = |a: &Accel| {
                let start = std::time::Instant::now();
                let n = if kind == "primary" {
                    rs.iter().filter(|r| a.closest_hit(**r).is_some()).count()
                } else {
                    rs.iter().filter(|r| a.occluded(**r)).count()
                };
                black_box(n);
                start.elapsed().as_secs_f64()
            };
            // times[round][tree], each round starting one tree later.
            let times: Vec<Vec<f64>> = (0..ROUNDS)
                .map(|round| {
                    let mut row = vec![0.0; trees.len()];
                    for k in (0..trees.len()).map(|k| (k + round) % trees.len()) {
                        row[k] = pass(&trees[k].1);
                    }
                    row
                })
                .collect();
            let cells: Vec<String> = trees
                .iter()
                .enumerate()
                .map(|(k, (name, _, build))| {
                    let mut ratios: Vec<f64> = times.iter().map(|row| row[0] / row[k]).collect();
                    ratios.sort_by(f64::total_cmp);
                    format!("{name}: {:.3}× (build {build:.2} s)", ratios[ROUNDS / 2])
                })
                .collect();
            println!("{} {kind}: {}", t.label, cells.join(", "));
        }
    }
}

/// Embree's and terrell's traversal (the wide AVX2 one where the processor has it) in turn,
/// on the same rays: closest hits for camera rays, occlusion for shadow rays.
#[divan::bench(args = pairs())]
fn pair(bencher: Bencher, c: &str) {
    let (c, library) = c.rsplit_once(": ").expect("CASE: LIBRARY");
    let (t, rs, primary) = case(c);
    let accel = &t.scene.world.geometry.accel;
    let e = &t.embree;
    match (library, primary) {
        ("embree", true) => count_hits(bencher, &rs, |r| e.closest(r).is_some()),
        ("embree", false) => count_hits(bencher, &rs, |r| e.occluded(r)),
        (_, true) => count_hits(bencher, &rs, |r| accel.closest_hit(*r).is_some()),
        (_, false) => count_hits(bencher, &rs, |r| accel.occluded(*r)),
    }
}

/// Times `hit` over the rays `rs`, counting rays.
fn count_hits(bencher: Bencher, rs: &[Ray], hit: impl Fn(&Ray) -> bool) {
    bencher
        .counter(ItemsCount::new(rs.len()))
        .bench_local(|| black_box(rs.iter().filter(|r| hit(r)).count()));
}

/// obvhs' own portable (SSE2) traversal on the same rays, for the wide traversal's gain.
#[divan::bench(args = cases())]
fn obvhs_portable(bencher: Bencher, c: &str) {
    let (t, rs, primary) = case(c);
    let accel = &t.scene.world.geometry.accel;
    count_hits(bencher, &rs, |r| {
        if primary {
            accel.closest_hit_portable(*r).is_some()
        } else {
            accel.occluded_portable(*r)
        }
    });
}
