//! Shapes, checked for degenerate geometry.

use super::polygon;
use super::positive;
use crate::description::{MeshDesc, ShapeDesc};
use crate::error::{At, ErrorKind, Problem, Res};
use prism::shape::{Cuboid, Cylinder, Disk, Plane, Quad, Sphere, Triangle};
use prism::{Shape, TriangleMesh, Vec3};

/// A primitive, or a triangle mesh the caller stores and references by id.
pub(super) enum Geometry {
    Shape(Shape),
    Mesh(Box<TriangleMesh>),
}

fn bad(msg: String, at: &At) -> Problem {
    Problem::new(ErrorKind::Geometry(msg), at.clone())
}

/// True when `a` and `b` span no area relative to their lengths.
fn parallel(a: Vec3, b: Vec3) -> bool {
    a.cross(b).length() <= 1e-6 * a.length() * b.length()
}

/// `at` is the object's table, for errors that belong to no single value.
pub(super) fn build(s: &ShapeDesc, ctx: &str, at: &At) -> Res<Geometry> {
    Ok(Geometry::Shape(match s {
        ShapeDesc::Sphere { center, radius } => {
            Shape::Sphere(Sphere { center: center.v, radius: positive(radius, "radius", ctx)? })
        }
        ShapeDesc::Disk { radius, inner_radius } => {
            let r = positive(radius, "radius", ctx)?;
            if !(inner_radius.v >= 0.0 && inner_radius.v < r) {
                return Err(bad(
                    format!(
                        "`inner_radius` of {ctx} must be at least 0 and below `radius` ({r}), found {}",
                        inner_radius.v
                    ),
                    &inner_radius.at,
                ));
            }
            Shape::Disk(Disk { radius: r, inner_radius: inner_radius.v })
        }
        ShapeDesc::Cylinder { radius, z_min, z_max } => {
            let r = positive(radius, "radius", ctx)?;
            if !(z_min.v.is_finite() && z_max.v.is_finite() && z_min.v < z_max.v) {
                return Err(bad(
                    format!("`z_max` of {ctx} must exceed `z_min`, but {} >= {}", z_min.v, z_max.v),
                    &z_max.at,
                ));
            }
            Shape::Cylinder(Cylinder { radius: r, z_min: z_min.v, z_max: z_max.v })
        }
        ShapeDesc::Plane { point, normal } => Shape::Plane(Plane {
            point: point.v,
            normal: normal
                .v
                .try_normalize()
                .ok_or_else(|| bad(format!("the `normal` of {ctx} is zero"), &normal.at))?,
        }),
        ShapeDesc::Quad { origin, edge_u, edge_v } => {
            for (key, e) in [("edge_u", edge_u), ("edge_v", edge_v)] {
                if e.v == Vec3::ZERO {
                    return Err(bad(format!("`{key}` of {ctx} has zero length"), &e.at));
                }
            }
            if parallel(edge_u.v, edge_v.v) {
                return Err(bad(
                    format!("`edge_u` and `edge_v` of {ctx} are parallel: the quad has no area"),
                    &edge_v.at,
                ));
            }
            Shape::Quad(Quad { origin: origin.v, edge_u: edge_u.v, edge_v: edge_v.v })
        }
        ShapeDesc::Box { min, max } => {
            if let Some(axis) = (0..3).find(|&a| !(min.v[a] < max.v[a])) {
                let name = ["x", "y", "z"][axis];
                return Err(bad(
                    format!(
                        "`max` of {ctx} must exceed `min` on every axis, but on {name} {} >= {}",
                        min.v[axis], max.v[axis]
                    ),
                    &max.at,
                )
                .hint("a box spans `min` to `max`: swap them or give the box thickness"));
            }
            Shape::Cuboid(Cuboid { min: min.v, max: max.v })
        }
        ShapeDesc::Triangle { vertices } => {
            let [a, b, c] = vertices.v.as_slice() else {
                return Err(bad(
                    format!("a triangle has exactly 3 vertices, but {ctx} has {}", vertices.v.len()),
                    &vertices.at,
                )
                .hint("use `type = \"polygon\"` for more"));
            };
            let (e1, e2) = (b.v - a.v, c.v - a.v);
            if e1 == Vec3::ZERO || e2 == Vec3::ZERO || parallel(e1, e2) {
                return Err(bad(
                    format!("the vertices of {ctx} are collinear: the triangle has no area"),
                    &vertices.at,
                ));
            }
            Shape::Triangle(Triangle { p: [a.v, b.v, c.v] })
        }
        ShapeDesc::Polygon { vertices } => {
            let pts: Vec<Vec3> = vertices.v.iter().map(|p| p.v).collect();
            let tris = polygon::fan(&pts).map_err(|e| {
                let place = e.vertex.map_or(&vertices.at, |i| &vertices.v[i].at);
                bad(format!("{ctx}: {}", e.message), place)
                    .hint("a polygon must be planar and convex, its vertices listed in order")
            })?;
            return mesh_of(pts, None, None, tris, ctx, at);
        }
        ShapeDesc::Mesh(m) => return mesh(m, ctx, at),
        ShapeDesc::MeshFile(f) => {
            // Built by `mesh_files`; reaching here is a bug in the build step.
            return Err(bad(format!("{ctx}: mesh file `{}` reached the inline geometry step", f.file.v), &f.file.at));
        }
    }))
}

fn mesh(m: &MeshDesc, ctx: &str, at: &At) -> Res<Geometry> {
    let n = m.positions.v.len();
    if m.indices.v.is_empty() {
        return Err(bad(format!("`indices` of {ctx} is empty: a mesh needs at least one triangle"), &m.indices.at));
    }
    let mut tris = Vec::with_capacity(m.indices.v.len());
    for (j, tri) in m.indices.v.iter().enumerate() {
        let mut t = [0u32; 3];
        for (k, &i) in tri.iter().enumerate() {
            if i < 0 || i >= n as i64 {
                return Err(bad(
                    format!("index {i} in `indices` of {ctx} is out of range: the mesh has {n} positions"),
                    &m.index_at.at(3 * j + k),
                )
                .hint(match n {
                    0 => "add `positions`".to_owned(),
                    _ => format!("indices count from 0, so they run from 0 to {}", n - 1),
                }));
            }
            t[k] = i as u32;
        }
        tris.push(t);
    }
    let count = |key: &str, got: usize, at: &At| -> Res<()> {
        if got == n {
            return Ok(());
        }
        Err(bad(format!("`{key}` of {ctx} has {got} entries, but there are {n} positions"), at)
            .hint("give one per position, in the same order"))
    };
    if let Some(ns) = &m.normals {
        count("normals", ns.v.len(), &ns.at)?;
    }
    if let Some(uv) = &m.uvs {
        count("uvs", uv.v.len(), &uv.at)?;
    }
    mesh_of(
        m.positions.v.clone(),
        m.normals.as_ref().filter(|_| m.smooth.v).map(|v| v.v.clone()),
        m.uvs.as_ref().map(|u| u.v.clone()),
        tris,
        ctx,
        at,
    )
}

fn mesh_of(
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    uvs: Option<Vec<prism::Vec2>>,
    tris: Vec<[u32; 3]>,
    ctx: &str,
    at: &At,
) -> Res<Geometry> {
    TriangleMesh::new(positions, normals, uvs, tris)
        .map(|m| Geometry::Mesh(Box::new(m)))
        .map_err(|e| bad(format!("{ctx}: {e}"), at))
}
