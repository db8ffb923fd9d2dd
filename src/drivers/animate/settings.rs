//! The settings a folder's frames were rendered with, recorded beside them, so that a resumed
//! run never mixes its frames with frames of other settings (another size, sample count,
//! seed, effect, edited scene or journey): it refuses, in one line that names what changed,
//! or with `--force` clears the old frames and starts again.

use crate::error::{Error, Result};
use crate::journey::Journey;
use crate::shot::Shot;
use crate::world::World;
use crate::world::digest::Digest;
use std::path::Path;

/// The file beside the frames that records their settings, one `key = value` per line.
pub const SETTINGS_FILE: &str = "frames.settings";

/// Keys of the EXR metadata that are not settings of the pixels (a later terrell that renders
/// the same scene the same way may resume).
const NOT_SETTINGS: &[&str] = &["renderer"];

/// Every setting that changes a frame's pixels, one `key = value` per line.
pub fn record(world: &World, base: &Shot, journey: &Journey) -> String {
    let mut text = String::new();
    for (key, value) in super::super::metadata(world, base) {
        if !NOT_SETTINGS.contains(&key.as_str()) {
            text.push_str(&format!("{key} = {value}\n"));
        }
    }
    text.push_str(&format!("world.digest = {}\n", world.digest()));
    text.push_str(&format!("journey.digest = {}\n", Digest::of_debug(journey)));
    text
}

/// Makes `dir` the home of frames rendered with `record`: a folder with no frames, or whose
/// frames have the same settings, is taken as it is. A folder whose frames have other (or
/// unrecorded) settings is refused, or with `force` cleared of its frames, sheet and videos.
pub fn claim(dir: &Path, record: &str, force: bool) -> Result<()> {
    let path = dir.join(SETTINGS_FILE);
    let old = std::fs::read_to_string(&path).ok();
    if old.as_deref() == Some(record) {
        return Ok(());
    }
    let frames = outputs(dir);
    if !frames.is_empty() {
        if !force {
            let why = match &old {
                Some(old) => format!("of a run with other settings ({})", changes(old, record)),
                None => format!("with no record of their settings ({SETTINGS_FILE})"),
            };
            return Err(Error::file(
                dir,
                format!(
                    "holds {} files (frames, sheet, video) {why}: pass --force to render them \
                     again with these settings, or choose another --output",
                    frames.len()
                ),
            ));
        }
        for f in &frames {
            std::fs::remove_file(f)
                .map_err(|e| Error::file(f, format!("cannot remove the old frame: {e}")))?;
        }
    }
    crate::output::write_text(&path, record)
}

/// The frames, sheet and videos in `dir` (what a run of other settings leaves behind).
fn outputs(dir: &Path) -> Vec<std::path::PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut found: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
            let ext = p.extension().and_then(|e| e.to_str()).unwrap_or("");
            (name.starts_with("frame_") && (ext == "png" || ext == "exr"))
                || name == "sheet.png"
                || ext == "mp4"
        })
        .collect();
    found.sort();
    found
}

/// The settings that differ between two records, as `key old → new`, the first three.
fn changes(old: &str, new: &str) -> String {
    let pairs = |text: &str| -> Vec<(String, String)> {
        text.lines()
            .filter_map(|l| l.split_once(" = "))
            .map(|(k, v)| (k.to_owned(), v.to_owned()))
            .collect()
    };
    let (old, new) = (pairs(old), pairs(new));
    let mut diffs = Vec::new();
    for (key, value) in &new {
        match old.iter().find(|(k, _)| k == key) {
            Some((_, was)) if was != value => diffs.push(format!("{key} {was} → {value}")),
            None => diffs.push(format!("{key} (new) {value}")),
            _ => {}
        }
    }
    for (key, _) in old.iter().filter(|(k, _)| !new.iter().any(|(n, _)| n == k)) {
        diffs.push(format!("{key} (no longer set)"));
    }
    let more = diffs.len().saturating_sub(3);
    diffs.truncate(3);
    let mut text = diffs.join(", ");
    if more > 0 {
        text.push_str(&format!(" and {more} more"));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::changes;

    #[test]
    fn changes_name_the_keys_that_differ() {
        let old = "width = 640\nheight = 360\nspp = 4\n";
        let new = "width = 320\nheight = 360\nspp = 16\nseed = 1\n";
        assert_eq!(
            changes(old, new),
            "width 640 → 320, spp 4 → 16, seed (new) 1"
        );
    }
}
