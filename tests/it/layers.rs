//! Every layer of a film survives every path a film takes — a still, progressive passes, a
//! checkpoint and its resume, the EXR and tile assembly, a side-by-side journey frame — and
//! every row of the layer table is in the docs. The copies below destructure `Film` and
//! `PixelSum` without `..`, so a new field does not compile until it is handled here too.

use crate::common::{lit_scene, render, root, tempdir::tempdir};
use glam::Vec3;
use terrell::drivers::animate::side_by_side;
use terrell::film::{Accumulation, Film, LAYERS, PixelSum};
use terrell::output::{checkpoint, read_layers, write_exr};
use terrell::render::Integrator;
use terrell::render::progressive::{self, Ended, Schedule};

/// A scene where every layer varies: a lit sphere on a ground under a sky, two objects, at
/// 0.6c, 3 samples a pixel.
fn scene(spp: u32) -> terrell::Loaded {
    lit_scene(24, 16, spp, "", "[observer]\nbeta = 0.6\n")
}

/// Columns `x0..x1` of `f`, written field by field (not through the layer table under test).
fn columns(f: &Film, x0: u32, x1: u32) -> Film {
    let Film {
        width,
        height,
        color,
        depth,
        doppler,
        direction,
        object,
        albedo,
        normal,
        variance,
        samples,
    } = f;
    fn crop<T: Copy>(v: &[T], width: u32, height: u32, x0: u32, x1: u32) -> Vec<T> {
        (0..height)
            .flat_map(|y| (x0..x1).map(move |x| (y * width + x) as usize))
            .map(|i| v[i])
            .collect()
    }
    let (w, h) = (*width, *height);
    Film {
        width: x1 - x0,
        height: h,
        color: crop(color, w, h, x0, x1),
        depth: crop(depth, w, h, x0, x1),
        doppler: crop(doppler, w, h, x0, x1),
        direction: crop(direction, w, h, x0, x1),
        object: crop(object, w, h, x0, x1),
        albedo: crop(albedo, w, h, x0, x1),
        normal: crop(normal, w, h, x0, x1),
        variance: crop(variance, w, h, x0, x1),
        samples: crop(samples, w, h, x0, x1),
    }
}

/// Every layer of the still is set, not left at its blank value (else the paths below would
/// prove nothing about it).
fn assert_every_layer_varies(film: &Film) {
    let blank = Film::new(film.width, film.height);
    for layer in LAYERS {
        let n = film.color.len();
        let differs = (0..n).any(|i| (layer.get)(film, i) != (layer.get)(&blank, i));
        assert!(differs, "the test scene leaves layer {} blank", layer.name);
    }
}

#[test]
fn every_layer_survives_the_exr_and_tile_assembly() {
    let film = render(&scene(3));
    assert_every_layer_varies(&film);
    let dir = tempdir().unwrap();
    let path = dir.path().join("still.exr");
    write_exr(&film, &[], &path).unwrap();
    let back = read_layers(&path).unwrap().film(film.width, film.height);
    assert_eq!(back.unwrap(), film);
}

#[test]
fn every_layer_survives_a_side_by_side_journey_frame() {
    let film = render(&scene(3));
    let (left, right) = (columns(&film, 0, 10), columns(&film, 10, film.width));
    assert_eq!(side_by_side(&[left.clone(), right.clone()]), film);
    // Before the layer table, the side-by-side frame lost the variance and the sample count.
    let pair = side_by_side(&[film.clone(), left.clone()]);
    assert_eq!(columns(&pair, 0, film.width), film);
    assert_eq!(columns(&pair, film.width, pair.width), left);
}

#[test]
fn every_layer_of_a_progressive_render_equals_the_still() {
    let s = scene(4);
    let mut acc = Accumulation::new(24, 16);
    let integrator = Integrator::new(&s.world, &s.shot);
    let schedule = Schedule {
        spp: 4,
        pass: 3,
        time_limit: None,
        target_error: None,
        min_spp: 4,
        stop: None,
    };
    let ended = progressive::render(
        &integrator,
        &mut acc,
        &schedule,
        &mut |_| Ok(()),
        &|_, _| {},
    );
    assert_eq!(ended.unwrap(), Ended::Complete);
    assert_eq!(acc.film(), render(&s));
}

#[test]
fn every_field_of_a_pixel_sum_survives_a_checkpoint() {
    // Any spread of values will do; a small xorshift keeps the test free of a dependency.
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32
    };
    let mut v = || Vec3::new(next(), next() * 3.0, -next());
    let sums: Vec<PixelSum> = (0..6 * 4)
        .map(|i| PixelSum {
            color: v(),
            color2: v(),
            depth: 1.0 + i as f64 / 3.0,
            hits: i as u32 % 5,
            doppler: 0.5 + (i as f64).sqrt(),
            direction: v(),
            object: Some(if i % 7 == 0 { u32::MAX } else { i as u32 }),
            albedo: v(),
            normal: v(),
        })
        .collect();
    let acc = Accumulation {
        width: 6,
        height: 4,
        samples: (0..24).map(|i| 1 + i % 3).collect(),
        sums,
    };
    let dir = tempdir().unwrap();
    let path = dir.path().join("state.exr");
    checkpoint::write(&acc, "layers", &path).unwrap();
    assert_eq!(checkpoint::read(&path, "layers", (6, 4)).unwrap(), acc);
}

/// ARCHITECTURE.md's table of layers is the table in `film/layers.rs`, row by row.
#[test]
fn every_layer_is_in_the_docs() {
    let docs = std::fs::read_to_string(root().join("ARCHITECTURE.md")).unwrap();
    for layer in LAYERS {
        let channels = (layer.channels.iter())
            .map(|c| format!("`{c}`"))
            .collect::<Vec<_>>()
            .join(" ");
        let row = format!("| {} | {channels} | {} |", layer.name, layer.meaning);
        assert!(docs.contains(&row), "ARCHITECTURE.md lacks the row\n{row}");
    }
}
