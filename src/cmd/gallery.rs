//! `terrell gallery`: scenes at several speeds, tiled.

use crate::cli;
use terrell::{Error, Overrides};

pub(crate) fn gallery(args: &cli::GalleryArgs) -> Result<(), Error> {
    let g = terrell::drivers::gallery::Gallery {
        scenes: args.scenes.clone(),
        betas: args.betas.clone(),
        base: Overrides {
            width: Some(args.width),
            height: Some(args.height),
            spp: Some(args.spp),
            ..args.look.overrides()
        },
        out_dir: args.out.clone(),
        tag: args.tag.clone(),
    };
    g.render(&|p| eprintln!("{}", p.display()))?;
    Ok(())
}
