//! Scene file formats: which front end reads a file, and what every front end
//! gives the build.

use crate::description::SceneDesc;
use std::path::Path;

/// A scene file format, chosen by extension or by `--format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Prism's own TOML (`docs/scene-format.md`).
    Toml,
    /// pbrt-v4's scene format (`docs/pbrt.md`), plain or gzipped.
    Pbrt,
    /// Mitsuba 3's XML (`docs/mitsuba.md`).
    Mitsuba,
}

impl Format {
    /// Every format, for messages.
    pub const ALL: [Format; 3] = [Format::Toml, Format::Pbrt, Format::Mitsuba];

    /// The name `--format` takes.
    pub fn name(self) -> &'static str {
        match self {
            Format::Toml => "toml",
            Format::Pbrt => "pbrt",
            Format::Mitsuba => "mitsuba",
        }
    }

    /// The format a path's extension names: `.toml`, `.pbrt` or `.pbrt.gz`,
    /// `.xml`.
    pub fn from_path(path: &Path) -> Option<Format> {
        let name = path.file_name()?.to_string_lossy().to_ascii_lowercase();
        if name.ends_with(".toml") {
            Some(Format::Toml)
        } else if name.ends_with(".pbrt") || name.ends_with(".pbrt.gz") {
            Some(Format::Pbrt)
        } else if name.ends_with(".xml") {
            Some(Format::Mitsuba)
        } else {
            None
        }
    }
}

impl std::str::FromStr for Format {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        Format::ALL.into_iter().find(|f| f.name() == s).ok_or_else(|| {
            format!("unknown scene format `{s}` (expected {})", crate::hint::list(Format::ALL.map(Format::name)))
        })
    }
}

impl std::fmt::Display for Format {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What a front end is told besides the files.
// Read by the pbrt and Mitsuba front ends, still placeholders here: without
// this, `cargo clippy -- -D warnings` refuses the crate.
#[allow(dead_code)]
pub(crate) struct Options<'a> {
    /// Substitute, warn and go on where strict mode refuses.
    pub lenient: bool,
    /// `-D name=value` (Mitsuba `<default>`s).
    pub defines: &'a [(String, String)],
}

/// What a front end gives the build.
pub(crate) struct Parsed {
    pub desc: SceneDesc,
    /// Warnings: what lenient mode substituted (one per kind), what was
    /// rendered otherwise than the file asks ("bdpt rendered as path").
    pub notes: Vec<String>,
}

/// A scene file's text: gzip-compressed files (`.gz`) are inflated.
pub(crate) fn text(bytes: Vec<u8>, path: &Path) -> std::io::Result<String> {
    let bytes = if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("gz")) {
        use std::io::Read;
        let mut out = Vec::new();
        flate2::read::MultiGzDecoder::new(&bytes[..]).read_to_end(&mut out)?;
        out
    } else {
        bytes
    };
    String::from_utf8(bytes).map_err(|e| std::io::Error::new(std::io::ErrorKind::InvalidData, e.utf8_error()))
}
