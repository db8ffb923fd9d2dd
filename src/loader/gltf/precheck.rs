//! What a glTF file claims, checked on its raw JSON before the `gltf` crate reads anything:
//! references the crate follows without bounds checks, files outside the model's folder, the
//! sizes of accessors and views, what the node hierarchy expands into (instances and
//! triangles, counted before anything is placed), and the images' dimensions from their
//! headers (the crate decodes every image at import). Sizes go against the one memory budget
//! of `crate::memory`.

use super::{MAX_NODE_DEPTH, SUPPORTED_EXTENSIONS, describe};
use gltf::json::Root;
use gltf::json::validation::Checked;
use std::io::Read;
use std::path::Path;

/// Most node instances a file may expand into. A node listed as the child of several parents
/// (which glTF forbids but a file can contain) is placed once per path, so a few hundred nodes
/// can claim 2²⁵⁶ instances: they are counted before anything is placed.
const MAX_NODE_INSTANCES: u64 = 10_000_000;

/// Bytes one image pixel may cost: the crate's decoded copy (up to 8 bytes, RGBA16), terrell's
/// 8-bit RGBA texels and their mip pyramid (4 × 4/3 bytes).
const BYTES_PER_IMAGE_PIXEL: u64 = 16;

/// The most of an image file read to find its dimensions (a JPEG's size marker may follow
/// up to 64 KiB of metadata).
const IMAGE_HEADER_BYTES: usize = 1 << 20;

/// Checks made on the raw JSON before the `gltf` crate validates the file: the references its
/// validation follows without bounds checks (a primitive's attribute or index accessor past the
/// end of `accessors` panics inside gltf-json 1.4.1: found by `tests/fuzz.rs`), and the files
/// the model refers to. A model may use buffers and images beside it (or embedded), but not
/// files outside its own folder: a downloaded model should not make the renderer read
/// `/etc/passwd` or `../../secrets`.
pub(super) fn precheck(path: &Path) -> Result<Vec<String>, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read the file: {e}"))?;
    let gltf = gltf::Gltf::from_slice_without_validation(&bytes).map_err(describe)?;
    let root = gltf.document.as_json();
    let supported = |e: &String| SUPPORTED_EXTENSIONS.contains(&e.as_str());
    if let Some(e) = root.extensions_required.iter().find(|e| !supported(e)) {
        return Err(format!(
            "the file requires the glTF extension {e}, which terrell does not implement \
             (it implements {})",
            SUPPORTED_EXTENSIONS.join(", ")
        ));
    }
    let warnings = root
        .extensions_used
        .iter()
        .filter(|e| !supported(e))
        .map(|e| format!("ignored the optional glTF extension {e}"))
        .collect();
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
    check_accessors(root)?;
    check_expansion(root)?;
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
    check_images(
        root,
        gltf.blob.as_deref(),
        path.parent().unwrap_or(Path::new(".")),
    )?;
    Ok(warnings)
}

/// The sizes the accessors claim, checked before the `gltf` crate reads them: each accessor's
/// elements must lie inside its buffer view, and each view inside its buffer; a sparse
/// accessor's indices and values must fit theirs; and what all accessors expand into must fit
/// the memory budget (a sparse accessor without a view claims its whole count in memory).
fn check_accessors(root: &gltf::json::Root) -> Result<(), String> {
    use gltf::json::validation::Checked;
    let view_bytes = |v: usize| -> Result<(u64, Option<u64>), String> {
        let view = root.buffer_views.get(v).ok_or_else(|| {
            format!(
                "buffer view {v} does not exist (the file has {})",
                root.buffer_views.len()
            )
        })?;
        let (offset, length) = (view.byte_offset.map_or(0, |o| o.0), view.byte_length.0);
        let buffer = root.buffers.get(view.buffer.value()).ok_or_else(|| {
            format!(
                "buffer view {v} refers to buffer {}, which does not exist",
                view.buffer.value()
            )
        })?;
        if offset
            .checked_add(length)
            .is_none_or(|end| end > buffer.byte_length.0)
        {
            return Err(format!(
                "buffer view {v} (bytes {offset}..{}) reaches past the end of buffer {} ({} bytes)",
                offset.saturating_add(length),
                view.buffer.value(),
                buffer.byte_length.0
            ));
        }
        Ok((length, view.byte_stride.map(|s| s.0 as u64)))
    };
    // Whether `count` elements of `element` bytes, `stride` apart from `offset`, fit `length`.
    let fits = |offset: u64, count: u64, element: u64, stride: u64, length: u64| {
        count == 0
            || (count - 1)
                .checked_mul(stride)
                .and_then(|b| b.checked_add(offset))
                .and_then(|b| b.checked_add(element))
                .is_some_and(|end| end <= length)
    };
    let mut total: u64 = 0;
    for (i, a) in root.accessors.iter().enumerate() {
        let (Checked::Valid(component), Checked::Valid(kind)) = (&a.component_type, &a.type_)
        else {
            continue; // the crate's own validation reports these
        };
        let element = (component.0.size() * kind.multiplicity()) as u64;
        let count = a.count.0;
        // In memory an element becomes at most 16 f32 (a 4 × 4 matrix), usually 3 or 4.
        total = total.saturating_add(count.saturating_mul(element.max(16)));
        if let Some(v) = a.buffer_view {
            let (length, stride) = view_bytes(v.value())?;
            let offset = a.byte_offset.map_or(0, |o| o.0);
            if !fits(offset, count, element, stride.unwrap_or(element), length) {
                return Err(format!(
                    "accessor {i} claims {count} elements of {element} bytes, more than its buffer \
                     view {} holds ({length} bytes)",
                    v.value()
                ));
            }
        }
        if let Some(sparse) = &a.sparse {
            let n = sparse.count.0;
            if n > count {
                return Err(format!(
                    "accessor {i} has {n} sparse entries but only {count} elements"
                ));
            }
            let index = match &sparse.indices.component_type {
                Checked::Valid(t) => t.0.size() as u64,
                Checked::Invalid => continue,
            };
            for (what, view, offset, size) in [
                (
                    "indices",
                    sparse.indices.buffer_view.value(),
                    sparse.indices.byte_offset.0,
                    index,
                ),
                (
                    "values",
                    sparse.values.buffer_view.value(),
                    sparse.values.byte_offset.0,
                    element,
                ),
            ] {
                let (length, _) = view_bytes(view)?;
                if !fits(offset, n, size, size, length) {
                    return Err(format!(
                        "accessor {i}'s {n} sparse {what} do not fit buffer view {view} ({length} bytes)"
                    ));
                }
            }
        }
    }
    crate::memory::check("reading the file's accessors", total)
}

/// What a node's subtree expands into, each node counted once per path that reaches it.
#[derive(Clone, Copy)]
struct Expansion {
    instances: u64,
    triangles: u64,
    /// Levels from this node to its deepest descendant, itself included.
    height: usize,
}

/// Counts the node instances and triangles the default scene expands into, and its depth,
/// before the loader places anything; refuses cycles, references to missing nodes or meshes,
/// and hierarchies beyond [`MAX_NODE_DEPTH`], [`MAX_NODE_INSTANCES`] or the memory budget.
/// Each node is visited once (its expansion is remembered), so this takes time linear in the
/// file, and the recursion is at most [`MAX_NODE_DEPTH`] deep.
fn check_expansion(root: &Root) -> Result<(), String> {
    use gltf::json::mesh::{Mode, Semantic};
    let positions = Checked::Valid(Semantic::Positions);
    let mesh_triangles: Vec<u64> = root
        .meshes
        .iter()
        .map(|m| {
            let triangles = |p: &gltf::json::mesh::Primitive| {
                let corners = p.indices.or_else(|| p.attributes.get(&positions).copied());
                corners
                    .and_then(|a| root.accessors.get(a.value()))
                    .map_or(0, |a| a.count.0 / 3)
            };
            let is_triangles = |p: &&gltf::json::mesh::Primitive| {
                matches!(p.mode, Checked::Valid(Mode::Triangles))
            };
            m.primitives
                .iter()
                .filter(is_triangles)
                .map(triangles)
                .sum()
        })
        .collect();
    let scene = root.scene.map_or(0, |s| s.value());
    let Some(scene) = root.scenes.get(scene).or(root.scenes.first()) else {
        return Ok(()); // "no scene" is reported by the loader
    };
    let mut walk = Walk {
        root,
        mesh_triangles: &mesh_triangles,
        memo: vec![None; root.nodes.len()],
        on_path: vec![false; root.nodes.len()],
    };
    let mut total = Expansion {
        instances: 0,
        triangles: 0,
        height: 0,
    };
    for node in &scene.nodes {
        let e = walk.visit(node.value(), 0)?;
        total.instances = total.instances.saturating_add(e.instances);
        total.triangles = total.triangles.saturating_add(e.triangles);
    }
    crate::world::geometry::check_triangle_budget(total.triangles)
        .map_err(|e| format!("placing every node instance: {e}"))?;
    if total.instances > MAX_NODE_INSTANCES {
        return Err(format!(
            "the node hierarchy expands into {} node instances, more than the {MAX_NODE_INSTANCES} \
             terrell places (a node listed under several parents is placed once per path)",
            total.instances
        ));
    }
    Ok(())
}

struct Walk<'a> {
    root: &'a Root,
    mesh_triangles: &'a [u64],
    memo: Vec<Option<Expansion>>,
    on_path: Vec<bool>,
}

impl Walk<'_> {
    fn visit(&mut self, n: usize, depth: usize) -> Result<Expansion, String> {
        let deeper = || format!("the node hierarchy is deeper than {MAX_NODE_DEPTH} levels");
        let node = self.root.nodes.get(n).ok_or_else(|| {
            format!(
                "the scene refers to node {n}, but the file has {}",
                self.root.nodes.len()
            )
        })?;
        if self.on_path[n] {
            return Err(format!(
                "node {n} is its own ancestor: the node hierarchy has a cycle"
            ));
        }
        if let Some(e) = self.memo[n] {
            return if depth + e.height > MAX_NODE_DEPTH {
                Err(deeper())
            } else {
                Ok(e)
            };
        }
        if depth >= MAX_NODE_DEPTH {
            return Err(deeper());
        }
        let triangles = match node.mesh {
            None => 0,
            Some(m) => *self.mesh_triangles.get(m.value()).ok_or_else(|| {
                format!(
                    "node {n} refers to mesh {}, but the file has {}",
                    m.value(),
                    self.mesh_triangles.len()
                )
            })?,
        };
        let mut e = Expansion {
            instances: 1,
            triangles,
            height: 1,
        };
        self.on_path[n] = true;
        for child in node.children.iter().flatten() {
            let c = self.visit(child.value(), depth + 1)?;
            e.instances = e.instances.saturating_add(c.instances);
            e.triangles = e.triangles.saturating_add(c.triangles);
            e.height = e.height.max(c.height + 1);
        }
        self.on_path[n] = false;
        self.memo[n] = Some(e);
        Ok(e)
    }
}

/// The dimensions of every image, read from its header (a file beside the model, a buffer
/// view, or a data URI), checked against the memory budget before the `gltf` crate decodes
/// them all. An image whose header cannot be read is left to the crate, which reports it.
fn check_images(root: &Root, blob: Option<&[u8]>, dir: &Path) -> Result<(), String> {
    let mut pixels: u64 = 0;
    let mut largest = (0, 0, 0);
    for (i, image) in root.images.iter().enumerate() {
        let Some(head) = image_head(root, image, blob, dir) else {
            continue;
        };
        let reader = image::ImageReader::new(std::io::Cursor::new(head)).with_guessed_format();
        let Ok((w, h)) = reader
            .map_err(drop)
            .and_then(|r| r.into_dimensions().map_err(drop))
        else {
            continue;
        };
        let n = w as u64 * h as u64;
        if n > largest.0 as u64 * largest.1 as u64 {
            largest = (w, h, i);
        }
        pixels = pixels.saturating_add(n);
    }
    let (w, h, i) = largest;
    crate::memory::check(
        &format!(
            "decoding the file's {} images ({pixels} pixels; the largest, image {i}, is {w} × {h})",
            root.images.len()
        ),
        pixels.saturating_mul(BYTES_PER_IMAGE_PIXEL),
    )
}

/// The first [`IMAGE_HEADER_BYTES`] of an image's encoded data, where they can be found.
fn image_head(
    root: &Root,
    image: &gltf::json::Image,
    blob: Option<&[u8]>,
    dir: &Path,
) -> Option<Vec<u8>> {
    let prefix = |path: &Path, skip: u64, len: usize| -> Option<Vec<u8>> {
        let mut file = std::fs::File::open(path).ok()?;
        std::io::copy(&mut (&mut file).take(skip), &mut std::io::sink()).ok()?;
        let mut head = Vec::new();
        file.take(len.min(IMAGE_HEADER_BYTES) as u64)
            .read_to_end(&mut head)
            .ok()?;
        Some(head)
    };
    if let Some(uri) = &image.uri {
        return match uri.strip_prefix("data:") {
            Some(data) => base64_prefix(data.split_once("base64,")?.1, IMAGE_HEADER_BYTES),
            None => prefix(&dir.join(percent_decoded(uri)), 0, IMAGE_HEADER_BYTES),
        };
    }
    let view = root.buffer_views.get(image.buffer_view?.value())?;
    let (offset, length) = (view.byte_offset.map_or(0, |o| o.0), view.byte_length.0);
    let buffer = root.buffers.get(view.buffer.value())?;
    match &buffer.uri {
        None => {
            let blob = blob?;
            let start = usize::try_from(offset).ok()?.min(blob.len());
            let end = start
                .saturating_add(usize::try_from(length).ok()?.min(IMAGE_HEADER_BYTES))
                .min(blob.len());
            Some(blob[start..end].to_vec())
        }
        Some(uri) if !uri.starts_with("data:") => prefix(
            &dir.join(percent_decoded(uri)),
            offset,
            usize::try_from(length).ok()?,
        ),
        Some(_) => None, // an embedded buffer: the accessor checks bound its size
    }
}

/// A URI with its `%XX` escapes undone (glTF URIs are percent-encoded).
fn percent_decoded(uri: &str) -> String {
    let bytes = uri.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        let hex = bytes
            .get(i + 1..i + 3)
            .and_then(|h| std::str::from_utf8(h).ok())
            .and_then(|h| u8::from_str_radix(h, 16).ok());
        match (bytes[i], hex) {
            (b'%', Some(b)) => {
                out.push(b);
                i += 3;
            }
            (b, _) => {
                out.push(b);
                i += 1;
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Up to `limit` bytes decoded from the start of standard base64 `text` (`None` if it is not
/// base64).
fn base64_prefix(text: &str, limit: usize) -> Option<Vec<u8>> {
    let value = |c: u8| match c {
        b'A'..=b'Z' => Some(c - b'A'),
        b'a'..=b'z' => Some(c - b'a' + 26),
        b'0'..=b'9' => Some(c - b'0' + 52),
        b'+' => Some(62),
        b'/' => Some(63),
        _ => None,
    };
    let mut out = Vec::new();
    let (mut acc, mut bits) = (0u32, 0);
    for &c in text.as_bytes().iter().take_while(|&&c| c != b'=') {
        acc = (acc << 6) | value(c)? as u32;
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
            if out.len() >= limit {
                break;
            }
        }
    }
    Some(out)
}
