//! `terrell assemble`: a still's tiles merged, or what of them is done and missing.

use super::overrides;
use crate::cli::AssembleArgs;
use std::path::PathBuf;
use terrell::drivers::still;
use terrell::{Error, Loaded};

/// `terrell assemble`: the tiles of OUT into OUT.png and OUT.exr, or (`--status`) what is
/// done and missing.
pub(crate) fn assemble(a: &AssembleArgs) -> Result<(), Error> {
    let args = &a.render;
    let p = &args.progressive;
    if args.tile.is_some()
        || args.pixel_bounds.is_some()
        || p.time_limit.is_some()
        || p.checkpoint.is_some()
    {
        return Err(Error::Option {
            option: "assemble",
            message: "takes the options the tiles were rendered with (--adaptive among \
                      them), but not --tile, --pixel-bounds, --time-limit or --checkpoint"
                .into(),
        });
    }
    let Loaded { world, shot, .. } = Loaded::open_with(&args.scene, &overrides(args))?;
    let stem = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from("renders").join(&world.name));
    if a.status {
        let tiles = terrell::drivers::tiles::status(&world, &shot, &stem, p.adaptive, a.tiles)?;
        let cam = shot.camera();
        println!("{}", tiles.line(&stem, (cam.width, cam.height)));
        return Ok(());
    }
    let image = terrell::drivers::tiles::assemble(&world, &shot, &stem, p.adaptive)?;
    let (png, exr) = still::output_paths(&stem);
    still::write(&world, &shot, &image, &png, &exr)?;
    eprintln!(
        "{} and {}: {}×{}, {} spp{}",
        png.display(),
        exr.display(),
        image.film.width,
        image.film.height,
        shot.settings().spp,
        image.note
    );
    Ok(())
}
