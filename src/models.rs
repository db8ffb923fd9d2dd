//! The colour models and brightness laws of the relativistic effects, defined once: the scene
//! file names them (serde, with these words) and the shot carries them. A leaf module, so that
//! the file format and the runtime can both use it without either depending on the other.

use serde::Deserialize;

/// How the Doppler colour shift is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DopplerModel {
    /// Spectra at λ = D·λ′, integrated against the CIE 1931 functions (exact).
    #[default]
    Spectral,
    /// Each RGB channel taken as one spectral line (CIE RGB primaries 700, 546.1, 435.8 nm)
    /// shifted to λ/D: what real-time renderers do; emulated for comparison only.
    ThreeLineRgb,
    /// For teaching: the chromaticity of the spectral shift at the luminance of the unshifted
    /// (world-frame) light, times D⁴ with the headlight (docs/physics.md §3.8). Not physical:
    /// it shows the colour change without the brightness change that comes with it.
    ColourOnly,
    /// The exact shift of the unshifted RGB radiance, upsampled as an RGB emitter: what a cube
    /// map can do at best (its faces hold RGB). On a lit surface it is not the ground truth (a
    /// shifted upsampled product is not the product of shifted spectra); emulated for the
    /// error budget only, with no word in scene files.
    #[serde(skip)]
    SpectralOfRgb,
}

/// The brightness law of the headlight effect.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
pub enum HeadlightModel {
    /// D⁴ on an unshifted spectrum, or D⁵ per wavelength with the Doppler shift.
    #[default]
    #[serde(rename = "radiance")]
    Radiance,
    /// The thesis's eq. 2.6 (D²/γ), kept only to emulate it (docs/physics.md §1.5: wrong).
    #[serde(rename = "thesis-eq-2.6")]
    ThesisEq26,
}

impl DopplerModel {
    /// Every model: what lists them iterates this (a test keeps it complete).
    pub const ALL: [DopplerModel; 4] = [
        DopplerModel::Spectral,
        DopplerModel::ThreeLineRgb,
        DopplerModel::ColourOnly,
        DopplerModel::SpectralOfRgb,
    ];

    /// How a render's summary line names the Doppler shift in this model.
    pub fn label(self) -> &'static str {
        match self {
            DopplerModel::Spectral => "Doppler (spectral)",
            DopplerModel::ThreeLineRgb => "Doppler (three-line RGB)",
            DopplerModel::ColourOnly => "Doppler (colour only)",
            DopplerModel::SpectralOfRgb => "Doppler (spectral, of RGB)",
        }
    }
}

impl HeadlightModel {
    /// Every law.
    pub const ALL: [HeadlightModel; 2] = [HeadlightModel::Radiance, HeadlightModel::ThesisEq26];

    /// How a render's summary line names the headlight under this law.
    pub fn label(self) -> &'static str {
        match self {
            HeadlightModel::Radiance => "headlight",
            HeadlightModel::ThesisEq26 => "headlight (thesis eq. 2.6)",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ALL` lists every variant once, in declaration order: a new variant must be added to
    /// the exhaustive matches below, whose index then has to be in `ALL`.
    #[test]
    fn all_lists_every_model() {
        let doppler = |m: DopplerModel| match m {
            DopplerModel::Spectral => 0,
            DopplerModel::ThreeLineRgb => 1,
            DopplerModel::ColourOnly => 2,
            DopplerModel::SpectralOfRgb => 3,
        };
        for (i, m) in DopplerModel::ALL.iter().enumerate() {
            assert_eq!(doppler(*m), i);
        }
        assert_eq!(
            doppler(DopplerModel::SpectralOfRgb) + 1,
            DopplerModel::ALL.len()
        );
        let headlight = |m: HeadlightModel| match m {
            HeadlightModel::Radiance => 0,
            HeadlightModel::ThesisEq26 => 1,
        };
        for (i, m) in HeadlightModel::ALL.iter().enumerate() {
            assert_eq!(headlight(*m), i);
        }
        assert_eq!(
            headlight(HeadlightModel::ThesisEq26) + 1,
            HeadlightModel::ALL.len()
        );
    }
}
