//! Mitsuba shapes → the description's objects; `shapegroup` + `instance` →
//! objects with placements (one mesh, many transforms).

use super::bsdfs::Looks;
use super::plugin::Plugin;
use super::values::{self, Mat};
use super::xml::Tag;
use crate::description::{MeshFileDesc, ObjectDesc, Placement, ShapeDesc, TransformOp, Val};
use crate::error::{At, ErrorKind, Problem, Res};
use prism::Vec3;

/// A shape read, before it is placed: a group's shapes wait for their
/// instances.
pub(crate) struct Shapes {
    pub objects: Vec<ObjectDesc>,
    /// `shapegroup` node → the objects it holds and the placements its
    /// instances give.
    groups: Vec<(usize, Vec<ObjectDesc>, Vec<Placement>)>,
}

impl Shapes {
    pub fn new() -> Self {
        Self { objects: Vec::new(), groups: Vec::new() }
    }

    /// A `<shape>` at the top of the scene.
    pub fn top(&mut self, s: Plugin, looks: &mut Looks) -> Res<()> {
        match s.kind() {
            "shapegroup" => {
                let mut held = Vec::new();
                for (_, inner) in s.nested(Tag::Shape) {
                    if matches!(inner.kind(), "shapegroup" | "instance") {
                        return Err(Problem::new(
                            ErrorKind::Conflict("a `shapegroup` cannot hold groups or instances".into()),
                            inner.at(),
                        ));
                    }
                    held.push(shape(inner, looks)?);
                }
                s.finish()?;
                self.groups.push((s.index, held, Vec::new()));
                Ok(())
            }
            "instance" => {
                let (m, m_at) = s.transform("to_world")?;
                let group = s.nested(Tag::Shape);
                let Some(&(child, g)) = group.first() else {
                    return Err(Problem::new(
                        ErrorKind::MissingKey { key: "a `<ref>` to a shapegroup".into(), context: s.ctx() },
                        s.at(),
                    ));
                };
                let Some(entry) = self.groups.iter_mut().find(|(i, _, _)| *i == g.index) else {
                    return Err(Problem::new(
                        ErrorKind::Conflict(format!("an `instance` places {}, not a shapegroup", g.ctx())),
                        child.at.clone(),
                    ));
                };
                let op = Val::new(TransformOp::Matrix(Val::new(values::to_f32(&m), m_at.clone())), m_at.clone());
                entry.2.push(Val::new(vec![op], s.at()));
                s.finish()
            }
            _ => {
                let o = shape(s, looks)?;
                self.objects.push(o);
                Ok(())
            }
        }
    }

    /// Every object, the instanced ones with their placements.
    pub fn finish(mut self) -> Vec<ObjectDesc> {
        for (_, held, placements) in self.groups {
            if placements.is_empty() {
                continue;
            }
            for mut o in held {
                if matches!(o.shape, ShapeDesc::Mesh(_) | ShapeDesc::MeshFile(_)) {
                    // One mesh and its BVH, placed many times.
                    let at = o.at.clone();
                    o.instances = Some(Val::new(placements.clone(), at));
                    self.objects.push(o);
                } else {
                    // Analytic shapes are cheap: one object per placement.
                    for (i, p) in placements.iter().enumerate() {
                        let mut copy = o.clone();
                        copy.name = format!("{} (instance {})", o.name, i + 1);
                        copy.transform.extend(p.v.iter().cloned());
                        self.objects.push(copy);
                    }
                }
            }
        }
        self.objects
    }
}

/// One shape with its BSDF (and area emitter).
fn shape(s: Plugin, looks: &mut Looks) -> Res<ObjectDesc> {
    let (m, m_at) = s.transform("to_world")?;
    // A frame within the object, before `to_world` (a cylinder's p0 → p1).
    let mut local: Option<values::Mat> = None;
    let desc = match s.kind() {
        "obj" | "ply" => {
            let file = s.string("filename")?.ok_or_else(|| {
                Problem::new(ErrorKind::MissingKey { key: "filename".into(), context: s.ctx() }, s.at())
            })?;
            let file = super::file_path(s.cx, &file)?;
            let face_normals = s.boolean("face_normals", false)?;
            // Mitsuba flips OBJ uvs itself (as Prism reads them) but reads
            // PLY uvs as stored, with v down the image.
            let flip_v = s.kind() == "ply";
            let smooth = Val::new(!face_normals, s.at());
            ShapeDesc::MeshFile(MeshFileDesc { file, smooth, part: None, flip_v, world_winding: true })
        }
        "serialized" => {
            let file = s.string("filename")?.ok_or_else(|| {
                Problem::new(ErrorKind::MissingKey { key: "filename".into(), context: s.ctx() }, s.at())
            })?;
            let file = super::file_path(s.cx, &file)?;
            let face_normals = s.boolean("face_normals", false)?;
            let part = s.int("shape_index", 0)?;
            ShapeDesc::MeshFile(MeshFileDesc {
                file,
                smooth: Val::new(!face_normals, s.at()),
                part: Some(part),
                flip_v: true,
                world_winding: true,
            })
        }
        "rectangle" => ShapeDesc::Quad {
            origin: Val::new(Vec3::new(-1.0, -1.0, 0.0), s.at()),
            edge_u: Val::new(Vec3::new(2.0, 0.0, 0.0), s.at()),
            edge_v: Val::new(Vec3::new(0.0, 2.0, 0.0), s.at()),
        },
        "cube" => ShapeDesc::Box { min: Val::new(Vec3::splat(-1.0), s.at()), max: Val::new(Vec3::ONE, s.at()) },
        // The unit disk in z = 0, facing +z.
        "disk" => ShapeDesc::Disk { radius: Val::new(1.0, s.at()), inner_radius: Val::new(0.0, s.at()) },
        "cylinder" => {
            let p0 = s.vector("p0")?.map_or(Vec3::ZERO, |v| v.v);
            let p1 = s.vector("p1")?.map_or(Vec3::Z, |v| v.v);
            let radius = s.float("radius", 1.0)?;
            let d = p1 - p0;
            let length = d.length();
            let Some(z) = d.try_normalize() else {
                return Err(Problem::new(
                    ErrorKind::Geometry(format!("{}: `p0` and `p1` are the same point", s.ctx())),
                    s.at(),
                ));
            };
            // Mitsuba's frame about the axis (the φ origin of its uvs aside).
            let (x, y) = prism::math::basis(z);
            let f = |v: Vec3| [f64::from(v.x), f64::from(v.y), f64::from(v.z)];
            let (x, y, z, o) = (f(x), f(y), f(z), f(p0));
            local = Some([
                [x[0], y[0], z[0], o[0]],
                [x[1], y[1], z[1], o[1]],
                [x[2], y[2], z[2], o[2]],
                [0.0, 0.0, 0.0, 1.0],
            ]);
            ShapeDesc::Cylinder { radius, z_min: Val::new(0.0, s.at()), z_max: Val::new(length, s.at()) }
        }
        "sphere" => {
            let center = s.vector("center")?.unwrap_or_else(|| Val::new(Vec3::ZERO, s.at()));
            ShapeDesc::Sphere { center, radius: s.float("radius", 1.0)? }
        }
        other => {
            return Err(Problem::new(ErrorKind::Unsupported(format!("shape `{other}`")), s.at()).hint(
                "Prism reads Mitsuba's obj, ply, serialized, rectangle, cube, sphere, disk, cylinder, shapegroup and instance shapes",
            ));
        }
    };
    // Mitsuba negates both normals of a flipped shape, its uvs and tangents
    // unchanged. A sphere under a mirroring `to_world` faces inwards in
    // Mitsuba 3.9.1 (its radius comes out negative, which flips it), where
    // Prism's transformed normals still point out.
    let mut flip_normals = s.boolean("flip_normals", false)?;
    if matches!(desc, ShapeDesc::Sphere { .. }) && values::determinant(&m) < 0.0 {
        flip_normals = !flip_normals;
    }
    let bsdfs = s.nested(Tag::Bsdf);
    if bsdfs.len() > 1 {
        return Err(Problem::new(ErrorKind::Conflict(format!("{} has two BSDFs", s.ctx())), bsdfs[1].0.at.clone()));
    }
    let emitters = s.nested(Tag::Emitter);
    let mut material = match bsdfs.first() {
        Some(&(_, b)) => {
            looks.uv_flipped = matches!(s.kind(), "obj" | "ply" | "serialized" | "sphere");
            looks.material(b)?
        }
        None => looks.default_material(s.at(), !emitters.is_empty()),
    };
    if let Some(&(_, e)) = emitters.first() {
        if e.kind() != "area" {
            return Err(Problem::new(
                ErrorKind::Conflict(format!("a shape's emitter must be `area`, found `{}`", e.kind())),
                e.at(),
            ));
        }
        let radiance = e.color("radiance", Vec3::ONE)?;
        e.finish()?;
        // Emission belongs to the material in Prism: this shape gets its own copy.
        let mut m = looks.materials.iter().find(|x| x.name == material).cloned().expect("made above");
        m.name = format!("{material} + area emitter {}", looks.materials.len() + 1);
        m.emission = Some(radiance);
        m.emission_two_sided = false;
        material = m.name.clone();
        looks.materials.push(m);
    }
    s.finish()?;
    let name = match &s.node.id {
        Some(id) => id.clone(),
        None => format!("{} {}", s.kind(), s.index),
    };
    let frame = sphere_frame(&desc, textured(&looks.materials, &material)).or(local);
    let to_world = frame.map_or(m, |f| values::mul(&m, &f));
    Ok(ObjectDesc {
        name,
        at: s.at(),
        material: Some(Val::new(material, s.at())),
        transform: transform_ops(&to_world, m_at),
        instances: None,
        shape: desc,
        flip_normals,
    })
}

/// Whether a material reads a texture (its uvs matter).
fn textured(materials: &[crate::description::MaterialDesc], name: &str) -> bool {
    use crate::description::{BaseDesc, ParamDesc, PbrDesc};
    let Some(m) = materials.iter().find(|m| m.name == name) else { return false };
    let t = |p: &ParamDesc| matches!(p, ParamDesc::Texture(_));
    // A normal or bump map, or anisotropy, follows the uvs' dp/du.
    matches!(m.base, BaseDesc::Texture(_))
        || m.opacity.as_ref().is_some_and(t)
        || m.perturb.is_some()
        || match &m.pbr {
            Some(PbrDesc::Conductor { alpha_v: Some(_), .. } | PbrDesc::Dielectric { alpha_v: Some(_), .. }) => true,
            Some(PbrDesc::Conductor { eta, k, specular, alpha, .. }) => [eta, k, specular, alpha].into_iter().any(t),
            Some(PbrDesc::Dielectric { alpha, reflectance, transmittance, .. }) => {
                [alpha, reflectance, transmittance].into_iter().any(t)
            }
            Some(PbrDesc::Plastic { specular, .. }) => t(specular),
            Some(PbrDesc::ThinDielectric { reflectance, transmittance, .. }) => t(reflectance) || t(transmittance),
            // Mitsuba's BSDFs are trees: a blend's parts never lead back to it.
            Some(PbrDesc::Blend { weight, materials: parts, .. }) => {
                t(weight) || parts.iter().any(|p| textured(materials, &p.v))
            }
            _ => false,
        }
}

/// For a textured sphere, the object frame that gives Prism's sphere
/// Mitsuba's uvs: Mitsuba's pole is +z with φ = atan2(y, x), Prism's +y
/// with φ = atan2(z, x), so the sphere is placed with y and z swapped about
/// its centre (it is the same sphere; only where its uvs fall changes).
fn sphere_frame(desc: &ShapeDesc, textured: bool) -> Option<values::Mat> {
    let ShapeDesc::Sphere { center, .. } = desc else { return None };
    if !textured {
        return None;
    }
    let c = [f64::from(center.v.x), f64::from(center.v.y), f64::from(center.v.z)];
    let swap = values::matrix(&[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0], 3);
    let (to, from) = (values::translate(c), values::translate(c.map(|x| -x)));
    Some(values::mul(&to, &values::mul(&swap, &from)))
}

/// A to_world as the description's transform list (empty for identity).
pub(crate) fn transform_ops(m: &Mat, at: At) -> Vec<Val<TransformOp>> {
    if *m == values::IDENTITY {
        return Vec::new();
    }
    vec![Val::new(TransformOp::Matrix(Val::new(values::to_f32(m), at.clone())), at)]
}
