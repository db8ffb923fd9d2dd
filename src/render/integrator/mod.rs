//! What one camera sample sees, in the order it happens, one concept per file:
//!
//! 1. [`camera_map`]: the observer-frame direction to the world frame (the exact inverse
//!    aberration, in f64) and the trace along it (static BVH, or spacetime with moving
//!    objects); or an emulated technique's own geometry ([`TechniqueGeometry`]);
//! 2. [`shade`]: what leaves the surface hit (or the sky), in the surface's frame: direct
//!    light, the sky, the vertex the BSDF is evaluated at ([`path`]: path tracing);
//! 3. [`transfer`]: how that radiance reaches the camera (unchanged, × D⁴, the thesis's
//!    D²/γ, or spectral), decided once per render; [`spectral`]: the spectral path's packets;
//! 4. [`record`]: the sample added to the film's layers.
//!
//! For a static scene the world-frame light field is static, so tracing the aberrated world
//! direction from the observer's position is exact (docs/physics.md §5.4): light-travel time is
//! already built into "what the ray hits first". Shading computes world-frame radiance, in RGB
//! or, when the scene asks for the Doppler shift, as a spectrum at the source wavelengths
//! λ = D·λ′ ([`Radiometry`](crate::render::radiometry::Radiometry)); the frame change of radiance is applied once, at the camera.

mod camera_map;
mod path;
mod record;
mod shade;
mod spectral;
mod transfer;

pub use camera_map::CameraMap;
pub use spectral::{BandSum, SpectralScene, spectral_shift_of_rgb};
pub use transfer::{Transfer, three_line_rgb};

use super::radiometry::Rgb;
use super::sampler::PixelSampler;
use crate::film::PixelSum;
use crate::relativity::{Boost, Event, ObserverDir};
use crate::shot::{HeadlightModel, Shot};
use crate::spacetime::{Mover, SpacetimeHit, Tlas};
use crate::spectrum::Line;
use crate::world::World;
use glam::{DVec3, Vec3A};
use shade::Seen;

/// The one hook through which an emulated technique replaces the exact trace (implemented in
/// `techniques/`: the vertex morph's morphed triangles, seen with an unaberrated pinhole
/// camera; or those of the moving objects alone over the exact static scene).
pub trait TechniqueGeometry: Sync {
    /// The hit that camera direction `dir_obs` (observer frame; `dir_world` its exact world
    /// direction) sees, on the world's original surfaces; `exact_static` traces the world's
    /// static scene exactly along a world direction, for a technique that keeps it.
    fn trace(
        &self,
        dir_obs: DVec3,
        dir_world: DVec3,
        movers: &[Mover],
        exact_static: &dyn Fn(DVec3) -> Option<SpacetimeHit>,
    ) -> Option<SpacetimeHit>;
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
    /// An emulated technique's geometry, traced instead of the exact trace.
    technique: Option<&'a dyn TechniqueGeometry>,
    /// The angle one pixel spans at the image centre (radians), for texture filtering.
    pixel_angle: f64,
    /// The thesis's eq. 2.6 (D²/γ) applied after a colour shift (an emulated combination).
    eq_2_6_after_shift: bool,
    /// The scene's emission lines, each given a wavelength of every spectral packet.
    lines: Vec<Line>,
}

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
        let transfer = Transfer::decide(world, shot, shifted);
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
            technique: None,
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

    /// An integrator that sees what `technique`'s geometry shows instead of the exact trace,
    /// shading the original surfaces; the sky is still looked up along the exact aberrated
    /// direction.
    pub fn with_technique_geometry(
        world: &'a World,
        shot: &'a Shot,
        technique: &'a dyn TechniqueGeometry,
    ) -> Self {
        Integrator {
            technique: Some(technique),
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
        let hit = match self.technique {
            None => self.trace(dir_world),
            Some(t) => t.trace(dir_obs.get(), dir_world, self.movers, &|d| {
                self.trace_static(d)
            }),
        };
        self.record((dir_world, doppler_camera), hit, sampler, s, sum, bands);
    }
}
