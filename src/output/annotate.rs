//! Labels on images: captions (β, view names) above tiles, contact sheets with gaps, and the
//! colour bar of a false-colour image, drawn with the public-domain 8 × 8 font (font8x8) so
//! that every labelled PNG looks the same on every machine.

use image::{Rgb, RgbImage, imageops};

/// The grey between tiles and behind captions.
pub const BACKGROUND: Rgb<u8> = Rgb([24, 24, 24]);
/// Pixels between tiles of a sheet.
pub const GAP: u32 = 6;

/// The glyph of `ch` (Basic Latin, Latin-1, Greek), with the typographic minus as a hyphen;
/// `None` for characters the font lacks.
fn glyph(ch: char) -> Option<[u8; 8]> {
    use font8x8::UnicodeFonts;
    let ch = if ch == '−' { '-' } else { ch };
    font8x8::BASIC_FONTS
        .get(ch)
        .or_else(|| font8x8::LATIN_FONTS.get(ch))
        .or_else(|| font8x8::GREEK_FONTS.get(ch))
}

/// Width in pixels of `text` at `scale`.
pub fn text_width(text: &str, scale: u32) -> u32 {
    text.chars().count() as u32 * 8 * scale
}

/// Draws `text` in `colour` at (`x0`, `y0`), each font pixel `scale` × `scale`; what falls
/// outside the image is clipped.
pub fn draw_text(img: &mut RgbImage, x0: u32, y0: u32, text: &str, scale: u32, colour: Rgb<u8>) {
    for (i, ch) in text.chars().enumerate() {
        let Some(rows) = glyph(ch) else { continue };
        for (gy, bits) in rows.iter().enumerate() {
            for gx in 0..8 {
                if bits & (1 << gx) == 0 {
                    continue;
                }
                for s in 0..scale * scale {
                    let x = x0 + (i as u32 * 8 + gx) * scale + s % scale;
                    let y = y0 + gy as u32 * scale + s / scale;
                    if x < img.width() && y < img.height() {
                        img.put_pixel(x, y, colour);
                    }
                }
            }
        }
    }
}

/// The font scale for captions of a tile `width` wide: 2 where the tile is wide enough.
fn caption_scale(width: u32) -> u32 {
    if width >= 240 { 2 } else { 1 }
}

/// Height of the caption band above a tile `width` wide.
pub fn caption_height(width: u32) -> u32 {
    10 * caption_scale(width) + 4
}

/// Tiles of equal size with a caption above each, `columns` to a row, [`GAP`] pixels apart,
/// left to right and top to bottom.
pub fn sheet(tiles: &[(String, RgbImage)], columns: u32) -> RgbImage {
    let (w, h) = tiles.first().map_or((1, 1), |(_, t)| t.dimensions());
    let columns = columns.clamp(1, tiles.len().max(1) as u32);
    let rows = (tiles.len() as u32).div_ceil(columns).max(1);
    let cell_h = caption_height(w) + h;
    let mut out = RgbImage::from_pixel(
        columns * (w + GAP) - GAP,
        rows * (cell_h + GAP) - GAP,
        BACKGROUND,
    );
    let scale = caption_scale(w);
    // Every caption at one size: half size where one would not fit its tile at full size.
    let fits = tiles.iter().all(|(c, _)| text_width(c, scale) + 4 <= w);
    let fit = if fits { scale } else { 1 };
    for (i, (caption, tile)) in tiles.iter().enumerate() {
        let (x, y) = (
            (i as u32 % columns) * (w + GAP),
            (i as u32 / columns) * (cell_h + GAP),
        );
        // Drawn into its own band, so that a long caption is clipped at its tile's edge.
        let mut band = RgbImage::from_pixel(w, caption_height(w), BACKGROUND);
        draw_text(&mut band, 2, 2 + scale, caption, fit, Rgb([255; 3]));
        imageops::overlay(&mut out, &band, x as i64, y as i64);
        imageops::overlay(&mut out, tile, x as i64, (y + caption_height(w)) as i64);
    }
    out
}

/// Columns of a contact sheet of tiles `width` × `height`: two, or one for tiles more than
/// twice as wide as high (multi-view frames), so that the sheet stays readable.
pub fn sheet_columns(width: u32, height: u32) -> u32 {
    if width > 2 * height { 1 } else { 2 }
}

/// Height of the band [`with_colour_bar`] adds.
pub fn colour_bar_height(width: u32) -> u32 {
    let s = caption_scale(width);
    12 + 2 * (10 * s) + 6
}

/// `img` with a band below it: the colour map `map` (0..1 → RGB) from `lo` to `hi` with a tick
/// and its value at every whole number in between (at least the two ends), and `title` (what
/// the values are, with units).
pub fn with_colour_bar(
    img: &RgbImage,
    lo: f32,
    hi: f32,
    map: &dyn Fn(f32) -> [u8; 3],
    title: &str,
) -> RgbImage {
    let (w, h) = img.dimensions();
    let s = caption_scale(w);
    let mut out = RgbImage::from_pixel(w, h + colour_bar_height(w), BACKGROUND);
    imageops::overlay(&mut out, img, 0, 0);
    let (bx, bw, by, bh) = (4, w.saturating_sub(8).max(1), h + 4, 12);
    for x in 0..bw {
        let c = Rgb(map(x as f32 / (bw - 1).max(1) as f32));
        for y in by..by + bh {
            out.put_pixel(bx + x, y, c);
        }
    }
    let span = (hi - lo).max(1e-6);
    let x_of = |v: f32| bx + (((v - lo) / span).clamp(0.0, 1.0) * (bw - 1) as f32).round() as u32;
    let mut ticks: Vec<f32> = (lo.ceil() as i32..=hi.floor() as i32)
        .map(|v| v as f32)
        .collect();
    // Too many whole numbers for the width: every second, fifth, … of them.
    let room = (bw / (text_width("-10", s) + 8 * s)).max(2) as usize;
    let step = ticks.len().div_ceil(room).max(1);
    ticks = ticks.into_iter().step_by(step).collect();
    if ticks.len() < 2 {
        ticks = vec![lo, hi];
    }
    let ty = by + bh + 2;
    let mut last_end = 0;
    for &v in &ticks {
        let x = x_of(v);
        for y in by + bh..ty {
            out.put_pixel(x, y, Rgb([255; 3]));
        }
        let label = if v.fract() == 0.0 {
            format!("{v}")
        } else {
            format!("{v:.1}")
        };
        let lx = x
            .saturating_sub(text_width(&label, s) / 2)
            .min(w.saturating_sub(text_width(&label, s)));
        if lx >= last_end {
            draw_text(&mut out, lx, ty + 1, &label, s, Rgb([255; 3]));
            last_end = lx + text_width(&label, s) + 4 * s;
        }
    }
    // The title at the ticks' size where it fits, else smaller.
    let ts = if text_width(title, s) + 8 <= w { s } else { 1 };
    draw_text(&mut out, 4, ty + 10 * s + 2, title, ts, Rgb([200; 3]));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sheet_has_a_caption_band_and_gaps() {
        let tile = RgbImage::from_pixel(20, 10, Rgb([255, 0, 0]));
        let tiles: Vec<_> = (0..3)
            .map(|i| (format!("β = 0.{i}"), tile.clone()))
            .collect();
        let s = sheet(&tiles, 2);
        let cell = caption_height(20) + 10;
        assert_eq!(s.dimensions(), (2 * 20 + GAP, 2 * cell + GAP));
        // The gap between columns and the caption band are background, the tiles red.
        assert_eq!(*s.get_pixel(20 + GAP / 2, cell - 1), BACKGROUND);
        assert_eq!(*s.get_pixel(5, caption_height(20) + 5), Rgb([255, 0, 0]));
        // The caption is drawn (white pixels in the band of the first tile).
        let white = (0..20)
            .flat_map(|x| (0..caption_height(20)).map(move |y| (x, y)))
            .filter(|&(x, y)| *s.get_pixel(x, y) == Rgb([255; 3]))
            .count();
        assert!(white > 10, "{white}");
    }

    #[test]
    fn a_long_caption_stays_over_its_own_tile() {
        let tile = RgbImage::from_pixel(40, 10, Rgb([255, 0, 0]));
        let long = "a caption far wider than its tile".to_owned();
        let s = sheet(&[(long, tile.clone()), (String::new(), tile)], 2);
        // Nothing of the first caption reaches the second tile's band.
        let white = (40 + GAP..s.width())
            .flat_map(|x| (0..caption_height(40)).map(move |y| (x, y)))
            .filter(|&(x, y)| *s.get_pixel(x, y) == Rgb([255; 3]))
            .count();
        assert_eq!(white, 0);
    }

    #[test]
    fn greek_letters_and_the_minus_sign_have_glyphs() {
        for ch in ['β', 'γ', '−', '=', '·', '²'] {
            assert!(glyph(ch).is_some(), "{ch}");
        }
    }

    #[test]
    fn a_colour_bar_spans_the_width_with_its_map() {
        let img = RgbImage::from_pixel(300, 20, Rgb([0; 3]));
        let map = |t: f32| [(255.0 * t) as u8, 0, 0];
        let out = with_colour_bar(&img, -2.0, 3.0, &map, "log10 luminance");
        assert_eq!(out.height(), 20 + colour_bar_height(300));
        // The bar runs from the map's 0 at its left end to its 1 at the right.
        assert_eq!(out.get_pixel(4, 25)[0], 0);
        assert_eq!(out.get_pixel(300 - 5, 25)[0], 255);
    }
}
