//! Renders the gallery in `renders/gallery/`: the thesis-like built-in scenes at β = 0, 0.5,
//! 0.9 and 0.99, each as its own PNG and as a 2 × 2 contact sheet (β = 0 top left, 0.5 top
//! right, 0.9 bottom left, 0.99 bottom right).
//!
//! `cargo run --release --example gallery` (about a minute on two cores).

use image::{RgbImage, imageops};
use std::path::Path;
use terrell::{Overrides, Scene, Speed, output};

const BETAS: [f64; 4] = [0.0, 0.5, 0.9, 0.99];
const SCENES: [&str; 3] = ["default", "towers", "hollow-cube"];
const WIDTH: u32 = 640;
const HEIGHT: u32 = 360;

fn main() -> Result<(), terrell::Error> {
    let dir = Path::new("renders/gallery");
    for name in SCENES {
        let mut sheet = RgbImage::new(2 * WIDTH, 2 * HEIGHT);
        for (i, beta) in BETAS.into_iter().enumerate() {
            let mut scene = Scene::open(name)?;
            Overrides {
                width: Some(WIDTH),
                height: Some(HEIGHT),
                spp: Some(16),
                speed: Some(Speed::Beta(beta)),
                ..Overrides::default()
            }
            .apply(&mut scene)?;
            let film = terrell::render(&scene, &|_, _| {})?;
            let path = dir.join(format!("{name}_beta_{beta}.png"));
            output::write_png(&film, scene.settings.exposure, &path)?;
            let tile = RgbImage::from_raw(
                WIDTH,
                HEIGHT,
                output::to_srgb8(&film, scene.settings.exposure),
            )
            .expect("the film has width × height pixels");
            let (x, y) = ((i as u32 % 2) * WIDTH, (i as u32 / 2) * HEIGHT);
            imageops::overlay(&mut sheet, &tile, x as i64, y as i64);
            println!("{}", path.display());
        }
        let path = dir.join(format!("{name}_sheet.png"));
        output::write_atomically(&path, |tmp| {
            sheet
                .save_with_format(tmp, image::ImageFormat::Png)
                .map_err(|e| e.to_string())
        })?;
        println!("{}", path.display());
    }
    Ok(())
}
