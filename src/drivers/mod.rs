//! The drivers: each makes shots of a [`World`] and does something with the films — render a
//! still ([`still`]), a journey ([`animate`]), a gallery of speeds ([`gallery`]), a comparison of
//! the emulated techniques ([`compare`], with its [`metrics`]), a study of what accuracy costs
//! ([`study`]). None changes the world; the binary is a thin layer over them. The lab —
//! compare, metrics, study, with their image-metric and plotting crates — is the feature `lab`.

pub mod animate;
#[cfg(feature = "lab")]
pub mod compare;
pub mod gallery;
#[cfg(feature = "lab")]
pub mod metrics;
#[cfg(feature = "lab")]
pub mod pareto;
#[cfg(feature = "lab")]
pub mod plot;
pub mod spectra;
pub mod still;
#[cfg(feature = "lab")]
pub mod study;
pub mod task;
pub mod tiles;
#[cfg(feature = "lab")]
pub mod timing;
pub mod view;

use crate::shot::Shot;
use crate::world::World;

/// The parameters that reproduce an image, for the EXR header and reports.
pub fn metadata(world: &World, shot: &Shot) -> Vec<(String, String)> {
    let b = shot.observer();
    let c = shot.camera();
    let e = shot.effects();
    let settings = shot.settings();
    [
        ("scene", world.name.clone()),
        ("renderer", format!("terrell {}", env!("CARGO_PKG_VERSION"))),
        ("width", c.width.to_string()),
        ("height", c.height.to_string()),
        ("spp", settings.spp.to_string()),
        ("seed", settings.seed.to_string()),
        (
            "fov_deg",
            format!("{}", 2.0 * c.tan_half_fov.atan().to_degrees()),
        ),
        ("camera.position", format!("{:?}", c.position.to_array())),
        ("observer.beta", format!("{:.17e}", b.beta())),
        (
            "observer.one_minus_beta",
            format!("{:.17e}", b.one_minus_beta()),
        ),
        ("observer.gamma", format!("{:.17e}", b.gamma())),
        ("observer.rapidity", format!("{:.17e}", b.rapidity())),
        // At rest the boost has no axis of its own: the direction the scene moves along
        // then is where the camera looks (the default direction of motion).
        (
            "observer.direction",
            format!(
                "{:?}",
                if b.is_identity() {
                    (-c.observer_from_camera.z_axis).to_array()
                } else {
                    b.axis().to_array()
                }
            ),
        ),
        ("speed_of_light", format!("{}", world.speed_of_light)),
        ("effects.aberration", e.aberration.to_string()),
        ("effects.headlight", e.headlight.to_string()),
        (
            "effects.headlight_model",
            format!("{:?}", e.headlight_model),
        ),
        ("effects.doppler", e.doppler.to_string()),
        ("wavelengths", settings.wavelengths.to_string()),
        ("shading", format!("{:?}", settings.shading)),
        ("sky_samples", settings.sky_samples.to_string()),
        ("max_bounces", settings.max_bounces.to_string()),
        ("filter", format!("{:?}", settings.filter)),
        ("clamp", format!("{:?}", settings.clamp)),
        ("effects.light_travel_time", e.light_travel_time.to_string()),
        (
            "colour",
            "linear sRGB primaries (D65), world-frame radiance unless headlight".into(),
        ),
        ("triangles", world.triangle_count().to_string()),
        (
            "camera.time",
            format!("{:.17e}", shot.camera_time() / world.speed_of_light),
        ),
        ("moving_objects", world.movers.len().to_string()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect()
}
