//! The source map: every file a scene description was read from (the scene
//! file and the files it includes), and where in them each value was
//! written ([`At`]). Front ends register files here; errors and relative
//! paths are resolved through it, so a value from an included file names that
//! file, its line and column, and the include chain.

use std::ops::Range;
use std::path::{Path, PathBuf};

/// A file of the [`SourceMap`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) struct FileId(pub u32);

/// Bytes `range` of file `file`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Span {
    pub file: FileId,
    pub range: Range<usize>,
}

/// Where a value came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) enum At {
    /// Bytes of a source file.
    Src(Span),
    /// A command-line override, named by its flag (`--spp`).
    Flag(&'static str),
    /// Nowhere in particular (a whole missing table): reported at the scene
    /// file itself.
    Nowhere,
}

impl At {
    /// The start of the text it names, for ordering two places of one file.
    pub fn start(&self) -> Option<usize> {
        match self {
            At::Src(s) => Some(s.range.start),
            _ => None,
        }
    }
}

/// One source file.
#[derive(Clone, Debug)]
pub(crate) struct SourceFile {
    /// The name errors give it: the path as the user or the including file
    /// wrote it, joined to the including file's folder.
    pub name: String,
    /// Its text.
    pub text: String,
    /// The folder paths written in it are relative to.
    pub dir: PathBuf,
    /// The `include` that brought it in, or `None` for the scene file.
    pub included_from: Option<Span>,
}

/// Every file of one scene, the scene file first.
#[derive(Clone, Debug, Default)]
pub(crate) struct SourceMap {
    files: Vec<SourceFile>,
}

impl SourceMap {
    /// A map of the scene file alone.
    pub fn new(name: &str, text: String, dir: &Path) -> Self {
        let mut map = Self::default();
        map.add(SourceFile { name: name.to_owned(), text, dir: dir.to_owned(), included_from: None });
        map
    }

    /// Registers a file.
    pub fn add(&mut self, file: SourceFile) -> FileId {
        self.files.push(file);
        FileId(self.files.len() as u32 - 1)
    }

    /// The scene file.
    pub fn root(&self) -> FileId {
        FileId(0)
    }

    /// A file.
    pub fn get(&self, id: FileId) -> &SourceFile {
        &self.files[id.0 as usize]
    }

    /// Every file, the scene file first.
    pub fn files(&self) -> &[SourceFile] {
        &self.files
    }

    /// The folder a path written at `at` is relative to: that of the file it
    /// is written in (an override's or a default's: the scene file's).
    pub fn dir_of(&self, at: &At) -> &Path {
        match at {
            At::Src(s) => &self.get(s.file).dir,
            _ => &self.get(self.root()).dir,
        }
    }

    /// The includes that led to `file`, innermost first.
    pub fn chain(&self, file: FileId) -> Vec<&Span> {
        let mut out = Vec::new();
        let mut f = file;
        while let Some(s) = &self.get(f).included_from {
            out.push(s);
            f = s.file;
        }
        out
    }
}
