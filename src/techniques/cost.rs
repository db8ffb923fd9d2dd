//! What a technique would cost on a GPU, counted, not measured: terrell runs on the CPU, so
//! its own times say nothing about a shader. The count is the thesis's own model (§5.1,
//! eqs. 5.1 and 5.2) with its shaders' counts (Table 5.1: instructions from AMD's GPU
//! ShaderAnalyzer, cycles from NVIDIA's ShaderPerf 2 for a GeForce 8), applied to this shot's
//! pixels and to the vertices the technique transforms, beside the memory of the textures and
//! tables its shaders read.
//!
//! The thesis's shaders had no Doppler shift: a colour model's extra work is given as the
//! tables it reads and the taps per pixel, not as instructions. The ground truth (ray tracing)
//! is not a shader of that kind and has no count.

use super::{ColourModel, Combination};
use crate::shot::Shot;
use crate::world::World;

/// One shader of the thesis (Table 5.1).
#[derive(Clone, Copy, Debug)]
pub struct Shader {
    pub name: &'static str,
    pub instructions: u64,
    pub cycles: u64,
}

/// The model's vertex shader, unmorphed (the cube's faces).
pub const MODEL_VS: Shader = shader("RelativisticModelShader.VS", 97, 37);
/// The model's vertex shader with the aberration morph (the vertex morph).
pub const MODEL_VS_MORPH: Shader = shader("RelativisticModelShader.VS Morph", 216, 117);
/// The model's pixel shader (lighting).
pub const MODEL_PS: Shader = shader("RelativisticModelShader.PS", 81, 40);
/// The screen quad's vertex shader (four vertices).
pub const QUAD_VS: Shader = shader("ScreenQuadMorph.VS", 61, 40);
/// The screen quad's pixel shader: the aberrated cube lookup and the headlight.
pub const QUAD_PS: Shader = shader("ScreenQuadMorph.PS", 177, 94);

const fn shader(name: &'static str, instructions: u64, cycles: u64) -> Shader {
    Shader {
        name,
        instructions,
        cycles,
    }
}

/// Bytes per cube texel: RGBA16F, as a real-time renderer stores HDR radiance.
pub const CUBE_TEXEL_BYTES: u64 = 8;
/// The Jakob–Hanika coefficient table (3 × 16³ entries of 3 f32) that upsamples an RGB colour
/// to a spectrum, read with one trilinear tap (8 texels).
pub const UPSAMPLING_TABLE_BYTES: u64 = 3 * 16 * 16 * 16 * 3 * 4;
/// The CIE 1931 colour-matching functions, 360–830 nm at 1 nm, 3 f32 each.
pub const CMF_TABLE_BYTES: u64 = 471 * 3 * 4;
/// The emitter's white (D65, continued by a blackbody), at the same sampling.
pub const WHITE_TABLE_BYTES: u64 = 471 * 4;

/// A frame's cost on the thesis's GPU model.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct GpuCost {
    /// Shader instructions per frame (eq. 5.1 or 5.2).
    pub instructions: u64,
    /// Shader cycles per frame (GeForce 8).
    pub cycles: u64,
    /// Vertices the vertex shaders transform per frame (three per triangle, unindexed: an
    /// upper bound), the cube's six passes included.
    pub vertices: u64,
    /// Bytes of textures and tables the shaders read (cube faces, colour tables).
    pub table_bytes: u64,
    /// Texture taps per pixel (cube lookup and colour tables).
    pub taps_per_pixel: u64,
}

/// Eq. 5.1, the vertex morph: MODEL_VS_MORPH × vertices + MODEL_PS × pixels.
pub fn eq_5_1(vertices: u64, pixels: u64) -> (u64, u64) {
    (
        MODEL_VS_MORPH.instructions * vertices + MODEL_PS.instructions * pixels,
        MODEL_VS_MORPH.cycles * vertices + MODEL_PS.cycles * pixels,
    )
}

/// Eq. 5.2, the cube map with faces of `face`²: (MODEL_VS × vertices + MODEL_PS × face²) × 6
/// + QUAD_VS × 4 + QUAD_PS × pixels.
pub fn eq_5_2(vertices: u64, face: u64, pixels: u64) -> (u64, u64) {
    let cost = |vs: u64, ps: u64, quad_vs: u64, quad_ps: u64| {
        (vs * vertices + ps * face * face) * 6 + quad_vs * 4 + quad_ps * pixels
    };
    (
        cost(
            MODEL_VS.instructions,
            MODEL_PS.instructions,
            QUAD_VS.instructions,
            QUAD_PS.instructions,
        ),
        cost(
            MODEL_VS.cycles,
            MODEL_PS.cycles,
            QUAD_VS.cycles,
            QUAD_PS.cycles,
        ),
    )
}

/// The frame cost of `combination` for `shot` of `world`; `None` for the ground truth.
pub fn gpu_cost(combination: &Combination, world: &World, shot: &Shot) -> Option<GpuCost> {
    let cam = shot.camera();
    let pixels = cam.width as u64 * cam.height as u64;
    let (colour, _) = combination.models(shot);
    // The colour model's tables and taps per pixel.
    let (colour_bytes, colour_taps) = match colour {
        ColourModel::Spectral | ColourModel::ColourOnly | ColourModel::SpectralOfRgb => (
            UPSAMPLING_TABLE_BYTES + CMF_TABLE_BYTES + WHITE_TABLE_BYTES,
            8 + 2 * shot.settings().wavelengths as u64,
        ),
        ColourModel::ThreeLine => (CMF_TABLE_BYTES, 3),
        ColourModel::NoDoppler => (0, 0),
    };
    let mut cost = combination.technique.gpu_cost(world, shot, pixels)?;
    cost.table_bytes += colour_bytes;
    cost.taps_per_pixel += colour_taps;
    Some(cost)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The thesis's equations at its own numbers (1024 × 768, 10000 vertices, 1024² faces),
    /// worked by hand from Table 5.1: the cube map costs ten times the vertex morph, as its
    /// Figures 5.1–5.3 show.
    #[test]
    fn the_thesis_equations_at_its_own_numbers() {
        let pixels = 1024 * 768;
        // 216 × 10000 + 81 × 786432 = 2160000 + 63700992.
        assert_eq!(eq_5_1(10_000, pixels).0, 65_860_992);
        // 117 × 10000 + 40 × 786432 = 1170000 + 31457280.
        assert_eq!(eq_5_1(10_000, pixels).1, 32_627_280);
        // (97 × 10000 + 81 × 1048576) × 6 + 61 × 4 + 177 × 786432.
        assert_eq!(
            eq_5_2(10_000, 1024, pixels).0,
            515_427_936 + 244 + 139_198_464
        );
        // (37 × 10000 + 40 × 1048576) × 6 + 40 × 4 + 94 × 786432.
        assert_eq!(
            eq_5_2(10_000, 1024, pixels).1,
            253_878_240 + 160 + 73_924_608
        );
    }
}
