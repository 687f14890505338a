//! Indexed triangle mesh with optional vertex normals, uvs and attributes, behind its own BVH.

use super::attribute::{AttributeError, AttributeKind, MeshAttribute};
use super::mesh_leaf::LeafTest;
#[cfg(target_arch = "x86_64")]
use super::mesh_leaf::Wide;
#[cfg(test)]
use super::mesh_leaf::packets;
use super::triangle::{Triangle4, WatertightRay4};
use super::{LocalHit, RawHit, WatertightRay};

mod vertex;
use crate::accel::{Bvh, NodeRay, PAD, SimdRay};
use crate::math::{Bounds3, Ray, Vec2, Vec3, Vec4};

/// Index of a mesh in [`crate::Scene::meshes`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct MeshId(pub u32);

/// A triangle mesh in object space.
///
/// Storage follows the BVH: each triangle's three vertices are copied, in
/// leaf order, into packets of four triangles in SoA form, so the traversal
/// reaches a leaf's triangles with no index indirection and tests four at
/// once. A leaf that starts or ends inside a packet masks the other lanes. Vertex indices
/// are kept (in leaf order) only where normals or uvs need them.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleMesh {
    /// Vertices of triangle `pos` of the leaf order: lane `pos % 4` of packet
    /// `pos / 4` (the last packet padded with degenerate triangles).
    verts: Vec<Triangle4>,
    /// Vertex indices in leaf order, when normals or uvs exist.
    leaf_tris: Option<Vec<[u32; 3]>>,
    normals: Option<Vec<Vec3>>,
    uvs: Option<Vec<Vec2>>,
    /// Per-vertex tangents, `w` the bitangent's handedness (glTF's
    /// `TANGENT`): the shading frame's first axis where a material needs one.
    vertex_tangents: Option<Vec<Vec4>>,
    vertex_count: usize,
    bvh: Bvh,
    /// Per-vertex and per-face values textures may read.
    attributes: Vec<MeshAttribute>,
    /// Vertex indices in the order the mesh was built from, when a vertex
    /// attribute needs them.
    corners: Option<Vec<[u32; 3]>>,
}

/// Why a mesh was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MeshError {
    /// A triangle names a vertex that does not exist.
    #[error("triangle {triangle} uses vertex {index}, but there are only {count} vertices")]
    IndexOutOfRange {
        /// Triangle number.
        triangle: usize,
        /// The bad index.
        index: u32,
        /// Number of vertices.
        count: usize,
    },
    /// Per-vertex attribute count differs from the vertex count.
    #[error("{what} has {got} entries, expected one per vertex ({expected})")]
    AttributeCount {
        /// Attribute name.
        what: &'static str,
        /// Entries given.
        got: usize,
        /// Vertices.
        expected: usize,
    },
    /// A NaN or infinite coordinate.
    #[error("vertex {0} has a NaN or infinite coordinate")]
    NotFinite(usize),
    /// No triangles.
    #[error("the mesh has no triangles")]
    Empty,
    /// A per-vertex or per-face attribute that does not fit the mesh.
    #[error(transparent)]
    Attribute(#[from] AttributeError),
}

impl TriangleMesh {
    /// Checks the data and builds the BVH.
    pub fn new(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        indices: Vec<[u32; 3]>,
    ) -> Result<Self, MeshError> {
        Self::with_attributes(positions, normals, uvs, indices, Vec::new())
    }

    /// [`TriangleMesh::new`] with per-vertex and per-face attributes (face
    /// attributes in the order of `indices`), each checked against the mesh.
    pub fn with_attributes(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        indices: Vec<[u32; 3]>,
        attributes: Vec<MeshAttribute>,
    ) -> Result<Self, MeshError> {
        Self::with_tangents(positions, normals, uvs, indices, attributes, None)
    }

    /// [`TriangleMesh::with_attributes`] with per-vertex tangents, `w` the
    /// bitangent's handedness ±1, one per vertex (glTF's `TANGENT`).
    pub fn with_tangents(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        indices: Vec<[u32; 3]>,
        attributes: Vec<MeshAttribute>,
        vertex_tangents: Option<Vec<Vec4>>,
    ) -> Result<Self, MeshError> {
        if let Some(t) = &vertex_tangents
            && t.len() != positions.len()
        {
            return Err(MeshError::AttributeCount { what: "tangents", got: t.len(), expected: positions.len() });
        }
        for (i, a) in attributes.iter().enumerate() {
            a.check(positions.len(), indices.len())?;
            if attributes[..i].iter().any(|b| b.name == a.name) {
                return Err(AttributeError::Duplicate(a.name.clone()).into());
            }
        }
        if indices.is_empty() {
            return Err(MeshError::Empty);
        }
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NotFinite(i));
        }
        for (tri, idx) in indices.iter().enumerate() {
            if let Some(&index) = idx.iter().find(|&&i| i as usize >= positions.len()) {
                return Err(MeshError::IndexOutOfRange { triangle: tri, index, count: positions.len() });
            }
        }
        if let Some(n) = &normals
            && n.len() != positions.len()
        {
            return Err(MeshError::AttributeCount { what: "normals", got: n.len(), expected: positions.len() });
        }
        if let Some(uv) = &uvs
            && uv.len() != positions.len()
        {
            return Err(MeshError::AttributeCount { what: "uvs", got: uv.len(), expected: positions.len() });
        }
        let normals: Option<Vec<Vec3>> =
            normals.map(|ns| ns.into_iter().map(|n| n.try_normalize().unwrap_or(Vec3::ZERO)).collect());
        let corners = |t: &[u32; 3]| t.map(|k| positions[k as usize]);
        let bounds: Vec<Bounds3> = indices
            .iter()
            .map(|t| {
                let [a, b, c] = corners(t);
                Bounds3::new(a, b).grow(c)
            })
            .collect();
        // Leaves start at packet boundaries, so a leaf of up to four
        // triangles is one packet test.
        let bvh = Bvh::build_blocks(&bounds, 4);
        let verts = bvh
            .prims
            .chunks(4)
            .map(|ps| {
                let mut packet = Triangle4::ZERO;
                for (l, &p) in ps.iter().enumerate().filter(|(_, p)| **p != PAD) {
                    packet.set(l, corners(&indices[p as usize]));
                }
                packet
            })
            .collect();
        let leaf_tris = (normals.is_some() || uvs.is_some() || vertex_tangents.is_some())
            .then(|| bvh.prims.iter().map(|&p| if p == PAD { [0; 3] } else { indices[p as usize] }).collect());
        let corners = attributes.iter().any(|a| a.kind == AttributeKind::Vertex).then_some(indices);
        let vertex_count = positions.len();
        Ok(Self { verts, leaf_tris, normals, uvs, vertex_tangents, vertex_count, bvh, attributes, corners })
    }

    /// Whether the mesh has vertex normals (it shades smooth).
    pub fn has_normals(&self) -> bool {
        self.normals.is_some()
    }

    /// The attributes textures may read.
    pub fn attributes(&self) -> &[MeshAttribute] {
        &self.attributes
    }

    /// The attribute called `name`, if the mesh has it.
    pub fn attribute(&self, name: &str) -> Option<&MeshAttribute> {
        self.attributes.iter().find(|a| a.name == name)
    }

    /// Attribute `name` on triangle `tri` (of the order the mesh was built
    /// from, a hit's `prim`) at barycentrics `b`; `None` where the mesh has
    /// no such attribute.
    #[inline]
    pub fn eval_attribute(&self, name: &str, tri: u32, b: Vec2) -> Option<crate::math::Color> {
        let a = self.attribute(name)?;
        let corners = match &self.corners {
            Some(c) => c[tri as usize],
            None => [0; 3],
        };
        Some(a.eval(tri as usize, corners, b))
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.bvh.stats().prims
    }

    /// Number of vertices the mesh was built from.
    pub fn vertex_count(&self) -> usize {
        self.vertex_count
    }

    /// The BVH over the triangles.
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// Object-space bounds.
    pub fn bounds(&self) -> Bounds3 {
        self.bvh.bounds()
    }

    /// Closest hit's distance, triangle (its index in the order the mesh was
    /// built from) and barycentrics.
    pub fn hit(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        self.hit_leaf(ray, t_max).map(|h| RawHit { prim: self.bvh.prims[h.prim as usize], ..h })
    }

    /// [`TriangleMesh::hit`] with `prim` the triangle's position in leaf order,
    /// which [`TriangleMesh::surface`] takes. Kept out of line so the analytic
    /// shapes' tests, inlined into the scene loop, stay small.
    #[inline(never)]
    pub fn hit_leaf(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        #[cfg(target_arch = "x86_64")]
        if crate::accel::avx2_ray(ray) {
            // SAFETY: the CPU has AVX2 and FMA.
            #[allow(unsafe_code)]
            return unsafe { self.hit_leaf_avx2(ray, t_max) };
        }
        self.hit_with::<SimdRay, WatertightRay4>(ray, t_max)
    }

    /// [`TriangleMesh::hit_leaf`] compiled for AVX2 and FMA, with its node and leaf tests.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn hit_leaf_avx2(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        self.hit_with::<crate::accel::Avx2Ray, Wide>(ray, t_max)
    }

    #[inline(always)]
    fn hit_with<R: NodeRay, T: LeafTest>(&self, ray: &Ray, t_max: f32) -> Option<RawHit> {
        let w = WatertightRay::new(ray);
        // One traversal loop per axis permutation of the triangle test.
        match w.axis() {
            0 => self.hit_k::<R, T, 0>(&w, ray, t_max),
            1 => self.hit_k::<R, T, 1>(&w, ray, t_max),
            _ => self.hit_k::<R, T, 2>(&w, ray, t_max),
        }
    }

    #[inline(always)]
    fn hit_k<R: NodeRay, T: LeafTest, const K: usize>(
        &self,
        w: &WatertightRay,
        ray: &Ray,
        t_max: f32,
    ) -> Option<RawHit> {
        let test = T::new::<K>(w);
        let mut best: Option<RawHit> = None;
        self.bvh.traverse_leaves_with::<R>(ray, t_max, |first, count, tm| {
            let t = test.closest::<K>(&self.verts, first, count, tm, &mut best);
            if t.is_some()
                && let Some(h) = &best
            {
                // `hit` maps the position to the triangle's index once the
                // traversal is over: fetch that entry meanwhile. (`hit_leaf`'s
                // callers do not read it; for them it is one wasted prefetch
                // per closer hit, cheaper than a second copy of this loop.)
                crate::accel::prefetch_bytes(self.bvh.prims.as_ptr().wrapping_add(h.prim as usize), 1);
            }
            t
        });
        best
    }

    #[inline(always)]
    fn leaf_vertices(&self, pos: usize) -> [Vec3; 3] {
        self.verts[pos / 4].get(pos % 4)
    }

    /// Every triangle's vertices in the mesh's own triangle order, when the
    /// mesh shades flat: it has no vertex normals, or each triangle's are its
    /// face normal (to 1e-5). `None` otherwise. A builder may then render it
    /// as simpler shapes (two triangles that are a parallelogram as a quad).
    pub fn flat_triangles(&self) -> Option<Vec<[Vec3; 3]>> {
        let prims = &self.bvh.prims;
        let mut out = vec![[Vec3::ZERO; 3]; self.triangle_count()];
        for pos in (0..prims.len()).filter(|&pos| prims[pos] != PAD) {
            let v = self.leaf_vertices(pos);
            if let (Some(tris), Some(nn)) = (&self.leaf_tris, &self.normals) {
                let n = (v[1] - v[0]).cross(v[2] - v[0]).try_normalize()?;
                if tris[pos].iter().any(|&i| (nn[i as usize] - n).length() > 1e-5) {
                    return None;
                }
            }
            *out.get_mut(prims[pos] as usize)? = v;
        }
        Some(out)
    }

    /// Every triangle's position in the BVH's leaf order (what
    /// [`TriangleMesh::surface`] takes as `prim`) and its vertices (object space).
    pub fn leaf_triangles(&self) -> impl Iterator<Item = (u32, [Vec3; 3])> + '_ {
        let prims = &self.bvh.prims;
        (0..prims.len()).filter(|&pos| prims[pos] != PAD).map(|pos| (pos as u32, self.leaf_vertices(pos)))
    }

    /// Every triangle's vertices (object space), in the BVH's leaf order.
    pub fn triangles(&self) -> impl Iterator<Item = [Vec3; 3]> + '_ {
        let prims = &self.bvh.prims;
        (0..prims.len()).filter(|&pos| prims[pos] != PAD).map(|pos| self.leaf_vertices(pos))
    }

    /// Closest hit, with `prim` in the order the mesh was built from.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<LocalHit> {
        self.hit_leaf(ray, t_max).map(|h| self.surface(&h))
    }

    /// The surface at a hit from [`TriangleMesh::hit_leaf`].
    pub fn surface(&self, hit: &RawHit) -> LocalHit {
        let (pos, t, u, v) = (hit.prim as usize, hit.t, hit.b.x, hit.b.y);
        let [p0, p1, p2] = self.leaf_vertices(pos);
        let w = 1.0 - u - v;
        let n = (p1 - p0).cross(p2 - p0).normalize();
        let (mut ns, mut uv) = (n, Vec2::new(u, v));
        if let Some(tris) = &self.leaf_tris {
            let [i0, i1, i2] = tris[pos].map(|i| i as usize);
            if let Some(nn) = &self.normals {
                ns = (w * nn[i0] + u * nn[i1] + v * nn[i2]).try_normalize().unwrap_or(n);
            }
            if let Some(t) = &self.uvs {
                uv = w * t[i0] + u * t[i1] + v * t[i2];
            }
        }
        LocalHit { t, p: w * p0 + u * p1 + v * p2, n, ns, uv, prim: self.bvh.prims[pos] }
    }

    /// `dp/du` and `dp/dv` of the triangle of `hit` (object space) from its
    /// vertices' uvs, as Mitsuba's mesh computes them; `None` where the mesh
    /// has no uvs or the triangle's are degenerate (Mitsuba then takes a
    /// basis around the face normal). A mesh with per-vertex tangents gives
    /// instead the interpolated tangent `t` and the bitangent `w·(n × t)`
    /// about the interpolated shading normal `n` (glTF's frame; `w` of the
    /// triangle's first vertex).
    pub fn tangents(&self, hit: &RawHit) -> Option<(Vec3, Vec3)> {
        let pos = hit.prim as usize;
        if self.vertex_tangents.is_some() {
            return self.vertex_tangent_frame(pos, hit.b);
        }
        self.uv_derivatives(hit, 0)
    }

    /// `dp/du` and `dp/dv` of the triangle of `hit` (object space) by uv set
    /// `set`: 0 the mesh's uvs, 1 its [`crate::texture::UV1`] attribute;
    /// `None` where the mesh lacks the set or the triangle's uvs are
    /// degenerate. What a texture's footprint in uv is measured by.
    pub fn uv_derivatives(&self, hit: &RawHit, set: usize) -> Option<(Vec3, Vec3)> {
        let pos = hit.prim as usize;
        let uv: [Vec2; 3] = if set == 0 {
            let (tris, uvs) = (self.leaf_tris.as_ref()?, self.uvs.as_ref()?);
            tris[pos].map(|i| uvs[i as usize])
        } else {
            let a = self.uv1_attribute()?;
            let corners = self.corners.as_ref()?[self.bvh.prims[pos] as usize];
            corners.map(|i| a.vec2(i as usize))
        };
        let [p0, p1, p2] = self.leaf_vertices(pos);
        let (duv0, duv1) = (uv[1] - uv[0], uv[2] - uv[0]);
        let det = duv0.x * duv1.y - duv0.y * duv1.x;
        if det == 0.0 || !det.is_finite() {
            return None;
        }
        let inv = 1.0 / det;
        let (dp0, dp1) = (p1 - p0, p2 - p0);
        Some(((duv1.y * dp0 - duv0.y * dp1) * inv, (duv0.x * dp1 - duv1.x * dp0) * inv))
    }

    /// The per-vertex [`crate::texture::UV1`] attribute.
    fn uv1_attribute(&self) -> Option<&MeshAttribute> {
        self.attribute(crate::texture::UV1).filter(|a| a.kind == AttributeKind::Vertex)
    }

    /// The second uv set ([`crate::texture::UV1`]) at barycentrics `b` of
    /// triangle `tri` (of the order the mesh was built from), if the mesh has it.
    pub fn uv1(&self, tri: u32, b: Vec2) -> Option<Vec2> {
        let a = self.uv1_attribute()?;
        let [c0, c1, c2] = self.corners.as_ref()?[tri as usize].map(|i| a.vec2(i as usize));
        Some((1.0 - b.x - b.y) * c0 + b.x * c1 + b.y * c2)
    }

    /// True when some triangle is hit in `(0, t_max)`.
    #[inline(never)]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        #[cfg(target_arch = "x86_64")]
        if crate::accel::avx2_ray(ray) {
            // SAFETY: the CPU has AVX2 and FMA.
            #[allow(unsafe_code)]
            return unsafe { self.occluded_avx2(ray, t_max) };
        }
        self.occluded_with::<SimdRay, WatertightRay4>(ray, t_max)
    }

    /// [`TriangleMesh::occluded`] compiled for AVX2 and FMA, with its node and leaf tests.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn occluded_avx2(&self, ray: &Ray, t_max: f32) -> bool {
        self.occluded_with::<crate::accel::Avx2Ray, Wide>(ray, t_max)
    }

    #[inline(always)]
    fn occluded_with<R: NodeRay, T: LeafTest>(&self, ray: &Ray, t_max: f32) -> bool {
        let w = WatertightRay::new(ray);
        match w.axis() {
            0 => self.occluded_k::<R, T, 0>(&w, ray, t_max),
            1 => self.occluded_k::<R, T, 1>(&w, ray, t_max),
            _ => self.occluded_k::<R, T, 2>(&w, ray, t_max),
        }
    }

    #[inline(always)]
    fn occluded_k<R: NodeRay, T: LeafTest, const K: usize>(&self, w: &WatertightRay, ray: &Ray, t_max: f32) -> bool {
        let test = T::new::<K>(w);
        self.bvh.any_leaf_with::<R>(ray, t_max, |first, count| test.any::<K>(&self.verts, first, count, t_max))
    }

    /// Bytes held: leaf-ordered vertices, indices and attributes where kept,
    /// BVH nodes and primitive order.
    pub fn memory_bytes(&self) -> usize {
        self.verts.len() * std::mem::size_of::<Triangle4>()
            + self.leaf_tris.as_ref().map_or(0, |t| t.len() * 12)
            + self.normals.as_ref().map_or(0, |n| n.len() * std::mem::size_of::<Vec3>())
            + self.uvs.as_ref().map_or(0, |u| u.len() * std::mem::size_of::<Vec2>())
            + self.attributes.iter().map(|a| a.values.len() * 4).sum::<usize>()
            + self.corners.as_ref().map_or(0, |c| c.len() * 12)
            + self.vertex_tangents.as_ref().map_or(0, |t| t.len() * std::mem::size_of::<Vec4>())
            + self.bvh.stats().bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> TriangleMesh {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        TriangleMesh::new(p, None, None, vec![[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]).unwrap()
    }

    #[test]
    fn closest_of_two_faces() {
        let m = tetra();
        let h = m.intersect(&Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z), f32::INFINITY).unwrap();
        assert_eq!(h.t, 1.0);
        assert_eq!(h.prim, 0);
        assert!(m.occluded(&Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z), 2.0));
        assert!(!m.occluded(&Ray::new(Vec3::new(0.2, 0.2, -1.0), Vec3::Z), 0.5));
    }

    /// Random triangles in clumps (leaves of every size), some sharing
    /// vertices on a grid so rays meet edges exactly.
    fn clumps(n: usize, seed: u64) -> TriangleMesh {
        let mut rng = crate::testing::Lcg(seed);
        let mut f = move || rng.signed();
        let mut p = Vec::new();
        for i in 0..n {
            let c = Vec3::new(f(), f(), f()) * 2.0;
            for _ in 0..3 {
                let q = c + Vec3::new(f(), f(), f()) * 0.4;
                p.push(if i % 3 == 0 { (q * 4.0).round() / 4.0 } else { q });
            }
        }
        let idx = (0..n as u32).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
        TriangleMesh::new(p, None, None, idx).unwrap()
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx2_tests_give_the_portable_bits() {
        if !crate::accel::avx2() {
            eprintln!("this CPU has no AVX2: nothing to compare");
            return;
        }
        let m = clumps(5000, 9);
        let mut rng = crate::testing::Lcg(17u64);
        let mut f = move || rng.signed();
        let (mut hits, mut blocked) = (0, 0);
        for i in 0..20_000 {
            let o = Vec3::new(f(), f(), f()) * 4.0;
            // Some rays aimed at vertices, which lie on the grid for a third
            // of the triangles.
            let target = if i % 2 == 0 { (Vec3::new(f(), f(), f()) * 8.0).round() / 4.0 } else { Vec3::ZERO };
            let ray = Ray::new(o, (target - o + Vec3::new(f(), f(), f()) * (i % 3) as f32).normalize());
            let t_max = if i % 4 == 0 { 3.0 } else { f32::INFINITY };
            let portable = m.hit_with::<SimdRay, WatertightRay4>(&ray, t_max);
            let wide = m.hit_with::<crate::accel::Avx2Ray, Wide>(&ray, t_max);
            let bits = |h: Option<RawHit>| h.map(|h| (h.t.to_bits(), h.prim, h.b.x.to_bits(), h.b.y.to_bits()));
            assert_eq!(bits(portable), bits(wide), "ray {i}");
            let occ = m.occluded_with::<SimdRay, WatertightRay4>(&ray, t_max);
            assert_eq!(occ, m.occluded_with::<crate::accel::Avx2Ray, Wide>(&ray, t_max), "ray {i}");
            hits += portable.is_some() as usize;
            blocked += occ as usize;
        }
        assert!(hits > 2000 && blocked == hits, "{hits} hits, {blocked} occluded");
    }

    #[test]
    fn packets_cover_each_position_of_a_leaf_once() {
        for pairs in [false, true] {
            for first in 0..13 {
                for count in 1..14 {
                    let mut seen = Vec::new();
                    for (q, hi, active) in packets(first, count, pairs) {
                        assert!(hi == q || hi == q + 1, "{first} {count}: upper packet {hi} for {q}");
                        let pair = hi != q;
                        assert!(pairs || !pair, "{first} {count}: a pair without pairs");
                        let width = if pair { 8 } else { 4 };
                        assert!(active != 0 && active < 1 << width, "{first} {count}: {active:b}");
                        seen.extend((0..width).filter(|l| active & (1 << l) != 0).map(|l| 4 * q + l));
                    }
                    assert_eq!(seen, (first..first + count).collect::<Vec<_>>());
                }
            }
        }
    }

    #[test]
    fn bad_meshes_are_refused() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        assert!(matches!(
            TriangleMesh::new(p.clone(), None, None, vec![[0, 1, 3]]),
            Err(MeshError::IndexOutOfRange { index: 3, .. })
        ));
        assert_eq!(TriangleMesh::new(p.clone(), None, None, vec![]), Err(MeshError::Empty));
        assert!(matches!(
            TriangleMesh::new(p.clone(), Some(vec![Vec3::Z]), None, vec![[0, 1, 2]]),
            Err(MeshError::AttributeCount { .. })
        ));
        let mut bad = p;
        bad[1].x = f32::NAN;
        assert_eq!(TriangleMesh::new(bad, None, None, vec![[0, 1, 2]]), Err(MeshError::NotFinite(1)));
    }

    #[test]
    fn vertex_normals_interpolate() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        let n = vec![Vec3::new(-1.0, 0.0, 1.0), Vec3::new(1.0, 0.0, 1.0), Vec3::Z];
        let m = TriangleMesh::new(p, Some(n), None, vec![[0, 1, 2]]).unwrap();
        let h = m.intersect(&Ray::new(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z), f32::INFINITY).unwrap();
        assert!((h.ns - Vec3::Z).length() < 1e-6, "{}", h.ns);
    }
}
