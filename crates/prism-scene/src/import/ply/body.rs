//! The body: the vertex and face elements into a mesh, checked against the
//! header as they are read, and every other element skipped.

use super::attributes::{self, Layout};
use super::header::{Element, Format, Header, Kind, Property, Scalar, type_name};
use super::source::{Source, ValueError};
use super::{Fail, fail_at, plural};
use crate::import::{Location, MeshData};
use prism::{AttributeKind, MeshAttribute};

/// What a property of the vertex or face element is used for.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    Position(usize),
    Normal(usize),
    Uv(usize),
    Indices,
    /// Channel `channel` of attribute `attr` (its element's).
    Attr {
        attr: usize,
        channel: usize,
    },
    Unused,
}

pub(super) struct Body {
    pub mesh: MeshData,
    pub warnings: Vec<String>,
}

const UV_NAMES: &[[&str; 2]] = &[["u", "v"], ["s", "t"], ["texture_u", "texture_v"], ["texture_s", "texture_t"]];

/// Roles of the vertex element's properties, or why it cannot be read.
fn vertex_roles(e: &Element) -> Result<(Vec<Role>, bool, bool), Fail> {
    let mut roles = vec![Role::Unused; e.props.len()];
    for (axis, name) in ["x", "y", "z"].iter().enumerate() {
        let Some(i) = e.scalar(name) else {
            let hint = match e.props.iter().find(|p| p.name == *name) {
                Some(_) => format!("property `{name}` of the vertex element must be a scalar, not a list"),
                None => format!("the vertex element has no `{name}` property: positions need x, y and z"),
            };
            return Err(fail_at(Location::Line(e.line), hint));
        };
        roles[i] = Role::Position(axis);
    }
    let normals = match (e.scalar("nx"), e.scalar("ny"), e.scalar("nz")) {
        (Some(a), Some(b), Some(c)) => {
            roles[a] = Role::Normal(0);
            roles[b] = Role::Normal(1);
            roles[c] = Role::Normal(2);
            true
        }
        _ => false,
    };
    let mut uvs = false;
    for [u, v] in UV_NAMES {
        if let (Some(a), Some(b)) = (e.scalar(u), e.scalar(v)) {
            roles[a] = Role::Uv(0);
            roles[b] = Role::Uv(1);
            uvs = true;
            break;
        }
    }
    Ok((roles, normals, uvs))
}

fn face_roles(e: &Element) -> Result<Vec<Role>, Fail> {
    let mut roles = vec![Role::Unused; e.props.len()];
    let Some(i) = e
        .props
        .iter()
        .position(|p| p.name == "vertex_indices")
        .or_else(|| e.props.iter().position(|p| p.name == "vertex_index"))
    else {
        return Err(fail_at(
            Location::Line(e.line),
            "the face element has no `vertex_indices` list: write `property list uchar int vertex_indices`",
        ));
    };
    let p = &e.props[i];
    match p.kind {
        Kind::List { item, .. } if item.is_int() => {}
        Kind::List { item, .. } => {
            return Err(fail_at(
                Location::Line(p.line),
                format!("vertex indices must have an integer type, found `{}`", type_name(item)),
            ));
        }
        Kind::Scalar(_) => {
            return Err(fail_at(
                Location::Line(p.line),
                format!("`{}` must be a list: `property list uchar int {}`", p.name, p.name),
            ));
        }
    }
    roles[i] = Role::Indices;
    Ok(roles)
}

/// Which elements hold the mesh and what each property is for, checked
/// before any of the body is read.
struct Plan {
    vertex: usize,
    face: usize,
    vertex_roles: Vec<Role>,
    normals: bool,
    uvs: bool,
    face_roles: Vec<Role>,
    vertex_attrs: Vec<Layout>,
    face_attrs: Vec<Layout>,
}

/// Gives the properties of `layouts` their attribute roles.
fn attribute_roles(e: &Element, element: &str, roles: &mut [Role]) -> Vec<Layout> {
    let taken: Vec<usize> = (0..roles.len()).filter(|&i| roles[i] != Role::Unused).collect();
    let (layouts, _) = attributes::layouts(e, element, &taken);
    for (attr, l) in layouts.iter().enumerate() {
        for (channel, &i) in l.props.iter().enumerate() {
            roles[i] = Role::Attr { attr, channel };
        }
    }
    layouts
}

fn plan(h: &Header) -> Result<Plan, Fail> {
    let end = Location::Line(h.end_line);
    let find = |name: &str| h.elements.iter().position(|e| e.name == name);
    let Some(vertex) = find("vertex") else {
        return Err(fail_at(end, "the header declares no `vertex` element"));
    };
    let Some(face) = find("face") else {
        return Err(fail_at(end, "the header declares no `face` element: a point cloud has nothing to render"));
    };
    let (v, f) = (&h.elements[vertex], &h.elements[face]);
    if face < vertex {
        return Err(fail_at(
            Location::Line(f.line),
            "the face element comes before the vertex element: this reader needs vertices first",
        ));
    }
    if v.count > u64::from(u32::MAX) {
        return Err(fail_at(Location::Line(v.line), format!("{} vertices are more than 2³² − 1", v.count)));
    }
    let (mut vertex_roles, normals, uvs) = vertex_roles(v)?;
    let mut face_roles = face_roles(f)?;
    let vertex_attrs = attribute_roles(v, "vertex", &mut vertex_roles);
    let face_attrs = attribute_roles(f, "face", &mut face_roles);
    Ok(Plan { vertex, face, vertex_roles, normals, uvs, face_roles, vertex_attrs, face_attrs })
}

/// "3 vertices", "1 face", "2 edge entries".
fn count_of(n: u64, element: &str) -> String {
    match (element, n) {
        ("vertex", 1) => "1 vertex".into(),
        ("vertex", n) => format!("{n} vertices"),
        ("face", n) => plural(n, "face", "faces"),
        (e, n) => plural(n, &format!("{e} entry"), &format!("{e} entries")),
    }
}

/// Reads the body: the vertex and face elements into a mesh, every other
/// element skipped by its declared types.
pub(super) fn read_body<S: Source>(h: &Header, src: &mut S) -> Result<Body, Fail> {
    let plan = plan(h)?;
    let mut mesh = MeshData::default();
    let mut warnings = Vec::new();
    let mut unused: Vec<String> = Vec::new();
    let mut dropped_faces = 0u64;
    for (index, e) in h.elements.iter().enumerate() {
        let el = Instances { h, e };
        if index == plan.vertex {
            unused.extend(unused_properties(e, &plan.vertex_roles));
            read_vertices(&el, &plan, src, &mut mesh)?;
        } else if index == plan.face {
            unused.extend(unused_properties(e, &plan.face_roles));
            dropped_faces += read_faces(&el, &plan, src, &mut mesh)?;
        } else {
            warnings.push(format!("skipped element `{}` ({}), unused", e.name, plural(e.count, "entry", "entries")));
            skip_element(&el, src)?;
        }
    }
    if let Some(t) = src.trailing() {
        warnings.push(t);
    }
    if dropped_faces > 0 {
        warnings.push(format!("dropped {} with fewer than 3 vertices", plural(dropped_faces, "face", "faces")));
    }
    if !unused.is_empty() {
        let n = unused.len() as u64;
        warnings.push(format!(
            "skipped {} not used by Prism: {}",
            plural(n, "property", "properties"),
            unused.join(", ")
        ));
    }
    Ok(Body { mesh, warnings })
}

/// `ELEMENT.PROPERTY` for each property with no role.
fn unused_properties(e: &Element, roles: &[Role]) -> Vec<String> {
    e.props
        .iter()
        .zip(roles)
        .filter(|(_, r)| **r == Role::Unused)
        .map(|(p, _)| format!("{}.{}", e.name, p.name))
        .collect()
}

/// The instances of one element, and the errors of reading them.
struct Instances<'a> {
    h: &'a Header,
    e: &'a Element,
}

impl Instances<'_> {
    /// Instances the data can hold at most, for capping allocations.
    fn cap<S: Source>(&self, s: &S) -> usize {
        usize::try_from(self.e.count).unwrap_or(usize::MAX).min(s.remaining() / s.min_size(self.e.min_size()))
    }

    /// Starts instance `i`, or the error of a body that ends before it.
    #[inline(always)]
    fn start<S: Source>(&self, s: &mut S, i: u64) -> Result<(), Fail> {
        if s.start() { Ok(()) } else { Err(self.truncated(s, i)) }
    }

    #[cold]
    #[inline(never)]
    fn truncated<S: Source>(&self, s: &S, i: u64) -> Fail {
        let e = self.e;
        fail_at(
            s.end_location(),
            format!(
                "the file ends after {i} of the {} declared by `element {} {}` (line {}): truncated, or \
                 the count is wrong",
                count_of(e.count, &e.name),
                e.name,
                e.count,
                e.line
            ),
        )
    }

    /// The error of a value of property `p` of instance `i` that cannot be read.
    #[cold]
    #[inline(never)]
    fn value<S: Source>(&self, s: &S, i: u64, p: &Property, why: ValueError) -> Fail {
        let e = self.e;
        match why {
            ValueError::End if matches!(self.h.format, Format::Ascii) && s.remaining() > 0 => fail_at(
                s.here(),
                format!(
                    "{} {i} ends before its property `{}`: the line has fewer values than the header's `element {}` \
                     declares (a wrong count in the header?)",
                    e.name, p.name, e.name
                ),
            ),
            ValueError::End => self.truncated(s, i),
            ValueError::Malformed(t) => fail_at(
                s.here(),
                format!("`{t}` is not a valid {} for property `{}` of {} {i}", type_desc(&p.kind), p.name, e.name),
            ),
        }
    }

    /// Ends instance `i`, or the error of an ASCII line with values to spare.
    #[inline(always)]
    fn finish<S: Source>(&self, s: &mut S, i: u64) -> Result<(), Fail> {
        s.finish().map_err(
            #[cold]
            |extra| {
                fail_at(
                    s.here(),
                    format!(
                        "{} {i} has more values than its {} declared properties (`{extra}` is extra): a wrong count \
                     in the header?",
                        self.e.name,
                        self.e.props.len()
                    ),
                )
            },
        )
    }

    /// Skips property `p` of instance `i`.
    #[inline(always)]
    fn skip<S: Source>(&self, s: &mut S, i: u64, p: &Property) -> Result<(), Fail> {
        skip(s, &p.kind).map_err(|w| self.value(s, i, p, w))
    }
}

/// The vertex element: positions, and the normals and uvs the plan found.
#[inline(always)]
fn read_vertices<S: Source>(el: &Instances, plan: &Plan, src: &mut S, mesh: &mut MeshData) -> Result<(), Fail> {
    let (e, roles) = (el.e, &plan.vertex_roles);
    mesh.positions.reserve_exact(el.cap(src));
    let mut normals = plan.normals.then(|| Vec::with_capacity(el.cap(src)));
    let mut uvs = plan.uvs.then(|| Vec::with_capacity(el.cap(src)));
    let mut attrs = Attrs::new(&plan.vertex_attrs);
    for i in 0..e.count {
        el.start(src, i)?;
        let (mut p, mut n, mut uv) = ([0f32; 3], [0f32; 3], [0f32; 2]);
        attrs.start();
        for (prop, role) in e.props.iter().zip(roles) {
            let slot = match *role {
                Role::Position(k) => &mut p[k],
                Role::Normal(k) => &mut n[k],
                Role::Uv(k) => &mut uv[k],
                Role::Attr { attr, channel } => {
                    attrs.read(el, src, i, prop, attr, channel)?;
                    continue;
                }
                _ => {
                    el.skip(src, i, prop)?;
                    continue;
                }
            };
            let Kind::Scalar(t) = prop.kind else { unreachable!("roles are scalars") };
            let v = src.float(t).map_err(|w| el.value(src, i, prop, w))?;
            if !v.is_finite() {
                return Err(fail_at(
                    src.here(),
                    format!(
                        "vertex {i} has a non-finite `{}` ({v}{}): NaN and infinite values are refused",
                        prop.name,
                        if t == Scalar::F64 { ", or a double beyond f32 range" } else { "" }
                    ),
                ));
            }
            *slot = v;
        }
        el.finish(src, i)?;
        mesh.positions.push(p);
        if let Some(ns) = &mut normals {
            ns.push(n);
        }
        if let Some(us) = &mut uvs {
            us.push(uv);
        }
        attrs.keep(1);
    }
    mesh.normals = normals;
    mesh.uvs = uvs;
    mesh.attributes.extend(attrs.finish(AttributeKind::Vertex));
    Ok(())
}

/// The attributes of one element as they are read: each instance's values
/// gathered in `current`, then kept once per vertex or per triangle it makes.
struct Attrs<'p> {
    layouts: &'p [Layout],
    values: Vec<Vec<f32>>,
    current: Vec<Vec<f32>>,
}

impl<'p> Attrs<'p> {
    fn new(layouts: &'p [Layout]) -> Self {
        let empty = |l: &Layout| vec![0.0; l.props.len()];
        Self { layouts, values: vec![Vec::new(); layouts.len()], current: layouts.iter().map(empty).collect() }
    }

    fn start(&mut self) {
        self.current.iter_mut().for_each(|c| c.fill(0.0));
    }

    /// Reads channel `channel` of attribute `attr`: property `prop` of instance `i`.
    fn read<S: Source>(
        &mut self,
        el: &Instances,
        src: &mut S,
        i: u64,
        prop: &Property,
        attr: usize,
        channel: usize,
    ) -> Result<(), Fail> {
        let Kind::Scalar(t) = prop.kind else { unreachable!("attributes are scalars") };
        let raw = if t.is_int() {
            let v = src.int(t).map_err(|w| el.value(src, i, prop, w))?;
            if !attributes::in_range(t, v) {
                let msg = format!("`{v}` is out of range for the `{}` property `{}`", type_name(t), prop.name);
                return Err(fail_at(src.here(), format!("{} {i}: {msg}", el.e.name)));
            }
            v as f64
        } else {
            f64::from(src.float(t).map_err(|w| el.value(src, i, prop, w))?)
        };
        self.current[attr][channel] = attributes::convert(t, raw);
        Ok(())
    }

    /// Keeps the instance's values `times` times (a face's per triangle).
    fn keep(&mut self, times: u64) {
        for (v, c) in self.values.iter_mut().zip(&self.current) {
            for _ in 0..times {
                v.extend_from_slice(c);
            }
        }
    }

    fn finish(self, kind: AttributeKind) -> impl Iterator<Item = MeshAttribute> {
        self.layouts.iter().zip(self.values).map(move |(l, values)| MeshAttribute {
            name: l.name.clone(),
            kind,
            channels: l.props.len(),
            values,
        })
    }
}

/// The face element, fan-triangulated in file order; returns how many faces
/// had fewer than 3 vertices (dropped).
#[inline(always)]
fn read_faces<S: Source>(el: &Instances, plan: &Plan, src: &mut S, mesh: &mut MeshData) -> Result<u64, Fail> {
    let (e, roles) = (el.e, &plan.face_roles);
    let nv = mesh.positions.len();
    let mut dropped = 0;
    mesh.triangles.reserve_exact(el.cap(src));
    let mut attrs = Attrs::new(&plan.face_attrs);
    for i in 0..e.count {
        el.start(src, i)?;
        attrs.start();
        let before = mesh.triangles.len();
        for (prop, role) in e.props.iter().zip(roles) {
            if let Role::Attr { attr, channel } = *role {
                attrs.read(el, src, i, prop, attr, channel)?;
                continue;
            }
            if *role != Role::Indices {
                el.skip(src, i, prop)?;
                continue;
            }
            let Kind::List { count, item } = prop.kind else { unreachable!("checked by face_roles") };
            let n = src.int(count).map_err(|w| el.value(src, i, prop, w))?;
            if n < 0 {
                return Err(fail_at(src.here(), format!("face {i} has a negative vertex count ({n})")));
            }
            if n < 3 {
                dropped += 1;
            }
            let (mut first, mut prev) = (0u32, 0u32);
            for k in 0..n {
                let v = src.int(item).map_err(|w| el.value(src, i, prop, w))?;
                if v < 0 || v >= nv as i64 {
                    let why = if v < 0 {
                        "negative".to_owned()
                    } else {
                        format!("out of range: the file has {}, numbered from 0", count_of(nv as u64, "vertex"))
                    };
                    return Err(fail_at(src.here(), format!("face {i}: vertex index {v} is {why}")));
                }
                let v = v as u32;
                match k {
                    0 => first = v,
                    1 => {}
                    _ => mesh.triangles.push([first, prev, v]),
                }
                prev = v;
            }
        }
        el.finish(src, i)?;
        attrs.keep((mesh.triangles.len() - before) as u64);
    }
    mesh.attributes.extend(attrs.finish(AttributeKind::Face));
    Ok(dropped)
}

/// An element Prism does not use, skipped by its declared types.
fn skip_element<S: Source>(el: &Instances, src: &mut S) -> Result<(), Fail> {
    let e = el.e;
    if e.props.is_empty() && !matches!(el.h.format, Format::Ascii) {
        // No bytes per entry in a binary body: nothing to read, however
        // large the count (looping over it would never end).
        return Ok(());
    }
    for i in 0..e.count {
        el.start(src, i)?;
        for prop in &e.props {
            el.skip(src, i, prop)?;
        }
        el.finish(src, i)?;
    }
    Ok(())
}

fn type_desc(k: &Kind) -> &'static str {
    match k {
        Kind::Scalar(t) | Kind::List { item: t, .. } if t.is_int() => "integer",
        _ => "number",
    }
}

/// Skips one property value (a whole list for list properties).
fn skip<S: Source>(src: &mut S, k: &Kind) -> Result<(), ValueError> {
    match *k {
        Kind::Scalar(t) => src.skip(t),
        Kind::List { count, item } => {
            let n = src.int(count)?;
            for _ in 0..n.max(0) {
                src.skip(item)?;
            }
            Ok(())
        }
    }
}
