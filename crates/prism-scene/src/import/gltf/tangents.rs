//! Tangents for a primitive that has a normal map but no `TANGENT`: the
//! glTF 2.0 specification asks for MikkTSpace's (3.7.2.1), from the
//! positions, normals and the normal map's texture coordinates. They come
//! from `bevy_mikktspace`, a safe Rust port of Mikkelsen's reference code
//! that gives the C library's bits.
//!
//! MikkTSpace gives each corner of each triangle its own tangent; where the
//! corners that share a vertex disagree (a seam, a mirrored half), the
//! vertex is split so each keeps its own.
//!
//! The uvs are Prism's, v up (the file's flipped), as Blender computes its
//! MikkTSpace: a layout that is not mirrored gets handedness +1, and the
//! bitangent `w·(n × t)` points up the image, which is where glTF's normal
//! maps (+Y up, OpenGL's convention) put their Y.

use crate::import::MeshData;
use bevy_mikktspace::{Geometry, TangentSpace, generate_tangents};
use prism::AttributeKind;
use std::collections::HashMap;

struct Corners<'a> {
    mesh: &'a MeshData,
    normals: &'a [[f32; 3]],
    uvs: &'a [[f32; 2]],
    /// Per corner (3 per triangle): tangent and handedness.
    out: Vec<[f32; 4]>,
}

impl Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.triangles.len()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.mesh.triangles[face][vert] as usize]
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.mesh.triangles[face][vert] as usize]
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.uvs[self.mesh.triangles[face][vert] as usize]
    }

    fn set_tangent(&mut self, tangent_space: Option<TangentSpace>, face: usize, vert: usize) {
        // A corner MikkTSpace gives nothing (a degenerate face alone) keeps
        // its default, +x with handedness +1.
        let ts = tangent_space.unwrap_or_default();
        let [x, y, z] = ts.tangent();
        let w = if ts.is_orientation_preserving() { 1.0 } else { -1.0 };
        self.out[3 * face + vert] = [x, y, z, w];
    }
}

/// Sets `mesh.tangents` to MikkTSpace's, splitting vertices whose corners
/// disagree; `false` (and the mesh unchanged) where it lacks the normals or
/// uvs they are made from.
pub(super) fn generate(mesh: &mut MeshData) -> bool {
    let (Some(normals), Some(uvs)) = (&mesh.normals, &mesh.uvs) else { return false };
    let mut corners = Corners { mesh, normals, uvs, out: vec![[1.0, 0.0, 0.0, 1.0]; 3 * mesh.triangles.len()] };
    if generate_tangents(&mut corners).is_err() {
        return false;
    }
    let corner_tangents = corners.out;
    // One vertex per (vertex, tangent bits); the first of each keeps its index.
    let n = mesh.positions.len();
    let mut tangents: Vec<Option<[f32; 4]>> = vec![None; n];
    let mut split: HashMap<(u32, [u32; 4]), u32> = HashMap::new();
    let mut copies: Vec<(u32, [f32; 4])> = Vec::new();
    for (c, t) in corner_tangents.iter().enumerate() {
        let (face, vert) = (c / 3, c % 3);
        let v = mesh.triangles[face][vert];
        let key = (v, t.map(f32::to_bits));
        let index = match tangents[v as usize] {
            None => {
                tangents[v as usize] = Some(*t);
                split.insert(key, v);
                v
            }
            Some(_) => *split.entry(key).or_insert_with(|| {
                copies.push((v, *t));
                (n + copies.len() - 1) as u32
            }),
        };
        mesh.triangles[face][vert] = index;
    }
    let mut all: Vec<[f32; 4]> = tangents.into_iter().map(|t| t.unwrap_or([1.0, 0.0, 0.0, 1.0])).collect();
    for &(v, t) in &copies {
        all.push(t);
        let v = v as usize;
        mesh.positions.push(mesh.positions[v]);
        if let Some(ns) = &mut mesh.normals {
            ns.push(ns[v]);
        }
        if let Some(uv) = &mut mesh.uvs {
            uv.push(uv[v]);
        }
        for a in mesh.attributes.iter_mut().filter(|a| a.kind == AttributeKind::Vertex) {
            let c = a.channels;
            a.values.extend_from_within(c * v..c * v + c);
        }
    }
    mesh.tangents = Some(all);
    true
}
