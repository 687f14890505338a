//! `prism bench`: benchmarks of the renderer library, run from the command line.
//!
//! `prism bench rays MESH` traces the ray set of `../shared/bench/rays/RAYS.md`
//! (contract v1) through one [`prism::TriangleMesh`], exactly as the Embree
//! harness beside that file traces it through `rtcIntersect1` / `rtcOccluded1`:
//! the same rays bit for bit ([`rays`]), the same timed region ([`trace`]) and
//! the same checksums ([`checksum`]), so the two can be compared number for
//! number and, with `--dump`, pixel for pixel (`tools/compare_dumps.py`).

pub mod checksum;
pub mod rays;
mod report;
pub mod trace;

use anyhow::{Context, Result, bail};
use checksum::{Checksum, checksum_hits, checksum_occlusion};
use clap::{Args, Subcommand};
use prism::math::Ray;
use prism::{TriangleMesh, Vec3};
use rays::{RayRecord, RaySpec};
use std::path::{Path, PathBuf};
use std::time::Instant;
use trace::{Hits, Occlusion, PassTime, TILE};

/// `prism bench`.
#[derive(Debug, Args)]
pub struct BenchArgs {
    /// Which benchmark.
    #[command(subcommand)]
    pub command: BenchCommand,
}

/// The benchmarks.
#[derive(Debug, Subcommand)]
pub enum BenchCommand {
    /// Trace the RAYS.md ray set (primary, shadow and diffuse-bounce rays) through
    /// a mesh's BVH: checksums to compare with Embree's, and Mrays/s.
    #[command(after_help = RAYS_HELP)]
    Rays(RaysArgs),
}

const RAYS_HELP: &str = "\
For each category it prints rays, hits, sum_t, sum_prim, the FNV-1a hash of the
per-pixel results (RAYS.md section 6) and Mrays/s (best and median of the timed
passes, after one untimed warm-up pass). The mesh is OBJ or PLY.

Example:
  prism bench rays ../shared/data/dragon/dragon_vrip.ply --threads 2 --dump /tmp/prism-dump
  python3 ../shared/bench/rays/tools/compare_dumps.py \\
      /tmp/embree-dump/dragon_vrip.ply_medium /tmp/prism-dump/dragon_vrip.ply_prism";

/// `prism bench rays`.
#[derive(Debug, Args)]
pub struct RaysArgs {
    /// The mesh file (OBJ or PLY).
    #[arg(value_name = "MESH")]
    pub mesh: PathBuf,
    /// Tracing threads; 0 uses every core.
    #[arg(short = 't', long, value_name = "T", default_value_t = 0,
          value_parser = clap::value_parser!(u32).range(0..=4096))]
    pub threads: u32,
    /// The image is N×N pixels; N a multiple of 16.
    #[arg(long, value_name = "N", default_value_t = 1024, value_parser = parse_size)]
    pub size: usize,
    /// Timed passes per category (after one untimed warm-up pass).
    #[arg(long, value_name = "R", default_value_t = 5,
          value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub reps: u32,
    /// Write the per-pixel results of RAYS.md section 7 to DIR, as
    /// `<mesh file name>_prism_{primary_prim.u32,primary_t.f32,...}`.
    #[arg(long, value_name = "DIR")]
    pub dump: Option<PathBuf>,
    /// With --dump, also write the rays (`_rays_{primary,shadow,bounce}.ray`, 8 f32 per pixel).
    #[arg(long, requires = "dump")]
    pub dump_rays: bool,
    /// One JSON object per category on standard output, one per line; the
    /// mesh and BVH lines go to standard error.
    #[arg(long)]
    pub json: bool,
}

/// A multiple of 16 from 16 to 16384.
fn parse_size(s: &str) -> Result<usize, String> {
    let n: usize = s.parse().map_err(|_| format!("'{s}' is not a whole number"))?;
    if n == 0 || n % TILE != 0 || n > 16384 {
        return Err(format!("{n} is not a multiple of {TILE} from {TILE} to 16384"));
    }
    Ok(n)
}

/// Runs `prism bench`.
pub fn run(a: &BenchArgs) -> Result<()> {
    match &a.command {
        BenchCommand::Rays(r) => rays_command(r),
    }
}

/// One category's result.
#[derive(Clone, Debug, PartialEq)]
pub struct CategoryResult {
    /// `primary`, `shadow` or `bounce`.
    pub name: &'static str,
    /// The checksums of the last pass (every pass is checked to give the same).
    pub checksum: Checksum,
    /// Each timed pass's time.
    pub passes: Vec<PassTime>,
}

impl CategoryResult {
    /// Best and median Mrays/s.
    pub fn mrays(&self) -> (f64, f64) {
        let secs: Vec<f64> = self.passes.iter().map(|p| p.wall).collect();
        trace::mrays(self.checksum.rays, &secs)
    }

    /// The CPU share of the fastest pass's threads (see [`PassTime::cpu_share`]).
    pub fn cpu_share(&self, threads: usize) -> Option<f64> {
        let best = self.passes.iter().min_by(|a, b| a.wall.total_cmp(&b.wall))?;
        best.cpu_share(threads)
    }
}

/// What one run of the benchmark measured, and the per-pixel results.
pub struct RaysRun {
    /// Camera and light.
    pub spec: RaySpec,
    /// Tracing threads.
    pub threads: usize,
    /// Primary, shadow, bounce.
    pub categories: [CategoryResult; 3],
    /// Per-pixel primary distances and primIDs.
    pub primary: (Vec<f32>, Vec<u32>),
    /// Per-pixel occlusion flags (false where there is no shadow ray).
    pub shadow: Vec<bool>,
    /// Per-pixel bounce distances and primIDs.
    pub bounce: (Vec<f32>, Vec<u32>),
    /// The rays: primary, shadow, bounce.
    pub rays: [Vec<RayRecord>; 3],
    /// Categories whose passes (the warm-up included) gave different checksums.
    pub unstable: Vec<&'static str>,
}

#[inline(always)]
fn to_ray(r: &RayRecord) -> Ray {
    Ray::new(Vec3::new(r[0], r[1], r[2]), Vec3::new(r[4], r[5], r[6]))
}

/// Traces the ray set of `spec` through `mesh` (built from `positions` and
/// `triangles`): `reps` timed passes per category on `threads` threads.
pub fn bench_rays(
    mesh: &TriangleMesh,
    positions: &[[f32; 3]],
    triangles: &[[u32; 3]],
    spec: RaySpec,
    threads: usize,
    reps: usize,
) -> RaysRun {
    let n = spec.pixels();
    let w = spec.width;
    let mut unstable = Vec::new();
    let mut check = |name, sums: &[Checksum]| {
        if sums.windows(2).any(|p| p[0] != p[1]) {
            unstable.push(name);
        }
    };

    let primary = spec.primary_rays();
    let hits = Hits::new(n);
    let mut sums = Vec::new();
    let passes = trace::measure(reps, || {
        let s = trace::trace_closest(threads, w, &primary, None, &hits, |r| {
            mesh.hit(&to_ray(r), r[7]).map(|h| (h.t, h.prim))
        });
        sums.push(checksum_hits(&hits.t(), &hits.prim(), None));
        s
    });
    check("primary", &sums);
    let (p_t, p_prim) = (hits.t(), hits.prim());
    let p_cat = CategoryResult { name: "primary", checksum: sums[sums.len() - 1], passes };

    let sec = spec.secondary_rays(positions, triangles, &primary, &p_prim);

    let occ = Occlusion::new(n);
    let mut sums = Vec::new();
    let passes = trace::measure(reps, || {
        let s = trace::trace_occluded(threads, w, &sec.shadow, &sec.shadow_active, &occ, |r| {
            mesh.occluded(&to_ray(r), r[7])
        });
        sums.push(checksum_occlusion(&occ.flags(), &sec.shadow_active));
        s
    });
    check("shadow", &sums);
    let s_cat = CategoryResult { name: "shadow", checksum: sums[sums.len() - 1], passes };

    let hits = Hits::new(n);
    let mut sums = Vec::new();
    let passes = trace::measure(reps, || {
        let s = trace::trace_closest(threads, w, &sec.bounce, Some(&sec.bounce_active), &hits, |r| {
            mesh.hit(&to_ray(r), r[7]).map(|h| (h.t, h.prim))
        });
        sums.push(checksum_hits(&hits.t(), &hits.prim(), Some(&sec.bounce_active)));
        s
    });
    check("bounce", &sums);
    let b_cat = CategoryResult { name: "bounce", checksum: sums[sums.len() - 1], passes };

    RaysRun {
        spec,
        threads,
        categories: [p_cat, s_cat, b_cat],
        primary: (p_t, p_prim),
        shadow: occ.flags(),
        bounce: (hits.t(), hits.prim()),
        rays: [primary, sec.shadow, sec.bounce],
        unstable,
    }
}

fn rays_command(a: &RaysArgs) -> Result<()> {
    let start = Instant::now();
    // The import error names the file and where in it.
    let mesh_data = prism_scene::import::read_mesh_raw(&a.mesh)?;
    let (positions, triangles) = (mesh_data.positions, mesh_data.triangles);
    let load_secs = start.elapsed().as_secs_f64();
    let name = a.mesh.file_name().map_or_else(|| "mesh".into(), |n| n.to_string_lossy().into_owned());

    // Built `reps` times like the harness's builds; the fastest build is kept
    // and its time counts.
    let mut best = f64::INFINITY;
    let mut mesh = None;
    for _ in 0..a.reps {
        let verts = positions.iter().map(|&p| Vec3::from_array(p)).collect();
        let indices = triangles.clone();
        let start = Instant::now();
        let built = TriangleMesh::new(verts, None, None, indices)
            .with_context(|| format!("{}: cannot build the mesh", a.mesh.display()))?;
        let secs = start.elapsed().as_secs_f64();
        if secs < best {
            best = secs;
            mesh = Some(built);
        }
    }
    let mesh = mesh.expect("at least one build");
    let build = report::BuildInfo::of(&mesh, best, a.reps as usize);

    let spec = RaySpec::new(&positions, &triangles, a.size, a.size).context("the mesh has no triangles")?;
    let threads = match a.threads {
        0 => std::thread::available_parallelism().map_or(1, usize::from),
        t => t as usize,
    };
    let info = report::Header { name: &name, vertices: positions.len(), triangles: triangles.len(), load_secs, build };
    let header = info.text(&spec, threads, a.reps as usize);
    if a.json {
        eprint!("{header}");
    } else {
        print!("{header}");
    }
    let run = bench_rays(&mesh, &positions, &triangles, spec, threads, a.reps as usize);
    if a.json {
        for c in &run.categories {
            println!("{}", info.json(c, &run));
        }
    } else {
        print!("{}", report::table(&run));
    }
    for name in &run.unstable {
        eprintln!("warning: {name}: the timed passes gave different checksums");
    }
    if let Some(dir) = &a.dump {
        let prefix = dump(&run, dir, &name, a.dump_rays)?;
        eprintln!("wrote {}_*", prefix.display());
    }
    if !run.unstable.is_empty() {
        bail!("results differ between passes");
    }
    Ok(())
}

/// Writes the per-pixel files of RAYS.md section 7; returns the common prefix.
fn dump(run: &RaysRun, dir: &Path, name: &str, with_rays: bool) -> Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let prefix = dir.join(format!("{name}_prism"));
    let write = |suffix: &str, bytes: Vec<u8>| {
        let mut p = prefix.clone().into_os_string();
        p.push(suffix);
        let p = PathBuf::from(p);
        std::fs::write(&p, bytes).with_context(|| format!("cannot write {}", p.display()))
    };
    let f32s = |v: &[f32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    let u32s = |v: &[u32]| v.iter().flat_map(|x| x.to_le_bytes()).collect::<Vec<u8>>();
    write("_primary_prim.u32", u32s(&run.primary.1))?;
    write("_primary_t.f32", f32s(&run.primary.0))?;
    write("_shadow_occluded.u8", run.shadow.iter().map(|&o| u8::from(o)).collect())?;
    write("_bounce_prim.u32", u32s(&run.bounce.1))?;
    write("_bounce_t.f32", f32s(&run.bounce.0))?;
    if with_rays {
        for (cat, rays) in ["primary", "shadow", "bounce"].iter().zip(&run.rays) {
            write(&format!("_rays_{cat}.ray"), f32s(rays.as_flattened()))?;
        }
    }
    Ok(prefix)
}
