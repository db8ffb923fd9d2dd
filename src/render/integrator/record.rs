//! A camera sample recorded: its radiance through the transfer, and every layer of the
//! film's pixel sum (`film::LAYERS`).

use super::{BandSum, Integrator, Seen};
use crate::film::{NO_OBJECT, PixelSum};
use crate::render::sampler::{PixelSampler, SampleDims};
use crate::shot::Shading;
use crate::spacetime::{Frame, SpacetimeHit};
use glam::{DVec3, Vec3};

impl<'a> Integrator<'a> {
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
            let c = self.transferred(&seen, doppler, (sampler, s), bands);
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
}
