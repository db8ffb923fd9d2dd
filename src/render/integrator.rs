//! What one camera sample sees: the relativistic camera map, the trace, direct lighting, and
//! the transform of radiance to the camera.
//!
//! For a static scene the world-frame light field is static, so tracing the aberrated world
//! direction from the observer's position is exact (physics.md §5.4): light-travel time is
//! already built into "what the ray hits first". Shading computes world-frame radiance, in RGB
//! or, when the scene asks for the Doppler shift, as a spectrum at the source wavelengths
//! λ = D·λ′ ([`Radiometry`]); the frame change of radiance is applied once, at the camera.

use super::brdf::Surface;
use super::film::{NO_OBJECT, PixelSum};
use super::radiometry::{Colour, Incoming, Radiometry, Rgb, Spectral};
use super::sampler::{Dimension, PixelSampler};
use crate::relativity::{Boost, Event, ObserverDir, WorldDir, radiance};
use crate::scene::{DopplerModel, HeadlightModel, Scene, Shading};
use crate::spacetime::{Frame, Own, Spacetime, SpacetimeHit, Tlas, offset_origin};
use crate::spectrum::{self, Wavelengths};
use crate::techniques::vertex_morph::MorphedWorld;
use glam::{DVec3, Vec3, Vec3A};
use obvhs::ray::Ray;
use std::f32::consts::TAU;

/// How an observer-frame viewing direction becomes a world-frame one. Decided once per render,
/// so a scene without aberration (or an observer at rest) runs the classical camera exactly.
#[derive(Clone, Copy, Debug)]
pub enum CameraMap {
    /// d_world = d_obs: the classical camera (observer at rest, or aberration switched off).
    Classical,
    /// d_world from the exact inverse aberration (physics.md §1.3, observer → world).
    Aberrated(Boost),
    /// The same formula in f32 (an emulation, for measuring what f64 buys: `terrell study`).
    AberratedF32(Boost),
}

/// How radiance reaches the camera, decided once per render from the scene's effects.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transfer {
    /// World-frame RGB radiance as it is (no headlight, no Doppler, or observer at rest).
    Unchanged,
    /// RGB × D⁴: the bolometric searchlight on an unshifted spectrum (physics.md §2).
    Bolometric,
    /// RGB × D²/γ: the thesis's eq. 2.6, kept only to emulate it (physics.md §1.5: wrong).
    ThesisEq26,
    /// The spectral path with `wavelengths` per sample: L′(λ′) = D⁵ L(Dλ′) with the headlight,
    /// or L(Dλ′) — the colour shift alone — without it (physics.md §2, §3.1).
    Spectral { wavelengths: u32, headlight: bool },
    /// The three-line RGB shortcut (emulation): RGB × the matrix of [`three_line_rgb`], × D⁴
    /// with the headlight.
    ThreeLine { headlight: bool },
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

/// Everything the per-sample code needs, derived once from the scene.
pub struct Integrator<'a> {
    scene: &'a Scene,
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
    morph: Option<&'a MorphedWorld>,
}

impl<'a> Integrator<'a> {
    pub fn new(scene: &'a Scene) -> Self {
        let moving = (!scene.observer.is_identity()).then_some(scene.observer);
        // Light can change frequency on its way to the camera if the camera or any object moves.
        let shifted = moving.is_some() || !scene.movers.is_empty();
        let map = match moving {
            Some(b) if scene.effects.aberration && scene.settings.camera_f32 => {
                CameraMap::AberratedF32(b)
            }
            Some(b) if scene.effects.aberration => CameraMap::Aberrated(b),
            _ => CameraMap::Classical,
        };
        let e = &scene.effects;
        let transfer = match (shifted, e.doppler, e.headlight, e.headlight_model) {
            (false, ..) => Transfer::Unchanged,
            (true, true, headlight, _) if e.doppler_model == DopplerModel::ThreeLineRgb => {
                Transfer::ThreeLine { headlight }
            }
            (true, true, headlight, _) => Transfer::Spectral {
                wavelengths: scene.settings.wavelengths,
                headlight,
            },
            (true, false, true, HeadlightModel::Radiance) => Transfer::Bolometric,
            (true, false, true, HeadlightModel::ThesisEq26) => Transfer::ThesisEq26,
            (true, false, false, _) => Transfer::Unchanged,
        };
        Integrator {
            scene,
            map,
            moving,
            transfer,
            rgb: Rgb {
                headlight: matches!(
                    transfer,
                    Transfer::Bolometric | Transfer::ThreeLine { headlight: true }
                ),
            },
            origin: scene.camera.position.as_vec3a(),
            event: Event::new(scene.camera_time, scene.camera.position),
            tlas: Tlas::build(
                &scene.movers,
                Event::new(scene.camera_time, scene.camera.position),
                scene.effects.light_travel_time,
                !scene.show_traveller_model,
            ),
            object_base: scene
                .movers
                .iter()
                .scan(scene.world.objects.len() as u32, |next, m| {
                    let base = *next;
                    *next += m.world.objects.len() as u32;
                    Some(base)
                })
                .collect(),
            morph: None,
        }
    }

    /// An integrator that sees `morph`'s morphed geometry with an unaberrated pinhole camera
    /// (the vertex-morph technique), shading the original surfaces; the sky is still looked up
    /// along the exact aberrated direction.
    pub fn with_morph(scene: &'a Scene, morph: &'a MorphedWorld) -> Self {
        Integrator {
            morph: Some(morph),
            ..Integrator::new(scene)
        }
    }

    /// The scene this integrator renders.
    pub fn scene(&self) -> &'a Scene {
        self.scene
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
            world: &self.scene.world,
            movers: &self.scene.movers,
            light_travel_time: self.scene.effects.light_travel_time,
            hide_models: !self.scene.show_traveller_model,
        }
    }

    /// What the camera sees along world direction `dir_world`: the hit with the latest
    /// emission time, in its own frame. Without moving objects this is the static BVH alone.
    #[inline]
    pub fn trace(&self, dir_world: DVec3) -> Option<SpacetimeHit> {
        if self.scene.movers.is_empty() {
            let ray = Ray::new(self.origin, dir_world.as_vec3a(), 0.0, f32::INFINITY);
            return self
                .scene
                .world
                .accel
                .closest_hit(ray)
                .map(|hit| SpacetimeHit {
                    frame: Frame::Static,
                    hit,
                    ray,
                    mu: hit.t as f64,
                    doppler: 1.0,
                    time: self.spacetime().emission_time(self.event, hit.t as f64),
                    emission: None,
                });
        }
        self.spacetime()
            .closest(self.tlas.as_ref(), self.event, dir_world)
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
        // Observer frame → world frame (f64), and the Doppler factor of the light received.
        let (dir_world, doppler_camera) = self.to_world(dir_obs);
        let hit = match self.morph {
            None => self.trace(dir_world),
            Some(m) => m.trace(dir_obs.get(), &self.scene.movers),
        };
        self.record(dir_world, doppler_camera, hit, sampler, s, sum);
    }

    /// Shades what camera sample `s` saw — `hit` along world direction `dir_world`, with the
    /// camera's Doppler factor `doppler_camera` — and adds it to `sum`.
    pub fn record(
        &self,
        dir_world: DVec3,
        doppler_camera: f64,
        hit: Option<SpacetimeHit>,
        sampler: &PixelSampler,
        s: u32,
        sum: &mut PixelSum,
    ) {
        // ν_camera/ν_emitter: the camera's factor over the moving emitter's (physics.md §5.1).
        let doppler = match hit {
            Some(h) if h.frame != Frame::Static => doppler_camera / h.doppler,
            _ => doppler_camera,
        };
        let seen = Seen {
            dir_world,
            hit,
            sampler,
            s,
            aov: std::cell::Cell::new((Vec3::ZERO, Vec3::ZERO)),
        };
        if self.scene.settings.shading == Shading::Direct {
            sum.color += match self.transfer {
                Transfer::Unchanged => self.radiance(&self.rgb, &seen),
                Transfer::Bolometric => {
                    self.radiance(&self.rgb, &seen) * radiance::bolometric_factor(doppler) as f32
                }
                Transfer::ThesisEq26 => {
                    let factor = doppler * doppler / self.scene.observer.gamma();
                    self.radiance(&self.rgb, &seen) * factor as f32
                }
                Transfer::Spectral {
                    wavelengths,
                    headlight,
                } => self.spectral(wavelengths, headlight, doppler, &seen),
                Transfer::ThreeLine { headlight } => {
                    let rgb = three_line_rgb(self.radiance(&self.rgb, &seen), doppler);
                    let factor = if headlight {
                        radiance::bolometric_factor(doppler)
                    } else {
                        1.0
                    };
                    (rgb * factor as f32).clamp(Vec3::splat(-f32::MAX), Vec3::splat(f32::MAX))
                }
            };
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
            Frame::Static => self.scene.world.attributes[h.hit.slot as usize].object,
            Frame::Moving { mover, .. } => {
                let m = &self.scene.movers[mover as usize];
                self.object_base[mover as usize] + m.world.attributes[h.hit.slot as usize].object
            }
        }
    }

    /// The camera-frame spectrum of one sample, integrated to linear sRGB: a packet of
    /// camera-frame wavelengths λ′, source radiance at λ = D·λ′, times D⁵ (physics.md §3.1).
    fn spectral(&self, n: u32, headlight: bool, doppler: f64, seen: &Seen) -> Vec3 {
        let (u, _) = seen.sampler.get_2d(seen.s, Dimension::Wavelengths as u32);
        let camera = Wavelengths::uniform(n as usize, u);
        // Source wavelengths far beyond any spectrum's support are clamped to stay finite.
        let source = camera.scaled(doppler.clamp(1e-30, 1e30) as f32);
        // D⁵ in f64 through ln D, so that it stays finite for every speed (physics.md §3.5);
        // applied to the emitters before their spectra are narrowed to f32 (see `Spectral`).
        let d5 = if headlight {
            (5.0 * doppler.ln()).min(700.0).exp()
        } else {
            1.0
        };
        let l = self.radiance(&Spectral::new(source, d5, headlight), seen);
        let rgb = spectrum::xyz_to_linear_srgb(spectrum::xyz(&l, &camera, 1.0));
        rgb.as_vec3()
            .clamp(Vec3::splat(-f32::MAX), Vec3::splat(f32::MAX))
    }

    /// Radiance arriving along the camera ray, in the frame of what it hits: the world's sky,
    /// or what leaves the surface (in the surface's rest frame).
    #[inline]
    fn radiance<R: Radiometry>(&self, r: &R, seen: &Seen) -> R::C {
        match &seen.hit {
            None => r.emitter(&self.scene.sky.emitter(seen.dir_world.as_vec3())),
            Some(h) => self.shade(r, seen, h),
        }
    }

    /// Radiance leaving the hit point toward the camera, in the surface's rest frame:
    /// emission, sun and point lights with shadow rays, and sky light from cosine-weighted
    /// directions with occlusion. On a moving surface every world-frame light is seen with
    /// its direction aberrated, its flux scaled and its spectrum shifted (physics.md §5.3),
    /// and shadow rays are null rays through the moving occluders too.
    fn shade<R: Radiometry>(&self, r: &R, seen: &Seen, h: &SpacetimeHit) -> R::C {
        let spacetime = self.spacetime();
        let moving = spacetime.piece(h.frame);
        let world = moving.map_or(&self.scene.world, |(m, _)| &m.world);
        let (ray, hit) = (&h.ray, &h.hit);
        let attr = &world.attributes[hit.slot as usize];
        let material = &world.materials[attr.material as usize];
        let dir = ray.direction;
        let bary = world.accel.barycentric(hit.slot, ray);
        let (u, v) = (bary.x, bary.y);
        let w = 1.0 - u - v;
        // The hit point in its own frame, and the emission event in the world frame.
        let p = ray.origin + dir * hit.t;
        let event = h.emission.unwrap_or_else(|| {
            Event::new(
                spacetime.emission_time(self.event, h.mu),
                self.event.x + seen.dir_world * h.mu,
            )
        });
        let p_world = match moving {
            None => p,
            Some(_) => event.x.as_vec3a(),
        };
        let wo = -dir;
        // Surfaces are double-sided: face both normals toward the viewer.
        let mut n_geo = world.accel.geometric_normal(hit.slot).normalize_or_zero();
        if n_geo.dot(wo) < 0.0 {
            n_geo = -n_geo;
        }
        let mut n =
            (attr.normals[0] * w + attr.normals[1] * u + attr.normals[2] * v).normalize_or(n_geo);
        if n.dot(n_geo) < 0.0 {
            n = -n;
        }
        let uv = attr.uvs[0] * w + attr.uvs[1] * u + attr.uvs[2] * v;
        let surface = Surface {
            normal: n.into(),
            albedo: material.albedo_at(uv, &world.textures, h.time),
            roughness: material.roughness,
            specular: material.specular,
        };
        seen.aov.set((surface.albedo, n.into()));
        let albedo = r.reflectance(surface.albedo);
        let p_off = offset_origin(p, n_geo);
        // A world-frame direction toward a light, in this surface's frame, with the frequency
        // ratio ν_surface/ν_world of the light arriving from it (physics.md §5.3).
        let to_local = |wi_world: Vec3A| match moving {
            None => (wi_world, 1.0),
            Some((_, piece)) => {
                let (d, ratio) = piece
                    .boost
                    .world_to_observer(WorldDir::new_unchecked(wi_world.as_dvec3().normalize()));
                (d.get().as_vec3a(), ratio)
            }
        };
        // Shadow test along local direction `wi` (world `wi_world`) within world distance
        // `tmax` (world frame) — rest-frame distances are `tmax`·ratio.
        let blocked = |wi: Vec3A, wi_world: Vec3A, ratio: f64, tmax: f32| {
            let own = match h.frame {
                Frame::Static => None,
                Frame::Moving { mover, .. } => Some(Own {
                    mover,
                    ray: Ray::new(p_off, wi, 0.0, (tmax as f64 * ratio) as f32),
                }),
            };
            let static_origin = if own.is_some() { p_world } else { p_off };
            spacetime.occluded(
                event,
                wi_world.as_dvec3(),
                tmax as f64,
                Ray::new(static_origin, wi_world, 0.0, tmax),
                own,
            )
        };

        let mut radiance = r.emission(material.emission_at(uv, &world.textures));
        for light in &self.scene.lights {
            let Some(inc) = light.incidence(p_world.into()) else {
                continue;
            };
            let wi_world = Vec3A::from(inc.to_light);
            let (wi, ratio) = to_local(wi_world);
            let cos = n.dot(wi);
            if cos <= 0.0 || n_geo.dot(wi) <= 0.0 {
                continue;
            }
            let tmax = if inc.distance.is_finite() {
                inc.distance * (1.0 - 1e-4)
            } else {
                f32::INFINITY
            };
            if !blocked(wi, wi_world, ratio, tmax) {
                let (diffuse, specular) = surface.lobes(wo.into(), wi.into());
                let f = albedo * diffuse + r.grey(specular);
                let e = match moving {
                    None => r.emitter(&inc.emitter),
                    Some(_) => {
                        let (rl, factor) = r.incoming(ratio, Incoming::Flux);
                        rl.emitter(&inc.emitter) * factor
                    }
                };
                radiance += f * e * (inc.attenuation * cos);
            }
        }

        let k = self.scene.settings.sky_samples;
        if k > 0 {
            // Cosine-weighted sampling makes the Lambert estimator albedo·L_sky (pdf = cos/π).
            let (t, b) = orthonormal_basis(n);
            let mut sky = R::C::ZERO;
            for j in 0..k {
                let (u1, u2) = seen.sampler.get_2d(seen.s, Dimension::SkyLight as u32 + j);
                let r1 = u1.sqrt();
                let phi = TAU * u2;
                let wi =
                    t * (r1 * phi.cos()) + b * (r1 * phi.sin()) + n * (1.0 - u1).max(0.0).sqrt();
                if n_geo.dot(wi) <= 0.0 {
                    continue;
                }
                match moving {
                    None => {
                        if !blocked(wi, wi, 1.0, f32::INFINITY) {
                            sky += r.emitter(&self.scene.sky.emitter(wi.into()));
                        }
                    }
                    Some((_, piece)) => {
                        // The sky direction in the world, and ν_surface/ν_world for its light.
                        let local = ObserverDir::new_unchecked(wi.as_dvec3().normalize());
                        let (world_dir, ratio) = piece.boost.observer_to_world(local);
                        let wi_world = world_dir.get().as_vec3a();
                        if !blocked(wi, wi_world, ratio, f32::INFINITY) {
                            let (rl, factor) = r.incoming(ratio, Incoming::Radiance);
                            sky += rl.emitter(&self.scene.sky.emitter(wi_world.into())) * factor;
                        }
                    }
                }
            }
            radiance += albedo * sky * (1.0 / k as f32);
        }
        radiance
    }
}

/// One camera sample's ray and what it hit, for shading; shading leaves the surface's albedo
/// and normal in `aov` for the film.
struct Seen<'s> {
    dir_world: DVec3,
    hit: Option<SpacetimeHit>,
    sampler: &'s PixelSampler,
    s: u32,
    aov: std::cell::Cell<(Vec3, Vec3)>,
}

/// Two unit tangents completing `n` to an orthonormal basis (Duff et al. 2017, "Building an
/// Orthonormal Basis, Revisited", JCGT 6(1)).
fn orthonormal_basis(n: Vec3A) -> (Vec3A, Vec3A) {
    let sign = 1f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3A::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3A::new(b, sign + n.y * n.y * a, -n.y),
    )
}
