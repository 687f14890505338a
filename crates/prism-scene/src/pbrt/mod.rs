//! The pbrt-v4 front end: a `.pbrt` scene (and the files it includes) → the
//! scene description, rendered as pbrt-v4 would render it, in RGB.
//!
//! It follows pbrt-v4's own parser and scene builder (`parser.cpp`,
//! `scene.cpp`, `paramdict.cpp`) and the file format's documentation; what
//! each directive and parameter becomes, and what is refused or substituted,
//! is `docs/pbrt.md`. The files, one job each:
//!
//! - `lexer`: tokens with byte spans, and the token stream across `Include`s;
//! - `params`: parameter lists and the lookups directives make in them
//!   (an unread parameter is an error, as in pbrt-v4);
//! - `directives`: the loop over directives, the graphics state, transforms,
//!   `Include`/`Import`, object instancing;
//! - `options`: `Camera`, `Film`, `Sampler`, `PixelFilter`, `Integrator` →
//!   `[render]` and `[camera]`;
//! - `shapes`, `materials`, `textures`, `lights`: the world;
//! - `transforms`: the arguments of transform directives, pbrt's matrices;
//! - `spectra`: named spectra and blackbodies as RGB;
//! - `finish`: names resolved, area-light material copies, instances.
//!
//! Strict mode (the default) refuses what Prism cannot render as pbrt-v4
//! would, naming the feature and where it is written; lenient mode
//! (`--lenient`) substitutes the nearest thing Prism has and adds one note
//! per kind of substitution.

mod directives;
mod finish;
mod lexer;
mod lights;
mod materials;
mod options;
mod params;
mod shapes;
mod spectra;
mod textures;
mod transforms;

use crate::error::{At, ErrorKind, Problem, Res};
use crate::format::{Options, Parsed};
use crate::source::SourceMap;

/// Parses the scene file (the source map's root) and what it includes.
pub(crate) fn parse(sources: &mut SourceMap, opts: &Options) -> Res<Parsed> {
    let mut ctx = Ctx { lenient: opts.lenient, notes: Notes::default() };
    if let Some((name, _)) = opts.defines.first() {
        let n = opts.defines.len();
        ctx.notes.add(
            format!(
                "ignored {n} `-D` define{} (`{name}`, ...): pbrt scenes have no parameters",
                if n == 1 { "" } else { "s" }
            ),
            At::Nowhere,
        );
    }
    let desc = directives::parse(sources, &mut ctx)?;
    Ok(Parsed { desc, notes: ctx.notes.render(sources) })
}

/// What every part of the front end shares: the mode and the notes so far.
pub(super) struct Ctx {
    pub lenient: bool,
    pub notes: Notes,
}

impl Ctx {
    /// A feature Prism does not render as pbrt-v4 would: an error in strict
    /// mode; in lenient mode `substitute` (what is rendered instead) is noted
    /// and the caller goes on with it.
    pub fn unsupported(&mut self, what: impl Into<String>, substitute: &str, at: &At) -> Res<()> {
        let what = what.into();
        if self.lenient {
            self.notes.add(format!("{what}: {substitute}"), at.clone());
            return Ok(());
        }
        Err(Problem::new(ErrorKind::Unsupported(what), at.clone())
            .hint(format!("`--lenient` renders it otherwise ({substitute}), with a warning")))
    }
}

/// Warnings for the user, one line per kind, with a count and the first place.
#[derive(Default)]
pub(super) struct Notes {
    kinds: Vec<(String, At, usize)>,
}

impl Notes {
    /// Notes `message` at `at`; a repeated message is counted.
    pub fn add(&mut self, message: String, at: At) {
        match self.kinds.iter_mut().find(|(m, _, _)| *m == message) {
            Some(k) => k.2 += 1,
            None => self.kinds.push((message, at, 1)),
        }
    }

    fn render(self, sources: &SourceMap) -> Vec<String> {
        self.kinds
            .into_iter()
            .map(|(m, at, n)| {
                let place = match &at {
                    At::Src(span) => {
                        let (file, line, col) = crate::error::position(sources, span);
                        format!("{file}:{line}:{col}")
                    }
                    _ => sources.get(sources.root()).name.clone(),
                };
                match n {
                    1 => format!("{m} (at {place})"),
                    n => format!("{m} ({n} times, first at {place})"),
                }
            })
            .collect()
    }
}
