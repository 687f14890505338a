//! The Mitsuba 3 XML front end (`docs/mitsuba.md`): Mitsuba's scene files,
//! read as Mitsuba 3's `scalar_rgb` variant reads them, into the scene
//! description.
//!
//! Two passes, as in Mitsuba: [`xml`] reads the files into a tree of plugins
//! (defaults, includes, references, typed properties, spectra in RGB), then
//! the plugin pass ([`scene`], [`shapes`], [`bsdfs`]) turns each plugin into
//! description values with Mitsuba's defaults. A property a plugin does not
//! read is an error, as it is in Mitsuba; a plugin or feature Prism does not
//! render is an `unsupported` error naming it, or with `--lenient` the
//! nearest thing Prism renders and one warning per kind.

mod bsdfs;
mod metals;
mod plugin;
mod scene;
mod shapes;
mod textures;
mod values;
mod xml;

use crate::description::{SceneDesc, Val};
use crate::error::{At, ErrorKind, Problem, Res};
use crate::format::{Options, Parsed};
use crate::source::SourceMap;
use plugin::Ctx;
use std::cell::RefCell;
use std::path::{Component, Path, PathBuf};
use xml::Tag;

pub(crate) fn parse(sources: &mut SourceMap, opts: &Options) -> Res<Parsed> {
    let tree = xml::read(sources, opts.defines)?;
    let dirs: Vec<PathBuf> = sources.files().iter().map(|f| f.dir.clone()).collect();
    let cx = Ctx { tree: &tree, lenient: opts.lenient, notes: RefCell::new(tree.notes.clone()), dirs };
    let mut render = scene::render_defaults(At::Nowhere);
    let mut camera = None;
    let mut looks = bsdfs::Looks::default();
    let mut shapes = shapes::Shapes::new();
    let mut lights = Vec::new();
    let mut integrated = false;
    for child in &tree.nodes[0].children {
        child.used.set(true);
        let p = cx.plugin(child.node);
        match p.node.tag {
            Tag::Sensor if camera.is_some() => cx.note("only the first `<sensor>` is rendered".into()),
            Tag::Sensor => camera = Some(scene::sensor(p, &mut render)?),
            Tag::Integrator if integrated => {
                return Err(Problem::new(
                    ErrorKind::Conflict("the scene has two integrators".into()),
                    child.at.clone(),
                ));
            }
            Tag::Integrator => {
                integrated = true;
                scene::integrator(p, &mut render)?;
            }
            Tag::Shape => shapes.top(p, &mut looks)?,
            // An area emitter with an id is attached by reference to shapes.
            Tag::Emitter if p.kind() == "area" && p.node.id.is_some() => {}
            Tag::Emitter if p.kind() == "area" => {
                return Err(Problem::new(
                    ErrorKind::Conflict("an `area` emitter must be inside a `<shape>`".into()),
                    child.at.clone(),
                ));
            }
            Tag::Emitter => scene::emitter(p, &mut render, &mut lights, &mut looks)?,
            // Named BSDFs and textures are made where they are used.
            Tag::Bsdf | Tag::Texture => {}
            Tag::Medium | Tag::Phase | Tag::Volume => {
                return Err(Problem::new(
                    ErrorKind::Unsupported(format!("participating media (`<{}>`)", p.node.tag.name())),
                    child.at.clone(),
                ));
            }
            Tag::Film | Tag::Sampler | Tag::Rfilter | Tag::Scene => {
                return Err(Problem::new(
                    ErrorKind::Conflict(format!("a `<{}>` belongs inside a `<sensor>`", p.node.tag.name())),
                    child.at.clone(),
                ));
            }
        }
    }
    let camera = camera.ok_or_else(|| {
        Problem::new(ErrorKind::MissingKey { key: "sensor".into(), context: "the scene".into() }, At::Nowhere)
            .hint("add a `<sensor type=\"perspective\">` with a `to_world` transform")
    })?;
    let desc = SceneDesc {
        render,
        camera,
        textures: looks.textures,
        materials: looks.materials,
        objects: shapes.finish(),
        lights,
    };
    Ok(Parsed { desc, notes: cx.notes.into_inner() })
}

/// A file named in the scene, found in the search folders, as a path
/// relative to the folder of the file that names it (where the build looks).
fn file_path(cx: &Ctx, name: &Val<String>) -> Res<Val<String>> {
    let found = xml::resolve(&cx.tree.search, &name.v).ok_or_else(|| {
        Problem::new(ErrorKind::ReadFile { path: name.v.clone(), reason: "no such file".into() }, name.at.clone())
            .hint(xml::searched_hint(&cx.tree.search))
    })?;
    let from = match &name.at {
        At::Src(s) => cx.dirs[s.file.0 as usize].clone(),
        _ => cx.dirs[0].clone(),
    };
    Ok(Val::new(relative(&from, &found).to_string_lossy().into_owned(), name.at.clone()))
}

/// `to` as a path relative to the folder `from` (both made absolute and
/// `..`-resolved lexically first).
pub(crate) fn relative(from: &Path, to: &Path) -> PathBuf {
    let parts = |p: &Path| -> Vec<std::ffi::OsString> {
        let p = if p.as_os_str().is_empty() { Path::new(".") } else { p };
        let p = std::path::absolute(p).unwrap_or_else(|_| p.to_owned());
        let mut out: Vec<std::ffi::OsString> = Vec::new();
        for c in p.components() {
            match c {
                Component::CurDir => {}
                Component::ParentDir => {
                    out.pop();
                }
                c => out.push(c.as_os_str().to_owned()),
            }
        }
        out
    };
    let (f, t) = (parts(from), parts(to));
    let common = f.iter().zip(&t).take_while(|(a, b)| a == b).count();
    let mut out = PathBuf::new();
    for _ in common..f.len() {
        out.push("..");
    }
    for c in &t[common..] {
        out.push(c);
    }
    out
}
