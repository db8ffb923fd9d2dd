//! `terrell compare`: the ground truth and emulated techniques of one scene and frame, side by
//! side, with error heatmaps and a table of metrics (JSON and CSV).
//!
//! Every image is displayed with the reference's exposure (an automatic exposure is fixed from
//! the ground truth), so that differences are the techniques', not the tone mapping's.

use super::metrics::{self, Metrics};
use crate::error::{Error, Result};
use crate::output;
use crate::render::Film;
use crate::shot::Shot;
use crate::techniques::Technique;
use crate::world::World;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// One technique's result.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Entry {
    pub label: String,
    #[serde(flatten)]
    pub technique: Technique,
    /// Wall time of its render, s (including a cube's faces, a morph's BVH).
    pub seconds: f64,
    /// Against the ground truth (`None` for the ground truth itself).
    pub metrics: Option<Metrics>,
}

/// What a comparison wrote.
pub struct Report {
    pub entries: Vec<Entry>,
    pub plate: PathBuf,
    pub json: PathBuf,
    pub csv: PathBuf,
}

/// Renders `shot` of `world` with the ground truth and each of `techniques`, compares them, and writes
/// into `dir`: each image (`LABEL.png`), its FLIP and ΔE2000 heatmaps, a labelled plate
/// (`plate.png`: images on top, FLIP maps below), `metrics.json` and `metrics.csv`.
/// `progress` hears each label as its render starts.
pub fn compare(
    world: &World,
    shot: &Shot,
    techniques: &[Technique],
    dir: &Path,
    progress: &dyn Fn(&str),
) -> Result<Report> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::file(dir, format!("cannot create the folder: {e}")))?;
    let mut all = vec![Technique::GroundTruth];
    all.extend(techniques.iter().filter(|t| **t != Technique::GroundTruth));
    let mut films: Vec<(Technique, Film, f64)> = Vec::new();
    for t in all {
        progress(&t.label());
        let start = Instant::now();
        let film = t.render(world, shot)?;
        films.push((t, film, start.elapsed().as_secs_f64()));
    }
    let display = shot.settings().display.fixed_for(&films[0].1.color);
    let srgb: Vec<Vec<u8>> = films
        .iter()
        .map(|(_, f, _)| output::to_srgb8(f, &display))
        .collect();
    let (w, h) = (films[0].1.width, films[0].1.height);
    let mut entries = Vec::new();
    let mut tiles: Vec<(String, Vec<u8>, Vec<u8>)> = Vec::new();
    for (k, (t, film, seconds)) in films.iter().enumerate() {
        let label = t.label();
        save_rgb(&dir.join(format!("{label}.png")), &srgb[k], w, h)?;
        let metrics = if k == 0 {
            tiles.push((label.clone(), srgb[k].clone(), vec![0; srgb[k].len()]));
            None
        } else {
            let (m, maps) = metrics::compare(&films[0].1, &srgb[0], film, &srgb[k]);
            let flip = heatmap(&maps.flip, 1.0);
            let de = heatmap(&maps.de2000, 10.0);
            save_rgb(&dir.join(format!("{label}_flip.png")), &flip, w, h)?;
            save_rgb(&dir.join(format!("{label}_de2000.png")), &de, w, h)?;
            tiles.push((label.clone(), srgb[k].clone(), flip));
            Some(m)
        };
        entries.push(Entry {
            label,
            technique: *t,
            seconds: *seconds,
            metrics,
        });
    }
    let plate = dir.join("plate.png");
    // Tiles of at most 512 pixels across, so that a plate of several stays viewable.
    let k = w.div_ceil(512).max(1);
    let tiles: Vec<_> = tiles
        .into_iter()
        .map(|(l, a, b)| (l, shrink(&a, w, h, k), shrink(&b, w, h, k)))
        .collect();
    let (pw, ph, pixels) = plate_image(&tiles, w / k, h / k);
    save_rgb(&plate, &pixels, pw, ph)?;
    let json = dir.join("metrics.json");
    let text =
        serde_json::to_string_pretty(&entries).map_err(|e| Error::file(&json, e.to_string()))?;
    output::write_text(&json, &text)?;
    let csv = dir.join("metrics.csv");
    output::write_text(&csv, &csv_text(&entries))?;
    Ok(Report {
        entries,
        plate,
        json,
        csv,
    })
}

fn csv_text(entries: &[Entry]) -> String {
    let mut s = format!("label,seconds,{}\n", Metrics::csv_header());
    for e in entries {
        let m = Metrics::csv_fields(e.metrics.as_ref());
        s += &format!("{},{:.4},{m}\n", e.label, e.seconds);
    }
    s
}

/// An error map in false colour (magma), 0 → black, `max` and above → bright.
fn heatmap(values: &[f32], max: f32) -> Vec<u8> {
    values
        .iter()
        .flat_map(|&v| {
            let c = colorous::MAGMA.eval_continuous((v / max).clamp(0.0, 1.0) as f64);
            [c.r, c.g, c.b]
        })
        .collect()
}

fn save_rgb(path: &Path, pixels: &[u8], w: u32, h: u32) -> Result<()> {
    output::write_rgb8(path, pixels, w, h)
}

/// Box-filters an RGB8 image of `w` × `h` by an integer factor `k` (a partial last block is
/// dropped).
fn shrink(pixels: &[u8], w: u32, h: u32, k: u32) -> Vec<u8> {
    if k == 1 {
        return pixels.to_vec();
    }
    let (sw, sh) = (w / k, h / k);
    let mut out = Vec::with_capacity((sw * sh * 3) as usize);
    for y in 0..sh {
        for x in 0..sw {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..k {
                    for dx in 0..k {
                        sum += pixels[(((y * k + dy) * w + x * k + dx) * 3 + c) as usize] as u32;
                    }
                }
                out.push((sum / (k * k)) as u8);
            }
        }
    }
    out
}

/// Height of a label strip in pixels (8 × 8 font at scale 2, with margins).
const LABEL: u32 = 24;

/// Columns of (label, image, error map): images in the top row, error maps below, a label
/// strip above each column. Returns width, height and RGB pixels.
fn plate_image(tiles: &[(String, Vec<u8>, Vec<u8>)], w: u32, h: u32) -> (u32, u32, Vec<u8>) {
    let gap = 4;
    let pw = tiles.len() as u32 * (w + gap) - gap;
    let ph = LABEL + 2 * h + gap;
    let mut out = vec![24u8; (pw * ph * 3) as usize];
    for (k, (label, image, errors)) in tiles.iter().enumerate() {
        let x0 = k as u32 * (w + gap);
        draw_text(&mut out, pw, x0 + 4, 4, label);
        for (row, src) in [(0, image), (1, errors)] {
            let y0 = LABEL + row * (h + gap);
            for y in 0..h {
                let from = (y * w * 3) as usize;
                let to = (((y0 + y) * pw + x0) * 3) as usize;
                out[to..to + (w * 3) as usize].copy_from_slice(&src[from..from + (w * 3) as usize]);
            }
        }
    }
    (pw, ph, out)
}

/// Draws `text` in white with the 8 × 8 public-domain font, scaled 2×.
fn draw_text(out: &mut [u8], pw: u32, x0: u32, y0: u32, text: &str) {
    use font8x8::UnicodeFonts;
    let ph = out.len() as u32 / (3 * pw);
    for (i, ch) in text.chars().enumerate() {
        let Some(glyph) = font8x8::BASIC_FONTS.get(ch) else {
            continue;
        };
        for (gy, bits) in glyph.iter().enumerate() {
            for gx in 0..8 {
                if bits & (1 << gx) == 0 {
                    continue;
                }
                for (sx, sy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                    let x = x0 + (i as u32 * 8 + gx) * 2 + sx;
                    let y = y0 + gy as u32 * 2 + sy;
                    if x < pw && y < ph {
                        let j = ((y * pw + x) * 3) as usize;
                        out[j..j + 3].copy_from_slice(&[255, 255, 255]);
                    }
                }
            }
        }
    }
}
