//! Errors that point into the scene's files.
//!
//! Parsing and building report a crate-internal [`Problem`]: a kind, where it
//! happened ([`At`], a span of a file of the [`SourceMap`]) and an optional
//! hint. At the crate boundary it becomes the public [`Error`], which owns
//! the file name, line, column, the source line and the include chain, so
//! that it renders on its own, rustc style:
//!
//! ```text
//! error: unknown key `colr` in material `red`
//!   --> scenes/foo.toml:12:1
//!    |
//! 12 | colr = [1, 0, 0]
//!    | ^^^^
//!    = hint: did you mean `color`?
//! ```
//!
//! An error in an included file adds one `= note: included from FILE:LINE:COL`
//! line per include, innermost first. The kinds are worded for any front end
//! (TOML today, pbrt-v4 and Mitsuba XML next): the front end names its
//! format in [`ErrorKind::Syntax`] and words the contexts ("material `red`").

use std::fmt;
use std::ops::Range;

pub(crate) use crate::source::At;
use crate::source::{SourceMap, Span};

/// A byte range of one source text.
pub(crate) type ByteRange = Range<usize>;

/// An error before it is tied to a file: what, where, and how to fix it.
#[derive(Clone, Debug)]
pub(crate) struct Problem {
    /// Boxed: a `Res` is returned by nearly every function and the kinds are large.
    pub kind: Box<ErrorKind>,
    pub at: At,
    pub hint: Option<String>,
}

impl Problem {
    pub fn new(kind: ErrorKind, at: At) -> Self {
        Self { kind: Box::new(kind), at, hint: None }
    }

    pub fn hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }
}

/// The crate-internal result type.
pub(crate) type Res<T> = Result<T, Problem>;

/// What went wrong while loading a scene.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A scene file (or one it includes) could not be read.
    #[error("cannot read scene file `{path}`: {reason}")]
    ReadFile {
        /// The path as given.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A scene file whose extension names no format Prism reads.
    #[error("cannot tell the format of scene file `{path}` (expected .toml, .pbrt, .pbrt.gz or .xml)")]
    UnknownFormat {
        /// The path as given.
        path: String,
    },
    /// A feature of the file's format that Prism does not render (strict
    /// mode; `--lenient` substitutes and warns).
    #[error("unsupported: {0}")]
    Unsupported(String),
    /// The file is not valid in its format (TOML, ...).
    #[error("invalid {format}: {message}")]
    Syntax {
        /// The format, as users know it ("TOML").
        format: &'static str,
        /// What the format's parser said.
        message: String,
    },
    /// A key that the table does not accept.
    #[error("unknown key `{key}` in {context}")]
    UnknownKey {
        /// The key as written.
        key: String,
        /// The table it is in, e.g. "material `red`".
        context: String,
    },
    /// A required key is absent.
    #[error("missing required key `{key}` in {context}")]
    MissingKey {
        /// The key that is needed.
        key: String,
        /// The table that lacks it.
        context: String,
    },
    /// A value of the wrong type.
    #[error("wrong type for `{key}` in {context}: expected {expected}, found {found}")]
    WrongType {
        /// The key (with an index for array elements, e.g. `eye[1]`).
        key: String,
        /// The table it is in.
        context: String,
        /// What the key takes.
        expected: String,
        /// What was written.
        found: String,
    },
    /// A string that is not one of an enumerated set.
    #[error("unknown {what} `{value}`")]
    UnknownValue {
        /// What the string names, e.g. "object type".
        what: String,
        /// The string as written.
        value: String,
    },
    /// A reference to a material or texture that is not defined.
    #[error("undefined {what} `{name}` in {context}")]
    Undefined {
        /// "material" or "texture".
        what: String,
        /// The name referenced.
        name: String,
        /// Where it is referenced.
        context: String,
    },
    /// A number outside the range the key accepts.
    #[error("{0}")]
    OutOfRange(String),
    /// Geometry that cannot be rendered (degenerate, non-planar, bad indices).
    #[error("{0}")]
    Geometry(String),
    /// A transform that cannot be built or inverted.
    #[error("{0}")]
    Transform(String),
    /// A camera that cannot be set up.
    #[error("{0}")]
    Camera(String),
    /// Keys that contradict each other or do not apply together.
    #[error("{0}")]
    Conflict(String),
    /// A texture image that cannot be read or decoded.
    #[error("cannot read texture image `{path}`: {reason}")]
    TextureImage {
        /// The path as written in the scene.
        path: String,
        /// Why.
        reason: String,
    },
    /// A mesh file that cannot be imported: the error names the mesh file and
    /// where in it (line, byte offset or JSON path); the scene location is
    /// its `file = ...` key.
    #[error("cannot import {0}")]
    Import(crate::import::ImportError),
    /// The renderer refused the built scene (a bug in the build step).
    #[error("the renderer refused the scene: {0}")]
    Scene(prism::SceneError),
}

/// A scene loading error with its location, ready to print.
///
/// Boxed so that `Result<Loaded, Error>` stays small.
#[derive(Clone, Debug)]
pub struct Error(Box<Details>);

#[derive(Clone, Debug)]
struct Details {
    kind: ErrorKind,
    file: String,
    line: Option<usize>,
    column: Option<usize>,
    snippet: Option<Snippet>,
    hint: Option<String>,
    flag: Option<&'static str>,
    /// The includes that led to the file, innermost first: file, line, column.
    included_from: Vec<(String, usize, usize)>,
}

/// The source line an error points at and the underlined part of it.
#[derive(Clone, Debug)]
struct Snippet {
    text: String,
    /// Characters before the underline.
    start: usize,
    /// Characters underlined (at least 1).
    len: usize,
}

impl Error {
    /// The file being loaded, as named by the caller.
    pub fn file(&self) -> &str {
        &self.0.file
    }

    /// The 1-based line of the offending text, when the error has a place.
    pub fn line(&self) -> Option<usize> {
        self.0.line
    }

    /// The 1-based column (in characters) of the offending text.
    pub fn column(&self) -> Option<usize> {
        self.0.column
    }

    /// What went wrong.
    pub fn kind(&self) -> &ErrorKind {
        &self.0.kind
    }

    /// A suggestion for fixing it, if there is one.
    pub fn hint(&self) -> Option<&str> {
        self.0.hint.as_deref()
    }

    /// The command-line override flag that caused the error, if any.
    pub fn flag(&self) -> Option<&str> {
        self.0.flag
    }

    /// Where the file at fault was included from, innermost first: the
    /// including file, line and column of each `include`.
    pub fn included_from(&self) -> &[(String, usize, usize)] {
        &self.0.included_from
    }

    pub(crate) fn read_file(path: &str, err: &std::io::Error) -> Self {
        Self(Box::new(Details {
            kind: ErrorKind::ReadFile { path: path.to_owned(), reason: io_reason(err) },
            file: path.to_owned(),
            line: None,
            column: None,
            snippet: None,
            hint: None,
            flag: None,
            included_from: Vec::new(),
        }))
    }

    pub(crate) fn unknown_format(path: &str) -> Self {
        Self(Box::new(Details {
            kind: ErrorKind::UnknownFormat { path: path.to_owned() },
            file: path.to_owned(),
            line: None,
            column: None,
            snippet: None,
            hint: Some("name the format with `--format toml|pbrt|mitsuba`".to_owned()),
            flag: None,
            included_from: Vec::new(),
        }))
    }

    pub(crate) fn from_problem(p: Problem, sources: &SourceMap) -> Self {
        let (mut line, mut column, mut snippet, mut flag) = (None, None, None, None);
        let mut file = sources.root();
        let mut included_from = Vec::new();
        match p.at {
            At::Src(span) => {
                file = span.file;
                let loc = locate(&sources.get(file).text, span.range);
                line = Some(loc.line);
                column = Some(loc.snippet.start + 1);
                snippet = Some(loc.snippet);
                included_from = sources.chain(file).into_iter().map(|s| position(sources, s)).collect();
            }
            At::Flag(f) => flag = Some(f),
            At::Nowhere => {}
        }
        let name = sources.get(file).name.clone();
        Self(Box::new(Details { kind: *p.kind, file: name, line, column, snippet, hint: p.hint, flag, included_from }))
    }
}

/// An I/O error's message without Rust's " (os error N)" suffix.
pub(crate) fn io_reason(err: &std::io::Error) -> String {
    let s = err.to_string();
    match s.find(" (os error ") {
        Some(i) => s[..i].to_owned(),
        None => s,
    }
}

/// The file name, 1-based line and column (in characters) of `span`.
pub(crate) fn position(sources: &SourceMap, span: &Span) -> (String, usize, usize) {
    let f = sources.get(span.file);
    let loc = locate(&f.text, span.range.clone());
    (f.name.clone(), loc.line, loc.snippet.start + 1)
}

struct Location {
    line: usize,
    snippet: Snippet,
}

/// Line, column and underline of a byte span (clamped to the source).
fn locate(src: &str, span: ByteRange) -> Location {
    let mut start = span.start.min(src.len());
    while !src.is_char_boundary(start) {
        start -= 1;
    }
    let line_start = src[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = src[start..].find('\n').map_or(src.len(), |i| start + i);
    let text = src[line_start..line_end].trim_end_matches('\r');
    let line = src[..line_start].matches('\n').count() + 1;
    let before = src[line_start..start].chars().count();
    // A span that starts in a line's trailing `\r` (or at the end of a file
    // ending in one) starts after the trimmed text: underline one column there.
    let mut end = span.end.clamp(start, (line_start + text.len()).max(start));
    while !src.is_char_boundary(end) {
        end -= 1;
    }
    let len = src[start..end].chars().count().max(1);
    Location { line, snippet: Snippet { text: text.to_owned(), start: before, len } }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "error: {}", self.0.kind)?;
        if let Some(flag) = self.0.flag {
            write!(f, " (from `{flag}`)")?;
        }
        let width = self.0.line.map_or(1, |l| l.to_string().len());
        let pad = " ".repeat(width);
        match (self.0.line, self.0.column, &self.0.snippet) {
            (Some(line), Some(col), Some(s)) => {
                write!(f, "\n{pad}--> {}:{line}:{col}", self.0.file)?;
                write!(f, "\n{pad} |")?;
                write!(f, "\n{line} | {}", s.text)?;
                // Keep tabs so the caret lines up under the text.
                let lead: String = s.text.chars().take(s.start).map(|c| if c == '\t' { '\t' } else { ' ' }).collect();
                write!(f, "\n{pad} | {lead}{}", "^".repeat(s.len))?;
            }
            _ if self.0.flag.is_none() && !matches!(self.0.kind, ErrorKind::ReadFile { .. }) => {
                write!(f, "\n{pad}--> {}", self.0.file)?;
            }
            _ => {}
        }
        for (file, line, col) in &self.0.included_from {
            write!(f, "\n{pad} = note: included from {file}:{line}:{col}")?;
        }
        if let Some(hint) = &self.0.hint {
            write!(f, "\n{pad} = hint: {hint}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Error {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn renders_like_rustc() {
        let src = "[materials.red]\ncolr = [1, 0, 0]\n";
        let at = At::Src(Span { file: crate::source::FileId(0), range: 16..20 });
        let p = Problem::new(ErrorKind::UnknownKey { key: "colr".into(), context: "material `red`".into() }, at)
            .hint("did you mean `color`?");
        let e = Error::from_problem(p, &SourceMap::new("scenes/foo.toml", src.into(), std::path::Path::new("scenes")));
        assert_eq!((e.line(), e.column()), (Some(2), Some(1)));
        assert_eq!(
            e.to_string(),
            "error: unknown key `colr` in material `red`\n \
             --> scenes/foo.toml:2:1\n  |\n2 | colr = [1, 0, 0]\n  | ^^^^\n  = hint: did you mean `color`?"
        );
    }

    #[test]
    fn columns_count_characters_and_spans_stop_at_the_line_end() {
        let src = "a = \"é\"\nname = \"x\nyz\"";
        let start = src.find("name").unwrap() + 7;
        let loc = locate(src, start..src.len());
        assert_eq!((loc.line, loc.snippet.start, loc.snippet.len), (2, 7, 2));
        let loc = locate(src, 6..7);
        assert_eq!((loc.line, loc.snippet.start), (1, 5));
        let loc = locate("x = ", 4..4);
        assert_eq!((loc.line, loc.snippet.start, loc.snippet.len), (1, 4, 1));
        let loc = locate("x = 1\n", 6..6);
        assert_eq!((loc.line, loc.snippet.text.as_str()), (2, ""));
    }

    #[test]
    fn errors_can_cross_threads() {
        fn send_sync<T: Send + Sync + 'static>() {}
        send_sync::<Error>();
    }

    #[test]
    fn os_error_suffix_is_dropped() {
        let e = std::io::Error::from_raw_os_error(2);
        assert_eq!(io_reason(&e), "No such file or directory");
    }
}
