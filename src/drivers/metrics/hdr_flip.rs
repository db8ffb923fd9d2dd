//! HDR-FLIP (Andersson, Nilsson, Shirley and Akenine-Möller, "Visualizing Errors in Rendered
//! High Dynamic Range Images", Eurographics 2021): FLIP for linear HDR images. Both images are
//! exposed at a range of exposures, tone-mapped with the ACES curve (Narkowicz's fit), encoded
//! to sRGB, compared by LDR-FLIP, and each pixel keeps its largest error. The range starts
//! where the reference's brightest pixel reaches 0.85 on the tone curve and stops where its
//! median does, one exposure per stop (at least two), so that an error hidden by clipping at
//! one exposure is seen at another.
//!
//! Ours differs from NVIDIA's in one respect: LDR-FLIP (`nv-flip`) takes 8-bit images, so each
//! exposure is quantised to 8 bits before it is compared (differences under half a code value
//! vanish). Exposures are capped at [`MAX_EXPOSURES`].

use glam::Vec3;

/// The ACES fit with its 0.6 pre-exposure folded in: t(x) = (k0x² + k1x + k2)/(k3x² + k4x + k5).
const K: [f64; 6] = [
    0.6 * 0.6 * 2.51,
    0.6 * 0.03,
    0.0,
    0.6 * 0.6 * 2.43,
    0.6 * 0.59,
    0.14,
];

/// Where the reference's maximum (start) and median (stop) luminance land on the tone curve.
const T_TARGET: f64 = 0.85;

/// At most this many exposures (a sun in the frame can span dozens of stops).
pub const MAX_EXPOSURES: usize = 32;

/// The tone curve, clamped to [0, 1].
pub fn tone(x: f64) -> f64 {
    let [k0, k1, k2, k3, k4, k5] = K;
    ((k0 * x * x + k1 * x + k2) / (k3 * x * x + k4 * x + k5)).clamp(0.0, 1.0)
}

/// The input x ≥ 0 that the tone curve maps to `t`: the positive root of
/// (k0 − k3t)x² + (k1 − k4t)x + (k2 − k5t) = 0.
fn tone_inverse(t: f64) -> f64 {
    let [k0, k1, k2, k3, k4, k5] = K;
    let c0 = (k1 - k4 * t) / (k0 - k3 * t);
    let c1 = (k2 - k5 * t) / (k0 - k3 * t);
    -0.5 * c0 + ((0.5 * c0).powi(2) - c1).sqrt()
}

fn luminance(c: Vec3) -> f64 {
    0.2126 * c.x as f64 + 0.7152 * c.y as f64 + 0.0722 * c.z as f64
}

/// The exposures (log2 scale factors) HDR-FLIP compares at, for `reference`; empty when the
/// reference is black.
pub fn exposures(reference: &[Vec3]) -> Vec<f64> {
    let mut y: Vec<f64> = reference
        .iter()
        .map(|&c| luminance(c))
        .filter(|y| y.is_finite())
        .collect();
    y.sort_by(f64::total_cmp);
    let Some(&max) = y.last().filter(|m| **m > 0.0) else {
        return Vec::new();
    };
    // The median; of the lit pixels where more than half are black (it must be positive).
    let lit = &y[y.partition_point(|v| *v <= 0.0)..];
    let median = if y[y.len() / 2] > 0.0 {
        y[y.len() / 2]
    } else {
        lit[lit.len() / 2]
    };
    let x = tone_inverse(T_TARGET);
    let (start, stop) = ((x / max).log2(), (x / median).log2());
    let n = ((stop - start).ceil() as usize).clamp(2, MAX_EXPOSURES);
    let step = (stop - start) / (n - 1) as f64;
    (0..n).map(|i| start + step * i as f64).collect()
}

/// `image` exposed by 2^`exposure`, tone-mapped and encoded as 8-bit sRGB.
fn ldr(image: &[Vec3], exposure: f64) -> Vec<u8> {
    let scale = exposure.exp2();
    image
        .iter()
        .flat_map(|c| c.to_array())
        .map(|v| {
            let t = tone((v.max(0.0) as f64) * scale) as f32;
            (crate::color::linear_to_srgb(t) * 255.0).round() as u8
        })
        .collect()
}

/// The per-pixel HDR-FLIP error of linear `test` against linear `reference` (w × h, linear
/// sRGB primaries), in [0, 1].
pub fn hdr_flip(reference: &[Vec3], test: &[Vec3], w: u32, h: u32) -> Vec<f32> {
    let mut worst = vec![0.0f32; reference.len()];
    for exposure in exposures(reference) {
        let map = super::flip(&ldr(reference, exposure), &ldr(test, exposure), w, h);
        for (m, e) in worst.iter_mut().zip(map) {
            *m = m.max(e);
        }
    }
    worst
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exposure range: the reference's maximum luminance is taken to 0.85 on the tone curve
    /// at the first exposure and its median at the last, checked by evaluating the curve.
    #[test]
    fn the_exposure_range_puts_the_maximum_and_the_median_at_0_85() {
        // Luminances 0.01 … 100 (white pixels): median 1.
        let image: Vec<Vec3> = [0.01f32, 0.1, 1.0, 10.0, 100.0]
            .iter()
            .map(|&y| Vec3::splat(y))
            .collect();
        let e = exposures(&image);
        let at = |y: f64, e: f64| tone(y * e.exp2());
        assert!((at(100.0, e[0]) - 0.85).abs() < 1e-9, "{e:?}");
        assert!((at(1.0, *e.last().unwrap()) - 0.85).abs() < 1e-9, "{e:?}");
        // log2(100) ≈ 6.64 stops between them: seven exposures, evenly spaced.
        assert_eq!(e.len(), 7);
        assert!(exposures(&[Vec3::ZERO; 4]).is_empty());
        // A mostly black image takes the median of its lit pixels.
        let dark = [Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, Vec3::splat(2.0)];
        assert_eq!(exposures(&dark).len(), 2);
    }

    /// A difference in a region bright enough to clip at the display exposure is invisible to
    /// LDR-FLIP there and seen by HDR-FLIP; identical images score zero.
    #[test]
    fn hdr_flip_sees_what_clipping_hides() {
        let (w, h) = (32u32, 32u32);
        let scene = |bright: f32| -> Vec<Vec3> {
            (0..w * h)
                .map(|i| Vec3::splat(if i % w < w / 2 { 0.05 } else { bright }))
                .collect()
        };
        let (reference, test) = (scene(100.0), scene(200.0));
        assert!(
            hdr_flip(&reference, &reference, w, h)
                .iter()
                .all(|&e| e == 0.0)
        );
        // One display exposure (×1), clipped: the bright halves are both white.
        let clip = |img: &[Vec3]| -> Vec<u8> {
            img.iter()
                .flat_map(|c| c.to_array())
                .map(|v| (crate::color::linear_to_srgb(v.min(1.0)) * 255.0).round() as u8)
                .collect()
        };
        let ldr_map = super::super::flip(&clip(&reference), &clip(&test), w, h);
        let hdr_map = hdr_flip(&reference, &test, w, h);
        let bright_mean = |m: &[f32]| {
            let v: Vec<f32> = (0..w * h)
                .filter(|i| i % w >= w / 2 + 4)
                .map(|i| m[i as usize])
                .collect();
            v.iter().sum::<f32>() / v.len() as f32
        };
        assert_eq!(bright_mean(&ldr_map), 0.0);
        assert!(bright_mean(&hdr_map) > 0.05, "{}", bright_mean(&hdr_map));
    }
}
