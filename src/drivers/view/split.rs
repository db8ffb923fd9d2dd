//! The viewer's techniques: the emulated real-time techniques instead of the ground truth,
//! or beside it in split screen (ground truth | technique | FLIP error map, with the mean
//! FLIP), so that a researcher can fly and watch where a technique breaks.

use crate::drivers::compare::plate::heatmap;
use crate::drivers::metrics::flip;
use crate::error::{Error, Result};
use crate::output::annotate::draw_text;
use crate::render;
use crate::shot::Shot;
use crate::techniques::Technique;
use crate::world::World;
use image::{RgbImage, imageops};

/// Technique `index` of the registry's viewer cycle ([`crate::techniques::viewer_cycle`]).
pub fn technique(index: usize) -> Technique {
    let n = crate::techniques::viewer_cycle_len().max(1);
    crate::techniques::viewer_cycle()
        .nth(index % n)
        .and_then(|spec| Technique::parse(spec).ok())
        .unwrap_or(Technique::GROUND_TRUTH)
}

/// The picture of `shot` (a panel's size and samples) by `technique`, alone or, with `split`,
/// as three panels side by side, each shown at `panel` pixels; the mean FLIP in the caption.
pub fn picture(
    world: &World,
    shot: &Shot,
    technique: Technique,
    split: bool,
    panel: (u32, u32),
) -> Result<(RgbImage, Option<f64>)> {
    let display = &shot.settings().display;
    let show = |film: &render::Film| crate::output::display_image(film, display);
    let emulated = show(&technique.render(world, shot)?);
    let up =
        |img: &RgbImage| imageops::resize(img, panel.0, panel.1, imageops::FilterType::Nearest);
    if !split {
        return Ok((up(&emulated), None));
    }
    let truth = show(&render::render(world, shot, &|_, _| {})?);
    let (w, h) = truth.dimensions();
    let errors = flip(truth.as_raw(), emulated.as_raw(), w, h);
    let mean = errors.iter().map(|&e| e as f64).sum::<f64>() / errors.len().max(1) as f64;
    let map = RgbImage::from_raw(w, h, heatmap(&errors, 1.0)).ok_or_else(|| Error::Option {
        option: "view",
        message: "the error map has the wrong size".into(),
    })?;
    let mut out = RgbImage::new(panel.0 * 3, panel.1);
    let labels = [
        "ground truth".to_string(),
        technique.label(),
        format!("FLIP, mean {mean:.3}"),
    ];
    for (k, (img, label)) in [truth, emulated, map].iter().zip(labels).enumerate() {
        let x0 = k as u32 * panel.0;
        imageops::replace(&mut out, &up(img), x0 as i64, 0);
        let y = panel.1.saturating_sub(12);
        draw_text(&mut out, x0 + 4, y, &label, 1, super::LABEL);
    }
    Ok((out, Some(mean)))
}
