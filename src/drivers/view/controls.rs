//! The viewer's keys, as data: one table gives both what a key does and the help overlay's
//! lines, so the two cannot disagree. The window layer only translates its key codes into
//! [`Key`]s; everything after that is here and in [`super::Viewer::input`], testable without a
//! display.

/// The keys the viewer knows (the window layer maps its own codes to these).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Key {
    W,
    A,
    S,
    D,
    Q,
    E,
    Plus,
    Minus,
    Space,
    Aberration,
    Headlight,
    Doppler,
    LightTravel,
    Back,
    Ahead,
    Slower,
    Faster,
    Journey,
    Technique,
    TechniqueBack,
    Split,
    ScrubBack,
    ScrubForward,
    Still,
    SceneFile,
    Help,
    Escape,
}

/// What a key does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Action {
    /// While held: turn the heading (yaw, pitch), radians per second.
    Steer(f64, f64),
    /// One speed step faster (+1) or slower (−1).
    Speed(i32),
    /// Start or stop the clock (flight and the world's motion).
    Pause,
    Toggle(Effect),
    /// Look straight back, or ahead again.
    LookBack,
    LookAhead,
    /// Multiply the flight rate (the slowed speed of light).
    Rate(f64),
    /// Play the scene's journey from the start (or stop playing it).
    Journey,
    /// Show the next (+1) or the previous (−1) emulated technique (ground truth, vertex morph,
    /// cube maps).
    Technique(i32),
    /// Split screen: ground truth | technique | FLIP error map.
    Split,
    /// Move the journey's clock by this many seconds.
    Scrub(f64),
    /// Write the view as PNG and EXR at the scene's full quality.
    Still,
    /// Write the view's camera and observer as a scene file.
    SceneFile,
    Help,
    Quit,
}

/// The relativistic effects a key toggles.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Effect {
    Aberration,
    Headlight,
    Doppler,
    LightTravelTime,
}

use super::flight::TURN_RATE;

/// Every key: what it does, the key as the help shows it, and what the help says.
pub const CONTROLS: &[(Key, Action, &str, &str)] = &[
    (
        Key::A,
        Action::Steer(TURN_RATE, 0.0),
        "A / D",
        "steer left / right (heading)",
    ),
    (Key::D, Action::Steer(-TURN_RATE, 0.0), "", ""),
    (
        Key::Q,
        Action::Steer(0.0, -TURN_RATE),
        "Q / E",
        "steer down / up (heading)",
    ),
    (Key::E, Action::Steer(0.0, TURN_RATE), "", ""),
    (
        Key::W,
        Action::Speed(1),
        "W / S, + / -, wheel",
        "thrust: faster / slower (0.9, 0.99, ...)",
    ),
    (Key::S, Action::Speed(-1), "", ""),
    (Key::Plus, Action::Speed(1), "", ""),
    (Key::Minus, Action::Speed(-1), "", ""),
    (
        Key::Space,
        Action::Pause,
        "Space",
        "start / stop the clock (fly, or hover and refine)",
    ),
    (
        Key::Back,
        Action::LookBack,
        "B / V, mouse drag",
        "look back / ahead; drag to look around",
    ),
    (Key::Ahead, Action::LookAhead, "", ""),
    (
        Key::Aberration,
        Action::Toggle(Effect::Aberration),
        "1 2 3 4",
        "aberration, headlight, Doppler, light-travel time",
    ),
    (Key::Headlight, Action::Toggle(Effect::Headlight), "", ""),
    (Key::Doppler, Action::Toggle(Effect::Doppler), "", ""),
    (
        Key::LightTravel,
        Action::Toggle(Effect::LightTravelTime),
        "",
        "",
    ),
    (
        Key::Slower,
        Action::Rate(0.5),
        ", / .",
        "speed of light (flight pace): halve / double",
    ),
    (Key::Faster, Action::Rate(2.0), "", ""),
    (
        Key::Journey,
        Action::Journey,
        "J, [ / ]",
        "play the journey; scrub 1 s back / forward",
    ),
    (Key::ScrubBack, Action::Scrub(-1.0), "", ""),
    (
        Key::Technique,
        Action::Technique(1),
        "T / Shift+T",
        "next / previous: ground truth, vertex morph, cube maps",
    ),
    (Key::TechniqueBack, Action::Technique(-1), "", ""),
    (
        Key::Split,
        Action::Split,
        "Tab",
        "split: ground truth | technique | FLIP error map",
    ),
    (Key::ScrubForward, Action::Scrub(1.0), "", ""),
    (
        Key::Still,
        Action::Still,
        "P",
        "write PNG + EXR at full quality",
    ),
    (
        Key::SceneFile,
        Action::SceneFile,
        "O",
        "write this view as a scene file",
    ),
    (Key::Help, Action::Help, "H", "this help"),
    (Key::Escape, Action::Quit, "Esc", "quit"),
];

/// What `key` does.
pub fn action(key: Key) -> Action {
    CONTROLS
        .iter()
        .find(|c| c.0 == key)
        .map(|c| c.1)
        .unwrap_or(Action::Help)
}

/// The help overlay's lines: each key group and what it does.
pub fn help_lines() -> Vec<String> {
    let width = CONTROLS.iter().map(|c| c.2.len()).max().unwrap_or(0);
    CONTROLS
        .iter()
        .filter(|c| !c.2.is_empty())
        .map(|c| format!("{:width$}  {}", c.2, c.3))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_has_one_action_and_the_help_names_every_group() {
        for (i, c) in CONTROLS.iter().enumerate() {
            assert!(
                CONTROLS[..i].iter().all(|d| d.0 != c.0),
                "{:?} is bound twice",
                c.0
            );
        }
        let help = help_lines().join("\n");
        for words in [
            "steer",
            "thrust",
            "clock",
            "look back",
            "Doppler",
            "journey",
            "quit",
        ] {
            assert!(help.contains(words), "the help lacks {words:?}");
        }
        assert_eq!(action(Key::Plus), Action::Speed(1));
        assert_eq!(action(Key::Escape), Action::Quit);
    }
}
