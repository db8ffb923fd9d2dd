//! Triangle meshes and the world they are assembled into.
//!
//! Every object (procedural or glTF) becomes a [`MeshData`] in its own coordinates; the
//! [`GeometryBuilder`] places it with an affine transform, flattens it into world-frame triangles and
//! builds the BVH. Shading attributes are stored per triangle in BVH slot order, next to nothing
//! else, so a hit touches one contiguous record.

use crate::accel::{Accel, Hit};
use crate::world::material::{AlphaMode, Material, Texture};
use glam::{Affine3A, Vec2, Vec3, Vec3A, Vec4};
use obvhs::ray::Ray;
use obvhs::triangle::Triangle;

/// An indexed triangle mesh in object coordinates. `normals`, `uvs`, `uvs1` and `tangents` are
/// either empty or have one entry per position.
#[derive(Clone, Debug, Default)]
pub struct MeshData {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    /// The second texture coordinate set (glTF TEXCOORD_1).
    pub uvs1: Vec<Vec2>,
    /// Tangents (xyz) with the bitangent's handedness (w = ±1): B = w · N × T (glTF 2.0).
    pub tangents: Vec<Vec4>,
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
        for (len, what) in [
            (self.uvs.len(), "texture coordinates"),
            (self.uvs1.len(), "second texture coordinates"),
            (self.tangents.len(), "tangents"),
        ] {
            if len != 0 && len != n {
                return Err(format!("{len} {what} for {n} positions"));
            }
        }
        if let Some(p) = self.positions.iter().find(|p| !p.is_finite()) {
            return Err(format!("non-finite vertex position {p}"));
        }
        // A NaN normal, texture coordinate or tangent would reach the shading of every ray
        // that hits its triangle.
        fn finite<T: std::fmt::Display>(
            what: &str,
            values: &[T],
            ok: impl Fn(&T) -> bool,
        ) -> Result<(), String> {
            match values.iter().position(|v| !ok(v)) {
                Some(i) => Err(format!("vertex {i} has a non-finite {what} {}", values[i])),
                None => Ok(()),
            }
        }
        finite("normal", &self.normals, |v| v.is_finite())?;
        finite("texture coordinate", &self.uvs, |v| v.is_finite())?;
        finite("second texture coordinate", &self.uvs1, |v| v.is_finite())?;
        finite("tangent", &self.tangents, |v| v.is_finite())?;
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

/// What only some meshes have (normal-mapped or two-UV-set glTF meshes), kept apart so that
/// the others do not pay for it.
#[derive(Clone, Copy, Debug, Default)]
pub struct TriangleExtras {
    /// World-frame tangents with handedness w, or zero where the mesh has none.
    pub tangents: [Vec4; 3],
    pub uvs1: [Vec2; 3],
}

/// The static scene: world-frame triangles in a BVH, their attributes, materials and textures.
pub struct Geometry {
    pub accel: Accel,
    /// Indexed by BVH slot.
    pub attributes: Vec<TriangleAttributes>,
    /// Indexed by BVH slot; empty when no mesh has tangents or a second UV set.
    pub extras: Vec<TriangleExtras>,
    /// Whether some material lets rays through (alpha mask or blend, single-sided): only then
    /// are intersections filtered.
    pub see_through: bool,
    pub materials: Vec<Material>,
    pub textures: Vec<Texture>,
    /// Object names, indexed by object id.
    pub objects: Vec<String>,
}

impl Geometry {
    /// The same geometry in a BVH built another way, each triangle's attributes kept with it
    /// (the new slots permute the old ones): the image is the same, only the speed changes
    /// (`terrell study`'s BVH sweep).
    pub fn rebuilt(self, build: crate::accel::Build) -> Geometry {
        let accel = Accel::build_by(&self.accel.triangles(), build);
        let order = accel.slot_to_input();
        let attributes = order.iter().map(|&i| self.attributes[i as usize]).collect();
        let extras = if self.extras.is_empty() {
            Vec::new()
        } else {
            order.iter().map(|&i| self.extras[i as usize]).collect()
        };
        Geometry {
            accel,
            attributes,
            extras,
            ..self
        }
    }

    /// The closest surface `ray` meets. Surfaces that let rays through (alpha cut-outs and
    /// blending, culled back faces) are tested only when the world has some.
    #[inline]
    pub fn closest_hit(&self, ray: Ray) -> Option<Hit> {
        if !self.see_through {
            return self.accel.closest_hit(ray);
        }
        self.accel
            .closest_hit_where(ray, |slot, t| self.stops(slot, &ray, t))
    }

    /// Whether any surface blocks `ray` (shadow rays), with the same see-through rules.
    #[inline]
    pub fn occluded(&self, ray: Ray) -> bool {
        if !self.see_through {
            return self.accel.occluded(ray);
        }
        self.accel
            .occluded_where(ray, |slot, t| self.stops(slot, &ray, t))
    }

    /// The texture coordinates (sets 0 and 1) at barycentric point `bary` of the triangle in
    /// `slot`; set 1 repeats set 0 where the mesh has none.
    #[inline]
    pub fn uv_at(&self, slot: u32, bary: Vec2) -> [Vec2; 2] {
        let w = 1.0 - bary.x - bary.y;
        let lerp = |c: &[Vec2; 3]| c[0] * w + c[1] * bary.x + c[2] * bary.y;
        let uv0 = lerp(&self.attributes[slot as usize].uvs);
        let uv1 = self
            .extras
            .get(slot as usize)
            .map_or(uv0, |e| lerp(&e.uvs1));
        [uv0, uv1]
    }

    /// Whether the triangle in `slot` stops `ray` where it meets it at distance `t`: a back
    /// face of a single-sided material does not (glTF's back-face culling), a masked material
    /// only where alpha reaches the cutoff, a blended one with probability alpha (a hash of the
    /// ray and the hit, so that the same ray always decides the same way).
    fn stops(&self, slot: u32, ray: &Ray, t: f32) -> bool {
        let m = &self.materials[self.attributes[slot as usize].material as usize];
        if !m.see_through() {
            return true;
        }
        if !m.double_sided && self.accel.geometric_normal(slot).dot(ray.direction) > 0.0 {
            return false;
        }
        let alpha = || {
            m.alpha_at(
                self.uv_at(slot, self.accel.barycentric(slot, ray)),
                &self.textures,
            )
        };
        match m.alpha_mode {
            AlphaMode::Opaque => true,
            AlphaMode::Mask { cutoff } => alpha() >= cutoff,
            AlphaMode::Blend => alpha() > coverage_hash(slot, ray, t),
        }
    }
}

/// A uniform number in [0, 1) that depends only on the ray and where it meets the triangle.
fn coverage_hash(slot: u32, ray: &Ray, t: f32) -> f32 {
    let mut h = 0x9e37_79b9_7f4a_7c15u64 ^ slot as u64;
    for v in [
        t,
        ray.origin.x,
        ray.origin.y,
        ray.origin.z,
        ray.direction.x,
        ray.direction.y,
    ] {
        h = (h ^ v.to_bits() as u64).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h ^= h >> 31;
    }
    (h >> 40) as f32 * (1.0 / (1u64 << 24) as f32)
}

/// Bytes one triangle costs once built: input triangle, attributes, BVH-order copy and the
/// BVH itself (measured on a 1M-triangle scene, rounded up).
pub const BYTES_PER_TRIANGLE: u64 = 400;

/// Refuses a scene of `total` triangles that would not fit the memory budget once built (the
/// loader also calls this before expanding a file's instances, with what they expand into).
pub fn check_triangle_budget(total: u64) -> Result<(), String> {
    let budget = crate::memory::budget();
    let need = total.saturating_mul(BYTES_PER_TRIANGLE);
    if need > budget {
        return Err(format!(
            "the scene would hold {total} triangles, about {} once built, more than the {} it \
             may use; use fewer or coarser objects (or set {})",
            crate::memory::gib(need),
            crate::memory::gib(budget),
            crate::memory::BUDGET_VARIABLE
        ));
    }
    Ok(())
}

/// Collects placed meshes, then builds the [`World`].
#[derive(Default)]
pub struct GeometryBuilder {
    triangles: Vec<Triangle>,
    attributes: Vec<TriangleAttributes>,
    /// Parallel to `triangles` once any mesh has extras (filled with defaults before).
    extras: Vec<TriangleExtras>,
    with_extras: bool,
    pub materials: Vec<Material>,
    pub textures: Vec<Texture>,
    objects: Vec<String>,
}

impl GeometryBuilder {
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
        check_triangle_budget(self.triangles.len() as u64 + mesh.indices.len() as u64)?;
        // Normals transform with the inverse transpose of the linear part, tangents with the
        // linear part; a mirroring transform flips the bitangent's handedness.
        let normal_from_object = world_from_object.matrix3.inverse().transpose();
        let handedness = world_from_object.matrix3.determinant().signum();
        let has_extras = !mesh.tangents.is_empty() || !mesh.uvs1.is_empty();
        if has_extras && !self.with_extras {
            self.with_extras = true;
            self.extras = vec![TriangleExtras::default(); self.triangles.len()];
        }
        let positions: Vec<Vec3A> = mesh
            .positions
            .iter()
            .map(|&p| world_from_object.transform_point3a(p.into()))
            .collect();
        for &p in &positions {
            crate::accel::check_coordinate(p)?;
        }
        self.triangles.reserve(mesh.indices.len());
        self.attributes.reserve(mesh.indices.len());
        for tri in &mesh.indices {
            // A mirroring transform reverses the winding (glTF 2.0 §3.7.2.1); swapping two
            // corners keeps (v1 − v0) × (v2 − v0) pointing out of the front face.
            let [a, mut b, mut c] = tri.map(|i| i as usize);
            if handedness < 0.0 {
                std::mem::swap(&mut b, &mut c);
            }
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
            if self.with_extras {
                let tangent = |i: usize| match mesh.tangents.get(i) {
                    Some(t) => {
                        let xyz = (world_from_object.matrix3 * Vec3A::from(t.truncate()))
                            .normalize_or_zero();
                        Vec3::from(xyz).extend(t.w.signum() * handedness)
                    }
                    None => Vec4::ZERO,
                };
                let uv1 = |i: usize| mesh.uvs1.get(i).copied().unwrap_or(Vec2::ZERO);
                self.extras.push(TriangleExtras {
                    tangents: [tangent(a), tangent(b), tangent(c)],
                    uvs1: [uv1(a), uv1(b), uv1(c)],
                });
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
    pub fn build(self) -> Geometry {
        let accel = Accel::build(&self.triangles);
        let attributes = accel
            .slot_to_input()
            .iter()
            .map(|&i| self.attributes[i as usize])
            .collect();
        let extras = match self.with_extras {
            false => Vec::new(),
            true => accel
                .slot_to_input()
                .iter()
                .map(|&i| self.extras[i as usize])
                .collect(),
        };
        Geometry {
            accel,
            attributes,
            extras,
            see_through: self.materials.iter().any(Material::see_through),
            materials: self.materials,
            textures: self.textures,
            objects: self.objects,
        }
    }
}

impl Geometry {
    /// Feeds everything the geometry holds (triangles, attributes, materials, textures,
    /// objects) into the world's digest (`world::digest`).
    pub fn digest(&self, d: &mut super::digest::Digest) {
        for t in self.accel.triangles() {
            for v in [t.v0, t.v1, t.v2] {
                d.f32s(&v.to_array());
            }
        }
        for a in &self.attributes {
            for n in a.normals {
                d.f32s(&n.to_array());
            }
            for uv in a.uvs {
                d.f32s(&uv.to_array());
            }
            d.bytes(&a.material.to_le_bytes());
            d.bytes(&a.object.to_le_bytes());
        }
        for e in &self.extras {
            d.debug(e);
        }
        d.debug(&self.materials);
        for t in &self.textures {
            t.digest(d);
        }
        d.debug(&self.objects);
    }
}
