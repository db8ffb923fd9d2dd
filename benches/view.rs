//! The viewer's frame loop, headless: `Viewer::frame` on the default scene (its sun, with
//! shadows) with the headlight on, the speed changing every frame (so every frame is a
//! moving one at 1 spp), with the resolution adaptation off. What a frame costs here is what
//! `terrell view` shows per frame, but for presenting it (measured separately in
//! docs/benchmarks-log.md). Also the spectral Doppler path at a lower resolution.
//!
//! `cargo bench --bench view` (all threads; a frame is one parallel render).

use divan::Bencher;
use std::sync::LazyLock;
use terrell::Loaded;
use terrell::drivers::view::{Input, Key, Viewer};

fn main() {
    divan::main();
}

static SCENE: LazyLock<Loaded> = LazyLock::new(|| Loaded::open("default").unwrap());

fn moving(bencher: Bencher, size: (u32, u32), doppler: bool) {
    let s = &*SCENE;
    let mut v = Viewer::new(&s.world, &s.shot, None, size).unwrap();
    v.adapt = false;
    v.set_scale(1.0);
    v.input(Input::Press(Key::Headlight));
    if doppler {
        v.input(Input::Press(Key::Doppler));
    }
    let mut faster = true;
    bencher.bench_local(|| {
        // Every frame a new speed (0.6c and 0.7c in turn), so every frame is a moving one,
        // at one place (flying would change what is in view from sample to sample).
        v.input(Input::Press(if faster { Key::Plus } else { Key::Minus }));
        faster = !faster;
        v.frame().unwrap().is_some()
    });
}

#[divan::bench(args = [(480, 270), (960, 540)], sample_count = 30)]
fn frame_moving_headlight(bencher: Bencher, size: (u32, u32)) {
    moving(bencher, size, false);
}

#[divan::bench(args = [(320, 180), (480, 270)], sample_count = 30)]
fn frame_moving_spectral_doppler(bencher: Bencher, size: (u32, u32)) {
    moving(bencher, size, true);
}

/// The viewer's shot with the headlight on, as one moving frame of `size` renders it.
fn moving_shot(size: (u32, u32)) -> terrell::Shot {
    let s = &*SCENE;
    let mut v = Viewer::new(&s.world, &s.shot, None, size).unwrap();
    v.input(Input::Press(Key::Headlight));
    let mut shot = v.still_shot().unwrap();
    shot.set_size(size.0, size.1).unwrap().set_spp(1).unwrap();
    shot
}

/// The render alone, for the frame loop's overhead: `render::render` of the same moving shot.
#[divan::bench(args = [(480, 270)], sample_count = 30)]
fn render_alone_headlight(bencher: Bencher, size: (u32, u32)) {
    let shot = moving_shot(size);
    bencher.bench_local(|| terrell::render::render(&SCENE.world, &shot, &|_, _| {}).unwrap());
}

/// What the frame adds to the render: the film tone-mapped and encoded for the window
/// (`output::display_image`), at the frame's size.
#[divan::bench(args = [(480, 270)], sample_count = 30)]
fn display_alone(bencher: Bencher, size: (u32, u32)) {
    let shot = moving_shot(size);
    let film = terrell::render::render(&SCENE.world, &shot, &|_, _| {}).unwrap();
    let display = shot.settings().display;
    bencher.bench_local(|| terrell::output::display_image(&film, &display));
}
