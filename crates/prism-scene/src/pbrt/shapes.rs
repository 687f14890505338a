//! `Shape` → the description's objects, placed by the CTM.
//!
//! `trianglemesh` (and `bilinearmesh` of flat parallelogram patches) is an
//! inline mesh, `plymesh` a mesh file, `sphere`, `disk` and `cylinder` are
//! Prism's own (whole: a partial `phimax` is refused); `loopsubdiv` and
//! `curve` have no exact Prism counterpart. The object's transform is the CTM as one
//! matrix.
//!
//! Orientation: pbrt-v4 takes a triangle's geometric normal from its winding
//! (flipped by `ReverseOrientation`) and then turns it to the side of the
//! interpolated vertex normal `N` where there is one (`Triangle::
//! InteractionFromIntersection`). Which side a one-sided area light emits to
//! and which side of a dielectric is outside follow it. Prism takes the
//! winding alone, so each triangle whose winding disagrees with its vertex
//! normals is rewound here, and `ReverseOrientation` negates `N` or, without
//! `N`, rewinds every triangle. A `plymesh` under `ReverseOrientation` is an
//! object with `flip_normals`. pbrt-v4's analytic shapes (sphere, disk,
//! cylinder) flip their normals where `ReverseOrientation` and a mirroring
//! CTM disagree (`reverseOrientation ^ transformSwapsHandedness`), where
//! Prism's transformed normals keep their side: such a shape is flipped.

use super::Ctx;
use super::directives::{AreaLight, Builder, MatRef};
use super::params::{Param, ParamSet, Ty};
use crate::description::{IndexPlaces, MeshDesc, MeshFileDesc, ObjectDesc, ShapeDesc, TransformOp, Val};
use crate::error::{At, ErrorKind, Problem, Res};
use prism::Vec3;
use prism::math::Mat4;
use std::rc::Rc;

/// A shape waiting for its material to be resolved.
pub(super) struct Placed {
    /// `material` is filled in by `finish`.
    pub object: ObjectDesc,
    pub material: MatRef,
    pub area: Option<Rc<AreaLight>>,
}

const TYPES: &[&str] =
    &["trianglemesh", "plymesh", "sphere", "bilinearmesh", "disk", "cylinder", "loopsubdiv", "curve"];

pub(super) fn shape(b: &mut Builder, ty: Val<String>, p: ParamSet, ctx: &mut Ctx) -> Res<()> {
    let at = ty.at.clone();
    if let Some(q) = p.find("alpha", &[Ty::Float, Ty::Texture])?
        && !(q.ty == Ty::Float && q.nums()[0] >= 1.0)
    {
        ctx.unsupported("alpha cut-outs (`alpha`)", "the shape is opaque", &q.decl_at())?;
    }
    let count = b.shapes.len() + b.instance.as_ref().map_or(0, |i| i.2.len());
    let mut name = format!("{} {count}", ty.v);
    // Where a disk is within its object frame (its `height`), before the CTM.
    let mut place = Mat4::IDENTITY;
    let analytic_flip = b.gs.reverse ^ (b.gs.ctm.determinant() < 0.0);
    let mut flip_normals = false;
    let shape = match ty.v.as_str() {
        "trianglemesh" => ShapeDesc::Mesh(mesh(&p, b.gs.reverse, ctx)?),
        "bilinearmesh" => ShapeDesc::Mesh(bilinear(&p, b.gs.reverse, ctx)?),
        "plymesh" => {
            let Some(file) = p.string("filename")? else {
                return Err(Problem::new(
                    ErrorKind::MissingKey { key: "string filename".into(), context: p.ctx.clone() },
                    at,
                ));
            };
            if let Some(q) = p.find("displacement", &[Ty::Float, Ty::Texture])? {
                ctx.unsupported("displacement of a `plymesh`", "the mesh undisplaced", &q.decl_at())?;
            }
            p.float("edgelength", 1.0)?;
            name = file.v.clone();
            flip_normals = b.gs.reverse;
            ShapeDesc::MeshFile(MeshFileDesc {
                file,
                smooth: Val::new(true, at.clone()),
                part: None,
                flip_v: false,
                world_winding: false,
            })
        }
        "sphere" => {
            let r = p.float("radius", 1.0)?;
            let zmin = p.float("zmin", -r.v)?;
            let zmax = p.float("zmax", r.v)?;
            let phimax = p.float("phimax", 360.0)?;
            if zmin.v > -r.v || zmax.v < r.v || phimax.v < 360.0 {
                let place =
                    [&zmin, &zmax, &phimax].into_iter().find(|v| v.at != p.at).map_or(at.clone(), |v| v.at.clone());
                ctx.unsupported("a partial sphere (`zmin`, `zmax`, `phimax`)", "the whole sphere", &place)?;
            }
            flip_normals = analytic_flip;
            ShapeDesc::Sphere { center: Val::new(Vec3::ZERO, at.clone()), radius: r }
        }
        "disk" | "cylinder" => {
            let r = p.float("radius", 1.0)?;
            let phimax = p.float("phimax", 360.0)?;
            if phimax.v < 360.0 {
                ctx.unsupported(format!("a partial {} (`phimax`)", ty.v), &format!("the whole {}", ty.v), &phimax.at)?;
            }
            flip_normals = analytic_flip;
            if ty.v == "disk" {
                let height = p.float("height", 0.0)?;
                let inner_radius = p.float("innerradius", 0.0)?;
                place = Mat4::from_translation(Vec3::new(0.0, 0.0, height.v).into());
                ShapeDesc::Disk { radius: r, inner_radius }
            } else {
                ShapeDesc::Cylinder { radius: r, z_min: p.float("zmin", -1.0)?, z_max: p.float("zmax", 1.0)? }
            }
        }
        "loopsubdiv" | "curve" => {
            ctx.unsupported(format!("the `{}` shape", ty.v), "the shape is left out", &at)?;
            p.consume_all();
            return p.finish(ctx);
        }
        _ => {
            return Err(Problem::new(ErrorKind::UnknownValue { what: "shape".into(), value: ty.v.clone() }, at).hint(
                crate::hint::did_you_mean(&ty.v, TYPES.iter().copied())
                    .unwrap_or_else(|| format!("pbrt-v4's shapes: {}", crate::hint::list(TYPES.iter().copied()))),
            ));
        }
    };
    p.finish(ctx)?;
    let mut area = b.gs.area.clone();
    if area.is_some() && b.instance.is_some() {
        ctx.notes.add("area light inside an object definition ignored (as pbrt-v4 ignores it)".into(), at.clone());
        area = None;
    }
    let object = ObjectDesc {
        name,
        at: at.clone(),
        material: None,
        transform: transform(b.gs.ctm * place, &at),
        instances: None,
        shape,
        flip_normals,
    };
    let placed = Placed { object, material: b.gs.material.clone(), area };
    match &mut b.instance {
        Some((_, _, shapes)) => shapes.push(placed),
        None => b.shapes.push(placed),
    }
    Ok(())
}

/// A CTM as the description's transform list: one row-major matrix.
pub(super) fn transform(m: Mat4, at: &At) -> Vec<Val<TransformOp>> {
    if m == Mat4::IDENTITY {
        return Vec::new();
    }
    vec![Val::new(TransformOp::Matrix(Val::new(m.transpose().to_cols_array(), at.clone())), at.clone())]
}

fn required<'a>(p: &'a ParamSet, name: &str, ty: Ty) -> Res<&'a Param> {
    p.find(name, &[ty])?.ok_or_else(|| {
        Problem::new(
            ErrorKind::MissingKey { key: format!("{} {name}", ty.name()), context: p.ctx.clone() },
            p.at.clone(),
        )
    })
}

/// Vertex indices in groups of `n`; absent only when there are exactly `n`
/// positions.
/// The `indices`, flat (`n` per face), each with its place.
/// A mesh's flat index list with the place of each index.
fn indices(p: &ParamSet, n: usize, positions: usize) -> Res<(Vec<i64>, IndexPlaces)> {
    match p.find("indices", &[Ty::Integer])? {
        Some(q) => {
            let v = q.nums();
            if !v.len().is_multiple_of(n) {
                return Err(Problem::new(
                    ErrorKind::Geometry(format!(
                        "\"integer indices\" of {} has {} values, not a multiple of {n}",
                        p.ctx,
                        v.len()
                    )),
                    q.all_at(),
                ));
            }
            let places = IndexPlaces::Ranges { file: q.file(), ranges: q.spans.clone() };
            Ok((v.iter().map(|&i| i as i64).collect(), places))
        }
        None if positions == n => Ok(((0..n as i64).collect(), IndexPlaces::All(p.at.clone()))),
        None => Err(Problem::new(
            ErrorKind::MissingKey { key: "integer indices".into(), context: p.ctx.clone() },
            p.at.clone(),
        )
        .hint(format!("only a mesh of exactly {n} points may leave out its indices"))),
    }
}

/// The points, normals and uvs of a mesh shape.
#[allow(clippy::type_complexity)]
fn vertices(
    p: &ParamSet,
    reverse: bool,
    ctx: &mut Ctx,
) -> Res<(Val<Vec<Vec3>>, Option<Val<Vec<Vec3>>>, Option<Val<Vec<prism::Vec2>>>)> {
    let pp = required(p, "P", Ty::Point3)?;
    let positions = Val::new(pp.dense_vec3s(), pp.all_at());
    let normals = p.find("N", &[Ty::Normal])?.map(|q| {
        let mut n = q.dense_vec3s();
        if reverse {
            n.iter_mut().for_each(|v| *v = -*v);
        }
        Val::new(n, q.all_at())
    });
    let uvs = p.find("uv", &[Ty::Point2])?.map(|q| Val::new(q.dense_vec2s(), q.all_at()));
    if let Some(q) = p.find("S", &[Ty::Vector3])? {
        ctx.notes.add("ignored per-vertex tangents `S` (Prism's materials are isotropic)".into(), q.decl_at());
    }
    p.find("faceIndices", &[Ty::Integer])?;
    Ok((positions, normals, uvs))
}

fn mesh(p: &ParamSet, reverse: bool, ctx: &mut Ctx) -> Res<MeshDesc> {
    let (positions, normals, uvs) = vertices(p, reverse, ctx)?;
    let (flat, mut places) = indices(p, 3, positions.v.len())?;
    let mut tris: Vec<[i64; 3]> = flat.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
    orient(&mut tris, &mut places, &positions.v, normals.as_ref().map(|n| &n.v[..]), reverse);
    Ok(MeshDesc {
        indices: Val::new(tris, p.at.clone()),
        index_at: places,
        positions,
        normals,
        uvs,
        smooth: Val::new(true, p.at.clone()),
    })
}

/// Rewinds triangles as the module's documentation says (indices out of
/// range are left for the build to report), and their indices' places with them.
fn orient(tris: &mut [[i64; 3]], places: &mut IndexPlaces, pos: &[Vec3], normals: Option<&[Vec3]>, reverse: bool) {
    let get = |v: &[Vec3], i: i64| usize::try_from(i).ok().and_then(|i| v.get(i)).copied();
    for (k, t) in tris.iter_mut().enumerate() {
        let flip = match normals {
            None => reverse,
            Some(n) => {
                let (Some(a), Some(b), Some(c)) = (get(pos, t[0]), get(pos, t[1]), get(pos, t[2])) else { continue };
                let (Some(na), Some(nb), Some(nc)) = (get(n, t[0]), get(n, t[1]), get(n, t[2])) else { continue };
                (b - a).cross(c - a).dot(na + nb + nc) < 0.0
            }
        };
        if flip {
            t.swap(1, 2);
            places.swap(3 * k + 1, 3 * k + 2);
        }
    }
}

/// `bilinearmesh`: each patch (p00, p10, p01, p11) that is a flat
/// parallelogram is exactly two triangles.
fn bilinear(p: &ParamSet, reverse: bool, ctx: &mut Ctx) -> Res<MeshDesc> {
    let (positions, normals, uvs) = vertices(p, reverse, ctx)?;
    let (flat, places) = indices(p, 4, positions.v.len())?;
    let mut tris = Vec::with_capacity(flat.len() / 2);
    let mut tri_places = Vec::with_capacity(flat.len() / 2 * 3);
    let get = |i: i64| usize::try_from(i).ok().and_then(|i| positions.v.get(i)).copied();
    let mut warned = false;
    for (k, q) in flat.chunks_exact(4).enumerate() {
        if let (Some(a), Some(b), Some(c), Some(d)) = (get(q[0]), get(q[1]), get(q[2]), get(q[3])) {
            let size = (b - a).length().max((c - a).length());
            if !warned && (d - (b + c - a)).length() > 1e-5 * size {
                let at = places.at(4 * k);
                ctx.unsupported("a `bilinearmesh` patch that is not a flat parallelogram", "two triangles", &at)?;
                warned = true;
            }
        }
        tris.push([q[0], q[1], q[3]]);
        tris.push([q[0], q[3], q[2]]);
        tri_places.extend([0, 1, 3, 0, 3, 2].map(|c| places.at(4 * k + c)));
    }
    let mut places = IndexPlaces::Each(tri_places);
    orient(&mut tris, &mut places, &positions.v, normals.as_ref().map(|n| &n.v[..]), reverse);
    Ok(MeshDesc {
        indices: Val::new(tris, p.at.clone()),
        index_at: places,
        positions,
        normals,
        uvs,
        smooth: Val::new(true, p.at.clone()),
    })
}
