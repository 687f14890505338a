//! `prism check`: load and validate a scene, print what it holds.

use super::{load, print};
use crate::args::CheckArgs;
use anyhow::Result;
use prism::{Named, Scene, Settings};
use std::collections::BTreeMap;
use std::time::Instant;

/// `prism check`.
pub(super) fn run(a: &CheckArgs) -> Result<()> {
    let start = Instant::now();
    let loaded = load(&a.scene, &a.overrides.to_overrides())?;
    let time = start.elapsed();
    let mut text = format!("{}: ok\n{}\n", a.scene.display(), loaded.summary);
    // What the front end substituted or skipped (also printed as warnings).
    for w in &loaded.warnings {
        text += &format!("note:     {w}\n");
    }
    if a.stats {
        text += &scene_stats(&loaded.scene, &loaded.settings);
        text += &format!("load:     {:.1} ms\n", time.as_secs_f64() * 1e3);
    }
    print(&text)
}

/// What `check --stats` adds to the summary: shapes and lights by kind and
/// the settings the summary leaves out, aligned with its lines.
pub fn scene_stats(scene: &Scene, s: &Settings) -> String {
    let mut shapes = BTreeMap::new();
    for o in scene.objects() {
        *shapes.entry(o.shape.kind()).or_insert(0usize) += 1;
    }
    let mut lights = BTreeMap::new();
    for l in scene.lights() {
        *lights.entry(l.kind()).or_insert(0usize) += 1;
    }
    let list = |m: &BTreeMap<&str, usize>, nouns: bool| {
        if m.is_empty() {
            return "none".to_string();
        }
        let each = m.iter().map(|(k, &n)| if nouns { format!("{n} {}", plural(k, n)) } else { format!("{n} {k}") });
        each.collect::<Vec<_>>().join(", ")
    };
    let (sampling, filter) = (s.pattern.name(), s.filter.to_string());
    let c = |c: prism::Color| format!("[{}, {}, {}]", c.x, c.y, c.z);
    let mut text = format!(
        "shapes:   {}\nlights:   {}\nsampling: {sampling}, {filter} filter, seed {}\n\
         shading:  background {}, ambient {}, threshold {}\n",
        list(&shapes, true),
        list(&lights, false),
        s.seed,
        c(scene.background()),
        c(scene.ambient()),
        s.threshold
    );
    for (i, m) in scene.meshes().iter().enumerate() {
        let b = m.bvh().stats();
        let tris = m.triangle_count().max(1) as f64;
        text += &format!(
            "bvh:      mesh {i}: {} triangles, {} nodes, {} leaves, depth {}, SAH cost {:.1}, \
             {:.1} bytes/triangle ({:.1} with the mesh), built in {:.1} ms\n",
            m.triangle_count(),
            b.nodes,
            b.leaves,
            b.depth,
            b.sah_cost,
            b.bytes as f64 / tris,
            m.memory_bytes() as f64 / tris,
            b.build_time.as_secs_f64() * 1e3,
        );
    }
    let top = scene.object_bvh().stats();
    if top.prims > 0 {
        text += &format!(
            "bvh:      objects: {} instances, {} nodes, depth {}, SAH cost {:.1}, built in {:.1} ms\n",
            top.prims,
            top.nodes,
            top.depth,
            top.sah_cost,
            top.build_time.as_secs_f64() * 1e3
        );
    }
    text
}

/// `n` of a shape or light kind: "sphere" → "spheres", "box" → "boxes".
fn plural(kind: &str, n: usize) -> String {
    match (n, kind.as_bytes().last()) {
        (1, _) => kind.to_string(),
        (_, Some(b'x' | b'h' | b's')) => format!("{kind}es"),
        _ => format!("{kind}s"),
    }
}
