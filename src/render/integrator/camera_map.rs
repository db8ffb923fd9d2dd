//! The camera map and the trace: an observer-frame direction becomes a world-frame one (the
//! exact inverse aberration, docs/physics.md §1.3, in f64), traced through the static BVH or,
//! with moving objects, on the past light cone.

use super::Integrator;
use crate::relativity::{Boost, ObserverDir};
use crate::spacetime::{Spacetime, SpacetimeHit};
use glam::DVec3;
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

impl<'a> Integrator<'a> {
    /// The spacetime view of the scene's geometry (static world and moving objects).
    pub(super) fn spacetime(&self) -> Spacetime<'a> {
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
    pub(super) fn trace_static(&self, dir_world: DVec3) -> Option<SpacetimeHit> {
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
}
