//! The view as a scene file: the scene's own file with its camera and observer replaced by
//! the view's, so that a view found interactively renders, studies and animates offline with
//! the same world. (The viewer's still goes through this file too, so the two cannot differ.)

use super::Viewer;
use crate::drivers::still;
use crate::error::{Error, Result};
use crate::output;
use glam::{DMat3, DQuat, EulerRot};
use std::path::Path;
use toml::{Table, Value};

fn numbers(v: &[f64]) -> Value {
    Value::Array(v.iter().map(|&x| Value::Float(x)).collect())
}

/// Yaw, pitch and roll in degrees of `m` (the scene file's `euler_deg`: Y, then X, then Z).
fn euler_deg(m: DMat3) -> [f64; 3] {
    let (yaw, pitch, roll) = DQuat::from_mat3(&m).to_euler(EulerRot::YXZ);
    [yaw.to_degrees(), pitch.to_degrees(), roll.to_degrees()]
}

/// Makes the relative path at `value` absolute, relative to `dir` (the scene file's folder),
/// so that the written file works from wherever it is put.
fn anchor(value: Option<&mut Value>, dir: &Path) {
    if let Some(Value::String(p)) = value
        && p != "builtin"
        && Path::new(p.as_str()).is_relative()
    {
        let absolute = std::path::absolute(dir.join(p.as_str())).unwrap_or(dir.join(p.as_str()));
        *p = absolute.to_string_lossy().into_owned();
    }
}

/// `source` (the scene file's text, named `file` in errors, in folder `dir`) with `[camera]`,
/// `[observer]` and `[effects]` set to the view of `viewer`; size, samples and everything
/// else are kept, and the files it names (glTF, sky maps, catalogues) are named absolutely.
pub fn scene_file(viewer: &Viewer, source: &str, file: &str, dir: &Path) -> Result<String> {
    let mut table: Table = source
        .parse()
        .map_err(|e| Error::file(file, format!("cannot be read back as TOML: {e}")))?;
    if let Some(Value::Table(sky)) = table.get_mut("sky") {
        anchor(sky.get_mut("path"), dir);
    }
    if let Some(Value::Table(stars)) = table.get_mut("stars") {
        anchor(stars.get_mut("catalogue"), dir);
    }
    if let Some(Value::Array(models)) = table.get_mut("gltf") {
        for model in models {
            if let Value::Table(model) = model {
                anchor(model.get_mut("path"), dir);
            }
        }
    }
    let shot = viewer.still_shot()?;
    let cam = shot.camera();
    let camera = table
        .entry("camera")
        .or_insert_with(|| Value::Table(Table::new()));
    if let Value::Table(camera) = camera {
        for key in ["look_at", "up", "euler_deg", "position", "time"] {
            camera.remove(key);
        }
        camera.insert("position".into(), numbers(&cam.position.to_array()));
        camera.insert(
            "euler_deg".into(),
            numbers(&euler_deg(cam.observer_from_camera)),
        );
        let seconds = shot.camera_time() / viewer.world().speed_of_light;
        camera.insert("time".into(), Value::Float(seconds));
    }
    let o = shot.observer();
    let mut observer = Table::new();
    if !o.is_identity() {
        observer.insert("direction".into(), numbers(&o.axis().to_array()));
        observer.insert("one_minus_beta".into(), Value::Float(o.one_minus_beta()));
    }
    table.insert("observer".into(), Value::Table(observer));
    let e = shot.effects();
    let effects = table
        .entry("effects")
        .or_insert_with(|| Value::Table(Table::new()));
    if let Value::Table(effects) = effects {
        for (key, on) in [
            ("aberration", e.aberration),
            ("headlight", e.headlight),
            ("doppler", e.doppler),
            ("light_travel_time", e.light_travel_time),
        ] {
            effects.insert(key.into(), Value::Boolean(on));
        }
    }
    let text = toml::to_string(&table)
        .map_err(|e| Error::file(file, format!("cannot be written back as TOML: {e}")))?;
    Ok(format!(
        "# The view found in `terrell view` of {file}: its camera, observer and effects.\n{text}"
    ))
}

/// Writes the view as `STEM.toml` (its [`scene_file`]) and renders that file as `terrell
/// render` does, at the scene's full size and samples, into `STEM.png` and `STEM.exr`; returns
/// the line to tell the user. The still is the file's render, so the two cannot differ.
pub fn write_still(
    viewer: &Viewer,
    source: &str,
    file: &str,
    dir: &Path,
    stem: &Path,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<String> {
    let toml = write_scene_file(viewer, source, file, dir, stem)?;
    let name = toml.display().to_string();
    let loaded = crate::loader::Loaded::from_toml(
        &std::fs::read_to_string(&toml).map_err(|e| Error::file(&toml, e.to_string()))?,
        &name,
        "view",
        dir,
    )?;
    let still = still::render(&loaded.world, &loaded.shot, progress)?;
    let (png, exr) = still::output_paths(stem);
    still::write(&loaded.world, &loaded.shot, &still, &png, &exr)?;
    Ok(format!(
        "{}, {} and {}: the view at {} × {}, {} spp",
        toml.display(),
        png.display(),
        exr.display(),
        still.film.width,
        still.film.height,
        loaded.shot.settings().spp
    ))
}

/// Writes the view's [`scene_file`] as `STEM.toml`; returns its path.
pub fn write_scene_file(
    viewer: &Viewer,
    source: &str,
    file: &str,
    dir: &Path,
    stem: &Path,
) -> Result<std::path::PathBuf> {
    let text = scene_file(viewer, source, file, dir)?;
    let mut toml = stem.as_os_str().to_owned();
    toml.push(".toml");
    let toml = std::path::PathBuf::from(toml);
    output::write_text(&toml, &text)?;
    Ok(toml)
}
