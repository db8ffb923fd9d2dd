//! The comparison plate: one column per image (the reference, the ground truth at the
//! techniques' sample count, each combination), its whole name wrapped above it, the image on
//! top and its FLIP map below, under each map a colour bar with its scale (one scale, 0 to 1,
//! across the plate) and the map's mean value.

use crate::output::annotate::draw_text;
use image::{Rgb, RgbImage};

const WHITE: Rgb<u8> = Rgb([255; 3]);

/// One column of the plate.
pub struct Tile {
    pub label: String,
    /// RGB8 display image.
    pub image: Vec<u8>,
    /// The FLIP map (0..1 per pixel), `None` for the reference.
    pub flip: Option<Vec<f32>>,
}

/// Pixels of one text line (8 × 8 font at scale 2, with spacing).
const LINE: u32 = 18;
/// The colour bar's strip under each map: the bar, its tick labels and the value.
const BAR: u32 = 2 * LINE + 14;
const GAP: u32 = 6;
const BACKGROUND: u8 = 24;

/// A FLIP value in false colour (magma), 0 → black, 1 → bright.
pub fn magma(v: f32) -> [u8; 3] {
    let c = colorous::MAGMA.eval_continuous(v.clamp(0.0, 1.0) as f64);
    [c.r, c.g, c.b]
}

/// An error map as RGB8 in false colour.
pub fn heatmap(values: &[f32], max: f32) -> Vec<u8> {
    values.iter().flat_map(|&v| magma(v / max)).collect()
}

/// `label` broken into lines of at most `chars` characters, preferably before a `+` or after
/// a `-`, so that each part of a combination's name stays whole.
fn wrap(label: &str, chars: usize) -> Vec<String> {
    let chars = chars.max(4);
    let mut lines = Vec::new();
    let mut rest: Vec<char> = label.chars().collect();
    while rest.len() > chars {
        let window = &rest[..=chars];
        let cut = window
            .iter()
            .rposition(|&c| c == '+')
            .filter(|&i| i > 0)
            .or_else(|| window.iter().rposition(|&c| c == '-').map(|i| i + 1))
            .filter(|&i| i > 0 && i <= chars)
            .unwrap_or(chars);
        lines.push(rest[..cut].iter().collect());
        rest.drain(..cut);
    }
    lines.push(rest.into_iter().collect());
    lines
}

/// The plate of `tiles` of `w × h` images: width, height and RGB8 pixels.
pub fn plate(tiles: &[Tile], w: u32, h: u32) -> (u32, u32, Vec<u8>) {
    let chars = ((w.saturating_sub(8)) / 16) as usize;
    let wrapped: Vec<Vec<String>> = tiles.iter().map(|t| wrap(&t.label, chars)).collect();
    let label_lines = wrapped.iter().map(Vec::len).max().unwrap_or(1) as u32;
    let label_h = label_lines * LINE + 6;
    let pw = tiles.len() as u32 * (w + GAP) - GAP;
    let ph = label_h + h + GAP + h + BAR;
    let mut out = RgbImage::from_pixel(pw, ph, Rgb([BACKGROUND; 3]));
    for (k, tile) in tiles.iter().enumerate() {
        let x0 = k as u32 * (w + GAP);
        for (i, line) in wrapped[k].iter().enumerate() {
            draw_text(&mut out, x0 + 4, 4 + i as u32 * LINE, line, 2, WHITE);
        }
        blit(&mut out, &tile.image, w, h, x0, label_h);
        let map_y = label_h + h + GAP;
        match &tile.flip {
            Some(flip) => {
                blit(&mut out, &heatmap(flip, 1.0), w, h, x0, map_y);
                let mean = flip.iter().map(|&v| v as f64).sum::<f64>() / flip.len().max(1) as f64;
                colour_bar(&mut out, x0, map_y + h, w, mean);
            }
            None => {
                draw_text(&mut out, x0 + 4, map_y + 4, "reference", 2, WHITE);
            }
        }
    }
    (pw, ph, out.into_raw())
}

/// Under a map: "FLIP 0.0312", a magma bar from 0 to 1 with its end values.
fn colour_bar(out: &mut RgbImage, x0: u32, y0: u32, w: u32, mean: f64) {
    draw_text(out, x0 + 4, y0 + 2, &format!("FLIP {mean:.4}"), 2, WHITE);
    let (bx, by, bw, bh) = (x0 + 4, y0 + LINE + 2, w.saturating_sub(8), 10);
    for x in 0..bw {
        let c = Rgb(magma(x as f32 / bw.saturating_sub(1).max(1) as f32));
        for y in 0..bh {
            out.put_pixel(bx + x, by + y, c);
        }
    }
    // The mean marked on the bar.
    let mx = bx + ((mean.clamp(0.0, 1.0) * bw.saturating_sub(1) as f64) as u32);
    for y in by.saturating_sub(3)..by + bh + 3 {
        out.put_pixel(mx, y, Rgb([0, 255, 255]));
    }
    let ty = by + bh + 2;
    draw_text(out, bx, ty, "0", 2, WHITE);
    draw_text(out, (bx + bw).saturating_sub(16), ty, "1", 2, WHITE);
}

/// Copies RGB8 pixels of `w` × `h` into `out` at (`x0`, `y0`).
fn blit(out: &mut RgbImage, src: &[u8], w: u32, h: u32, x0: u32, y0: u32) {
    if let Some(tile) = RgbImage::from_raw(w, h, src.to_vec()) {
        image::imageops::replace(out, &tile, x0 as i64, y0 as i64);
    }
}

/// Box-filters an RGB8 image of `w` × `h` by an integer factor `k` (a partial last block is
/// dropped).
pub fn shrink(pixels: &[u8], w: u32, h: u32, k: u32) -> Vec<u8> {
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

/// Box-filters a map of `w` × `h` values by an integer factor `k`.
pub fn shrink_values(values: &[f32], w: u32, h: u32, k: u32) -> Vec<f32> {
    if k == 1 {
        return values.to_vec();
    }
    let (sw, sh) = (w / k, h / k);
    (0..sw * sh)
        .map(|i| {
            let (x, y) = (i % sw, i / sw);
            let mut sum = 0.0;
            for dy in 0..k {
                for dx in 0..k {
                    sum += values[((y * k + dy) * w + x * k + dx) as usize];
                }
            }
            sum / (k * k) as f32
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::wrap;

    #[test]
    fn labels_wrap_at_their_parts() {
        let lines = wrap("cubemap-512-bilinear+three-line+eq2.6", 14);
        assert!(lines.iter().all(|l| l.chars().count() <= 14), "{lines:?}");
        assert_eq!(lines.concat(), "cubemap-512-bilinear+three-line+eq2.6");
        assert!(
            lines.iter().skip(1).any(|l| l.starts_with('+')),
            "{lines:?}"
        );
    }
}
