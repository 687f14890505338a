//! Mitsuba 3 XML → a tree of plugins with typed properties.
//!
//! This is Mitsuba's own first pass (`src/core/xml.cpp`): `<default>`
//! parameters and `$name` substitution, `<include>` (its `<scene>`'s children
//! join the including element), `<path>` (a folder searched for files),
//! property elements (`float`, `integer`, `boolean`, `string`, `rgb`,
//! `spectrum`, `point`, `vector`, `transform`), nested and referenced
//! (`<ref>`) plugins, and the upgrade of Mitsuba 0.6 files (camelCase
//! property names). What each plugin means is the next pass's business
//! ([`super::scene`]).

use super::values;
use crate::error::{At, ErrorKind, Problem, Res};
use crate::source::{FileId, SourceFile, SourceMap, Span};
use prism::Vec3;
use std::cell::Cell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Properties of Mitsuba 0.6 plugins that Mitsuba 3 no longer has and that
/// do not change the image Prism renders (upgraded names).
const LEGACY_ONLY: &[&str] = &["strict_normals", "gamma", "banner", "tonemap_method", "exposure", "high_quality_edges"];

/// Includes nest at most this deep.
const MAX_INCLUDE_DEPTH: usize = 64;
/// Elements nest at most this deep (Mitsuba's scenes nest a handful).
const MAX_NESTING: usize = 128;

/// The kind of object an element makes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Tag {
    Scene,
    Shape,
    Bsdf,
    Emitter,
    Texture,
    Sensor,
    Film,
    Sampler,
    Rfilter,
    Integrator,
    Medium,
    Phase,
    Volume,
}

impl Tag {
    fn of(name: &str) -> Option<Tag> {
        Some(match name {
            "scene" => Tag::Scene,
            "shape" => Tag::Shape,
            "bsdf" => Tag::Bsdf,
            "emitter" => Tag::Emitter,
            "texture" => Tag::Texture,
            "sensor" => Tag::Sensor,
            "film" => Tag::Film,
            "sampler" => Tag::Sampler,
            "rfilter" => Tag::Rfilter,
            "integrator" => Tag::Integrator,
            "medium" => Tag::Medium,
            "phase" => Tag::Phase,
            "volume" => Tag::Volume,
            _ => return None,
        })
    }

    pub fn name(self) -> &'static str {
        match self {
            Tag::Scene => "scene",
            Tag::Shape => "shape",
            Tag::Bsdf => "bsdf",
            Tag::Emitter => "emitter",
            Tag::Texture => "texture",
            Tag::Sensor => "sensor",
            Tag::Film => "film",
            Tag::Sampler => "sampler",
            Tag::Rfilter => "rfilter",
            Tag::Integrator => "integrator",
            Tag::Medium => "medium",
            Tag::Phase => "phase",
            Tag::Volume => "volume",
        }
    }
}

/// A property's value, as Mitsuba's `Properties` holds it.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Value {
    Float(f64),
    Integer(i64),
    Boolean(bool),
    String(String),
    /// `rgb`, or a `spectrum` converted to RGB as Mitsuba's RGB variants
    /// convert it; `unbounded` spectra (an emitter's, an IOR) are not
    /// clamped to 1.
    Color(Vec3),
    /// `point` or `vector`.
    Vector(Vec3),
    /// Row-major 4×4, in f64.
    Transform([[f64; 4]; 4]),
}

impl Value {
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Float(_) => "float",
            Value::Integer(_) => "integer",
            Value::Boolean(_) => "boolean",
            Value::String(_) => "string",
            Value::Color(_) => "rgb",
            Value::Vector(_) => "point",
            Value::Transform(_) => "transform",
        }
    }
}

/// A named property of a plugin.
#[derive(Debug)]
pub(crate) struct Prop {
    pub name: String,
    /// The property element.
    pub at: At,
    pub value: Value,
    /// Whether the plugin read it (Mitsuba refuses unread properties).
    pub used: Cell<bool>,
}

/// A plugin nested in another: its own element, or a `<ref>`.
#[derive(Debug)]
pub(crate) struct Child {
    /// The `name` attribute (`<texture name="reflectance">`), if any.
    pub name: Option<String>,
    /// The element (`<bsdf ...>` or `<ref ...>`).
    pub at: At,
    /// The node in [`Tree::nodes`].
    pub node: usize,
    pub used: Cell<bool>,
}

/// One plugin.
#[derive(Debug)]
pub(crate) struct Node {
    pub tag: Tag,
    /// The `type` attribute (`"diffuse"`).
    pub kind: String,
    pub id: Option<String>,
    /// The element's start tag.
    pub at: At,
    pub props: Vec<Prop>,
    pub children: Vec<Child>,
}

/// Every plugin of a scene; node 0 is the `<scene>`.
#[derive(Debug, Default)]
pub(crate) struct Tree {
    pub nodes: Vec<Node>,
    /// `id` → node.
    pub ids: HashMap<String, usize>,
    /// Notes for the user (0.6 upgrades, ...).
    pub notes: Vec<String>,
    /// Where files named in the scene are looked for, first match wins:
    /// the `<path>`s, newest first, then the folders of the files read.
    pub search: Vec<PathBuf>,
}

/// What the first pass carries while it reads.
struct Reader<'m> {
    sources: &'m mut SourceMap,
    tree: Tree,
    /// `-D` values first, then `<default>`s as they are read.
    params: Vec<(String, String, Cell<bool>)>,
    /// `<path>` folders, in the order given (the newest is searched first,
    /// as Mitsuba prepends them).
    paths: Vec<PathBuf>,
    /// The folders of the files read, the scene file's first.
    dirs: Vec<PathBuf>,
    /// Canonical paths of the files being read, outermost first.
    chain: Vec<PathBuf>,
    /// The file being read is a Mitsuba 0.x file (camelCase names).
    legacy: bool,
    /// `<ref>`s to resolve: (node, child index, id, where).
    refs: Vec<(usize, usize, String, At)>,
}

/// Reads the scene file (the source map's root) and everything it includes.
pub(crate) fn read(sources: &mut SourceMap, defines: &[(String, String)]) -> Res<Tree> {
    let root = sources.root();
    let f = sources.get(root);
    let own = Path::new(&f.name).file_name().map(|n| f.dir.join(n));
    let chain = own.and_then(|p| std::fs::canonicalize(p).ok()).into_iter().collect();
    let params = defines.iter().map(|(k, v)| (k.clone(), v.clone(), Cell::new(false))).collect();
    let mut r = Reader {
        sources,
        tree: Tree::default(),
        params,
        paths: Vec::new(),
        dirs: Vec::new(),
        chain,
        legacy: false,
        refs: Vec::new(),
    };
    r.tree.nodes.push(Node {
        tag: Tag::Scene,
        kind: "scene".into(),
        id: None,
        at: At::Nowhere,
        props: Vec::new(),
        children: Vec::new(),
    });
    r.file(root, 0)?;
    r.tree.search = r.search();
    for (node, child, id, id_at) in std::mem::take(&mut r.refs) {
        let Some(&target) = r.tree.ids.get(&id) else {
            let known: Vec<&str> = r.tree.ids.keys().map(String::as_str).collect();
            let p = Problem::new(
                ErrorKind::Undefined { what: "object".into(), name: id.clone(), context: "`<ref>`".into() },
                id_at,
            );
            return Err(match crate::hint::did_you_mean(&id, known.iter().copied()) {
                Some(h) => p.hint(h),
                None => p.hint("a `<ref id>` names an object defined with that `id`"),
            });
        };
        r.tree.nodes[node].children[child].node = target;
    }
    if let Some((name, _, _)) = r.params.iter().find(|(_, _, used)| !used.get()) {
        return Err(Problem::new(
            ErrorKind::Conflict(format!("`-D {name}=…` sets a parameter the scene does not use")),
            At::Flag("-D"),
        )
        .hint("the scene's `$name` parameters are declared by its `<default name=…>` elements"));
    }
    Ok(r.tree)
}

/// A span of one file.
fn at(file: FileId, range: std::ops::Range<usize>) -> At {
    At::Src(Span { file, range })
}

/// The start tag of an element (`<bsdf`), for messages.
fn tag_at(file: FileId, e: roxmltree::Node) -> At {
    let start = e.range().start;
    at(file, start..start + 1 + e.tag_name().name().len())
}

fn syntax(message: impl Into<String>, at: At) -> Problem {
    Problem::new(ErrorKind::Syntax { format: "Mitsuba XML", message: message.into() }, at)
}

impl Reader<'_> {
    /// Parses one file and adds its `<scene>`'s children to node `parent`.
    fn file(&mut self, id: FileId, parent: usize) -> Res<()> {
        let text = self.sources.get(id).text.clone();
        let options = roxmltree::ParsingOptions { allow_dtd: false, nodes_limit: 1 << 24, ..Default::default() };
        let doc = roxmltree::Document::parse_with_options(&text, options).map_err(|e| {
            let pos = e.pos();
            let offset = values::offset_of(&text, pos.row as usize, pos.col as usize);
            syntax(e.to_string(), at(id, offset..offset))
        })?;
        let root = doc.root_element();
        if root.tag_name().name() != "scene" {
            return Err(syntax(
                format!("the document element is `<{}>`, expected `<scene>`", root.tag_name().name()),
                tag_at(id, root),
            ));
        }
        let outer_legacy = self.legacy;
        if let Some(v) = root.attribute("version") {
            let major = v.split('.').next().and_then(|m| m.trim().parse::<u32>().ok());
            self.legacy = major.is_some_and(|m| m < 2);
            if self.legacy && !outer_legacy {
                self.tree.notes.push(format!(
                    "`{}` is a Mitsuba {v} file: its camelCase names were upgraded as Mitsuba 3's upgrade rules do",
                    self.sources.get(id).name
                ));
            }
        }
        let dir = self.sources.get(id).dir.clone();
        if !self.dirs.contains(&dir) {
            self.dirs.push(dir);
        }
        let r = self.children(id, root, parent, 1);
        self.legacy = outer_legacy;
        r
    }

    /// The children of element `e`, added to node `parent`.
    fn children(&mut self, file: FileId, e: roxmltree::Node, parent: usize, depth: usize) -> Res<()> {
        if depth > MAX_NESTING {
            return Err(syntax(format!("elements nest deeper than {MAX_NESTING}"), tag_at(file, e)));
        }
        for c in e.children() {
            if c.is_text() && c.text().is_some_and(|t| !t.trim().is_empty()) {
                let r = c.range();
                return Err(syntax("text between elements", at(file, r)));
            }
            if c.is_element() {
                self.element(file, c, parent, depth)?;
            }
        }
        Ok(())
    }

    /// An attribute after `$name` substitution, with its value's span.
    fn attr(&self, file: FileId, e: roxmltree::Node, name: &str) -> Res<Option<(String, At)>> {
        let Some(a) = e.attributes().find(|a| a.name() == name) else { return Ok(None) };
        let span = at(file, a.range_value());
        Ok(Some((self.substitute(a.value(), &span)?, span)))
    }

    fn req(&self, file: FileId, e: roxmltree::Node, name: &str) -> Res<(String, At)> {
        self.attr(file, e, name)?
            .ok_or_else(|| syntax(format!("`<{}>` needs a `{name}` attribute", e.tag_name().name()), tag_at(file, e)))
    }

    /// `$name` → its parameter, as Mitsuba does (longest names first).
    fn substitute(&self, s: &str, span: &At) -> Res<String> {
        if !s.contains('$') {
            return Ok(s.to_owned());
        }
        let mut out = String::new();
        let mut rest = s;
        while let Some(i) = rest.find('$') {
            out.push_str(&rest[..i]);
            let tail = &rest[i + 1..];
            let best =
                self.params.iter().filter(|(k, _, _)| tail.starts_with(k.as_str())).max_by_key(|(k, _, _)| k.len());
            match best {
                Some((k, v, used)) => {
                    used.set(true);
                    out.push_str(v);
                    rest = &tail[k.len()..];
                }
                None => {
                    let name: String = tail.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
                    return Err(Problem::new(
                        ErrorKind::Undefined {
                            what: "parameter".into(),
                            name: format!("${name}"),
                            context: "an attribute".into(),
                        },
                        span.clone(),
                    )
                    .hint(format!(
                        "declare it with `<default name=\"{name}\" value=\"…\"/>` or give `-D {name}=VALUE`"
                    )));
                }
            }
        }
        out.push_str(rest);
        Ok(out)
    }

    /// A property or plugin name, upgraded from Mitsuba 0.6's camelCase.
    fn prop_name(&self, name: String) -> String {
        if !self.legacy {
            return name;
        }
        let mut out = String::new();
        for (i, ch) in name.chars().enumerate() {
            if ch.is_ascii_uppercase() && i > 0 {
                out.push('_');
            }
            out.push(ch.to_ascii_lowercase());
        }
        out
    }

    fn element(&mut self, file: FileId, e: roxmltree::Node, parent: usize, depth: usize) -> Res<()> {
        let tag = e.tag_name().name();
        let tag = match tag {
            "lookAt" if self.legacy => "lookat",
            "srgb" if self.legacy => "rgb",
            t => t,
        };
        let here = tag_at(file, e);
        match tag {
            "default" => {
                let (name, _) = self.req(file, e, "name")?;
                let (value, _) = self.req(file, e, "value")?;
                if !self.params.iter().any(|(k, _, _)| *k == name) {
                    self.params.push((name, value, Cell::new(false)));
                }
                Ok(())
            }
            "path" => {
                let (value, _) = self.req(file, e, "value")?;
                let dir = self.sources.get(file).dir.join(value);
                self.paths.push(dir);
                Ok(())
            }
            "include" => self.include(file, e, parent),
            "ref" => {
                // Resolved once every file is read: Mitsuba lets a reference
                // come before the object it names.
                let (id, id_at) = self.req(file, e, "id")?;
                let name = self.attr(file, e, "name")?.map(|(n, _)| self.prop_name(n));
                let children = &mut self.tree.nodes[parent].children;
                children.push(Child { name, at: here, node: usize::MAX, used: Cell::new(false) });
                self.refs.push((parent, children.len() - 1, id, id_at));
                Ok(())
            }
            "float" | "integer" | "boolean" | "string" | "rgb" | "spectrum" | "point" | "vector" | "transform" => {
                let (name, _) = self.req(file, e, "name")?;
                let name = self.prop_name(name);
                if tag == "spectrum" && e.attribute("value").is_none() && e.attribute("filename").is_none() {
                    return Err(Problem::new(
                        ErrorKind::Unsupported(format!("`<spectrum name=\"{name}\">` given by a nested plugin")),
                        here,
                    ));
                }
                let value = self.value(file, e, tag, &name, parent)?;
                // Mitsuba 0.6 settings that Mitsuba 3 dropped and that change
                // nothing Prism renders.
                let legacy_only = self.legacy && LEGACY_ONLY.contains(&name.as_str());
                if legacy_only {
                    let note = format!("ignored the Mitsuba 0.6 property `{name}` (Mitsuba 3 has no such setting)");
                    if !self.tree.notes.contains(&note) {
                        self.tree.notes.push(note);
                    }
                }
                let node = &mut self.tree.nodes[parent];
                if let Some(old) = node.props.iter().find(|p| p.name == name) {
                    let first = old.at.clone();
                    return Err(Problem::new(ErrorKind::Conflict(format!("property `{name}` is given twice")), here)
                        .hint(format!("the first is at byte {}", first.start().unwrap_or(0))));
                }
                node.props.push(Prop { name, at: here, value, used: Cell::new(legacy_only) });
                Ok(())
            }
            other => {
                let Some(tag) = Tag::of(other) else {
                    return Err(syntax(format!("unknown element `<{other}>`"), here));
                };
                let (kind, _) = if tag == Tag::Scene {
                    return Err(syntax("`<scene>` inside a scene", here));
                } else {
                    self.req(file, e, "type")?
                };
                let id = self.attr(file, e, "id")?;
                let name = self.attr(file, e, "name")?.map(|(n, _)| self.prop_name(n));
                let index = self.tree.nodes.len();
                self.tree.nodes.push(Node {
                    tag,
                    kind,
                    id: id.as_ref().map(|(i, _)| i.clone()),
                    at: here.clone(),
                    props: Vec::new(),
                    children: Vec::new(),
                });
                if let Some((id, id_at)) = id
                    && self.tree.ids.insert(id.clone(), index).is_some()
                {
                    return Err(Problem::new(ErrorKind::Conflict(format!("two objects have the id `{id}`")), id_at)
                        .hint("give each object its own `id`"));
                }
                self.children(file, e, index, depth + 1)?;
                self.tree.nodes[parent].children.push(Child { name, at: here, node: index, used: Cell::new(false) });
                Ok(())
            }
        }
    }

    /// A property element's value.
    fn value(&mut self, file: FileId, e: roxmltree::Node, tag: &str, name: &str, parent: usize) -> Res<Value> {
        if tag == "transform" {
            return self.transform(file, e);
        }
        if let Some(c) = e.children().find(|c| c.is_element()) {
            return Err(syntax(format!("`<{tag}>` has a child element `<{}>`", c.tag_name().name()), tag_at(file, c)));
        }
        if matches!(tag, "point" | "vector") && e.attribute("value").is_none() {
            let mut v = [0.0f32; 3];
            for (i, axis) in ["x", "y", "z"].into_iter().enumerate() {
                if let Some((s, a)) = self.attr(file, e, axis)? {
                    v[i] = values::float(&s, &a)? as f32;
                }
            }
            return Ok(Value::Vector(Vec3::from(v)));
        }
        if tag == "spectrum" && e.attribute("filename").is_some() {
            return Err(Problem::new(ErrorKind::Unsupported("spectra from files".into()), tag_at(file, e)));
        }
        let (s, a) = self.req(file, e, "value")?;
        Ok(match tag {
            "float" => Value::Float(values::float(&s, &a)?),
            "integer" => Value::Integer(values::integer(&s, &a)?),
            "boolean" => Value::Boolean(values::boolean(&s, &a)?),
            "string" => Value::String(s),
            "rgb" => Value::Color(values::rgb(&s, &a)?),
            "point" | "vector" => Value::Vector(values::vec3(&s, &a)?),
            "spectrum" => {
                let emitter = self.tree.nodes[parent].tag == Tag::Emitter;
                Value::Color(values::spectrum(&s, &a, emitter, values::unbounded(name))?)
            }
            _ => unreachable!("property tags are listed by the caller"),
        })
    }

    /// `<transform>`: its operations, each applied after the ones before.
    fn transform(&mut self, file: FileId, e: roxmltree::Node) -> Res<Value> {
        let mut m = values::IDENTITY;
        for c in e.children() {
            if c.is_text() && c.text().is_some_and(|t| !t.trim().is_empty()) {
                return Err(syntax("text inside `<transform>`", at(file, c.range())));
            }
            if !c.is_element() {
                continue;
            }
            let op = match c.tag_name().name() {
                "lookAt" if self.legacy => "lookat",
                n => n,
            };
            let here = tag_at(file, c);
            let get = |r: &Self, n: &str| r.attr(file, c, n);
            let axes = |r: &Self, default: f64| -> Res<[f64; 3]> {
                let mut v = [default; 3];
                for (i, a) in ["x", "y", "z"].into_iter().enumerate() {
                    if let Some((s, at)) = get(r, a)? {
                        v[i] = values::float(&s, &at)?;
                    }
                }
                Ok(v)
            };
            let t = match op {
                "translate" => match get(self, "value")? {
                    Some((s, a)) => values::translate(values::vec3_f64(&s, &a)?),
                    None => values::translate(axes(self, 0.0)?),
                },
                "scale" => match get(self, "value")? {
                    Some((s, a)) => {
                        let v = values::floats(&s, &a)?;
                        match v[..] {
                            [x] => values::scale([x, x, x]),
                            [x, y, z] => values::scale([x, y, z]),
                            _ => return Err(values::bad(&a, "one number or three", &s)),
                        }
                    }
                    None => values::scale(axes(self, 1.0)?),
                },
                "rotate" => {
                    let (angle, angle_at) = self.req(file, c, "angle")?;
                    let angle = values::float(&angle, &angle_at)?;
                    let axis = match get(self, "value")? {
                        Some((s, a)) => values::vec3_f64(&s, &a)?,
                        None => axes(self, 0.0)?,
                    };
                    if axis == [0.0; 3] {
                        return Err(Problem::new(
                            ErrorKind::Transform("`<rotate>` has no axis (give x, y, z or value)".into()),
                            here,
                        ));
                    }
                    values::rotate(axis, angle)
                }
                "matrix" => {
                    let (s, a) = self.req(file, c, "value")?;
                    let v = values::floats(&s, &a)?;
                    match v.len() {
                        16 => values::matrix(&v, 4),
                        9 => values::matrix(&v, 3),
                        _ => return Err(values::bad(&a, "16 (or 9) numbers", &s)),
                    }
                }
                "lookat" => {
                    let (o, oa) = self.req(file, c, "origin")?;
                    let (t, ta) = self.req(file, c, "target")?;
                    let up = match get(self, "up")? {
                        Some((u, ua)) => values::vec3_f64(&u, &ua)?,
                        None => [0.0, 1.0, 0.0],
                    };
                    values::look_at(values::vec3_f64(&o, &oa)?, values::vec3_f64(&t, &ta)?, up).ok_or_else(|| {
                        Problem::new(
                            ErrorKind::Transform(
                                "`<lookat>` is degenerate: origin equals target, or up is parallel to the view".into(),
                            ),
                            here.clone(),
                        )
                    })?
                }
                other => return Err(syntax(format!("unknown transform operation `<{other}>`"), here)),
            };
            m = values::mul(&t, &m);
        }
        Ok(Value::Transform(m))
    }

    fn include(&mut self, file: FileId, e: roxmltree::Node, parent: usize) -> Res<()> {
        let (name, name_at) = self.req(file, e, "filename")?;
        let At::Src(span) = name_at.clone() else { unreachable!("attributes are in files") };
        let path = self.resolve(&name).ok_or_else(|| {
            Problem::new(ErrorKind::ReadFile { path: name.clone(), reason: "no such file".into() }, name_at.clone())
                .hint(self.searched_hint())
        })?;
        let shown = path.to_string_lossy().into_owned();
        let fail = |reason: String| Problem::new(ErrorKind::ReadFile { path: shown.clone(), reason }, name_at.clone());
        let canonical = std::fs::canonicalize(&path).map_err(|e| fail(crate::error::io_reason(&e)))?;
        if let Some(i) = self.chain.iter().position(|c| *c == canonical) {
            let n = self.chain.len() - i;
            return Err(Problem::new(
                ErrorKind::Conflict(format!(
                    "`{name}` includes itself (through {n} include{})",
                    if n == 1 { "" } else { "s" }
                )),
                name_at,
            ));
        }
        if self.chain.len() > MAX_INCLUDE_DEPTH {
            return Err(Problem::new(
                ErrorKind::Conflict(format!("includes nest deeper than {MAX_INCLUDE_DEPTH} files")),
                name_at,
            ));
        }
        let bytes = std::fs::read(&path).map_err(|e| fail(crate::error::io_reason(&e)))?;
        let text = String::from_utf8(bytes).map_err(|_| fail("it is not UTF-8 text".into()))?;
        let dir = path.parent().map(PathBuf::from).unwrap_or_default();
        let child = self.sources.add(SourceFile { name: shown, text, dir, included_from: Some(span) });
        self.chain.push(canonical);
        let r = self.file(child, parent);
        self.chain.pop();
        r
    }

    /// A file name through the search folders, newest first (Mitsuba's
    /// `FileResolver`); `None` when no folder has it.
    fn resolve(&self, name: &str) -> Option<PathBuf> {
        resolve(&self.search(), name)
    }

    fn search(&self) -> Vec<PathBuf> {
        self.paths.iter().rev().chain(&self.dirs).cloned().collect()
    }

    fn searched_hint(&self) -> String {
        searched_hint(&self.search())
    }
}

/// A file name through the search folders, first match wins (Mitsuba's
/// `FileResolver`); `None` when no folder has it.
pub(crate) fn resolve(search: &[PathBuf], name: &str) -> Option<PathBuf> {
    let p = Path::new(name);
    if p.is_absolute() {
        return p.exists().then(|| p.to_owned());
    }
    search.iter().map(|d| d.join(p)).find(|c| c.exists())
}

/// "searched `a`, `b`" for a file not found.
pub(crate) fn searched_hint(search: &[PathBuf]) -> String {
    let dirs: Vec<String> = search.iter().map(|d| format!("`{}`", d.display())).collect();
    format!("searched {}", dirs.join(", "))
}
