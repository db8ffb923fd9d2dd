//! glTF 2.0 geometry and base colours (via the `gltf` crate): the node hierarchy with its
//! transforms, indexed and non-indexed triangle primitives, vertex normals, texture coordinate
//! set 0, base colour factor and texture (sRGB, decoded to linear), roughness, metallic and
//! emissive factors. glTF is Y-up, right-handed, in metres, like terrell's world.

use super::material::{Albedo, Material, Texture, Wrap};
use crate::color::srgb8_table;
use crate::geometry::{MeshData, WorldBuilder};
use glam::{Affine3A, Mat4, Vec2, Vec3};
use std::collections::HashMap;
use std::path::Path;

/// Deepest node hierarchy accepted (real files have a handful of levels).
const MAX_NODE_DEPTH: usize = 256;

/// Loads every triangle primitive of the file's default scene into `world`, placed with
/// `world_from_file`, as object `object`. Returns warnings about what was skipped.
pub fn load_into(
    world: &mut WorldBuilder,
    path: &Path,
    world_from_file: Affine3A,
    object: u32,
) -> Result<Vec<String>, String> {
    precheck(path)?;
    // The gltf crate can still panic on malformed data we do not pre-check (its reader has
    // `unreachable!()` arms); such a panic becomes this error.
    quiet_catch(|| load_checked(world, path, world_from_file, object))
        .map_err(|_| "the glTF importer failed on malformed data in this file".to_owned())?
}

fn load_checked(
    world: &mut WorldBuilder,
    path: &Path,
    world_from_file: Affine3A,
    object: u32,
) -> Result<Vec<String>, String> {
    let (doc, buffers, images) = gltf::import(path).map_err(describe)?;
    let mut loader = Loader {
        world,
        buffers: &buffers,
        images: &images,
        materials: HashMap::new(),
        textures: HashMap::new(),
        object,
        warnings: Vec::new(),
        triangles: 0,
    };
    let scene = doc
        .default_scene()
        .or_else(|| doc.scenes().next())
        .ok_or("the file contains no scene")?;
    for node in scene.nodes() {
        loader.node(&node, Mat4::from(world_from_file), &mut Vec::new())?;
    }
    if loader.triangles == 0 {
        return Err("the file's scene contains no triangles".into());
    }
    Ok(loader.warnings)
}

/// Checks made on the raw JSON before the `gltf` crate validates the file: the references its
/// validation follows without bounds checks (a primitive's attribute or index accessor past the
/// end of `accessors` panics inside gltf-json 1.4.1: found by `tests/fuzz.rs`), and the files
/// the model refers to. A model may use buffers and images beside it (or embedded), but not
/// files outside its own folder: a downloaded model should not make the renderer read
/// `/etc/passwd` or `../../secrets`.
fn precheck(path: &Path) -> Result<(), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let gltf = gltf::Gltf::from_slice_without_validation(&bytes).map_err(describe)?;
    let root = gltf.document.as_json();
    let accessors = root.accessors.len();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            for index in prim.attributes.values().chain(prim.indices.iter()) {
                if index.value() >= accessors {
                    return Err(format!(
                        "mesh {m} primitive {p} refers to accessor {}, but the file has {accessors}",
                        index.value()
                    ));
                }
            }
        }
    }
    let uris = root.buffers.iter().filter_map(|b| b.uri.as_deref());
    let uris = uris.chain(root.images.iter().filter_map(|i| i.uri.as_deref()));
    for uri in uris {
        if uri.starts_with("data:") {
            continue;
        }
        // Undo the percent-encoding of the characters that matter here.
        let decoded = uri
            .to_ascii_lowercase()
            .replace("%2e", ".")
            .replace("%2f", "/")
            .replace("%5c", "\\");
        let escapes = decoded.contains(':')
            || decoded.starts_with('/')
            || decoded.starts_with('\\')
            || decoded.split(['/', '\\']).any(|part| part == "..");
        if escapes {
            return Err(format!(
                "refers to {uri:?}, outside the model's folder; a glTF file may only use files beside it"
            ));
        }
    }
    Ok(())
}

/// Runs `f`, turning a panic into `Err` without printing it: the last line of defence against
/// panics inside the `gltf` crate on malformed files (our own code returns errors). Panics
/// elsewhere, on any thread, still reach the previous hook unchanged.
fn quiet_catch<T>(f: impl FnOnce() -> T) -> std::thread::Result<T> {
    use std::cell::Cell;
    use std::sync::Once;
    thread_local!(static QUIET: Cell<bool> = const { Cell::new(false) });
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if !QUIET.with(Cell::get) {
                previous(info);
            }
        }));
    });
    QUIET.with(|q| q.set(true));
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
    QUIET.with(|q| q.set(false));
    result
}

/// The element types the reader expects (it panics on others): f32 VEC3 positions and
/// normals, VEC2 texture coordinates, unsigned scalar indices.
fn check_types(prim: &gltf::Primitive) -> Result<(), String> {
    use gltf::Semantic;
    use gltf::accessor::{DataType as T, Dimensions as Dim};
    for (semantic, a) in prim.attributes() {
        let ok = match semantic {
            Semantic::Positions | Semantic::Normals => {
                a.data_type() == T::F32 && a.dimensions() == Dim::Vec3
            }
            Semantic::TexCoords(_) => {
                matches!(a.data_type(), T::F32 | T::U8 | T::U16) && a.dimensions() == Dim::Vec2
            }
            _ => true,
        };
        if !ok {
            return Err(format!(
                "attribute {semantic:?} has elements of type {:?} {:?}, which glTF does not allow",
                a.data_type(),
                a.dimensions()
            ));
        }
    }
    if let Some(a) = prim.indices() {
        if !(matches!(a.data_type(), T::U8 | T::U16 | T::U32) && a.dimensions() == Dim::Scalar) {
            return Err(format!(
                "indices have elements of type {:?} {:?}; glTF requires unsigned integer scalars",
                a.data_type(),
                a.dimensions()
            ));
        }
    }
    Ok(())
}

/// An accessor must fit in its buffer view: the reader would otherwise silently yield nothing.
fn check_accessor(a: &gltf::Accessor) -> Result<(), String> {
    let Some(view) = a.view() else {
        return Ok(()); // sparse-only accessors read as zeros
    };
    let element = a.size() as u64;
    let stride = view.stride().map_or(element, |s| s as u64);
    let count = a.count() as u64;
    let need = a.offset() as u64 + count.saturating_sub(1) * stride + element;
    if count > 0 && need > view.length() as u64 {
        return Err(format!(
            "accessor {} claims {count} elements ({need} bytes), more than its buffer view's {} bytes",
            a.index(),
            view.length()
        ));
    }
    Ok(())
}

fn describe(e: gltf::Error) -> String {
    match e {
        gltf::Error::Io(e) => format!("cannot read the file or a file it refers to: {e}"),
        e => format!("not a valid glTF 2.0 file: {e}"),
    }
}

struct Loader<'a> {
    world: &'a mut WorldBuilder,
    buffers: &'a [gltf::buffer::Data],
    images: &'a [gltf::image::Data],
    /// glTF material index (None = default material) → world material index.
    materials: HashMap<Option<usize>, u32>,
    /// (image index, wrap modes) → world texture index.
    textures: HashMap<(usize, [Wrap; 2]), u32>,
    object: u32,
    warnings: Vec<String>,
    triangles: usize,
}

impl Loader<'_> {
    /// Places `node` and its subtree; `ancestors` are the node indices above it, so that a
    /// cycle (which glTF forbids but a file can contain) is an error, not endless recursion.
    fn node(
        &mut self,
        node: &gltf::Node,
        parent: Mat4,
        ancestors: &mut Vec<usize>,
    ) -> Result<(), String> {
        if ancestors.contains(&node.index()) {
            return Err(format!(
                "node {} is its own ancestor: the node hierarchy has a cycle",
                node.index()
            ));
        }
        if ancestors.len() >= MAX_NODE_DEPTH {
            return Err(format!(
                "the node hierarchy is deeper than {MAX_NODE_DEPTH} levels"
            ));
        }
        let world_from_node = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        if !world_from_node.is_finite() {
            return Err(format!("node {} has a non-finite transform", node.index()));
        }
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                self.primitive(&mesh, &prim, world_from_node)?;
            }
        }
        ancestors.push(node.index());
        for child in node.children() {
            self.node(&child, world_from_node, ancestors)?;
        }
        ancestors.pop();
        Ok(())
    }

    fn primitive(
        &mut self,
        mesh: &gltf::Mesh,
        prim: &gltf::Primitive,
        world_from_node: Mat4,
    ) -> Result<(), String> {
        let name = mesh
            .name()
            .map_or(format!("mesh {}", mesh.index()), str::to_owned);
        if prim.mode() != gltf::mesh::Mode::Triangles {
            self.warnings.push(format!(
                "{name}: skipped a {:?} primitive (only triangles are rendered)",
                prim.mode()
            ));
            return Ok(());
        }
        for accessor in prim.attributes().map(|(_, a)| a).chain(prim.indices()) {
            check_accessor(&accessor).map_err(|e| format!("{name}: {e}"))?;
        }
        check_types(prim).map_err(|e| format!("{name}: {e}"))?;
        let reader = prim.reader(|b| self.buffers.get(b.index()).map(|d| &d.0[..]));
        let positions: Vec<Vec3> = reader
            .read_positions()
            .ok_or_else(|| format!("{name}: a primitive has no POSITION attribute"))?
            .map(Vec3::from)
            .collect();
        let normals = reader
            .read_normals()
            .map(|n| n.map(Vec3::from).collect())
            .unwrap_or_default();
        let uvs = reader
            .read_tex_coords(0)
            .map(|t| t.into_f32().map(Vec2::from).collect())
            .unwrap_or_default();
        let flat: Vec<u32> = match reader.read_indices() {
            Some(ix) => ix.into_u32().collect(),
            None => (0..positions.len() as u32).collect(),
        };
        let indices = flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
        let data = MeshData {
            positions,
            normals,
            uvs,
            indices,
        };
        data.check().map_err(|e| format!("{name}: {e}"))?;
        let material = self.material(prim.material())?;
        let to_world = Affine3A::from_mat4(world_from_node);
        self.world
            .add_mesh(&data, to_world, material, self.object)
            .map_err(|e| format!("{name}: {e}"))?;
        self.triangles += data.triangle_count();
        Ok(())
    }

    fn material(&mut self, m: gltf::Material) -> Result<u32, String> {
        if let Some(&id) = self.materials.get(&m.index()) {
            return Ok(id);
        }
        let pbr = m.pbr_metallic_roughness();
        let [r, g, b, _a] = pbr.base_color_factor();
        let metallic = pbr.metallic_factor().clamp(0.0, 1.0);
        // Until full glTF materials land: metals lose their diffuse part and gain a grey F0.
        let factor = Vec3::new(r, g, b) * (1.0 - metallic);
        let albedo = match pbr.base_color_texture() {
            Some(info) => Albedo::Texture {
                factor,
                texture: self.texture(&info.texture())?,
            },
            None => Albedo::Constant(factor),
        };
        // The emissive factor scales the emissive texture (sRGB, like the base colour).
        let emission_texture = match m.emissive_texture() {
            Some(info) => Some(self.texture(&info.texture())?),
            None => None,
        };
        let material = Material {
            albedo,
            roughness: pbr.roughness_factor().clamp(0.02, 1.0),
            specular: 0.04 + 0.96 * metallic,
            emission: Vec3::from(m.emissive_factor()),
            emission_texture,
        };
        let id = self.world.add_material(material);
        self.materials.insert(m.index(), id);
        Ok(id)
    }

    fn texture(&mut self, t: &gltf::Texture) -> Result<u32, String> {
        let wrap = |w: gltf::texture::WrappingMode| match w {
            gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
            gltf::texture::WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
            gltf::texture::WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        };
        let sampler = t.sampler();
        let key = (
            t.source().index(),
            [wrap(sampler.wrap_s()), wrap(sampler.wrap_t())],
        );
        if let Some(&id) = self.textures.get(&key) {
            return Ok(id);
        }
        let image = self
            .images
            .get(key.0)
            .ok_or_else(|| format!("texture refers to missing image {}", key.0))?;
        let texels = srgb_texels(image)?;
        let id = self.world.add_texture(Texture {
            width: image.width,
            height: image.height,
            texels,
            wrap: key.1,
        });
        self.textures.insert(key, id);
        Ok(id)
    }
}

/// Decodes an sRGB-encoded base colour image to linear RGB (alpha is ignored for now).
fn srgb_texels(image: &gltf::image::Data) -> Result<Vec<Vec3>, String> {
    use gltf::image::Format::*;
    let lut = srgb8_table();
    let (channels, bytes) = match image.format {
        R8 => (1, 1),
        R8G8 => (2, 1),
        R8G8B8 => (3, 1),
        R8G8B8A8 => (4, 1),
        R16 => (1, 2),
        R16G16 => (2, 2),
        R16G16B16 => (3, 2),
        R16G16B16A16 => (4, 2),
        other => return Err(format!("unsupported base colour image format {other:?}")),
    };
    let n = image.width as usize * image.height as usize;
    if n == 0 || image.pixels.len() < n * channels * bytes {
        return Err("a texture image is empty or truncated".into());
    }
    let value = |i: usize, c: usize| -> f32 {
        let at = (i * channels + c.min(channels - 1)) * bytes;
        if bytes == 1 {
            lut[image.pixels[at] as usize]
        } else {
            let v = u16::from_le_bytes([image.pixels[at], image.pixels[at + 1]]);
            crate::color::srgb_to_linear(v as f32 / 65535.0)
        }
    };
    // Grey-alpha images repeat their one colour channel.
    let rgb = |i: usize| {
        if channels <= 2 {
            Vec3::splat(value(i, 0))
        } else {
            Vec3::new(value(i, 0), value(i, 1), value(i, 2))
        }
    };
    Ok((0..n).map(rgb).collect())
}
