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

/// The colour models, as specifications name them, with what each means (for `--help`; the
/// docs' table has a row for each word).
pub const COLOUR_WORDS: [(&str, ColourModel, &str); 5] = [
    (
        "spectral",
        ColourModel::Spectral,
        "the exact shift; for the cube map, of the looked-up colour, upsampled",
    ),
    (
        "three-line",
        ColourModel::ThreeLine,
        "the RGB shortcut of real-time renderers",
    ),
    (
        "no-doppler",
        ColourModel::NoDoppler,
        "no shift (the thesis)",
    ),
    (
        "colour-only",
        ColourModel::ColourOnly,
        "the shift's hue at the unshifted brightness",
    ),
    (
        "spectral-of-rgb",
        ColourModel::SpectralOfRgb,
        "the upsampled RGB shifted: the cube map's model on any geometry",
    ),
];

/// The brightness laws, as specifications name them, with what each means.
pub const BRIGHTNESS_WORDS: [(&str, BrightnessLaw, &str); 3] = [
    (
        "radiance-law",
        BrightnessLaw::RadianceLaw,
        "D⁴ bolometric, D⁵ per wavelength with the shift",
    ),
    ("eq2.6", BrightnessLaw::Eq26, "the thesis's D²/γ"),
    ("no-headlight", BrightnessLaw::NoHeadlight, "none"),
];

/// The grammar of a combination, for `--help` and errors.
pub const COMBINATION_GRAMMAR: &str = "TECHNIQUE[+spectral|+three-line|+no-doppler|+colour-only\
     |+spectral-of-rgb][+radiance-law|+eq2.6|+no-headlight]";

/// `compare --technique`'s long help: every technique, colour model and brightness law of
/// the registries, with what each means.
pub fn help() -> String {
    let mut text = String::from(
        "What to compare with the reference, each a technique's geometry with optionally a \
         colour model and a brightness law: TECHNIQUE[+COLOUR][+BRIGHTNESS], repeated or \
         separated by commas. Omitted parts follow the scene and --doppler, --doppler-model \
         and --headlight, the same for every technique (docs/compare.md).\n\nTECHNIQUE:",
    );
    for k in super::KINDS {
        text += &format!("\n  {}\n      {}", k.grammar, k.summary);
    }
    text += "\n\nCOLOUR:";
    for (word, _, meaning) in COLOUR_WORDS {
        text += &format!("\n  {word:<16}{meaning}");
    }
    text += "\n\nBRIGHTNESS:";
    for (word, _, meaning) in BRIGHTNESS_WORDS {
        text += &format!("\n  {word:<16}{meaning}");
    }
    text
}

impl ColourModel {
    pub fn word(self) -> &'static str {
        COLOUR_WORDS
            .iter()
            .find(|(_, c, _)| *c == self)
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
            .find(|(_, b, _)| *b == self)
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
            if let Some(&(_, c, _)) = COLOUR_WORDS.iter().find(|(w, ..)| *w == word) {
                if colour.replace(c).is_some() {
                    return Err(format!("{s:?} names two colour models"));
                }
            } else if let Some(&(_, b, _)) = BRIGHTNESS_WORDS.iter().find(|(w, ..)| *w == word) {
                if brightness.replace(b).is_some() {
                    return Err(format!("{s:?} names two brightness laws"));
                }
            } else {
                let words = |w: &[&str]| w.join(", ");
                let colours: Vec<&str> = COLOUR_WORDS.iter().map(|w| w.0).collect();
                let laws: Vec<&str> = BRIGHTNESS_WORDS.iter().map(|w| w.0).collect();
                return Err(format!(
                    "{s:?}: {word:?} is neither a colour model ({}) nor a brightness law ({}); \
                     expected {COMBINATION_GRAMMAR} with TECHNIQUE one of {}",
                    words(&colours),
                    words(&laws),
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
