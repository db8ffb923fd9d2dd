//! Real third-party assets from the shared folder (TERRELL_SHARED): the Stanford bunny, the
//! Khronos glTF sample models and the HDR skies. `#[ignore]`d by default because a fresh clone
//! has no shared folder; CI runs them with `-- --ignored`.

use crate::common;

use common::{render, scene, shared};

fn model_scene(path: &str, extra: &str) -> String {
    format!(
        r#"
        [camera]
        position = [0.0, 1.0, 4.0]
        look_at = [0.0, 0.5, 0.0]
        width = 96
        height = 54
        [render]
        spp = 2
        [sky.uniform]
        radiance = [0.8, 0.8, 0.8]
        [[sun]]
        direction = [0.3, 0.8, 0.5]
        irradiance = [2.0, 2.0, 2.0]
        [[gltf]]
        path = {path:?}
        {extra}
        "#
    )
}

#[test]
#[ignore = "needs TERRELL_SHARED"]
fn the_bunny_loads_whole_and_renders_in_the_middle() {
    let path = shared().join("assets/meshes/stanford-bunny.glb");
    let text = format!(
        r#"
        [camera]
        position = [-0.02, 0.1, 0.25]
        look_at = [-0.02, 0.1, 0.0]
        width = 128
        height = 96
        [render]
        spp = 1
        [[sun]]
        direction = [0.3, 0.8, 0.5]
        irradiance = [2.0, 2.0, 2.0]
        [[gltf]]
        path = {:?}
        "#,
        path.display().to_string()
    );
    let s = scene(&text);
    assert_eq!(s.world.geometry.accel.len(), 69_451);
    let film = render(&s);
    let hits: Vec<(u32, u32)> = (0..film.height)
        .flat_map(|y| (0..film.width).map(move |x| (x, y)))
        .filter(|&(x, y)| film.depth[film.index(x, y)] < 1.0)
        .collect();
    let coverage = hits.len() as f64 / (film.width * film.height) as f64;
    assert!((0.1..0.8).contains(&coverage), "bunny covers {coverage}");
    let cx = hits.iter().map(|h| h.0 as f64).sum::<f64>() / hits.len() as f64;
    assert!((cx - 64.0).abs() < 20.0, "bunny centred at x = {cx}");
}

fn model(name: &str) -> String {
    shared()
        .join("assets/gltf")
        .join(name)
        .display()
        .to_string()
}

#[test]
#[ignore = "needs TERRELL_SHARED"]
fn every_khronos_model_loads_with_the_maps_it_declares() {
    use terrell::world::material::{Albedo, Workflow};
    let models = [
        ("Box/Box.glb", 12),
        ("BoxTextured/BoxTextured.glb", 12),
        ("Duck/Duck.glb", 4212),
        ("DamagedHelmet/DamagedHelmet.glb", 15452),
        ("NormalTangentMirrorTest/NormalTangentMirrorTest.glb", 5240),
        ("OrientationTest/OrientationTest.glb", 524),
        ("TextureCoordinateTest/TextureCoordinateTest.glb", 10),
        ("SheenChair/SheenChair.gltf", 39936),
        ("SpecGlossVsMetalRough/SpecGlossVsMetalRough.gltf", 9028),
    ];
    for (name, triangles) in models {
        let s = scene(&model_scene(&model(name), ""));
        eprintln!(
            "{name}: {} triangles, warnings {:?}",
            s.world.geometry.accel.len(),
            s.warnings
        );
        assert_eq!(s.world.geometry.accel.len(), triangles, "{name}");
        let film = render(&s);
        assert!(film.color.iter().all(|c| c.is_finite()), "{name}");
    }
    // The helmet's one material has every core map.
    let helmet = scene(&model_scene(&model("DamagedHelmet/DamagedHelmet.glb"), ""));
    let m = &helmet.world.geometry.materials[0];
    assert!(matches!(m.albedo, Albedo::Texture { .. }));
    assert!(matches!(
        m.workflow,
        Workflow::MetallicRoughness { texture: Some(_) }
    ));
    assert!(m.normal_map.is_some() && m.occlusion.is_some() && m.emission_texture.is_some());
    // SheenChair reads its occlusion from the second texture coordinate set.
    let chair = scene(&model_scene(&model("SheenChair/SheenChair.gltf"), ""));
    assert!(!chair.world.geometry.extras.is_empty());
    assert!(
        chair
            .world
            .geometry
            .materials
            .iter()
            .any(|m| m.occlusion.is_some_and(|(t, _)| t.texcoord == 1))
    );
    // SpecGlossVsMetalRough has a bottle in each workflow.
    let bottles = scene(&model_scene(
        &model("SpecGlossVsMetalRough/SpecGlossVsMetalRough.gltf"),
        "",
    ));
    let workflows = |sg: bool| {
        bottles.world.geometry.materials.iter().any(|m| {
            matches!(m.workflow, Workflow::SpecularGlossiness { .. }) == sg
                && m.normal_map.is_some()
        })
    };
    assert!(workflows(true) && workflows(false));
}

#[test]
#[ignore = "needs TERRELL_SHARED"]
fn base_colour_textures_are_used() {
    // BoxTextured's faces carry a texture with saturated colours; an untextured grey box would
    // have none.
    let lights = "[sky.uniform]\nradiance = [0.8, 0.8, 0.8]\n[[sun]]\ndirection = [0.3, 0.8, 0.5]\nirradiance = [2.0, 2.0, 2.0]\n";
    let path = model("BoxTextured/BoxTextured.glb");
    let film = render(&view(&path, [1.2, 1.0, 2.0], [0.0, 0.0, 0.0], lights));
    let saturated = film
        .color
        .iter()
        .filter(|c| c.max_element() > 0.05 && c.max_element() > 3.0 * c.min_element())
        .count();
    assert!(saturated > 2000, "only {saturated} saturated pixels");
}

#[test]
#[ignore = "needs TERRELL_SHARED"]
fn hdr_skies_load_in_both_compressions_and_agree() {
    let load = |name: &str| {
        let text = format!(
            "[camera]\nposition = [0.0, 0.0, 0.0]\nwidth = 64\nheight = 32\nfov_deg = 90.0\n[render]\nspp = 1\n[sky.map]\npath = {:?}\n",
            shared()
                .join("assets/hdri")
                .join(name)
                .display()
                .to_string()
        );
        render(&scene(&text))
    };
    let dwab = load("city.exr");
    let zip = load("city.zip.exr");
    let mean =
        |f: &terrell::Film| f.color.iter().map(|c| c.y as f64).sum::<f64>() / f.color.len() as f64;
    assert!(mean(&zip) > 0.0);
    // DWAB is lossy; the two files hold the same image.
    assert!(
        (mean(&dwab) / mean(&zip) - 1.0).abs() < 0.05,
        "{} vs {}",
        mean(&dwab),
        mean(&zip)
    );
}

#[test]
#[ignore = "needs TERRELL_SHARED"]
fn cie_table_matches_the_shared_csv() {
    use terrell::spectrum::cie::CIE_1931_XYZ;
    let text = std::fs::read_to_string(shared().join("data/cie1931_2deg_xyz_1nm.csv")).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| l.split(',').map(|v| v.trim().parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), CIE_1931_XYZ.len());
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row[0], 360.0 + i as f64);
        for k in 0..3 {
            assert_eq!(
                CIE_1931_XYZ[i][k],
                row[k + 1] as f32,
                "λ = {}, column {k}",
                row[0]
            );
        }
    }
}

/// NormalTangentMirrorTest seen face-on, lit by a sun from `sun` and a dim sky.
fn mirror_test(sun: [f32; 3]) -> terrell::Loaded {
    face_on(
        &model("NormalTangentMirrorTest/NormalTangentMirrorTest.glb"),
        sun,
        0.3,
        2.0,
    )
}

/// For each of the 5 × 8 cells of the mirror test's two panels (hemispheres on the left, flat
/// normal-mapped plates on the right; columns: geometry, normal map, V-mirrored, U-mirrored),
/// the luminance contrast (a − b)/(a + b) between its two halves across `axis` (0: right minus
/// left, 1: top minus bottom).
fn cell_contrasts(film: &terrell::Film, axis: usize) -> Vec<[f64; 8]> {
    const XS: [u32; 8] = [53, 100, 147, 195, 285, 330, 377, 425];
    const YS: [u32; 5] = [122, 182, 240, 297, 355];
    let lum = |x: u32, y: u32| {
        let c = film.color[film.index(x, y)];
        (0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z) as f64
    };
    YS.iter()
        .map(|&cy| {
            XS.map(|cx| {
                let (mut a, mut b) = (0.0, 0.0);
                for dy in -14i32..=14 {
                    for dx in -14i32..=14 {
                        let (along, across) = if axis == 0 { (dx, dy) } else { (-dy, dx) };
                        if along.abs() < 3 || across.abs() > 12 {
                            continue;
                        }
                        let l = lum((cx as i32 + dx) as u32, (cy as i32 + dy) as u32);
                        if along > 0 { a += l } else { b += l }
                    }
                }
                (a - b) / (a + b)
            })
        })
        .collect()
}

/// The hemispheres of the left panel are lit from the sun's side in every normal-mapped
/// column — the plain one, the V-mirrored and the U-mirrored texture layouts — so tangents and
/// their handedness are used as glTF defines them. (The right panel is a polished gold metal:
/// it reflects the sun only in the mirror direction.) With the tangent frame deliberately
/// flipped, the same columns are lit from the wrong side: the test can fail.
#[test]
#[ignore = "needs TERRELL_SHARED"]
fn normal_maps_light_mirrored_bumps_from_the_light() {
    // Sun from above, then from the right (the rows lay their textures out differently, so
    // each direction tests tangents and bitangents in some of them).
    for (sun, axis) in [([0.0, 1.0, 0.4], 1), ([1.0, 0.0, 0.4], 0)] {
        let contrasts = cell_contrasts(&render(&mirror_test(sun)), axis);
        let mut broken = mirror_test(sun);
        for e in &mut broken.world.geometry.extras {
            // Both tangent-plane axes reversed: every bump turns into a dimple.
            for t in &mut e.tangents {
                *t = glam::Vec4::new(-t.x, -t.y, -t.z, t.w);
            }
        }
        let wrong = cell_contrasts(&render(&broken), axis);
        for row in 0..5 {
            for col in 1..=3 {
                let (c, w) = (contrasts[row][col], wrong[row][col]);
                assert!(c > 0.5, "sun {sun:?}: cell {row},{col} contrast {c:.2}");
                assert!(
                    w < -0.3,
                    "control, sun {sun:?}: cell {row},{col} contrast {w:.2}"
                );
            }
            // The real hemisphere (column 0) does not depend on tangents.
            assert!(contrasts[row][0] > 0.5 && wrong[row][0] > 0.5);
        }
    }
}

/// MikkTSpace tangents generated for NormalTangentMirrorTest (its texture layouts include
/// mirrored ones) agree with the tangents the file was exported with: the convention of
/// `scene::tangents` is the exporters'.
#[test]
#[ignore = "needs TERRELL_SHARED"]
fn generated_tangents_match_the_exported_ones() {
    use glam::{Vec2, Vec3, Vec4};
    let path = model("NormalTangentMirrorTest/NormalTangentMirrorTest.glb");
    let (doc, buffers, _) = gltf::import(&path).unwrap();
    let (mut agree, mut total) = (0, 0);
    for mesh in doc.meshes() {
        for prim in mesh.primitives() {
            let r = prim.reader(|b| Some(&buffers[b.index()].0[..]));
            let data = terrell::world::geometry::MeshData {
                positions: r.read_positions().unwrap().map(Vec3::from).collect(),
                normals: r.read_normals().unwrap().map(Vec3::from).collect(),
                uvs: r
                    .read_tex_coords(0)
                    .unwrap()
                    .into_f32()
                    .map(Vec2::from)
                    .collect(),
                indices: {
                    let flat: Vec<u32> = r.read_indices().unwrap().into_u32().collect();
                    flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect()
                },
                ..Default::default()
            };
            let exported: Vec<Vec4> = r.read_tangents().unwrap().map(Vec4::from).collect();
            let generated = terrell::loader::tangents::per_corner(&data, &data.uvs);
            for (tri, corners) in data.indices.iter().zip(&generated) {
                for (k, g) in corners.iter().enumerate() {
                    let e = exported[tri[k] as usize];
                    total += 1;
                    if g.w == e.w.signum() && g.truncate().dot(e.truncate().normalize()) > 0.9 {
                        agree += 1;
                    }
                }
            }
        }
    }
    let fraction = agree as f64 / total as f64;
    assert!(fraction > 0.95, "{agree} of {total} corners agree");
}

/// A face-on view (480 × 480) of a model in the unit box, lit by a sun from `sun` with
/// `irradiance` under a uniform sky of `sky` that lights nothing (no sky samples).
fn face_on(path: &str, sun: [f32; 3], sky: f32, irradiance: f32) -> terrell::Loaded {
    scene(&format!(
        r#"
        [camera]
        position = [0.0, 0.0, 3.5]
        look_at = [0.0, 0.0, 0.0]
        fov_deg = 50.0
        width = 480
        height = 480
        [render]
        spp = 4
        sky_samples = 0
        [sky.uniform]
        radiance = [{sky:?}, {sky:?}, {sky:?}]
        [[sun]]
        direction = {sun:?}
        irradiance = [{irradiance:?}, {irradiance:?}, {irradiance:?}]
        [[gltf]]
        path = {path:?}
        "#
    ))
}

/// Luminance of a film pixel.
fn luma(film: &terrell::Film, x: u32, y: u32) -> f64 {
    let c = film.color[film.index(x, y)];
    (0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z) as f64
}

/// TextureCoordinateTest: each of the four squares carries its label and a checker marker in
/// its outer corner when the texture's origin is its top-left corner and v grows downward
/// (glTF 2.0 §3.8.4): a flipped v would put the marker in the square's other corner along the
/// side, a flipped u in the one along the top or bottom.
#[test]
#[ignore = "needs TERRELL_SHARED"]
fn texture_coordinates_put_the_markers_in_the_outer_corners() {
    let film = render(&face_on(
        &model("TextureCoordinateTest/TextureCoordinateTest.glb"),
        [0.0, 0.0, 1.0],
        0.0,
        3.0,
    ));
    // Square origins (top-left pixel) and which corner is outer: (x, y) with 0 = left/top.
    let squares = [
        ((65, 65), (0, 0)),
        ((270, 65), (1, 0)),
        ((65, 270), (0, 1)),
        ((270, 270), (1, 1)),
    ];
    for ((x0, y0), outer) in squares {
        let size = 145;
        let mut inside: Vec<f64> = (0..size)
            .flat_map(|dy| (0..size).map(move |dx| (dx, dy)))
            .map(|(dx, dy)| luma(&film, x0 + dx, y0 + dy))
            .collect();
        inside.sort_by(f64::total_cmp);
        let median = inside[inside.len() / 2];
        // The fraction of dark pixels in the 30 × 30 corner (cx, cy) of the square.
        let dark = |cx: u32, cy: u32| {
            let (bx, by) = (x0 + 5 + cx * (size - 40), y0 + 5 + cy * (size - 40));
            let n = (0..30)
                .flat_map(|dy| (0..30).map(move |dx| (dx, dy)))
                .filter(|&(dx, dy)| luma(&film, bx + dx, by + dy) < 0.4 * median)
                .count();
            n as f64 / 900.0
        };
        let (ox, oy) = outer;
        assert!(
            dark(ox, oy) > 0.15,
            "square at {x0},{y0}: outer corner {}",
            dark(ox, oy)
        );
        for (cx, cy) in [(1 - ox, oy), (ox, 1 - oy)] {
            assert!(
                dark(cx, cy) < 0.05,
                "square at {x0},{y0}: corner {cx},{cy} {}",
                dark(cx, cy)
            );
        }
    }
}

/// OrientationTest: each arrow is a mesh placed by its node's rotation (as a quaternion or a
/// matrix) and translation; placed right, its tip reaches into the static target of its colour.
/// The targets' boxes are read from the file independently; a rotation applied wrongly (or
/// not at all) leaves them with only their own corners.
#[test]
#[ignore = "needs TERRELL_SHARED"]
fn orientation_test_arrows_point_into_their_targets() {
    use glam::Vec3;
    let path = model("OrientationTest/OrientationTest.glb");
    let s = scene(&model_scene(&path, ""));
    let (doc, _, _) = gltf::import(&path).unwrap();
    let world = &s.world.geometry;
    let corners = world.accel.triangles();
    let mut checked = 0;
    for node in doc.nodes() {
        let name = node.name().unwrap_or("");
        let Some(target) = name.strip_prefix("Target") else {
            continue;
        };
        let prim = node.mesh().unwrap().primitives().next().unwrap();
        let b = prim.bounding_box();
        let (lo, hi) = (Vec3::from(b.min) - 0.05, Vec3::from(b.max) + 0.05);
        let own_triangles = prim.indices().map_or(0, |a| a.count() / 3);
        let material = prim.material().index().unwrap();
        // World materials are numbered in the order the loader first meets them: find the one
        // with this base colour.
        let colour = prim.material().pbr_metallic_roughness().base_color_factor();
        let wm = world
            .materials
            .iter()
            .position(|m| {
                m.albedo
                    == terrell::world::material::Albedo::Constant(Vec3::new(
                        colour[0], colour[1], colour[2],
                    ))
            })
            .unwrap_or_else(|| panic!("material {material} of {name}"));
        let inside = world
            .attributes
            .iter()
            .zip(&corners)
            .filter(|(a, _)| a.material as usize == wm)
            .flat_map(|(_, t)| [t.v0, t.v1, t.v2])
            .filter(|v| {
                let v = Vec3::from(*v);
                v.cmpge(lo).all() && v.cmple(hi).all()
            })
            .count();
        assert!(
            inside > 3 * own_triangles,
            "arrow {target}: {inside} corners in its target, which has {own_triangles} triangles"
        );
        checked += 1;
    }
    assert_eq!(checked, 6);
}

/// A model seen from `eye` toward `at` (320 × 240, 40°), with `lights` (TOML) and no others.
fn view(path: &str, eye: [f32; 3], at: [f32; 3], lights: &str) -> terrell::Loaded {
    scene(&format!(
        r#"
        [camera]
        position = {eye:?}
        look_at = {at:?}
        fov_deg = 40.0
        width = 320
        height = 240
        [render]
        spp = 4
        {lights}
        [[gltf]]
        path = {path:?}
        "#
    ))
}

fn mean_luma(film: &terrell::Film) -> f64 {
    let n = film.width * film.height;
    (0..n)
        .map(|i| luma(film, i % film.width, i / film.width))
        .sum::<f64>()
        / n as f64
}

/// DamagedHelmet in the dark: only its emissive texture lights it, so its lamps and visor
/// display shine while the rest of the helmet stays black — and without the emissive texture
/// nothing does.
#[test]
#[ignore = "needs TERRELL_SHARED"]
fn damaged_helmet_glows_only_where_its_emissive_map_says() {
    let path = model("DamagedHelmet/DamagedHelmet.glb");
    let dark = "[sky.uniform]\nradiance = [0.0, 0.0, 0.0]\n";
    let s = view(&path, [0.0, 0.0, 3.0], [0.0, 0.0, 0.0], dark);
    let film = render(&s);
    let on_helmet: Vec<f64> = (0..film.width * film.height)
        .filter(|&i| film.depth[i as usize] < 10.0)
        .map(|i| luma(&film, i % film.width, i / film.width))
        .collect();
    let glowing = on_helmet.iter().filter(|&&l| l > 0.05).count() as f64 / on_helmet.len() as f64;
    let black = on_helmet.iter().filter(|&&l| l < 1e-4).count() as f64 / on_helmet.len() as f64;
    assert!(
        on_helmet.len() > 10_000,
        "{} helmet pixels",
        on_helmet.len()
    );
    assert!(
        (0.01..0.4).contains(&glowing),
        "{glowing} of the helmet glows"
    );
    assert!(black > 0.5, "{black} of the helmet is black");
    let mut s = view(&path, [0.0, 0.0, 3.0], [0.0, 0.0, 0.0], dark);
    s.world
        .geometry
        .materials
        .iter_mut()
        .for_each(|m| m.emission_texture = None);
    // (The emissive factor alone, white, would light everything: remove it too.)
    s.world
        .geometry
        .materials
        .iter_mut()
        .for_each(|m| m.emission = glam::Vec3::ZERO);
    assert_eq!(mean_luma(&render(&s)), 0.0);
}

/// SheenChair under a uniform sky: its occlusion map (on the second texture coordinate set,
/// behind a texture transform) darkens the sky light in the creases. Ignoring it brightens
/// the chair; reading it with the first set instead puts the darkening elsewhere.
#[test]
#[ignore = "needs TERRELL_SHARED"]
fn sheen_chair_uses_its_occlusion_map_on_the_second_uv_set() {
    let path = model("SheenChair/SheenChair.gltf");
    let sky = "[sky.uniform]\nradiance = [1.0, 1.0, 1.0]\n";
    let make = || view(&path, [0.0, 0.6, 2.2], [0.0, 0.4, 0.0], sky);
    let with = render(&make());
    let mut without = make();
    without
        .world
        .geometry
        .materials
        .iter_mut()
        .for_each(|m| m.occlusion = None);
    let without = render(&without);
    let mut first_set = make();
    for m in &mut first_set.world.geometry.materials {
        if let Some((t, _)) = &mut m.occlusion {
            t.texcoord = 0;
        }
    }
    let first_set = render(&first_set);
    let on_chair = |f: &terrell::Film| {
        let hits: Vec<f64> = (0..f.width * f.height)
            .filter(|&i| f.depth[i as usize] < 10.0)
            .map(|i| luma(f, i % f.width, i / f.width))
            .collect();
        hits.iter().sum::<f64>() / hits.len() as f64
    };
    let (a, b) = (on_chair(&with), on_chair(&without));
    assert!(a < 0.97 * b, "with occlusion {a}, without {b}");
    let differ = (0..with.color.len())
        .filter(|&i| (with.color[i] - first_set.color[i]).abs().max_element() > 0.02)
        .count();
    assert!(
        differ > with.color.len() / 50,
        "{differ} pixels differ between the UV sets"
    );
}

/// SpecGlossVsMetalRough: the same bottle twice, one in the specular-glossiness workflow
/// (KHR_materials_pbrSpecularGlossiness), one in metallic-roughness. Both render alike (their
/// mean colours agree), and both show their textures' saturated colours.
#[test]
#[ignore = "needs TERRELL_SHARED"]
fn both_workflows_render_the_bottle_alike() {
    let path = model("SpecGlossVsMetalRough/SpecGlossVsMetalRough.gltf");
    let lights = "[sky.uniform]\nradiance = [0.6, 0.6, 0.6]\n[[sun]]\ndirection = [0.3, 0.8, 0.6]\nirradiance = [2.0, 2.0, 2.0]\n";
    let film = render(&view(&path, [0.0, 0.13, 0.7], [0.0, 0.12, 0.0], lights));
    let half = |left: bool| {
        let (mut sum, mut n) = (glam::DVec3::ZERO, 0);
        for y in 0..film.height {
            for x in 0..film.width {
                let i = film.index(x, y);
                if (x < film.width / 2) == left && film.depth[i] < 10.0 {
                    sum += film.color[i].as_dvec3();
                    n += 1;
                }
            }
        }
        (sum / n as f64, n)
    };
    let ((a, na), (b, nb)) = (half(true), half(false));
    assert!(na > 2000 && nb > 2000, "{na} and {nb} bottle pixels");
    let rel = (a - b).abs().max_element() / a.max_element();
    assert!(rel < 0.15, "left {a}, right {b}");
    // The bottle is green-yellow: not grey.
    for c in [a, b] {
        assert!(c.y > 1.3 * c.z, "{c}");
    }
}

/// Box and Duck: the box's base colour factor (red) and the duck's base colour texture
/// (yellow body, orange beak) show; ignored, both would be the default grey.
#[test]
#[ignore = "needs TERRELL_SHARED"]
fn box_and_duck_show_their_base_colours() {
    let lights = "[sky.uniform]\nradiance = [0.5, 0.5, 0.5]\n[[sun]]\ndirection = [0.3, 0.8, 0.6]\nirradiance = [2.0, 2.0, 2.0]\n";
    let mean_hit = |film: &terrell::Film| {
        let (mut sum, mut n) = (glam::DVec3::ZERO, 0);
        for i in 0..film.color.len() {
            if film.depth[i] < 100.0 {
                sum += film.color[i].as_dvec3();
                n += 1;
            }
        }
        assert!(n > 1000, "{n} pixels");
        sum / n as f64
    };
    let red = mean_hit(&render(&view(
        &model("Box/Box.glb"),
        [1.5, 1.2, 2.5],
        [0.0, 0.0, 0.0],
        lights,
    )));
    assert!(red.x > 4.0 * red.y && red.x > 4.0 * red.z, "box {red}");
    let duck = mean_hit(&render(&view(
        &model("Duck/Duck.glb"),
        [0.0, 1.0, 3.5],
        [0.0, 0.7, 0.0],
        lights,
    )));
    // Yellow: red and green well above blue.
    assert!(
        duck.x > 2.0 * duck.z && duck.y > 2.0 * duck.z,
        "duck {duck}"
    );
}
