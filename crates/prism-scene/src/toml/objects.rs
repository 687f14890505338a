//! `[[objects]]` and their `transform` lists.

use super::reader::{self, Field, Table};
use crate::description::{IndexPlaces, MeshDesc, MeshFileDesc, ObjectDesc, ShapeDesc, TransformOp, Val};
use crate::error::{ErrorKind, Problem, Res};
use crate::hint;
use prism::Vec3;

#[derive(Clone, Copy, PartialEq)]
enum Type {
    Sphere,
    Plane,
    Quad,
    Polygon,
    Box,
    Triangle,
    Disk,
    Cylinder,
    Mesh,
}

const TYPES: &[(&str, Type)] = &[
    ("sphere", Type::Sphere),
    ("plane", Type::Plane),
    ("quad", Type::Quad),
    ("polygon", Type::Polygon),
    ("box", Type::Box),
    ("triangle", Type::Triangle),
    ("disk", Type::Disk),
    ("cylinder", Type::Cylinder),
    ("mesh", Type::Mesh),
];

const COMMON: &[&str] = &["type", "name", "material", "transform", "flip_normals"];

fn keys(t: Type) -> &'static [&'static str] {
    match t {
        Type::Sphere => &["center", "radius"],
        Type::Plane => &["point", "normal"],
        Type::Quad => &["origin", "edge_u", "edge_v"],
        Type::Polygon | Type::Triangle => &["vertices"],
        Type::Box => &["min", "max"],
        Type::Disk => &["radius", "inner_radius"],
        Type::Cylinder => &["radius", "z_min", "z_max"],
        Type::Mesh => &[
            "positions",
            "indices",
            "normals",
            "uvs",
            "file",
            "smooth",
            "part",
            "flip_v",
            "world_winding",
            "instances",
        ],
    }
}

fn type_name(t: Type) -> &'static str {
    TYPES.iter().find(|(_, v)| *v == t).map_or("?", |(n, _)| n)
}

/// Object `index` of the scene; an unnamed one is called "TYPE INDEX" and
/// `suffix` (which names an included file).
pub(super) fn object(index: usize, suffix: &str, f: &Field) -> Res<ObjectDesc> {
    let mut t = Table::of(f, format!("object {index}"))?;
    if !t.has("type") {
        let all: Vec<&str> = COMMON.iter().chain(TYPES.iter().flat_map(|(_, ty)| keys(*ty))).copied().collect();
        t.allow(&all, |_| None)?;
    }
    let name = t.opt("name", reader::string)?;
    let ty = t.req("type", |f| reader::choice(f, "object type", TYPES))?.v;
    let name = name.map_or_else(|| format!("{} {index}{suffix}", type_name(ty)), |n| n.v);
    t.ctx = format!("object `{name}`");
    let allowed: Vec<&str> = COMMON.iter().chain(keys(ty)).copied().collect();
    t.allow(&allowed, |key| {
        let owners: Vec<&str> = TYPES.iter().filter(|(_, o)| keys(*o).contains(&key)).map(|(n, _)| *n).collect();
        (!owners.is_empty()).then(|| {
            format!(
                "`{key}` is a key of {} objects; a {} takes {}",
                hint::list(owners),
                type_name(ty),
                hint::list(keys(ty).iter().copied())
            )
        })
    })?;
    let from_file = ty == Type::Mesh && t.has("file");
    let material = if from_file {
        t.opt("material", reader::string)?
    } else {
        Some(t.req("material", reader::string).map_err(|p| {
            if ty == Type::Mesh {
                p.hint("a mesh written inline needs a material; a mesh `file` may omit it")
            } else {
                p
            }
        })?)
    };
    let transform = match t.get("transform") {
        None => Vec::new(),
        Some(f) => transforms(&f, &t.ctx)?,
    };
    let instances = t.opt("instances", |f| {
        f.elements("a list of placements, each a transform list such as [{ translate = [x, y, z] }]")?
            .iter()
            .enumerate()
            .map(|(i, e)| {
                let ctx = format!("instance {} of {}", i + 1, t.ctx);
                // A placement is a transform list, or one entry on its own.
                let ops = match e.node.get_ref() {
                    toml::de::DeValue::Table(_) => vec![entry(0, e, &ctx)?],
                    _ => transforms(e, &ctx)?,
                };
                Ok(Val::new(ops, e.at()))
            })
            .collect()
    })?;
    let flip_normals = t.or("flip_normals", false, reader::boolean)?.v;
    Ok(ObjectDesc { name, at: t.at(), material, transform, instances, shape: shape(ty, &t)?, flip_normals })
}

pub(super) fn transforms(f: &Field, ctx: &str) -> Res<Vec<Val<TransformOp>>> {
    f.elements("a list of transform entries such as { translate = [x, y, z] }")?
        .iter()
        .enumerate()
        .map(|(i, e)| entry(i, e, ctx))
        .collect()
}

/// A mesh from `file`, which excludes the inline keys.
fn mesh_file(t: &Table) -> Res<ShapeDesc> {
    let file = t.req("file", reader::string)?;
    let file_at = t.key_span("file").expect("present");
    for key in ["positions", "indices", "normals", "uvs"] {
        if let Some(span) = t.key_span(key) {
            let later = if span.start > file_at.start { span } else { file_at.clone() };
            return Err(Problem::new(
                ErrorKind::Conflict(format!("{} has both `file` and `{key}`", t.ctx)),
                t.src(later),
            )
            .hint("a mesh is read from `file` or written inline with `positions` and `indices`, not both"));
        }
    }
    Ok(ShapeDesc::MeshFile(MeshFileDesc {
        file,
        smooth: t.or("smooth", true, reader::boolean)?,
        part: t.opt("part", reader::integer)?,
        flip_v: t.or("flip_v", false, reader::boolean)?.v,
        world_winding: t.or("world_winding", false, reader::boolean)?.v,
    }))
}

fn points(t: &Table, key: &str) -> Res<Val<Vec<Val<Vec3>>>> {
    t.req(key, |f| reader::list(f, "a list of vectors [x, y, z]", reader::vec3))
}

fn shape(ty: Type, t: &Table) -> Res<ShapeDesc> {
    Ok(match ty {
        Type::Sphere => ShapeDesc::Sphere {
            center: t.or("center", Vec3::ZERO, reader::vec3)?,
            radius: t.or("radius", 1.0, reader::number)?,
        },
        Type::Disk => ShapeDesc::Disk {
            radius: t.or("radius", 1.0, reader::number)?,
            inner_radius: t.or("inner_radius", 0.0, reader::number)?,
        },
        Type::Cylinder => ShapeDesc::Cylinder {
            radius: t.or("radius", 1.0, reader::number)?,
            z_min: t.or("z_min", 0.0, reader::number)?,
            z_max: t.or("z_max", 1.0, reader::number)?,
        },
        Type::Plane => ShapeDesc::Plane {
            point: t.or("point", Vec3::ZERO, reader::vec3)?,
            normal: t.or("normal", Vec3::Y, reader::vec3)?,
        },
        Type::Quad => ShapeDesc::Quad {
            origin: t.req("origin", reader::vec3)?,
            edge_u: t.req("edge_u", reader::vec3)?,
            edge_v: t.req("edge_v", reader::vec3)?,
        },
        Type::Polygon => ShapeDesc::Polygon { vertices: points(t, "vertices")? },
        Type::Box => ShapeDesc::Box { min: t.req("min", reader::vec3)?, max: t.req("max", reader::vec3)? },
        Type::Triangle => ShapeDesc::Triangle { vertices: points(t, "vertices")? },
        Type::Mesh if t.has("file") => mesh_file(t)?,
        Type::Mesh => {
            let positions = points(t, "positions").map_err(|p| {
                if t.has("positions") { p } else { p.hint("give `positions` and `indices`, or a mesh `file`") }
            })?;
            let places = std::cell::RefCell::new(Vec::new());
            let indices = t.req("indices", |f| {
                let expected = "a list of index triples [i, j, k]";
                f.elements(expected)?
                    .iter()
                    .map(|tri| {
                        let e = tri.elements("a triple [i, j, k] of vertex indices")?;
                        if e.len() != 3 {
                            return Err(tri.wrong("a triple [i, j, k] of vertex indices"));
                        }
                        places.borrow_mut().extend(e.iter().map(|x| x.at()));
                        Ok([reader::integer(&e[0])?, reader::integer(&e[1])?, reader::integer(&e[2])?])
                    })
                    .collect()
            })?;
            let dense = |v: Val<Vec<Val<Vec3>>>| Val::new(v.v.into_iter().map(|p| p.v).collect(), v.at);
            let uvs = t.opt("uvs", |f| reader::list(f, "a list of pairs [u, v]", reader::vec2))?;
            ShapeDesc::Mesh(MeshDesc {
                positions: dense(positions),
                indices,
                index_at: IndexPlaces::Each(places.into_inner()),
                normals: t.opt("normals", |f| reader::list(f, "a list of vectors [x, y, z]", reader::vec3))?.map(dense),
                uvs: uvs.map(|v| Val::new(v.v.into_iter().map(|p| p.v).collect(), v.at)),
                smooth: t.or("smooth", true, reader::boolean)?,
            })
        }
    })
}

const OPS: &[&str] = &["translate", "rotate", "scale", "matrix"];

/// One `transform` entry: exactly one operation.
fn entry(i: usize, e: &Field, object: &str) -> Res<Val<TransformOp>> {
    let example = "a table such as { translate = [x, y, z] }";
    let t = Table::of(e, format!("transform entry {} of {object}", i + 1)).map_err(|_| e.wrong(example))?;
    t.allow(&["translate", "rotate", "degrees", "scale", "matrix"], |_| None)?;
    let mut ops: Vec<(&str, _)> = OPS.iter().filter_map(|&k| Some((k, t.key_span(k)?))).collect();
    ops.sort_by_key(|(_, s)| s.start);
    let degrees = t.key_span("degrees");
    let op = match ops.as_slice() {
        [] => {
            let p = match degrees {
                Some(span) => {
                    Problem::new(ErrorKind::Conflict(format!("`degrees` without `rotate` in {}", t.ctx)), t.src(span))
                }
                None => Problem::new(ErrorKind::Transform(format!("{} is empty", t.ctx)), t.at()),
            };
            return Err(p.hint(
                "write one of { translate = [x, y, z] }, { rotate = [x, y, z], degrees = d }, \
                 { scale = s } or { matrix = [16 numbers] }",
            ));
        }
        [(op, _)] => *op,
        [(a, _), (b, span), ..] => {
            return Err(Problem::new(
                ErrorKind::Conflict(format!("{} has two operations, `{a}` and `{b}`", t.ctx)),
                t.src(span.clone()),
            )
            .hint(format!(
                "each entry holds one operation and entries apply in order: \
                 write {{ {a} = ... }}, {{ {b} = ... }}"
            )));
        }
    };
    if let (Some(span), true) = (degrees.clone(), op != "rotate") {
        return Err(Problem::new(
            ErrorKind::Conflict(format!("`degrees` goes only with `rotate`, not `{op}`")),
            t.src(span),
        ));
    }
    let v = match op {
        "translate" => TransformOp::Translate(t.req("translate", reader::vec3)?),
        "rotate" => {
            let axis = t.req("rotate", reader::vec3)?;
            if degrees.is_none() {
                return Err(t
                    .missing("degrees")
                    .hint("`rotate` is the axis; write { rotate = [0, 1, 0], degrees = 90 }"));
            }
            TransformOp::Rotate { axis, degrees: t.req("degrees", reader::number)? }
        }
        "scale" => TransformOp::Scale(t.req("scale", reader::vec3_or_number)?),
        _ => TransformOp::Matrix(t.req("matrix", reader::matrix)?),
    };
    Ok(Val::new(v, t.at()))
}
