//! `terrell animate`: a journey's frames, one shot each ([`Journey::shot`]), written as PNG
//! (and EXR), resumable (finished frames are skipped), with contact sheets of the result.

mod settings;

pub use settings::SETTINGS_FILE;

use crate::error::{Error, Result};
use crate::film::Film;
use crate::journey::{Journey, views};
use crate::output;
use crate::render;
use crate::shot::Shot;
use crate::world::World;
use std::ops::Range;
use std::path::PathBuf;

/// Where and how [`animate`] writes its frames.
#[derive(Clone, Copy, Debug)]
pub struct FrameFiles<'a> {
    pub dir: &'a std::path::Path,
    /// An EXR beside each PNG.
    pub exr: bool,
    /// Render frames whose files exist too (otherwise they are skipped).
    pub force: bool,
}

/// What one call of [`animate`] did with a frame.
#[derive(Clone, Debug, PartialEq)]
pub enum FrameOutcome {
    Rendered(PathBuf),
    /// Already on disk (resumed runs skip finished frames).
    Skipped(PathBuf),
}

/// Renders frames `range` of the scene's journey into `dir` as `frame_NNNN.png` (and `.exr`
/// with `exr`), skipping frames whose files exist unless `force`. Frames are rendered one
/// after the other, each in parallel; `done(k, outcome)` is called after each.
pub fn animate(
    world: &World,
    base: &Shot,
    journey: Option<&Journey>,
    range: Range<u32>,
    files: &FrameFiles,
    done: &dyn Fn(u32, &FrameOutcome),
) -> Result<Vec<FrameOutcome>> {
    let &FrameFiles { dir, exr, force } = files;
    let journey = journey.ok_or_else(|| Error::Option {
        option: "animate",
        message: format!("the scene {:?} has no [journey] to animate", world.name),
    })?;
    if range.end > journey.frames || range.start >= range.end {
        return Err(Error::Option {
            option: "--frames",
            message: format!(
                "must be a non-empty range within 0..{}, found {range:?}",
                journey.frames
            ),
        });
    }
    settings::claim(dir, &settings::record(world, base, journey), force)?;
    let mut outcomes = Vec::new();
    for k in range {
        let outcome = if traveller_only(journey) {
            single_view_frame(world, base, journey, k, dir, exr, force)?
        } else {
            views_frame(world, base, journey, k, dir, exr, force)?
        };
        done(k, &outcome);
        outcomes.push(outcome);
    }
    Ok(outcomes)
}

/// The PNGs frame `k` is written as: `frame_NNNN.png`, or one per view
/// (`frame_NNNN_<view>.png`) when the journey's views are written separately.
pub fn frame_pngs(journey: &Journey, dir: &std::path::Path, k: u32) -> Vec<PathBuf> {
    match journey.layout {
        views::Layout::Separate if !traveller_only(journey) => view_names(&journey.views)
            .iter()
            .map(|n| dir.join(format!("frame_{k:04}_{n}.png")))
            .collect(),
        _ => vec![dir.join(format!("frame_{k:04}.png"))],
    }
}

/// Whether the journey shows only the traveller's view (one image per frame, no views).
fn traveller_only(journey: &Journey) -> bool {
    journey.views.len() <= 1
        && journey
            .views
            .first()
            .is_none_or(|v| *v == views::View::Traveller)
}

/// Whether a frame written as `pngs` is finished: every PNG there, and its EXR with `exr`.
fn is_done(pngs: &[PathBuf], exr: bool) -> bool {
    pngs.iter()
        .all(|p| p.exists() && (!exr || p.with_extension("exr").exists()))
}

/// The frames of `range` not yet finished in `dir` (what a resumed or requeued run renders).
pub fn missing_frames(
    journey: &Journey,
    dir: &std::path::Path,
    range: Range<u32>,
    exr: bool,
) -> Vec<u32> {
    range
        .filter(|&k| !is_done(&frame_pngs(journey, dir, k), exr))
        .collect()
}

/// Frame numbers as short runs: `0..3, 7, 9..12` (ends exclusive, as `--frames` takes them).
pub fn runs_text(frames: &[u32]) -> String {
    let mut runs: Vec<(u32, u32)> = Vec::new();
    for &k in frames {
        match runs.last_mut() {
            Some((_, end)) if *end == k => *end = k + 1,
            _ => runs.push((k, k + 1)),
        }
    }
    runs.iter()
        .map(|&(a, b)| {
            if b == a + 1 {
                a.to_string()
            } else {
                format!("{a}..{b}")
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// Frame `k` of the traveller's view alone: `frame_NNNN.png` (and `.exr`).
fn single_view_frame(
    world: &World,
    base: &Shot,
    journey: &Journey,
    k: u32,
    dir: &std::path::Path,
    exr: bool,
    force: bool,
) -> Result<FrameOutcome> {
    let png = dir.join(format!("frame_{k:04}.png"));
    let exr_path = png.with_extension("exr");
    if !force && is_done(std::slice::from_ref(&png), exr) {
        return Ok(FrameOutcome::Skipped(png));
    }
    let shot = journey.shot(base, k)?;
    let film = render::render(world, &shot, &|_, _| {})?;
    write_frame(
        world,
        &shot,
        journey,
        k,
        &film,
        Some(&png),
        exr.then_some(&exr_path),
    )?;
    Ok(FrameOutcome::Rendered(png))
}

/// Frame `k` with several views: one image per view (`frame_NNNN_<view>.png`, numbered when
/// a kind repeats) or all side by side (`frame_NNNN.png`).
fn views_frame(
    world: &World,
    base: &Shot,
    journey: &Journey,
    k: u32,
    dir: &std::path::Path,
    exr: bool,
    force: bool,
) -> Result<FrameOutcome> {
    let names = view_names(&journey.views);
    let pngs = frame_pngs(journey, dir, k);
    if !force && is_done(&pngs, exr) {
        return Ok(FrameOutcome::Skipped(pngs[0].clone()));
    }
    let shots = journey
        .views
        .iter()
        .map(|v| journey.view_shot(base, k, v))
        .collect::<Result<Vec<Shot>>>()?;
    let films = shots
        .iter()
        .map(|s| render::render(world, s, &|_, _| {}))
        .collect::<Result<Vec<Film>>>()?;
    // The header describes the traveller's frame.
    let shot = journey.shot(base, k)?;
    match journey.layout {
        views::Layout::SideBySide => {
            // The EXR holds the views side by side as rendered; the PNG shows them shown
            // alike (one exposure), each under its name and speed, with gaps between.
            let joined = side_by_side(&films);
            let exr_path = pngs[0].with_extension("exr");
            write_frame(
                world,
                &shot,
                journey,
                k,
                &joined,
                None,
                exr.then_some(&exr_path),
            )?;
            let display = shot.settings().display.fixed_for(&joined.color);
            let tiles: Vec<_> = films
                .iter()
                .zip(&shots)
                .zip(&names)
                .map(|((film, s), name)| {
                    let caption = format!("{name}  {}", super::still::speed_caption(s.observer()));
                    (caption, output::display_image(film, &display))
                })
                .collect();
            let img = output::annotate::sheet(&tiles, tiles.len() as u32);
            output::write_rgb8(&pngs[0], img.as_raw(), img.width(), img.height())?;
        }
        views::Layout::Separate => {
            for (film, png) in films.iter().zip(&pngs) {
                let exr_path = png.with_extension("exr");
                write_frame(
                    world,
                    &shot,
                    journey,
                    k,
                    film,
                    Some(png),
                    exr.then_some(&exr_path),
                )?;
            }
        }
    }
    Ok(FrameOutcome::Rendered(pngs[0].clone()))
}

/// File names of views: their kind, numbered from the second of a kind on (`observer2`).
pub fn view_names(views: &[views::View]) -> Vec<String> {
    let mut seen = std::collections::HashMap::new();
    views
        .iter()
        .map(|v| {
            let n = seen.entry(v.name()).or_insert(0);
            *n += 1;
            if *n == 1 {
                v.name().to_owned()
            } else {
                format!("{}{n}", v.name())
            }
        })
        .collect()
}

/// Writes one frame's PNG and its EXR with the frame's times in the header, those asked for.
fn write_frame(
    world: &World,
    shot: &Shot,
    journey: &Journey,
    k: u32,
    film: &Film,
    png: Option<&std::path::Path>,
    exr: Option<&PathBuf>,
) -> Result<()> {
    if let Some(png) = png {
        output::write_png(film, &shot.settings().display, png)?;
    }
    if let Some(exr_path) = exr {
        let mut meta = super::metadata(world, shot);
        // The frame's own speed of light (the thesis's slowed light changes it).
        let c = journey.speed_of_light_at(k);
        for (key, value) in meta.iter_mut() {
            match key.as_str() {
                "speed_of_light" => *value = format!("{c}"),
                "camera.time" => *value = format!("{:.17e}", shot.camera_time() / c),
                _ => {}
            }
        }
        let s = journey.state(k);
        meta.push(("frame".into(), k.to_string()));
        meta.push((
            "journey.world_time".into(),
            format!("{:.17e}", s.instant.world_time),
        ));
        meta.push((
            "journey.proper_time".into(),
            format!("{:.17e}", s.instant.proper_time),
        ));
        output::write_exr(film, &meta, exr_path)?;
    }
    Ok(())
}

/// Tiles `count` evenly spaced frames of `dir` among `frames` (the range rendered, end
/// exclusive) into `dir/sheet.png`, each under `caption(k)` (its number and speed), for
/// looking at a journey at a glance.
pub fn contact_sheet(
    dir: &std::path::Path,
    frames: std::ops::Range<u32>,
    count: u32,
    caption: &dyn Fn(u32) -> String,
) -> Result<PathBuf> {
    contact_sheet_of(dir, frames, count, "", caption)
}

/// The file suffix of the frames that sheets and videos are made of: none for one image per
/// frame, `_<first view>` when views are written separately.
pub fn frame_suffix(journey: &Journey) -> String {
    let first = frame_pngs(journey, std::path::Path::new(""), 0).swap_remove(0);
    let name = first
        .file_stem()
        .map_or(String::new(), |s| s.to_string_lossy().into_owned());
    name.strip_prefix("frame_0000").unwrap_or("").to_string()
}

/// [`contact_sheet`] of the frames `frame_NNNN<suffix>.png`.
pub fn contact_sheet_of(
    dir: &std::path::Path,
    frames: std::ops::Range<u32>,
    count: u32,
    suffix: &str,
    caption: &dyn Fn(u32) -> String,
) -> Result<PathBuf> {
    let n = frames.len() as u32;
    let count = count.clamp(1, n.max(1));
    // Evenly spaced over the range, its first and last frames included.
    let pick = |i: u32| {
        if count > 1 {
            frames.start + (i as u64 * (n - 1) as u64 / (count - 1) as u64) as u32
        } else {
            frames.start
        }
    };
    let mut tiles = Vec::new();
    for i in 0..count {
        let path = dir.join(format!("frame_{:04}{suffix}.png", pick(i)));
        let img = image::open(&path)
            .map_err(|e| Error::file(&path, format!("cannot read the frame: {e}")))?;
        tiles.push((caption(pick(i)), img.to_rgb8()));
    }
    let (w, h) = tiles.first().map_or((1, 1), |(_, t)| t.dimensions());
    let sheet = output::annotate::sheet(&tiles, output::annotate::sheet_columns(w, h));
    let path = dir.join("sheet.png");
    output::write_atomically(&path, |tmp| {
        sheet
            .save_with_format(tmp, image::ImageFormat::Png)
            .map_err(|e| e.to_string())
    })?;
    Ok(path)
}

/// Films of equal height side by side, left to right.
pub fn side_by_side(films: &[Film]) -> Film {
    let h = films.first().map_or(1, |f| f.height);
    let w: u32 = films.iter().map(|f| f.width).sum();
    let mut out = Film::new(w, h);
    let mut x0 = 0;
    for f in films {
        for y in 0..h.min(f.height) {
            for x in 0..f.width {
                let (i, o) = (f.index(x, y), out.index(x0 + x, y));
                out.copy_pixel(o, f, i);
            }
        }
        x0 += f.width;
    }
    out
}

/// Encodes `dir/frame_%04d<suffix>.png` into `dir/NAME.mp4` with ffmpeg when it is installed,
/// every frame exists and one is newer than the video. Returns what it did, as a line for the user: the video's path, or
/// why there is none (a missing ffmpeg is not an error: the frames are the result).
pub fn encode_video(dir: &std::path::Path, name: &str, frames: u32, suffix: &str) -> String {
    let all = (0..frames).all(|k| dir.join(format!("frame_{k:04}{suffix}.png")).exists());
    if !all {
        return format!(
            "not all {frames} frames exist yet: no video (render the rest, then run again)"
        );
    }
    let ffmpeg = std::process::Command::new("ffmpeg")
        .arg("-version")
        .output();
    if !ffmpeg.is_ok_and(|o| o.status.success()) {
        return format!(
            "ffmpeg is not installed: the frames are in {} (install ffmpeg for {name}.mp4)",
            dir.display()
        );
    }
    let video = dir.join(format!("{name}.mp4"));
    if is_newer_than_frames(&video, dir, frames, suffix) {
        return format!("{} (up to date: no frame changed)", video.display());
    }
    let status = std::process::Command::new("ffmpeg")
        .args(["-y", "-loglevel", "error", "-framerate", "24", "-i"])
        .arg(dir.join(format!("frame_%04d{suffix}.png")))
        .args([
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
            "-crf",
            "18",
        ])
        .arg(&video)
        .status();
    match status {
        Ok(s) if s.success() => video.display().to_string(),
        _ => format!("ffmpeg failed to encode {}", video.display()),
    }
}

/// Whether `video` exists and was written after every frame (so encoding it again would give
/// the same video).
fn is_newer_than_frames(
    video: &std::path::Path,
    dir: &std::path::Path,
    frames: u32,
    suffix: &str,
) -> bool {
    let modified = |p: &std::path::Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let Some(written) = modified(video) else {
        return false;
    };
    (0..frames).all(|k| {
        modified(&dir.join(format!("frame_{k:04}{suffix}.png"))).is_some_and(|f| f <= written)
    })
}
