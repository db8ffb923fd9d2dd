//! Plots of the lab's drivers: the study's sweeps, the error budget, spectra (plotters, PNG and SVG, with the DejaVu Sans font compiled in so that
//! plots do not depend on the machine's fonts).

use super::pareto::Candidate;
use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

const SIZE: (u32, u32) = (720, 480);

/// One series of a plot: its name and (x, y) points.
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

pub(crate) fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

/// A tick label: at most four significant digits, no float noise (`0.30000000000000004` is
/// `0.3`), powers of ten in scientific notation when small or large.
fn tick(v: &f64) -> String {
    let a = v.abs();
    if *v == 0.0 {
        "0".into()
    } else if !(1e-3..1e5).contains(&a) {
        format!("{v:.0e}")
    } else {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    }
}

/// A tick label on a log axis: only at 1, 2 and 5 times a power of ten, so that the labels of
/// a short range (where every integer mantissa gets a tick) do not run into each other.
pub(crate) fn log_tick(v: &f64) -> String {
    if *v <= 0.0 {
        return String::new();
    }
    let m = v / 10f64.powf(v.log10().floor());
    if [1.0, 2.0, 5.0, 10.0]
        .iter()
        .any(|k| (m - k).abs() < 1e-6 * k)
    {
        tick(v)
    } else {
        String::new()
    }
}

/// A horizontal line across a plot, named in its legend (a noise floor).
pub struct Level {
    pub name: String,
    pub y: f64,
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    (x_label, y_label): (&str, &str),
    series: &[Series],
    front: &[Candidate],
    level: Option<&Level>,
    log_x: bool,
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    // A log axis says so.
    let x_desc = if log_x && !x_label.contains("log") {
        format!("{x_label} (log scale)")
    } else {
        x_label.to_owned()
    };
    let all: Vec<(f64, f64)> = series
        .iter()
        .flat_map(|s| s.points.iter().copied())
        .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0)
        .collect();
    if all.is_empty() {
        return Ok(());
    }
    let (x0, x1) = all
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.0), b.max(p.0)));
    let (y0, y1) = all
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), p| (a.min(p.1), b.max(p.1)));
    let pad = |a: f64, b: f64| {
        if a == b {
            (a * 0.9, b * 1.1 + 1e-9)
        } else {
            (a, b)
        }
    };
    let (x0, x1) = pad(x0, x1);
    let (y0, y1) = pad(y0.min(0.0), y1 * 1.05);
    let mut builder = ChartBuilder::on(&root);
    let chart = builder
        .caption(title, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60);
    let colours = [BLUE, RED, GREEN, MAGENTA, CYAN, BLACK];
    macro_rules! body {
        ($chart:expr) => {{
            let mut c = $chart;
            c.configure_mesh()
                .x_desc(x_desc.as_str())
                .y_desc(y_label)
                .x_label_formatter(if log_x { &log_tick } else { &tick })
                .y_label_formatter(&tick)
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(e)?;
            for (k, s) in series.iter().enumerate() {
                let colour = colours[k % colours.len()];
                // Joined in the order of x, the swept parameter or the time.
                let mut pts: Vec<(f64, f64)> = s
                    .points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite() && *x > 0.0)
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                c.draw_series(LineSeries::new(pts.clone(), colour.stroke_width(1)))
                    .map_err(e)?
                    .label(s.name.clone())
                    .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], colour));
                c.draw_series(pts.iter().map(|&p| Circle::new(p, 3, colour.filled())))
                    .map_err(e)?;
            }
            if !front.is_empty() {
                let pts: Vec<(f64, f64)> = front.iter().map(|c| (c.seconds, c.error)).collect();
                c.draw_series(LineSeries::new(pts, BLACK.stroke_width(2)))
                    .map_err(e)?
                    .label("Pareto front")
                    .legend(|(x, y)| {
                        PathElement::new([(x, y), (x + 16, y)], BLACK.stroke_width(2))
                    });
            }
            if let Some(l) = level {
                let grey = RGBColor(110, 110, 110);
                c.draw_series(DashedLineSeries::new(
                    [(x0, l.y), (x1, l.y)],
                    6,
                    4,
                    grey.stroke_width(1),
                ))
                .map_err(e)?
                .label(l.name.clone())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 16, y)], grey));
            }
            c.configure_series_labels()
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .label_font(("sans-serif", 13))
                .draw()
                .map_err(e)?;
        }};
    }
    if log_x {
        body!(
            chart
                .build_cartesian_2d((x0..x1).log_scale(), y0..y1)
                .map_err(e)?
        );
    } else {
        body!(chart.build_cartesian_2d(x0..x1, y0..y1).map_err(e)?);
    }
    root.present().map_err(e)
}

/// Writes `stem.png` and `stem.svg`: `series` as lines with points, optionally a Pareto
/// front in black and a dashed `level`; x on a log scale if `log_x`.
pub fn plot(
    stem: &Path,
    title: &str,
    labels: (&str, &str),
    series: &[Series],
    front: &[Candidate],
    level: Option<&Level>,
    log_x: bool,
) -> Result<()> {
    register_font();
    let svg_path = stem.with_extension("svg");
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, SIZE).into_drawing_area();
        draw(root, title, labels, series, front, level, log_x)
            .map_err(|m| Error::file(&svg_path, format!("cannot draw the plot: {m}")))?;
    }
    crate::output::write_text(&svg_path, &svg)?;
    let png_path = stem.with_extension("png");
    let mut pixels = vec![0u8; (SIZE.0 * SIZE.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, SIZE).into_drawing_area();
        draw(root, title, labels, series, front, level, log_x)
            .map_err(|m| Error::file(&png_path, format!("cannot draw the plot: {m}")))?;
    }
    crate::output::write_rgb8(&png_path, &pixels, SIZE.0, SIZE.1)
}

#[cfg(test)]
mod tests {
    use super::{log_tick, tick};

    #[test]
    fn ticks_are_short_and_free_of_float_noise() {
        assert_eq!(tick(&0.30000000000000004), "0.3");
        assert_eq!(tick(&2.0), "2");
        assert_eq!(tick(&1234.5), "1234");
        assert_eq!(tick(&0.0125), "0.0125");
        assert_eq!(tick(&1e-6), "1e-6");
        assert_eq!(tick(&0.0), "0");
        // On a log axis: 1, 2 and 5 per decade, the rest left blank.
        let labels: Vec<String> = [0.05, 0.06, 0.07, 0.1, 0.2, 0.3, 0.5]
            .iter()
            .map(log_tick)
            .collect();
        assert_eq!(labels, ["0.05", "", "", "0.1", "0.2", "", "0.5"]);
    }
}
