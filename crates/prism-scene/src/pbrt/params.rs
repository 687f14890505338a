//! Parameter lists: `"TYPE NAME" VALUE` or `"TYPE NAME" [ VALUES ]`, and the
//! lookups a directive makes in them.
//!
//! As pbrt-v4's `ParameterDictionary`: a lookup matches name and type, the
//! last of several equal parameters wins, a directive's own parameters come
//! before those given by `Attribute` (which may go unused), and every
//! parameter that no lookup asked for is reported ([`ParamSet::finish`]):
//! an error naming it in strict mode, a warning in lenient mode. A parameter
//! of a name the directive reads but of another type is a type error.

use super::Ctx;
use super::lexer::{Input, Tok, Token, syntax};
use crate::description::Val;
use crate::error::{At, ErrorKind, Problem, Res};
use crate::hint;
use crate::source::{FileId, SourceMap, Span};
use prism::{Vec2, Vec3};
use std::cell::{Cell, RefCell};
use std::ops::Range;

/// A parameter's declared type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Ty {
    Integer,
    Float,
    Point2,
    Vector2,
    Point3,
    Vector3,
    Normal,
    Bool,
    String,
    Rgb,
    Spectrum,
    Blackbody,
    Texture,
}

/// The type names of pbrt-v4's file format; `point`, `vector` and `normal`
/// are its synonyms of `point3`, `vector3` and `normal3`.
const TYPES: &[(&str, Ty)] = &[
    ("integer", Ty::Integer),
    ("float", Ty::Float),
    ("point2", Ty::Point2),
    ("vector2", Ty::Vector2),
    ("point3", Ty::Point3),
    ("point", Ty::Point3),
    ("vector3", Ty::Vector3),
    ("vector", Ty::Vector3),
    ("normal3", Ty::Normal),
    ("normal", Ty::Normal),
    ("bool", Ty::Bool),
    ("string", Ty::String),
    ("rgb", Ty::Rgb),
    ("spectrum", Ty::Spectrum),
    ("blackbody", Ty::Blackbody),
    ("texture", Ty::Texture),
];

impl Ty {
    pub fn name(self) -> &'static str {
        TYPES.iter().find(|(_, t)| *t == self).map_or("?", |(n, _)| n)
    }

    /// Numbers per item, for the types that group them.
    fn arity(self) -> usize {
        match self {
            Ty::Point2 | Ty::Vector2 => 2,
            Ty::Point3 | Ty::Vector3 | Ty::Normal | Ty::Rgb => 3,
            _ => 1,
        }
    }
}

/// A parameter's values, all of one kind.
#[derive(Clone, Debug)]
pub(super) enum Values {
    Num(Vec<f64>),
    Str(Vec<String>),
    Bool(Vec<bool>),
}

impl Values {
    fn len(&self) -> usize {
        match self {
            Values::Num(v) => v.len(),
            Values::Str(v) => v.len(),
            Values::Bool(v) => v.len(),
        }
    }
}

/// One parameter as written.
#[derive(Clone, Debug)]
pub(super) struct Param {
    pub ty: Ty,
    pub name: String,
    /// The `"TYPE NAME"` string.
    pub decl: Span,
    pub values: Values,
    /// Each value's bytes (in `decl`'s file).
    pub spans: Vec<Range<usize>>,
    /// Given by `Attribute`: it may go unused.
    pub attr: bool,
    used: Cell<bool>,
}

impl Param {
    pub fn file(&self) -> FileId {
        self.decl.file
    }

    /// Where value `i` is written.
    pub fn at(&self, i: usize) -> At {
        match self.spans.get(i) {
            Some(r) => At::Src(Span { file: self.file(), range: r.clone() }),
            None => self.decl_at(),
        }
    }

    /// Values `i .. i + n` as one place.
    pub fn at_range(&self, i: usize, n: usize) -> At {
        match (self.spans.get(i), self.spans.get(i + n - 1)) {
            (Some(a), Some(b)) => At::Src(Span { file: self.file(), range: a.start..b.end }),
            _ => self.decl_at(),
        }
    }

    pub fn decl_at(&self) -> At {
        At::Src(self.decl.clone())
    }

    /// `float radius`, for messages.
    pub fn title(&self) -> String {
        format!("{} {}", self.ty.name(), self.name)
    }

    pub fn nums(&self) -> &[f64] {
        match &self.values {
            Values::Num(v) => v,
            _ => &[],
        }
    }

    pub fn strs(&self) -> &[String] {
        match &self.values {
            Values::Str(v) => v,
            _ => &[],
        }
    }

    /// Groups of three numbers as 3-vectors, each with its place.
    pub fn vec3s(&self) -> Vec<Val<Vec3>> {
        let v = self.nums();
        (0..v.len() / 3)
            .map(|i| {
                Val::new(Vec3::new(v[3 * i] as f32, v[3 * i + 1] as f32, v[3 * i + 2] as f32), self.at_range(3 * i, 3))
            })
            .collect()
    }

    /// Groups of three numbers as 3-vectors, without their places (a mesh's
    /// arrays, whose errors name the whole list).
    pub fn dense_vec3s(&self) -> Vec<Vec3> {
        self.nums().chunks_exact(3).map(|c| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32)).collect()
    }

    /// Pairs of numbers, without their places.
    pub fn dense_vec2s(&self) -> Vec<Vec2> {
        self.nums().chunks_exact(2).map(|c| Vec2::new(c[0] as f32, c[1] as f32)).collect()
    }

    /// The whole list of values as one place (the declaration when empty).
    pub fn all_at(&self) -> At {
        match (self.spans.first(), self.spans.last()) {
            (Some(a), Some(b)) => At::Src(Span { file: self.file(), range: a.start..b.end }),
            _ => self.decl_at(),
        }
    }
}

/// Reads the parameter list after a directive's name(s); `ctx` names the
/// directive in messages.
pub(super) fn parse_list(input: &mut Input, sources: &SourceMap, ctx: &str) -> Res<Vec<Param>> {
    let mut out = Vec::new();
    loop {
        let Some(t) = input.next(sources)? else { return Ok(out) };
        let Tok::Str(decl) = &t.tok else {
            input.unget(t);
            return Ok(out);
        };
        let words: Vec<&str> = decl.split_whitespace().collect();
        let [ty_name, name] = words[..] else {
            return Err(syntax(
                format!("expected a parameter declaration \"TYPE NAME\" in {ctx}, found {}", t.describe(sources)),
                t.at(),
            )
            .hint("parameters are written as \"float radius\" 1 or \"rgb L\" [ 1 1 1 ]"));
        };
        let Some(&(_, ty)) = TYPES.iter().find(|(n, _)| *n == ty_name) else {
            let names = TYPES.iter().map(|(n, _)| *n);
            return Err(syntax(format!("unknown parameter type `{ty_name}` in {ctx}"), t.at()).hint(
                hint::did_you_mean(ty_name, names.clone()).unwrap_or_else(|| format!("types: {}", hint::list(names))),
            ));
        };
        let name = name.to_owned();
        let first = input.require(sources, &format!("the value of \"{decl}\""), &t)?;
        let numeric = !matches!(ty, Ty::String | Ty::Texture | Ty::Bool | Ty::Spectrum);
        if first.tok == Tok::Open
            && numeric
            && let Some((vals, spans)) = input.number_list(sources, ty == Ty::Integer)
        {
            let decl_span = t.span.clone();
            let p = Param {
                ty,
                name,
                decl: decl_span,
                values: Values::Num(vals),
                spans,
                attr: false,
                used: Cell::new(false),
            };
            out.push(checked(p, ctx)?);
            continue;
        }
        let mut raw = Vec::new();
        if first.tok == Tok::Open {
            loop {
                let v = input.next(sources)?.ok_or_else(|| {
                    syntax(format!("the value list of \"{decl}\" in {ctx} has no closing `]`"), first.at())
                })?;
                match v.tok {
                    Tok::Close => break,
                    Tok::Open => {
                        return Err(syntax(format!("a `[` inside the value list of \"{decl}\""), v.at())
                            .hint("value lists do not nest"));
                    }
                    _ => raw.push(v),
                }
            }
        } else {
            raw.push(first);
        }
        out.push(values(ty, name, &t, raw, sources, ctx)?);
    }
}

fn values(ty: Ty, name: String, decl: &Token, raw: Vec<Token>, sources: &SourceMap, ctx: &str) -> Res<Param> {
    let wrong = |t: &Token, expected: &str| {
        let found = match &t.tok {
            Tok::Str(_) => format!("the string {}", t.describe(sources)),
            _ => t.describe(sources),
        };
        Problem::new(
            ErrorKind::WrongType {
                key: format!("{} {name}", ty.name()),
                context: ctx.to_owned(),
                expected: expected.to_owned(),
                found,
            },
            t.at(),
        )
    };
    let file = decl.span.file;
    if let Some(t) = raw.iter().find(|t| t.span.file != file) {
        return Err(syntax(format!("the values of \"{} {name}\" continue into another file", ty.name()), t.at())
            .hint("end the parameter list before the Include"));
    }
    let spans = raw.iter().map(|t| t.span.range.clone()).collect();
    let vals = match ty {
        Ty::String | Ty::Texture => Values::Str(
            raw.iter()
                .map(|t| match &t.tok {
                    Tok::Str(s) => Ok(s.clone()),
                    _ => Err(wrong(t, "a quoted string")),
                })
                .collect::<Res<_>>()?,
        ),
        Ty::Bool => Values::Bool(
            raw.iter()
                .map(|t| {
                    let s = match &t.tok {
                        Tok::Str(s) => s.as_str(),
                        _ => t.text(sources),
                    };
                    match s {
                        "true" => Ok(true),
                        "false" => Ok(false),
                        _ => Err(wrong(t, "true or false")),
                    }
                })
                .collect::<Res<_>>()?,
        ),
        Ty::Spectrum if raw.first().is_some_and(|t| matches!(t.tok, Tok::Str(_))) => Values::Str(
            raw.iter()
                .map(|t| match &t.tok {
                    Tok::Str(s) => Ok(s.clone()),
                    _ => Err(wrong(t, "a spectrum name (all values strings) or wavelength-value pairs (all numbers)")),
                })
                .collect::<Res<_>>()?,
        ),
        Ty::Integer => Values::Num(
            raw.iter()
                .map(|t| {
                    if t.tok != Tok::Word {
                        return Err(wrong(t, "an integer"));
                    }
                    let s = t.text(sources);
                    let digits = s.strip_prefix(['+', '-']).unwrap_or(s);
                    if digits.is_empty() || !digits.bytes().all(|c| c.is_ascii_digit()) {
                        return Err(wrong(t, "an integer"));
                    }
                    match s.parse::<i64>() {
                        Ok(v) if i32::try_from(v).is_ok() => Ok(v as f64),
                        _ => Err(Problem::new(
                            ErrorKind::OutOfRange(format!(
                                "`integer {name}` in {ctx}: {} is too large for a 32-bit integer",
                                t.describe(sources)
                            )),
                            t.at(),
                        )),
                    }
                })
                .collect::<Res<_>>()?,
        ),
        _ => Values::Num(
            raw.iter().map(|t| number(t, sources)?.ok_or_else(|| wrong(t, "a number"))).collect::<Res<_>>()?,
        ),
    };
    let p = Param { ty, name, decl: decl.span.clone(), values: vals, spans, attr: false, used: Cell::new(false) };
    checked(p, ctx)
}

/// A parameter whose values are read, checked for their count.
fn checked(p: Param, ctx: &str) -> Res<Param> {
    let ty = p.ty;
    let n = p.values.len();
    if n == 0 {
        return Err(syntax(format!("\"{}\" in {ctx} has no values", p.title()), p.decl_at()));
    }
    if !n.is_multiple_of(ty.arity()) {
        return Err(syntax(
            format!("\"{}\" in {ctx} has {n} numbers, which is not a multiple of {}", p.title(), ty.arity()),
            p.all_at(),
        )
        .hint(format!("each {} is {} numbers", ty.name(), ty.arity())));
    }
    if ty == Ty::Spectrum
        && let Values::Num(v) = &p.values
        && !v.len().is_multiple_of(2)
    {
        return Err(syntax(
            format!("\"{}\" in {ctx} has an odd number of values: a spectrum is wavelength-value pairs", p.title()),
            p.all_at(),
        ));
    }
    Ok(p)
}

/// A bare number that fits a 32-bit float, or `Err` as `None`.
fn number(t: &Token, sources: &SourceMap) -> Result<Option<f64>, Problem> {
    if t.tok != Tok::Word {
        return Ok(None);
    }
    let s = t.text(sources);
    // Rust also reads "inf" and "nan"; pbrt's parser does not.
    if !s.bytes().all(|c| c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.' | b'e' | b'E')) {
        return Ok(None);
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v.abs() <= f32::MAX as f64 => Ok(Some(v)),
        Ok(_) => Err(Problem::new(
            ErrorKind::OutOfRange(format!("{} is too large for a 32-bit float", t.describe(sources))),
            t.at(),
        )),
        Err(_) => Ok(None),
    }
}

/// A directive's parameters, with what its lookups asked for.
pub(super) struct ParamSet {
    /// The directive, for messages: `Shape "sphere"`.
    pub ctx: String,
    /// The directive's name token, where defaults are reported.
    pub at: At,
    /// Own parameters in written order, then `Attribute` ones.
    params: Vec<Param>,
    own: usize,
    asked: RefCell<Vec<String>>,
}

impl ParamSet {
    pub fn new(ctx: String, at: At, own: Vec<Param>, attrs: &[Param]) -> Self {
        let n = own.len();
        let mut params = own;
        params.extend(attrs.iter().cloned().map(|mut p| {
            p.attr = true;
            p.used = Cell::new(false);
            p
        }));
        Self { ctx, at, params, own: n, asked: RefCell::new(Vec::new()) }
    }

    /// The parameter `name` of one of `types`: the last written, own
    /// before attributes; one of another type is an error.
    pub fn find(&self, name: &str, types: &[Ty]) -> Res<Option<&Param>> {
        self.asked.borrow_mut().push(name.to_owned());
        let (own, attrs) = self.params.split_at(self.own);
        for part in [own, attrs] {
            let Some(p) = part.iter().rev().find(|p| p.name == name) else { continue };
            if !types.contains(&p.ty) {
                let expected: Vec<&str> = types.iter().map(|t| t.name()).collect();
                return Err(Problem::new(
                    ErrorKind::WrongType {
                        key: name.to_owned(),
                        context: self.ctx.clone(),
                        expected: hint::list(expected).replace(", ", " or "),
                        found: format!("`{}`", p.ty.name()),
                    },
                    p.decl_at(),
                )
                .hint(format!("write \"{} {name}\"", types[0].name())));
            }
            for q in self.params.iter().filter(|q| q.name == name && q.ty == p.ty) {
                q.used.set(true);
            }
            return Ok(Some(p));
        }
        Ok(None)
    }

    /// Marks every parameter read: for a directive rendered as something
    /// else, whose note covers them.
    pub fn consume_all(&self) {
        self.params.iter().for_each(|p| p.used.set(true));
    }

    /// A parameter that must have one value.
    pub fn one(&self, name: &str, types: &[Ty]) -> Res<Option<&Param>> {
        let Some(p) = self.find(name, types)? else { return Ok(None) };
        if p.values.len() != p.ty.arity() {
            return Err(syntax(
                format!("\"{}\" in {} takes one value, found {}", p.title(), self.ctx, p.values.len() / p.ty.arity()),
                p.all_at(),
            ));
        }
        Ok(Some(p))
    }

    fn default<T>(&self, v: T) -> Val<T> {
        Val::new(v, self.at.clone())
    }

    pub fn float(&self, name: &str, default: f32) -> Res<Val<f32>> {
        Ok(match self.one(name, &[Ty::Float])? {
            Some(p) => Val::new(p.nums()[0] as f32, p.at(0)),
            None => self.default(default),
        })
    }

    pub fn opt_float(&self, name: &str) -> Res<Option<Val<f32>>> {
        Ok(self.one(name, &[Ty::Float])?.map(|p| Val::new(p.nums()[0] as f32, p.at(0))))
    }

    pub fn int(&self, name: &str, default: i64) -> Res<Val<i64>> {
        Ok(match self.one(name, &[Ty::Integer])? {
            Some(p) => Val::new(p.nums()[0] as i64, p.at(0)),
            None => self.default(default),
        })
    }

    pub fn boolean(&self, name: &str, default: bool) -> Res<Val<bool>> {
        Ok(match self.one(name, &[Ty::Bool])? {
            Some(p) => match &p.values {
                Values::Bool(b) => Val::new(b[0], p.at(0)),
                _ => unreachable!("bool parameters hold bools"),
            },
            None => self.default(default),
        })
    }

    pub fn string(&self, name: &str) -> Res<Option<Val<String>>> {
        Ok(self.one(name, &[Ty::String])?.map(|p| Val::new(p.strs()[0].clone(), p.at(0))))
    }

    pub fn point3(&self, name: &str, default: Vec3) -> Res<Val<Vec3>> {
        Ok(match self.one(name, &[Ty::Point3])? {
            Some(p) => p.vec3s().remove(0),
            None => self.default(default),
        })
    }

    /// Every parameter that no lookup read (those of `Attribute` excepted):
    /// the first is an error in strict mode; in lenient mode each is a warning.
    pub fn finish(self, ctx: &mut Ctx) -> Res<()> {
        let asked = self.asked.into_inner();
        for p in self.params.iter().filter(|p| !p.used.get() && !p.attr) {
            let near = hint::did_you_mean(&p.name, asked.iter().map(String::as_str));
            let read = if asked.is_empty() {
                format!("{} reads no parameters", self.ctx)
            } else {
                let mut names: Vec<&str> = asked.iter().map(String::as_str).collect();
                names.dedup();
                format!("{} reads {}", self.ctx, hint::list(names))
            };
            if ctx.lenient {
                ctx.notes.add(format!("ignored unused parameter \"{}\" of {}", p.title(), self.ctx), p.decl_at());
                continue;
            }
            return Err(Problem::new(ErrorKind::UnknownKey { key: p.title(), context: self.ctx.clone() }, p.decl_at())
                .hint(near.unwrap_or(read)));
        }
        Ok(())
    }
}
