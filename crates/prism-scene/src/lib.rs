//! # prism-scene: scene files → `prism::Scene`
//!
//! This crate owns everything between a scene file on disk and a validated
//! [`prism::Scene`]: reading the file, the native TOML format (specified key by
//! key in `docs/scene-format.md`), the scene description every input format
//! produces, reading and decoding image textures, and the one build step that
//! checks the description and turns it into the render scene. The mesh
//! importers ([`import`]: OBJ + MTL, PLY, glTF) live here too; a scene places
//! their meshes with `type = "mesh"` and `file`, each file read once and shared
//! by all its placements.
//!
//! It must not render, print, parse command-line arguments or decide exit
//! codes (that is `prism` and `prism-cli`), and it must never panic on bad
//! input: every refusal is an [`Error`] naming the file, line and column of the
//! text at fault, with the source line underlined and a hint where a near key
//! or name exists.
//!
//! The pipeline is `parse` (TOML → description: syntax, keys, types and
//! enumerated strings), then [`Overrides`], then `build` (description →
//! scene: ranges, names, geometry, transforms, camera). The TOML document is
//! walked by hand over toml's spanned `DeTable` rather than through serde
//! derives, because derived deserializers lose spans inside tagged enums and
//! cannot point at unknown keys.
//!
//! ```no_run
//! let loaded = prism_scene::load_file(
//!     std::path::Path::new("scenes/whitted.toml"),
//!     &prism_scene::Overrides { spp: Some(1), ..Default::default() },
//! )?;
//! println!("{}", loaded.summary);
//! # Ok::<(), prism_scene::Error>(())
//! ```
#![deny(missing_docs)]

mod build;
mod description;
mod digest;
mod error;
mod format;
mod hint;
pub mod import;
mod mitsuba;
mod model_view;
mod overrides;
mod params;
mod pbrt;
mod source;
mod spectrum;
mod summary;
mod texture_file;
mod toml;

pub use digest::FileDigest;
pub use error::{Error, ErrorKind};
pub use format::Format;
pub use overrides::Overrides;
pub use params::{Param, ParamError, ParamErrorKind, ParamKind, ParamValue, Params};
pub use summary::{MeshFileSummary, Summary};
pub use toml::write::string as toml_string;

use source::SourceMap;
use std::path::Path;

/// A loaded scene and its summary.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The render scene.
    pub scene: prism::Scene,
    /// The render settings the file gives, with the overrides applied.
    pub settings: prism::Settings,
    /// Counts and settings, for display.
    pub summary: Summary,
    /// Things skipped safely while loading (unused mesh-file attributes,
    /// zero-area triangles, ...), each with a count, for the user to see.
    pub warnings: Vec<String>,
    /// Every file the scene read, the scene file first, each once, named
    /// relative to the scene's folder, with its size and content hash: the
    /// scene's identity (a checkpoint records it; resuming and merging
    /// compare it).
    pub files: Vec<FileDigest>,
    /// The scene's parameters by name (camera, materials, lights, object
    /// transforms, background): set them, then [`Params::apply`] them to
    /// `scene` to render it edited without building its meshes again.
    pub params: Params,
}

/// The hint of a repair that `--strict` refused.
const STRICT_HINT: &str =
    "`--strict` refuses what a mesh importer would repair; without it this is a warning and the scene loads";

/// Reads and loads the scene file at `path`, in the format its extension
/// names (`.toml`, `.pbrt`, `.pbrt.gz`, `.xml`) or `overrides.format`; paths
/// inside it (textures, meshes, included files) are relative to its folder.
/// A mesh file (`.obj`, `.ply`, `.gltf`, `.glb`, `.serialized`) without
/// `overrides.format` is rendered alone, as a model viewer shows it: framed
/// by a camera fitted to its bounds (or the file's camera that
/// `overrides.camera` names), on a ground plane, under a studio light.
/// Errors name the file as `path` is written.
pub fn load_file(path: &Path, overrides: &Overrides) -> Result<Loaded, Error> {
    if let Some(view) = ModelView::of(path, overrides)? {
        let (mut sources, preloaded) = view.sources(path, overrides)?;
        let (_, loaded) = describe_and_build(&mut sources, &view.base, Format::Toml, &view.overrides, preloaded)?;
        return Ok(loaded);
    }
    let mut f = SceneFile::open(path, overrides)?;
    let (_, mut loaded) = describe_and_build(&mut f.sources, &f.base, f.format, overrides, None)?;
    loaded.files.insert(0, f.digest);
    Ok(loaded)
}

/// A model file rendered alone (`model_view.rs`).
struct ModelView {
    /// Its folder.
    base: std::path::PathBuf,
    /// The overrides for the scene written for it (the camera taken).
    overrides: Overrides,
}

impl ModelView {
    /// The model view of `path`, when it is a mesh file read as one.
    fn of(path: &Path, overrides: &Overrides) -> Result<Option<Self>, Error> {
        if overrides.format.is_some() || import::MeshFormat::of(path).is_none() {
            return Ok(None);
        }
        let base = path.parent().unwrap_or(Path::new("")).to_owned();
        Ok(Some(Self { base, overrides: Overrides { camera: None, ..overrides.clone() } }))
    }

    /// The scene text as the source map's root, and the model as read.
    fn sources(&self, path: &Path, overrides: &Overrides) -> Result<(SourceMap, Option<build::Preloaded>), Error> {
        let (text, model) = model_view::describe(path, overrides)?;
        let name = format!("{} (model view)", path.display());
        let preloaded = std::fs::canonicalize(path).ok().map(|path| build::Preloaded { path, scene: model });
        Ok((SourceMap::new(&name, text, &self.base), preloaded))
    }
}

/// A scene file read for its front end.
struct SceneFile {
    format: Format,
    /// The file's text (inflated) as the source map's root.
    sources: SourceMap,
    /// Its folder: paths in it are relative to this.
    base: std::path::PathBuf,
    /// Its bytes as stored, for the scene's identity.
    digest: FileDigest,
    /// The path as given, for messages.
    name: String,
}

impl SceneFile {
    /// Reads `path` in the format its extension (or `overrides.format`) names.
    fn open(path: &Path, overrides: &Overrides) -> Result<Self, Error> {
        let name = path.to_string_lossy().into_owned();
        let format = match overrides.format.or_else(|| Format::from_path(path)) {
            Some(f) => f,
            None => return Err(Error::unknown_format(&name)),
        };
        let bytes = std::fs::read(path).map_err(|e| Error::read_file(&name, &e))?;
        let digest = FileDigest::of(Path::new(path.file_name().unwrap_or(path.as_os_str())), &bytes);
        let src = format::text(bytes, path).map_err(|e| Error::read_file(&name, &e))?;
        let base = path.parent().unwrap_or(Path::new("")).to_owned();
        let sources = SourceMap::new(&name, src, &base);
        Ok(Self { format, sources, base, digest, name })
    }
}

/// Loads a scene from TOML text; `file_name` names it in errors and paths
/// are relative to `base_dir`.
pub fn load_str(src: &str, file_name: &str, base_dir: &Path, overrides: &Overrides) -> Result<Loaded, Error> {
    load_text(src.to_owned(), file_name, base_dir, overrides.format.unwrap_or(Format::Toml), overrides)
}

fn load_text(
    src: String,
    file_name: &str,
    base_dir: &Path,
    format: Format,
    overrides: &Overrides,
) -> Result<Loaded, Error> {
    let mut sources = SourceMap::new(file_name, src, base_dir);
    let (_, loaded) = describe_and_build(&mut sources, base_dir, format, overrides, None)?;
    Ok(loaded)
}

/// The front end of `format` over the scene in `sources`.
fn front_end(sources: &mut SourceMap, format: Format, overrides: &Overrides) -> error::Res<format::Parsed> {
    if format != Format::Mitsuba && !overrides.defines.is_empty() {
        return Err(error::Problem::new(
            ErrorKind::Conflict(format!("`-D` sets Mitsuba `<default>` parameters; this is a {format} scene")),
            error::At::Flag("-D"),
        ));
    }
    let opts = format::Options { lenient: overrides.lenient, defines: &overrides.defines };
    match format {
        Format::Toml => Ok(format::Parsed { desc: toml::parse(sources)?, notes: Vec::new() }),
        Format::Pbrt => pbrt::parse(sources, &opts),
        Format::Mitsuba => mitsuba::parse(sources, &opts),
    }
}

/// The description of the scene in `sources` (the front end, then the
/// overrides) and the scene built from it; the build takes a mesh file
/// already read from `preloaded`.
fn describe_and_build(
    sources: &mut SourceMap,
    base_dir: &Path,
    format: Format,
    overrides: &Overrides,
    preloaded: Option<build::Preloaded>,
) -> Result<(description::SceneDesc, Loaded), Error> {
    let run = |sources: &mut SourceMap| {
        if overrides.camera.is_some() {
            return Err(error::Problem::new(
                ErrorKind::Conflict(
                    "`--camera` picks a camera of a model file rendered alone (a glTF camera); a scene file has its \
                     own `[camera]`"
                        .into(),
                ),
                error::At::Flag("--camera"),
            ));
        }
        let format::Parsed { mut desc, notes } = front_end(sources, format, overrides)?;
        overrides::apply(&mut desc.render, overrides)?;
        let mut built = build::build(&desc, sources, preloaded)?;
        if overrides.strict
            && let Some((repair, at)) = built.repairs.drain(..).next()
        {
            return Err(error::Problem::new(ErrorKind::Import(repair), at).hint(STRICT_HINT));
        }
        built.warnings.splice(0..0, notes);
        // A material library that two OBJ files read warns of itself once.
        let mut seen = std::collections::HashSet::new();
        built.warnings.retain(|w| seen.insert(w.clone()));
        Ok((desc, built))
    };
    let (desc, built) = run(sources).map_err(|p| Error::from_problem(p, sources))?;
    // Included scene files are part of the scene's identity too.
    let includes = sources.files().iter().skip(1).map(|f| FileDigest::of(Path::new(&f.name), f.text.as_bytes()));
    let files = includes.chain(built.files).map(|f| f.relative_to(base_dir)).collect();
    let loaded = Loaded {
        scene: built.scene,
        settings: built.settings,
        summary: built.summary,
        warnings: built.warnings,
        files,
        params: built.params,
    };
    Ok((desc, loaded))
}

/// Reads the scene file at `path` and every file it includes and runs its
/// format's front end (syntax, keys, types, Mitsuba's defaults and
/// references), without reading meshes or textures or building the scene:
/// the front end alone, for benchmarks (`prism bench parse`). Returns the
/// bytes of scene text read (the file and its includes, inflated).
pub fn parse_file(path: &Path, overrides: &Overrides) -> Result<usize, Error> {
    let mut f = SceneFile::open(path, overrides)?;
    front_end(&mut f.sources, f.format, overrides).map_err(|p| Error::from_problem(p, &f.sources))?;
    Ok(f.sources.files().iter().map(|f| f.text.len()).sum())
}

/// The parameters whose values the scene file at `path` now gives
/// differently from `params` (those of the scene loaded from it before), or
/// `None` where the file changed in more than parameter values (another
/// object, material type, texture, mesh file, render setting...), which
/// needs [`load_file`]. Only the scene file and its includes are read (the
/// front end, not the build). Set the values returned on `params` and
/// [`Params::apply`] them: the scene is then the one the edited file loads.
/// Errors are the front end's, as [`load_file`] gives them; the build's
/// checks of the values are [`Params::set`]'s.
pub fn reload_params(path: &Path, overrides: &Overrides, params: &Params) -> Result<Option<Vec<Param>>, Error> {
    if overrides.camera.is_some() || ModelView::of(path, overrides)?.is_some() {
        return Ok(None);
    }
    let mut f = SceneFile::open(path, overrides)?;
    let mut parse = || {
        let mut parsed = front_end(&mut f.sources, f.format, overrides)?;
        overrides::apply(&mut parsed.desc.render, overrides)?;
        Ok(parsed.desc)
    };
    let desc = parse().map_err(|p| Error::from_problem(p, &f.sources))?;
    Ok(params.changes(&desc, &f.sources))
}

/// A scene file converted to Prism's TOML ([`convert_file`]).
#[derive(Clone, Debug)]
pub struct Converted {
    /// The TOML text.
    pub toml: String,
    /// What the front end substituted or skipped (as [`Loaded::warnings`]).
    pub warnings: Vec<String>,
}

/// Reads the scene file at `path` in any format, checks it as
/// [`load_file`] does (the overrides applied), and writes it as Prism TOML
/// to be saved at `out`: mesh and image files are referenced by paths
/// relative to `out`'s folder, never inlined, and every value is written so
/// that rendering the TOML gives the same image as rendering `path`, bit for
/// bit.
pub fn convert_file(path: &Path, overrides: &Overrides, out: &Path) -> Result<Converted, Error> {
    let out_dir = out.parent().unwrap_or(Path::new(""));
    if let Some(view) = ModelView::of(path, overrides)? {
        let (mut sources, preloaded) = view.sources(path, overrides)?;
        let (desc, loaded) = describe_and_build(&mut sources, &view.base, Format::Toml, &view.overrides, preloaded)?;
        let toml = toml::write::write(&desc, &sources, out_dir, &path.to_string_lossy());
        return Ok(Converted { toml, warnings: loaded.warnings });
    }
    let mut f = SceneFile::open(path, overrides)?;
    let (desc, loaded) = describe_and_build(&mut f.sources, &f.base, f.format, overrides, None)?;
    let toml = toml::write::write(&desc, &f.sources, out_dir, &f.name);
    Ok(Converted { toml, warnings: loaded.warnings })
}
