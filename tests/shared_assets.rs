//! Real third-party assets from the shared folder (TERRELL_SHARED): the Stanford bunny, the
//! Khronos glTF sample models and the HDR skies. `#[ignore]`d by default because a fresh clone
//! has no shared folder; CI runs them with `-- --ignored`.

mod common;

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
    assert_eq!(s.world.accel.len(), 69_451);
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

#[test]
#[ignore = "needs TERRELL_SHARED"]
fn khronos_models_load_or_name_the_extension_they_require() {
    let models = [
        ("Box/Box.glb", 12),
        ("BoxTextured/BoxTextured.glb", 12),
        ("Duck/Duck.glb", 4212),
        ("DamagedHelmet/DamagedHelmet.glb", 15452),
        ("NormalTangentMirrorTest/NormalTangentMirrorTest.glb", 5240),
        ("OrientationTest/OrientationTest.glb", 524),
        ("TextureCoordinateTest/TextureCoordinateTest.glb", 10),
    ];
    for (model, triangles) in models {
        let path = shared()
            .join("assets/gltf")
            .join(model)
            .display()
            .to_string();
        let s = scene(&model_scene(&path, ""));
        assert_eq!(s.world.accel.len(), triangles, "{model}");
        let film = render(&s);
        assert!(film.color.iter().all(|c| c.is_finite()), "{model}");
    }
    // Files that *require* an extension terrell does not implement yet fail with its name.
    for (model, extension) in [
        ("SheenChair/SheenChair.gltf", "KHR_texture_transform"),
        (
            "SpecGlossVsMetalRough/SpecGlossVsMetalRough.gltf",
            "KHR_materials_pbrSpecularGlossiness",
        ),
    ] {
        let path = shared()
            .join("assets/gltf")
            .join(model)
            .display()
            .to_string();
        let err = terrell::Scene::from_toml(&model_scene(&path, ""), "t.toml", "t", ".".as_ref())
            .err()
            .unwrap_or_else(|| panic!("{model} should be refused"))
            .to_string();
        assert!(err.contains(extension), "{model}: {err}");
    }
}

#[test]
#[ignore = "needs TERRELL_SHARED"]
fn base_colour_textures_are_used() {
    // BoxTextured's faces carry a texture with saturated colours; an untextured grey box would
    // have none.
    let path = shared()
        .join("assets/gltf/BoxTextured/BoxTextured.glb")
        .display()
        .to_string();
    let film = render(&scene(&model_scene(&path, "")));
    let saturated = film
        .color
        .iter()
        .filter(|c| c.max_element() > 0.05 && c.max_element() > 3.0 * c.min_element())
        .count();
    assert!(saturated > 50, "only {saturated} saturated pixels");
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
