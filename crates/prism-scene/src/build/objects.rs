//! Objects: material references, transforms and shapes.

use super::geometry::{self, Geometry};
use super::materials::Looks;
use super::mesh_files::MeshFiles;
use super::undefined;
use crate::description::{ObjectDesc, ShapeDesc, TransformOp, Val};
use crate::error::{At, ErrorKind, Problem, Res};
use crate::source::SourceMap;
use crate::summary::MeshFileSummary;
use prism::math::{Mat4, TransformError};
use prism::{MeshId, Object, Shape, Transform, TriangleMesh, Vec3};

/// The objects of a scene with the meshes they place.
pub(super) struct Built {
    pub objects: Vec<Object>,
    pub meshes: Vec<TriangleMesh>,
    pub mesh_files: Vec<MeshFileSummary>,
    pub warnings: Vec<String>,
    /// What the mesh importers repaired, with the object that read the file.
    pub repairs: Vec<(crate::import::ImportError, At)>,
    /// The files the mesh files read.
    pub files: Vec<crate::FileDigest>,
    /// The lights mesh files place (glTF `KHR_lights_punctual`), once per
    /// placement of the file.
    pub lights: Vec<prism::Light>,
    /// Where each object came from, in the order of `objects`.
    pub origins: Vec<Origin>,
    /// What each of `lights` came from.
    pub light_origins: Vec<LightOrigin>,
}

/// What a built object is of its description's object: what an edit of
/// that object's transform (`params.rs`) places again as the build did.
#[derive(Clone, Debug)]
pub(crate) struct Origin {
    /// The description's object, by index.
    pub object: usize,
    /// Its placement (an element of `instances`, else 0).
    pub placement: usize,
    /// A mesh file's part's own transform, applied first.
    pub part: Option<Transform>,
    /// A mirroring transform turns the mesh over (a Mitsuba mesh without
    /// normals, `world_winding`).
    pub winding: bool,
}

/// A light a mesh file placed with one placement of an object.
#[derive(Clone, Debug)]
pub(crate) struct LightOrigin {
    pub object: usize,
    pub placement: usize,
    pub light: crate::import::ImportedLight,
}

/// Where an object is placed: its own transform, then each of its
/// `instances` after it (or only its own); each must be invertible.
pub(crate) fn placements(o: &ObjectDesc, own: &Transform, ctx: &str) -> Res<Vec<Transform>> {
    invertible(own, ctx, &o.at)?;
    let Some(list) = &o.instances else { return Ok(vec![*own]) };
    if list.v.is_empty() {
        return Err(Problem::new(
            ErrorKind::Geometry(format!("`instances` of {ctx} is empty: the object would not be placed")),
            list.at.clone(),
        )
        .hint("give one transform list per placement, or remove `instances` to place it once"));
    }
    let mut v = Vec::with_capacity(list.v.len());
    for (i, ops) in list.v.iter().enumerate() {
        let t = own.then(transform(&ops.v, ctx)?);
        invertible(&t, &format!("instance {} of {ctx}", i + 1), &ops.at)?;
        v.push(t);
    }
    Ok(v)
}

/// Whether an object of `o` is flipped: its own `flip_normals`, turned over
/// again where a mirroring own transform turns a mesh of `winding` over.
pub(crate) fn flipped(o: &ObjectDesc, own: &Transform, winding: bool) -> bool {
    o.flip_normals ^ (winding && own.m.determinant() < 0.0)
}

/// Builds every object; mesh files are read relative to the file that names them, and their
/// materials and textures are added to `looks`.
pub(super) fn build(
    objects: &[ObjectDesc],
    looks: &mut Looks,
    sources: &SourceMap,
    preloaded: Option<super::Preloaded>,
) -> Res<Built> {
    let mut out = Vec::with_capacity(objects.len());
    let mut meshes = Vec::new();
    let wanted: Vec<String> = looks.textures.iter().filter_map(|t| t.attribute().map(str::to_owned)).collect();
    let mut files = MeshFiles::new(sources, objects, wanted, preloaded);
    let mut lights = Vec::new();
    let (mut origins, mut light_origins) = (Vec::new(), Vec::new());
    for (index, o) in objects.iter().enumerate() {
        let ctx = format!("object `{}`", o.name);
        let material = match &o.material {
            None => None,
            Some(name) => match looks.material_ids.get(&name.v) {
                Some(&id) => Some(id),
                None => {
                    let mut names: Vec<(&str, u32)> =
                        looks.material_ids.iter().map(|(n, id)| (n.as_str(), id.0)).collect();
                    names.sort_unstable_by_key(|&(_, id)| id);
                    let names = names.into_iter().map(|(n, _)| n);
                    return Err(undefined("material", name, &ctx, names));
                }
            },
        };
        let own = transform(&o.transform, &ctx)?;
        let placements = placements(o, &own, &ctx)?;
        let numbered = |k: usize| if placements.len() > 1 { format!("{} #{k}", o.name) } else { o.name.clone() };
        if let ShapeDesc::MeshFile(f) = &o.shape {
            let (entry, parts) = files.load(f, material, looks, &mut meshes)?;
            for (k, p) in placements.iter().enumerate() {
                // A file's lights come with the whole file, not with one `part` of it.
                if f.part.is_none() {
                    for (light, placed) in files.lights(entry, p) {
                        lights.push(placed);
                        light_origins.push(LightOrigin { object: index, placement: k, light });
                    }
                }
                for part in &parts {
                    let transform = part.transform.then(*p);
                    let name = if parts.len() > 1 { format!("{}/{}", numbered(k), part.name) } else { numbered(k) };
                    let mesh = &meshes[part.mesh.0 as usize];
                    files.placed(entry, transform.bounds(&mesh.bounds()));
                    // The object's own transform, not its instances': Mitsuba's
                    // instances transform the normals their shapes give.
                    let winding = f.world_winding && !mesh.has_normals();
                    let flip_normals = flipped(o, &own, winding);
                    let (shape, material) = (Shape::Mesh(part.mesh), part.material);
                    let obj = Object { name, shape, transform, material, flip_normals };
                    attributes_present(&obj, &meshes, looks, o, Some((&files, entry)))?;
                    out.push(obj);
                    origins.push(Origin { object: index, placement: k, part: Some(part.transform), winding });
                }
            }
            continue;
        }
        let Some(material) = material else {
            // The parser requires `material` for everything but mesh files.
            return Err(Problem::new(
                ErrorKind::MissingKey { key: "material".into(), context: ctx.clone() },
                o.at.clone(),
            ));
        };
        let shape = match geometry::build(&o.shape, &ctx, &o.at)? {
            Geometry::Shape(s) => s,
            Geometry::Mesh(m) => {
                meshes.push(*m);
                Shape::Mesh(MeshId(meshes.len() as u32 - 1))
            }
        };
        for (k, p) in placements.iter().enumerate() {
            let obj = Object {
                name: numbered(k),
                shape: shape.clone(),
                transform: *p,
                material,
                flip_normals: o.flip_normals,
            };
            attributes_present(&obj, &meshes, looks, o, None)?;
            out.push(obj);
            origins.push(Origin { object: index, placement: k, part: None, winding: false });
        }
    }
    let mesh_files = files.summaries();
    Ok(Built {
        objects: out,
        meshes,
        mesh_files,
        warnings: files.warnings,
        repairs: files.repairs,
        files: files.files,
        lights,
        origins,
        light_origins,
    })
}

/// Refuses an object whose material reads a mesh attribute (a
/// `mesh_attribute` texture) that its shape does not have, or has with a
/// channel count no texture reads, as Mitsuba stops at such a lookup;
/// `file` is the object's mesh file, whose attributes the message lists.
fn attributes_present(
    obj: &Object,
    meshes: &[TriangleMesh],
    looks: &Looks,
    o: &ObjectDesc,
    file: Option<(&MeshFiles, usize)>,
) -> Res<()> {
    let Some(m) = looks.materials.get(obj.material.0 as usize) else { return Ok(()) };
    for t in m.textures() {
        let Some(name) = looks.textures.get(t.0 as usize).and_then(|t| t.attribute()) else { continue };
        let found = match obj.shape {
            Shape::Mesh(id) => meshes[id.0 as usize].attribute(name),
            _ => None,
        };
        let why = match found {
            Some(a) if a.readable() => continue,
            Some(a) => {
                format!("has {} channels: a texture reads 1 (grey), 3 (a colour) or 4 (RGBA, read as RGB)", a.channels)
            }
            None if file.is_some() => "its mesh file does not have".to_owned(),
            None => "only a mesh file's meshes have (a PLY file's vertex and face properties)".to_owned(),
        };
        let names = file.map(|(f, entry)| f.attribute_names(entry));
        let hint = match names.as_deref() {
            Some([]) => "the file has no attributes".to_owned(),
            Some(names) => format!("the file has {}", crate::hint::list(names.iter().map(String::as_str))),
            None => "Prism reads a PLY file's `red green blue` (or `r g b`) as `vertex_color` or `face_color`, \
                     and other properties `PREFIX_x`, `PREFIX_y`, … as `vertex_PREFIX` or `face_PREFIX`, as Mitsuba \
                     names them"
                .to_owned(),
        };
        return Err(Problem::new(
            ErrorKind::Conflict(format!(
                "the material of object `{}` reads mesh attribute `{name}`, which {why}",
                o.name
            )),
            o.at.clone(),
        )
        .hint(hint));
    }
    Ok(())
}

/// Meshes of at most this many triangles may become quads.
const SMALL_MESH: usize = 64;

/// An object whose mesh is small, placed once, flat-shaded, untextured and
/// made of pairs of triangles that are parallelograms (the walls and boxes
/// of a Cornell box written as `trianglemesh` or OBJ) becomes one quad per
/// pair: quads go into the small-scene face set, tested eight at a time,
/// where a mesh each costs its own BVH (with `PLANAR_MAX` of the scene
/// builder, a pbrt Cornell box renders 2× faster).
/// The surface is the same; only a texture's uvs would tell, and the material
/// has none (nor the mesh vertex attributes or tangents a material reads).
/// Each object's `T` (its [`Origin`]) goes with each of its quads.
pub(super) fn quads_of_small_meshes<T: Clone>(
    objects: Vec<(Object, T)>,
    meshes: &[TriangleMesh],
    looks: &Looks,
) -> Vec<(Object, T)> {
    let mut uses = vec![0usize; meshes.len()];
    for (o, _) in &objects {
        if let Shape::Mesh(id) = o.shape {
            uses[id.0 as usize] += 1;
        }
    }
    let untextured = |o: &Object| {
        looks.materials.get(o.material.0 as usize).is_some_and(|m| {
            m.textures().iter().all(|t| matches!(looks.textures.get(t.0 as usize), Some(prism::Texture::Constant(_))))
        })
    };
    let mut out = Vec::with_capacity(objects.len());
    for (o, origin) in objects {
        let quads = match o.shape {
            Shape::Mesh(id)
                if uses[id.0 as usize] == 1
                    && meshes[id.0 as usize].triangle_count() <= SMALL_MESH
                    && meshes[id.0 as usize].attributes().is_empty()
                    && !meshes[id.0 as usize].has_tangents()
                    && untextured(&o) =>
            {
                meshes[id.0 as usize].flat_triangles().and_then(|t| parallelograms(&t))
            }
            _ => None,
        };
        match quads {
            Some(quads) => {
                let several = quads.len() > 1;
                for (k, q) in quads.into_iter().enumerate() {
                    let name = if several { format!("{}/quad {k}", o.name) } else { o.name.clone() };
                    out.push((Object { name, shape: Shape::Quad(q), ..o.clone() }, origin.clone()));
                }
            }
            None => out.push((o, origin)),
        }
    }
    out
}

/// Consecutive triangles paired into parallelograms, each facing as its
/// triangles do; `None` unless every triangle pairs.
fn parallelograms(tris: &[[Vec3; 3]]) -> Option<Vec<prism::shape::Quad>> {
    if tris.is_empty() || !tris.len().is_multiple_of(2) {
        return None;
    }
    let mut quads = Vec::with_capacity(tris.len() / 2);
    for pair in tris.chunks_exact(2) {
        let (a, b) = (pair[0], pair[1]);
        let shared: Vec<Vec3> = a.iter().copied().filter(|p| b.contains(p)).collect();
        let [s0, s1] = shared[..] else { return None };
        let x = *a.iter().find(|p| **p != s0 && **p != s1)?;
        let y = *b.iter().find(|p| **p != s0 && **p != s1)?;
        // A parallelogram: the unshared corners are opposite, x + y = s0 + s1.
        let size = (s1 - s0).length();
        if !(size > 0.0) || (x + y - s0 - s1).length() > 1e-6 * size {
            return None;
        }
        let n = (a[1] - a[0]).cross(a[2] - a[0]);
        let mut q = prism::shape::Quad { origin: s0, edge_u: x - s0, edge_v: y - s0 };
        if q.edge_u.cross(q.edge_v).dot(n) < 0.0 {
            std::mem::swap(&mut q.edge_u, &mut q.edge_v);
        }
        let m = (b[1] - b[0]).cross(b[2] - b[0]);
        if q.normal().is_none() || m.dot(n) <= 0.0 {
            return None;
        }
        quads.push(q);
    }
    Some(quads)
}

/// Refuses a composed transform that cannot be inverted in `f32`.
pub(crate) fn invertible(t: &Transform, ctx: &str, at: &At) -> Res<()> {
    let Err(e) = Transform::from_matrix(t.m) else {
        return Ok(());
    };
    let (what, hint) = match e {
        TransformError::NotFinite => ("a matrix with infinite entries", "the factors are too large for 32-bit floats"),
        _ => ("a singular matrix", "the scale factors are too small to invert in 32-bit floats"),
    };
    Err(Problem::new(ErrorKind::Transform(format!("the transforms of {ctx} compose to {what}")), at.clone()).hint(hint))
}

/// The entries composed in written order: the first applies first.
pub(crate) fn transform(ops: &[Val<TransformOp>], ctx: &str) -> Res<Transform> {
    let mut t = Transform::IDENTITY;
    for op in ops {
        let next = match &op.v {
            TransformOp::Translate(v) => Transform::translate(v.v),
            TransformOp::Rotate { axis, degrees } => Transform::rotate(axis.v, degrees.v).map_err(|_| {
                Problem::new(ErrorKind::Transform(format!("the rotation axis of {ctx} is zero")), axis.at.clone())
                    .hint("`rotate` is the axis to turn about, e.g. [0, 1, 0]")
            })?,
            TransformOp::Scale(s) => Transform::scale(s.v).map_err(|_| {
                let why = if s.v.cmpeq(Vec3::ZERO).any() {
                    "a zero factor flattens the object"
                } else {
                    "its factors are too large or too small to invert in 32-bit floats"
                };
                Problem::new(ErrorKind::Transform(format!("scale {} of {ctx} is singular: {why}", s.v)), s.at.clone())
                    .hint("every scale factor must be non-zero")
            })?,
            TransformOp::Matrix(m) => {
                // Written row-major; glam's arrays are column-major.
                let mat = Mat4::from_cols_array(&m.v).transpose();
                Transform::from_matrix(mat).map_err(|e| {
                    let hint = match e {
                        TransformError::NotAffine => "the last four numbers must be 0, 0, 0, 1",
                        _ => "the matrix must be invertible",
                    };
                    Problem::new(ErrorKind::Transform(format!("the matrix of {ctx}: {e}")), m.at.clone()).hint(hint)
                })?
            }
        };
        t = t.then(next);
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::At;

    fn v<T>(x: T) -> Val<T> {
        Val::new(x, At::Nowhere)
    }

    #[test]
    fn entries_apply_in_written_order() {
        let tr = TransformOp::Translate(v(Vec3::X));
        let rot = TransformOp::Rotate { axis: v(Vec3::Z), degrees: v(90.0) };
        let a = transform(&[v(tr.clone()), v(rot.clone())], "x").unwrap();
        let b = transform(&[v(rot), v(tr)], "x").unwrap();
        // (1,0,0): translate → (2,0,0), rotate → (0,2,0).
        assert!((a.point(Vec3::X) - Vec3::new(0.0, 2.0, 0.0)).length() < 1e-6);
        // rotate → (0,1,0), translate → (1,1,0).
        assert!((b.point(Vec3::X) - Vec3::new(1.0, 1.0, 0.0)).length() < 1e-6);
    }

    #[test]
    fn matrices_are_row_major() {
        let mut m = [0.0; 16];
        for i in 0..4 {
            m[i * 5] = 1.0;
        }
        m[3] = 5.0; // row 0, column 3: x translation
        let t = transform(&[v(TransformOp::Matrix(v(m)))], "x").unwrap();
        assert_eq!(t.point(Vec3::ZERO), Vec3::new(5.0, 0.0, 0.0));
        m[15] = 2.0;
        let p = transform(&[v(TransformOp::Matrix(v(m)))], "x").unwrap_err();
        assert_eq!(p.hint.as_deref(), Some("the last four numbers must be 0, 0, 0, 1"));
    }
}
