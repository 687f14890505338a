//! `prism bench rays` run as a user would, on tiny generated meshes.

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::TempDir;

/// A UV sphere in front of a square backdrop (one quad, fan-triangulated by
/// the reader): the backdrop's shadow rays are partly blocked by the sphere and
/// some of its bounce rays hit it, so every checksum has something to count.
fn scene() -> (Vec<[f32; 3]>, Vec<Vec<u32>>) {
    let (stacks, slices) = (8u32, 12u32);
    let mut v = vec![[0.0, 0.0, 1.5], [0.0, 0.0, -0.5]]; // poles
    for i in 1..stacks {
        let th = std::f32::consts::PI * i as f32 / stacks as f32;
        for j in 0..slices {
            let ph = std::f32::consts::TAU * j as f32 / slices as f32;
            v.push([th.sin() * ph.cos(), th.sin() * ph.sin(), 0.5 + th.cos()]);
        }
    }
    let ring = |i: u32, j: u32| 2 + (i - 1) * slices + j % slices;
    let mut f = Vec::new();
    for j in 0..slices {
        f.push(vec![0, ring(1, j), ring(1, j + 1)]);
        f.push(vec![1, ring(stacks - 1, j + 1), ring(stacks - 1, j)]);
        for i in 1..stacks - 1 {
            f.push(vec![ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)]);
        }
    }
    let b = v.len() as u32;
    v.extend([[-3.0, -3.0, -1.0], [3.0, -3.0, -1.0], [3.0, 3.0, -1.0], [-3.0, 3.0, -1.0]]);
    f.push(vec![b, b + 1, b + 2, b + 3]);
    (v, f)
}

fn write_obj(path: &Path) {
    let (v, f) = scene();
    let mut s = String::from("# sphere and backdrop\n");
    for p in v {
        s += &format!("v {} {} {}\n", p[0], p[1], p[2]);
    }
    for face in f {
        let idx: Vec<String> = face.iter().map(|i| format!("{}//{}", i + 1, i + 1)).collect();
        s += &format!("f {}\n", idx.join(" "));
    }
    fs::write(path, s).unwrap();
}

fn write_ply(path: &Path) {
    let (v, f) = scene();
    let mut s = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        v.len(),
        f.len()
    );
    for p in v {
        s += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    for face in f {
        let idx: Vec<String> = face.iter().map(u32::to_string).collect();
        s += &format!("{} {}\n", face.len(), idx.join(" "));
    }
    fs::write(path, s).unwrap();
}

/// Binary little-endian PLY with an extra vertex property the reader must skip.
fn write_ply_binary(path: &Path) {
    let (v, f) = scene();
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\nproperty uchar flags\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
        v.len(),
        f.len()
    )
    .into_bytes();
    for p in v {
        p.iter().for_each(|c| b.extend(c.to_le_bytes()));
        b.push(7);
    }
    for face in f {
        b.push(face.len() as u8);
        face.iter().for_each(|&i| b.extend((i as i32).to_le_bytes()));
    }
    fs::write(path, b).unwrap();
}

fn prism(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prism")).args(args).output().expect("the prism binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn assert_ok(o: &Output) {
    assert!(o.status.success(), "failed: {}{}", text(&o.stdout), text(&o.stderr));
}

/// A flat JSON object of numbers, strings and nulls (what the bench prints).
fn parse_object(line: &str) -> BTreeMap<String, String> {
    let body = line.trim().strip_prefix('{').and_then(|l| l.strip_suffix('}')).unwrap_or_else(|| panic!("{line}"));
    let mut out = BTreeMap::new();
    let (mut field, mut quoted) = (String::new(), false);
    let mut push = |field: &str| {
        let (k, v) = field.split_once(':').unwrap_or_else(|| panic!("{field} in {line}"));
        let k = k.trim().strip_prefix('"').and_then(|k| k.strip_suffix('"')).unwrap().to_string();
        assert!(out.insert(k, v.trim().to_string()).is_none(), "duplicate key in {line}");
    };
    for c in body.chars() {
        match c {
            '"' => {
                quoted = !quoted;
                field.push(c);
            }
            ',' if !quoted => push(&std::mem::take(&mut field)),
            c => field.push(c),
        }
    }
    push(&field);
    out
}

fn bench_json(mesh: &Path, extra: &[&str]) -> Vec<BTreeMap<String, String>> {
    let mut args = vec!["bench", "rays", mesh.to_str().unwrap(), "--size", "32", "--reps", "1", "--json"];
    args.extend(extra);
    let o = prism(&args);
    assert_ok(&o);
    text(&o.stdout).lines().map(parse_object).collect()
}

const KEYS: [&str; 9] =
    ["category", "threads", "rays", "hits", "sum_t", "sum_prim", "hash", "mrays_best", "mrays_median"];
const CHECKSUMS: [&str; 6] = ["category", "rays", "hits", "sum_t", "sum_prim", "hash"];

fn checksums(lines: &[BTreeMap<String, String>]) -> Vec<Vec<String>> {
    lines.iter().map(|l| CHECKSUMS.iter().map(|k| l[*k].clone()).collect()).collect()
}

#[test]
fn json_has_one_line_per_category_with_the_contract_keys() {
    let d = TempDir::new("json");
    let mesh = d.path("ball.obj");
    write_obj(&mesh);
    let lines = bench_json(&mesh, &["--threads", "2"]);
    let cats: Vec<&str> = lines.iter().map(|l| l["category"].as_str()).collect();
    assert_eq!(cats, ["\"primary\"", "\"shadow\"", "\"bounce\""]);
    for l in &lines {
        for k in KEYS {
            assert!(l.contains_key(k), "{k} missing from {l:?}");
        }
        assert_eq!(l["threads"], "2");
        let hash = l["hash"].trim_matches('"');
        assert!(hash.len() == 16 && hash.chars().all(|c| c.is_ascii_hexdigit()), "{hash}");
        for k in ["mrays_best", "mrays_median"] {
            assert!(l[k].parse::<f64>().unwrap() > 0.0, "{k} = {}", l[k]);
        }
    }
    let n = |cat: usize, k: &str| lines[cat][k].parse::<u64>().unwrap();
    assert_eq!(n(0, "rays"), 32 * 32);
    assert!(n(0, "hits") > 0 && n(0, "hits") < 32 * 32, "the backdrop fills part of the image");
    assert_eq!(n(2, "rays"), n(0, "hits"), "every primary hit here gets a bounce ray");
    assert!(n(1, "rays") > 0 && n(1, "rays") <= n(0, "hits"));
    assert!(n(1, "hits") > 0, "the sphere shadows part of the backdrop");
    assert!(n(2, "hits") > 0, "some bounce rays from the backdrop hit the sphere");
    assert_eq!((lines[1]["sum_t"].as_str(), lines[1]["sum_prim"].as_str()), ("null", "null"));
    assert!(lines[0]["sum_t"].parse::<f64>().unwrap() > 0.0);
}

#[test]
fn checksums_do_not_depend_on_the_thread_count_or_the_file_format() {
    let d = TempDir::new("threads");
    let (obj, ply, bin) = (d.path("ball.obj"), d.path("ball.ply"), d.path("ball_binary.ply"));
    write_obj(&obj);
    write_ply(&ply);
    write_ply_binary(&bin);
    let one = checksums(&bench_json(&obj, &["--threads", "1"]));
    let two = checksums(&bench_json(&obj, &["--threads", "2"]));
    assert_eq!(one, two);
    assert_eq!(checksums(&bench_json(&obj, &["--threads", "3"])), one);
    assert_eq!(checksums(&bench_json(&ply, &["--threads", "2"])), one, "ASCII PLY and OBJ of the same mesh");
    assert_eq!(checksums(&bench_json(&bin, &["--threads", "2"])), one, "binary PLY and OBJ of the same mesh");
}

#[test]
fn dumps_are_the_per_pixel_files_of_the_contract() {
    let d = TempDir::new("dump");
    let mesh = d.path("ball.obj");
    write_obj(&mesh);
    let dump = d.path("out");
    let lines = bench_json(&mesh, &["--dump", dump.to_str().unwrap(), "--dump-rays"]);
    let read = |suffix: &str| fs::read(dump.join(format!("ball.obj_prism{suffix}"))).unwrap();
    let n = 32 * 32;
    let prim: Vec<u32> =
        read("_primary_prim.u32").chunks(4).map(|b| u32::from_le_bytes(b.try_into().unwrap())).collect();
    let t: Vec<f32> = read("_primary_t.f32").chunks(4).map(|b| f32::from_le_bytes(b.try_into().unwrap())).collect();
    assert_eq!((prim.len(), t.len()), (n, n));
    let hits = prim.iter().filter(|&&p| p != u32::MAX).count();
    assert_eq!(hits.to_string(), lines[0]["hits"]);
    assert!(prim.iter().zip(&t).all(|(&p, &t)| (p == u32::MAX) == (t == f32::INFINITY)));
    let occluded = read("_shadow_occluded.u8");
    assert_eq!(occluded.len(), n);
    assert_eq!(occluded.iter().filter(|&&o| o == 1).count().to_string(), lines[1]["hits"]);
    assert!(occluded.iter().all(|&o| o <= 1));
    assert_eq!((read("_bounce_prim.u32").len(), read("_bounce_t.f32").len()), (4 * n, 4 * n));
    for cat in ["primary", "shadow", "bounce"] {
        let rays = read(&format!("_rays_{cat}.ray"));
        assert_eq!(rays.len(), 32 * n, "{cat}");
    }
    // pixels without a shadow ray are NaN records
    let shadow = read("_rays_shadow.ray");
    let with_ray = shadow.chunks(32).filter(|r| !f32::from_le_bytes(r[..4].try_into().unwrap()).is_nan()).count();
    assert_eq!(with_ray.to_string(), lines[1]["rays"]);
}

#[test]
fn the_default_output_is_a_table() {
    let d = TempDir::new("table");
    let mesh = d.path("ball.obj");
    write_obj(&mesh);
    let o = prism(&["bench", "rays", mesh.to_str().unwrap(), "--size", "16", "--reps", "2", "-t", "1"]);
    assert_ok(&o);
    let out = text(&o.stdout);
    assert!(out.contains("mesh ball.obj: 90 vertices, 170 triangles"), "{out}");
    assert!(out.contains("mesh built in ") && out.contains("-wide nodes"), "{out}");
    assert!(out.contains("1 warm-up + 2 timed passes"), "{out}");
    for cat in ["category", "primary ", "shadow ", "bounce "] {
        assert!(out.lines().any(|l| l.starts_with(cat)), "{cat} row missing: {out}");
    }
}

#[test]
fn bad_arguments_and_files_are_refused() {
    let d = TempDir::new("bad");
    let o = prism(&["bench", "rays", "ball.obj", "--size", "40"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("not a multiple of 16"), "{}", text(&o.stderr));
    let missing = d.path("missing.obj");
    let o = prism(&["bench", "rays", missing.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stderr).contains("missing.obj"), "{}", text(&o.stderr));
    let o = prism(&["bench", "rays", "x.obj", "--dump-rays"]);
    assert_eq!(o.status.code(), Some(2), "--dump-rays needs --dump");
}

/// The Stanford bunny against Embree's checksums (EMBREE_RESULTS.md, rtcIntersect1 /
/// rtcOccluded1 on one thread): `rays` and `hits` equal up to the few pixels where a
/// ray passes through a shared edge and two correct tracers pick different triangles.
#[test]
fn the_bunny_matches_embree_up_to_ties() {
    let mesh = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/bunny/stanford-bunny.obj");
    if !mesh.exists() {
        eprintln!("skipped: {} is missing", mesh.display());
        return;
    }
    let o = prism(&["bench", "rays", mesh.to_str().unwrap(), "--reps", "1", "--json"]);
    assert_ok(&o);
    let lines: Vec<_> = text(&o.stdout).lines().map(parse_object).collect();
    let n = |cat: usize, k: &str| lines[cat][k].parse::<i64>().unwrap();
    // (rays, hits) per category from EMBREE_RESULTS.md
    let embree = [(1_048_576, 546_441), (502_437, 23_409), (546_441, 51_984)];
    for (cat, (rays, hits)) in embree.into_iter().enumerate() {
        let name = &lines[cat]["category"];
        assert!((n(cat, "rays") - rays).abs() <= 10, "{name}: {} rays, Embree {rays}", n(cat, "rays"));
        assert!((n(cat, "hits") - hits).abs() <= 10, "{name}: {} hits, Embree {hits}", n(cat, "hits"));
    }
    assert_eq!(n(0, "rays"), 1_048_576);
    let sum_t = lines[0]["sum_t"].parse::<f64>().unwrap();
    assert!((sum_t / 104452.8985 - 1.0).abs() < 1e-4, "primary sum_t {sum_t}");
}
