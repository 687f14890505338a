//! Typed reads from the glTF JSON document, each refusal naming its JSON path.

use super::super::{ImportError, Location};
use serde_json::{Map, Value};
use std::path::Path;

/// The file being read, so every error names it.
#[derive(Clone, Copy)]
pub(super) struct Cx<'a> {
    pub file: &'a Path,
}

impl Cx<'_> {
    /// An error at a JSON path.
    pub fn at(&self, path: &str, message: impl Into<String>) -> ImportError {
        self.located(Location::Json(path.to_owned()), message)
    }

    /// An error at any location.
    pub fn located(&self, location: Location, message: impl Into<String>) -> ImportError {
        ImportError { file: self.file.to_path_buf(), location, message: message.into() }
    }
}

pub(super) type R<T> = Result<T, ImportError>;

/// A JSON object and where it is in the document.
#[derive(Clone)]
pub(super) struct Obj<'a> {
    pub map: &'a Map<String, Value>,
    pub path: String,
    pub cx: Cx<'a>,
}

/// A short name for a JSON value's kind, for "expected …, found …" messages.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

impl<'a> Obj<'a> {
    /// The path of a key of this object.
    pub fn key_path(&self, key: &str) -> String {
        if self.path.is_empty() { key.to_owned() } else { format!("{}.{key}", self.path) }
    }

    fn err(&self, key: &str, message: impl Into<String>) -> ImportError {
        self.cx.at(&self.key_path(key), message)
    }

    pub fn has(&self, key: &str) -> bool {
        self.map.contains_key(key)
    }

    /// A non-negative integer, or `None` when absent.
    pub fn opt_uint(&self, key: &str) -> R<Option<u64>> {
        match self.map.get(key) {
            None => Ok(None),
            Some(v) => match v.as_u64() {
                Some(n) => Ok(Some(n)),
                None => Err(self.err(key, format!("expected a non-negative integer, found {}", show(v)))),
            },
        }
    }

    /// A required non-negative integer.
    pub fn uint(&self, key: &str) -> R<u64> {
        self.opt_uint(key)?.ok_or_else(|| self.err(key, "missing (required)"))
    }

    /// An index into the top-level array `array` of length `len`, or `None` when absent.
    pub fn opt_index(&self, key: &str, array: &str, len: usize) -> R<Option<usize>> {
        match self.opt_uint(key)? {
            None => Ok(None),
            Some(i) if i < len as u64 => Ok(Some(i as usize)),
            Some(i) => Err(self.err(key, format!("{array}[{i}] does not exist (the file has {len} {array})"))),
        }
    }

    /// A required index into the top-level array `array` of length `len`.
    pub fn index(&self, key: &str, array: &str, len: usize) -> R<usize> {
        self.opt_index(key, array, len)?.ok_or_else(|| self.err(key, "missing (required)"))
    }

    /// A finite number, or `None` when absent.
    pub fn opt_f64(&self, key: &str) -> R<Option<f64>> {
        match self.map.get(key) {
            None => Ok(None),
            Some(v) => match v.as_f64() {
                Some(x) if x.is_finite() => Ok(Some(x)),
                _ => Err(self.err(key, format!("expected a finite number, found {}", show(v)))),
            },
        }
    }

    /// An array of exactly `N` finite numbers, or `None` when absent.
    pub fn opt_floats<const N: usize>(&self, key: &str) -> R<Option<[f64; N]>> {
        let Some(v) = self.map.get(key) else { return Ok(None) };
        let wrong = || self.err(key, format!("expected an array of {N} numbers, found {}", show(v)));
        let items = v.as_array().ok_or_else(wrong)?;
        if items.len() != N {
            return Err(wrong());
        }
        let mut out = [0.0; N];
        for (k, (o, item)) in out.iter_mut().zip(items).enumerate() {
            *o = match item.as_f64() {
                Some(x) if x.is_finite() => x,
                _ => {
                    return Err(
                        self.err(&format!("{key}[{k}]"), format!("expected a finite number, found {}", show(item)))
                    );
                }
            };
        }
        Ok(Some(out))
    }

    pub fn opt_bool(&self, key: &str) -> R<Option<bool>> {
        match self.map.get(key) {
            None => Ok(None),
            Some(Value::Bool(b)) => Ok(Some(*b)),
            Some(v) => Err(self.err(key, format!("expected true or false, found {}", show(v)))),
        }
    }

    pub fn opt_str(&self, key: &str) -> R<Option<&'a str>> {
        match self.map.get(key) {
            None => Ok(None),
            Some(Value::String(s)) => Ok(Some(s)),
            Some(v) => Err(self.err(key, format!("expected a string, found {}", show(v)))),
        }
    }

    /// A nested object, or `None` when absent.
    pub fn opt_obj(&self, key: &str) -> R<Option<Obj<'a>>> {
        match self.map.get(key) {
            None => Ok(None),
            Some(Value::Object(map)) => Ok(Some(Obj { map, path: self.key_path(key), cx: self.cx })),
            Some(v) => Err(self.err(key, format!("expected an object, found {}", show(v)))),
        }
    }

    /// An array (empty when absent).
    pub fn array(&self, key: &str) -> R<&'a [Value]> {
        match self.map.get(key) {
            None => Ok(&[]),
            Some(Value::Array(items)) => Ok(items),
            Some(v) => Err(self.err(key, format!("expected an array, found {}", show(v)))),
        }
    }

    /// An array of indices into the top-level array `array` of length `len` (empty when absent).
    pub fn indices(&self, key: &str, array: &str, len: usize) -> R<Vec<usize>> {
        let items = self.array(key)?;
        let mut out = Vec::with_capacity(items.len());
        for (k, item) in items.iter().enumerate() {
            let at = || self.key_path(&format!("{key}[{k}]"));
            let i = item
                .as_u64()
                .ok_or_else(|| self.cx.at(&at(), format!("expected a non-negative integer, found {}", show(item))))?;
            if i >= len as u64 {
                return Err(self.cx.at(&at(), format!("{array}[{i}] does not exist (the file has {len} {array})")));
            }
            out.push(i as usize);
        }
        Ok(out)
    }
}

/// Element `i` of the array `items`, whose path is `name`, as an object.
pub(super) fn element<'a>(cx: Cx<'a>, items: &'a [Value], i: usize, name: &str) -> R<Obj<'a>> {
    let path = format!("{name}[{i}]");
    match items.get(i) {
        Some(Value::Object(map)) => Ok(Obj { map, path, cx }),
        Some(v) => Err(cx.at(&path, format!("expected an object, found {}", show(v)))),
        None => Err(cx.at(&path, format!("does not exist (the file has {} {name})", items.len()))),
    }
}

/// A value for a message: short ones in full, long ones by kind.
fn show(v: &Value) -> String {
    match v {
        Value::Number(_) | Value::Bool(_) | Value::Null => v.to_string(),
        Value::String(s) if s.len() <= 40 => format!("{s:?}"),
        _ => kind(v).to_owned(),
    }
}
