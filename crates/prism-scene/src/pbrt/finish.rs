//! The end of the file: material names resolved (pbrt allows `NamedMaterial`
//! before its `MakeNamedMaterial`), one material copy per emissive shape
//! (Prism's area lights are materials with emission), object instances, and
//! pbrt's imaging ratio applied to every emitter.

use super::Ctx;
use super::directives::{Builder, MatRef};
use super::shapes::Placed;
use crate::description::{MaterialDesc, ObjectDesc, SceneDesc, Val};
use crate::error::{ErrorKind, Problem, Res};
use crate::hint;
use crate::source::SourceMap;

pub(super) fn finish(mut b: Builder, _sources: &SourceMap, ctx: &mut Ctx) -> Res<SceneDesc> {
    let scale = b.options.scale;
    let mut render = b.options.render.take().expect("read at WorldBegin");
    let camera = b.options.camera_desc.take().expect("read at WorldBegin");
    let mut materials: Vec<MaterialDesc> = b.materials.list.iter().filter_map(|m| m.desc.clone()).collect();
    let mut objects = Vec::new();
    let mut lights_made = 0usize;
    let shapes = std::mem::take(&mut b.shapes);
    for placed in shapes {
        if let Some(o) = place(&b, placed, &mut materials, &mut lights_made, scale, ctx)? {
            objects.push(o);
        }
    }
    // Instances: each shape of a definition placed once per use.
    let definitions = std::mem::take(&mut b.definitions);
    for (name, at) in b.uses.iter().map(|(n, _)| (&n.v, &n.at)) {
        if !definitions.iter().any(|d| d.0 == *name) {
            let defined: Vec<&str> = definitions.iter().map(|d| d.0.as_str()).collect();
            return Err(Problem::new(
                ErrorKind::Undefined { what: "object".into(), name: name.clone(), context: "`ObjectInstance`".into() },
                at.clone(),
            )
            .hint(
                hint::did_you_mean(name, defined.iter().copied())
                    .unwrap_or_else(|| format!("objects are defined with `ObjectBegin \"{name}\"` ... `ObjectEnd`")),
            ));
        }
    }
    for (name, def_at, shapes) in definitions {
        let uses: Vec<_> = b
            .uses
            .iter()
            .filter(|(n, _)| n.v == name)
            .map(|(n, m)| Val::new(super::shapes::transform(*m, &n.at), n.at.clone()))
            .collect();
        if uses.is_empty() {
            continue;
        }
        for placed in shapes {
            if let Some(mut o) = place(&b, placed, &mut materials, &mut lights_made, scale, ctx)? {
                o.name = format!("{name}/{}", o.name);
                o.instances = Some(Val::new(uses.clone(), def_at.clone()));
                objects.push(o);
            }
        }
    }
    let mut lights = std::mem::take(&mut b.lights);
    for l in &mut lights {
        l.intensity.v *= scale;
    }
    if let Some(bg) = b.background.take() {
        render.background = Val::new(bg.v * scale, bg.at);
    }
    Ok(SceneDesc { render, camera, textures: std::mem::take(&mut b.materials.textures), materials, objects, lights })
}

/// A shape with its material resolved; `None` for a shape of the
/// `interface` material (no surface without media).
fn place(
    b: &Builder,
    p: Placed,
    materials: &mut Vec<MaterialDesc>,
    lights_made: &mut usize,
    scale: f32,
    ctx: &mut Ctx,
) -> Res<Option<ObjectDesc>> {
    let index = match &p.material {
        MatRef::Index(i) => *i,
        MatRef::Named(n) => match b.materials.named.get(&n.v) {
            Some(&i) => i,
            None => {
                let mut names: Vec<&str> = b.materials.named.keys().map(String::as_str).collect();
                names.sort_unstable();
                return Err(Problem::new(
                    ErrorKind::Undefined {
                        what: "material".into(),
                        name: n.v.clone(),
                        context: format!("`NamedMaterial` of {}", p.object.name),
                    },
                    n.at.clone(),
                )
                .hint(hint::did_you_mean(&n.v, names.iter().copied()).unwrap_or_else(|| {
                    if names.is_empty() {
                        "no named materials are defined (`MakeNamedMaterial`)".into()
                    } else {
                        format!("defined: {}", hint::list(names.iter().copied()))
                    }
                })));
            }
        },
    };
    let Some(m) = &b.materials.list[index].desc else {
        if p.area.is_some() {
            ctx.notes
                .add("area light on an `interface` shape ignored (as pbrt-v4 ignores it)".into(), p.object.at.clone());
        }
        return Ok(None);
    };
    let mut o = p.object;
    match &p.area {
        None => o.material = Some(Val::new(m.name.clone(), o.at.clone())),
        Some(area) => {
            let mut copy = m.clone();
            copy.name = format!("{} (light {})", m.name, *lights_made);
            copy.emission = Some(Val::new(area.radiance.v * scale, area.radiance.at.clone()));
            copy.emission_two_sided = area.two_sided;
            copy.at = area.at.clone();
            *lights_made += 1;
            o.material = Some(Val::new(copy.name.clone(), o.at.clone()));
            materials.push(copy);
        }
    }
    Ok(Some(o))
}
