//! What `prism bench rays` prints: a header, then a table or JSON lines.

use super::rays::RaySpec;
use super::{CategoryResult, RaysRun};
use prism::TriangleMesh;
use prism::accel::BvhStats;
use std::fmt::Write;

/// The mesh build: its time and the BVH's statistics.
#[derive(Clone, Debug, PartialEq)]
pub struct BuildInfo {
    /// Wall-clock seconds of `TriangleMesh::new` (checks, triangle boxes, the
    /// BVH build and the leaf-order copy of the triangles), the best of `builds`.
    pub secs: f64,
    /// How many times the mesh was built.
    pub builds: usize,
    /// The BVH's statistics from the last build (its own build time included).
    pub bvh: BvhStats,
    /// Everything the mesh holds (vertices, both index orders, the BVH).
    pub mesh_bytes: usize,
    /// Triangles.
    pub triangles: usize,
}

impl BuildInfo {
    /// The statistics of `mesh`, built `builds` times, the fastest in `secs`.
    pub fn of(mesh: &TriangleMesh, secs: f64, builds: usize) -> Self {
        let bvh = mesh.bvh().stats();
        Self { secs, builds, bvh, mesh_bytes: mesh.memory_bytes(), triangles: mesh.triangle_count() }
    }

    fn text(&self) -> String {
        let per_tri = |b: usize| b as f64 / self.triangles.max(1) as f64;
        let b = &self.bvh;
        format!(
            "mesh built in {:.1} ms (best of {}; BVH build {:.1} ms): {} {}-wide nodes, {} leaves, depth {}, \
             SAH cost {:.2}; BVH {:.1} MiB = {:.1} bytes/triangle, whole mesh {:.1} MiB = {:.1} bytes/triangle",
            self.secs * 1e3,
            self.builds,
            b.build_time.as_secs_f64() * 1e3,
            b.nodes,
            prism::accel::WIDTH,
            b.leaves,
            b.depth,
            b.sah_cost,
            b.bytes as f64 / 1048576.0,
            per_tri(b.bytes),
            self.mesh_bytes as f64 / 1048576.0,
            per_tri(self.mesh_bytes),
        )
    }
}

/// The mesh and the build, printed before the results.
pub struct Header<'a> {
    /// The mesh file's name.
    pub name: &'a str,
    /// Vertices in the file.
    pub vertices: usize,
    /// Triangles after fan triangulation.
    pub triangles: usize,
    /// Seconds to read the file.
    pub load_secs: f64,
    /// The BVH build.
    pub build: BuildInfo,
}

impl Header<'_> {
    /// Lines about the mesh, the camera and the build.
    pub fn text(&self, s: &RaySpec, threads: usize, reps: usize) -> String {
        let v3 = |v: [f32; 3]| format!("({} {} {})", v[0], v[1], v[2]);
        format!(
            "mesh {}: {} vertices, {} triangles, loaded in {:.2} s\n  \
             bbox {} .. {}, diag {}\n  eye {}  light {}  eps {}  image {}x{}\n{}\n\
             tracing on {threads} thread{}, 16x16 tiles, 1 warm-up + {reps} timed passes\n",
            self.name,
            self.vertices,
            self.triangles,
            self.load_secs,
            v3(s.bmin),
            v3(s.bmax),
            s.diag,
            v3(s.eye),
            v3(s.light),
            s.eps,
            s.width,
            s.height,
            self.build.text(),
            if threads == 1 { "" } else { "s" },
        )
    }

    /// One category as a JSON object on one line.
    pub fn json(&self, c: &CategoryResult, run: &RaysRun) -> String {
        let k = &c.checksum;
        let closest = c.name != "shadow";
        let (best, median) = c.mrays();
        let num = |x: f64| if x.is_finite() { format!("{x:.4}") } else { "null".into() };
        format!(
            "{{\"category\":\"{}\",\"threads\":{},\"rays\":{},\"hits\":{},\"sum_t\":{},\"sum_prim\":{},\
             \"hash\":\"{:016x}\",\"mrays_best\":{},\"mrays_median\":{},\"mesh\":{},\"triangles\":{},\
             \"size\":{},\"reps\":{},\"cpu_share\":{},\"build_ms\":{},\"bvh_build_ms\":{},\"bvh_bytes\":{},\"mesh_bytes\":{}}}",
            c.name,
            run.threads,
            k.rays,
            k.hits,
            if closest { format!("{:?}", k.sum_t) } else { "null".into() },
            if closest { k.sum_prim.to_string() } else { "null".into() },
            k.hash,
            num(best),
            num(median),
            prism_io::json::string(self.name),
            self.triangles,
            run.spec.width,
            c.passes.len(),
            c.cpu_share(run.threads).map_or("null".into(), |x| format!("{x:.3}")),
            num(self.build.secs * 1e3),
            num(self.build.bvh.build_time.as_secs_f64() * 1e3),
            self.build.bvh.bytes,
            self.build.mesh_bytes,
        )
    }
}

/// The results as an aligned table.
pub fn table(run: &RaysRun) -> String {
    let mut s = format!(
        "{:<8} {:>7} {:>9} {:>9} {:>20} {:>14}  {:<16}  {:>12} {:>14} {:>5}\n",
        "category", "threads", "rays", "hits", "sum_t", "sum_prim", "hash", "best Mrays/s", "median Mrays/s", "cpu"
    );
    for c in &run.categories {
        let k = &c.checksum;
        let closest = c.name != "shadow";
        let (best, median) = c.mrays();
        let _ = writeln!(
            s,
            "{:<8} {:>7} {:>9} {:>9} {:>20} {:>14}  {:016x}  {:>12.3} {:>14.3} {:>5}",
            c.name,
            run.threads,
            k.rays,
            k.hits,
            if closest { format!("{:?}", k.sum_t) } else { "-".into() },
            if closest { k.sum_prim.to_string() } else { "-".into() },
            k.hash,
            best,
            median,
            c.cpu_share(run.threads).map_or("?".into(), |x| format!("{:.0}%", 100.0 * x)),
        );
    }
    s += "cpu: the tracing threads' share of a CPU in the fastest pass; well under 100% means\n\
          other processes took CPU time and the Mrays/s are low.\n";
    s
}
