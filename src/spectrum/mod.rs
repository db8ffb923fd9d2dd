//! Spectral radiometry for the Doppler shift (docs/physics.md §2, §3).
//!
//! A camera sample carries a packet of camera-frame wavelengths λ′ ([`Wavelengths`]); the light
//! it receives was emitted at λ = D·λ′, so every source spectrum is evaluated there
//! ([`Sampled`] holds one value per wavelength), multiplied by D⁵, and integrated against the
//! CIE 1931 colour-matching functions at λ′ ([`xyz`]). Sources are defined at every wavelength:
//! RGB colours are upsampled to smooth Jakob–Hanika spectra ([`upsample`]), emitters may be
//! blackbodies ([`blackbody`]), and the scene may give spectra as a physicist does
//! ([`Spectrum`]): tables ([`table`]) and emission lines ([`line`]), in absolute units.

pub mod blackbody;
pub mod cie;
mod coefficients;
pub mod d65;
mod given;
pub mod line;
mod packet;
pub mod table;
mod tristimulus;
pub mod upsample;

pub use given::{LUMINOUS_EFFICACY, Spectrum, SpectrumId, distinct_lines};
pub use line::Line;
pub use packet::{LAMBDA_MAX, LAMBDA_MIN, Lambdas, MAX_WAVELENGTHS, Sampled, Wavelengths};
pub use tristimulus::xyz;

use cie::{CIE_1931_XYZ, CIE_LAMBDA_MIN};
use glam::{DVec3, Vec3};

/// ∫ ȳ(λ) dλ over the table, nm: XYZ are normalised by it so that a constant spectral radiance
/// of 1 per nm has Y = 1 (pbrt's CIE_Y_integral, 106.857).
pub const CIE_Y_INTEGRAL: f64 = 106.856_895;

/// The colour-matching functions at `lambda` nm, linearly interpolated; zero outside 360–830.
#[inline]
pub fn cmf(lambda: f32) -> Vec3 {
    let x = lambda - CIE_LAMBDA_MIN;
    if !(0.0..=470.0).contains(&x) {
        return Vec3::ZERO;
    }
    // Clamped into the table (the range is checked), so that no bounds check remains.
    let i = (x as i32).clamp(0, 469) as usize;
    let f = x - i as f32;
    Vec3::from(CIE_1931_XYZ[i]).lerp(Vec3::from(CIE_1931_XYZ[i + 1]), f)
}

/// XYZ → linear sRGB (IEC 61966-2-1, D65), rows as printed in docs/physics.md §3.5.
pub fn xyz_to_linear_srgb(xyz: DVec3) -> DVec3 {
    DVec3::new(
        3.240_6 * xyz.x - 1.537_2 * xyz.y - 0.498_6 * xyz.z,
        -0.968_9 * xyz.x + 1.875_8 * xyz.y + 0.041_5 * xyz.z,
        0.055_7 * xyz.x - 0.204_0 * xyz.y + 1.057_0 * xyz.z,
    )
}

/// Uniform numbers in [0, 1) from a seed (xorshift64, 24 bits), for the tests' inputs.
#[cfg(test)]
pub(crate) fn uniforms(seed: u64) -> impl FnMut() -> f32 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 40) as f32 / (1u64 << 24) as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cmf_table_values_and_integral() {
        // ȳ(555) = 1 in the CIE 1931 table; x̄(360) = 1.299e-4.
        assert!((cmf(555.0).y - 1.0).abs() < 1e-4);
        assert!((cmf(360.0).x - 1.299e-4).abs() < 1e-9);
        assert_eq!(cmf(200.0), Vec3::ZERO);
        assert_eq!(cmf(900.0), Vec3::ZERO);
        let y: f64 = (0..471).map(|i| CIE_1931_XYZ[i][1] as f64).sum();
        assert!((y / CIE_Y_INTEGRAL - 1.0).abs() < 1e-3, "∫ȳ = {y}");
    }

    #[test]
    fn equal_energy_spectrum_is_white_of_unit_luminance() {
        let w: Wavelengths = Wavelengths::uniform(32, 0.37);
        let xyz = xyz(&Sampled::splat(1.0), &w, 1.0);
        assert!((xyz.y - 1.0).abs() < 1e-3, "{xyz}");
        // Illuminant E has x = y = 1/3.
        let s = xyz.x + xyz.y + xyz.z;
        assert!((xyz.x / s - 1.0 / 3.0).abs() < 2e-3 && (xyz.y / s - 1.0 / 3.0).abs() < 2e-3);
    }

    #[test]
    fn srgb_white_point_is_d65() {
        // D65's XYZ (Y = 1) maps to equal RGB.
        let rgb = xyz_to_linear_srgb(DVec3::new(0.950_47, 1.0, 1.088_83));
        assert!((rgb - DVec3::ONE).abs().max_element() < 2e-3, "{rgb}");
    }
}
