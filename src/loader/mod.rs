//! The loader: a scene file becomes a [`World`] and a [`Shot`].
//!
//! Two phases, as in ripgrep's low/high arguments: [`crate::format`] is the TOML as written
//! (serde, unknown keys rejected, positions kept); [`validate`] checks it and builds the world
//! (BVH built, textures decoded) and the first shot (the speed stored as a [`Boost`]).
//! Command-line [`overrides`] are applied to the file before validation, so every value is
//! checked once, by the same code. Rendering never sees raw parsed data, and nothing outside
//! this module builds or changes a [`World`].

pub mod builtin;
mod gltf;
pub mod overrides;
pub mod procedural;
pub mod tangents;
mod validate;

use crate::error::{Error, Result};
use crate::format;
use crate::journey::Journey;
use crate::shot::Shot;
use crate::world::World;
pub use overrides::{Overrides, Speed};
use std::ops::Range;
use std::path::Path;

/// serde's type names in TOML errors, in the words of the scene file (`expected u64` says
/// nothing to someone who wrote `width = "640"`).
fn plain_words(message: &str) -> String {
    message
        .replace("expected u64", "expected a whole number (without quotes)")
        .replace("expected f64", "expected a number (without quotes)")
        .replace(
            "expected a boolean",
            "expected true or false (without quotes)",
        )
}

/// The scene file's text as its format, or where and why not: the message names the full key
/// path of the value at fault (`camera.position: missing`, `camera.width: invalid type: …`).
fn parse_scene(source: &str) -> std::result::Result<format::SceneFile, (Range<usize>, String)> {
    let syntax = |e: toml::de::Error| {
        let message = plain_words(e.message().trim_end()).replace('\n', "; ");
        (e.span().unwrap_or(0..0), message)
    };
    let document = toml::Deserializer::parse(source).map_err(syntax)?;
    serde_path_to_error::deserialize(document).map_err(|e| {
        let path = key_path(e.path());
        let (span, message) = syntax(e.into_inner());
        let message = match (path.is_empty(), missing_field(&message)) {
            (_, Some(field)) if path.is_empty() => format!("{field}: missing (required)"),
            (_, Some(field)) => format!("{path}.{field}: missing (required)"),
            (true, None) => message,
            (false, None) => format!("{path}: {message}"),
        };
        (span, message)
    })
}

/// A serde path as the scene file's keys: `sphere[0].transform.position`.
fn key_path(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut text = String::new();
    for segment in path.iter() {
        match segment {
            Segment::Seq { index } => text.push_str(&format!("[{index}]")),
            // toml's `Spanned` wrappers show as keys of their own; they are not the file's.
            Segment::Map { key } | Segment::Enum { variant: key } if key.starts_with("$__") => {}
            Segment::Map { key } | Segment::Enum { variant: key } => {
                if !text.is_empty() {
                    text.push('.');
                }
                text.push_str(key);
            }
            Segment::Unknown => {}
        }
    }
    text
}

/// The field serde names in "missing field `position`".
fn missing_field(message: &str) -> Option<&str> {
    message.strip_prefix("missing field `")?.split('`').next()
}

/// What a scene file describes: the world, the shot it asks for, and its journey, if any.
pub struct Loaded {
    pub world: World,
    pub shot: Shot,
    /// The journey `terrell animate` renders: a world line beside the world, giving a shot
    /// per frame.
    pub journey: Option<Journey>,
    /// Things that were accepted but skipped (e.g. non-triangle glTF primitives).
    pub warnings: Vec<String>,
    /// Choices made for the user that they should hear of (e.g. the exposure the headlight
    /// needs, when none is set).
    pub notes: Vec<String>,
}

impl Loaded {
    /// Loads a scene file; relative paths inside it are relative to its folder.
    pub fn load(path: &Path) -> Result<Loaded> {
        Self::load_with(path, &Overrides::default())
    }

    /// [`Loaded::load`] with `overrides` applied to the file before validation.
    pub fn load_with(path: &Path, overrides: &Overrides) -> Result<Loaded> {
        let bytes = std::fs::metadata(path).map_or(0, |m| m.len());
        check_scene_size(bytes).map_err(|e| Error::file(path, e))?;
        let source = std::fs::read_to_string(path)
            .map_err(|e| Error::file(path, format!("cannot read the scene file: {e}")))?;
        let dir = path.parent().unwrap_or(Path::new("."));
        let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("scene");
        Self::from_toml_with(&source, &path.display().to_string(), stem, dir, overrides)
    }

    /// Parses and validates scene text. `file` names it in errors, `default_name` names the
    /// outputs unless the scene sets `name`, and relative paths resolve against `dir`.
    pub fn from_toml(source: &str, file: &str, default_name: &str, dir: &Path) -> Result<Loaded> {
        Self::from_toml_with(source, file, default_name, dir, &Overrides::default())
    }

    /// [`Loaded::from_toml`] with `overrides` applied to the parsed file before validation.
    pub fn from_toml_with(
        source: &str,
        file: &str,
        default_name: &str,
        dir: &Path,
        overrides: &Overrides,
    ) -> Result<Loaded> {
        check_scene_size(source.len() as u64).map_err(|e| Error::file(Path::new(file), e))?;
        let mut parsed = parse_scene(source)
            .map_err(|(span, message)| Error::at(file, source, span, message))?;
        overrides.apply_to(&mut parsed);
        validate::Validator {
            file,
            source,
            dir,
            spectra: Default::default(),
        }
        .scene(parsed, default_name)
    }

    /// Loads `name_or_path`: an embedded scene by name (see [`builtin`]), else a file.
    pub fn open(name_or_path: &str) -> Result<Loaded> {
        Self::open_with(name_or_path, &Overrides::default())
    }

    /// [`Loaded::open`] with `overrides` applied to the file before validation.
    pub fn open_with(name_or_path: &str, overrides: &Overrides) -> Result<Loaded> {
        let path = Path::new(name_or_path);
        match builtin::source(name_or_path) {
            Some(source) if !path.exists() => Self::from_toml_with(
                source,
                &format!("<built-in scene {name_or_path}>"),
                name_or_path,
                Path::new("."),
                overrides,
            ),
            // A bare name (no folder, no extension) that is neither: say what names exist.
            None if !path.exists()
                && path.extension().is_none()
                && path.components().count() == 1 =>
            {
                Err(Error::file(
                    path,
                    format!(
                        "no such scene file, and no built-in scene of that name (built in: {}; \
                     `terrell scenes` lists them)",
                        builtin::SCENES
                            .iter()
                            .map(|s| s.name)
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ))
            }
            _ => Self::load_with(path, overrides),
        }
    }
}

/// Bytes of memory one byte of scene text may take once parsed: measured at 78 for an array of
/// one-digit numbers (`0,0,0,…`, the densest case; empty arrays and tables give 68), each
/// element a spanned TOML value.
const PARSED_BYTES_PER_SCENE_BYTE: u64 = 80;

/// A scene file too large to parse within the memory budget is refused before it is read.
fn check_scene_size(bytes: u64) -> std::result::Result<(), String> {
    crate::memory::check(
        &format!("parsing this scene file of {bytes} bytes"),
        bytes.saturating_mul(PARSED_BYTES_PER_SCENE_BYTE),
    )
}
