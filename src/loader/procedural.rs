//! Built-in objects echoing the thesis's world: a large ground plane, a lattice tower like the
//! Eiffel tower, a twisted tower like the Turning Torso, a hollow cube to fly through, and the
//! primitives (sphere, cuboid). Each generator returns a [`MeshData`] in object coordinates,
//! standing on y = 0 where that makes sense; no external files are needed.
//!
//! [`KINDS`] is the one table of these objects as a scene file names them: each kind's
//! parameters with their defaults and its default albedo. The loader reads defaults from it,
//! and `scenes/README.md` is tested against it.

/// How a parameter of an object kind defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fallback {
    /// This value.
    Value(f64),
    /// This multiple of another parameter of the same object (read before it).
    Times(f64, &'static str),
    /// No default: the key is required.
    Required,
}

/// A parameter of an object kind.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Param {
    pub key: &'static str,
    pub default: Fallback,
    /// The unit or kind of value, for the documentation ("" for lengths in scene units).
    pub unit: &'static str,
}

/// A kind of procedural object, as `[[table]]` in a scene file.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kind {
    pub table: &'static str,
    /// What it is, for the documentation.
    pub what: &'static str,
    pub params: &'static [Param],
    /// The albedo of its default material (linear RGB).
    pub albedo: [f32; 3],
}

const fn param(key: &'static str, default: Fallback, unit: &'static str) -> Param {
    Param { key, default, unit }
}

use Fallback::{Required, Times, Value};

/// Every procedural object kind, in the order the loader places them.
pub const KINDS: &[Kind] = &[
    Kind {
        table: "ground",
        what: "square plane at y = 0, texture coordinates in scene units",
        params: &[param("size", Value(2000.0), "")],
        albedo: [0.6, 0.6, 0.6],
    },
    Kind {
        table: "lattice_tower",
        what: "Eiffel-like lattice standing on y = 0",
        params: &[
            param("height", Value(300.0), ""),
            param("base", Times(0.4, "height"), ""),
            param("levels", Value(24.0), "storeys"),
        ],
        albedo: [0.45, 0.33, 0.22],
    },
    Kind {
        table: "twisted_tower",
        what: "Turning-Torso-like stack of twisted boxes",
        params: &[
            param("height", Value(190.0), ""),
            param("width", Times(0.16, "height"), ""),
            param("segments", Value(9.0), "boxes"),
            param("twist_deg", Value(90.0), "degrees"),
        ],
        albedo: [0.8, 0.8, 0.8],
    },
    Kind {
        table: "hollow_cube",
        what: "cube edges only, standing on y = 0",
        params: &[
            param("size", Value(40.0), ""),
            param("bar", Times(0.08, "size"), ""),
        ],
        albedo: [0.7, 0.15, 0.1],
    },
    Kind {
        table: "sphere",
        what: "tessellated sphere about the origin",
        params: &[
            param("radius", Required, ""),
            param("segments", Value(48.0), "latitude bands"),
        ],
        albedo: [0.6, 0.6, 0.6],
    },
    Kind {
        table: "cuboid",
        what: "axis-aligned box centred on the origin",
        params: &[param("size", Required, "[x, y, z]")],
        albedo: [0.6, 0.6, 0.6],
    },
    Kind {
        table: "clock",
        what: "clock face (a disc facing +Z) whose hand turns once per period of its own time",
        params: &[
            param("radius", Value(1.0), ""),
            param("period", Value(12.0), "s"),
        ],
        albedo: [0.85, 0.85, 0.85],
    },
];

/// The kind called `table`.
///
/// # Panics
/// If `table` is not in [`KINDS`] (a programming error: the loader names only listed kinds).
pub fn kind(table: &str) -> &'static Kind {
    KINDS
        .iter()
        .find(|k| k.table == table)
        .unwrap_or_else(|| panic!("{table} is not a procedural object kind"))
}

impl Kind {
    /// The default of parameter `key`, given the values of the parameters read before it.
    pub fn default_of(&self, key: &str, known: &[(&str, f64)]) -> Option<f64> {
        let p = self.params.iter().find(|p| p.key == key)?;
        match p.default {
            Value(v) => Some(v),
            Times(f, of) => known.iter().find(|(k, _)| *k == of).map(|(_, v)| f * v),
            Required => None,
        }
    }

    /// The parameters and their defaults as `scenes/README.md` lists them:
    /// `height (300), base (0.4 × height), levels (24)`.
    pub fn doc(&self) -> String {
        self.params
            .iter()
            .map(|p| match p.default {
                Value(v) => format!("{} ({v})", p.key),
                Times(f, of) => format!("{} ({f} × {of})", p.key),
                Required => format!("{} (required)", p.key),
            })
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The default albedo as a vector.
    pub fn albedo(&self) -> Vec3 {
        Vec3::from_array(self.albedo)
    }
}

use crate::world::geometry::MeshData;
use glam::{Quat, Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// A square plane of edge `size` at y = 0, facing +Y. Texture coordinates are (x, z) in
/// object units, so a checker of size 10 has 10-unit squares.
pub fn ground(size: f32) -> MeshData {
    let h = 0.5 * size;
    let mut m = MeshData::default();
    let corners = [
        Vec3::new(-h, 0.0, -h),
        Vec3::new(-h, 0.0, h),
        Vec3::new(h, 0.0, h),
        Vec3::new(h, 0.0, -h),
    ];
    for c in corners {
        m.positions.push(c);
        m.normals.push(Vec3::Y);
        m.uvs.push(Vec2::new(c.x, c.z));
    }
    m.indices = vec![[0, 1, 2], [0, 2, 3]];
    m
}

/// A UV sphere of `radius` centred on the origin with `bands` latitude bands and twice as many
/// longitude sectors; smooth normals, texture coordinates (longitude, latitude) in [0, 1].
pub fn sphere(radius: f32, bands: u32) -> MeshData {
    let bands = bands.max(2);
    let sectors = 2 * bands;
    let mut m = MeshData::default();
    for i in 0..=bands {
        let theta = PI * i as f32 / bands as f32;
        for j in 0..=sectors {
            let phi = TAU * j as f32 / sectors as f32;
            let n = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            );
            m.positions.push(n * radius);
            m.normals.push(n);
            m.uvs.push(Vec2::new(
                j as f32 / sectors as f32,
                i as f32 / bands as f32,
            ));
        }
    }
    let row = sectors + 1;
    for i in 0..bands {
        for j in 0..sectors {
            let (a, b) = (i * row + j, (i + 1) * row + j);
            if i > 0 {
                m.indices.push([a, b, a + 1]);
            }
            if i + 1 < bands {
                m.indices.push([a + 1, b, b + 1]);
            }
        }
    }
    m
}

/// A flat disc of `radius` in the z = 0 plane facing +Z, a fan of `sectors` triangles, with
/// texture coordinates on the unit disc (u, v) = (x, y)/radius (a clock face's coordinates).
pub fn disc(radius: f32, sectors: u32) -> MeshData {
    let sectors = sectors.max(3);
    let mut m = MeshData::default();
    m.positions.push(Vec3::ZERO);
    m.uvs.push(Vec2::ZERO);
    for j in 0..sectors {
        let phi = TAU * j as f32 / sectors as f32;
        let (s, c) = phi.sin_cos();
        m.positions.push(Vec3::new(c, s, 0.0) * radius);
        m.uvs.push(Vec2::new(c, s));
    }
    m.normals = vec![Vec3::Z; m.positions.len()];
    for j in 0..sectors {
        m.indices.push([0, 1 + j, 1 + (j + 1) % sectors]);
    }
    m
}

/// An axis-aligned box of full extents `size`, centred on the origin, with flat faces.
pub fn cuboid(size: Vec3) -> MeshData {
    let mut m = MeshData::default();
    push_box(&mut m, Vec3::ZERO, [Vec3::X, Vec3::Y, Vec3::Z], 0.5 * size);
    m
}

/// An Eiffel-like lattice tower of `height` and base width `base`, standing on y = 0: four legs
/// that curve inward, ring beams and X-bracing on every one of `levels` storeys, two platforms
/// and a spire.
pub fn lattice_tower(height: f32, base: f32, levels: u32) -> MeshData {
    let levels = levels.max(2);
    let lattice_top = 0.9 * height;
    // Half-width profile: the legs curve in like the Eiffel tower's (close to it at the platforms).
    let half_width = |s: f32| 0.5 * base * (0.05 + 0.95 * (1.0 - s).powf(2.4));
    let corner = |level: u32, k: usize| {
        let s = level as f32 / levels as f32;
        let w = half_width(s * lattice_top / height);
        let (sx, sz) = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)][k];
        Vec3::new(sx * w, s * lattice_top, sz * w)
    };
    let mut m = MeshData::default();
    for level in 0..levels {
        let s = level as f32 / levels as f32;
        let leg = base * (0.05 * (1.0 - s) + 0.008);
        let bar = 0.4 * leg;
        for k in 0..4 {
            let (a0, a1) = (corner(level, k), corner(level + 1, k));
            let (b0, b1) = (corner(level, (k + 1) % 4), corner(level + 1, (k + 1) % 4));
            push_beam(&mut m, a0, a1, leg);
            push_beam(&mut m, a1, b1, bar);
            push_beam(&mut m, a0, b1, 0.6 * bar);
            push_beam(&mut m, b0, a1, 0.6 * bar);
        }
    }
    // Platforms at about the Eiffel tower's first and second floors.
    for s in [0.19_f32, 0.39] {
        let y = s * height;
        let w = half_width(s) * 1.15;
        push_box(
            &mut m,
            Vec3::new(0.0, y, 0.0),
            [Vec3::X, Vec3::Y, Vec3::Z],
            Vec3::new(w, 0.006 * height, w),
        );
    }
    push_beam(
        &mut m,
        Vec3::new(0.0, lattice_top, 0.0),
        Vec3::new(0.0, height, 0.0),
        0.008 * base,
    );
    m
}

/// A Turning-Torso-like tower of `height` and `width`: `segments` pentagonal prisms stacked
/// with small gaps around a core, each turned so that the whole twists by `twist` radians.
pub fn twisted_tower(height: f32, width: f32, segments: u32, twist: f32) -> MeshData {
    let segments = segments.max(1);
    let pitch = height / segments as f32;
    let mut m = MeshData::default();
    for i in 0..segments {
        let angle = if segments > 1 {
            twist * i as f32 / (segments - 1) as f32
        } else {
            0.0
        };
        let rot = Quat::from_rotation_y(angle);
        // A pentagon with one long flat side: the floor plan of the Turning Torso's segments.
        let outline: Vec<Vec3> = (0..5)
            .map(|k| {
                let a = TAU * k as f32 / 5.0 + PI / 2.0;
                let r = if k == 0 { 0.62 } else { 0.5 };
                rot * Vec3::new(r * width * a.cos(), 0.0, r * width * a.sin())
            })
            .collect();
        let y0 = i as f32 * pitch + 0.06 * pitch;
        push_prism(&mut m, &outline, y0, y0 + 0.88 * pitch);
    }
    // The core, visible through the gaps between segments.
    push_box(
        &mut m,
        Vec3::new(0.0, 0.5 * height, 0.0),
        [Vec3::X, Vec3::Y, Vec3::Z],
        Vec3::new(0.18 * width, 0.5 * height, 0.18 * width),
    );
    m
}

/// A hollow cube of edge `size` standing on y = 0: only its twelve edges, as bars of thickness
/// `bar`, so the camera can fly through any face.
pub fn hollow_cube(size: f32, bar: f32) -> MeshData {
    let mut m = MeshData::default();
    let h = 0.5 * (size - bar);
    let centre = Vec3::new(0.0, 0.5 * size, 0.0);
    let axes = [Vec3::X, Vec3::Y, Vec3::Z];
    for axis in 0..3 {
        let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
        for (su, sv) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)] {
            let c = centre + axes[u] * (su * h) + axes[v] * (sv * h);
            let mut half = Vec3::splat(0.5 * bar);
            half[axis] = 0.5 * size;
            push_box(&mut m, c, axes, half);
        }
    }
    m
}

/// Appends a flat-shaded quad a, b, c, d (counter-clockwise seen from the front) with texture
/// coordinates spanning the unit square.
fn push_quad(m: &mut MeshData, [a, b, c, d]: [Vec3; 4]) {
    let n = (b - a).cross(d - a).normalize_or_zero();
    let base = m.positions.len() as u32;
    for (p, uv) in [a, b, c, d]
        .into_iter()
        .zip([Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y])
    {
        m.positions.push(p);
        m.normals.push(n);
        m.uvs.push(uv);
    }
    m.indices.push([base, base + 1, base + 2]);
    m.indices.push([base, base + 2, base + 3]);
}

/// Appends a box with centre `c`, orthonormal `axes` and half extents `half` along them.
fn push_box(m: &mut MeshData, c: Vec3, axes: [Vec3; 3], half: Vec3) {
    let [x, y, z] = [axes[0] * half.x, axes[1] * half.y, axes[2] * half.z];
    let p = |sx: f32, sy: f32, sz: f32| c + x * sx + y * sy + z * sz;
    let faces = [
        [
            p(1., -1., 1.),
            p(1., -1., -1.),
            p(1., 1., -1.),
            p(1., 1., 1.),
        ],
        [
            p(-1., -1., -1.),
            p(-1., -1., 1.),
            p(-1., 1., 1.),
            p(-1., 1., -1.),
        ],
        [
            p(-1., 1., 1.),
            p(1., 1., 1.),
            p(1., 1., -1.),
            p(-1., 1., -1.),
        ],
        [
            p(-1., -1., -1.),
            p(1., -1., -1.),
            p(1., -1., 1.),
            p(-1., -1., 1.),
        ],
        [
            p(-1., -1., 1.),
            p(1., -1., 1.),
            p(1., 1., 1.),
            p(-1., 1., 1.),
        ],
        [
            p(1., -1., -1.),
            p(-1., -1., -1.),
            p(-1., 1., -1.),
            p(1., 1., -1.),
        ],
    ];
    for f in faces {
        push_quad(m, f);
    }
}

/// Appends a square-section beam of `thickness` from `a` to `b`.
fn push_beam(m: &mut MeshData, a: Vec3, b: Vec3, thickness: f32) {
    let Some(along) = (b - a).try_normalize() else {
        return;
    };
    let hint = if along.y.abs() < 0.9 {
        Vec3::Y
    } else {
        Vec3::X
    };
    let side = along.cross(hint).normalize();
    let up = side.cross(along);
    let half = Vec3::new(0.5 * (b - a).length(), 0.5 * thickness, 0.5 * thickness);
    push_box(m, 0.5 * (a + b), [along, up, side], half);
}

/// Appends a vertical prism over the convex `outline` (points at y = 0), from `y0` to `y1`, with
/// flat side faces and caps. Surfaces are shaded double-sided, so the winding does not matter.
fn push_prism(m: &mut MeshData, outline: &[Vec3], y0: f32, y1: f32) {
    let n = outline.len();
    let lift = |p: Vec3, y: f32| Vec3::new(p.x, y, p.z);
    for k in 0..n {
        let (p, q) = (outline[k], outline[(k + 1) % n]);
        push_quad(m, [lift(p, y0), lift(q, y0), lift(q, y1), lift(p, y1)]);
    }
    for (y, normal) in [(y0, -Vec3::Y), (y1, Vec3::Y)] {
        let base = m.positions.len() as u32;
        for &p in outline {
            m.positions.push(lift(p, y));
            m.normals.push(normal);
            m.uvs.push(Vec2::new(p.x, p.z));
        }
        for k in 1..n as u32 - 1 {
            m.indices.push([base, base + k, base + k + 1]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generators_make_valid_meshes() {
        for (name, mesh) in [
            ("ground", ground(100.0)),
            ("sphere", sphere(1.0, 16)),
            ("cuboid", cuboid(Vec3::ONE)),
            ("lattice", lattice_tower(300.0, 120.0, 24)),
            ("twisted", twisted_tower(190.0, 30.0, 9, 1.57)),
            ("hollow", hollow_cube(40.0, 3.0)),
        ] {
            mesh.check().unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(mesh.triangle_count() > 0, "{name}");
        }
    }

    #[test]
    fn sphere_vertices_lie_on_the_sphere() {
        let s = sphere(2.5, 12);
        assert!(s.positions.iter().all(|p| (p.length() - 2.5).abs() < 1e-5));
        assert_eq!(s.triangle_count(), 2 * 24 * 12 - 2 * 24);
    }

    #[test]
    fn hollow_cube_leaves_the_centre_free() {
        let c = hollow_cube(10.0, 1.0);
        // Every vertex lies on the cube's boundary shell (at least one coordinate at the edge band).
        for p in &c.positions {
            let q = (*p - Vec3::new(0.0, 5.0, 0.0)).abs();
            let on_edge = [q.x, q.y, q.z].iter().filter(|&&v| v >= 4.0 - 1e-4).count() >= 2;
            assert!(on_edge, "{p}");
        }
    }
}

#[cfg(test)]
mod kind_table {
    use super::*;

    /// scenes/README.md lists every kind with the defaults of this table, word for word.
    #[test]
    fn the_scene_reference_lists_the_table() {
        let readme = include_str!("../../scenes/README.md");
        for k in KINDS {
            let line = format!("# [[{}]]: {}: {}", k.table, k.what, k.doc());
            assert!(readme.contains(&line), "scenes/README.md lacks {line:?}");
        }
    }

    /// A default that scales another parameter names one listed before it.
    #[test]
    fn scaled_defaults_refer_to_earlier_parameters() {
        for k in KINDS {
            for (i, p) in k.params.iter().enumerate() {
                if let Fallback::Times(_, of) = p.default {
                    assert!(
                        k.params[..i].iter().any(|q| q.key == of),
                        "{}.{} scales {of}, which is not read before it",
                        k.table,
                        p.key
                    );
                }
            }
        }
    }

    /// Every key of the table is a key of the scene file (which rejects unknown keys), and a
    /// file giving each of them loads.
    #[test]
    fn every_key_of_the_table_is_a_file_key() {
        for k in KINDS {
            let mut text = format!("[camera]\nposition = [0.0, 5.0, 50.0]\n[[{}]]\n", k.table);
            for p in k.params {
                let value = match (p.key, p.unit) {
                    (_, "[x, y, z]") => "[1.0, 2.0, 3.0]",
                    ("levels" | "segments", _) => "8",
                    ("bar", _) => "0.5",
                    _ => "4.0",
                };
                text += &format!("{} = {value}\n", p.key);
            }
            let loaded = crate::loader::Loaded::from_toml(&text, "t.toml", "t", ".".as_ref());
            assert!(
                loaded.is_ok(),
                "{}: {:?}",
                k.table,
                loaded.err().map(|e| e.to_string())
            );
        }
    }
}
