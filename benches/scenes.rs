//! Scenes shared by the benchmarks (included with `#[path = "scenes.rs"] mod scenes;`).

/// 1,051,330 triangles: a 512-band sphere, the towers and the ground.
pub const MILLION: &str = r#"
    name = "million"
    [camera]
    position = [0.0, 30.0, 90.0]
    look_at = [0.0, 25.0, 0.0]
    fov_deg = 50.0
    [[ground]]
    [[sphere]]
    radius = 25.0
    segments = 512
    transform = { position = [0.0, 25.0, 0.0] }
    [[lattice_tower]]
    height = 120.0
    transform = { position = [-60.0, 0.0, -60.0] }
    [[twisted_tower]]
    height = 90.0
    transform = { position = [60.0, 0.0, -60.0] }
"#;
