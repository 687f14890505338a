//! # prism-bench: benchmarks of the renderer library
//!
//! `prism bench rays MESH` runs [`run_rays`]: it traces the ray set of `../shared/bench/rays/RAYS.md`
//! (contract v1) through one [`prism::TriangleMesh`], exactly as the Embree
//! harness beside that file traces it through `rtcIntersect1` / `rtcOccluded1`:
//! the same rays bit for bit ([`rays`]), the same timed region ([`trace`]) and
//! the same checksums ([`checksum`]), so the two can be compared number for
//! number and, with `--dump`, pixel for pixel (`tools/compare_dumps.py`).

#![deny(missing_docs)]

pub mod checksum;
pub mod rays;
mod report;
pub mod trace;

use checksum::{Checksum, checksum_hits, checksum_occlusion};
use prism::math::Ray;
use prism::{TriangleMesh, Vec3};
use prism_scene::import::{Layout, ReadOptions};
use rays::{RayRecord, RaySpec};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;
pub use trace::TILE;
use trace::{Hits, Occlusion, PassTime};

/// What [`run_rays`] does.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RaysOptions {
    /// The mesh file (OBJ or PLY), read in file order.
    pub mesh: PathBuf,
    /// Tracing threads; 0 uses every core.
    pub threads: usize,
    /// The image is `size × size` pixels, a multiple of [`TILE`].
    pub size: usize,
    /// Timed passes per category (after one untimed warm-up pass).
    pub reps: usize,
    /// Write the per-pixel results of RAYS.md section 7 to this folder.
    pub dump: Option<PathBuf>,
    /// With `dump`, also write the rays.
    pub dump_rays: bool,
    /// One JSON object per category on `out`, one per line; the mesh and
    /// BVH lines go to `err`.
    pub json: bool,
}

/// Why a benchmark could not run or failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BenchError {
    /// The mesh file cannot be read (the error names where in it).
    #[error(transparent)]
    Import(#[from] prism_scene::import::ImportError),
    /// The mesh cannot be built.
    #[error("{file}: cannot build the mesh: {source}")]
    Mesh {
        /// The mesh file.
        file: PathBuf,
        /// Why.
        source: prism::shape::MeshError,
    },
    /// The mesh has no triangle to aim the camera at.
    #[error("{0}: the mesh has no triangles")]
    Empty(PathBuf),
    /// A dump file cannot be written.
    #[error("cannot write {0}: {1}")]
    Dump(PathBuf, String),
    /// Writing the report failed.
    #[error("cannot write the report: {0}")]
    Report(#[from] std::io::Error),
    /// Passes of one category gave different checksums.
    #[error("results differ between passes ({})", .0.join(", "))]
    Unstable(Vec<&'static str>),
}

/// A size that [`RaysOptions::size`] takes: a multiple of 16 from 16 to 16384.
pub fn parse_size(s: &str) -> Result<usize, String> {
    let n: usize = s.parse().map_err(|_| format!("'{s}' is not a whole number"))?;
    if n == 0 || !n.is_multiple_of(TILE) || n > 16384 {
        return Err(format!("{n} is not a multiple of {TILE} from {TILE} to 16384"));
    }
    Ok(n)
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

/// Reads `path` as the ray-set contract does: positions as stored, every
/// face in file order, as one mesh.
pub fn read_mesh(path: &Path) -> Result<prism_scene::import::MeshData, BenchError> {
    let options = ReadOptions { layout: Layout::FileOrder };
    let mut scene = prism_scene::import::read_mesh(path, &options)?;
    Ok(scene.meshes.swap_remove(0))
}

/// Reads the mesh, builds it `reps` times (the fastest build counts), traces
/// the ray set and reports on `out` (a header and a table, or JSON lines)
/// and `err` (warnings, and the header with `json`).
pub fn run_rays(a: &RaysOptions, out: &mut dyn Write, err: &mut dyn Write) -> Result<(), BenchError> {
    let start = Instant::now();
    // The import error names the file and where in it.
    let mesh_data = read_mesh(&a.mesh)?;
    let (positions, triangles) = (mesh_data.positions, mesh_data.triangles);
    let load_secs = start.elapsed().as_secs_f64();
    let name = a.mesh.file_name().map_or_else(|| "mesh".into(), |n| n.to_string_lossy().into_owned());

    // Built `reps` times like the harness's builds; the fastest build is kept
    // and its time counts.
    let mut best = f64::INFINITY;
    let mut mesh = None;
    for _ in 0..a.reps.max(1) {
        let verts = positions.iter().map(|&p| Vec3::from_array(p)).collect();
        let indices = triangles.clone();
        let start = Instant::now();
        let built = TriangleMesh::new(verts, None, None, indices)
            .map_err(|source| BenchError::Mesh { file: a.mesh.clone(), source })?;
        let secs = start.elapsed().as_secs_f64();
        if secs < best {
            best = secs;
            mesh = Some(built);
        }
    }
    let mesh = mesh.expect("at least one build");
    let build = report::BuildInfo::of(&mesh, best, a.reps);

    let spec = RaySpec::new(&positions, &triangles, a.size, a.size).ok_or_else(|| BenchError::Empty(a.mesh.clone()))?;
    let threads = match a.threads {
        0 => std::thread::available_parallelism().map_or(1, usize::from),
        t => t,
    };
    let info = report::Header { name: &name, vertices: positions.len(), triangles: triangles.len(), load_secs, build };
    let header = info.text(&spec, threads, a.reps);
    if a.json {
        write!(err, "{header}")?;
    } else {
        write!(out, "{header}")?;
    }
    let run = bench_rays(&mesh, &positions, &triangles, spec, threads, a.reps);
    if a.json {
        for c in &run.categories {
            writeln!(out, "{}", info.json(c, &run))?;
        }
    } else {
        write!(out, "{}", report::table(&run))?;
    }
    for name in &run.unstable {
        writeln!(err, "warning: {name}: the timed passes gave different checksums")?;
    }
    if let Some(dir) = &a.dump {
        let prefix = dump(&run, dir, &name, a.dump_rays)?;
        writeln!(err, "wrote {}_*", prefix.display())?;
    }
    if !run.unstable.is_empty() {
        return Err(BenchError::Unstable(run.unstable));
    }
    Ok(())
}

/// Writes the per-pixel files of RAYS.md section 7; returns the common prefix.
fn dump(run: &RaysRun, dir: &Path, name: &str, with_rays: bool) -> Result<PathBuf, BenchError> {
    let fail = |p: &Path, e: std::io::Error| BenchError::Dump(p.to_owned(), prism_io::io_reason(&e));
    std::fs::create_dir_all(dir).map_err(|e| fail(dir, e))?;
    let prefix = dir.join(format!("{name}_prism"));
    let write = |suffix: &str, bytes: Vec<u8>| {
        let mut p = prefix.clone().into_os_string();
        p.push(suffix);
        let p = PathBuf::from(p);
        std::fs::write(&p, bytes).map_err(|e| fail(&p, e))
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
