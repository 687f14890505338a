//! The TOML front end: Prism's native scene format → the scene description.
//!
//! Only syntax, keys, types and enumerated strings are checked here; the build
//! step checks values, names and geometry, so every input format is validated
//! alike.

mod lights;
mod materials;
mod objects;
pub(crate) mod reader;
pub(crate) mod write;

use crate::description::{
    CameraDesc, LightDesc, MaterialDesc, ObjectDesc, ProjectionDesc, RenderDesc, SceneDesc, TextureDesc, Val,
};
use crate::error::{At, ErrorKind, Problem, Res, io_reason};
use crate::source::{FileId, SourceFile, SourceMap, Span};
use prism::{Settings, Vec3};
use reader::{Field, Table};
use std::path::{Path, PathBuf};
use toml::de::DeTable;

/// The keys of a scene file's top level.
const TOP_KEYS: &[&str] = &["include", "render", "camera", "textures", "materials", "objects", "lights"];

/// Includes nest at most this deep (a guard; cycles are refused by name).
const MAX_INCLUDE_DEPTH: usize = 32;

/// Parses the scene file (the source map's root) and the files it includes.
///
/// `include = "FILE"` or `include = ["A", "B"]` at the top of a file reads
/// other scene files, paths relative to the including file. Each file's
/// includes come first, in order, then its own tables: objects and lights
/// are appended, named textures and materials must be unique across all the
/// files, and `[render]` and `[camera]` may be given by one file only. Paths
/// written in a file (textures, meshes) are relative to that file.
pub(crate) fn parse(sources: &mut SourceMap) -> Res<SceneDesc> {
    let mut parts = Parts::default();
    let root = sources.root();
    // The files being read, outermost first, for cycles: the scene file (when
    // it is a file) and each include down to the one being read.
    let f = sources.get(root);
    let own = Path::new(&f.name).file_name().map(|n| f.dir.join(n));
    let mut chain: Vec<PathBuf> = own.and_then(|p| std::fs::canonicalize(p).ok()).into_iter().collect();
    parse_file(sources, root, &mut parts, &mut chain)?;
    let render = parts.render.map_or_else(|| render_defaults(At::Nowhere), |(r, _)| r);
    let Some((camera, _)) = parts.camera else {
        return Err(Problem::new(
            ErrorKind::MissingKey { key: "camera".into(), context: "the scene file".into() },
            At::Nowhere,
        )
        .hint("add a `[camera]` table with `eye` and `look_at`"));
    };
    Ok(SceneDesc {
        render,
        camera,
        textures: parts.textures,
        materials: parts.materials,
        objects: parts.objects,
        lights: parts.lights,
    })
}

/// What the files read so far give.
#[derive(Default)]
struct Parts {
    render: Option<(RenderDesc, At)>,
    camera: Option<(CameraDesc, At)>,
    textures: Vec<TextureDesc>,
    materials: Vec<MaterialDesc>,
    objects: Vec<ObjectDesc>,
    lights: Vec<LightDesc>,
}

/// Parses file `id` into `parts`, its includes first; `chain` holds the
/// canonical paths of the files being read, `id` last, for cycles.
fn parse_file(sources: &mut SourceMap, id: FileId, parts: &mut Parts, chain: &mut Vec<PathBuf>) -> Res<()> {
    let text = sources.get(id).text.clone();
    let doc = DeTable::parse(&text).map_err(|e| syntax(&text, id, &e))?;
    let root = Table::root(&doc, id);
    root.allow(TOP_KEYS, |_| None)?;
    for inc in includes(&root)? {
        include(sources, &inc, parts, chain)?;
    }
    let once = |what: &str, first: Option<&At>, at: At| -> Res<()> {
        match first {
            Some(first) => Err(Problem::new(
                ErrorKind::Conflict(format!("`[{what}]` is given twice: once in an included file")),
                at,
            )
            .hint(format!("give `[{what}]` in one file only (the first is at {})", describe_at(sources, first)))),
            None => Ok(()),
        }
    };
    if let Some(f) = root.get("render") {
        let t = Table::of(&f, "[render]")?;
        once("render", parts.render.as_ref().map(|r| &r.1), t.at())?;
        parts.render = Some((render(&t)?, t.at()));
    }
    if let Some(f) = root.get("camera") {
        let t = Table::of(&f, "[camera]")?;
        once("camera", parts.camera.as_ref().map(|c| &c.1), t.at())?;
        parts.camera = Some((camera(&t)?, t.at()));
    }
    let suffix = if id == sources.root() { String::new() } else { format!(" in {}", sources.get(id).name) };
    let textures = named(&root, "textures", "[textures.NAME]", materials::texture)?;
    unique("texture", &parts.textures, &textures, |t| (&t.name, &t.at), sources)?;
    parts.textures.extend(textures);
    let mats = named(&root, "materials", "[materials.NAME]", materials::material)?;
    unique("material", &parts.materials, &mats, |m| (&m.name, &m.at), sources)?;
    parts.materials.extend(mats);
    let first = parts.objects.len();
    parts.objects.extend(listed(&root, "objects", |i, f| objects::object(first + i, &suffix, f))?);
    let first = parts.lights.len();
    parts.lights.extend(listed(&root, "lights", |i, f| lights::light(first + i, f))?);
    Ok(())
}

/// The `include` key: one path or a list of them.
fn includes(root: &Table) -> Res<Vec<Val<String>>> {
    let Some(f) = root.get("include") else { return Ok(Vec::new()) };
    if let Ok(one) = reader::string(&f) {
        return Ok(vec![Val::new(one, f.at())]);
    }
    let items = f
        .elements("a file name or an array of file names")
        .map_err(|_| f.wrong("a file name or an array of file names"))?;
    items.iter().map(|e| Ok(Val::new(reader::string(e)?, e.at()))).collect()
}

/// Reads and parses one included file.
fn include(sources: &mut SourceMap, inc: &Val<String>, parts: &mut Parts, chain: &mut Vec<PathBuf>) -> Res<()> {
    let At::Src(span) = &inc.at else { unreachable!("includes are written in files") };
    let from = sources.get(span.file);
    let path = from.dir.join(&inc.v);
    let name = path.to_string_lossy().into_owned();
    let fail = |reason: String| {
        Problem::new(ErrorKind::ReadFile { path: name.clone(), reason }, inc.at.clone())
            .hint("included files are relative to the file that includes them")
    };
    let canonical = std::fs::canonicalize(&path).map_err(|e| fail(io_reason(&e)))?;
    if let Some(i) = chain.iter().position(|c| *c == canonical) {
        let n = chain.len() - i;
        return Err(Problem::new(
            ErrorKind::Conflict(format!(
                "`{}` includes itself (through {n} include{})",
                inc.v,
                if n == 1 { "" } else { "s" }
            )),
            inc.at.clone(),
        )
        .hint("a file may be included by many, but never by itself or by a file it includes"));
    }
    if chain.len() > MAX_INCLUDE_DEPTH {
        return Err(Problem::new(
            ErrorKind::Conflict(format!("includes nest deeper than {MAX_INCLUDE_DEPTH} files")),
            inc.at.clone(),
        ));
    }
    let bytes = std::fs::read(&path).map_err(|e| fail(io_reason(&e)))?;
    let text = String::from_utf8(bytes).map_err(|_| fail("it is not UTF-8 text".into()))?;
    let dir = path.parent().map(PathBuf::from).unwrap_or_default();
    let child = sources.add(SourceFile { name, text, dir, included_from: Some(span.clone()) });
    chain.push(canonical);
    let r = parse_file(sources, child, parts, chain);
    chain.pop();
    r
}

/// Refuses a name `new` defines that `old` (from other files) or `new`
/// itself already defines.
fn unique<'a, T>(
    what: &str,
    old: &'a [T],
    new: &'a [T],
    key: impl Fn(&'a T) -> (&'a String, &'a At),
    sources: &SourceMap,
) -> Res<()> {
    for n in new {
        let (name, at) = key(n);
        if let Some(o) = old.iter().find(|o| key(o).0 == name) {
            return Err(Problem::new(ErrorKind::Conflict(format!("{what} `{name}` is defined twice")), at.clone())
                .hint(format!("the first is at {}; give each {what} its own name", describe_at(sources, key(o).1))));
        }
    }
    Ok(())
}

/// `FILE:LINE:COL` of a place, for hints.
fn describe_at(sources: &SourceMap, at: &At) -> String {
    match at {
        At::Src(span) => {
            let (file, line, col) = crate::error::position(sources, span);
            format!("{file}:{line}:{col}")
        }
        _ => sources.get(sources.root()).name.clone(),
    }
}

fn syntax(src: &str, file: FileId, e: &toml::de::Error) -> Problem {
    let mut msg = e.message().trim_end().to_owned();
    let at = match e.span() {
        Some(span) => {
            if msg == "duplicate key"
                && let Some(key) = src.get(span.clone())
            {
                msg = format!("duplicate key `{key}`");
            }
            At::Src(Span { file, range: span })
        }
        // Without a place: the file itself (the scene file's name is where
        // a place-less error is reported; an included file needs its own).
        None if file.0 == 0 => At::Nowhere,
        None => At::Src(Span { file, range: 0..0 }),
    };
    Problem::new(ErrorKind::Syntax { format: "TOML", message: msg }, at)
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
            let field = Field { node, key: format!("{key}.{}", name.get_ref()), ctx: &outer.ctx, file: outer.file };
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
        splat: Val::new(d.splat, at.clone()),
        rr_depth: Val::new(d.rr_depth.into(), at.clone()),
        clamp: Val::new(d.clamp, at.clone()),
        light_selection: prism::LightSelection::Power,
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
            "splat",
            "rr_depth",
            "clamp",
            "light_selection",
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
        splat: t.opt("splat", reader::boolean)?.unwrap_or(d.splat),
        rr_depth: int("rr_depth", d.rr_depth)?,
        clamp: t.opt("clamp", reader::number)?.unwrap_or(d.clamp),
        light_selection: t.or("light_selection", d.light_selection, reader::named)?.v,
    })
}

#[derive(Clone, Copy, PartialEq)]
enum Proj {
    Perspective,
    Orthographic,
}

fn camera(t: &Table) -> Res<CameraDesc> {
    if t.has("file") {
        return file_camera(t);
    }
    t.allow(
        &["projection", "eye", "look_at", "up", "fov", "height", "fov_axis", "aperture", "focus_distance", "mirror"],
        |_| None,
    )?;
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
            t.src(span),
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
        mirror: t.or("mirror", false, reader::boolean)?.v,
        fov_axis: t
            .or("fov_axis", crate::description::FovAxis::Vertical, |f| {
                reader::choice(f, "fov axis", crate::description::FovAxis::NAMES)
            })?
            .v,
        file: None,
    })
}

/// A `[camera]` that a model file places (`file`, `name`): the view keys
/// come from the file, so only the lens and `mirror` may be given.
fn file_camera(t: &Table) -> Res<CameraDesc> {
    for key in ["eye", "look_at", "up", "fov", "height", "projection", "fov_axis"] {
        if let Some(span) = t.key_span(key) {
            return Err(Problem::new(
                ErrorKind::Conflict(format!("{} has both `file` and `{key}`", t.ctx)),
                t.src(span),
            )
            .hint("the file's camera gives the eye, the view and the projection; remove `file` to set them here"));
        }
    }
    t.allow(&["file", "name", "aperture", "focus_distance", "mirror"], |_| None)?;
    let at = t.at();
    let here = |v| Val::new(v, at.clone());
    Ok(CameraDesc {
        eye: here(Vec3::ZERO),
        look_at: here(Vec3::NEG_Z),
        up: here(Vec3::Y),
        projection: ProjectionDesc::Perspective { fov: Val::new(40.0, at.clone()) },
        aperture: t.or("aperture", 0.0, reader::number)?,
        focus_distance: t.opt("focus_distance", reader::number)?,
        mirror: t.or("mirror", false, reader::boolean)?.v,
        fov_axis: crate::description::FovAxis::Vertical,
        file: Some(crate::description::FileCameraDesc {
            file: t.req("file", reader::string)?,
            name: t.opt("name", reader::string)?,
        }),
        at: at.clone(),
    })
}
