//! The viewer's frames of several panels: an emulated technique, alone or beside the ground
//! truth and their error map (split screen), and a journey's views side by side (the thesis's
//! split screen). They render in one go, not in passes: at the reduced size and 1 spp while
//! the view changes, then once at the full samples.

#[cfg(feature = "lab")]
use super::split;
use super::{LABEL, Viewer, controls, hud};
use crate::error::{Error, Result};
use crate::journey::Journey;
use crate::output;
use crate::render;
use crate::shot::Shot;
use image::{RgbImage, imageops};
use std::time::Instant;

impl Viewer<'_> {
    /// Whether the panel frame of `key` (the full-quality shot it stands for) is already on
    /// screen: then there is nothing to render.
    fn panels_shown(&self, key: &Shot) -> bool {
        self.last.as_ref() == Some(key) && self.picture.is_some() && self.refined
    }

    /// Records a panel frame of `shot` (what was rendered) that took since `start` and traced
    /// `rays`, and shows `picture` with the HUD as the frame of `key`.
    fn show_panels(
        &mut self,
        mut picture: RgbImage,
        key: Shot,
        shot: &Shot,
        rays: u64,
        start: Instant,
    ) -> Option<&RgbImage> {
        let moving = self.last.as_ref() != Some(&key);
        let cam = shot.camera();
        self.stats.rays = rays;
        self.stats.size = (cam.width, cam.height);
        self.stats.spp = shot.settings().spp;
        self.stats.seconds = start.elapsed().as_secs_f64();
        self.stats.fps = 1.0 / self.stats.seconds.max(1e-6);
        if moving {
            self.adapt_scale(start.elapsed());
        }
        self.refined = !moving;
        if picture.dimensions() != self.window {
            let mut full = RgbImage::new(self.window.0, self.window.1);
            imageops::replace(&mut full, &picture, 0, 0);
            picture = full;
        }
        let lines = hud::lines(self, shot);
        hud::draw(&mut picture, &lines, self.help.then(controls::help_lines));
        self.last = Some(key);
        Some(&*self.picture.insert(picture))
    }

    /// A frame of an emulated technique, or of the split screen.
    #[cfg(feature = "lab")]
    pub(super) fn technique_frame(&mut self) -> Result<Option<&RgbImage>> {
        let panels = if self.split { 3 } else { 1 };
        let panel = ((self.window.0 / panels).max(1), self.window.1);
        let key = self.shot_at(panel)?;
        if self.panels_shown(&key) {
            return Ok(None);
        }
        let start = Instant::now();
        let moving = self.last.as_ref() != Some(&key);
        let shot = if moving {
            self.reduced(&key)?
        } else {
            key.clone()
        };
        let technique = split::technique(self.technique);
        let (picture, flip) = split::picture(self.world, &shot, technique, self.split, panel)?;
        self.flip = flip;
        let cam = shot.camera();
        let rays = cam.width as u64 * cam.height as u64 * shot.settings().spp as u64;
        Ok(self.show_panels(picture, key, &shot, rays, start))
    }

    #[cfg(not(feature = "lab"))]
    pub(super) fn technique_frame(&mut self) -> Result<Option<&RgbImage>> {
        self.technique = 0;
        self.split = false;
        self.frame()
    }

    /// A frame of a journey with several views (the traveller ahead, behind, and a static
    /// observer watching its model fly past), side by side.
    pub(super) fn journey_frame(&mut self, j: &Journey, time: f64) -> Result<Option<&RgbImage>> {
        let n = j.views.len() as u32;
        let panel = ((self.window.0 / n).max(1), self.window.1);
        let bad = |message: String| Error::Option {
            option: "view",
            message,
        };
        let mut base = self.scene.clone();
        base.set_size(panel.0, panel.1).map_err(bad)?;
        let seed = base.settings().seed;
        let key = j.shot_at(&base, time, seed).map_err(bad)?;
        if self.panels_shown(&key) {
            return Ok(None);
        }
        let start = Instant::now();
        if self.last.as_ref() != Some(&key) {
            base = self.reduced(&base)?;
        }
        let mut picture = RgbImage::new(self.window.0, self.window.1);
        let mut rays = 0;
        let mut first = None;
        for (k, view) in j.views.iter().enumerate() {
            let shot = j.view_shot_at(&base, time, seed, view).map_err(bad)?;
            let film = render::render(self.world, &shot, &|_, _| {})?;
            let img = output::display_image(&film, &shot.settings().display);
            let img = imageops::resize(&img, panel.0, panel.1, imageops::FilterType::Nearest);
            let x0 = k as u32 * panel.0;
            imageops::replace(&mut picture, &img, x0 as i64, 0);
            let y = panel.1.saturating_sub(12);
            output::annotate::draw_text(&mut picture, x0 + 4, y, view.name(), 1, LABEL);
            rays += film.width as u64 * film.height as u64 * shot.settings().spp as u64;
            first.get_or_insert(shot);
        }
        let shot = first.unwrap_or(base);
        Ok(self.show_panels(picture, key, &shot, rays, start))
    }
}
