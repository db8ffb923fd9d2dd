//! glTF import without the shared assets: a small file written here, with a node hierarchy
//! (translation, rotation and scale composed parent → child), a non-indexed and an indexed
//! primitive, and an embedded (data-URI) buffer.

use crate::common;

use glam::Vec3;

/// Little-endian f32/u16 bytes of a buffer holding one non-indexed triangle (positions) and
/// one indexed triangle (positions + u16 indices).
fn buffer() -> Vec<u8> {
    let mut b = Vec::new();
    for v in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes()));
    }
    for v in [[0.0f32, 0.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]] {
        v.iter().for_each(|x| b.extend_from_slice(&x.to_le_bytes()));
    }
    for i in [0u16, 1, 2, 0] {
        b.extend_from_slice(&i.to_le_bytes()); // 4th entry pads to 4 bytes
    }
    b
}

fn base64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                s.push(T[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

fn gltf_json() -> String {
    let buf = buffer();
    format!(
        r#"{{
  "asset": {{ "version": "2.0" }},
  "scene": 0,
  "scenes": [ {{ "nodes": [0] }} ],
  "nodes": [
    {{ "translation": [0, 0, -5], "children": [1] }},
    {{ "scale": [2, 2, 2], "rotation": [0, 0.7071067811865476, 0, 0.7071067811865476], "mesh": 0 }}
  ],
  "meshes": [ {{ "primitives": [
    {{ "attributes": {{ "POSITION": 0 }} }},
    {{ "attributes": {{ "POSITION": 1 }}, "indices": 2 }}
  ] }} ],
  "accessors": [
    {{ "bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,1,0] }},
    {{ "bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0,0,0], "max": [1,0,1] }},
    {{ "bufferView": 2, "componentType": 5123, "count": 3, "type": "SCALAR" }}
  ],
  "bufferViews": [
    {{ "buffer": 0, "byteOffset": 0, "byteLength": 36 }},
    {{ "buffer": 0, "byteOffset": 36, "byteLength": 36 }},
    {{ "buffer": 0, "byteOffset": 72, "byteLength": 6 }}
  ],
  "buffers": [ {{ "byteLength": {}, "uri": "data:application/octet-stream;base64,{}" }} ]
}}"#,
        buf.len(),
        base64(&buf)
    )
}

#[test]
fn node_hierarchy_and_both_primitive_kinds_are_placed_in_the_world() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let path = dir.path().join("two.gltf");
    std::fs::write(&path, gltf_json()).unwrap();
    let scene = common::scene(&format!(
        "[camera]\nposition = [0.0, 0.0, 0.0]\nwidth = 8\nheight = 8\n[[gltf]]\npath = {:?}\ntransform = {{ position = [10.0, 0.0, 0.0] }}\n",
        path.display().to_string()
    ));
    let (_, tris) = scene.world.geometry.accel.raw_parts();
    assert_eq!(tris.len(), 2);
    // world = T(10,0,0) · T(0,0,−5) · R_y(90°) · S(2): x ↦ −z, z ↦ x.
    let place = |p: Vec3| Vec3::new(10.0, 0.0, -5.0) + Vec3::new(2.0 * p.z, 2.0 * p.y, -2.0 * p.x);
    let mut expected: Vec<[Vec3; 3]> = vec![
        [Vec3::ZERO, Vec3::X, Vec3::Y].map(place),
        [Vec3::ZERO, Vec3::Z, Vec3::X].map(place),
    ];
    let mut got: Vec<[Vec3; 3]> = tris
        .iter()
        .map(|t| [t.v0, t.v0 - t.e1, t.v0 + t.e2].map(Vec3::from)) // e1 = v0 − v1, e2 = v2 − v0
        .collect();
    let key = |t: &[Vec3; 3]| (t[1].x * 100.0 + t[1].z) as i64;
    expected.sort_by_key(key);
    got.sort_by_key(key);
    for (g, e) in got.iter().zip(&expected) {
        for k in 0..3 {
            assert!((g[k] - e[k]).length() < 1e-5, "{g:?} vs {e:?}");
        }
    }
}

/// A 100 m square ground in the XZ plane whose texture coordinates run 0..100, so that an 8 × 8
/// black-and-white checker image repeats a hundred times; `sampler` is the glTF sampler JSON.
/// `material` is extra JSON for the material (e.g. an alpha mode); with `alpha`, the black
/// squares are transparent (alpha 0) and the white ones opaque.
fn checker_ground(
    dir: &std::path::Path,
    sampler: &str,
    material: &str,
    alpha: bool,
    factor_alpha: f32,
) -> std::path::PathBuf {
    let mut img = image::RgbaImage::new(8, 8);
    for (x, y, p) in img.enumerate_pixels_mut() {
        let white = (x + y) % 2 == 0;
        let a = if alpha && !white { 0 } else { 255 };
        *p = image::Rgba(if white {
            [255, 255, 255, a]
        } else {
            [0, 0, 0, a]
        });
    }
    img.save(dir.join("checker.png")).unwrap();
    let mut b = Vec::new();
    let floats: [f32; 32] = [
        -50.0, 0.0, -50.0, 50.0, 0.0, -50.0, 50.0, 0.0, 50.0, -50.0, 0.0, 50.0, // positions
        0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, // normals
        0.0, 0.0, 100.0, 0.0, 100.0, 100.0, 0.0, 100.0, // uvs
    ];
    floats
        .iter()
        .for_each(|x| b.extend_from_slice(&x.to_le_bytes()));
    for i in [0u16, 3, 2, 0, 2, 1] {
        b.extend_from_slice(&i.to_le_bytes());
    }
    let json = format!(
        r#"{{ "asset": {{ "version": "2.0" }}, "scene": 0, "scenes": [ {{ "nodes": [0] }} ],
  "nodes": [ {{ "mesh": 0 }} ],
  "meshes": [ {{ "primitives": [ {{ "attributes": {{ "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2 }},
                                   "indices": 3, "material": 0 }} ] }} ],
  "materials": [ {{ "pbrMetallicRoughness": {{ "baseColorTexture": {{ "index": 0 }}, "metallicFactor": 0,
                           "baseColorFactor": [1, 1, 1, {factor_alpha}] }} {material} }} ],
  "textures": [ {{ "source": 0, "sampler": 0 }} ], "samplers": [ {sampler} ],
  "images": [ {{ "uri": "checker.png" }} ],
  "accessors": [
    {{ "bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-50,0,-50], "max": [50,0,50] }},
    {{ "bufferView": 1, "componentType": 5126, "count": 4, "type": "VEC3" }},
    {{ "bufferView": 2, "componentType": 5126, "count": 4, "type": "VEC2" }},
    {{ "bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR" }}
  ],
  "bufferViews": [
    {{ "buffer": 0, "byteOffset": 0, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 48, "byteLength": 48 }},
    {{ "buffer": 0, "byteOffset": 96, "byteLength": 32 }},
    {{ "buffer": 0, "byteOffset": 128, "byteLength": 12 }}
  ],
  "buffers": [ {{ "byteLength": {}, "uri": "data:application/octet-stream;base64,{}" }} ] }}"#,
        b.len(),
        base64(&b)
    );
    let path = dir.join("ground.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

/// Mipmapping by ray cones: far away, where a pixel covers many checker squares, a mipmapped
/// texture gives the squares' mean grey at one sample per pixel, while the same texture
/// sampled at level 0 (the sampler's minFilter LINEAR, no mipmaps) aliases into noise of black
/// and white. Up close both agree.
#[test]
fn mipmaps_keep_distant_textures_from_aliasing() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    let render_ground = |sampler: &str| {
        let path = checker_ground(dir.path(), sampler, "", false, 1.0);
        let s = common::scene(&format!(
            r#"[camera]
            position = [0.0, 1.5, 0.0]
            look_at = [0.0, 1.0, -10.0]
            width = 160
            height = 120
            [render]
            spp = 1
            sky_samples = 0
            [sky.uniform]
            radiance = [0.0, 0.0, 0.0]
            [[sun]]
            direction = [0.0, 1.0, 0.0]
            irradiance = [3.14159, 3.14159, 3.14159]
            [[gltf]]
            path = {:?}
            "#,
            path.display().to_string()
        ));
        common::render(&s)
    };
    let mipmapped = render_ground("{}");
    let level0 = render_ground(r#"{ "minFilter": 9729 }"#);
    // Rows just below the horizon (far: each pixel spans tens of squares) and near the bottom.
    let stats = |f: &terrell::Film, rows: std::ops::Range<u32>| {
        let v: Vec<f64> = rows
            .flat_map(|y| (0..f.width).map(move |x| (x, y)))
            .map(|(x, y)| f.color[f.index(x, y)].y as f64)
            .collect();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64;
        (mean, var.sqrt())
    };
    let far = 59..66;
    let (m_mip, sd_mip) = stats(&mipmapped, far.clone());
    let (m_l0, sd_l0) = stats(&level0, far);
    assert!(m_mip > 0.0 && m_l0 > 0.0);
    assert!(
        sd_l0 > 4.0 * sd_mip,
        "far: σ {sd_l0} at level 0, {sd_mip} mipmapped"
    );
    // The mean is the squares' mean albedo (one half) times the sun's cosine-weighted light.
    assert!((m_mip / 0.5 - 1.0).abs() < 0.15, "far mean {m_mip}");
    let near = 110..120;
    let ((a, _), (b, _)) = (stats(&mipmapped, near.clone()), stats(&level0, near));
    assert!((a / b - 1.0).abs() < 0.1, "near: {a} vs {b}");
}

/// Alpha modes: seen from above, a checker whose black squares have alpha 0 leaves about half
/// the pixels with no surface under MASK and none when OPAQUE (alpha ignored); with BLEND and a
/// base colour alpha of 0.3, the mean colour is 0.3 of the opaque one (30 % of the rays meet
/// the surface). A single-sided surface seen from below is culled; a double-sided one is not.
#[test]
fn alpha_modes_and_back_face_culling() {
    let dir = crate::common::tempdir::tempdir().unwrap();
    // (fraction of pixels that saw no surface, mean luminance).
    let look = |material: &str, alpha: bool, factor_alpha: f32, below: bool| {
        let path = checker_ground(dir.path(), "{}", material, alpha, factor_alpha);
        let y: f32 = if below { -0.5 } else { 0.5 };
        let s = common::scene(&format!(
            r#"[camera]
            position = [0.05, {y}, 0.05]
            look_at = [0.05, 0.0, 0.0501]
            fov_deg = 20.0
            width = 64
            height = 64
            [render]
            spp = 16
            sky_samples = 0
            [sky.uniform]
            radiance = [0.0, 0.0, 0.0]
            [[sun]]
            direction = [0.0, {}, 0.0]
            irradiance = [1.0, 1.0, 1.0]
            [[gltf]]
            path = {:?}
            "#,
            y.signum(),
            path.display().to_string()
        ));
        let f = common::render(&s);
        let n = f.depth.len() as f64;
        let empty = f
            .depth
            .iter()
            .filter(|&&d| d == terrell::render::NO_SURFACE)
            .count() as f64;
        let luma = f.color.iter().map(|c| c.y as f64).sum::<f64>() / n;
        (empty / n, luma)
    };
    let (opaque_empty, opaque) = look("", true, 1.0, false);
    let (mask_empty, _) = look(r#", "alphaMode": "MASK""#, true, 1.0, false);
    let (_, blend) = look(r#", "alphaMode": "BLEND""#, false, 0.3, false);
    assert_eq!(opaque_empty, 0.0);
    assert!(
        (mask_empty - 0.5).abs() < 0.15,
        "mask leaves {mask_empty} empty"
    );
    assert!(
        (blend / opaque - 0.3).abs() < 0.05,
        "blend {blend} vs opaque {opaque}"
    );
    let (culled, _) = look(r#", "doubleSided": false"#, false, 1.0, true);
    let (double, _) = look(r#", "doubleSided": true"#, false, 1.0, true);
    assert_eq!(culled, 1.0);
    assert_eq!(double, 0.0);
}
