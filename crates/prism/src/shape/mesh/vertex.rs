//! A mesh's per-vertex tangents (the shading frame of a glTF normal map)
//! and the uvs of its triangles in leaf order (where a textured area light
//! reads its texture).

use super::TriangleMesh;
use crate::accel::PAD;
use crate::math::{Vec2, Vec3};

impl TriangleMesh {
    /// Whether the mesh has per-vertex tangents.
    pub fn has_tangents(&self) -> bool {
        self.vertex_tangents.is_some()
    }

    /// Every triangle's vertex uvs in the BVH's leaf order (as
    /// [`TriangleMesh::triangles`]); `None` without uvs.
    pub fn leaf_uvs(&self) -> Option<Vec<[Vec2; 3]>> {
        let (tris, uvs) = (self.leaf_tris.as_ref()?, self.uvs.as_ref()?);
        let prims = &self.bvh.prims;
        Some((0..prims.len()).filter(|&pos| prims[pos] != PAD).map(|pos| tris[pos].map(|i| uvs[i as usize])).collect())
    }

    /// The interpolated vertex tangent `t` of the triangle at leaf position
    /// `pos`, barycentrics `(u, v)`, and the bitangent `w·(n × t)` about the
    /// interpolated shading normal `n` (`w` of the triangle's first vertex).
    pub(super) fn vertex_tangent_frame(&self, pos: usize, b: Vec2) -> Option<(Vec3, Vec3)> {
        let (tris, tangents) = (self.leaf_tris.as_ref()?, self.vertex_tangents.as_ref()?);
        let [i0, i1, i2] = tris[pos].map(|i| i as usize);
        let (u, v) = (b.x, b.y);
        let w = 1.0 - u - v;
        let t = w * tangents[i0].truncate() + u * tangents[i1].truncate() + v * tangents[i2].truncate();
        let [p0, p1, p2] = self.leaf_vertices(pos);
        let face = (p1 - p0).cross(p2 - p0).normalize();
        let n = match &self.normals {
            Some(nn) => (w * nn[i0] + u * nn[i1] + v * nn[i2]).try_normalize().unwrap_or(face),
            None => face,
        };
        let t = Vec3::from(t);
        let handedness = if tangents[i0].w < 0.0 { -1.0 } else { 1.0 };
        (t.length_squared() > 0.0).then(|| (t, handedness * n.cross(t)))
    }
}
