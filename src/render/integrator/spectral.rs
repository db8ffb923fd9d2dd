//! The spectral path: a sample's packet of camera-frame wavelengths, its source-frame
//! radiometry (λ = D·λ′, D⁵), and its integral to colour (docs/physics.md §3).

use super::{Integrator, Seen};
use crate::render::radiometry::{Radiometry, Spectral};
use crate::render::sampler::Dimension;
use crate::spectrum::{self, Line, Sampled, Spectrum, Wavelengths};
use glam::Vec3;

impl<'a> Integrator<'a> {
    /// [`Integrator::spectral_rgb`] in the smallest packet of 8, 16, 32 or 64 slots that holds
    /// the `spectral.0` grid wavelengths and the scene's line wavelengths (see
    /// [`Wavelengths`]: the packet is copied whole).
    pub(super) fn spectral_sample(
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
pub(super) fn camera_rgb<const N: usize>(l: &Sampled<N>, camera: &Wavelengths<N>) -> Vec3 {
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
