//! A still split into tiles that separate processes (or machines) render, and their assembly
//! into the image one process would have made, bit for bit: a pixel's samples depend only on
//! the scene, the seed and the pixel, and the stars' splats land on each tile's pixels in the
//! order they land on the whole image's (`render::render_window`).
//!
//! A tile is `STEM.tile-X0-X1-Y0-Y1.exr`: the window's layers, the scene's parameters, the
//! window and the image size, and a digest of everything that makes its pixels (the scene,
//! the shot, the samples, the seed). [`assemble`] refuses tiles of another scene, shot or
//! seed, overlapping tiles and missing pixels, each in one line.

use super::still::{Still, fingerprint};
use super::task::Task;
use crate::error::{Error, Result};
use crate::film::{Film, NO_OBJECT};
use crate::output;
use crate::render::{self, PixelBounds};
use crate::shot::Shot;
use crate::world::World;
use crate::world::digest::Digest;
use std::path::{Path, PathBuf};

/// Parses pbrt-v4's `x0,x1,y0,y1` (half-open).
pub fn parse_bounds(s: &str) -> std::result::Result<PixelBounds, String> {
    let v: Vec<u32> = s
        .split(',')
        .map(|t| t.trim().parse::<u32>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| format!("expected x0,x1,y0,y1 (whole numbers), found {s:?}"))?;
    match v[..] {
        [x0, x1, y0, y1] if x0 < x1 && y0 < y1 => Ok(PixelBounds { x0, x1, y0, y1 }),
        [_, _, _, _] => Err(format!("{s:?}: x0 < x1 and y0 < y1 are needed (half-open)")),
        _ => Err(format!("expected x0,x1,y0,y1, found {s:?}")),
    }
}

/// Tile `task` of a `width` × `height` image: a band of whole rows, the rows split as a
/// job's frames are ([`Task::share`]).
pub fn tile_bounds(task: Task, (width, height): (u32, u32)) -> PixelBounds {
    let rows = task.share(0..height);
    PixelBounds {
        x0: 0,
        x1: width,
        y0: rows.start,
        y1: rows.end,
    }
}

/// The file of the tile `bounds` of `stem`.
pub fn tile_path(stem: &Path, b: PixelBounds) -> PathBuf {
    let mut name = stem.as_os_str().to_owned();
    name.push(format!(".tile-{}-{}-{}-{}.exr", b.x0, b.x1, b.y0, b.y1));
    PathBuf::from(name)
}

/// What makes a tile's pixels: the still's fingerprint (scene, shot, seed) with the samples.
fn tile_digest(world: &World, shot: &Shot) -> String {
    let text = format!("{}spp={}", fingerprint(world, shot), shot.settings().spp);
    Digest::of_debug(&text)
}

/// Renders the tile `bounds` of `shot` and writes it as [`tile_path`]; returns the path.
pub fn render_tile(
    world: &World,
    shot: &Shot,
    bounds: PixelBounds,
    stem: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<PathBuf> {
    let film = render::render_window(world, shot, bounds, progress)?;
    let cam = shot.camera();
    let mut meta = super::metadata(world, shot);
    meta.push(("tile.bounds".into(), bounds.to_string()));
    meta.push(("tile.image".into(), format!("{}x{}", cam.width, cam.height)));
    meta.push(("tile.digest".into(), tile_digest(world, shot)));
    let path = tile_path(stem, bounds);
    output::write_exr(&film, &meta, &path)?;
    Ok(path)
}

/// The tiles of `stem` on disk, sorted by name.
fn tiles_of(stem: &Path) -> Result<Vec<PathBuf>> {
    let dir = match stem.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let prefix = format!(
        "{}.tile-",
        stem.file_name()
            .map_or(String::new(), |n| n.to_string_lossy().into_owned())
    );
    let entries = std::fs::read_dir(&dir)
        .map_err(|e| Error::file(&dir, format!("cannot list the folder: {e}")))?;
    let mut tiles: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .map(|n| n.to_string_lossy())
                .is_some_and(|n| n.starts_with(&prefix) && n.ends_with(".exr"))
        })
        .collect();
    tiles.sort();
    if tiles.is_empty() {
        return Err(Error::file(
            stem,
            format!(
                "no tiles to assemble (expected {prefix}X0-X1-Y0-Y1.exr in {})",
                dir.display()
            ),
        ));
    }
    Ok(tiles)
}

/// Assembles the tiles of `stem` into the still of `shot` of `world`, refusing tiles made of
/// anything else, overlaps and missing pixels.
pub fn assemble(world: &World, shot: &Shot, stem: &Path) -> Result<Still> {
    let cam = shot.camera();
    let (w, h) = (cam.width, cam.height);
    let digest = tile_digest(world, shot);
    let image = format!("{w}x{h}");
    // The whole film is held at once: checked against the memory budget first.
    render::check_memory(w, h)?;
    let mut film = Film::new(w, h);
    // Which tile holds each pixel, to name overlaps.
    let mut owner: Vec<Option<usize>> = vec![None; w as usize * h as usize];
    let tiles = tiles_of(stem)?;
    for (t, path) in tiles.iter().enumerate() {
        let layers = output::read_layers(path)?;
        let attr = |key: &str| {
            layers
                .attributes
                .iter()
                .find(|(k, _)| k == &format!("terrell.{key}"))
                .map(|(_, v)| v.as_str())
        };
        if attr("tile.digest") != Some(digest.as_str()) || attr("tile.image") != Some(&image) {
            return Err(Error::file(
                path,
                "is a tile of another scene, shot, sample count, seed or image size than this \
                 one: render it again with the same options",
            ));
        }
        let b = attr("tile.bounds")
            .ok_or("no tile.bounds")
            .and_then(|s| parse_bounds(s).map_err(|_| "a malformed tile.bounds"))
            .map_err(|m| Error::file(path, format!("has {m} in its header")))?;
        let (tw, th) = (b.x1 - b.x0, b.y1 - b.y0);
        if b.x1 > w || b.y1 > h {
            return Err(Error::file(
                path,
                format!("its window {b} is outside the {w} × {h} image"),
            ));
        }
        let n = tw as usize * th as usize;
        let channel = |name: &str| -> Result<&[f32]> {
            layers
                .channel(name)
                .filter(|v| v.len() == n)
                .ok_or_else(|| Error::file(path, format!("has no {name} channel of {tw} × {th}")))
        };
        let vec3 = |names: [&str; 3]| -> Result<Vec<glam::Vec3>> {
            let [a, b, c] = [channel(names[0])?, channel(names[1])?, channel(names[2])?];
            Ok((0..n).map(|i| glam::Vec3::new(a[i], b[i], c[i])).collect())
        };
        let color = vec3(["R", "G", "B"])?;
        let direction = vec3(["dir.X", "dir.Y", "dir.Z"])?;
        let albedo = vec3(["albedo.R", "albedo.G", "albedo.B"])?;
        let normal = vec3(["N.X", "N.Y", "N.Z"])?;
        let variance = vec3(["variance.R", "variance.G", "variance.B"])?;
        let (depth, doppler, id, spp) = (
            channel("Z")?,
            channel("D")?,
            channel("id")?,
            channel("spp")?,
        );
        for ty in 0..th {
            for tx in 0..tw {
                let (x, y) = (b.x0 + tx, b.y0 + ty);
                let (i, j) = (film.index(x, y), (ty * tw + tx) as usize);
                if let Some(other) = owner[i] {
                    return Err(Error::file(
                        path,
                        format!("overlaps {} at pixel ({x}, {y})", tiles[other].display()),
                    ));
                }
                owner[i] = Some(t);
                film.color[i] = color[j];
                film.direction[i] = direction[j];
                film.albedo[i] = albedo[j];
                film.normal[i] = normal[j];
                film.variance[i] = variance[j];
                film.depth[i] = depth[j];
                film.doppler[i] = doppler[j];
                film.object[i] = if id[j] < 0.0 { NO_OBJECT } else { id[j] as u32 };
                film.samples[i] = spp[j] as u32;
            }
        }
    }
    let missing = owner.iter().filter(|o| o.is_none()).count();
    if let Some(first) = owner.iter().position(|o| o.is_none()) {
        let (x, y) = (first as u32 % w, first as u32 / w);
        return Err(Error::file(
            stem,
            format!(
                "the {} tiles leave {missing} of the {w} × {h} pixels uncovered, the first at \
                 ({x}, {y}): render the missing tiles",
                tiles.len()
            ),
        ));
    }
    let samples = w as u64 * h as u64 * shot.settings().spp as u64;
    Ok(Still {
        film,
        samples,
        samples_this_run: 0,
        spp_reached: None,
        note: format!(" (assembled from {} tiles)", tiles.len()),
    })
}
