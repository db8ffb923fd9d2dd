//! The Embree anchor (issue 7): Embree 3's single-ray closest hit and occlusion against
//! terrell's obvhs CWBVH on identical triangles and identical rays, 1 thread, in one run.
//! Needs libembree3 (Debian: `apt-get install libembree-dev`) and the `embree` feature:
//!
//! ```sh
//! cargo bench --features embree --bench embree
//! ```
//!
//! The renderer never links Embree; only this benchmark does, through the few C functions
//! below (embree3/rtcore.h, 3.13).

#[path = "scenes.rs"]
mod scenes;
use divan::{Bencher, black_box, counter::ItemsCount};
use glam::{DVec3, Vec3A};
use obvhs::ray::Ray;
use std::ffi::c_void;
use std::sync::LazyLock;
use terrell::Loaded;

fn main() {
    divan::main();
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

/// An Embree scene of the same triangles as a terrell world.
struct Embree {
    scene: *mut c_void,
}
unsafe impl Send for Embree {}
unsafe impl Sync for Embree {}

impl Embree {
    fn new(s: &Loaded) -> Self {
        let tris = s.world.geometry.accel.triangles();
        unsafe {
            let device = rtcNewDevice(c"threads=1".as_ptr());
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
            Embree { scene }
        }
    }

    fn closest(&self, r: &Ray) -> f32 {
        let mut rh = RtcRayHit {
            ray: rtc_ray(r),
            hit: RtcHit {
                geom_id: INVALID,
                inst_id: [INVALID],
                ..Default::default()
            },
        };
        unsafe { rtcIntersect1(self.scene, &mut context(), &mut rh) };
        if rh.hit.geom_id == INVALID {
            f32::INFINITY
        } else {
            rh.ray.tfar
        }
    }

    fn occluded(&self, r: &Ray) -> bool {
        let mut ray = rtc_ray(r);
        unsafe { rtcOccluded1(self.scene, &mut context(), &mut ray) };
        ray.tfar == f32::NEG_INFINITY
    }
}

use scenes::MILLION;

static SCENE: LazyLock<(Loaded, Embree)> = LazyLock::new(|| {
    let s = Loaded::from_toml(MILLION, "million", "million", std::path::Path::new(".")).unwrap();
    let e = Embree::new(&s);
    (s, e)
});

/// Camera rays (primary) and, from each camera-ray hit, a ray toward the sun (shadow).
fn rays(kind: &str) -> Vec<Ray> {
    let (s, _) = &*SCENE;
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

#[divan::bench(args = ["primary", "shadow"])]
fn embree(bencher: Bencher, kind: &str) {
    let (s, e) = &*SCENE;
    let rs = rays(kind);
    // Same rays, same triangles: the two must agree (up to rays grazing an edge).
    let (a, b) = rs.iter().fold((0i64, 0i64), |(a, b), r| {
        if kind == "primary" {
            (
                a + e.closest(r).is_finite() as i64,
                b + s.world.geometry.accel.closest_hit(*r).is_some() as i64,
            )
        } else {
            (
                a + e.occluded(r) as i64,
                b + s.world.geometry.accel.occluded(*r) as i64,
            )
        }
    });
    assert!(
        (a - b).abs() <= 1 + rs.len() as i64 / 1000,
        "Embree {a} hits, obvhs {b}"
    );
    count_hits(bencher, &rs, |r| {
        if kind == "primary" {
            e.closest(r).is_finite()
        } else {
            e.occluded(r)
        }
    });
}

/// Times `hit` over the rays `rs`, counting rays.
fn count_hits(bencher: Bencher, rs: &[Ray], hit: impl Fn(&Ray) -> bool) {
    bencher
        .counter(ItemsCount::new(rs.len()))
        .bench_local(|| black_box(rs.iter().filter(|r| hit(r)).count()));
}

/// terrell's traversal (the wide AVX2 one where the processor has it).
#[divan::bench(args = ["primary", "shadow"])]
fn terrell_obvhs(bencher: Bencher, kind: &str) {
    let (s, _) = &*SCENE;
    let accel = &s.world.geometry.accel;
    count_hits(bencher, &rays(kind), |r| {
        if kind == "primary" {
            accel.closest_hit(*r).is_some()
        } else {
            accel.occluded(*r)
        }
    });
}

/// obvhs' own portable (SSE2) traversal on the same rays, for the wide traversal's gain.
#[divan::bench(args = ["primary", "shadow"])]
fn obvhs_portable(bencher: Bencher, kind: &str) {
    let (s, _) = &*SCENE;
    let accel = &s.world.geometry.accel;
    count_hits(bencher, &rays(kind), |r| {
        if kind == "primary" {
            accel.closest_hit_portable(*r).is_some()
        } else {
            accel.occluded_portable(*r)
        }
    });
}
