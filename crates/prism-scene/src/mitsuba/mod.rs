//! placeholder
use crate::error::{At, ErrorKind, Problem, Res};
use crate::format::{Options, Parsed};
use crate::source::SourceMap;

pub(crate) fn parse(_sources: &mut SourceMap, _opts: &Options) -> Res<Parsed> {
    Err(Problem::new(ErrorKind::Unsupported("mitsuba scenes".into()), At::Nowhere))
}
