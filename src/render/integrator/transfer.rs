//! How radiance reaches the camera: decided once per render from the scene's effects
//! ([`Transfer`]), applied once per sample.

use super::{BandSum, Integrator, Seen, spectral_shift_of_rgb};
use crate::relativity::radiance;
use crate::render::sampler::PixelSampler;
use crate::shot::{DopplerModel, HeadlightModel, Shot};
use crate::spectrum;
use crate::world::World;
use glam::Vec3;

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

impl Transfer {
    /// The transfer `shot`'s effects ask for, for `world`; `shifted` when light can change
    /// frequency on its way to the camera (the camera or an object moves).
    pub fn decide(world: &World, shot: &Shot, shifted: bool) -> Transfer {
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
        match (shifted, e.doppler, e.headlight, e.headlight_model) {
            (false, ..) if spectral => unshifted(false),
            (false, ..) => Transfer::Unchanged,
            // Each Doppler model its transfer (the match is exhaustive: a new model needs one).
            (true, true, ..) => {
                let wavelengths = shot.settings().wavelengths;
                match e.doppler_model {
                    DopplerModel::Spectral => Transfer::Spectral {
                        wavelengths,
                        headlight: law,
                        shift: true,
                    },
                    DopplerModel::ThreeLineRgb => Transfer::ThreeLine { headlight: law },
                    DopplerModel::ColourOnly => Transfer::ColourOnly {
                        wavelengths,
                        headlight: law,
                    },
                    DopplerModel::SpectralOfRgb => Transfer::SpectralOfRgb {
                        wavelengths,
                        headlight: law,
                    },
                }
            }
            (true, false, true, HeadlightModel::Radiance) if spectral => unshifted(true),
            (true, false, true, HeadlightModel::Radiance) => Transfer::Bolometric,
            (true, false, true, HeadlightModel::ThesisEq26) => Transfer::ThesisEq26,
            (true, false, false, _) if spectral => unshifted(false),
            (true, false, false, _) => Transfer::Unchanged,
        }
    }
}

impl Integrator<'_> {
    /// The radiance of what `seen` shows, as the camera receives it at Doppler factor
    /// `doppler`: through this render's transfer, the spectral path's packet added to `bands`.
    pub(super) fn transferred(
        &self,
        seen: &Seen,
        doppler: f64,
        (sampler, s): (&PixelSampler, u32),
        bands: Option<&mut BandSum>,
    ) -> Vec3 {
        let c = match self.transfer {
            Transfer::Unchanged => self.radiance(&self.rgb, seen),
            Transfer::Bolometric => {
                self.radiance(&self.rgb, seen) * radiance::bolometric_factor(doppler) as f32
            }
            Transfer::ThesisEq26 => {
                let factor = doppler * doppler / self.shot.observer().gamma();
                self.radiance(&self.rgb, seen) * factor as f32
            }
            Transfer::Spectral {
                wavelengths,
                headlight,
                shift,
            } => self.spectral_sample((wavelengths, headlight, shift, doppler), seen, bands),
            Transfer::ThreeLine { headlight } => {
                let rgb = three_line_rgb(self.radiance(&self.rgb, seen), doppler);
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
                let hue = self.spectral_sample((wavelengths, false, true, doppler), seen, None);
                let rest = crate::color::luminance(self.radiance(&self.rgb, seen));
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
                let rgb = self.radiance(&self.rgb, seen);
                spectral_shift_of_rgb(rgb, doppler, headlight, wavelengths, u)
            }
        };
        // The thesis's eq. 2.6 after a colour shift: an emulated combination's factor.
        if self.eq_2_6_after_shift {
            c * (doppler * doppler / self.shot.observer().gamma()) as f32
        } else {
            c
        }
    }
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
