//! Tangent frames for normal-mapped meshes that come without them: MikkTSpace (Mikkelsen
//! 2008), the convention glTF 2.0 prescribes and normal-map bakers use, via `bevy_mikktspace`.
//!
//! glTF puts the texture origin at the top-left, v growing downward, while a normal map's +Y
//! (green) points *up* the image: the bitangent must follow −v. MikkTSpace's bitangent follows
//! its +v, so it is given v′ = 1 − v (the image's upward axis), which is what the exporters
//! that write glTF tangents (Blender's among them) compute.

use crate::world::geometry::MeshData;
use bevy_mikktspace::{Geometry, generate_tangents};
use glam::{Vec2, Vec3, Vec4};

/// Per-corner tangents (xyz, handedness w) of `mesh`'s triangles, for texture coordinates
/// `uvs` (one per position) and vertex normals (face normals where the mesh has none).
/// A corner whose tangent MikkTSpace cannot determine (no UV extent) gets zero, and the
/// shading then keeps the interpolated normal there.
pub fn per_corner(mesh: &MeshData, uvs: &[Vec2]) -> Vec<[Vec4; 3]> {
    let mut g = Corners {
        mesh,
        uvs,
        out: vec![[Vec4::ZERO; 3]; mesh.indices.len()],
    };
    // The error type has no variants: generation cannot fail.
    let _ = generate_tangents(&mut g);
    g.out
}

struct Corners<'a> {
    mesh: &'a MeshData,
    uvs: &'a [Vec2],
    out: Vec<[Vec4; 3]>,
}

impl Corners<'_> {
    fn index(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[face][vert] as usize
    }
}

impl Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len()
    }
    fn num_vertices_of_face(&self, _: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.index(face, vert)].to_array()
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        match self.mesh.normals.get(self.index(face, vert)) {
            Some(n) => n.to_array(),
            None => {
                let [a, b, c] = self.mesh.indices[face].map(|i| self.mesh.positions[i as usize]);
                (b - a).cross(c - a).normalize_or(Vec3::Z).to_array()
            }
        }
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let uv = self.uvs[self.index(face, vert)];
        [uv.x, 1.0 - uv.y]
    }
    fn set_tangent(
        &mut self,
        tangent_space: Option<bevy_mikktspace::TangentSpace>,
        face: usize,
        vert: usize,
    ) {
        if let Some(t) = tangent_space {
            self.out[face][vert] = Vec4::from(t.tangent_encoded());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A unit quad in the XY plane facing +Z, its texture drawn upright (u along +x, glTF's v
    /// downward, so v along −y): the tangent is +x and the bitangent w·N × T must be +y, the
    /// image's up, where a normal map's green points — so w = +1. Mirroring the texture
    /// (u along −x) flips the tangent and keeps the bitangent up: w = −1.
    #[test]
    fn quad_tangents_follow_u_and_the_image_up() {
        let mesh = MeshData {
            positions: vec![
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
            ],
            normals: vec![Vec3::Z; 4],
            indices: vec![[0, 1, 2], [0, 2, 3]],
            ..MeshData::default()
        };
        let upright = [(0.0, 1.0), (1.0, 1.0), (1.0, 0.0), (0.0, 0.0)].map(Vec2::from);
        for corner in per_corner(&mesh, &upright).iter().flatten() {
            assert!((corner.truncate() - Vec3::X).length() < 1e-5, "{corner}");
            assert_eq!(corner.w, 1.0);
            let b = Vec3::Z.cross(corner.truncate()) * corner.w;
            assert!((b - Vec3::Y).length() < 1e-5);
        }
        let mirrored = [(1.0, 1.0), (0.0, 1.0), (0.0, 0.0), (1.0, 0.0)].map(Vec2::from);
        for corner in per_corner(&mesh, &mirrored).iter().flatten() {
            assert!((corner.truncate() + Vec3::X).length() < 1e-5, "{corner}");
            assert_eq!(corner.w, -1.0);
            let b = Vec3::Z.cross(corner.truncate()) * corner.w;
            assert!((b - Vec3::Y).length() < 1e-5);
        }
    }
}
