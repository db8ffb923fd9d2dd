//! `terrell view`: the scene in a window (the window itself is `crate::window`).

use crate::cli;
use terrell::Error;

/// `terrell view`: the scene in a window.
#[cfg(feature = "view")]
pub(crate) fn view(args: &cli::ViewArgs) -> Result<(), Error> {
    use std::path::PathBuf;
    use terrell::drivers::view::{self, Request, Viewer};
    use terrell::{Loaded, Overrides};
    let overrides = Overrides {
        spp: args.spp,
        ..Overrides::default()
    };
    let Loaded {
        world,
        shot,
        journey,
        warnings,
        ..
    } = Loaded::open_with(&args.scene, &overrides)?;
    for w in &warnings {
        eprintln!("warning: {w}");
    }
    // The scene's text and folder, for the scene files and stills the view writes.
    let path = std::path::Path::new(&args.scene);
    let (source, dir) = match terrell::loader::builtin::source(&args.scene) {
        Some(text) if !path.exists() => (text.to_string(), PathBuf::from(".")),
        _ => (
            std::fs::read_to_string(path).map_err(|e| Error::file(path, e.to_string()))?,
            path.parent().map_or(PathBuf::from("."), PathBuf::from),
        ),
    };
    let cam = shot.camera();
    let width = args.width.unwrap_or(cam.width.min(960));
    let height = args
        .height
        .unwrap_or(((width as f64 / cam.aspect()).round() as u32).max(1));
    let mut viewer = Viewer::new(&world, &shot, journey.as_ref(), (width, height))?;
    if let Some(scale) = args.scale {
        if !(scale > 0.0 && scale <= 1.0) {
            return Err(Error::Option {
                option: "--scale",
                message: format!(
                    "must be a fraction in (0, 1] of the window's side, found {scale}"
                ),
            });
        }
        viewer.adapt = false;
        viewer.set_scale(scale);
    }
    let mut count = 0;
    let mut request = |r: Request, v: &Viewer| -> Result<String, Error> {
        count += 1;
        let stem = args.output.join(format!("view-{}-{count}", world.name));
        match r {
            Request::Still => view::write_still(v, &source, &args.scene, &dir, &stem, &|_, _| {}),
            _ => view::write_scene_file(v, &source, &args.scene, &dir, &stem)
                .map(|p| format!("{}: the view as a scene file", p.display())),
        }
    };
    let title = format!("terrell view: {}", world.name);
    crate::window::run(
        &mut viewer,
        &title,
        args.latency_log.as_deref(),
        &mut request,
    )
}

#[cfg(not(feature = "view"))]
pub(crate) fn view(_: &cli::ViewArgs) -> Result<(), Error> {
    Err(Error::Option {
        option: "view",
        message: "this terrell was built without the viewer (feature \"view\")".into(),
    })
}
