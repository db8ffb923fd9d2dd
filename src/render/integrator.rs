//! What one camera sample sees: the relativistic camera map, the trace, direct lighting, and
//! the transform of radiance to the camera.
//!
//! For a static scene the world-frame light field is static, so tracing the aberrated world
//! direction from the observer's position is exact (docs/physics.md §5.4): light-travel time is
//! already built into "what the ray hits first". Shading computes world-frame radiance, in RGB
//! or, when the scene asks for the Doppler shift, as a spectrum at the source wavelengths
//! λ = D·λ′ ([`Radiometry`]); the frame change of radiance is applied once, at the camera.

use super::bsdf::{Bsdf, Lobes};
use super::radiometry::{Colour, Incoming, Radiometry, Rgb, Spectral};
use super::sampler::{Dimension, PixelSampler, SampleDims};
use crate::film::{NO_OBJECT, PixelSum};
use crate::relativity::{Boost, Event, ObserverDir, WorldDir, radiance};
use crate::sampling::balance;
use crate::shot::{DopplerModel, HeadlightModel, Shading, Shot};
use crate::spacetime::{Frame, Mover, Own, Spacetime, SpacetimeHit, Tlas, offset_origin};
use crate::spectrum::{self, Line, Sampled, Spectrum, Wavelengths};
use crate::world::World;
use crate::world::geometry::TriangleAttributes;
use crate::world::material::SurfacePoint;
use crate::world::sky::Sky;
use glam::{DVec3, Vec2, Vec3, Vec3A};
use obvhs::ray::Ray;

/// How an observer-frame viewing direction becomes a world-frame one. Decided once per render,
/// so a scene without aberration (or an observer at rest) runs the classical camera exactly.
#[derive(Clone, Copy, Debug)]
pub enum CameraMap {
    /// d_world = d_obs: the classical camera (observer at rest, or aberration switched off).
    Classical,
    /// d_world from the exact inverse aberration (docs/physics.md §1.3, observer → world).
    Aberrated(Boost),
    /// The same formula in f32 (an emulation, for measuring what f64 buys: `terrell study`).
    AberratedF32(Boost),
}

/// How radiance reaches the camera, decided once per render from the scene's effects.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transfer {
    /// World-frame RGB radiance as it is (no headlight, no Doppler, or observer at rest).
    Unchanged,
    /// RGB × D⁴: the bolometric searchlight on an unshifted spectrum (docs/physics.md §2).
    Bolometric,
    /// RGB × D²/γ: the thesis's eq. 2.6, kept only to emulate it (docs/physics.md §1.5: wrong).
    ThesisEq26,
    /// The spectral path with `wavelengths` per sample: L′(λ′) = D⁵ L(Dλ′) with the headlight,
    /// or L(Dλ′) — the colour shift alone — without it (docs/physics.md §2, §3.1). Without
    /// `shift` (the Doppler shift off, or at rest, for a scene that gives spectra), the
    /// spectrum is unshifted: L′(λ′) = D⁴ L(λ′) with the headlight, else L(λ′).
    Spectral {
        wavelengths: u32,
        headlight: bool,
        shift: bool,
    },
    /// The three-line RGB shortcut (emulation): RGB × the matrix of [`three_line_rgb`], × D⁴
    /// with the headlight.
    ThreeLine { headlight: bool },
    /// The teaching mode: the chromaticity of the spectral shift (`wavelengths` per sample) at
    /// the luminance of the unshifted RGB radiance, × D⁴ with the headlight.
    ColourOnly { wavelengths: u32, headlight: bool },
    /// The unshifted RGB radiance, upsampled and shifted ([`spectral_shift_of_rgb`], with D⁵
    /// per wavelength with the headlight): the cube map's colour model on exact geometry.
    SpectralOfRgb { wavelengths: u32, headlight: bool },
}

/// The "three-line RGB" Doppler shortcut of real-time renderers, emulated for comparison:
/// each channel is a spectral line at a CIE RGB primary (700, 546.1, 435.8 nm) that moves to
/// λ/D, so rgb′ = M⁻¹ L(D) L(1)⁻¹ M rgb with M = sRGB → XYZ and L(D) the colour-matching
/// functions at the three shifted lines. Exact at D = 1, and wrong elsewhere: a line leaving
/// 360–830 nm takes its channel to black, and real spectra are not lines.
pub fn three_line_rgb(rgb: Vec3, d: f64) -> Vec3 {
    use glam::DMat3;
    const LINES: [f64; 3] = [700.0, 546.1, 435.8];
    let l = |d: f64| {
        let c = LINES.map(|l| spectrum::cmf((l / d) as f32).as_dvec3());
        DMat3::from_cols(c[0], c[1], c[2])
    };
    let m = DMat3::from_cols(
        glam::DVec3::new(0.412_4, 0.212_6, 0.019_3),
        glam::DVec3::new(0.357_6, 0.715_2, 0.119_2),
        glam::DVec3::new(0.180_5, 0.072_2, 0.950_5),
    );
    let xyz = l(d) * (l(1.0).inverse() * (m * rgb.as_dvec3()));
    spectrum::xyz_to_linear_srgb(xyz).as_vec3()
}

/// Geometry that an emulated technique traces instead of the world's (the vertex morph's
/// morphed triangles), seen with an unaberrated pinhole camera: the hit along observer-frame
/// direction `dir_obs`, on the world's original surfaces.
pub trait TechniqueGeometry: Sync {
    fn trace(&self, dir_obs: DVec3, movers: &[Mover]) -> Option<SpacetimeHit>;
}

/// Everything the per-sample code needs, derived once from the world and the shot.
pub struct Integrator<'a> {
    world: &'a World,
    shot: &'a Shot,
    /// The moving objects the shot shows (none for the cube map's static faces).
    movers: &'a [Mover],
    map: CameraMap,
    /// The observer's boost when it moves (for D and the headlight), else `None`.
    moving: Option<Boost>,
    transfer: Transfer,
    /// The RGB radiometry, showing brightness changes on moving surfaces with the headlight.
    rgb: Rgb,
    origin: Vec3A,
    /// The camera event in the world frame (time in light-travel units).
    event: Event,
    /// The moving objects' retarded images seen from the camera event, in a BVH.
    tlas: Option<Tlas>,
    /// The film id of each mover's first object.
    object_base: Vec<u32>,
    /// The emulated vertex-morph technique's geometry, seen instead of the exact trace.
    morph: Option<&'a dyn TechniqueGeometry>,
    /// Whether `morph` holds only the moving objects, seen over the exact static scene
    /// (nearer wins): a technique's handling of moving objects alone, for the error budget.
    morph_over_static: bool,
    /// The angle one pixel spans at the image centre (radians), for texture filtering.
    pixel_angle: f64,
    /// The thesis's eq. 2.6 (D²/γ) applied after a colour shift (an emulated combination).
    eq_2_6_after_shift: bool,
    /// The scene's emission lines, each given a wavelength of every spectral packet.
    lines: Vec<Line>,
}

mod path;

impl<'a> Integrator<'a> {
    pub fn new(world: &'a World, shot: &'a Shot) -> Self {
        let movers: &'a [Mover] = if shot.visible().movers {
            &world.movers
        } else {
            &[]
        };
        let observer = shot.observer();
        let moving = (!observer.is_identity()).then_some(observer);
        // Light can change frequency on its way to the camera if the camera or any object moves.
        let shifted = moving.is_some() || !movers.is_empty();
        let map = match moving {
            Some(b) if shot.effects().aberration && shot.settings().camera_f32 => {
                CameraMap::AberratedF32(b)
            }
            Some(b) if shot.effects().aberration => CameraMap::Aberrated(b),
            _ => CameraMap::Classical,
        };
        let e = &shot.effects();
        // With the colour shift, the radiance law's headlight goes with it (D⁵ per wavelength);
        // the thesis's eq. 2.6 is a factor applied after the shift (`eq_2_6_after_shift`).
        let law = e.headlight && e.headlight_model == HeadlightModel::Radiance;
        // Given spectra (tables, lines) cannot be stood for by RGB, even at rest.
        let spectral = world.has_given_spectra() || shot.settings().spectral;
        let unshifted = |headlight| Transfer::Spectral {
            wavelengths: shot.settings().wavelengths,
            headlight,
            shift: false,
        };
        let transfer = match (shifted, e.doppler, e.headlight, e.headlight_model) {
            (false, ..) if spectral => unshifted(false),
            (false, ..) => Transfer::Unchanged,
            (true, true, ..) if e.doppler_model == DopplerModel::ThreeLineRgb => {
                Transfer::ThreeLine { headlight: law }
            }
            (true, true, ..) if e.doppler_model == DopplerModel::SpectralOfRgb => {
                Transfer::SpectralOfRgb {
                    wavelengths: shot.settings().wavelengths,
                    headlight: law,
                }
            }
            (true, true, ..) if e.doppler_model == DopplerModel::ColourOnly => {
                Transfer::ColourOnly {
                    wavelengths: shot.settings().wavelengths,
                    headlight: law,
                }
            }
            (true, true, ..) => Transfer::Spectral {
                wavelengths: shot.settings().wavelengths,
                headlight: law,
                shift: true,
            },
            (true, false, true, HeadlightModel::Radiance) if spectral => unshifted(true),
            (true, false, true, HeadlightModel::Radiance) => Transfer::Bolometric,
            (true, false, true, HeadlightModel::ThesisEq26) => Transfer::ThesisEq26,
            (true, false, false, _) if spectral => unshifted(false),
            (true, false, false, _) => Transfer::Unchanged,
        };
        let camera = shot.camera();
        Integrator {
            world,
            shot,
            movers,
            map,
            moving,
            transfer,
            rgb: Rgb {
                headlight: matches!(
                    transfer,
                    Transfer::Bolometric | Transfer::ThreeLine { headlight: true }
                ),
            },
            origin: camera.position.as_vec3a(),
            event: Event::new(shot.camera_time(), camera.position),
            tlas: Tlas::build(
                movers,
                Event::new(shot.camera_time(), camera.position),
                shot.effects().light_travel_time,
                !shot.visible().traveller_model,
            ),
            object_base: movers
                .iter()
                .scan(world.geometry.objects.len() as u32, |next, m| {
                    let base = *next;
                    *next += m.geometry.objects.len() as u32;
                    Some(base)
                })
                .collect(),
            morph: None,
            morph_over_static: false,
            pixel_angle: 2.0 * camera.tan_half_fov / camera.height.max(1) as f64,
            eq_2_6_after_shift: shifted
                && e.doppler
                && e.headlight
                && e.headlight_model == HeadlightModel::ThesisEq26,
            lines: {
                // Each line takes a wavelength of the packet; the loader keeps them within it.
                let room = crate::spectrum::MAX_WAVELENGTHS
                    .saturating_sub(shot.settings().wavelengths as usize);
                let mut lines = world.emission_lines();
                lines.truncate(room);
                lines
            },
        }
    }

    /// An integrator that sees `morph`'s morphed geometry with an unaberrated pinhole camera
    /// (the vertex-morph technique), shading the original surfaces; the sky is still looked up
    /// along the exact aberrated direction.
    pub fn with_morph(world: &'a World, shot: &'a Shot, morph: &'a dyn TechniqueGeometry) -> Self {
        Integrator {
            morph: Some(morph),
            ..Integrator::new(world, shot)
        }
    }

    /// An integrator that traces the static scene exactly and sees the moving objects in
    /// `movers` (morphed moving objects alone, no static geometry), the nearer of the two
    /// winning, as the cube map composites its movers.
    pub fn with_morphed_movers(
        world: &'a World,
        shot: &'a Shot,
        movers: &'a dyn TechniqueGeometry,
    ) -> Self {
        Integrator {
            morph: Some(movers),
            morph_over_static: true,
            ..Integrator::new(world, shot)
        }
    }

    /// The world this integrator renders.
    pub fn world(&self) -> &'a World {
        self.world
    }

    /// The shot this integrator renders.
    pub fn shot(&self) -> &'a Shot {
        self.shot
    }

    /// The moving objects this integrator sees.
    pub fn movers(&self) -> &'a [Mover] {
        self.movers
    }

    /// The radiance transfer this render uses.
    pub fn transfer(&self) -> Transfer {
        self.transfer
    }

    /// The camera map this render uses.
    pub fn map(&self) -> CameraMap {
        self.map
    }

    /// The observer's boost when it moves.
    pub fn moving(&self) -> Option<Boost> {
        self.moving
    }

    /// The spacetime view of the scene's geometry (static world and moving objects).
    fn spacetime(&self) -> Spacetime<'a> {
        Spacetime {
            world: &self.world.geometry,
            movers: self.movers,
            light_travel_time: self.shot.effects().light_travel_time,
            hide_models: !self.shot.visible().traveller_model,
        }
    }

    /// What the camera sees along world direction `dir_world`: the hit with the latest
    /// emission time, in its own frame. Without moving objects this is the static BVH alone.
    #[inline]
    pub fn trace(&self, dir_world: DVec3) -> Option<SpacetimeHit> {
        if self.movers.is_empty() {
            return self.trace_static(dir_world);
        }
        self.spacetime()
            .closest(self.tlas.as_ref(), self.event, dir_world)
    }

    /// The nearest static surface along world direction `dir_world`.
    fn trace_static(&self, dir_world: DVec3) -> Option<SpacetimeHit> {
        let ray = Ray::new(self.origin, dir_world.as_vec3a(), 0.0, f32::INFINITY);
        let time = |t: f32| self.spacetime().emission_time(self.event, t as f64);
        self.world
            .geometry
            .closest_hit(ray)
            .map(|hit| SpacetimeHit::on_static(hit, ray, time(hit.t)))
    }

    /// The observer-frame direction's world direction and the camera's Doppler factor
    /// ν_camera/ν_world of the light arriving along it.
    #[inline]
    pub fn to_world(&self, dir_obs: ObserverDir) -> (DVec3, f64) {
        match self.map {
            CameraMap::Classical => (
                dir_obs.get(),
                self.moving.map_or(1.0, |b| b.doppler_observer(dir_obs)),
            ),
            CameraMap::Aberrated(boost) => {
                let (w, d) = boost.observer_to_world(dir_obs);
                (w.get(), d)
            }
            CameraMap::AberratedF32(boost) => {
                let (w, d) = boost.observer_to_world_f32(dir_obs.get().as_vec3());
                (w.as_dvec3().normalize(), d as f64)
            }
        }
    }

    /// Traces camera sample `s` along observer-frame direction `dir_obs` and adds what it sees
    /// to `sum`.
    #[inline]
    pub fn sample(&self, dir_obs: ObserverDir, sampler: &PixelSampler, s: u32, sum: &mut PixelSum) {
        self.sample_into(dir_obs, sampler, s, sum, None);
    }

    /// [`Integrator::sample`], adding the sample's observed spectrum to `bands` too (on the
    /// spectral path).
    #[inline]
    pub fn sample_into(
        &self,
        dir_obs: ObserverDir,
        sampler: &PixelSampler,
        s: u32,
        sum: &mut PixelSum,
        bands: Option<&mut BandSum>,
    ) {
        // Observer frame → world frame (f64), and the Doppler factor of the light received.
        let (dir_world, doppler_camera) = self.to_world(dir_obs);
        let hit = match self.morph {
            None => self.trace(dir_world),
            Some(m) if self.morph_over_static => {
                let fixed = self.trace_static(dir_world);
                match (fixed, m.trace(dir_obs.get(), self.movers)) {
                    (Some(f), Some(m)) => Some(if m.mu < f.mu { m } else { f }),
                    (f, m) => f.or(m),
                }
            }
            Some(m) => m.trace(dir_obs.get(), self.movers),
        };
        self.record((dir_world, doppler_camera), hit, sampler, s, sum, bands);
    }

    /// Shades what camera sample `s` saw — `hit` along world direction `dir_world`, with the
    /// camera's Doppler factor `doppler_camera` — and adds it to `sum` (and its spectrum to
    /// `bands`, if given).
    pub fn record(
        &self,
        (dir_world, doppler_camera): (DVec3, f64),
        hit: Option<SpacetimeHit>,
        sampler: &PixelSampler,
        s: u32,
        sum: &mut PixelSum,
        bands: Option<&mut BandSum>,
    ) {
        // ν_camera/ν_emitter: the camera's factor over the moving emitter's (docs/physics.md §5.1).
        let doppler = match hit {
            Some(h) if h.frame != Frame::Static => doppler_camera / h.doppler,
            _ => doppler_camera,
        };
        let seen = Seen {
            dir_world,
            spread: (self.pixel_angle * doppler_camera) as f32,
            hit: hit.as_ref(),
            dims: SampleDims::new(sampler, s),
            aov: std::cell::Cell::new((Vec3::ZERO, Vec3::ZERO)),
        };
        if self.shot.settings().shading != Shading::None {
            let c = match self.transfer {
                Transfer::Unchanged => self.radiance(&self.rgb, &seen),
                Transfer::Bolometric => {
                    self.radiance(&self.rgb, &seen) * radiance::bolometric_factor(doppler) as f32
                }
                Transfer::ThesisEq26 => {
                    let factor = doppler * doppler / self.shot.observer().gamma();
                    self.radiance(&self.rgb, &seen) * factor as f32
                }
                Transfer::Spectral {
                    wavelengths,
                    headlight,
                    shift,
                } => self.spectral_sample((wavelengths, headlight, shift, doppler), &seen, bands),
                Transfer::ThreeLine { headlight } => {
                    let rgb = three_line_rgb(self.radiance(&self.rgb, &seen), doppler);
                    let factor = if headlight {
                        radiance::bolometric_factor(doppler)
                    } else {
                        1.0
                    };
                    (rgb * factor as f32).clamp(Vec3::splat(-f32::MAX), Vec3::splat(f32::MAX))
                }
                Transfer::ColourOnly {
                    wavelengths,
                    headlight,
                } => {
                    // The same sample shaded twice: the shift's hue, the rest's brightness.
                    let hue =
                        self.spectral_sample((wavelengths, false, true, doppler), &seen, None);
                    let rest = crate::color::luminance(self.radiance(&self.rgb, &seen));
                    let factor = if headlight {
                        radiance::bolometric_factor(doppler)
                    } else {
                        1.0
                    };
                    crate::color::at_luminance(hue, rest * factor as f32)
                }
                Transfer::SpectralOfRgb {
                    wavelengths,
                    headlight,
                } => {
                    // The same wavelengths as the spectral path and the cube's post-process.
                    let u = sampler.wavelength_offset(s);
                    let rgb = self.radiance(&self.rgb, &seen);
                    spectral_shift_of_rgb(rgb, doppler, headlight, wavelengths, u)
                }
            };
            let c = if self.eq_2_6_after_shift {
                c * (doppler * doppler / self.shot.observer().gamma()) as f32
            } else {
                c
            };
            // The optional firefly clamp scales the whole sample down, keeping its hue.
            let c = match self.shot.settings().clamp {
                Some(max) if c.max_element() > max => c * (max / c.max_element()),
                _ => c,
            };
            sum.color += c;
            sum.color2 += c * c;
        }
        sum.doppler += doppler;
        sum.direction += dir_world.as_vec3();
        let (albedo, normal) = seen.aov.get();
        sum.albedo += albedo;
        sum.normal += normal;
        if sum.object.is_none() {
            sum.object = Some(hit.map_or(NO_OBJECT, |h| self.object_id(&h)));
        }
        if let Some(h) = hit {
            sum.depth += h.mu;
            sum.hits += 1;
        }
    }

    /// The film's object id of a hit: static objects first, then each mover's objects.
    fn object_id(&self, h: &SpacetimeHit) -> u32 {
        match h.frame {
            Frame::Static => self.world.geometry.attributes[h.hit.slot as usize].object,
            Frame::Moving { mover, .. } => {
                let m = &self.movers[mover as usize];
                self.object_base[mover as usize] + m.geometry.attributes[h.hit.slot as usize].object
            }
        }
    }

    /// [`Integrator::spectral_rgb`] in the smallest packet of 8, 16, 32 or 64 slots that holds
    /// the `spectral.0` grid wavelengths and the scene's line wavelengths (see
    /// [`Wavelengths`]: the packet is copied whole).
    fn spectral_sample(
        &self,
        spectral: (u32, bool, bool, f64),
        seen: &Seen,
        bands: Option<&mut BandSum>,
    ) -> Vec3 {
        match spectral.0 as usize + self.lines.len() {
            0..=8 => self.spectral_rgb::<8>(spectral, seen, bands),
            9..=16 => self.spectral_rgb::<16>(spectral, seen, bands),
            17..=32 => self.spectral_rgb::<32>(spectral, seen, bands),
            _ => self.spectral_rgb::<64>(spectral, seen, bands),
        }
    }

    /// One spectral camera sample in an `N`-slot packet (`spectral` = wavelengths, headlight,
    /// shift, D): a packet of camera-frame wavelengths λ′, source radiance at λ = D·λ′, times
    /// D⁵ (docs/physics.md §3.1), or without `shift` unshifted (×D⁴ with the headlight). Returns
    /// its colour, the spectrum integrated to linear sRGB, and adds the spectrum to `bands`
    /// (with the colour's firefly clamp), if given. (The packets stay in this frame: returned
    /// through a helper's tuple, they were copied whole, four memcpy calls a sample.)
    fn spectral_rgb<const N: usize>(
        &self,
        (n, headlight, shift, doppler): (u32, bool, bool, f64),
        seen: &Seen,
        bands: Option<&mut BandSum>,
    ) -> Vec3 {
        // With emission lines, the grid's offset and the lines' wavelengths are one Sobol
        // pair: a narrow line is estimated by both (docs/physics.md §3.7), which then need to
        // be stratified together. Without, the offset follows the pixel position (see
        // `PixelSampler::wavelength_offset`).
        let (u, u_lines) = if self.lines.is_empty() {
            (
                seen.dims.sampler().wavelength_offset(seen.dims.index()),
                0.0,
            )
        } else {
            seen.dims.get_2d(Dimension::Wavelengths as u32)
        };
        let scene = SpectralScene {
            wavelengths: n,
            lines: &self.lines,
            spectra: &self.world.spectra,
        };
        let camera = scene.camera::<N>((u, u_lines), doppler, shift);
        let radiometry = scene.radiometry(&camera, doppler, headlight, shift);
        let l = self.radiance(&radiometry, seen);
        let rgb = camera_rgb(&l, &camera);
        if let Some(b) = bands {
            let k = match self.shot.settings().clamp {
                Some(max) if rgb.max_element() > max => max / rgb.max_element(),
                _ => 1.0,
            };
            b.add(&camera, &l, k);
        }
        rgb
    }
}

/// What a spectral packet needs of the scene: the grid's size, the emission lines that get
/// wavelengths of their own, and the given spectra that emitters and materials refer to.
#[derive(Clone, Copy)]
pub struct SpectralScene<'a> {
    pub wavelengths: u32,
    pub lines: &'a [Line],
    pub spectra: &'a [Spectrum],
}

impl SpectralScene<'static> {
    /// A grid of `n` wavelengths for a scene of RGB and blackbodies alone.
    pub fn plain(n: u32) -> Self {
        SpectralScene {
            wavelengths: n,
            lines: &[],
            spectra: &[],
        }
    }
}

impl<'a> SpectralScene<'a> {
    /// The camera-frame wavelengths of one sample: the grid stratified by `u.0`, each line's
    /// wavelength drawn with `u.1` (seen at Doppler factor D, or 1 without `shift`).
    #[inline(always)]
    pub fn camera<const N: usize>(
        &self,
        u: (f32, f32),
        doppler: f64,
        shift: bool,
    ) -> Wavelengths<N> {
        let factor = if shift { doppler } else { 1.0 };
        Wavelengths::with_lines(self.wavelengths as usize, u.0, self.lines, u.1, factor)
    }

    /// The radiometry of a sample's packet `camera`: spectra at its source-frame wavelengths
    /// λ = D·λ′, with D⁵ for the headlight; without `shift`, at λ = λ′ with D⁴. (Two calls,
    /// not one returning both: the packet returned in a pair was copied, twice.)
    #[inline(always)]
    pub fn radiometry<const N: usize>(
        &self,
        camera: &Wavelengths<N>,
        doppler: f64,
        headlight: bool,
        shift: bool,
    ) -> Spectral<'a, N> {
        let factor = if shift { doppler } else { 1.0 };
        // Source wavelengths far beyond any spectrum's support are clamped to stay finite.
        let source = camera.scaled(factor.clamp(1e-30, 1e30) as f32);
        // D⁵ (or D⁴ unshifted) in f64, through ln D where a power could overflow, so that it
        // stays finite for every speed (docs/physics.md §3.5); applied to the emitters before their
        // spectra are narrowed to f32 (see `Spectral`).
        let power = if shift { 5 } else { 4 };
        let scale = if !headlight {
            1.0
        } else if (1e-50..=1e50).contains(&doppler) {
            // Within 1e±250 of one: a product of five (or four), not two transcendental calls
            // per sample, written out (`powi` with an exponent known only at run time is a
            // call to the compiler's runtime).
            let d4 = (doppler * doppler) * (doppler * doppler);
            if shift { d4 * doppler } else { d4 }
        } else {
            (power as f64 * doppler.ln()).min(700.0).exp()
        };
        Spectral::new(source, scale, headlight, self.spectra).shifting(shift)
    }
}

/// The observed spectrum of a pixel's samples, summed into bands of camera-frame wavelength
/// (for spectral images): Σ w_j L′(λ′_j) over the wavelengths in each band, an estimate of
/// ∫_band L′ dλ′ (docs/physics.md §3.7).
pub struct BandSum<'s> {
    pub bands: crate::film::SpectralBands,
    pub sum: &'s mut [f64],
}

impl BandSum<'_> {
    /// Adds one sample's packet, scaled by `k`.
    #[inline]
    pub fn add<const N: usize>(&mut self, camera: &Wavelengths<N>, l: &Sampled<N>, k: f32) {
        for j in 0..camera.len() {
            if let Some(b) = self.bands.index(camera.get(j) as f64) {
                self.sum[b] += (camera.weight(j) * l.get(j) * k) as f64;
            }
        }
    }
}

/// A camera-frame spectrum integrated to linear sRGB, kept finite.
fn camera_rgb<const N: usize>(l: &Sampled<N>, camera: &Wavelengths<N>) -> Vec3 {
    let rgb = spectrum::xyz_to_linear_srgb(spectrum::xyz(l, camera, 1.0));
    rgb.as_vec3()
        .clamp(Vec3::splat(-f32::MAX), Vec3::splat(f32::MAX))
}

/// The exact spectral shift of an RGB radiance as an emitter (upsampled like every RGB emitter
/// of the scene, docs/physics.md §3): what a shader could do with a precomputed table, and
/// what the ground truth does for an RGB-described sky. On a lit surface it is not what the
/// ground truth does (the shifted product of upsampled spectra is not the upsampling of the
/// RGB product): the residual is the colour model's own error.
pub fn spectral_shift_of_rgb(rgb: Vec3, doppler: f64, headlight: bool, n: u32, u: f32) -> Vec3 {
    let scene = SpectralScene::plain(n);
    let camera = scene.camera::<64>((u, 0.0), doppler, true);
    let radiometry = scene.radiometry(&camera, doppler, headlight, true);
    camera_rgb(&radiometry.emission(rgb), &camera)
}

impl<'a> Integrator<'a> {
    /// Radiance arriving along the camera ray, in the frame of what it hits: the world's sky,
    /// or what leaves the surface (in the surface's rest frame).
    #[inline]
    fn radiance<R: Radiometry>(&self, r: &R, seen: &Seen) -> R::C {
        match seen.hit {
            None => r.emitter(&self.world.sky.emitter(seen.dir_world.as_vec3())),
            Some(h) if self.shot.settings().shading == Shading::Path => self.path(r, seen, h),
            Some(h) => self.shade(r, seen, h),
        }
    }

    /// Radiance leaving the hit point toward the camera, in the surface's rest frame:
    /// emission, sun and point lights with shadow rays, and sky light (BSDF-sampled, and with
    /// an environment map also light-sampled, combined by multiple importance sampling) with
    /// occlusion. On a moving surface every world-frame light is seen with its direction
    /// aberrated, its flux scaled and its spectrum shifted (docs/physics.md §5.3), and shadow rays
    /// are null rays through the moving occluders too.
    fn shade<R: Radiometry>(&self, r: &R, seen: &Seen, h: &SpacetimeHit) -> R::C {
        let v = self.vertex(h, self.event, seen.dir_world, seen.spread * h.mu as f32);
        seen.aov.set((v.point.base, v.n.into()));
        let refl = Reflectances::new(r, &v.point);
        let mut radiance = emitted(r, &v.point) + self.lights(r, &v, &refl);
        let k = self.shot.settings().sky_samples;
        if k == 0 {
            return radiance;
        }
        let mut sky = R::C::ZERO;
        // The map's sample pair is drawn only where there is a map to sample (a pure function
        // of the sample, so skipping it changes nothing else).
        let light_samples_map = self.env_map(&v).is_some();
        for j in 0..k {
            let u = seen.dims.get_2d(Dimension::SkyLight as u32 + j);
            let pair =
                Dimension::SkyLight as u32 + *crate::shot::limits::SKY_SAMPLES.end() as u32 + j;
            let e = if light_samples_map {
                seen.dims.get_2d(pair)
            } else {
                (0.0, 0.0)
            };
            sky += self.sky_light(r, &v, &refl, u, e);
        }
        // Occlusion maps darken indirect light only (glTF 2.0 §3.9.3).
        radiance += sky * (v.point.occlusion / k as f32);
        radiance
    }

    /// The surface point `h` that a ray from world event `from` along world direction
    /// `dir_world` met, in its own rest frame, with its BSDF read from the material's maps.
    /// `width` is the ray cone's width there (world units), for texture filtering.
    fn vertex(&self, h: &SpacetimeHit, from: Event, dir_world: DVec3, width: f32) -> Vertex<'a> {
        let spacetime = self.spacetime();
        let moving = spacetime.piece(h.frame);
        let world = moving.map_or(&self.world.geometry, |(m, _)| &m.geometry);
        let (ray, hit) = (&h.ray, &h.hit);
        let attr = &world.attributes[hit.slot as usize];
        let material = &world.materials[attr.material as usize];
        let bary = world.accel.barycentric(hit.slot, ray);
        let (u, v) = (bary.x, bary.y);
        let w = 1.0 - u - v;
        // The hit point in its own frame, and the event in the world frame.
        let p = ray.origin + ray.direction * hit.t;
        let event = h.emission.unwrap_or_else(|| {
            Event::new(
                spacetime.emission_time(from, h.mu),
                from.x + dir_world * h.mu,
            )
        });
        let wo = -ray.direction;
        // Double-sided surfaces face both normals toward the viewer (a single-sided one is only
        // ever hit from the front).
        let n_raw = world.accel.geometric_normal(hit.slot);
        let mut n_geo = n_raw.normalize_or_zero();
        if n_geo.dot(wo) < 0.0 {
            n_geo = -n_geo;
        }
        let mut n =
            (attr.normals[0] * w + attr.normals[1] * u + attr.normals[2] * v).normalize_or(n_geo);
        if n.dot(n_geo) < 0.0 {
            n = -n;
        }
        let uv = world.uv_at(hit.slot, bary);
        // The footprint only where a texture reads it (a logarithm per hit otherwise).
        let lod = if material.textured() {
            texture_lod(attr, n_raw, width, n_geo.dot(wo))
        } else {
            f32::NEG_INFINITY
        };
        let point = material.at(uv, lod, &world.textures, h.time);
        if let (Some(ts), Some(extras)) = (point.normal_ts, world.extras.get(hit.slot as usize)) {
            let t = extras.tangents;
            n = normal_mapped(n, t[0] * w + t[1] * u + t[2] * v, ts, n_geo);
        }
        Vertex {
            frame: h.frame,
            moving,
            event,
            p_off: offset_origin(p, n_geo),
            p_world: match moving {
                None => p,
                Some(_) => event.x.as_vec3a(),
            },
            wo,
            n,
            n_geo,
            bsdf: Bsdf {
                normal: n,
                base: point.base,
                metallic: point.metallic,
                roughness: point.roughness,
                f0: point.f0,
                weight: point.specular_weight,
            },
            point,
        }
    }

    /// Whether anything blocks the light arriving at `v` along its local direction `wi`
    /// (world direction `wi_world`, frequency ratio `ratio` = ν_surface/ν_world) within world
    /// distance `tmax` — rest-frame distances are `tmax`·ratio.
    fn blocked(&self, v: &Vertex, wi: Vec3A, wi_world: Vec3A, ratio: f64, tmax: f32) -> bool {
        let own = match v.frame {
            Frame::Static => None,
            Frame::Moving { mover, .. } => Some(Own {
                mover,
                ray: Ray::new(v.p_off, wi, 0.0, (tmax as f64 * ratio) as f32),
            }),
        };
        let static_origin = if own.is_some() { v.p_world } else { v.p_off };
        self.spacetime().occluded(
            v.event,
            wi_world.as_dvec3(),
            tmax as f64,
            Ray::new(static_origin, wi_world, 0.0, tmax),
            own,
        )
    }

    /// Light reflected toward `v.wo` from the sun and point lights, with shadow rays; on a
    /// moving surface each light's direction is aberrated, its flux scaled and its spectrum
    /// shifted (docs/physics.md §5.3).
    fn lights<R: Radiometry>(&self, r: &R, v: &Vertex, refl: &Reflectances<R::C>) -> R::C {
        let mut radiance = R::C::ZERO;
        for light in &self.world.lights {
            let Some(inc) = light.incidence(v.p_world.into()) else {
                continue;
            };
            let wi_world = Vec3A::from(inc.to_light);
            let (wi, ratio) = v.to_local(wi_world);
            let cos = v.n.dot(wi);
            if cos <= 0.0 || v.n_geo.dot(wi) <= 0.0 {
                continue;
            }
            let tmax = if inc.distance.is_finite() {
                inc.distance * (1.0 - 1e-4)
            } else {
                f32::INFINITY
            };
            if !self.blocked(v, wi, wi_world, ratio, tmax) {
                let e = match v.moving {
                    None => r.emitter(&inc.emitter),
                    Some(_) => {
                        let (rl, factor) = r.incoming(ratio, Incoming::Flux);
                        rl.emitter(&inc.emitter) * factor
                    }
                };
                radiance += refl.eval(v.bsdf.eval(v.wo, wi)) * e * (inc.attenuation * cos);
            }
        }
        radiance
    }

    /// One sample of sky light reflected toward `v.wo`: a BSDF-sampled direction (from `u`)
    /// and, for a static surface under an environment map, a map-sampled one (from `e`),
    /// weighted by the balance heuristic.
    fn sky_light<R: Radiometry>(
        &self,
        r: &R,
        v: &Vertex,
        refl: &Reflectances<R::C>,
        u: (f32, f32),
        e: (f32, f32),
    ) -> R::C {
        let mut sky = R::C::ZERO;
        let env = self.env_map(v);
        // The first coordinate picks the lobe and, rescaled, the direction within it.
        let p = v.bsdf.specular_probability(v.wo);
        let (lobe, rest) = split_unit(u.0, p);
        if let Some(s) = v.bsdf.sample_eval(v.wo, p, lobe, Vec2::new(rest, u.1))
            && v.n_geo.dot(s.wi) > 0.0
        {
            let (wi, pdf) = (s.wi, s.pdf);
            let mis = env.map_or(1.0, |(m, rot)| balance(pdf, m.pdf(wi.into(), rot)));
            let weight = mis * v.n.dot(wi) / pdf;
            if weight > 0.0 && weight.is_finite() {
                sky += refl.eval(s.f) * self.sky_along(r, v, wi) * weight;
            }
        }
        if let Some(nee) = self.env_sample(r, v, refl, e) {
            sky += nee;
        }
        sky
    }

    /// The environment map a vertex light-samples: the sky's map, for static surfaces (a
    /// moving surface sees the map aberrated; BSDF sampling alone stays unbiased there).
    fn env_map(&self, v: &Vertex) -> Option<(&'a crate::world::sky::EnvMap, f32)> {
        match (&self.world.sky, v.moving) {
            (Sky::Map { map, rotation, .. }, None) => Some((map, *rotation)),
            _ => None,
        }
    }

    /// Next-event estimation of the environment map at `v` from the uniform pair `e`, weighted
    /// against BSDF sampling by the balance heuristic; `None` without a map.
    fn env_sample<R: Radiometry>(
        &self,
        r: &R,
        v: &Vertex,
        refl: &Reflectances<R::C>,
        e: (f32, f32),
    ) -> Option<R::C> {
        let (m, rot) = self.env_map(v)?;
        let (wi, pdf) = m.sample(Vec2::new(e.0, e.1), rot);
        let wi = Vec3A::from(wi);
        let cos = v.n.dot(wi);
        if !(pdf > 0.0 && cos > 0.0 && v.n_geo.dot(wi) > 0.0) {
            return Some(R::C::ZERO);
        }
        let weight = balance(pdf, v.bsdf.pdf(v.wo, wi)) * cos / pdf;
        Some(refl.eval(v.bsdf.eval(v.wo, wi)) * self.sky_along(r, v, wi) * weight)
    }

    /// Sky radiance arriving at `v` along its local direction `wi`, zero if blocked: for a
    /// moving surface from the world direction it comes from, with its frame change.
    #[inline]
    fn sky_along<R: Radiometry>(&self, r: &R, v: &Vertex, wi: Vec3A) -> R::C {
        let (wi_world, ratio) = v.to_world(wi);
        if self.blocked(v, wi, wi_world, ratio, f32::INFINITY) {
            return R::C::ZERO;
        }
        match v.moving {
            None => r.emitter(&self.world.sky.emitter(wi.into())),
            Some(_) => {
                let (rl, factor) = r.incoming(ratio, Incoming::Radiance);
                rl.emitter(&self.world.sky.emitter(wi_world.into())) * factor
            }
        }
    }
}

/// A surface point met by a ray, in its own rest frame, ready for shading.
pub(super) struct Vertex<'a> {
    frame: Frame,
    moving: Option<(&'a crate::spacetime::Mover, &'a crate::spacetime::Piece)>,
    /// Where and when the light left (or scattered at) the point, in the world frame.
    event: Event,
    /// The point in its own frame, nudged off the surface for rays leaving it.
    p_off: Vec3A,
    /// The point in the world frame.
    p_world: Vec3A,
    /// Toward the previous vertex (the camera, first), in the point's frame.
    wo: Vec3A,
    /// Shading normal (after normal mapping) and geometric normal, both facing `wo`.
    n: Vec3A,
    n_geo: Vec3A,
    bsdf: Bsdf,
    point: SurfacePoint,
}

impl Vertex<'_> {
    /// A world-frame direction in this point's frame, with the frequency ratio ν_surface/
    /// ν_world of light arriving from it (docs/physics.md §5.3).
    #[inline]
    fn to_local(&self, wi_world: Vec3A) -> (Vec3A, f64) {
        match self.moving {
            None => (wi_world, 1.0),
            Some((_, piece)) => {
                let world = WorldDir::new_unchecked(wi_world.as_dvec3().normalize());
                let (d, ratio) = piece.boost.world_to_observer(world);
                (d.get().as_vec3a(), ratio)
            }
        }
    }

    /// A direction in this point's frame in the world frame, with ν_surface/ν_world.
    #[inline]
    fn to_world(&self, wi: Vec3A) -> (Vec3A, f64) {
        match self.moving {
            None => (wi, 1.0),
            Some((_, piece)) => {
                let local = ObserverDir::new_unchecked(wi.as_dvec3().normalize());
                let (world_dir, ratio) = piece.boost.observer_to_world(local);
                (world_dir.get().as_vec3a(), ratio)
            }
        }
    }
}

/// What a surface point emits: its given spectrum, or its RGB emission.
#[inline]
pub(super) fn emitted<R: Radiometry>(r: &R, p: &SurfacePoint) -> R::C {
    match p.spectra.emission {
        Some(id) => r.spectrum(id, p.emission),
        None => r.emission(p.emission),
    }
}

/// A shading point's two reflectance colours in the render's colour type, so that the BSDF's
/// [`Lobes`] become a colour with two multiplies: base·w_base + F0·w_tint + w_grey.
pub(super) struct Reflectances<C> {
    base: C,
    tint: C,
}

impl<C: Colour> Reflectances<C> {
    fn new<R: Radiometry<C = C>>(r: &R, p: &SurfacePoint) -> Self {
        let tint = if p.f0.x == p.f0.y && p.f0.y == p.f0.z {
            r.grey(p.f0.x)
        } else {
            r.reflectance(p.f0)
        };
        Reflectances {
            base: match p.spectra.albedo {
                Some(id) => r.reflectance_spectrum(id, p.base),
                None if p.base_is_texel => r.texel_reflectance(p.base),
                None => r.reflectance(p.base),
            },
            tint,
        }
    }

    #[inline]
    fn eval(&self, l: Lobes) -> C {
        C::weighted_sum(&self.base, l.base, &self.tint, l.tint, l.grey)
    }
}

/// Splits a uniform number into a choice (< `p` or not, returned as a number below or above
/// `p`) and a fresh uniform number in [0, 1) — so one stratified coordinate serves both.
#[inline]
fn split_unit(u: f32, p: f32) -> (f32, f32) {
    if u < p {
        (u, (u / p).min(1.0 - f32::EPSILON))
    } else {
        (u, ((u - p) / (1.0 - p)).min(1.0 - f32::EPSILON))
    }
}

/// The texture footprint at a hit, as log2 of its width in texture-coordinate units: the ray
/// cone's width `width` there (world units), widened by 1/√cos on a slanted surface, over the
/// triangle's world-to-UV scale (Akenine-Möller et al. 2021, "Improved Shader and Texture
/// Level of Detail Using Ray Cones", JCGT 10(1)). `n_raw` is the unnormalised geometric
/// normal (twice the triangle's area).
#[inline]
fn texture_lod(attr: &TriangleAttributes, n_raw: Vec3A, width: f32, cos: f32) -> f32 {
    let [a, b, c] = attr.uvs;
    let uv_area2 = (b - a).perp_dot(c - a).abs();
    let world_area2 = n_raw.length();
    if !(width > 0.0 && uv_area2 > 0.0 && world_area2 > 0.0) {
        return f32::NEG_INFINITY;
    }
    // log2(width) − ½ log2|cos| + ½ log2(uv/world area) as one logarithm, in f64 so that the
    // product neither overflows nor underflows.
    let (w, cos) = (width as f64, cos.abs().max(1e-3) as f64);
    (0.5 * (w * w * (uv_area2 as f64 / world_area2 as f64) / cos).log2()) as f32
}

/// The normal-mapped shading normal: the tangent-space normal `ts` (x along the tangent, y
/// along the bitangent B = w · N × T, z along N; glTF 2.0 §3.9.3) in the frame of the
/// interpolated normal `n` and `tangent` (xyz, handedness w), kept on the viewer's side of the
/// geometric normal `n_geo`. A triangle without tangents keeps `n`.
#[inline]
fn normal_mapped(n: Vec3A, tangent: glam::Vec4, ts: Vec3, n_geo: Vec3A) -> Vec3A {
    let t = Vec3A::from(tangent.truncate());
    // Gram–Schmidt: interpolation leaves the tangent slightly off the normal's plane.
    let t = (t - n * n.dot(t)).normalize_or_zero();
    if t == Vec3A::ZERO {
        return n;
    }
    let b = n.cross(t) * tangent.w.signum();
    let mapped = (t * ts.x + b * ts.y + n * ts.z).normalize_or(n);
    if mapped.dot(n_geo) <= 0.0 { n } else { mapped }
}

/// One camera sample's ray and what it hit, for shading; shading leaves the surface's albedo
/// and normal in `aov` for the film.
struct Seen<'s> {
    dir_world: DVec3,
    /// The world-frame angle the pixel spans along the ray: D × its angle in the observer's
    /// frame (the aberration's local scale is 1/D, docs/physics.md §1.2), for texture filtering.
    spread: f32,
    /// Borrowed: a hit is 160 bytes, whose copy was 1 % of a moving frame's instructions.
    hit: Option<&'s SpacetimeHit>,
    /// The sample's shading dimensions.
    dims: SampleDims<'s>,
    aov: std::cell::Cell<(Vec3, Vec3)>,
}

#[cfg(test)]
mod packet_tests {
    use super::*;
    use crate::render::radiometry::Radiometry;

    /// A sample's colour does not depend on the packet's slots: 12 wavelengths and a line in a
    /// 16-slot packet give the 64-slot packet's numbers bit for bit (emission, reflectance,
    /// blackbody, the shift to a moving surface, and the XYZ integral).
    #[test]
    fn the_packet_size_changes_no_number() {
        let line = Line {
            center_nm: 589.0,
            fwhm_nm: 1.0,
            power: 3.0,
        };
        let scene = SpectralScene {
            wavelengths: 12,
            lines: &[line],
            spectra: &[],
        };
        let b = crate::spectrum::blackbody::Blackbody::with_luminance(4000.0, 2.0);
        let rgb = Vec3::new(0.8, 0.3, 0.1);
        for (u, d) in [((0.3, 0.7), 1.4), ((0.9, 0.1), 0.6)] {
            let c16 = scene.camera::<16>(u, d, true);
            let r16 = scene.radiometry(&c16, d, true, true);
            let c64 = scene.camera::<64>(u, d, true);
            let r64 = scene.radiometry(&c64, d, true, true);
            assert_eq!(c16.as_slice(), c64.as_slice());
            let (m16, k16) = r16.incoming(1.2, crate::render::radiometry::Incoming::Radiance);
            let (m64, k64) = r64.incoming(1.2, crate::render::radiometry::Incoming::Radiance);
            assert_eq!(k16, k64);
            let l16 = r16.emission(rgb) * r16.reflectance(rgb)
                + r16.blackbody(&b, rgb)
                + m16.emission(rgb);
            let l64 = r64.emission(rgb) * r64.reflectance(rgb)
                + r64.blackbody(&b, rgb)
                + m64.emission(rgb);
            for j in 0..c16.len() {
                assert_eq!(l16.get(j).to_bits(), l64.get(j).to_bits(), "slot {j}");
            }
            assert_eq!(camera_rgb(&l16, &c16), camera_rgb(&l64, &c64));
        }
    }
}
