//! `prism bench`: the benchmarks of `prism-bench`, from the command line.

use crate::args::{BenchArgs, BenchCommand};
use anyhow::Result;

/// `prism bench`.
pub(super) fn run(a: &BenchArgs) -> Result<()> {
    match &a.command {
        BenchCommand::Rays(r) => {
            let (mut out, mut err) = (std::io::stdout().lock(), std::io::stderr().lock());
            Ok(prism_bench::run_rays(&r.to_options(), &mut out, &mut err)?)
        }
    }
}
