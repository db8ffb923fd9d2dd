//! Surface materials and their textures (world-frame reflectance, linear RGB).
//!
//! A material is a base colour (constant, a procedural pattern, or a texture times a factor)
//! plus the two numbers of the specular lobe. glTF's full material model is a later issue.

use glam::{Vec2, Vec3};

/// How the base colour varies over a surface.
#[derive(Clone, Debug, PartialEq)]
pub enum Albedo {
    Constant(Vec3),
    /// Squares of `size` in texture units, alternating `a` and `b`.
    Checker {
        size: f32,
        a: Vec3,
        b: Vec3,
    },
    /// Lines of `line_width` (colour `b`) every `size` texture units on `a`.
    Grid {
        size: f32,
        line_width: f32,
        a: Vec3,
        b: Vec3,
    },
    /// `factor` × an image texture.
    Texture {
        factor: Vec3,
        texture: u32,
    },
    /// A clock face on the unit disc of texture coordinates (centre 0, 12 o'clock at +v): a
    /// hand of colour `hand` on `face`, turning once per `period` of the surface's own time
    /// (light-travel units, c = 1), plus twelve hour marks. Evaluated at the emission event,
    /// so a clock seen in motion shows its retarded, Doppler-rated time (physics.md §5.1).
    Clock {
        period: f64,
        face: Vec3,
        hand: Vec3,
    },
}

/// Where the hand of a [`Albedo::Clock`] points at `time`: the clockwise angle from 12
/// o'clock, in radians in [0, 2π).
pub fn clock_hand_angle(time: f64, period: f64) -> f64 {
    std::f64::consts::TAU * (time / period).rem_euclid(1.0)
}

/// Whether texture point `uv` of a clock face is on the hand (at `angle`) or an hour mark.
fn on_clock_mark(uv: Vec2, angle: f64) -> bool {
    let (s, c) = angle.sin_cos();
    let along = uv.x * s as f32 + uv.y * c as f32;
    let across = uv.x * c as f32 - uv.y * s as f32;
    if (-0.1..0.8).contains(&along) && across.abs() < 0.05 {
        return true;
    }
    let r = uv.length();
    let nearest_hour = (uv.x.atan2(uv.y) / (std::f32::consts::TAU / 12.0)).round();
    let mark = nearest_hour * std::f32::consts::TAU / 12.0;
    let off = r * (uv.x.atan2(uv.y) - mark).sin().abs();
    (0.85..0.97).contains(&r) && off < 0.03
}

/// A world-frame surface material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub albedo: Albedo,
    /// GGX roughness α = roughness² is used for the lobe; `roughness` is perceptual, in (0, 1].
    pub roughness: f32,
    /// Specular reflectance at normal incidence, F0.
    pub specular: f32,
    /// Emitted radiance (linear RGB), times `emission_texture` where there is one.
    pub emission: Vec3,
    pub emission_texture: Option<u32>,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            albedo: Albedo::Constant(Vec3::splat(0.7)),
            roughness: 0.6,
            specular: 0.04,
            emission: Vec3::ZERO,
            emission_texture: None,
        }
    }
}

/// Texture coordinate wrapping (glTF sampler modes).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    Repeat,
    MirroredRepeat,
    ClampToEdge,
}

/// An RGB image texture in linear values, sampled bilinearly.
#[derive(Clone, Debug, PartialEq)]
pub struct Texture {
    pub width: u32,
    pub height: u32,
    /// Row-major, top row first (glTF's UV origin is the top-left corner).
    pub texels: Vec<Vec3>,
    pub wrap: [Wrap; 2],
}

impl Texture {
    /// Bilinear lookup at texture coordinates `uv` (texel centres at half-integers).
    pub fn sample(&self, uv: Vec2) -> Vec3 {
        let (w, h) = (self.width as i64, self.height as i64);
        let x = uv.x * self.width as f32 - 0.5;
        let y = uv.y * self.height as f32 - 0.5;
        if !(x.is_finite() && y.is_finite()) {
            return self.texels[0];
        }
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let at = |xi: i64, yi: i64| {
            let xi = wrap_index(xi, w, self.wrap[0]);
            let yi = wrap_index(yi, h, self.wrap[1]);
            self.texels[(yi * w + xi) as usize]
        };
        let top = at(x0, y0).lerp(at(x0 + 1, y0), fx);
        let bottom = at(x0, y0 + 1).lerp(at(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }
}

fn wrap_index(i: i64, n: i64, wrap: Wrap) -> i64 {
    match wrap {
        Wrap::Repeat => i.rem_euclid(n),
        Wrap::ClampToEdge => i.clamp(0, n - 1),
        Wrap::MirroredRepeat => {
            let m = i.rem_euclid(2 * n);
            if m < n { m } else { 2 * n - 1 - m }
        }
    }
}

impl Material {
    /// The emitted radiance at texture coordinates `uv`.
    pub fn emission_at(&self, uv: Vec2, textures: &[Texture]) -> Vec3 {
        match self.emission_texture {
            None => self.emission,
            Some(t) => self.emission * textures[t as usize].sample(uv),
        }
    }

    /// The base colour at texture coordinates `uv` of a surface seen at its own `time`
    /// (light-travel units; only animated patterns use it).
    pub fn albedo_at(&self, uv: Vec2, textures: &[Texture], time: f64) -> Vec3 {
        match &self.albedo {
            Albedo::Constant(c) => *c,
            Albedo::Checker { size, a, b } => {
                let cell = (uv / *size).floor();
                if (cell.x + cell.y).rem_euclid(2.0) < 1.0 {
                    *a
                } else {
                    *b
                }
            }
            Albedo::Grid {
                size,
                line_width,
                a,
                b,
            } => {
                let f = (uv / *size).fract_gl() * *size;
                let half = 0.5 * line_width;
                let on = |v: f32| v < half || v > size - half;
                if on(f.x) || on(f.y) { *b } else { *a }
            }
            Albedo::Texture { factor, texture } => *factor * textures[*texture as usize].sample(uv),
            Albedo::Clock { period, face, hand } => {
                if on_clock_mark(uv, clock_hand_angle(time, *period)) {
                    *hand
                } else {
                    *face
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tex(wrap: Wrap) -> Texture {
        Texture {
            width: 2,
            height: 1,
            texels: vec![Vec3::ZERO, Vec3::ONE],
            wrap: [wrap, wrap],
        }
    }

    #[test]
    fn bilinear_between_texel_centres() {
        let t = tex(Wrap::ClampToEdge);
        assert_eq!(t.sample(Vec2::new(0.25, 0.5)), Vec3::ZERO);
        assert_eq!(t.sample(Vec2::new(0.75, 0.5)), Vec3::ONE);
        assert!((t.sample(Vec2::new(0.5, 0.5)) - Vec3::splat(0.5)).length() < 1e-6);
    }

    #[test]
    fn wrap_modes() {
        assert_eq!(wrap_index(-1, 4, Wrap::Repeat), 3);
        assert_eq!(wrap_index(-1, 4, Wrap::ClampToEdge), 0);
        assert_eq!(wrap_index(-1, 4, Wrap::MirroredRepeat), 0);
        assert_eq!(wrap_index(5, 4, Wrap::MirroredRepeat), 2);
        // Repeat wraps the right edge onto the left texel.
        let t = tex(Wrap::Repeat);
        assert!((t.sample(Vec2::new(1.0, 0.5)) - Vec3::splat(0.5)).length() < 1e-6);
    }

    #[test]
    fn checker_alternates() {
        let m = Material {
            albedo: Albedo::Checker {
                size: 1.0,
                a: Vec3::ZERO,
                b: Vec3::ONE,
            },
            ..Material::default()
        };
        assert_eq!(m.albedo_at(Vec2::new(0.5, 0.5), &[], 0.0), Vec3::ZERO);
        assert_eq!(m.albedo_at(Vec2::new(1.5, 0.5), &[], 0.0), Vec3::ONE);
        assert_eq!(m.albedo_at(Vec2::new(-0.5, 0.5), &[], 0.0), Vec3::ONE);
    }

    #[test]
    fn clock_hand_turns_clockwise_once_per_period() {
        let m = Material {
            albedo: Albedo::Clock {
                period: 12.0,
                face: Vec3::ONE,
                hand: Vec3::ZERO,
            },
            ..Material::default()
        };
        // At time 0 the hand points to 12 (+v); a quarter period later to 3 (+u).
        assert_eq!(m.albedo_at(Vec2::new(0.0, 0.5), &[], 0.0), Vec3::ZERO);
        assert_eq!(m.albedo_at(Vec2::new(0.5, 0.0), &[], 0.0), Vec3::ONE);
        assert_eq!(m.albedo_at(Vec2::new(0.5, 0.0), &[], 3.0), Vec3::ZERO);
        assert_eq!(m.albedo_at(Vec2::new(0.0, 0.5), &[], 3.0), Vec3::ONE);
        assert_eq!(m.albedo_at(Vec2::new(0.0, 0.5), &[], 12.0), Vec3::ZERO);
        assert!((clock_hand_angle(-3.0, 12.0) - 1.5 * std::f64::consts::PI).abs() < 1e-12);
    }
}
