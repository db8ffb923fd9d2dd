//! glTF 2.0 import (via the `gltf` crate): the node hierarchy with its transforms, indexed and
//! non-indexed triangle primitives, normals, tangents (generated with MikkTSpace where a
//! normal map needs them and the file has none), both texture coordinate sets, and the full
//! material: metallic-roughness, normal, occlusion and emissive maps, alpha modes, sidedness,
//! samplers, and the extensions `KHR_texture_transform`, `KHR_materials_specular`,
//! `KHR_materials_pbrSpecularGlossiness`, `KHR_materials_emissive_strength` and
//! `KHR_materials_ior`. A file that *requires* another extension is refused with its name;
//! other extensions it merely uses are ignored with a warning. glTF is Y-up, right-handed, in
//! metres, like terrell's world.

use crate::world::geometry::{GeometryBuilder, MeshData};
use crate::world::material::{
    Albedo, AlphaMode, Encoding, Filter, Material, MaterialSpectra, Specular, Texture, TextureRef,
    UvTransform, Workflow, Wrap,
};
use glam::{Affine3A, Mat4, Vec2, Vec3, Vec4};
use std::collections::HashMap;
use std::path::Path;

mod precheck;
use precheck::precheck;

/// Deepest node hierarchy accepted (real files have a handful of levels).
pub(super) const MAX_NODE_DEPTH: usize = 256;

/// The extensions terrell implements (enabled as features of the `gltf` crate).
pub const SUPPORTED_EXTENSIONS: [&str; 5] = [
    "KHR_texture_transform",
    "KHR_materials_specular",
    "KHR_materials_pbrSpecularGlossiness",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
];

/// Loads every triangle primitive of the file's default scene into `world`, placed with
/// `world_from_file`, as object `object`; materials named in `spectra` take those spectra.
/// Returns warnings about what was skipped.
pub fn load_into(
    world: &mut GeometryBuilder,
    path: &Path,
    (world_from_file, object): (Affine3A, u32),
    spectra: &HashMap<String, MaterialSpectra>,
) -> Result<Vec<String>, String> {
    let mut warnings = precheck(path)?;
    warnings.extend(load_checked(world, path, world_from_file, object, spectra)?);
    Ok(warnings)
}

fn load_checked(
    world: &mut GeometryBuilder,
    path: &Path,
    world_from_file: Affine3A,
    object: u32,
    spectra: &HashMap<String, MaterialSpectra>,
) -> Result<Vec<String>, String> {
    // The gltf crate can still panic on malformed data we do not pre-check; only its own
    // calls are guarded (here and in `read_mesh`), so a panic in terrell's code is never hidden.
    let (doc, buffers, images) = quiet_catch(|| gltf::import(path))
        .map_err(|_| GLTF_PANICKED.to_owned())?
        .map_err(describe)?;
    let mut loader = Loader {
        world,
        buffers: &buffers,
        images: &images,
        materials: HashMap::new(),
        textures: HashMap::new(),
        spectra,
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
    let names: std::collections::HashSet<&str> = doc.materials().filter_map(|m| m.name()).collect();
    for name in spectra.keys().filter(|n| !names.contains(n.as_str())) {
        loader.warnings.push(format!(
            "no material is named {name:?}, so its spectra are not used"
        ));
    }
    Ok(loader.warnings)
}

/// What a panic inside the `gltf` crate becomes.
const GLTF_PANICKED: &str =
    "the glTF importer (the gltf crate) failed on malformed data in this file";

/// The attributes and indices of `prim`, read by the `gltf` crate's reader (the calls that may
/// panic on data its validation lets through; `None` without positions). Nothing of
/// terrell's own runs here, so guarding this call hides no bug of ours.
fn read_mesh(prim: &gltf::Primitive, buffers: &[gltf::buffer::Data]) -> Option<MeshData> {
    let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
    let positions: Vec<Vec3> = reader.read_positions()?.map(Vec3::from).collect();
    let normals = reader
        .read_normals()
        .map(|n| n.map(Vec3::from).collect())
        .unwrap_or_default();
    let uv_set = |set| {
        reader
            .read_tex_coords(set)
            .map(|t| t.into_f32().map(Vec2::from).collect())
            .unwrap_or_default()
    };
    let (uvs, uvs1): (Vec<Vec2>, Vec<Vec2>) = (uv_set(0), uv_set(1));
    let tangents = reader
        .read_tangents()
        .map(|t| t.map(Vec4::from).collect())
        .unwrap_or_default();
    let flat: Vec<u32> = match reader.read_indices() {
        Some(ix) => ix.into_u32().collect(),
        None => (0..positions.len() as u32).collect(),
    };
    let indices = flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
    Some(MeshData {
        positions,
        normals,
        uvs,
        uvs1,
        tangents,
        indices,
    })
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
            Semantic::Tangents => a.data_type() == T::F32 && a.dimensions() == Dim::Vec4,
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
    world: &'a mut GeometryBuilder,
    buffers: &'a [gltf::buffer::Data],
    images: &'a [gltf::image::Data],
    /// glTF material index (None = default material) → world material index.
    materials: HashMap<Option<usize>, u32>,
    /// (image index, encoding, sampler) → world texture index.
    textures: HashMap<(usize, Encoding, [Wrap; 2], Filter), u32>,
    /// Spectra the scene file gives materials by name.
    spectra: &'a HashMap<String, MaterialSpectra>,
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
            .map_or(format!("mesh {}", mesh.index()), crate::error::printable);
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
        let mut data = quiet_catch(|| read_mesh(prim, self.buffers))
            .map_err(|_| format!("{name}: {GLTF_PANICKED}"))?
            .ok_or_else(|| format!("{name}: a primitive has no POSITION attribute"))?;
        data.check().map_err(|e| format!("{name}: {e}"))?;
        // A normal map needs tangents: generate them (per corner) when the file has none.
        if let Some(normal) = prim.material().normal_texture()
            && data.tangents.is_empty()
        {
            let set = if normal.tex_coord() == 1 {
                &data.uvs1
            } else {
                &data.uvs
            };
            if set.is_empty() {
                self.warnings.push(format!(
                    "{name}: the normal map's texture coordinates are missing; it is ignored"
                ));
            } else {
                data = with_generated_tangents(&data, normal.tex_coord() == 1);
            }
        }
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
        let spec_gloss = m.pbr_specular_glossiness();
        // The base colour, or the specular-glossiness workflow's diffuse colour.
        let (factor, texture) = match &spec_gloss {
            Some(sg) => (sg.diffuse_factor(), sg.diffuse_texture()),
            None => (pbr.base_color_factor(), pbr.base_color_texture()),
        };
        let [r, g, b, a] = factor;
        let albedo = match texture {
            Some(info) => Albedo::Texture {
                factor: Vec3::new(r, g, b),
                texture: self.info(&info, Encoding::Srgb)?,
            },
            None => Albedo::Constant(Vec3::new(r, g, b)),
        };
        let workflow = match &spec_gloss {
            Some(sg) => Workflow::SpecularGlossiness {
                specular: Vec3::from(sg.specular_factor()),
                glossiness: sg.glossiness_factor(),
                texture: self.optional(sg.specular_glossiness_texture(), Encoding::Srgb)?,
            },
            None => Workflow::MetallicRoughness {
                texture: self.optional(pbr.metallic_roughness_texture(), Encoding::Linear)?,
            },
        };
        // F0 from the index of refraction (KHR_materials_ior; 1.5 by default), coloured and
        // weighted by KHR_materials_specular.
        let ior = m.ior().unwrap_or(1.5);
        let mut specular = Specular {
            f0: ((ior - 1.0) / (ior + 1.0)).powi(2),
            ..Specular::default()
        };
        if let Some(ks) = m.specular() {
            specular.weight = ks.specular_factor();
            specular.color = Vec3::from(ks.specular_color_factor());
            specular.weight_texture = self.optional(ks.specular_texture(), Encoding::Linear)?;
            specular.color_texture = self.optional(ks.specular_color_texture(), Encoding::Srgb)?;
        }
        let linear = Encoding::Linear;
        let normal_map = match m.normal_texture() {
            Some(t) => {
                let r = self.reference(&t.texture(), t.tex_coord(), t.extensions(), linear)?;
                Some((r, t.scale()))
            }
            None => None,
        };
        let occlusion = match m.occlusion_texture() {
            Some(t) => {
                let r = self.reference(&t.texture(), t.tex_coord(), t.extensions(), linear)?;
                Some((r, t.strength()))
            }
            None => None,
        };
        let alpha_mode = match m.alpha_mode() {
            gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
            gltf::material::AlphaMode::Mask => AlphaMode::Mask {
                cutoff: m.alpha_cutoff().unwrap_or(0.5),
            },
            gltf::material::AlphaMode::Blend => AlphaMode::Blend,
        };
        let material = Material {
            albedo,
            opacity: a,
            alpha_mode,
            double_sided: m.double_sided(),
            roughness: pbr.roughness_factor().clamp(0.0, 1.0),
            metallic: pbr.metallic_factor().clamp(0.0, 1.0),
            workflow,
            specular,
            normal_map,
            occlusion,
            emission: Vec3::from(m.emissive_factor()) * m.emissive_strength().unwrap_or(1.0),
            emission_texture: self.optional(m.emissive_texture(), Encoding::Srgb)?,
            spectra: m
                .name()
                .and_then(|name| self.spectra.get(name).copied())
                .unwrap_or_default(),
        };
        let id = self.world.add_material(material);
        self.materials.insert(m.index(), id);
        Ok(id)
    }

    fn optional(
        &mut self,
        info: Option<gltf::texture::Info>,
        encoding: Encoding,
    ) -> Result<Option<TextureRef>, String> {
        info.map(|i| self.info(&i, encoding)).transpose()
    }

    /// A texture reference from a `textureInfo` (which the crate parses transforms of).
    fn info(
        &mut self,
        info: &gltf::texture::Info,
        encoding: Encoding,
    ) -> Result<TextureRef, String> {
        let mut r = TextureRef {
            texture: self.texture(&info.texture(), encoding)?,
            texcoord: info.tex_coord().min(1) as u8,
            transform: None,
        };
        if let Some(t) = info.texture_transform() {
            r.transform = Some(UvTransform {
                offset: Vec2::from(t.offset()),
                rotation: t.rotation(),
                scale: Vec2::from(t.scale()),
            });
            if let Some(set) = t.tex_coord() {
                r.texcoord = set.min(1) as u8;
            }
        }
        Ok(r)
    }

    /// A texture reference from a normal or occlusion texture, whose `KHR_texture_transform`
    /// the crate leaves as raw JSON.
    fn reference(
        &mut self,
        texture: &gltf::Texture,
        tex_coord: u32,
        extensions: Option<&serde_json::Map<String, serde_json::Value>>,
        encoding: Encoding,
    ) -> Result<TextureRef, String> {
        let mut r = TextureRef {
            texture: self.texture(texture, encoding)?,
            texcoord: tex_coord.min(1) as u8,
            transform: None,
        };
        if let Some(t) = extensions.and_then(|e| e.get("KHR_texture_transform")) {
            let pair = |key: &str, default: [f32; 2]| match t.get(key) {
                Some(serde_json::Value::Array(v)) if v.len() == 2 => Vec2::new(
                    v[0].as_f64().unwrap_or(default[0] as f64) as f32,
                    v[1].as_f64().unwrap_or(default[1] as f64) as f32,
                ),
                _ => Vec2::from(default),
            };
            r.transform = Some(UvTransform {
                offset: pair("offset", [0.0, 0.0]),
                rotation: t.get("rotation").and_then(|v| v.as_f64()).unwrap_or(0.0) as f32,
                scale: pair("scale", [1.0, 1.0]),
            });
            if let Some(set) = t.get("texCoord").and_then(|v| v.as_u64()) {
                r.texcoord = set.min(1) as u8;
            }
        }
        Ok(r)
    }

    fn texture(&mut self, t: &gltf::Texture, encoding: Encoding) -> Result<u32, String> {
        use gltf::texture::{MagFilter, MinFilter};
        let wrap = |w: gltf::texture::WrappingMode| match w {
            gltf::texture::WrappingMode::Repeat => Wrap::Repeat,
            gltf::texture::WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
            gltf::texture::WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        };
        let sampler = t.sampler();
        // An undefined minification filter gets mipmaps, as glTF's viewers do; an explicit
        // NEAREST or LINEAR asks for level 0 only.
        let filter = Filter {
            nearest: sampler.mag_filter() == Some(MagFilter::Nearest),
            mipmaps: !matches!(
                sampler.min_filter(),
                Some(MinFilter::Nearest | MinFilter::Linear)
            ),
        };
        let key = (
            t.source().index(),
            encoding,
            [wrap(sampler.wrap_s()), wrap(sampler.wrap_t())],
            filter,
        );
        if let Some(&id) = self.textures.get(&key) {
            return Ok(id);
        }
        let image = self
            .images
            .get(key.0)
            .ok_or_else(|| format!("texture refers to missing image {}", key.0))?;
        let texels = rgba8_texels(image)?;
        let id = self.world.add_texture(Texture::new(
            image.width,
            image.height,
            texels,
            encoding,
            key.2,
            filter,
        ));
        self.textures.insert(key, id);
        Ok(id)
    }
}

/// `mesh` unindexed (three vertices per triangle) with MikkTSpace tangents for texture
/// coordinate set 0 or, with `second_set`, 1.
fn with_generated_tangents(mesh: &MeshData, second_set: bool) -> MeshData {
    let uvs = if second_set { &mesh.uvs1 } else { &mesh.uvs };
    let corners = super::tangents::per_corner(mesh, uvs);
    let spread = |v: &[Vec2]| -> Vec<Vec2> {
        if v.is_empty() {
            return Vec::new();
        }
        mesh.indices
            .iter()
            .flat_map(|t| t.map(|i| v[i as usize]))
            .collect()
    };
    MeshData {
        positions: mesh
            .indices
            .iter()
            .flat_map(|t| t.map(|i| mesh.positions[i as usize]))
            .collect(),
        normals: match mesh.normals.is_empty() {
            true => Vec::new(),
            false => mesh
                .indices
                .iter()
                .flat_map(|t| t.map(|i| mesh.normals[i as usize]))
                .collect(),
        },
        uvs: spread(&mesh.uvs),
        uvs1: spread(&mesh.uvs1),
        tangents: corners.into_iter().flatten().collect(),
        indices: (0..mesh.indices.len() as u32)
            .map(|i| [3 * i, 3 * i + 1, 3 * i + 2])
            .collect(),
    }
}

/// The image as 8-bit RGBA (grey repeated into RGB, missing alpha opaque, 16-bit channels
/// rounded to 8 bits); the texture decodes sRGB or linear at lookup.
fn rgba8_texels(image: &gltf::image::Data) -> Result<Vec<[u8; 4]>, String> {
    use gltf::image::Format::*;
    let (channels, bytes) = match image.format {
        R8 => (1, 1),
        R8G8 => (2, 1),
        R8G8B8 => (3, 1),
        R8G8B8A8 => (4, 1),
        R16 => (1, 2),
        R16G16 => (2, 2),
        R16G16B16 => (3, 2),
        R16G16B16A16 => (4, 2),
        other => return Err(format!("unsupported texture image format {other:?}")),
    };
    let n = image.width as usize * image.height as usize;
    if n == 0 || image.pixels.len() < n * channels * bytes {
        return Err("a texture image is empty or truncated".into());
    }
    // The most significant byte of a little-endian 16-bit value, rounded.
    let code = |at: usize| -> u8 {
        if bytes == 1 {
            image.pixels[at]
        } else {
            let v = u16::from_le_bytes([image.pixels[at], image.pixels[at + 1]]);
            ((v as u32 * 255 + 32767) / 65535) as u8
        }
    };
    let texel = |i: usize| {
        let c = |k: usize| code((i * channels + k) * bytes);
        match channels {
            1 => [c(0), c(0), c(0), 255],
            2 => [c(0), c(0), c(0), c(1)],
            3 => [c(0), c(1), c(2), 255],
            _ => [c(0), c(1), c(2), c(3)],
        }
    };
    Ok((0..n).map(texel).collect())
}
