//! The native TOML format → scene description.
//!
//! Only syntax, keys, types and enumerated strings are checked here; the build
//! step checks values, names and geometry, so every input format is validated
//! alike.

mod lights;
mod looks;
mod objects;

use crate::describe::{CameraDesc, ProjectionDesc, RenderDesc, SceneDesc, Val};
use crate::error::{At, ErrorKind, Problem, Res};
use crate::reader::{self, Field, Table};
use prism::{Settings, Vec3};
use toml::de::DeTable;

/// Parses a whole scene file.
pub(crate) fn parse(src: &str) -> Res<SceneDesc> {
    let doc = DeTable::parse(src).map_err(|e| syntax(src, &e))?;
    let root = Table::root(&doc);
    root.allow(&["render", "camera", "textures", "materials", "objects", "lights"], |_| None)?;
    let render = match root.get("render") {
        Some(f) => render(&Table::of(&f, "[render]")?)?,
        None => render_defaults(At::Nowhere),
    };
    let camera = match root.get("camera") {
        Some(f) => camera(&Table::of(&f, "[camera]")?)?,
        None => {
            return Err(Problem::new(
                ErrorKind::MissingKey { key: "camera".into(), context: root.ctx.clone() },
                At::Nowhere,
            )
            .hint("add a `[camera]` table with `eye` and `look_at`"));
        }
    };
    Ok(SceneDesc {
        render,
        camera,
        textures: named(&root, "textures", "[textures.NAME]", looks::texture)?,
        materials: named(&root, "materials", "[materials.NAME]", looks::material)?,
        objects: listed(&root, "objects", objects::object)?,
        lights: listed(&root, "lights", lights::light)?,
    })
}

fn syntax(src: &str, e: &toml::de::Error) -> Problem {
    let mut msg = e.message().trim_end().to_owned();
    let at = match e.span() {
        Some(span) => {
            if msg == "duplicate key"
                && let Some(key) = src.get(span.clone())
            {
                msg = format!("duplicate key `{key}`");
            }
            At::Src(span)
        }
        None => At::Nowhere,
    };
    Problem::new(ErrorKind::Syntax(msg), at)
}

/// `[KEY.NAME]` tables, each read by `read(name, table)`, in written order.
fn named<T>(root: &Table, key: &str, shape: &str, read: impl Fn(&str, &Table) -> Res<T>) -> Res<Vec<T>> {
    let Some(f) = root.get(key) else {
        return Ok(Vec::new());
    };
    let expected = format!("a table of named {key} ({shape})");
    let outer = Table::of(&f, format!("`{key}`")).map_err(|_| f.wrong(&expected))?;
    let singular = key.trim_end_matches('s');
    outer
        .entries()
        .into_iter()
        .map(|(name, node)| {
            let field = Field { node, key: format!("{key}.{}", name.get_ref()), ctx: &outer.ctx };
            let t = Table::of(&field, format!("{singular} `{}`", name.get_ref()))?;
            read(name.get_ref(), &t)
        })
        .collect()
}

/// `[[KEY]]` elements, each read by `read(index, field)`.
fn listed<T>(root: &Table, key: &str, read: impl Fn(usize, &Field) -> Res<T>) -> Res<Vec<T>> {
    let Some(f) = root.get(key) else {
        return Ok(Vec::new());
    };
    f.elements(&format!("an array of tables ([[{key}]])"))?.iter().enumerate().map(|(i, e)| read(i, e)).collect()
}

fn render_defaults(at: At) -> RenderDesc {
    let d = Settings::default();
    let v = |x| Val::new(x, at.clone());
    RenderDesc {
        at: at.clone(),
        width: v(d.width.into()),
        height: v(d.height.into()),
        spp: v(d.spp.into()),
        max_depth: v(d.max_depth.into()),
        integrator: Val::new(d.integrator, at.clone()),
        background: Val::new(Vec3::ZERO, at.clone()),
        ambient: Val::new(Vec3::ONE, at.clone()),
        threshold: Val::new(d.threshold, at.clone()),
        seed: Val::new(d.seed, at.clone()),
        pattern: d.pattern,
        filter: d.filter,
        filter_stddev: Val::new(0.5, at.clone()),
        rr_depth: Val::new(d.rr_depth.into(), at.clone()),
        clamp: Val::new(d.clamp, at.clone()),
    }
}

fn render(t: &Table) -> Res<RenderDesc> {
    t.allow(
        &[
            "width",
            "height",
            "spp",
            "max_depth",
            "integrator",
            "background",
            "ambient",
            "threshold",
            "seed",
            "sampling",
            "filter",
            "filter_stddev",
            "rr_depth",
            "clamp",
        ],
        |_| None,
    )?;
    let d = render_defaults(t.at());
    let int = |key: &str, default: Val<i64>| Ok(t.opt(key, reader::integer)?.unwrap_or(default));
    let seed = match t.opt("seed", reader::integer)? {
        None => d.seed,
        Some(Val { v, at }) => match u64::try_from(v) {
            Ok(s) => Val::new(s, at),
            Err(_) => {
                return Err(Problem::new(
                    ErrorKind::OutOfRange(format!("`seed` in [render] must be >= 0, found {v}")),
                    at,
                ));
            }
        },
    };
    Ok(RenderDesc {
        at: t.at(),
        width: int("width", d.width)?,
        height: int("height", d.height)?,
        spp: int("spp", d.spp)?,
        max_depth: int("max_depth", d.max_depth)?,
        integrator: t.opt("integrator", reader::named)?.unwrap_or(d.integrator),
        background: t.opt("background", reader::color)?.unwrap_or(d.background),
        ambient: t.opt("ambient", reader::color)?.unwrap_or(d.ambient),
        threshold: t.opt("threshold", reader::number)?.unwrap_or(d.threshold),
        seed,
        pattern: t.or("sampling", d.pattern, reader::named)?.v,
        filter: t.or("filter", d.filter, reader::named)?.v,
        filter_stddev: t.opt("filter_stddev", reader::number)?.unwrap_or(d.filter_stddev),
        rr_depth: int("rr_depth", d.rr_depth)?,
        clamp: t.opt("clamp", reader::number)?.unwrap_or(d.clamp),
    })
}

#[derive(Clone, Copy, PartialEq)]
enum Proj {
    Perspective,
    Orthographic,
}

fn camera(t: &Table) -> Res<CameraDesc> {
    t.allow(&["projection", "eye", "look_at", "up", "fov", "height", "aperture", "focus_distance"], |_| None)?;
    let proj = t
        .or("projection", Proj::Perspective, |f| {
            reader::choice(f, "projection", &[("perspective", Proj::Perspective), ("orthographic", Proj::Orthographic)])
        })?
        .v;
    let (own, other, hint) = match proj {
        Proj::Perspective => ("fov", "height", "`height` sizes an orthographic view; a perspective camera takes `fov`"),
        Proj::Orthographic => {
            ("height", "fov", "`fov` is for perspective cameras; an orthographic camera takes `height`")
        }
    };
    if let Some(span) = t.key_span(other) {
        let name = if proj == Proj::Perspective { "a perspective" } else { "an orthographic" };
        return Err(Problem::new(
            ErrorKind::Conflict(format!("`{other}` does not apply to {name} camera")),
            At::Src(span),
        )
        .hint(hint));
    }
    let size = t.or(own, if proj == Proj::Perspective { 40.0 } else { 2.0 }, reader::number)?;
    Ok(CameraDesc {
        at: t.at(),
        eye: t.req("eye", reader::vec3)?,
        look_at: t.req("look_at", reader::vec3)?,
        up: t.or("up", Vec3::Y, reader::vec3)?,
        projection: match proj {
            Proj::Perspective => ProjectionDesc::Perspective { fov: size },
            Proj::Orthographic => ProjectionDesc::Orthographic { height: size },
        },
        aperture: t.or("aperture", 0.0, reader::number)?,
        focus_distance: t.opt("focus_distance", reader::number)?,
    })
}
