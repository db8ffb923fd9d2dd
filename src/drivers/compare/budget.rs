//! The error budget of each combination: the error of its geometry alone (with exact colour and
//! brightness), of its colour model alone (on the exact geometry), of its brightness law alone,
//! of its handling of moving objects alone (the exact static scene with the movers drawn the
//! technique's way), and of all together, each as the relative mean absolute error of the linear image against the
//! converged reference, beside the noise floor (the ground truth at the same sample count).
//! Errors of parts do not add (they can cancel or compound), so the plot shows them side by
//! side, not stacked.

use crate::error::{Error, Result};
use plotters::prelude::*;
use std::path::Path;

/// One combination's budget; `None` where the part is the exact one (its error is the noise
/// floor's), and for `movers` also where there are none or they cannot be separated
/// ([`crate::techniques::Technique::movers_alone`]).
#[derive(Clone, Debug, serde::Serialize)]
pub struct Budget {
    pub combination: String,
    pub noise_floor: f64,
    pub geometry: Option<f64>,
    pub colour: Option<f64>,
    pub brightness: Option<f64>,
    pub movers: Option<f64>,
    /// What stands where `movers` is `None`: `exact`, `no movers`, or `in the faces` (the cube
    /// map's movers rendered into its faces, resampled with the rest: not separable).
    pub movers_none: &'static str,
    pub all: f64,
}

impl Budget {
    /// What a part's table cell or bar says where it has no value.
    pub fn none_text(&self, part: usize) -> &'static str {
        if part == 3 { self.movers_none } else { "exact" }
    }

    /// The parts, named, for tables and the plot.
    pub fn parts(&self) -> [(&'static str, Option<f64>); 5] {
        [
            ("geometry alone", self.geometry),
            ("colour model alone", self.colour),
            ("brightness law alone", self.brightness),
            ("moving objects alone", self.movers),
            ("all together", Some(self.all)),
        ]
    }
}

/// The columns of a budget table.
pub const COLUMNS: [&str; 7] = [
    "combination",
    "noise_floor",
    "geometry",
    "colour",
    "brightness",
    "movers",
    "all",
];

impl Budget {
    /// This budget's cells under [`COLUMNS`], numbers with `decimals`: `exact` where a part
    /// is exact, and for `movers` what stands in its place.
    pub fn cells(&self, decimals: usize) -> [String; 7] {
        let v = |x: f64| format!("{x:.decimals$}");
        let part = |j: usize, x: Option<f64>| x.map_or(self.none_text(j).to_string(), v);
        [
            self.combination.clone(),
            v(self.noise_floor),
            part(0, self.geometry),
            part(1, self.colour),
            part(2, self.brightness),
            part(3, self.movers),
            v(self.all),
        ]
    }
}

/// The budgets as CSV.
pub fn csv(budgets: &[Budget]) -> String {
    let mut s = COLUMNS.join(",") + "\n";
    for b in budgets {
        s += &(b.cells(6).join(",") + "\n");
    }
    s
}

/// The budgets as a markdown table.
pub fn markdown(budgets: &[Budget]) -> String {
    let mut s = format!(
        "| {} |\n|{}\n",
        COLUMNS.join(" | "),
        "---|".repeat(COLUMNS.len())
    );
    for b in budgets {
        s += &format!("| {} |\n", b.cells(4).join(" | "));
    }
    s
}

const SIZE: (u32, u32) = (900, 140);
const ROW: u32 = 130;
const COLOURS: [RGBColor; 5] = [BLUE, RED, RGBColor(0, 140, 0), RGBColor(200, 120, 0), BLACK];

/// Writes `path` (PNG): per combination a group of horizontal bars, one per part, on a log
/// axis of the linear relative RMS error, with each group's noise floor as a grey tick.
pub fn plot(path: &Path, title: &str, budgets: &[Budget]) -> Result<()> {
    super::super::plot::register_font();
    let size = (SIZE.0, SIZE.1 + ROW * budgets.len() as u32);
    let mut pixels = vec![0u8; (size.0 * size.1 * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, size).into_drawing_area();
        draw(root, title, budgets)
            .map_err(|m| Error::file(path, format!("cannot draw the plot: {m}")))?;
    }
    crate::output::write_rgb8(path, &pixels, size.0, size.1)
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, plotters::coord::Shift>,
    title: &str,
    budgets: &[Budget],
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(e)?;
    // The legend gets its own strip at the bottom, off the data.
    let height = root.dim_in_pixel().1;
    let (upper, lower) = root.split_vertically(height - 34);
    let root = upper;
    let values: Vec<f64> = budgets
        .iter()
        .flat_map(|b| {
            b.parts()
                .into_iter()
                .filter_map(|(_, v)| v)
                .chain([b.noise_floor])
                .collect::<Vec<_>>()
        })
        .filter(|v| v.is_finite() && *v > 0.0)
        .collect();
    if values.is_empty() {
        return lower.present().map_err(e);
    }
    let lo = values.iter().cloned().fold(f64::MAX, f64::min);
    let hi = values.iter().cloned().fold(f64::MIN, f64::max);
    // Whole decades, so that the log axis's ticks are powers of ten, with at least half a
    // decade left of the smallest value so that its bar shows.
    let first = (lo.log10() - 0.5).floor();
    // (Just beyond the decades, so that both end decades get their tick labels.)
    let (x0, x1) = (
        10f64.powf(first) * 0.98,
        10f64.powf(hi.log10().ceil().max(first + 1.0)) * 1.02,
    );
    let n = budgets.len() as f64;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 18))
        .margin(14)
        .x_label_area_size(44)
        .y_label_area_size(10)
        .build_cartesian_2d((x0..x1).log_scale(), 0.0..n)
        .map_err(e)?;
    chart
        .configure_mesh()
        .disable_y_mesh()
        .y_labels(0)
        .x_desc("relative mean absolute error of the linear image (log scale)")
        .x_labels(30)
        .x_label_formatter(&super::super::plot::log_tick)
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(e)?;
    for (k, b) in budgets.iter().enumerate() {
        // Group k occupies y in [n − k − 1, n − k): its name on top, then its bars.
        let top = n - k as f64;
        chart
            .draw_series([Text::new(
                b.combination.clone(),
                (x0 * 1.05, top - 0.04),
                ("sans-serif", 14).into_font().color(&BLACK),
            )])
            .map_err(e)?;
        for (j, (_, v)) in b.parts().into_iter().enumerate() {
            let y = top - 0.26 - 0.14 * j as f64;
            match v {
                Some(v) if v > 0.0 => {
                    chart
                        .draw_series([Rectangle::new(
                            [(x0, y), (v.max(x0), y - 0.1)],
                            COLOURS[j].filled(),
                        )])
                        .map_err(e)?;
                }
                _ => {
                    chart
                        .draw_series([Text::new(
                            b.none_text(j).to_string(),
                            (x0 * 1.05, y),
                            ("sans-serif", 11).into_font().color(&COLOURS[j]),
                        )])
                        .map_err(e)?;
                }
            }
        }
        let floor = b.noise_floor.max(x0);
        chart
            .draw_series([PathElement::new(
                [(floor, top - 0.22), (floor, top - 0.96)],
                RGBColor(128, 128, 128).stroke_width(2),
            )])
            .map_err(e)?;
    }
    // The legend.
    let names = [
        "geometry alone",
        "colour model alone",
        "brightness law alone",
        "moving objects alone",
        "all together",
        "noise floor",
    ];
    for (j, name) in names.iter().enumerate() {
        let colour = if j < 5 {
            COLOURS[j]
        } else {
            RGBColor(128, 128, 128)
        };
        let (x, y) = (14 + 148 * j as i32, 16);
        lower
            .draw(&Rectangle::new(
                [(x, y - 6), (x + 14, y + 6)],
                colour.filled(),
            ))
            .map_err(e)?;
        lower
            .draw(&Text::new(
                name.to_string(),
                (x + 20, y - 7),
                ("sans-serif", 13).into_font(),
            ))
            .map_err(e)?;
    }
    lower.present().map_err(e)
}
