//! The heads-up display: the speed as β, γ and 1 − β, the range of D in view, the clocks, the
//! effects, the frame's size, samples and rates; and the help overlay. Drawn with the same
//! 8 × 8 font as every label terrell writes, on a dimmed band so it reads on any scene.

use super::Viewer;
use crate::drivers::still::{effects_label, speed_label};
use crate::output::annotate::{draw_text, text_width};
use crate::shot::Shot;
use image::{Rgb, RgbImage};

const TEXT: Rgb<u8> = Rgb([235, 235, 235]);
const LINE: u32 = 10;

/// The HUD's lines for the frame of `shot`.
pub(super) fn lines(view: &Viewer, shot: &Shot) -> Vec<String> {
    let o = shot.observer();
    let s = &view.stats;
    let c = view.world.speed_of_light;
    let f = &view.flight;
    let mut speed = speed_label(o);
    if !o.is_identity() {
        speed.push_str(&format!(
            "  γ = {:.4}  1−β = {:.2e}",
            o.gamma(),
            o.one_minus_beta()
        ));
    }
    let (lo, hi) = s.doppler;
    let doppler = if lo <= hi {
        format!("D in view {lo:.3} to {hi:.3}")
    } else {
        "D in view: none".into()
    };
    let clock = match view.journey_time() {
        Some((t, d)) => format!("journey {t:.2} of {d:.2} s (Space: pause, [ ]: scrub)"),
        None => format!(
            "t = {}  τ = {}  {}",
            seconds(f.world_time / c),
            seconds(f.proper_time / c),
            if f.running { "flying" } else { "clock stopped" }
        ),
    };
    let full = shot.settings().spp;
    let refine = if s.spp >= full {
        format!("{} spp, converged", s.spp)
    } else {
        format!("{} of {full} spp", s.spp)
    };
    vec![
        speed,
        doppler,
        clock,
        format!("flight pace: c = {:.3e} units/s", f.rate),
        match view.flip() {
            Some(flip) => format!(
                "{}; {}, FLIP {flip:.3}",
                effects_label(view.world, shot),
                view.technique_label()
            ),
            None => format!(
                "{}; {}",
                effects_label(view.world, shot),
                view.technique_label()
            ),
        },
        format!("{} × {}, {refine}", s.size.0, s.size.1),
        format!(
            "{:.1} fps, {:.2} M rays/s",
            s.fps,
            s.rays as f64 / s.seconds.max(1e-9) / 1e6
        ),
        "H: help  Esc: quit".into(),
    ]
}

/// A time in seconds as people read it: 12.345 s, or 40.0 ns in a scene of physical c.
fn seconds(t: f64) -> String {
    let a = t.abs();
    if a == 0.0 || a >= 0.1 {
        format!("{t:.3} s")
    } else if a >= 1e-4 {
        format!("{:.3} ms", t * 1e3)
    } else if a >= 1e-7 {
        format!("{:.3} µs", t * 1e6)
    } else {
        format!("{:.3} ns", t * 1e9)
    }
}

/// Darkens the box (x0, y0, w, h) of `img` to a quarter, for text on top.
fn dim(img: &mut RgbImage, x0: u32, y0: u32, w: u32, h: u32) {
    for y in y0..(y0 + h).min(img.height()) {
        for x in x0..(x0 + w).min(img.width()) {
            let p = img.get_pixel_mut(x, y);
            p.0 = p.0.map(|v| v / 4);
        }
    }
}

/// Draws `lines` at the top left and, if given, the help centred.
pub(super) fn draw(img: &mut RgbImage, lines: &[String], help: Option<Vec<String>>) {
    let widest = |l: &[String]| l.iter().map(|s| text_width(s, 1)).max().unwrap_or(0);
    dim(img, 0, 0, widest(lines) + 8, LINE * lines.len() as u32 + 6);
    for (i, line) in lines.iter().enumerate() {
        draw_text(img, 4, 4 + LINE * i as u32, line, 1, TEXT);
    }
    if let Some(help) = help {
        let (w, h) = (widest(&help) + 16, LINE * help.len() as u32 + 16);
        let (x0, y0) = (
            img.width().saturating_sub(w) / 2,
            img.height().saturating_sub(h) / 2,
        );
        dim(img, x0, y0, w, h);
        for (i, line) in help.iter().enumerate() {
            draw_text(img, x0 + 8, y0 + 8 + LINE * i as u32, line, 1, TEXT);
        }
    }
}
