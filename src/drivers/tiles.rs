//! A still split into tiles that separate processes (or machines) render, and their assembly
//! into the image one process would have made, bit for bit: a pixel's samples depend only on
//! the scene, the seed and the pixel, and the stars' splats land on each tile's pixels in the
//! order they land on the whole image's (`render::render_window`).
//!
//! A tile is `STEM.tile-X0-X1-Y0-Y1.exr`: the window's layers, the scene's parameters, the
//! window and the image size, and a digest of everything that makes its pixels (the scene,
//! the shot, the samples, the seed, the adaptive target). [`assemble`] refuses tiles of
//! another scene, shot or seed, overlapping tiles and missing pixels, each in one line.
//!
//! A tile rendered progressively keeps its exact sums in `STEM.tile-X0-X1-Y0-Y1.checkpoint.exr`,
//! so that a task stopped by its scheduler (SIGTERM) resumes where it stopped; a tile whose
//! file is already there, of this scene, is not rendered again. [`status`] says which are done.

use super::still::{Progressive, Still, fingerprint, render_progressive, window_fingerprint};
use super::task::Task;
use crate::error::{Error, Result};
use crate::film::Film;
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

/// The default checkpoint of the tile `bounds` of `stem`, beside its tile.
pub fn checkpoint_path(stem: &Path, b: PixelBounds) -> PathBuf {
    tile_path(stem, b).with_extension("checkpoint.exr")
}

/// What makes a tile's pixels: the still's fingerprint (scene, shot, seed) with the samples
/// and the adaptive target (a pixel's samples under adaptive sampling depend on it).
fn tile_digest(world: &World, shot: &Shot, adaptive: Option<f32>) -> String {
    let mut text = format!("{}spp={}", fingerprint(world, shot), shot.settings().spp);
    if let Some(target) = adaptive {
        text.push_str(&format!(";adaptive={target}"));
    }
    Digest::of_debug(&text)
}

/// The header attribute `key` (without `terrell.`) of a tile read as `layers`.
fn attribute<'a>(layers: &'a output::ExrLayers, key: &str) -> Option<&'a str> {
    layers
        .attributes
        .iter()
        .find(|(k, _)| k.strip_prefix("terrell.") == Some(key))
        .map(|(_, v)| v.as_str())
}

/// What [`render_tile`] did.
#[derive(Debug, PartialEq, Eq)]
pub enum TileOutcome {
    /// The tile was rendered (or resumed and finished) and written here.
    Rendered(PathBuf),
    /// This tile of this scene was already here: nothing was rendered.
    AlreadyDone(PathBuf),
}

/// Renders the tile `bounds` of `shot` and writes it as [`tile_path`], unless that file is
/// already a tile of this scene. With `how` it renders progressively (`how.window` is set to
/// `bounds`; a time limit is refused, as it would leave tiles of different sample counts),
/// checkpointed and stoppable like a whole still.
pub fn render_tile(
    world: &World,
    shot: &Shot,
    bounds: PixelBounds,
    stem: &Path,
    how: Option<&Progressive>,
    notice: &dyn Fn(&str),
    progress: &(dyn Fn(u64, u64) + Sync),
) -> Result<TileOutcome> {
    if how.is_some_and(|h| h.time_limit.is_some()) {
        return Err(Error::Option {
            option: "--time-limit",
            message: "tiles stopped by time would hold different sample counts: give a tile \
                      its samples (--spp), with --checkpoint to survive being stopped"
                .into(),
        });
    }
    let adaptive = how.and_then(|h| h.adaptive);
    let digest = tile_digest(world, shot, adaptive);
    let path = tile_path(stem, bounds);
    if path.exists()
        && output::read_layers(&path).is_ok_and(|l| attribute(&l, "tile.digest") == Some(&digest))
    {
        return Ok(TileOutcome::AlreadyDone(path));
    }
    let film = match how {
        Some(how) => {
            let how = Progressive {
                window: Some(bounds),
                ..how.clone()
            };
            render_progressive(world, shot, &how, notice, progress)?.film
        }
        None => {
            let bands = |done: usize, total: usize| progress(done as u64, total as u64);
            render::render_window(world, shot, bounds, &bands)?
        }
    };
    let cam = shot.camera();
    let mut meta = super::metadata(world, shot);
    if let Some(target) = adaptive {
        meta.push(("adaptive".into(), target.to_string()));
    }
    meta.push(("tile.bounds".into(), bounds.to_string()));
    meta.push(("tile.image".into(), format!("{}x{}", cam.width, cam.height)));
    meta.push(("tile.digest".into(), digest));
    output::write_exr(&film, &meta, &path)?;
    Ok(TileOutcome::Rendered(path))
}

/// The folder of `stem`'s tiles and the start of their names (`STEM.tile-`).
fn tile_prefix(stem: &Path) -> (PathBuf, String) {
    let dir = match stem.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = stem
        .file_name()
        .map_or(String::new(), |n| n.to_string_lossy().into_owned());
    (dir, format!("{name}.tile-"))
}

/// The tiles of `stem` on disk, sorted by name.
fn tiles_of(stem: &Path) -> Result<Vec<PathBuf>> {
    let (dir, prefix) = tile_prefix(stem);
    let entries = std::fs::read_dir(&dir)
        .map_err(|e| Error::file(&dir, format!("cannot list the folder: {e}")))?;
    let mut tiles: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name().map(|n| n.to_string_lossy()).is_some_and(|n| {
                n.starts_with(&prefix) && n.ends_with(".exr") && !n.ends_with(".checkpoint.exr")
            })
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

/// Assembles the tiles of `stem` into the still of `shot` of `world` (rendered with the
/// adaptive target `adaptive`, if any), refusing tiles made of anything else, overlaps and
/// missing pixels.
pub fn assemble(world: &World, shot: &Shot, stem: &Path, adaptive: Option<f32>) -> Result<Still> {
    let cam = shot.camera();
    let (w, h) = (cam.width, cam.height);
    let digest = tile_digest(world, shot, adaptive);
    let image = format!("{w}x{h}");
    // The whole film is held at once: checked against the memory budget first.
    render::check_memory(w, h)?;
    let mut film = Film::new(w, h);
    // Which tile holds each pixel, to name overlaps.
    let mut owner: Vec<Option<usize>> = vec![None; w as usize * h as usize];
    let tiles = tiles_of(stem)?;
    for (t, path) in tiles.iter().enumerate() {
        let layers = output::read_layers(path)?;
        let attr = |key: &str| attribute(&layers, key);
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
        let tile = layers.film(tw, th).map_err(|m| Error::file(path, m))?;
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
                film.copy_pixel(i, &tile, j);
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
    let samples = film.samples.iter().map(|&n| n as u64).sum();
    Ok(Still {
        film,
        samples,
        samples_this_run: 0,
        spp_reached: None,
        note: format!(" (assembled from {} tiles)", tiles.len()),
        spectral: None,
    })
}

/// What [`status`] found of a tiled still.
#[derive(Debug, Default)]
pub struct TileStatus {
    /// Tiles of this scene, finished.
    pub done: Vec<PixelBounds>,
    /// Tiles begun and checkpointed, with the samples per pixel every pixel has.
    pub in_progress: Vec<(PixelBounds, u32)>,
    /// Files named as tiles of `stem` but of another scene, shot or seed (or unreadable).
    pub foreign: Vec<PathBuf>,
    /// Pixels no finished tile covers.
    pub missing_pixels: u64,
    /// Rows with a pixel no finished tile covers, as half-open runs.
    pub missing_rows: Vec<std::ops::Range<u32>>,
    /// With a task count: the tasks whose tile is not finished.
    pub missing_tasks: Option<Vec<u32>>,
}

/// What is done and what is missing of the tiled still `stem` of `shot`: finished tiles,
/// checkpoints of tiles in progress, and, given the number of tasks the still was split
/// into, which tasks are still to run. Reads headers and checkpoints; renders nothing.
pub fn status(
    world: &World,
    shot: &Shot,
    stem: &Path,
    adaptive: Option<f32>,
    tasks: Option<u32>,
) -> Result<TileStatus> {
    let cam = shot.camera();
    let (w, h) = (cam.width, cam.height);
    let digest = tile_digest(world, shot, adaptive);
    let mut st = TileStatus::default();
    for path in &tiles_of(stem).unwrap_or_default() {
        let bounds = output::read_layers(path).ok().and_then(|l| {
            (attribute(&l, "tile.digest") == Some(&digest))
                .then(|| attribute(&l, "tile.bounds").and_then(|b| parse_bounds(b).ok()))
                .flatten()
        });
        match bounds {
            Some(b) if b.x1 <= w && b.y1 <= h => st.done.push(b),
            _ => st.foreign.push(path.clone()),
        }
    }
    for (path, b) in checkpoints_of(stem) {
        if st.done.contains(&b) || b.x1 > w || b.y1 > h {
            continue;
        }
        let fp = window_fingerprint(world, shot, Some(b));
        match output::checkpoint::read(&path, &fp, (b.x1 - b.x0, b.y1 - b.y0)) {
            Ok(acc) => st.in_progress.push((b, acc.min_samples())),
            Err(_) => st.foreign.push(path),
        }
    }
    // Coverage, row by row: a row's covered columns are the done tiles' spans on it.
    for y in 0..h {
        let mut covered = vec![false; w as usize];
        for b in st.done.iter().filter(|b| (b.y0..b.y1).contains(&y)) {
            covered[b.x0 as usize..b.x1 as usize].fill(true);
        }
        let missing = covered.iter().filter(|c| !**c).count() as u64;
        st.missing_pixels += missing;
        if missing > 0 {
            match st.missing_rows.last_mut() {
                Some(run) if run.end == y => run.end = y + 1,
                _ => st.missing_rows.push(y..y + 1),
            }
        }
    }
    st.missing_tasks = tasks.map(|count| {
        (0..count)
            .filter(|&index| {
                let b = tile_bounds(Task { index, count }, (w, h));
                !st.done.contains(&b)
            })
            .collect()
    });
    Ok(st)
}

/// The checkpoints of tiles of `stem` on disk, with the window each names.
fn checkpoints_of(stem: &Path) -> Vec<(PathBuf, PixelBounds)> {
    let (dir, prefix) = tile_prefix(stem);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Vec::new();
    };
    let mut found: Vec<(PathBuf, PixelBounds)> = entries
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let name = e.file_name().to_string_lossy().into_owned();
            let window = name
                .strip_prefix(&prefix)?
                .strip_suffix(".checkpoint.exr")?
                .replace('-', ",");
            Some((e.path(), parse_bounds(&window).ok()?))
        })
        .collect();
    found.sort_by(|a, b| a.0.cmp(&b.0));
    found
}

impl TileStatus {
    /// One line, as `terrell assemble --status` prints it.
    pub fn line(&self, stem: &Path, (w, h): (u32, u32)) -> String {
        let total = w as u64 * h as u64;
        let mut text = format!(
            "{}: {} {} done, {:.1} % of the {w} × {h} pixels",
            stem.display(),
            self.done.len(),
            if self.done.len() == 1 {
                "tile"
            } else {
                "tiles"
            },
            100.0 * (total - self.missing_pixels) as f64 / total as f64
        );
        if !self.in_progress.is_empty() {
            let list: Vec<String> = self
                .in_progress
                .iter()
                .map(|(b, spp)| format!("{b} at {spp} spp"))
                .collect();
            text.push_str(&format!("; in progress: {}", list.join(", ")));
        }
        if self.missing_rows.is_empty() {
            text.push_str("; missing: none");
        } else {
            let runs: Vec<String> = self
                .missing_rows
                .iter()
                .map(|r| match r.len() {
                    1 => format!("{}", r.start),
                    _ => format!("{}..{}", r.start, r.end),
                })
                .collect();
            text.push_str(&format!("; rows missing: {}", runs.join(", ")));
        }
        if let Some(tasks) = &self.missing_tasks {
            text.push_str(&format!(
                "; tasks to run: {}",
                if tasks.is_empty() {
                    "none".to_string()
                } else {
                    super::animate::runs_text(tasks)
                }
            ));
        }
        if !self.foreign.is_empty() {
            text.push_str(&format!(
                "; {} files of another scene, shot or seed (not counted)",
                self.foreign.len()
            ));
        }
        text
    }
}
