//! A technique as the combination of its parts, each of which can be exact or emulated: the
//! geometry ([`Technique`]: which surface each pixel sees), the colour model (how the Doppler
//! shift changes colour) and the brightness law (how the headlight changes brightness). Each
//! part's error can then be measured alone, on otherwise exact parts (`terrell compare`'s
//! error budget).

use super::Technique;
use crate::error::Result;
use crate::render::Film;
use crate::shot::{DopplerModel, Effects, HeadlightModel, Shot};
use crate::world::World;

/// How the Doppler shift changes colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ColourModel {
    /// The exact spectral shift, λ = D·λ′ (docs/physics.md §3): of every spectrum at the hit for
    /// the ground truth and the vertex morph (which shade the original surfaces), of the
    /// looked-up colour upsampled for the cube map (what a shader with a table could do).
    Spectral,
    /// The three-line RGB shortcut of real-time renderers.
    ThreeLine,
    /// No colour shift (the thesis ran without one).
    NoDoppler,
    /// The spectral shift's colour at the unshifted brightness (the teaching mode).
    ColourOnly,
    /// The exact shift of the unshifted RGB colour, upsampled: the cube map's spectral model
    /// (its faces hold RGB). On exact geometry it isolates that model's residual on lit
    /// surfaces; for an RGB-described sky it is exact.
    SpectralOfRgb,
}

/// How the headlight changes brightness.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum BrightnessLaw {
    /// The radiance law: D⁴ bolometric, D⁵ per wavelength with the shift (docs/physics.md §2).
    RadianceLaw,
    /// The thesis's eq. 2.6, D²/γ (docs/physics.md §1.5: wrong).
    Eq26,
    /// No headlight.
    NoHeadlight,
}

/// The words of the colour models and brightness laws, as specifications name them.
const COLOUR_WORDS: [(&str, ColourModel); 5] = [
    ("spectral", ColourModel::Spectral),
    ("three-line", ColourModel::ThreeLine),
    ("no-doppler", ColourModel::NoDoppler),
    ("colour-only", ColourModel::ColourOnly),
    ("spectral-of-rgb", ColourModel::SpectralOfRgb),
];
const BRIGHTNESS_WORDS: [(&str, BrightnessLaw); 3] = [
    ("radiance-law", BrightnessLaw::RadianceLaw),
    ("eq2.6", BrightnessLaw::Eq26),
    ("no-headlight", BrightnessLaw::NoHeadlight),
];

/// The grammar of a combination, for `--help` and errors.
pub const COMBINATION_GRAMMAR: &str = "TECHNIQUE[+spectral|+three-line|+no-doppler|+colour-only\
     |+spectral-of-rgb][+radiance-law|+eq2.6|+no-headlight]";

impl ColourModel {
    pub fn word(self) -> &'static str {
        COLOUR_WORDS
            .iter()
            .find(|(_, c)| *c == self)
            .expect("listed")
            .0
    }

    /// The shot's colour model.
    pub fn of(e: &Effects) -> Self {
        match (e.doppler, e.doppler_model) {
            (false, _) => ColourModel::NoDoppler,
            (true, DopplerModel::Spectral) => ColourModel::Spectral,
            (true, DopplerModel::ThreeLineRgb) => ColourModel::ThreeLine,
            (true, DopplerModel::ColourOnly) => ColourModel::ColourOnly,
            (true, DopplerModel::SpectralOfRgb) => ColourModel::SpectralOfRgb,
        }
    }
}

impl BrightnessLaw {
    pub fn word(self) -> &'static str {
        BRIGHTNESS_WORDS
            .iter()
            .find(|(_, b)| *b == self)
            .expect("listed")
            .0
    }

    /// The shot's brightness law.
    pub fn of(e: &Effects) -> Self {
        match (e.headlight, e.headlight_model) {
            (false, _) => BrightnessLaw::NoHeadlight,
            (true, HeadlightModel::Radiance) => BrightnessLaw::RadianceLaw,
            (true, HeadlightModel::ThesisEq26) => BrightnessLaw::Eq26,
        }
    }
}

/// A technique's geometry with a colour model and a brightness law; `None` takes the shot's
/// own (the scene's effects and the command line's flags), the same for every technique.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Combination {
    #[serde(flatten)]
    pub technique: Technique,
    pub colour: Option<ColourModel>,
    pub brightness: Option<BrightnessLaw>,
}

impl Combination {
    /// The exact combination: the ground truth with the shot's own models.
    pub const GROUND_TRUTH: Combination = Combination {
        technique: Technique::GROUND_TRUTH,
        colour: None,
        brightness: None,
    };

    /// Parses [`COMBINATION_GRAMMAR`], e.g. `cubemap:512:nearest+three-line+eq2.6`.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        let mut parts = s.split('+');
        let technique = Technique::parse(parts.next().unwrap_or(""))?;
        let (mut colour, mut brightness) = (None, None);
        for word in parts {
            if let Some(&(_, c)) = COLOUR_WORDS.iter().find(|(w, _)| *w == word) {
                if colour.replace(c).is_some() {
                    return Err(format!("{s:?} names two colour models"));
                }
            } else if let Some(&(_, b)) = BRIGHTNESS_WORDS.iter().find(|(w, _)| *w == word) {
                if brightness.replace(b).is_some() {
                    return Err(format!("{s:?} names two brightness laws"));
                }
            } else {
                return Err(format!(
                    "{s:?}: {word:?} is neither a colour model (spectral, three-line, \
                     no-doppler, colour-only, spectral-of-rgb) nor a brightness law (radiance-law, eq2.6, no-headlight); \
                     expected {COMBINATION_GRAMMAR} with TECHNIQUE one of {}",
                    super::grammar()
                ));
            }
        }
        Ok(Combination {
            technique,
            colour,
            brightness,
        })
    }

    /// The colour model and brightness law this combination uses for `shot`.
    pub fn models(&self, shot: &Shot) -> (ColourModel, BrightnessLaw) {
        let e = shot.effects();
        (
            self.colour.unwrap_or(ColourModel::of(&e)),
            self.brightness.unwrap_or(BrightnessLaw::of(&e)),
        )
    }

    /// The whole combination, named: `cubemap-512-bilinear+three-line+eq2.6`.
    pub fn label(&self, shot: &Shot) -> String {
        let (c, b) = self.models(shot);
        format!("{}+{}+{}", self.technique.label(), c.word(), b.word())
    }

    /// `shot` with this combination's colour model and brightness law as its effects.
    pub fn shot(&self, shot: &Shot) -> Shot {
        let (c, b) = self.models(shot);
        let mut e = shot.effects();
        e.doppler = c != ColourModel::NoDoppler;
        match c {
            ColourModel::ThreeLine => e.doppler_model = DopplerModel::ThreeLineRgb,
            ColourModel::Spectral => e.doppler_model = DopplerModel::Spectral,
            ColourModel::ColourOnly => e.doppler_model = DopplerModel::ColourOnly,
            ColourModel::SpectralOfRgb => e.doppler_model = DopplerModel::SpectralOfRgb,
            ColourModel::NoDoppler => {}
        }
        e.headlight = b != BrightnessLaw::NoHeadlight;
        if b == BrightnessLaw::Eq26 {
            e.headlight_model = HeadlightModel::ThesisEq26;
        } else if b == BrightnessLaw::RadianceLaw {
            e.headlight_model = HeadlightModel::Radiance;
        }
        let mut out = shot.clone();
        out.set_effects(e);
        out
    }

    /// Refuses, before anything renders, what could not be built (see [`Technique::check`]).
    pub fn check(&self, world: &World, shot: &Shot) -> std::result::Result<(), String> {
        self.technique.check(world, shot)
    }

    /// Renders `shot` of `world` with this combination.
    pub fn render(&self, world: &World, shot: &Shot) -> Result<Film> {
        self.technique.render(world, &self.shot(shot))
    }
}
