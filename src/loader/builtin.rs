//! Scenes embedded in the binary, so `terrell render towers` works from any folder and
//! `cargo run --release` needs no file at all. They are the procedural scenes of `scenes/`
//! (which need no external assets); the files there are the same text.

/// (name, TOML source) of every embedded scene; the first is the default.
pub const SCENES: &[(&str, &str)] = &[
    ("default", include_str!("../../scenes/default.toml")),
    ("towers", include_str!("../../scenes/towers.toml")),
    ("hollow-cube", include_str!("../../scenes/hollow-cube.toml")),
    ("grid-flight", include_str!("../../scenes/grid-flight.toml")),
    ("stars", include_str!("../../scenes/stars.toml")),
    ("passing", include_str!("../../scenes/passing.toml")),
    (
        "compare-plane",
        include_str!("../../scenes/compare-plane.toml"),
    ),
    (
        "compare-tower",
        include_str!("../../scenes/compare-tower.toml"),
    ),
    (
        "compare-tower-wide",
        include_str!("../../scenes/compare-tower-wide.toml"),
    ),
    (
        "compare-hollow-cube",
        include_str!("../../scenes/compare-hollow-cube.toml"),
    ),
    (
        "journey-towers",
        include_str!("../../scenes/journey-towers.toml"),
    ),
    (
        "journey-views",
        include_str!("../../scenes/journey-views.toml"),
    ),
    (
        "journey-stars",
        include_str!("../../scenes/journey-stars.toml"),
    ),
    ("lamps", include_str!("../../scenes/lamps.toml")),
];

/// The source of the embedded scene called `name`.
pub fn source(name: &str) -> Option<&'static str> {
    SCENES.iter().find(|(n, _)| *n == name).map(|(_, s)| *s)
}
