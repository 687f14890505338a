//! A small typed reader over toml's spanned document (`DeTable`).
//!
//! serde's derived deserializers lose spans inside internally tagged enums and
//! report unknown fields without a position, so the native format is walked by
//! hand: every table declares the keys it accepts, every value is converted by
//! a function that knows its key path, and every error carries the byte span
//! of the text at fault.

use crate::description::Val;
use crate::error::{At, ByteRange, ErrorKind, Problem, Res};
use crate::hint;
use crate::source::{FileId, Span};
use prism::{Named, Vec2, Vec3};
use toml::Spanned;
use toml::de::{DeString, DeTable, DeValue};

/// A TOML value with its span.
pub(crate) type Node<'i> = Spanned<DeValue<'i>>;

/// A table being read, with the name it goes by in messages.
pub(crate) struct Table<'a, 'i> {
    map: &'a DeTable<'i>,
    pub span: ByteRange,
    pub ctx: String,
    /// The file it is in.
    pub file: FileId,
}

/// One value being converted: its node, key path and table context.
pub(crate) struct Field<'a, 'i> {
    pub node: &'a Node<'i>,
    pub key: String,
    pub ctx: &'a str,
    /// The file it is in.
    pub file: FileId,
}

impl<'a, 'i> Table<'a, 'i> {
    /// The document itself.
    pub fn root(doc: &'a Spanned<DeTable<'i>>, file: FileId) -> Self {
        Self { map: doc.get_ref(), span: doc.span(), ctx: "the scene file".into(), file }
    }

    /// A nested table; `ctx` names it in later messages.
    pub fn of(f: &Field<'a, 'i>, ctx: impl Into<String>) -> Res<Self> {
        match f.node.get_ref() {
            DeValue::Table(map) => Ok(Self { map, span: f.node.span(), ctx: ctx.into(), file: f.file }),
            _ => Err(f.wrong("a table")),
        }
    }

    /// Bytes `range` of this table's file.
    pub fn src(&self, range: ByteRange) -> At {
        At::Src(Span { file: self.file, range })
    }

    /// All entries in the order they are written.
    pub fn entries(&self) -> Vec<(&'a Spanned<DeString<'i>>, &'a Node<'i>)> {
        let mut v: Vec<_> = self.map.iter().collect();
        v.sort_by_key(|(k, _)| k.span().start);
        v
    }

    /// Refuses the first key (in source order) that is not in `allowed`,
    /// suggesting a near key or, failing that, `other(key)` or the full list.
    pub fn allow(&self, allowed: &[&str], other: impl Fn(&str) -> Option<String>) -> Res<()> {
        for (k, _) in self.entries() {
            let key: &str = k.get_ref();
            if allowed.contains(&key) {
                continue;
            }
            let hint = hint::did_you_mean(key, allowed.iter().copied())
                .or_else(|| other(key))
                .unwrap_or_else(|| format!("valid keys here: {}", hint::list(allowed.iter().copied())));
            return Err(Problem::new(
                ErrorKind::UnknownKey { key: key.to_owned(), context: self.ctx.clone() },
                self.src(k.span()),
            )
            .hint(hint));
        }
        Ok(())
    }

    /// True when `key` is present.
    pub fn has(&self, key: &str) -> bool {
        self.map.contains_key(key)
    }

    /// The span of the key `key`, if present.
    pub fn key_span(&self, key: &str) -> Option<ByteRange> {
        self.map.get_key_value(key).map(|(k, _)| k.span())
    }

    /// The error for a required key that is absent, at the table's header.
    pub fn missing(&self, key: &str) -> Problem {
        Problem::new(
            ErrorKind::MissingKey { key: key.to_owned(), context: self.ctx.clone() },
            self.src(self.span.clone()),
        )
    }

    /// Where defaults of this table are reported: its header.
    pub fn at(&self) -> At {
        self.src(self.span.clone())
    }

    /// An optional key converted by `conv`.
    pub fn opt<T>(&self, key: &str, conv: impl Fn(&Field) -> Res<T>) -> Res<Option<Val<T>>> {
        match self.map.get(key) {
            None => Ok(None),
            Some(node) => {
                let f = Field { node, key: key.to_owned(), ctx: &self.ctx, file: self.file };
                Ok(Some(Val::new(conv(&f)?, self.src(node.span()))))
            }
        }
    }

    /// A required key.
    pub fn req<T>(&self, key: &str, conv: impl Fn(&Field) -> Res<T>) -> Res<Val<T>> {
        self.opt(key, conv)?.ok_or_else(|| self.missing(key))
    }

    /// An optional key with a default, reported at the table header.
    pub fn or<T>(&self, key: &str, default: T, conv: impl Fn(&Field) -> Res<T>) -> Res<Val<T>> {
        Ok(self.opt(key, conv)?.unwrap_or_else(|| Val::new(default, self.at())))
    }

    /// A field for `key` bound to this table's context, for callers that walk
    /// nested values themselves.
    pub fn get(&self, key: &str) -> Option<Field<'_, 'i>> {
        self.map.get(key).map(|node| Field { node, key: key.to_owned(), ctx: &self.ctx, file: self.file })
    }
}

impl<'a, 'i> Field<'a, 'i> {
    pub fn span(&self) -> ByteRange {
        self.node.span()
    }

    pub fn at(&self) -> At {
        At::Src(Span { file: self.file, range: self.span() })
    }

    /// The wrong-type error for this value.
    pub fn wrong(&self, expected: &str) -> Problem {
        Problem::new(
            ErrorKind::WrongType {
                key: self.key.clone(),
                context: self.ctx.to_owned(),
                expected: expected.to_owned(),
                found: describe(self.node.get_ref()),
            },
            self.at(),
        )
    }

    /// An array's elements as fields `key[i]`.
    pub fn elements(&self, expected: &str) -> Res<Vec<Field<'a, 'i>>> {
        match self.node.get_ref() {
            DeValue::Array(a) => Ok(a
                .iter()
                .enumerate()
                .map(|(i, node)| Field { node, key: format!("{}[{i}]", self.key), ctx: self.ctx, file: self.file })
                .collect()),
            _ => Err(self.wrong(expected)),
        }
    }
}

/// A value's type for messages.
fn describe(v: &DeValue) -> String {
    match v {
        DeValue::String(s) => format!("a string (\"{s}\")"),
        DeValue::Integer(i) => format!("an integer ({i})"),
        DeValue::Float(x) => format!("a float ({x})"),
        DeValue::Boolean(b) => format!("a boolean ({b})"),
        DeValue::Datetime(_) => "a date-time".into(),
        DeValue::Array(a) if a.is_empty() => "an empty array".into(),
        DeValue::Array(a) if a.len() == 1 => "an array of 1 element".into(),
        DeValue::Array(a) => format!("an array of {} elements", a.len()),
        DeValue::Table(_) => "a table".into(),
    }
}

fn out_of_range(f: &Field, msg: String) -> Problem {
    Problem::new(ErrorKind::OutOfRange(msg), f.at())
}

/// A finite number (integer or float) that fits an `f32`.
pub(crate) fn number(f: &Field) -> Res<f32> {
    let x = match f.node.get_ref() {
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix()).map(|i| i as f64).unwrap_or(f64::INFINITY),
        DeValue::Float(x) => x.as_str().parse::<f64>().unwrap_or(f64::NAN),
        _ => return Err(f.wrong("a number")),
    };
    let y = x as f32;
    if !y.is_finite() {
        let text = match f.node.get_ref() {
            DeValue::Float(x) => x.as_str().to_owned(),
            DeValue::Integer(i) => i.to_string(),
            _ => unreachable!(),
        };
        return Err(out_of_range(f, format!("`{}` in {} must be a finite number, found {text}", f.key, f.ctx))
            .hint("nan and inf are not allowed; numbers must fit a 32-bit float"));
    }
    Ok(y)
}

/// An integer (a float is a type error: counts are never fractional).
pub(crate) fn integer(f: &Field) -> Res<i64> {
    match f.node.get_ref() {
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
            .map_err(|_| out_of_range(f, format!("`{}` in {}: integer {i} does not fit 64 bits", f.key, f.ctx))),
        _ => Err(f.wrong("an integer")),
    }
}

/// A boolean.
pub(crate) fn boolean(f: &Field) -> Res<bool> {
    f.node.get_ref().as_bool().ok_or_else(|| f.wrong("a boolean (true or false)"))
}

/// A string.
pub(crate) fn string(f: &Field) -> Res<String> {
    f.node.get_ref().as_str().map(str::to_owned).ok_or_else(|| f.wrong("a string"))
}

/// A fixed-length array of numbers.
fn numbers<const N: usize>(f: &Field, expected: &str) -> Res<[f32; N]> {
    let elems = f.elements(expected)?;
    if elems.len() != N {
        return Err(f.wrong(expected));
    }
    let mut out = [0.0; N];
    for (o, e) in out.iter_mut().zip(&elems) {
        *o = number(e)?;
    }
    Ok(out)
}

/// A vector `[x, y, z]`.
pub(crate) fn vec3(f: &Field) -> Res<Vec3> {
    numbers::<3>(f, "a vector [x, y, z] of 3 numbers").map(Vec3::from_array)
}

/// A pair `[u, v]`.
pub(crate) fn vec2(f: &Field) -> Res<Vec2> {
    numbers::<2>(f, "a pair [u, v] of 2 numbers").map(Vec2::from_array)
}

/// A colour: `[r, g, b]` or one number for grey.
pub(crate) fn color(f: &Field) -> Res<Vec3> {
    match f.node.get_ref() {
        DeValue::Integer(_) | DeValue::Float(_) => number(f).map(Vec3::splat),
        _ => numbers::<3>(f, "a colour: [r, g, b] or one number").map(Vec3::from_array),
    }
}

/// A material parameter: one number (grey), `[r, g, b]`, or a texture's name.
pub(crate) fn param(f: &Field) -> Res<crate::description::ParamDesc> {
    use crate::description::ParamDesc;
    match f.node.get_ref() {
        DeValue::String(s) => Ok(ParamDesc::Texture(Val::new(s.to_string(), f.at()))),
        DeValue::Integer(_) | DeValue::Float(_) => Ok(ParamDesc::Value(Val::new(number(f).map(Vec3::splat)?, f.at()))),
        DeValue::Array(_) => Ok(ParamDesc::Value(Val::new(
            numbers::<3>(f, "a number, a colour [r, g, b] or a texture name").map(Vec3::from_array)?,
            f.at(),
        ))),
        _ => Err(f.wrong("a number, a colour [r, g, b] or a texture name")),
    }
}

/// A vector `[x, y, z]` or one number for all three (scale factors).
pub(crate) fn vec3_or_number(f: &Field) -> Res<Vec3> {
    match f.node.get_ref() {
        DeValue::Integer(_) | DeValue::Float(_) => number(f).map(Vec3::splat),
        _ => numbers::<3>(f, "a number or a vector [x, y, z]").map(Vec3::from_array),
    }
}

/// Sixteen numbers (a row-major 4×4 matrix).
pub(crate) fn matrix(f: &Field) -> Res<[f32; 16]> {
    numbers::<16>(f, "an array of 16 numbers (a row-major 4×4 matrix)")
}

/// An array whose elements are converted by `conv`, each keeping its span.
pub(crate) fn list<T>(f: &Field, expected: &str, conv: impl Fn(&Field) -> Res<T>) -> Res<Vec<Val<T>>> {
    f.elements(expected)?.iter().map(|e| Ok(Val::new(conv(e)?, e.at()))).collect()
}

/// One of an enumerated set of strings.
pub(crate) fn choice<T: Copy>(f: &Field, what: &str, choices: &[(&str, T)]) -> Res<T> {
    let s = string(f)?;
    lookup(&s, what, choices).map_err(|p| Problem { at: f.at(), ..p })
}

/// A string naming a value of a [`Named`] set (an integrator, a sampling
/// pattern, a filter), by its one spelling.
pub(crate) fn named<T: Named>(f: &Field) -> Res<T> {
    let s = string(f)?;
    lookup_named(&s).map_err(|p| Problem { at: f.at(), ..p })
}

/// [`lookup`] in a [`Named`] set.
pub(crate) fn lookup_named<T: Named>(s: &str) -> Res<T> {
    let choices: Vec<(&str, T)> = T::ALL.iter().map(|v| (v.name(), *v)).collect();
    lookup(s, T::WHAT, &choices)
}

/// `s` looked up in `choices`, or an "unknown <what>" problem with a hint
/// (positioned nowhere; callers place it).
pub(crate) fn lookup<T: Copy>(s: &str, what: &str, choices: &[(&str, T)]) -> Res<T> {
    if let Some(&(_, v)) = choices.iter().find(|(name, _)| *name == s) {
        return Ok(v);
    }
    let names = choices.iter().map(|(n, _)| *n);
    let hint = hint::did_you_mean(s, names.clone()).unwrap_or_else(|| format!("expected one of {}", hint::list(names)));
    Err(Problem::new(ErrorKind::UnknownValue { what: what.to_owned(), value: s.to_owned() }, At::Nowhere).hint(hint))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with_value<T>(src: &str, conv: impl Fn(&Field) -> Res<T>) -> Res<T> {
        let doc = DeTable::parse(src).unwrap();
        let t = Table::root(&doc, FileId(0));
        t.req("x", conv).map(|v| v.v)
    }

    #[test]
    fn numbers_accept_integers_and_refuse_nan_and_overflow() {
        assert_eq!(with_value("x = 3", number).unwrap(), 3.0);
        assert_eq!(with_value("x = -1_000.5", number).unwrap(), -1000.5);
        assert_eq!(with_value("x = 0x10", integer).unwrap(), 16);
        assert_eq!(with_value("x = +5", integer).unwrap(), 5);
        for bad in ["x = nan", "x = -inf", "x = 1e39"] {
            let p = with_value(bad, number).unwrap_err();
            assert!(matches!(*p.kind, ErrorKind::OutOfRange(_)), "{bad}");
            assert_eq!(p.at, At::Src(Span { file: FileId(0), range: 4..bad.len() }));
        }
        assert!(matches!(*with_value("x = 1.5", integer).unwrap_err().kind, ErrorKind::WrongType { .. }));
    }

    #[test]
    fn vectors_and_colours() {
        assert_eq!(with_value("x = [1, 2.5, 3]", vec3).unwrap(), Vec3::new(1.0, 2.5, 3.0));
        assert_eq!(with_value("x = 0.5", color).unwrap(), Vec3::splat(0.5));
        let p = with_value("x = [1, \"a\", 3]", vec3).unwrap_err();
        assert_eq!(p.at, At::Src(Span { file: FileId(0), range: 8..11 }));
        let ErrorKind::WrongType { key, found, .. } = *p.kind else { panic!() };
        assert_eq!((key.as_str(), found.as_str()), ("x[1]", "a string (\"a\")"));
        let p = with_value("x = [1, 2]", vec3).unwrap_err();
        assert_eq!(p.at, At::Src(Span { file: FileId(0), range: 4..10 }));
    }

    #[test]
    fn choices_hint_the_nearest_or_list_all() {
        let c = [("sphere", 0), ("plane", 1)];
        let p = with_value("x = \"sphre\"", |f| choice(f, "object type", &c)).unwrap_err();
        assert_eq!(p.hint.as_deref(), Some("did you mean `sphere`?"));
        let p = with_value("x = \"cone\"", |f| choice(f, "object type", &c)).unwrap_err();
        assert_eq!(p.hint.as_deref(), Some("expected one of `sphere`, `plane`"));
        assert_eq!(p.kind.to_string(), "unknown object type `cone`");
    }
}
