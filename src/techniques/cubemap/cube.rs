//! The thesis's cubemap pixel-morph technique (thesis §7.1, §7.5, eq. 2.4), emulated.
//!
//! Six 90° faces of N × N are rendered with classical cameras at rest at the observer's
//! position (linear radiance: the world-frame light field at the camera event, which for a
//! static scene is exact). Each output pixel's observer-frame direction is mapped to the world
//! by the exact inverse aberration and looked up in the cube with GPU-like filtering: nearest
//! texel, or bilinear with seamless filtering across faces (a tap beyond a face's edge is taken
//! from the face its direction lands on). The headlight is applied afterwards as a per-pixel
//! factor (D⁴, or the thesis's eq. 2.6), as the thesis did; the Doppler shift in the shot's
//! colour model: the exact spectral shift of the looked-up colour, upsampled (what a shader
//! with a precomputed table could do), or the three-line RGB shortcut. What remains wrong is
//! the resampling (texels are magnified where D > 1, ahead, and aliased where D < 1), and
//! on lit surfaces the colour model's residual: the looked-up colour is already a product of
//! light and reflectance, which the ground truth shifts as spectra before multiplying.

use crate::camera::Camera;
use crate::color::{at_luminance, luminance};
use crate::error::{Error, Result};
use crate::film::{NO_SURFACE, PixelSum};
use crate::relativity::{ObserverDir, radiance};
use crate::render::integrator::{spectral_shift_of_rgb, three_line_rgb};
use crate::render::sampler::PixelSampler;
use crate::render::{Film, Integrator};
use crate::shot::{DopplerModel, HeadlightModel, Shot, Visible};
use crate::techniques::MorphedWorld;
use crate::world::World;
use glam::{DMat3, DVec3, Vec3};
use rayon::prelude::*;

/// How the cube is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Filter {
    Nearest,
    /// Bilinear, seamless across faces.
    Bilinear,
    /// Mipmapped (trilinear between bilinear levels), the level chosen from the pixel's
    /// footprint in the world, D × its angle in the observer's frame (the aberration is
    /// conformal with local scale 1/D: docs/physics.md §1.2), over the texel's angle.
    Trilinear,
}

/// The six faces: +X, −X, +Y, −Y, +Z, −Z, each rendered at rest from the camera position.
pub struct Cubemap {
    pub size: u32,
    faces: Vec<(Camera, Film)>,
    /// Per face, the colour mip chain: level l is (size >> l)² box-filtered texels.
    mips: Vec<Vec<Vec<Vec3>>>,
}

/// The colour mip chain of one N × N face (2 × 2 box filter; odd sizes drop their last row
/// and column).
fn mip_chain(level0: &[Vec3], n: u32) -> Vec<Vec<Vec3>> {
    let mut chain = vec![level0.to_vec()];
    let mut size = n;
    while size > 1 {
        let half = size / 2;
        let prev = chain.last().expect("level 0");
        let next = (0..half * half)
            .map(|i| {
                let (x, y) = ((i % half) * 2, (i / half) * 2);
                let at = |dx: u32, dy: u32| prev[((y + dy) * size + x + dx) as usize];
                (at(0, 0) + at(1, 0) + at(0, 1) + at(1, 1)) * 0.25
            })
            .collect();
        chain.push(next);
        size = half;
    }
    chain
}

/// The view axis and up vector of each face.
const FACES: [(DVec3, DVec3); 6] = [
    (DVec3::X, DVec3::Y),
    (DVec3::NEG_X, DVec3::Y),
    (DVec3::Y, DVec3::NEG_Z),
    (DVec3::NEG_Y, DVec3::Z),
    (DVec3::Z, DVec3::Y),
    (DVec3::NEG_Z, DVec3::Y),
];

/// One texel's layers.
#[derive(Clone, Copy)]
struct Texel {
    color: Vec3,
    depth: f32,
    object: u32,
    albedo: Vec3,
    normal: Vec3,
}

impl Cubemap {
    /// Renders the six N × N faces of `world` from `shot`'s camera position with `spp`
    /// samples per texel, classically (observer at rest, no relativistic effects); without its
    /// moving objects if `static_only`.
    pub fn render(
        world: &World,
        shot: &Shot,
        size: u32,
        spp: u32,
        static_only: bool,
    ) -> Result<Self> {
        let mut face_shot = shot.classical();
        face_shot.set_spp(spp).map_err(|message| Error::Option {
            option: "--technique",
            message: format!("the cube map's samples per texel: {message}"),
        })?;
        face_shot.set_visible(Visible {
            movers: !static_only,
            ..shot.visible()
        });
        let mut faces = Vec::with_capacity(6);
        for (axis, up) in FACES {
            let camera = Camera {
                position: shot.camera().position,
                observer_from_camera: DMat3::from_cols(axis.cross(up), up, -axis),
                tan_half_fov: 1.0,
                width: size,
                height: size,
            };
            face_shot
                .set_camera(camera.clone())
                .map_err(|message| Error::Option {
                    option: "--technique",
                    message: format!("the cube map's faces: {message}"),
                })?;
            let film = crate::render::render(world, &face_shot, &|_, _| {})?;
            faces.push((camera, film));
        }
        let mips = faces
            .iter()
            .map(|(_, f)| mip_chain(&f.color, size))
            .collect();
        Ok(Cubemap { size, faces, mips })
    }

    /// The face a world direction falls on: the one whose axis has the largest component.
    fn face_of(d: DVec3) -> usize {
        let a = d.abs();
        if a.x >= a.y && a.x >= a.z {
            if d.x >= 0.0 { 0 } else { 1 }
        } else if a.y >= a.z {
            if d.y >= 0.0 { 2 } else { 3 }
        } else if d.z >= 0.0 {
            4
        } else {
            5
        }
    }

    fn texel(&self, face: usize, x: i64, y: i64) -> Texel {
        let n = self.size as i64;
        let (x, y) = (x.clamp(0, n - 1), y.clamp(0, n - 1));
        let f = &self.faces[face].1;
        let i = (y * n + x) as usize;
        Texel {
            color: f.color[i],
            depth: f.depth[i],
            object: f.object[i],
            albedo: f.albedo[i],
            normal: f.normal[i],
        }
    }

    /// Continuous texel coordinates of `d` on its face (texel centres at half-integers).
    fn coords(&self, d: DVec3) -> (usize, f64, f64) {
        let face = Self::face_of(d);
        let cam = &self.faces[face].0;
        let (x, y) = cam
            .project(ObserverDir::new_unchecked(d))
            .unwrap_or((0.5 * self.size as f64, 0.5 * self.size as f64));
        (face, x, y)
    }

    /// The nearest texel to world direction `d`.
    fn nearest(&self, d: DVec3) -> Texel {
        let (face, x, y) = self.coords(d);
        self.texel(face, x.floor() as i64, y.floor() as i64)
    }

    /// A texel of `face` that may lie beyond its edge: taken from the face its centre's
    /// direction lands on (seamless cube filtering).
    fn texel_seamless(&self, face: usize, x: i64, y: i64) -> Texel {
        let n = self.size as i64;
        if (0..n).contains(&x) && (0..n).contains(&y) {
            return self.texel(face, x, y);
        }
        let d = self.faces[face]
            .0
            .direction(x as f64 + 0.5, y as f64 + 0.5)
            .get();
        self.nearest(d)
    }

    /// Bilinear colour at mip `level` of `face`, at level-0 texel coordinates (x, y); taps
    /// beyond the face are taken from the face their direction lands on.
    fn bilinear_at(&self, face: usize, x: f64, y: f64, level: usize) -> Vec3 {
        let level = level.min(self.mips[face].len() - 1);
        let n = (self.size >> level).max(1) as i64;
        let scale = (1u64 << level) as f64;
        let (fx, fy) = (x / scale - 0.5, y / scale - 0.5);
        let (x0, y0) = (fx.floor(), fy.floor());
        let (tx, ty) = ((fx - x0) as f32, (fy - y0) as f32);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let tap = |xi: i64, yi: i64| -> Vec3 {
            if (0..n).contains(&xi) && (0..n).contains(&yi) {
                return self.mips[face][level][(yi * n + xi) as usize];
            }
            // The tap's centre direction, then that face's texel at this level.
            let c = (xi as f64 + 0.5) * scale;
            let r = (yi as f64 + 0.5) * scale;
            let d = self.faces[face].0.direction(c, r).get();
            let (f2, x2, y2) = self.coords(d);
            let n2 = (self.size >> level).max(1) as i64;
            let (u, v) = (
                ((x2 / scale) as i64).clamp(0, n2 - 1),
                ((y2 / scale) as i64).clamp(0, n2 - 1),
            );
            self.mips[f2][level.min(self.mips[f2].len() - 1)][(v * n2 + u) as usize]
        };
        let top = tap(x0, y0).lerp(tap(x0 + 1, y0), tx);
        let bottom = tap(x0, y0 + 1).lerp(tap(x0 + 1, y0 + 1), tx);
        top.lerp(bottom, ty)
    }

    /// The angle one level-0 texel subtends at direction `d` (face-plane texel 2/N, seen at
    /// 1/(1 + s² + t²)^(3/4) of it off the face's centre).
    fn texel_angle(&self, d: DVec3) -> f64 {
        let a = d.abs();
        let m = a.max_element().max(1e-12);
        let (s2, t2) = {
            let mut o = [a.x, a.y, a.z];
            o.sort_by(f64::total_cmp);
            ((o[0] / m).powi(2), (o[1] / m).powi(2))
        };
        2.0 / self.size as f64 / (1.0 + s2 + t2).powf(0.75)
    }

    /// Looks up world direction `d` (unit): colour and the layers of the nearest texel.
    /// `footprint` is the world-frame angle the pixel covers there (for mipmapping).
    fn lookup(&self, d: DVec3, filter: Filter, footprint: f64) -> Texel {
        match filter {
            Filter::Nearest => self.nearest(d),
            Filter::Trilinear => {
                let (face, x, y) = self.coords(d);
                let lod = (footprint / self.texel_angle(d)).max(1.0).log2();
                let l0 = lod.floor() as usize;
                let c = self.bilinear_at(face, x, y, l0).lerp(
                    self.bilinear_at(face, x, y, l0 + 1),
                    (lod - l0 as f64) as f32,
                );
                Texel {
                    color: c,
                    ..self.nearest(d)
                }
            }
            Filter::Bilinear => {
                let (face, x, y) = self.coords(d);
                let (fx, fy) = (x - 0.5, y - 0.5);
                let (x0, y0) = (fx.floor(), fy.floor());
                let (tx, ty) = ((fx - x0) as f32, (fy - y0) as f32);
                let (x0, y0) = (x0 as i64, y0 as i64);
                let c = |dx, dy| self.texel_seamless(face, x0 + dx, y0 + dy).color;
                let top = c(0, 0).lerp(c(1, 0), tx);
                let bottom = c(0, 1).lerp(c(1, 1), tx);
                Texel {
                    color: top.lerp(bottom, ty),
                    ..self.nearest(d)
                }
            }
        }
    }

    /// The observer's image: every pixel sample's direction mapped to the world by the exact
    /// inverse aberration and looked up in the cube, then the headlight (and three-line
    /// Doppler) applied per pixel as a post-process. With `movers`, moving objects drawn by
    /// the vertex morph are composited over the cube where they are nearer (the thesis's
    /// combination), shaded by the integrator.
    pub fn image(
        &self,
        world: &World,
        shot: &Shot,
        filter: Filter,
        movers: Option<&MorphedWorld>,
    ) -> Film {
        let integrator = movers.map(|m| Integrator::with_technique_geometry(world, shot, m));
        let cam = shot.camera();
        let rays = cam.rays();
        let boost = shot.observer();
        let aberrate = shot.effects().aberration && !boost.is_identity();
        let (w, h) = (cam.width, cam.height);
        let spp = shot.settings().spp;
        let mut film = Film::new(w, h);
        let pixels: Vec<(Vec3, f32, Vec3, Texel)> = (0..w as u64 * h as u64)
            .into_par_iter()
            .map(|pixel| {
                let (x, y) = ((pixel % w as u64) as f64, (pixel / w as u64) as f64);
                let sampler = PixelSampler::new(shot.settings().seed, pixel);
                let (mut color, mut doppler, mut direction) = (Vec3::ZERO, 0.0, Vec3::ZERO);
                let mut first = None;
                for s in 0..spp {
                    let (jx, jy) = sampler.pixel(s);
                    let d_obs = rays.direction(x + jx, y + jy);
                    let (d, dop) = if aberrate {
                        let (wd, dop) = boost.observer_to_world(d_obs);
                        (wd.get(), dop)
                    } else {
                        (d_obs.get(), boost.doppler_observer(d_obs))
                    };
                    // The pixel's angle in the observer's frame (pinhole: the image-plane
                    // pixel, foreshortened), then ×D in the world (docs/physics.md §1.2).
                    let cz = (cam.observer_from_camera.transpose() * d_obs.get()).z.abs();
                    let pixel_angle = 2.0 * cam.tan_half_fov / h as f64 * cz * cz;
                    let t = self.lookup(d, filter, pixel_angle * dop);
                    let moving = match (movers, &integrator) {
                        (Some(m), Some(integ)) => m
                            .trace(d_obs.get(), &world.movers)
                            .filter(|h| (h.mu as f32) < t.depth)
                            .map(|h| {
                                let mut sum = PixelSum::default();
                                integ.record((d, dop), Some(h), &sampler, s, &mut sum, None);
                                (h, sum)
                            }),
                        _ => None,
                    };
                    match moving {
                        Some((h, sum)) => {
                            first.get_or_insert(Texel {
                                color: sum.color,
                                depth: h.mu as f32,
                                object: sum.object.unwrap_or(u32::MAX),
                                albedo: sum.albedo,
                                normal: sum.normal,
                            });
                            color += sum.color;
                        }
                        None => {
                            first.get_or_insert(t);
                            let u = sampler.wavelength_offset(s);
                            color += post_process(shot, t.color, dop, u);
                        }
                    }
                    doppler += dop;
                    direction += d.as_vec3();
                }
                let inv = 1.0 / spp as f32;
                (
                    color * inv,
                    (doppler / spp as f64) as f32,
                    direction.normalize_or_zero(),
                    first.unwrap_or(Texel {
                        color: Vec3::ZERO,
                        depth: NO_SURFACE,
                        object: u32::MAX,
                        albedo: Vec3::ZERO,
                        normal: Vec3::ZERO,
                    }),
                )
            })
            .collect();
        for (i, (color, doppler, direction, t)) in pixels.into_iter().enumerate() {
            film.color[i] = color.min(Vec3::splat(f32::MAX));
            film.doppler[i] = doppler.min(f32::MAX);
            film.direction[i] = direction;
            film.depth[i] = t.depth;
            film.object[i] = t.object;
            film.albedo[i] = t.albedo;
            film.normal[i] = t.normal;
        }
        film
    }
}

/// The post-process on a looked-up world-frame colour, with the pixel's D, in the shot's
/// colour model and brightness law: the exact spectral shift of the upsampled colour (with
/// D⁵ per wavelength under the radiance law), or the three-line RGB shortcut (with D⁴), or no
/// shift; then the thesis's eq. 2.6 or the bolometric D⁴ where the shift did not include the
/// brightness. `u` stratifies the sample's wavelengths, as in the integrator.
fn post_process(shot: &Shot, rgb: Vec3, d: f64, u: f32) -> Vec3 {
    let e = &shot.effects();
    if shot.observer().is_identity() {
        return rgb;
    }
    let law = e.headlight && e.headlight_model == HeadlightModel::Radiance;
    let (rgb, law_applied) = match (e.doppler, e.doppler_model) {
        (false, _) => (rgb, false),
        (true, DopplerModel::ThreeLineRgb) => (three_line_rgb(rgb, d), false),
        (true, DopplerModel::Spectral | DopplerModel::SpectralOfRgb) => (
            spectral_shift_of_rgb(rgb, d, law, shot.settings().wavelengths, u),
            law,
        ),
        (true, DopplerModel::ColourOnly) => (
            at_luminance(
                spectral_shift_of_rgb(rgb, d, false, shot.settings().wavelengths, u),
                luminance(rgb),
            ),
            false,
        ),
    };
    let factor = match (e.headlight, e.headlight_model) {
        (false, _) => 1.0,
        (true, HeadlightModel::Radiance) if law_applied => 1.0,
        (true, HeadlightModel::Radiance) => radiance::bolometric_factor(d),
        (true, HeadlightModel::ThesisEq26) => d * d / shot.observer().gamma(),
    };
    (rgb * factor as f32).clamp(Vec3::splat(-f32::MAX), Vec3::splat(f32::MAX))
}
