//! Scenes and helpers shared by the benchmarks (included with `#[path = "scenes.rs"] mod
//! scenes;`).

/// Times whole renders of `scene` into a reused `width × height` film on one thread, counting
/// camera samples (one per pixel).
#[allow(dead_code)] // not every benchmark renders whole images
pub fn bench_render(bencher: divan::Bencher, scene: &terrell::Loaded) {
    let (width, height) = (scene.shot.camera().width, scene.shot.camera().height);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    let mut film = terrell::Film::new(width, height);
    bencher
        .counter(divan::counter::ItemsCount::new((width * height) as usize))
        .bench_local(|| {
            pool.install(|| terrell::render_into(&scene.world, &scene.shot, &mut film, &|_, _| {}))
        });
}

/// 1,051,330 triangles: a 512-band sphere, the towers and the ground.
#[allow(dead_code)] // not every benchmark uses it
pub const MILLION: &str = r#"
    name = "million"
    [camera]
    position = [0.0, 30.0, 90.0]
    look_at = [0.0, 25.0, 0.0]
    fov_deg = 50.0
    [[ground]]
    [[sphere]]
    radius = 25.0
    segments = 512
    transform = { position = [0.0, 25.0, 0.0] }
    [[lattice_tower]]
    height = 120.0
    transform = { position = [-60.0, 0.0, -60.0] }
    [[twisted_tower]]
    height = 90.0
    transform = { position = [60.0, 0.0, -60.0] }
"#;
