//! Colour encodings at the edges of the pipeline: sRGB-encoded 8-bit values in (textures) and
//! out (PNG). Rendering itself works in linear values.

/// The sRGB electro-optical transfer function, encoded [0, 1] → linear (IEC 61966-2-1).
pub fn srgb_to_linear(s: f32) -> f32 {
    if s <= 0.04045 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

/// Its inverse, linear [0, 1] → encoded (IEC 61966-2-1); values are clamped to [0, 1] first.
pub fn linear_to_srgb(l: f32) -> f32 {
    let l = if l.is_nan() { 0.0 } else { l.clamp(0.0, 1.0) };
    if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

/// Relative luminance Y of linear sRGB (the middle row of the sRGB → XYZ matrix).
pub fn luminance(rgb: glam::Vec3) -> f32 {
    0.212_6 * rgb.x + 0.715_2 * rgb.y + 0.072_2 * rgb.z
}

/// `colour`'s chromaticity at luminance `y` (the colour-only Doppler mode: the shifted hue
/// at the unshifted brightness, docs/physics.md §3.8); black where `colour` has no luminance
/// to scale (its chromaticity is then undefined).
pub fn at_luminance(colour: glam::Vec3, y: f32) -> glam::Vec3 {
    let own = luminance(colour);
    if own > 0.0 && own.is_finite() && y.is_finite() {
        (colour * (y / own)).clamp(glam::Vec3::splat(-f32::MAX), glam::Vec3::splat(f32::MAX))
    } else {
        glam::Vec3::ZERO
    }
}

/// Linear sRGB → CIE XYZ (IEC 61966-2-1 matrix, D65 white).
pub fn linear_srgb_to_xyz(c: glam::DVec3) -> glam::DVec3 {
    glam::DVec3::new(
        0.412_4 * c.x + 0.357_6 * c.y + 0.180_5 * c.z,
        0.212_6 * c.x + 0.715_2 * c.y + 0.072_2 * c.z,
        0.019_3 * c.x + 0.119_2 * c.y + 0.950_5 * c.z,
    )
}

/// CIE XYZ → CIELAB relative to `white` (CIE 15:2004, with the exact 216/24389 and 24389/27
/// constants of the CIE's 2004 correction).
pub fn xyz_to_lab(xyz: glam::DVec3, white: glam::DVec3) -> [f32; 3] {
    let f = |t: f64| {
        if t > 216.0 / 24389.0 {
            t.cbrt()
        } else {
            (24389.0 / 27.0 * t + 16.0) / 116.0
        }
    };
    let (fx, fy, fz) = (f(xyz.x / white.x), f(xyz.y / white.y), f(xyz.z / white.z));
    [
        (116.0 * fy - 16.0) as f32,
        (500.0 * (fx - fy)) as f32,
        (200.0 * (fy - fz)) as f32,
    ]
}

/// The 256 linear values of 8-bit sRGB codes.
pub fn srgb8_table() -> [f32; 256] {
    std::array::from_fn(|i| srgb_to_linear(i as f32 / 255.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values_and_round_trip() {
        // sRGB 0.5 is linear 0.214 (IEC 61966-2-1 curve).
        assert!((srgb_to_linear(0.5) - 0.214_041).abs() < 1e-5);
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        for i in 0..=255 {
            let s = i as f32 / 255.0;
            assert!((linear_to_srgb(srgb_to_linear(s)) - s).abs() < 1e-5);
        }
        // The two pieces meet continuously.
        assert!((srgb_to_linear(0.04045) - srgb_to_linear(0.040_451)).abs() < 1e-6);
    }
}
