//! Triangle meshes and the world they are assembled into.
//!
//! Every object (procedural or glTF) becomes a [`MeshData`] in its own coordinates; the
//! [`WorldBuilder`] places it with an affine transform, flattens it into world-frame triangles and
//! builds the BVH. Shading attributes are stored per triangle in BVH slot order, next to nothing
//! else, so a hit touches one contiguous record.

use crate::accel::Accel;
use crate::scene::material::{Material, Texture};
use glam::{Affine3A, Vec2, Vec3, Vec3A};
use obvhs::triangle::Triangle;

/// An indexed triangle mesh in object coordinates. `normals` and `uvs` are either empty or have
/// one entry per position.
#[derive(Clone, Debug, Default)]
pub struct MeshData {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub indices: Vec<[u32; 3]>,
}

impl MeshData {
    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// Checks the invariants every consumer relies on: indices in range, attribute arrays of the
    /// right length, finite positions. Returns a description of the first violation.
    pub fn check(&self) -> Result<(), String> {
        let n = self.positions.len();
        if !self.normals.is_empty() && self.normals.len() != n {
            return Err(format!("{} normals for {n} positions", self.normals.len()));
        }
        if !self.uvs.is_empty() && self.uvs.len() != n {
            return Err(format!(
                "{} texture coordinates for {n} positions",
                self.uvs.len()
            ));
        }
        if let Some(p) = self.positions.iter().find(|p| !p.is_finite()) {
            return Err(format!("non-finite vertex position {p}"));
        }
        if let Some(t) = self
            .indices
            .iter()
            .find(|t| t.iter().any(|&i| i as usize >= n))
        {
            return Err(format!("triangle {t:?} indexes past the {n} vertices"));
        }
        Ok(())
    }
}

/// What shading needs of one triangle, in world coordinates.
#[derive(Clone, Copy, Debug)]
pub struct TriangleAttributes {
    /// Vertex normals (unit), or the face normal three times for flat meshes.
    pub normals: [Vec3A; 3],
    pub uvs: [Vec2; 3],
    pub material: u32,
    /// Which scene object the triangle belongs to.
    pub object: u32,
}

/// The static scene: world-frame triangles in a BVH, their attributes, materials and textures.
pub struct World {
    pub accel: Accel,
    /// Indexed by BVH slot.
    pub attributes: Vec<TriangleAttributes>,
    pub materials: Vec<Material>,
    pub textures: Vec<Texture>,
    /// Object names, indexed by object id.
    pub objects: Vec<String>,
}

/// Bytes one triangle costs once built: input triangle, attributes, BVH-order copy and the
/// BVH itself (measured on a 1M-triangle scene, rounded up).
pub const BYTES_PER_TRIANGLE: u64 = 400;

/// Collects placed meshes, then builds the [`World`].
#[derive(Default)]
pub struct WorldBuilder {
    triangles: Vec<Triangle>,
    attributes: Vec<TriangleAttributes>,
    pub materials: Vec<Material>,
    pub textures: Vec<Texture>,
    objects: Vec<String>,
}

impl WorldBuilder {
    /// Registers a named object and returns its id.
    pub fn add_object(&mut self, name: impl Into<String>) -> u32 {
        self.objects.push(name.into());
        (self.objects.len() - 1) as u32
    }

    /// Adds a material and returns its index.
    pub fn add_material(&mut self, m: Material) -> u32 {
        self.materials.push(m);
        (self.materials.len() - 1) as u32
    }

    /// Adds a texture and returns its index.
    pub fn add_texture(&mut self, t: Texture) -> u32 {
        self.textures.push(t);
        (self.textures.len() - 1) as u32
    }

    /// Places `mesh` into the world with `world_from_object`. The mesh must pass
    /// [`MeshData::check`]; an error says that a placed vertex left the f32 range.
    pub fn add_mesh(
        &mut self,
        mesh: &MeshData,
        world_from_object: Affine3A,
        material: u32,
        object: u32,
    ) -> Result<(), String> {
        debug_assert!(mesh.check().is_ok());
        let total = (self.triangles.len() + mesh.indices.len()) as u64;
        let budget = crate::memory::budget();
        if total * BYTES_PER_TRIANGLE > budget {
            return Err(format!(
                "the scene would hold {total} triangles, about {:.1} GiB once built, more than the \
                 {:.1} GiB it may use; use fewer or coarser objects",
                (total * BYTES_PER_TRIANGLE) as f64 / (1u64 << 30) as f64,
                budget as f64 / (1u64 << 30) as f64
            ));
        }
        // Normals transform with the inverse transpose of the linear part.
        let normal_from_object = world_from_object.matrix3.inverse().transpose();
        let positions: Vec<Vec3A> = mesh
            .positions
            .iter()
            .map(|&p| world_from_object.transform_point3a(p.into()))
            .collect();
        if let Some(p) = positions.iter().find(|p| !p.is_finite()) {
            return Err(format!(
                "a vertex is placed at {p}, outside the range of 32-bit floats; use smaller sizes or scales"
            ));
        }
        self.triangles.reserve(mesh.indices.len());
        self.attributes.reserve(mesh.indices.len());
        for tri in &mesh.indices {
            let [a, b, c] = tri.map(|i| i as usize);
            let (v0, v1, v2) = (positions[a], positions[b], positions[c]);
            let face = (v1 - v0).cross(v2 - v0).normalize_or_zero();
            let normals = if mesh.normals.is_empty() {
                [face; 3]
            } else {
                [a, b, c].map(|i| {
                    let n = (normal_from_object * Vec3A::from(mesh.normals[i])).normalize_or_zero();
                    if n == Vec3A::ZERO { face } else { n }
                })
            };
            let uvs = if mesh.uvs.is_empty() {
                [Vec2::ZERO, Vec2::X, Vec2::Y]
            } else {
                [mesh.uvs[a], mesh.uvs[b], mesh.uvs[c]]
            };
            // A triangle of zero area (in f32) can never be hit (obvhs rejects it), and many of
            // them at one point give the BVH builder identical boxes to merge into a deep chain:
            // leave them out.
            if (v1 - v0).cross(v2 - v0) == Vec3A::ZERO {
                continue;
            }
            self.triangles.push(Triangle { v0, v1, v2 });
            self.attributes.push(TriangleAttributes {
                normals,
                uvs,
                material,
                object,
            });
        }
        Ok(())
    }

    /// The radius of the smallest sphere about `centre` holding every triangle added so far.
    pub fn bounding_radius(&self, centre: glam::DVec3) -> f64 {
        self.triangles
            .iter()
            .flat_map(|t| [t.v0, t.v1, t.v2])
            .map(|v| (v.as_dvec3() - centre).length())
            .fold(0.0, f64::max)
    }

    /// Number of triangles added so far.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Builds the BVH and lays the attributes out in slot order.
    pub fn build(self) -> World {
        let accel = Accel::build(&self.triangles);
        let attributes = accel
            .slot_to_input()
            .iter()
            .map(|&i| self.attributes[i as usize])
            .collect();
        World {
            accel,
            attributes,
            materials: self.materials,
            textures: self.textures,
            objects: self.objects,
        }
    }
}
