//! Scenes embedded in the binary, so `terrell render towers` works from any folder and
//! `cargo run --release` needs no file at all. They are the procedural scenes of `scenes/`
//! (which need no external assets); the files there are the same text.

/// An embedded scene: its name, what it shows (for `terrell scenes`) and its TOML source.
pub struct Builtin {
    pub name: &'static str,
    pub about: &'static str,
    pub source: &'static str,
}

/// `scenes/NAME.toml`, embedded, with what it shows.
macro_rules! scene {
    ($name:literal, $about:literal) => {
        Builtin {
            name: $name,
            about: $about,
            source: include_str!(concat!("../../scenes/", $name, ".toml")),
        }
    };
}

/// Every embedded scene; the first is the default.
pub const SCENES: &[Builtin] = &[
    scene!(
        "default",
        "the thesis's world (towers, a hollow cube) approached at 0.6c"
    ),
    scene!("towers", "the two towers passed diagonally at a distance"),
    scene!("hollow-cube", "through the hollow cube at γ = 3"),
    scene!(
        "grid-flight",
        "slow light (30 m/s): gliding over a grid at 5/6 of it"
    ),
    scene!(
        "stars",
        "8,874 real stars, flying toward Orion at 0.9c, every effect on"
    ),
    scene!(
        "passing",
        "a sphere and a cube passing a camera at rest, 0 to 0.99c"
    ),
    scene!(
        "compare-plane",
        "the thesis's figs. 5.6/5.7: a textured plane at 0.96c"
    ),
    scene!(
        "compare-tower",
        "the thesis's figs. 5.4/5.5: the tower close up at 0.95c"
    ),
    scene!(
        "compare-tower-wide",
        "the thesis's figs. 5.8–5.10: the tower at 0.98c, 3:1"
    ),
    scene!(
        "compare-hollow-cube",
        "the thesis's fig. 8.3: inside the hollow cube at 0.99c"
    ),
    scene!(
        "journey-towers",
        "a journey: from rest to 0.99c through the thesis's world"
    ),
    scene!(
        "journey-views",
        "the same journey three ways: ahead, behind, from the road"
    ),
    scene!(
        "journey-stars",
        "a journey at one g toward Orion until γ = 100"
    ),
    scene!("lamps", "line and tabulated lamps, one moving at 0.5c"),
];

/// The source of the embedded scene called `name`.
pub fn source(name: &str) -> Option<&'static str> {
    SCENES.iter().find(|s| s.name == name).map(|s| s.source)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Names are unique; every scene says what it shows in a line.
    #[test]
    fn every_builtin_scene_is_named_once_and_described() {
        for s in SCENES {
            assert_eq!(SCENES.iter().filter(|o| o.name == s.name).count(), 1);
            assert!((10..=70).contains(&s.about.chars().count()), "{}", s.name);
        }
    }
}
