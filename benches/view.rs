//! The viewer's frame loop, headless: `Viewer::frame` on the default scene (its sun, with
//! shadows) with the headlight on, flying (every frame a new shot, so every frame is a
//! moving one at 1 spp), with the resolution adaptation off. What a frame costs here is what
//! `terrell view` shows per frame, but for presenting it (measured separately in
//! BENCHMARKS.md). Also the spectral Doppler path at a lower resolution.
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

fn flying(bencher: Bencher, size: (u32, u32), doppler: bool) {
    let s = &*SCENE;
    let mut v = Viewer::new(&s.world, &s.shot, None, size).unwrap();
    v.adapt = false;
    v.set_scale(1.0);
    v.input(Input::Press(Key::Headlight));
    if doppler {
        v.input(Input::Press(Key::Doppler));
    }
    v.flight.running = true;
    bencher.bench_local(|| {
        // A 30 fps frame's worth of flight: the shot changes, as it does while flying.
        v.advance(1.0 / 30.0);
        v.frame().unwrap().is_some()
    });
}

#[divan::bench(args = [(480, 270), (960, 540)], sample_count = 30)]
fn frame_flying_headlight(bencher: Bencher, size: (u32, u32)) {
    flying(bencher, size, false);
}

#[divan::bench(args = [(320, 180), (480, 270)], sample_count = 30)]
fn frame_flying_spectral_doppler(bencher: Bencher, size: (u32, u32)) {
    flying(bencher, size, true);
}
