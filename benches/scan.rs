//! A scan-like mesh for the benchmarks: the zero set of a rough, noisy "rock" (a sphere
//! displaced by fractal value noise) polygonised by marching tetrahedra on a grid, as range
//! scans are (merged into a distance field, then polygonised). Like a scan it is dense and
//! irregular: triangles of every size and aspect, slivers included, in no useful order.
//! Included with `#[path = "scan.rs"] mod scan;`.

#[path = "../tests/it/common/glb.rs"]
mod glb;

/// Hash of a lattice point to [0, 1).
fn hash(x: i32, y: i32, z: i32) -> f32 {
    let mut h = (x as u32).wrapping_mul(0x8da6_b343)
        ^ (y as u32).wrapping_mul(0xd816_3841)
        ^ (z as u32).wrapping_mul(0xcb1a_b31f);
    h ^= h >> 13;
    h = h.wrapping_mul(0x5bd1_e995);
    h ^= h >> 15;
    (h & 0x00ff_ffff) as f32 / 16_777_216.0
}

/// Trilinear value noise in [0, 1).
fn noise(p: [f32; 3]) -> f32 {
    let i = p.map(|v| v.floor() as i32);
    let f = [p[0] - i[0] as f32, p[1] - i[1] as f32, p[2] - i[2] as f32];
    let s = f.map(|t| t * t * (3.0 - 2.0 * t));
    let mut v = 0.0;
    for c in 0..8 {
        let (dx, dy, dz) = (c & 1, (c >> 1) & 1, (c >> 2) & 1);
        let w = (if dx == 1 { s[0] } else { 1.0 - s[0] })
            * (if dy == 1 { s[1] } else { 1.0 - s[1] })
            * (if dz == 1 { s[2] } else { 1.0 - s[2] });
        v += w * hash(i[0] + dx, i[1] + dy, i[2] + dz);
    }
    v
}

/// The rock's signed field: negative inside.
fn field(p: [f32; 3]) -> f32 {
    let r = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
    let mut n = 0.0;
    let mut scale = 3.0;
    let mut amp = 0.22;
    for _ in 0..4 {
        n += amp * (noise(p.map(|v| v * scale)) - 0.5);
        scale *= 2.17;
        amp *= 0.5;
    }
    r - 1.0 + n
}

/// The rock's triangles (as vertex triples) on an `n`³ grid over [−1.4, 1.4]³.
pub fn rock(n: usize) -> Vec<[[f32; 3]; 3]> {
    let h = 2.8 / n as f32;
    let at = |i: usize| -1.4 + i as f32 * h;
    let m = n + 1;
    let mut values = vec![0.0f32; m * m * m];
    for k in 0..m {
        for j in 0..m {
            for i in 0..m {
                values[(k * m + j) * m + i] = field([at(i), at(j), at(k)]);
            }
        }
    }
    // The cube's corners, and its six tetrahedra around the diagonal 0–6.
    const CORNER: [[usize; 3]; 8] = [
        [0, 0, 0],
        [1, 0, 0],
        [1, 1, 0],
        [0, 1, 0],
        [0, 0, 1],
        [1, 0, 1],
        [1, 1, 1],
        [0, 1, 1],
    ];
    const TETS: [[usize; 4]; 6] = [
        [0, 5, 1, 6],
        [0, 1, 2, 6],
        [0, 2, 3, 6],
        [0, 3, 7, 6],
        [0, 7, 4, 6],
        [0, 4, 5, 6],
    ];
    let mut tris = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                let corner = |c: usize| {
                    let [a, b, d] = CORNER[c];
                    let (x, y, z) = (i + a, j + b, k + d);
                    ([at(x), at(y), at(z)], values[(z * m + y) * m + x])
                };
                for tet in TETS {
                    let v = tet.map(corner);
                    let inside: Vec<usize> = (0..4).filter(|&q| v[q].1 < 0.0).collect();
                    // The crossing of edge a–b, computed from its endpoints in one fixed
                    // order, so that the tetrahedra sharing the edge meet without a crack.
                    let cut = |a: usize, b: usize| {
                        let (a, b) = if v[a].0 < v[b].0 { (a, b) } else { (b, a) };
                        let (pa, fa) = v[a];
                        let (pb, fb) = v[b];
                        let t = fa / (fa - fb);
                        [0, 1, 2].map(|c| pa[c] + t * (pb[c] - pa[c]))
                    };
                    // Outward: from the tetrahedron's inside corners toward its outside ones.
                    let mut outward = [0.0f32; 3];
                    for (q, (p, _)) in v.iter().enumerate() {
                        let sign = if inside.contains(&q) { -1.0 } else { 1.0 };
                        for (o, x) in outward.iter_mut().zip(p) {
                            *o += sign * x;
                        }
                    }
                    let mut push = |t: [[f32; 3]; 3]| {
                        let e1 = [0, 1, 2].map(|c| t[1][c] - t[0][c]);
                        let e2 = [0, 1, 2].map(|c| t[2][c] - t[0][c]);
                        let n = [
                            e1[1] * e2[2] - e1[2] * e2[1],
                            e1[2] * e2[0] - e1[0] * e2[2],
                            e1[0] * e2[1] - e1[1] * e2[0],
                        ];
                        let facing = n[0] * outward[0] + n[1] * outward[1] + n[2] * outward[2];
                        tris.push(if facing < 0.0 { [t[0], t[2], t[1]] } else { t });
                    };
                    match inside.len() {
                        1 | 3 => {
                            let odd = if inside.len() == 1 {
                                inside[0]
                            } else {
                                (0..4).find(|q| !inside.contains(q)).unwrap()
                            };
                            let o: Vec<usize> = (0..4).filter(|&q| q != odd).collect();
                            push([cut(odd, o[0]), cut(odd, o[1]), cut(odd, o[2])]);
                        }
                        2 => {
                            let (a, b) = (inside[0], inside[1]);
                            let out: Vec<usize> = (0..4).filter(|q| !inside.contains(q)).collect();
                            let (c, d) = (out[0], out[1]);
                            let q = [cut(a, c), cut(a, d), cut(b, d), cut(b, c)];
                            push([q[0], q[1], q[2]]);
                            push([q[0], q[2], q[3]]);
                        }
                        _ => {}
                    }
                }
            }
        }
    }
    tris
}

/// `tris` as a binary glTF file: one mesh, positions and u32 indices.
pub fn glb(tris: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let n = tris.len() * 3;
    let mut bin: Vec<u8> = tris
        .iter()
        .flatten()
        .flatten()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let positions = bin.len();
    bin.extend((0..n as u32).flat_map(|i| i.to_le_bytes()));
    let (lo, hi) = tris
        .iter()
        .flatten()
        .fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
            (
                [0, 1, 2].map(|c| lo[c].min(p[c])),
                [0, 1, 2].map(|c| hi[c].max(p[c])),
            )
        });
    let json = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],"nodes":[{{"mesh":0}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}},"indices":1}}]}}],
"buffers":[{{"byteLength":{}}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{positions}}},{{"buffer":0,"byteOffset":{positions},"byteLength":{}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{n},"type":"VEC3","min":{lo:?},"max":{hi:?}}},
{{"bufferView":1,"componentType":5125,"count":{n},"type":"SCALAR"}}]}}"#,
        bin.len(),
        bin.len() - positions
    );
    glb::glb(&json, &bin)
}

/// A scene of the rock on an `n`³ grid, written into `dir` (the GLB beside it).
#[allow(dead_code)]
pub fn scene(dir: &std::path::Path, n: usize) -> terrell::Loaded {
    let path = dir.join("terrell-bench-rock.glb");
    std::fs::write(&path, glb(&rock(n))).unwrap();
    let toml = format!(
        r#"name = "rock"
[camera]
position = [0.4, 0.9, 3.2]
look_at = [0.0, 0.0, 0.0]
fov_deg = 45.0
[[gltf]]
path = "{}"
"#,
        path.display()
    );
    let s = terrell::Loaded::from_toml(&toml, "rock", "rock", dir).unwrap();
    let _ = std::fs::remove_file(&path);
    s
}
