//! Scene files built in code: the tests' scenes say what they contain (a camera, an object
//! that moves, a sky) instead of repeating TOML text.

use std::fmt::Write as _;
use terrell::Loaded;

/// A scene file under construction. Tables keep the order they are added in; each object is
/// its own `[[kind]]` table.
#[derive(Clone, Debug, Default)]
pub struct SceneText {
    top: String,
    camera: String,
    tables: Vec<(String, String)>,
    objects: String,
}

impl SceneText {
    /// A camera at the origin looking along −Z (with +Y up).
    pub fn looking_down_z() -> Self {
        SceneText::default()
            .camera("position", "[0, 0, 0]")
            .camera("look_at", "[0, 0, -1]")
    }

    /// A top-level key (before any table), e.g. `speed_of_light`.
    pub fn top(mut self, key: &str, value: impl std::fmt::Display) -> Self {
        let _ = writeln!(self.top, "{key} = {value}");
        self
    }

    /// A key of `[camera]`.
    pub fn camera(mut self, key: &str, value: impl std::fmt::Display) -> Self {
        let _ = writeln!(self.camera, "{key} = {value}");
        self
    }

    /// A key of the table `table` (`render`, `effects`, `observer`, `sky`, ...).
    pub fn set(mut self, table: &str, key: &str, value: impl std::fmt::Display) -> Self {
        let line = format!("{key} = {value}\n");
        match self.tables.iter_mut().find(|(t, _)| t == table) {
            Some((_, body)) => body.push_str(&line),
            None => self.tables.push((table.to_owned(), line)),
        }
        self
    }

    /// An object `[[kind]]` with these `key = value` lines.
    pub fn object(mut self, kind: &str, lines: &[(&str, String)]) -> Self {
        let _ = writeln!(self.objects, "[[{kind}]]");
        for (k, v) in lines {
            let _ = writeln!(self.objects, "{k} = {v}");
        }
        self
    }

    /// A sphere of `radius` and `segments` latitude bands at `position`, moving with
    /// `motion` (the inside of the `motion = { … }` table) if given.
    pub fn sphere(
        self,
        radius: f64,
        segments: u32,
        position: [f64; 3],
        motion: Option<&str>,
    ) -> Self {
        let mut lines = vec![
            ("radius", radius.to_string()),
            ("segments", segments.to_string()),
            (
                "transform",
                format!("{{ position = {} }}", vector(position)),
            ),
        ];
        if let Some(m) = motion {
            lines.push(("motion", format!("{{ {m} }}")));
        }
        self.object("sphere", &lines)
    }

    /// The scene file's text.
    pub fn text(&self) -> String {
        let mut s = self.top.clone();
        let _ = write!(s, "[camera]\n{}", self.camera);
        for (table, body) in &self.tables {
            let _ = write!(s, "[{table}]\n{body}");
        }
        s + &self.objects
    }

    /// The scene loaded (relative paths against the project root); panics on an error.
    pub fn load(&self) -> Loaded {
        super::scene(&self.text())
    }
}

/// `[x, y, z]` as TOML.
pub fn vector(v: [f64; 3]) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

#[test]
fn a_built_scene_is_the_text_it_stands_for() {
    let built = SceneText::looking_down_z()
        .top("speed_of_light", 1.0)
        .camera("width", 8)
        .set("render", "spp", 1)
        .set("render", "sky_samples", 0)
        .sphere(
            2.0,
            16,
            [0.0, 0.0, -5.0],
            Some("beta = 0.5, direction = [1, 0, 0]"),
        )
        .text();
    assert_eq!(
        built,
        "speed_of_light = 1\n[camera]\nposition = [0, 0, 0]\nlook_at = [0, 0, -1]\nwidth = 8\n\
         [render]\nspp = 1\nsky_samples = 0\n[[sphere]]\nradius = 2\nsegments = 16\n\
         transform = { position = [0, 0, -5] }\nmotion = { beta = 0.5, direction = [1, 0, 0] }\n"
    );
}
