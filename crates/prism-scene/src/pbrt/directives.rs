//! The directives of a pbrt-v4 file in order: the graphics state and its
//! stack, the current transformation matrix (CTM), `Include` and `Import`,
//! object instancing; the directives that describe things are handed to
//! `options`, `shapes`, `materials` and `lights`.
//!
//! As pbrt-v4's `BasicSceneBuilder`: transform directives post-multiply the
//! CTM (`Translate` moves the object before the transforms written above it
//! do), `Transform` and `ConcatTransform` take a column-major matrix,
//! `AttributeBegin` pushes the whole graphics state (CTM, material, area
//! light, orientation, `Attribute` parameters), `WorldBegin` resets the CTM,
//! and the CTM at `Camera` is the world-to-camera transform.

use super::lexer::{Input, Tok, Token, syntax};
use super::params::{Param, ParamSet, parse_list};
use super::{Ctx, finish, lights, materials, options, shapes, textures, transforms};
use crate::description::{LightDesc, SceneDesc, Val};
use crate::error::{At, ErrorKind, Problem, Res, io_reason};
use crate::hint;
use crate::source::{FileId, SourceFile, SourceMap};
use prism::Vec3;
use prism::math::Mat4;
use std::collections::HashMap;
use std::path::PathBuf;
use std::rc::Rc;

/// Includes and imports nest at most this deep (cycles are refused by name).
const MAX_DEPTH: usize = 32;

/// Every directive of pbrt-v4's format, for "did you mean".
const DIRECTIVES: &[&str] = &[
    "Accelerator",
    "ActiveTransform",
    "AreaLightSource",
    "Attribute",
    "AttributeBegin",
    "AttributeEnd",
    "Camera",
    "ColorSpace",
    "ConcatTransform",
    "CoordinateSystem",
    "CoordSysTransform",
    "Film",
    "Identity",
    "Import",
    "Include",
    "Integrator",
    "LightSource",
    "LookAt",
    "MakeNamedMaterial",
    "MakeNamedMedium",
    "Material",
    "MediumInterface",
    "NamedMaterial",
    "ObjectBegin",
    "ObjectEnd",
    "ObjectInstance",
    "Option",
    "PixelFilter",
    "ReverseOrientation",
    "Rotate",
    "Sampler",
    "Scale",
    "Shape",
    "Texture",
    "Transform",
    "TransformBegin",
    "TransformEnd",
    "TransformTimes",
    "Translate",
    "WorldBegin",
];

/// `Attribute` targets, in the order of [`Gs::attrs`].
pub(super) const TARGETS: [&str; 5] = ["shape", "light", "material", "medium", "texture"];

/// The material shapes get: one made by `Material` (an index of
/// [`materials::Materials`]) or a name given to `NamedMaterial`.
#[derive(Clone, Debug)]
pub(super) enum MatRef {
    Index(usize),
    Named(Val<String>),
}

/// An `AreaLightSource "diffuse"`: what the shapes after it emit.
#[derive(Clone, Debug)]
pub(super) struct AreaLight {
    pub radiance: Val<Vec3>,
    pub two_sided: bool,
    pub at: At,
}

/// The graphics state that `AttributeBegin` saves and `AttributeEnd` restores.
#[derive(Clone, Debug)]
pub(super) struct Gs {
    /// Object to world (world to camera before `WorldBegin`).
    pub ctm: Mat4,
    pub reverse: bool,
    pub material: MatRef,
    pub area: Option<Rc<AreaLight>>,
    /// `Attribute` parameters per target ([`TARGETS`]).
    pub attrs: Rc<[Vec<Param>; 5]>,
    /// `ActiveTransform`: whether transforms apply to the start (0) and end
    /// (1) of the shutter interval.
    pub active: [bool; 2],
}

/// Everything read so far.
pub(super) struct Builder {
    pub world: bool,
    pub gs: Gs,
    /// Pushed states, with the `AttributeBegin` or `ObjectBegin` that pushed them.
    stack: Vec<(Gs, Token, bool)>,
    pub named_cs: HashMap<String, Mat4>,
    pub options: options::Pending,
    pub materials: materials::Materials,
    pub shapes: Vec<shapes::Placed>,
    pub lights: Vec<LightDesc>,
    /// A constant `infinite` light: the background radiance.
    pub background: Option<Val<Vec3>>,
    /// The `ObjectBegin` being defined, with its shapes so far.
    pub instance: Option<(String, At, Vec<shapes::Placed>)>,
    /// Object definitions in order: name, where, shapes.
    pub definitions: Vec<(String, At, Vec<shapes::Placed>)>,
    /// `ObjectInstance` uses: name and the CTM.
    pub uses: Vec<(Val<String>, Mat4)>,
    /// Canonical path of every file read, for include cycles.
    canonical: HashMap<FileId, PathBuf>,
    /// Files open in the inputs of enclosing `Import`s.
    outer: Vec<FileId>,
}

/// Parses the scene file and its includes into the description.
pub(super) fn parse(sources: &mut SourceMap, ctx: &mut Ctx) -> Res<SceneDesc> {
    let root = sources.root();
    let f = sources.get(root);
    let own = std::path::Path::new(&f.name).file_name().map(|n| f.dir.join(n));
    let mut canonical = HashMap::new();
    if let Some(p) = own.and_then(|p| std::fs::canonicalize(p).ok()) {
        canonical.insert(root, p);
    }
    let mut b = Builder {
        world: false,
        gs: Gs {
            ctm: Mat4::IDENTITY,
            reverse: false,
            material: MatRef::Index(materials::DEFAULT),
            area: None,
            attrs: Rc::new(Default::default()),
            active: [true, true],
        },
        stack: Vec::new(),
        named_cs: HashMap::new(),
        options: options::Pending::default(),
        materials: materials::Materials::new(),
        shapes: Vec::new(),
        lights: Vec::new(),
        background: None,
        instance: None,
        definitions: Vec::new(),
        uses: Vec::new(),
        canonical,
        outer: Vec::new(),
    };
    let mut input = Input::new(root);
    b.run(&mut input, sources, ctx)?;
    if let Some((_, t, object)) = b.stack.last() {
        let what = if *object { "ObjectBegin" } else { "AttributeBegin" };
        return Err(syntax(
            format!("this `{what}` has no `{}`", if *object { "ObjectEnd" } else { "AttributeEnd" }),
            t.at(),
        ));
    }
    if !b.world {
        return Err(syntax("the scene has no `WorldBegin`", At::Nowhere)
            .hint("a pbrt scene sets the camera and film, then describes the world after `WorldBegin`"));
    }
    finish::finish(b, sources, ctx)
}

impl Builder {
    /// Reads directives from `input` to its end.
    fn run(&mut self, input: &mut Input, sources: &mut SourceMap, ctx: &mut Ctx) -> Res<()> {
        while let Some(t) = input.next(sources)? {
            if t.tok != Tok::Word {
                return Err(syntax(format!("expected a directive, found {}", t.describe(sources)), t.at())
                    .hint("a directive such as `Shape` or `WorldBegin` starts each statement"));
            }
            let name = t.text(sources).to_owned();
            self.directive(&name, &t, input, sources, ctx)?;
        }
        Ok(())
    }

    fn directive(
        &mut self,
        name: &str,
        t: &Token,
        input: &mut Input,
        sources: &mut SourceMap,
        ctx: &mut Ctx,
    ) -> Res<()> {
        let at = t.at();
        match name {
            "Translate" => {
                let v = transforms::numbers::<3>(input, sources, t)?;
                self.transform(transforms::translate(v), ctx, &at)?;
            }
            "Scale" => {
                let v = transforms::numbers::<3>(input, sources, t)?;
                self.transform(transforms::scale(v), ctx, &at)?;
            }
            "Rotate" => {
                let v = transforms::numbers::<4>(input, sources, t)?;
                let Some(axis) = Vec3::new(v[1], v[2], v[3]).try_normalize() else {
                    return Err(Problem::new(ErrorKind::Transform("the axis of `Rotate` is zero".into()), at));
                };
                self.transform(transforms::rotate(v[0], axis), ctx, &at)?;
            }
            "LookAt" => {
                let v = transforms::numbers::<9>(input, sources, t)?;
                let m = transforms::look_at(&v).map_err(|m| Problem::new(ErrorKind::Transform(m), at.clone()))?;
                self.transform(m, ctx, &at)?;
            }
            "Transform" | "ConcatTransform" => {
                let m = transforms::matrix(input, sources, t)?;
                if name == "Transform" {
                    self.set_ctm(m, ctx, &at)?;
                } else {
                    self.transform(m, ctx, &at)?;
                }
            }
            "Identity" => self.set_ctm(Mat4::IDENTITY, ctx, &at)?,
            "CoordinateSystem" => {
                let n = string(input, sources, t, "a coordinate system name")?;
                self.named_cs.insert(n.v, self.gs.ctm);
            }
            "CoordSysTransform" => {
                let n = string(input, sources, t, "a coordinate system name")?;
                match self.named_cs.get(&n.v) {
                    Some(m) => self.gs.ctm = *m,
                    None => {
                        let mut names: Vec<&str> = self.named_cs.keys().map(String::as_str).collect();
                        names.sort_unstable();
                        let p = Problem::new(
                            ErrorKind::Undefined {
                                what: "coordinate system".into(),
                                name: n.v.clone(),
                                context: "`CoordSysTransform`".into(),
                            },
                            n.at.clone(),
                        )
                        .hint(hint::did_you_mean(&n.v, names.iter().copied()).unwrap_or_else(|| {
                            format!("defined: {} (`CoordinateSystem` names one)", hint::list(names.iter().copied()))
                        }));
                        if !ctx.lenient {
                            return Err(p);
                        }
                        ctx.notes.add(format!("ignored `CoordSysTransform` of undefined `{}`", n.v), n.at);
                    }
                }
            }
            "ActiveTransform" => {
                let w = input.require(sources, "`All`, `StartTime` or `EndTime`", t)?;
                self.gs.active = match w.text(sources) {
                    "All" => [true, true],
                    "StartTime" => [true, false],
                    "EndTime" => [false, true],
                    _ => {
                        return Err(syntax(
                            format!(
                                "`ActiveTransform` takes `All`, `StartTime` or `EndTime`, found {}",
                                w.describe(sources)
                            ),
                            w.at(),
                        ));
                    }
                };
            }
            "TransformTimes" => {
                self.options_only(name, &at)?;
                transforms::numbers::<2>(input, sources, t)?;
            }
            "ReverseOrientation" => {
                self.world_only(name, &at)?;
                self.gs.reverse = !self.gs.reverse;
            }
            "AttributeBegin" | "TransformBegin" => {
                self.world_only(name, &at)?;
                self.stack.push((self.gs.clone(), t.clone(), false));
            }
            "AttributeEnd" | "TransformEnd" => {
                self.world_only(name, &at)?;
                match self.stack.last() {
                    Some((_, open, true)) => {
                        return Err(syntax(
                            format!("`{name}` closes the `ObjectBegin` at {}", describe(sources, &open.at())),
                            at,
                        )
                        .hint("close the object with `ObjectEnd` first"));
                    }
                    Some(_) => self.gs = self.stack.pop().expect("just seen").0,
                    None if ctx.lenient => ctx.notes.add(format!("ignored `{name}` without a matching begin"), at),
                    None => return Err(syntax(format!("`{name}` without a matching `AttributeBegin`"), at)),
                }
            }
            "Attribute" => {
                let target = string(input, sources, t, "an attribute target")?;
                let params = parse_list(input, sources, "`Attribute`")?;
                let Some(i) = TARGETS.iter().position(|x| *x == target.v) else {
                    return Err(Problem::new(
                        ErrorKind::UnknownValue { what: "attribute target".into(), value: target.v.clone() },
                        target.at,
                    )
                    .hint(format!("targets: {}", hint::list(TARGETS))));
                };
                let mut attrs = (*self.gs.attrs).clone();
                attrs[i].extend(params);
                self.gs.attrs = Rc::new(attrs);
            }
            "WorldBegin" => {
                self.options_only(name, &at)?;
                self.world = true;
                self.gs.ctm = Mat4::IDENTITY;
                self.gs.active = [true, true];
                self.named_cs.insert("world".into(), Mat4::IDENTITY);
                options::world_begin(self, &at, ctx)?;
            }
            "Camera" | "Film" | "Sampler" | "PixelFilter" | "Integrator" | "Accelerator" => {
                self.options_only(name, &at)?;
                let ty = string(input, sources, t, "a type name")?;
                let params = parse_list(input, sources, &format!("{name} \"{}\"", ty.v))?;
                if name == "Camera" {
                    self.named_cs.insert("camera".into(), self.gs.ctm.inverse());
                }
                options::record(self, name, ty, params, at);
            }
            "ColorSpace" => {
                let n = string(input, sources, t, "a colour space name")?;
                if n.v != "srgb" {
                    ctx.unsupported(
                        format!("colour space `{}` (Prism renders in linear sRGB)", n.v),
                        "rendered as sRGB",
                        &n.at,
                    )?;
                }
            }
            "Option" => {
                let n = string(input, sources, t, "an option name")?;
                let v = input.require(sources, "the option's value", t)?;
                options::option(self, n, &v, sources, ctx)?;
            }
            "Include" | "Import" => {
                let file = string(input, sources, t, "a file name")?;
                if name == "Import" {
                    self.world_only(name, &at)?;
                }
                let id = self.open(&file, input, sources)?;
                if name == "Include" {
                    input.push(id);
                } else {
                    // An import is parsed apart (pbrt-v4 parses it in parallel):
                    // its graphics state does not leak out.
                    let (gs, depth) = (self.gs.clone(), self.stack.len());
                    self.outer.extend(input.files());
                    let mut inner = Input::new(id);
                    self.run(&mut inner, sources, ctx)?;
                    self.outer.truncate(self.outer.len() - input.depth());
                    if let Some((_, open, _)) = self.stack.get(depth) {
                        return Err(syntax("this begin has no end in the imported file", open.at()));
                    }
                    self.gs = gs;
                }
            }
            "Shape" | "LightSource" | "AreaLightSource" | "Material" | "MakeNamedMaterial" | "MakeNamedMedium" => {
                if name != "MakeNamedMedium" {
                    self.world_only(name, &at)?;
                }
                let ty = string(input, sources, t, "a type name")?;
                let ctx_name = format!("{name} \"{}\"", ty.v);
                let own = parse_list(input, sources, &ctx_name)?;
                let target = match name {
                    "Shape" => 0,
                    "LightSource" | "AreaLightSource" => 1,
                    "MakeNamedMedium" => 3,
                    _ => 2,
                };
                let params = ParamSet::new(ctx_name, at.clone(), own, &self.gs.attrs[target]);
                match name {
                    "Shape" => shapes::shape(self, ty, params, ctx)?,
                    "LightSource" => lights::light(self, ty, params, ctx)?,
                    "AreaLightSource" => lights::area_light(self, ty, params, ctx)?,
                    "Material" => materials::material(self, ty, params, ctx)?,
                    "MakeNamedMaterial" => materials::named_material(self, ty, params, ctx)?,
                    _ => {
                        ctx.unsupported(
                            format!("participating media (`MakeNamedMedium \"{}\"`)", ty.v),
                            "the medium is ignored",
                            &at,
                        )?;
                    }
                }
            }
            "Texture" => {
                self.world_only(name, &at)?;
                let tex_name = string(input, sources, t, "a texture name")?;
                let kind = string(input, sources, t, "`\"spectrum\"` or `\"float\"`")?;
                let class = string(input, sources, t, "a texture class")?;
                let ctx_name = format!("Texture \"{}\"", tex_name.v);
                let own = parse_list(input, sources, &ctx_name)?;
                let params = ParamSet::new(ctx_name, at, own, &self.gs.attrs[4]);
                textures::texture(self, tex_name, kind, class, params, ctx)?;
            }
            "NamedMaterial" => {
                self.world_only(name, &at)?;
                let n = string(input, sources, t, "a material name")?;
                self.gs.material = MatRef::Named(n);
            }
            "MediumInterface" => {
                let inside = string(input, sources, t, "a medium name")?;
                let outside = match input.next(sources)? {
                    Some(Token { tok: Tok::Str(s), span }) => Val::new(s, At::Src(span)),
                    Some(other) => {
                        input.unget(other);
                        inside.clone()
                    }
                    None => inside.clone(),
                };
                for m in [&inside, &outside] {
                    if !m.v.is_empty() {
                        ctx.unsupported(
                            format!("participating media (medium `{}`)", m.v),
                            "the medium is ignored",
                            &m.at,
                        )?;
                    }
                }
            }
            "ObjectBegin" => {
                self.world_only(name, &at)?;
                let n = string(input, sources, t, "an object name")?;
                if let Some((open, _, _)) = &self.instance {
                    return Err(syntax(format!("`ObjectBegin \"{}\"` inside the definition of `{open}`", n.v), n.at)
                        .hint("object definitions do not nest"));
                }
                if let Some((_, first, _)) = self.definitions.iter().find(|d| d.0 == n.v) {
                    return Err(Problem::new(
                        ErrorKind::Conflict(format!("object `{}` is defined twice", n.v)),
                        n.at.clone(),
                    )
                    .hint(format!("the first definition is at {}", describe(sources, first))));
                }
                self.stack.push((self.gs.clone(), t.clone(), true));
                self.instance = Some((n.v, n.at, Vec::new()));
            }
            "ObjectEnd" => {
                self.world_only(name, &at)?;
                match self.stack.last() {
                    Some((_, _, true)) => {}
                    Some((_, open, false)) => {
                        return Err(syntax(
                            format!("`ObjectEnd` closes the `AttributeBegin` at {}", describe(sources, &open.at())),
                            at,
                        ));
                    }
                    None => return Err(syntax("`ObjectEnd` without `ObjectBegin`", at)),
                }
                self.gs = self.stack.pop().expect("just seen").0;
                let (n, def_at, shapes) = self.instance.take().expect("an open ObjectBegin");
                self.definitions.push((n, def_at, shapes));
            }
            "ObjectInstance" => {
                self.world_only(name, &at)?;
                let n = string(input, sources, t, "an object name")?;
                if let Some((open, _, _)) = &self.instance {
                    return Err(syntax(format!("`ObjectInstance` inside the definition of `{open}`"), n.at));
                }
                self.uses.push((n, self.gs.ctm));
            }
            "WorldEnd" => {
                return Err(syntax("unknown directive `WorldEnd`", at)
                    .hint("pbrt-v4 files have no `WorldEnd` (a pbrt-v3 file; `pbrt --upgrade` converts it)"));
            }
            _ => {
                return Err(syntax(format!("unknown directive `{name}`"), at)
                    .hint(hint::did_you_mean(name, DIRECTIVES.iter().copied()).unwrap_or_else(|| {
                        "directives are names such as `Shape`, `LightSource`, `WorldBegin`".into()
                    })));
            }
        }
        Ok(())
    }

    fn world_only(&self, name: &str, at: &At) -> Res<()> {
        if self.world {
            return Ok(());
        }
        Err(syntax(format!("`{name}` is only allowed after `WorldBegin`"), at.clone())
            .hint("the part before `WorldBegin` sets the camera, film, sampler, filter and integrator"))
    }

    fn options_only(&self, name: &str, at: &At) -> Res<()> {
        if !self.world {
            return Ok(());
        }
        Err(syntax(format!("`{name}` is not allowed after `WorldBegin`"), at.clone())
            .hint("give it before `WorldBegin`, with the camera and film"))
    }

    /// `ctm = ctm · m` for the active transforms.
    fn transform(&mut self, m: Mat4, ctx: &mut Ctx, at: &At) -> Res<()> {
        let next = self.gs.ctm * m;
        self.set_ctm(next, ctx, at)
    }

    fn set_ctm(&mut self, m: Mat4, ctx: &mut Ctx, at: &At) -> Res<()> {
        match self.gs.active {
            [true, true] => self.gs.ctm = m,
            [true, false] => {
                ctx.unsupported(
                    "animated transforms (`ActiveTransform StartTime`)",
                    "the start transform is used",
                    at,
                )?;
                self.gs.ctm = m;
            }
            _ => {
                ctx.unsupported("animated transforms (`ActiveTransform EndTime`)", "the start transform is used", at)?
            }
        }
        Ok(())
    }

    /// Registers the file `Include`d or `Import`ed at `file`: relative to the
    /// scene file's folder, as pbrt-v4 resolves every path.
    fn open(&mut self, file: &Val<String>, input: &Input, sources: &mut SourceMap) -> Res<FileId> {
        let At::Src(span) = &file.at else { unreachable!("file names are written in files") };
        let dir = sources.get(sources.root()).dir.clone();
        let path = dir.join(&file.v);
        let name = path.to_string_lossy().into_owned();
        let fail = |reason: String| {
            Problem::new(ErrorKind::ReadFile { path: name.clone(), reason }, file.at.clone())
                .hint("pbrt resolves included files against the scene file's folder")
        };
        let canonical = std::fs::canonicalize(&path).map_err(|e| fail(io_reason(&e)))?;
        let open: Vec<FileId> = self.outer.iter().copied().chain(input.files()).collect();
        if let Some(i) = open.iter().position(|f| self.canonical.get(f) == Some(&canonical)) {
            let n = open.len() - i;
            return Err(Problem::new(
                ErrorKind::Conflict(format!(
                    "`{}` includes itself (through {n} include{})",
                    file.v,
                    if n == 1 { "" } else { "s" }
                )),
                file.at.clone(),
            )
            .hint("a file may be included by many, but never by itself or by a file it includes"));
        }
        if open.len() > MAX_DEPTH {
            return Err(Problem::new(
                ErrorKind::Conflict(format!("includes nest deeper than {MAX_DEPTH} files")),
                file.at.clone(),
            ));
        }
        let bytes = std::fs::read(&path).map_err(|e| fail(io_reason(&e)))?;
        let text = crate::format::text(bytes, &path).map_err(|e| fail(io_reason(&e)))?;
        let id = sources.add(SourceFile { name, text, dir, included_from: Some(span.clone()) });
        self.canonical.insert(id, canonical);
        Ok(id)
    }
}

/// `FILE:LINE:COL` of a place, for hints.
pub(super) fn describe(sources: &SourceMap, at: &At) -> String {
    match at {
        At::Src(span) => {
            let (file, line, col) = crate::error::position(sources, span);
            format!("{file}:{line}:{col}")
        }
        _ => sources.get(sources.root()).name.clone(),
    }
}

/// A quoted string after `t`.
fn string(input: &mut Input, sources: &SourceMap, t: &Token, what: &str) -> Res<Val<String>> {
    let name = t.text(sources).to_owned();
    let s = input.require(sources, what, t)?;
    match s.tok {
        Tok::Str(v) => Ok(Val::new(v, At::Src(s.span))),
        _ => Err(syntax(format!("`{name}` expects {what} in quotes, found {}", s.describe(sources)), s.at())),
    }
}
