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
        BenchCommand::Parse(p) => parse(p),
    }
}

/// `prism bench parse`: the front end's throughput on one file.
fn parse(a: &crate::args::ParseArgs) -> Result<()> {
    let o = a.overrides.to_overrides();
    let mut times = Vec::new();
    let mut bytes = 0;
    for _ in 0..a.runs.max(1) {
        let t = std::time::Instant::now();
        bytes = prism_scene::parse_file(&a.scene, &o)?;
        times.push(t.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    let (best, median) = (times[0], times[times.len() / 2]);
    let mb = bytes as f64 / 1e6;
    super::print(&format!(
        "{}: {mb:.1} MB of scene text parsed in {:.1} ms (best of {}), {:.0} MB/s; median {:.1} ms, {:.0} MB/s\n",
        a.scene.display(),
        best * 1e3,
        times.len(),
        mb / best,
        median * 1e3,
        mb / median
    ))
}
