//! Property-based fuzzing of every reader that takes a file: the TOML,
//! Mitsuba XML and pbrt-v4 scene formats, the OBJ (and MTL), PLY and glTF importers (with the
//! extensions it decodes: Draco streams, meshopt buffer views, quantized accessors, lights), and image textures (files
//! and images embedded in glTF).
//!
//! `cargo fuzz` needs a nightly toolchain and the network, neither of which
//! this project has, so the fuzzing is done by proptest inside the test suite.
//! Each target mixes mutations of valid seed files (bit flips, truncations,
//! deletions, duplicated lines and ranges, numbers replaced by -1, 2³² − 1,
//! 1e39, nan, ...) with grammar-aware generators (random counts, index lists,
//! accessor fields). Every case must return `Ok` or an error that names the
//! file and a place inside it, in bounded time, and an `Ok` import must hold no
//! more data than the bytes given could describe.
//!
//! A quick run of a few hundred cases per target is part of `cargo test`. Set
//! `PRISM_FUZZ_CASES=N` for a long run (and `PRISM_FUZZ_SEED=S` to repeat one);
//! each target prints its case count and time. A failing input, shrunk, is
//! written under `target/fuzz-found/` for the corpus in `tests/fuzz-corpus/`,
//! which `corpus_inputs_are_refused_cleanly` replays.
//!
//! Why one long file: the targets share the mutation engine, the bounds and
//! the corpus replay, and each file under `tests/` is its own binary that
//! links the whole crate graph, so splitting it by format would add a link
//! to every `cargo test` for no gain in reading (each target is a section).

use prism_scene::import::{ImportError, ImportedScene, Location, gltf::parse_gltf, parse_obj, parse_ply};
use prism_scene::{ErrorKind, Overrides, load_str};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestError, TestRunner};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Inputs larger than this are cut: every case stays in milliseconds.
const MAX_INPUT: usize = 64 * 1024;

/// No single parse may take longer than this (debug build, shared machine):
/// a reader whose work is not bounded by its input blows far past it.
const TIME_LIMIT: Duration = Duration::from_secs(3);

fn manifest() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn repo_file(rel: &str) -> Vec<u8> {
    std::fs::read(manifest().join("../..").join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

// ---------------------------------------------------------------- mutations

/// Numbers and bytes that break readers: sign, width limits, float overflow.
const TOKENS: &[&str] = &[
    "-1",
    "0",
    "1",
    "3",
    "255",
    "256",
    "65535",
    "2147483647",
    "2147483648",
    "4294967295",
    "4294967296",
    "4000000000",
    "18446744073709551615",
    "99999999999999999999999",
    "1000000000000",
    "1e39",
    "-1e39",
    "1e-45",
    "nan",
    "inf",
    "-inf",
    "-0",
    "0.5",
    " ",
    "\n",
    "\r\n",
    "/",
    "//",
    "\"",
    "[",
    "]",
    "{",
    "}",
    ",",
    "=",
    "#",
    ".",
    "\0",
    "\u{feff}",
    "é",
];

/// Little-endian 32-bit values written over binary fields.
const WORDS: &[u32] = &[0, 1, 2, 3, 255, 256, 0xFFFF, 0x7FFF_FFFF, 0x8000_0000, 0xFFFF_FFFF, 0xFFFF_FFFE, 1 << 30];

#[derive(Clone, Debug)]
enum Mutation {
    Flip { at: usize, bit: u8 },
    SetByte { at: usize, byte: u8 },
    Truncate { at: usize },
    Delete { at: usize, len: usize },
    Insert { at: usize, token: usize },
    ReplaceNumber { nth: usize, token: usize },
    DuplicateLine { nth: usize, times: usize },
    DuplicateRange { at: usize, len: usize },
    Word { at: usize, word: usize },
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        1 => (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Mutation::Flip { at, bit }),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Mutation::SetByte { at, byte }),
        1 => any::<usize>().prop_map(|at| Mutation::Truncate { at }),
        1 => (any::<usize>(), 1usize..64).prop_map(|(at, len)| Mutation::Delete { at, len }),
        1 => (any::<usize>(), 0..TOKENS.len()).prop_map(|(at, token)| Mutation::Insert { at, token }),
        4 => (any::<usize>(), 0..TOKENS.len()).prop_map(|(nth, token)| Mutation::ReplaceNumber { nth, token }),
        1 => (any::<usize>(), 1usize..50).prop_map(|(nth, times)| Mutation::DuplicateLine { nth, times }),
        1 => (any::<usize>(), 1usize..256).prop_map(|(at, len)| Mutation::DuplicateRange { at, len }),
        2 => (any::<usize>(), 0..WORDS.len()).prop_map(|(at, word)| Mutation::Word { at, word }),
    ]
}

/// Byte ranges of the numbers in `b` (a digit, with sign, dot and exponent around it).
fn numbers(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let mut s = i;
            while s > 0 && matches!(b[s - 1], b'-' | b'+' | b'.') {
                s -= 1;
            }
            let mut e = i;
            while e < b.len() && (b[e].is_ascii_digit() || matches!(b[e], b'.' | b'e' | b'E' | b'-' | b'+')) {
                e += 1;
            }
            out.push((s, e));
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

fn line_ranges(b: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &c) in b.iter().enumerate() {
        if c == b'\n' {
            out.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < b.len() {
        out.push((start, b.len()));
    }
    out
}

fn apply(mut b: Vec<u8>, m: &Mutation) -> Vec<u8> {
    let pos = |at: usize, len: usize| if len == 0 { 0 } else { at % (len + 1) };
    match *m {
        Mutation::Flip { at, bit } if !b.is_empty() => {
            let i = at % b.len();
            b[i] ^= 1 << bit;
        }
        Mutation::SetByte { at, byte } if !b.is_empty() => {
            let i = at % b.len();
            b[i] = byte;
        }
        Mutation::Truncate { at } => b.truncate(pos(at, b.len())),
        Mutation::Delete { at, len } => {
            let s = pos(at, b.len());
            let e = (s + len).min(b.len());
            b.drain(s..e);
        }
        Mutation::Insert { at, token } => {
            let s = pos(at, b.len());
            b.splice(s..s, TOKENS[token].bytes());
        }
        Mutation::ReplaceNumber { nth, token } => {
            let nums = numbers(&b);
            if !nums.is_empty() {
                let (s, e) = nums[nth % nums.len()];
                b.splice(s..e, TOKENS[token].bytes());
            }
        }
        Mutation::DuplicateLine { nth, times } => {
            let lines = line_ranges(&b);
            if !lines.is_empty() {
                let (s, e) = lines[nth % lines.len()];
                let line = b[s..e].to_vec();
                for _ in 0..times {
                    b.splice(e..e, line.iter().copied());
                }
            }
        }
        Mutation::DuplicateRange { at, len } if !b.is_empty() => {
            let s = at % b.len();
            let e = (s + len).min(b.len());
            let range = b[s..e].to_vec();
            b.splice(e..e, range);
        }
        Mutation::Word { at, word } if b.len() >= 4 => {
            // Aligned, like the size fields of binary formats.
            let i = (at % (b.len() / 4)) * 4;
            b[i..i + 4].copy_from_slice(&WORDS[word].to_le_bytes());
        }
        _ => {}
    }
    b.truncate(MAX_INPUT);
    b
}

/// A seed file with a few mutations applied.
fn mutated(seeds: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    let n = seeds.len();
    (0..n, prop::collection::vec(mutation(), 1..4)).prop_map(move |(s, ms)| ms.iter().fold(seeds[s].clone(), apply))
}

// ---------------------------------------------------------------- running

thread_local! {
    /// Cases that loaded rather than being refused, on this target's thread.
    static LOADED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
    /// Inputs checked (shrinking steps included), on this target's thread.
    static TRIED: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

fn loaded() {
    LOADED.with(|c| c.set(c.get() + 1));
}

/// How many cases a target runs: `PRISM_FUZZ_CASES`, else the quick default.
fn cases(quick: u32) -> u32 {
    std::env::var("PRISM_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(quick)
}

/// Runs `check` on `cases` inputs from `strategy`; prints the count and time,
/// and on failure saves the shrunk input under `target/fuzz-found/`.
fn fuzz<S>(target: &str, quick: u32, strategy: S, check: impl Fn(&[u8]) -> Result<(), TestCaseError>)
where
    S: Strategy<Value = Vec<u8>>,
{
    let n = cases(quick);
    let seed = std::env::var("PRISM_FUZZ_SEED").ok().and_then(|s| s.parse().ok());
    let config = Config {
        cases: n,
        failure_persistence: None,
        rng_seed: seed.map_or(RngSeed::Random, RngSeed::Fixed),
        max_shrink_iters: 2048,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let start = Instant::now();
    LOADED.with(|c| c.set(0));
    TRIED.with(|c| c.set(0));
    let result = runner.run(&strategy, |input| {
        TRIED.with(|c| c.set(c.get() + 1));
        check(&input)
    });
    let secs = start.elapsed().as_secs_f64();
    let (ok, tried) = (LOADED.with(std::cell::Cell::get), TRIED.with(std::cell::Cell::get));
    eprintln!(
        "fuzz {target}: {tried} inputs tried of {n} cases ({ok} loaded, the rest refused) in {secs:.1} s \
         ({:.3} ms each)",
        secs * 1000.0 / tried.max(1) as f64
    );
    match result {
        Ok(()) => {}
        Err(TestError::Fail(why, input)) => {
            let dir = manifest().join("../../target/fuzz-found");
            let _ = std::fs::create_dir_all(&dir);
            let path = dir.join(format!("{target}-{}.bin", std::process::id()));
            let _ = std::fs::write(&path, &input);
            panic!(
                "fuzz {target}: {why}\nshrunk input saved as {}:\n{:?}",
                path.display(),
                String::from_utf8_lossy(&input)
            );
        }
        Err(e) => panic!("fuzz {target}: {e}"),
    }
}

/// Times one parse, failing the case when it runs past [`TIME_LIMIT`].
fn timed<T>(f: impl FnOnce() -> T) -> Result<T, TestCaseError> {
    let start = Instant::now();
    let out = f();
    let took = start.elapsed();
    prop_assert!(took < TIME_LIMIT, "took {took:?}");
    Ok(out)
}

/// OBJ and PLY: a face of n corners is n − 2 triangles, a vertex at least
/// a few bytes, so no more than 4 elements per byte.
const TEXT_BOUND: (usize, usize) = (4, 0);

/// glTF: the reader's own budget, 16 elements per buffer byte (shared
/// accessors) plus 2^16 for any file (zero-filled accessors).
const GLTF_BOUND: (usize, usize) = (16, 1 << 16);

/// An import error names the file and a place inside `input`; an import
/// holds only consistent data no larger than `input` could describe: at most
/// `per_byte` vertices, triangles, normals and uvs per input byte, plus `free`.
fn check_import(
    file: &Path,
    input: &[u8],
    result: Result<ImportedScene, ImportError>,
    (per_byte, free): (usize, usize),
) -> Result<(), TestCaseError> {
    match result {
        Err(e) => {
            let text = e.to_string();
            prop_assert!(text.starts_with(&file.display().to_string()), "{text}");
            prop_assert_eq!(&e.file, file);
            match &e.location {
                Location::Line(l) => {
                    let lines = input.iter().filter(|&&c| c == b'\n').count() + 1;
                    prop_assert!(*l >= 1 && *l <= lines, "line {} of {}: {}", l, lines, text);
                }
                Location::Byte(b) => prop_assert!(*b <= input.len() as u64, "byte {} of {}: {}", b, input.len(), text),
                Location::Json(p) => prop_assert!(!p.is_empty(), "{}", text),
                // The file as a whole: empty, no faces, no mesh.
                Location::File => prop_assert!(!e.message.is_empty()),
            }
        }
        Ok(s) => {
            loaded();
            let budget = per_byte * (input.len() + 16) + free;
            let mut held = 0;
            for m in &s.meshes {
                let n = m.positions.len();
                prop_assert!(m.triangles.iter().flatten().all(|&i| (i as usize) < n), "index out of range");
                prop_assert!(m.normals.as_ref().is_none_or(|v| v.len() == n));
                prop_assert!(m.uvs.as_ref().is_none_or(|v| v.len() == n));
                prop_assert!(m.material.is_none_or(|k| k < s.materials.len()));
                held += m.positions.capacity() + m.triangles.capacity();
                held += m.normals.as_ref().map_or(0, Vec::capacity) + m.uvs.as_ref().map_or(0, Vec::capacity);
            }
            prop_assert!(s.instances.iter().all(|i| i.mesh < s.meshes.len()));
            prop_assert!(held <= budget, "{held} elements held from {} bytes", input.len());
        }
    }
    Ok(())
}

// ---------------------------------------------------------------- OBJ

const OBJ_CUBE: &str = "# cube\nmtllib tree.mtl\no cube\nv -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\n\
v 1 1 1\nv -1 1 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 -1\nvn 0 0 1\ng front\nusemtl bark\n\
f 1/1/1 2/2/1 3/3/1 4/4/1\nf 5//2 6//2 7//2\ns 1\nf -1 -2 -3\nf 1 5 8 4\n";

fn obj_seeds() -> Vec<Vec<u8>> {
    vec![
        OBJ_CUBE.as_bytes().to_vec(),
        repo_file("scenes/models/tree.obj"),
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n".to_vec(),
    ]
}

/// Random `v`/`vt`/`vn`/`f` lines with random (also negative, zero, huge) indices.
fn obj_grammar() -> impl Strategy<Value = Vec<u8>> {
    let index = prop_oneof![-12i64..12, Just(0), Just(i64::from(u32::MAX)), Just(4_000_000_000), Just(-4_000_000_000)];
    let corner = (index.clone(), prop::option::of(index.clone()), prop::option::of(index));
    let line = prop_oneof![
        (-2.0f32..2.0, -2.0f32..2.0, -2.0f32..2.0).prop_map(|(x, y, z)| format!("v {x} {y} {z}")),
        (0.0f32..1.0, 0.0f32..1.0).prop_map(|(u, v)| format!("vt {u} {v}")),
        Just("vn 0 0 1".to_owned()),
        prop::collection::vec(corner, 0..9).prop_map(|cs| {
            let cs: Vec<String> = cs
                .iter()
                .map(|(v, t, n)| match (t, n) {
                    (None, None) => v.to_string(),
                    (Some(t), None) => format!("{v}/{t}"),
                    (None, Some(n)) => format!("{v}//{n}"),
                    (Some(t), Some(n)) => format!("{v}/{t}/{n}"),
                })
                .collect();
            format!("f {}", cs.join(" "))
        }),
        Just("g part".to_owned()),
        Just("usemtl m".to_owned()),
    ];
    prop::collection::vec(line, 0..60).prop_map(|ls| (ls.join("\n") + "\n").into_bytes())
}

/// Beside `tree.mtl`, so `mtllib tree.mtl` loads.
fn obj_file() -> PathBuf {
    manifest().join("../../scenes/models/fuzz.obj")
}

fn check_obj(input: &[u8]) -> Result<(), TestCaseError> {
    let file = obj_file();
    let r = timed(|| parse_obj(input, &file))?;
    check_import(&file, input, r, TEXT_BOUND)
}

#[test]
fn fuzz_obj() {
    let seeds = obj_seeds();
    for seed in &seeds {
        if let Err(e) = parse_obj(seed, &obj_file()) {
            panic!("a seed does not load: {e}");
        }
    }
    fuzz("obj", 1000, prop_oneof![3 => mutated(seeds), 1 => obj_grammar()], check_obj);
}

const MTL: &str = "# materials\nnewmtl bark\nKd 0.35 0.2 0.1\nKs 0.05 0.05 0.05\nNs 10\nNi 1.5\nd 0.8\nillum 2\n\n\
newmtl glass\nKd 1 1 1\nTr 0.1\nillum 7\nmap_Kd t.png\n";

/// MTL libraries reached through `mtllib`: an error names the library (or
/// the OBJ line that loads it) and a line.
#[test]
fn fuzz_mtl() {
    let dir = std::env::temp_dir().join(format!("prism-fuzz-mtl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let obj_file = dir.join("m.obj");
    let mtl_file = dir.join("m.mtl");
    std::fs::write(dir.join("t.png"), repo_file("scenes/textures/tiles.png")).unwrap();
    let obj = b"mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl bark\nf 1 2 3\nusemtl glass\nf 1 3 2\n";
    let check = |input: &[u8]| {
        std::fs::write(&mtl_file, input).unwrap();
        let r = timed(|| parse_obj(obj, &obj_file))?;
        match r {
            Ok(s) => {
                loaded();
                check_import(&obj_file, obj, Ok(s), TEXT_BOUND)?;
            }
            Err(e) if e.file == mtl_file => check_import(&mtl_file, input, Err(e), TEXT_BOUND)?,
            Err(e) => check_import(&obj_file, obj, Err(e), TEXT_BOUND)?,
        }
        Ok(())
    };
    let mut tree = repo_file("scenes/models/tree.mtl");
    tree.extend(b"\nnewmtl glass\nKd 1 1 1\n");
    let seeds = vec![MTL.as_bytes().to_vec(), tree];
    for seed in &seeds {
        std::fs::write(&mtl_file, seed).unwrap();
        parse_obj(obj, &obj_file).expect("a seed loads");
    }
    fuzz("mtl", 200, mutated(seeds), check);
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------- PLY

#[derive(Clone, Copy, Debug)]
enum PlyFormat {
    Ascii,
    Le,
    Be,
}

/// A PLY file of `verts` (x y z, optional normal), faces as index lists, with
/// the declared counts given separately so they can lie.
fn ply_file(
    format: PlyFormat,
    verts: &[[f32; 3]],
    faces: &[Vec<i32>],
    declared: (u64, u64),
    extra: Option<u64>,
    count_type: &str,
) -> Vec<u8> {
    let name = match format {
        PlyFormat::Ascii => "ascii",
        PlyFormat::Le => "binary_little_endian",
        PlyFormat::Be => "binary_big_endian",
    };
    let mut out = format!(
        "ply\nformat {name} 1.0\ncomment fuzz\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         element face {}\nproperty list {count_type} int vertex_indices\n",
        declared.0, declared.1
    );
    if let Some(n) = extra {
        out.push_str(&format!("element extra {n}\nproperty uchar flag\n"));
    }
    out.push_str("end_header\n");
    let mut b = out.into_bytes();
    let word = |b: &mut Vec<u8>, bytes: [u8; 4]| match format {
        PlyFormat::Be => b.extend(bytes.iter().rev()),
        _ => b.extend(bytes),
    };
    for v in verts {
        match format {
            PlyFormat::Ascii => b.extend(format!("{} {} {}\n", v[0], v[1], v[2]).bytes()),
            _ => v.iter().for_each(|x| word(&mut b, x.to_le_bytes())),
        }
    }
    for f in faces {
        match format {
            PlyFormat::Ascii => {
                let idx: Vec<String> = f.iter().map(i32::to_string).collect();
                b.extend(format!("{} {}\n", f.len(), idx.join(" ")).bytes());
            }
            _ => {
                match count_type {
                    "uchar" => b.push(f.len() as u8),
                    _ => word(&mut b, (f.len() as u32).to_le_bytes()),
                }
                f.iter().for_each(|i| word(&mut b, i.to_le_bytes()));
            }
        }
    }
    b
}

fn ply_seeds() -> Vec<Vec<u8>> {
    let verts = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [0.0, 1.0, 0.0]];
    let faces = [vec![0, 1, 2, 3], vec![0, 2, 3]];
    let mut seeds: Vec<Vec<u8>> = [PlyFormat::Ascii, PlyFormat::Le, PlyFormat::Be]
        .iter()
        .flat_map(|&f| {
            [ply_file(f, &verts, &faces, (4, 2), None, "uchar"), ply_file(f, &verts, &faces, (4, 2), Some(0), "uint")]
        })
        .collect();
    seeds.push(
        b"ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n\
property float nx\nproperty float ny\nproperty float nz\nproperty float u\nproperty float v\n\
element face 1\nproperty list uchar uint vertex_index\nproperty uchar red\nend_header\n\
0 0 0 0 0 1 0 0\n1 0 0 0 0 1 1 0\n0 1 0 0 0 1 0 1\n3 0 1 2 255\n"
            .to_vec(),
    );
    seeds
}

/// Valid-looking PLY files whose counts, face sizes and indices are random.
fn ply_grammar() -> impl Strategy<Value = Vec<u8>> {
    let format = prop_oneof![Just(PlyFormat::Ascii), Just(PlyFormat::Le), Just(PlyFormat::Be)];
    let count = prop_oneof![0u64..12, Just(u64::from(u32::MAX)), Just(4_000_000_000), Just(u64::MAX), Just(1 << 40)];
    let faces = prop::collection::vec(prop::collection::vec(-2i32..10, 0..8), 0..12);
    (
        format,
        prop::collection::vec((-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0).prop_map(|(x, y, z)| [x, y, z]), 0..10),
        faces,
        prop::option::of((count.clone(), count.clone())),
        prop::option::of(count),
        prop_oneof![Just("uchar"), Just("uint")],
    )
        .prop_map(|(f, verts, faces, lie, extra, ct)| {
            let declared = lie.unwrap_or((verts.len() as u64, faces.len() as u64));
            ply_file(f, &verts, &faces, declared, extra, ct)
        })
}

fn check_ply(input: &[u8]) -> Result<(), TestCaseError> {
    let file = Path::new("fuzz.ply");
    let r = timed(|| parse_ply(input, file))?;
    check_import(file, input, r, TEXT_BOUND)
}

#[test]
fn fuzz_ply() {
    let seeds = ply_seeds();
    for seed in &seeds {
        if let Err(e) = parse_ply(seed, Path::new("fuzz.ply")) {
            panic!("a seed does not load: {e}");
        }
    }
    fuzz("ply", 1000, prop_oneof![3 => mutated(seeds), 1 => ply_grammar()], check_ply);
}

// ---------------------------------------------------------------- glTF

fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in bytes.chunks(3) {
        let n = c.iter().enumerate().fold(0u32, |n, (i, &b)| n | u32::from(b) << (16 - 8 * i));
        for k in 0..=c.len() {
            out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
        }
    }
    out
}

/// A one-triangle glTF document: u16 indices then f32 positions in one buffer.
fn gltf_bin() -> Vec<u8> {
    let mut bin = Vec::new();
    for i in [0u16, 1, 2, 0] {
        bin.extend(i.to_le_bytes());
    }
    for p in [[0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        p.iter().for_each(|x| bin.extend(x.to_le_bytes()));
    }
    bin
}

/// The JSON of a one-triangle document; `uri` is its buffer's data URI, or
/// none for the GLB BIN chunk; the accessor fields are given so they can lie.
fn gltf_json(uri: Option<&str>, index_count: u64, pos_count: u64, pos_offset: u64, stride: Option<u64>) -> String {
    let uri = uri.map_or(String::new(), |u| format!("\"uri\": \"{u}\", "));
    let stride = stride.map_or(String::new(), |s| format!(", \"byteStride\": {s}"));
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scene": 0, "scenes": [{{"nodes": [0]}}],
"nodes": [{{"mesh": 0, "translation": [1, 2, 3], "children": [1]}}, {{"mesh": 0, "scale": [2, 2, 2]}}],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 1}}, "indices": 0, "material": 0}},
  {{"attributes": {{"POSITION": 1}}, "mode": 5}}]}}],
"materials": [{{"pbrMetallicRoughness": {{"baseColorFactor": [1, 0.5, 0.2, 1], "metallicFactor": 0}}}}],
"buffers": [{{{uri}"byteLength": 44}}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": 8}},
  {{"buffer": 0, "byteOffset": 8, "byteLength": 36{stride}}}],
"accessors": [{{"bufferView": 0, "componentType": 5123, "count": {index_count}, "type": "SCALAR"}},
  {{"bufferView": 1, "byteOffset": {pos_offset}, "componentType": 5126, "count": {pos_count}, "type": "VEC3",
    "min": [0, 0, 0], "max": [1, 1, 0]}}]}}
"#
    )
}

fn glb(json: &str, bin: &[u8]) -> Vec<u8> {
    let mut j = json.as_bytes().to_vec();
    while !j.len().is_multiple_of(4) {
        j.push(b' ');
    }
    let mut b = bin.to_vec();
    while !b.len().is_multiple_of(4) {
        b.push(0);
    }
    let total = 12 + 8 + j.len() + 8 + b.len();
    let mut out = Vec::new();
    out.extend(b"glTF");
    out.extend(2u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((j.len() as u32).to_le_bytes());
    out.extend(b"JSON");
    out.extend(j);
    out.extend((b.len() as u32).to_le_bytes());
    out.extend(b"BIN\0");
    out.extend(b);
    out
}

fn data_uri() -> String {
    format!("data:application/octet-stream;base64,{}", base64(&gltf_bin()))
}

fn gltf_seeds() -> Vec<Vec<u8>> {
    vec![
        gltf_json(Some(&data_uri()), 3, 3, 0, None).into_bytes(),
        glb(&gltf_json(None, 3, 3, 0, Some(12)), &gltf_bin()),
        repo_file("scenes/models/robot.gltf"),
    ]
}

/// Documents whose accessor counts, offsets and strides are random (also huge).
fn gltf_grammar() -> impl Strategy<Value = Vec<u8>> {
    let big = prop_oneof![0u64..8, Just(1_000_000_000), Just(u64::from(u32::MAX)), Just(1 << 53), Just(1 << 24)];
    let stride = prop::option::of(prop_oneof![Just(0u64), Just(12), Just(16), Just(252), Just(1 << 32)]);
    (any::<bool>(), big.clone(), big.clone(), big, stride).prop_map(|(as_glb, ic, pc, po, st)| {
        if as_glb {
            glb(&gltf_json(None, ic, pc, po, st), &gltf_bin())
        } else {
            gltf_json(Some(&data_uri()), ic, pc, po, st).into_bytes()
        }
    })
}

fn check_gltf(input: &[u8]) -> Result<(), TestCaseError> {
    // GLB by content: the name says .gltf, the reader checks the magic.
    let file = Path::new("no-such-dir/fuzz.gltf");
    let r = timed(|| parse_gltf(input, file))?;
    check_import(file, input, r, GLTF_BOUND)
}

#[test]
fn fuzz_gltf() {
    let seeds = gltf_seeds();
    for seed in &seeds {
        if let Err(e) = parse_gltf(seed, Path::new("no-such-dir/fuzz.gltf")) {
            panic!("a seed does not load: {e}");
        }
    }
    fuzz("gltf", 1000, prop_oneof![3 => mutated(seeds), 1 => gltf_grammar()], check_gltf);
}

// ---------------------------------------------------------------- TOML scenes

const TOML_SCENE: &str = r#"[render]
width = 8
height = 6
spp = 1
max_depth = 4
integrator = "whitted"

[camera]
eye = [0, 2, 8]
look_at = [0, 1, 0]
fov = 40

[textures.checker]
type = "checker3d"
even = 0.9
odd = 0.1

[materials.ground]
texture = "checker"

[materials.glass]
kt = 1
ior = 1.5

[[objects]]
type = "quad"
origin = [-10, 0, -10]
edge_u = [0, 0, 20]
edge_v = [20, 0, 0]
material = "ground"

[[objects]]
type = "mesh"
positions = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0]]
indices = [[0, 1, 2], [1, 3, 2]]
material = "glass"
instances = [{ translate = [1, 0, 0] }, { scale = 2 }]

[[lights]]
type = "point"
position = [0, 4, 0]
"#;

fn toml_seeds() -> Vec<Vec<u8>> {
    let mut seeds = vec![TOML_SCENE.as_bytes().to_vec()];
    for s in ["cornell-phong", "glass-and-mirrors", "whitted", "robot"] {
        seeds.push(repo_file(&format!("scenes/{s}.toml")));
    }
    seeds
}

/// Render settings in and far out of range.
fn toml_grammar() -> impl Strategy<Value = Vec<u8>> {
    let n = prop_oneof![-2i64..40, Just(100_000), Just(1_000_000_000_000), Just(1_000_000_000), Just(i64::MAX)];
    (n.clone(), n.clone(), n.clone(), n).prop_map(|(w, h, spp, d)| {
        let mut src = TOML_SCENE.to_owned();
        for (key, v) in [("width = 8", w), ("height = 6", h), ("spp = 1", spp), ("max_depth = 4", d)] {
            let name = key.split(' ').next().unwrap_or(key);
            src = src.replacen(key, &format!("{name} = {v}"), 1);
        }
        src.into_bytes()
    })
}

/// The settings actually loaded, small enough for these cases to build quickly:
/// the fuzzed files keep their size, only the image is never rendered.
fn check_toml(input: &[u8]) -> Result<(), TestCaseError> {
    let src = String::from_utf8_lossy(input);
    let base = manifest().join("../../scenes");
    let r = timed(|| load_str(&src, "fuzz.toml", &base, &Overrides::default()))?;
    if r.is_ok() {
        loaded();
    }
    if let Err(e) = r {
        let text = e.to_string();
        prop_assert!(text.starts_with("error: "), "{text}");
        prop_assert_eq!(e.file(), "fuzz.toml");
        let lines = src.split('\n').count();
        match e.line() {
            Some(l) => {
                prop_assert!(l >= 1 && l <= lines, "line {} of {}: {}", l, lines, text);
                prop_assert!(e.column().is_some_and(|c| c >= 1), "{}", text);
                prop_assert!(text.contains(&format!("fuzz.toml:{l}:")), "{}", text);
            }
            // Only a table missing from the whole file has no place.
            None => prop_assert!(matches!(e.kind(), ErrorKind::MissingKey { .. }), "an error without a line: {}", text),
        }
    }
    Ok(())
}

#[test]
fn fuzz_toml() {
    let seeds = toml_seeds();
    for seed in &seeds {
        let base = manifest().join("../../scenes");
        if let Err(e) = load_str(&String::from_utf8_lossy(seed), "seed.toml", &base, &Overrides::default()) {
            panic!("a seed does not load: {e}");
        }
    }
    fuzz("toml", 1000, prop_oneof![4 => mutated(seeds), 1 => toml_grammar()], check_toml);
}

// ---------------------------------------------------------------- Mitsuba XML

const MITSUBA_SCENE: &str = r#"<scene version="3.0.0">
    <default name="spp" value="4"/>
    <integrator type="path"><integer name="max_depth" value="3"/></integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world"><lookat origin="0, 1, 5" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/><rfilter type="tent"/></film>
        <sampler type="independent"><integer name="sample_count" value="$spp"/></sampler>
    </sensor>
    <bsdf type="twosided" id="grey"><bsdf type="diffuse"><spectrum name="reflectance" value="400:0.5, 700:0.7"/></bsdf></bsdf>
    <shape type="sphere"><float name="radius" value="0.5"/><ref id="grey"/></shape>
    <shape type="rectangle">
        <transform name="to_world"><scale value="3"/><rotate x="1" angle="-90"/><matrix value="1 0 0 0 0 1 0 -0.5 0 0 1 0 0 0 0 1"/></transform>
        <bsdf type="roughconductor"><string name="material" value="Au"/><string name="distribution" value="ggx"/></bsdf>
    </shape>
    <shape type="cube"><transform name="to_world"><translate x="2"/></transform>
        <emitter type="area"><rgb name="radiance" value="1, 2, 3"/></emitter></shape>
    <emitter type="point"><point name="position" x="0" y="4" z="0"/><spectrum name="intensity" value="10"/></emitter>
    <emitter type="constant"><rgb name="radiance" value="0.1"/></emitter>
</scene>
"#;

fn mitsuba_dir() -> PathBuf {
    manifest().join("../../../shared/interop/mitsuba-data/tests/scenes/bsdf_spheres")
}

fn mitsuba_seeds() -> Vec<Vec<u8>> {
    let mut seeds = vec![MITSUBA_SCENE.as_bytes().to_vec()];
    for f in ["fragments/sphere_grid.xml", "test_textured_diffuse_path.xml"] {
        if let Ok(b) = std::fs::read(mitsuba_dir().join(f)) {
            seeds.push(b);
        }
    }
    seeds
}

/// Elements nested, repeated and valued at random.
fn mitsuba_grammar() -> impl Strategy<Value = Vec<u8>> {
    let tag = prop_oneof![
        Just("<shape type=\"sphere\">"),
        Just("<bsdf type=\"twosided\">"),
        Just("<transform name=\"to_world\">"),
        Just("<include filename=\"fuzz.xml\"/>"),
        Just("<ref id=\"grey\"/>"),
        Just("<float name=\"radius\" value=\"1e39\"/>"),
        Just("<integer name=\"sample_count\" value=\"4294967296\"/>"),
        Just("<spectrum name=\"reflectance\" value=\"700:1, 400:2\"/>"),
        Just("<rotate angle=\"nan\"/>"),
        Just("<default name=\"a\" value=\"$a$a\"/>"),
        Just("</shape>"),
        Just("</bsdf>"),
        Just("<!--"),
    ];
    prop::collection::vec(tag, 0..40).prop_map(|tags| {
        let body: String = tags.concat();
        MITSUBA_SCENE.replacen("<shape type=\"cube\">", &format!("{body}<shape type=\"cube\">"), 1).into_bytes()
    })
}

fn check_mitsuba(input: &[u8]) -> Result<(), TestCaseError> {
    let src = String::from_utf8_lossy(input);
    let o = Overrides { format: Some(prism_scene::Format::Mitsuba), ..Default::default() };
    let base = mitsuba_dir();
    let r = timed(|| load_str(&src, "fuzz.xml", &base, &o))?;
    match r {
        Ok(_) => loaded(),
        Err(e) => {
            let text = e.to_string();
            prop_assert!(text.starts_with("error: "), "{text}");
            match e.line() {
                Some(l) => {
                    prop_assert!(e.column().is_some_and(|c| c >= 1), "{}", text);
                    if e.file() == "fuzz.xml" {
                        prop_assert!(l >= 1 && l <= src.split('\n').count(), "line {} of: {}", l, text);
                    }
                }
                None => prop_assert!(
                    matches!(e.kind(), ErrorKind::MissingKey { .. } | ErrorKind::Conflict(_)),
                    "an error without a line: {}",
                    text
                ),
            }
        }
    }
    Ok(())
}

#[test]
fn fuzz_mitsuba() {
    let o = Overrides { format: Some(prism_scene::Format::Mitsuba), ..Default::default() };
    if let Err(e) = load_str(MITSUBA_SCENE, "seed.xml", &mitsuba_dir(), &o) {
        panic!("the seed does not load: {e}");
    }
    fuzz("mitsuba", 200, prop_oneof![4 => mutated(mitsuba_seeds()), 1 => mitsuba_grammar()], check_mitsuba);
}

// ---------------------------------------------------------------- pbrt-v4

fn pbrt_dir() -> PathBuf {
    manifest().join("../prism-cli/tests/pbrt-v4")
}

fn pbrt_seeds() -> Vec<Vec<u8>> {
    let mut seeds: Vec<Vec<u8>> = std::fs::read_dir(pbrt_dir())
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "pbrt"))
                .filter_map(|p| std::fs::read(p).ok())
                .collect()
        })
        .unwrap_or_default();
    let cornell = manifest().join("../../../shared/interop/bitterli/cornell-box/pbrt/scene-v4.pbrt");
    if let Ok(b) = std::fs::read(cornell) {
        seeds.push(b);
    }
    seeds.sort();
    seeds
}

/// Directives and parameter lists strung together at random.
fn pbrt_grammar() -> impl Strategy<Value = Vec<u8>> {
    let piece = prop_oneof![
        Just("AttributeBegin\n"),
        Just("AttributeEnd\n"),
        Just("Translate 1 2 3\n"),
        Just("Scale -1 1 1\n"),
        Just("Transform [ 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1 ]\n"),
        Just("Shape \"sphere\" \"float radius\" [ 1e39 ]\n"),
        Just("Shape \"trianglemesh\" \"point3 P\" [ 0 0 0 1 0 0 0 1 0 ] \"integer indices\" [ 0 1 4294967296 ]\n"),
        Just("Material \"conductor\" \"spectrum eta\" \"metal-Cu-eta\"\n"),
        Just("MakeNamedMaterial \"m\" \"string type\" \"diffuse\"\nNamedMaterial \"m\"\n"),
        Just("AreaLightSource \"diffuse\" \"blackbody L\" [ 6500 ]\n"),
        Just("ObjectBegin \"o\"\nShape \"sphere\"\nObjectEnd\nObjectInstance \"o\"\n"),
        Just("Include \"fuzz.pbrt\"\n"),
        Just("\"float fov\" [ nan ]\n"),
        Just("[ [ ] ]\n"),
        Just("\"unterminated\n"),
    ];
    prop::collection::vec(piece, 0..40).prop_map(|p| {
        let mut s = String::from("LookAt 0 0 5 0 0 0 0 1 0\nCamera \"perspective\" \"float fov\" 45\nFilm \"rgb\" \"integer xresolution\" 8 \"integer yresolution\" 6\nWorldBegin\n");
        s.push_str(&p.concat());
        s.into_bytes()
    })
}

fn check_pbrt(input: &[u8]) -> Result<(), TestCaseError> {
    let src = String::from_utf8_lossy(input);
    let o = Overrides { format: Some(prism_scene::Format::Pbrt), lenient: true, ..Default::default() };
    let r = timed(|| load_str(&src, "fuzz.pbrt", &pbrt_dir(), &o))?;
    match r {
        Ok(_) => loaded(),
        Err(e) => {
            let text = e.to_string();
            prop_assert!(text.starts_with("error: "), "{text}");
            if let Some(l) = e.line() {
                prop_assert!(e.column().is_some_and(|c| c >= 1), "{}", text);
                if e.file() == "fuzz.pbrt" {
                    prop_assert!(l >= 1 && l <= src.split('\n').count(), "line {} of: {}", l, text);
                }
            }
        }
    }
    Ok(())
}

#[test]
fn fuzz_pbrt() {
    let seeds = pbrt_seeds();
    fuzz("pbrt", 200, prop_oneof![4 => mutated(seeds), 1 => pbrt_grammar()], check_pbrt);
}

// ---------------------------------------------------------------- textures

/// A scene whose one material uses the image texture `file`.
fn texture_scene(file: &str) -> String {
    format!(
        "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\n[textures.t]\ntype = \"image\"\nfile = \"{file}\"\n\n\
         [materials.m]\ntexture = \"t\"\n\n[[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\n"
    )
}

#[test]
fn fuzz_texture_files() {
    let png = repo_file("scenes/textures/tiles.png");
    let dir = std::env::temp_dir().join(format!("prism-fuzz-textures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = texture_scene("t.png");
    std::fs::write(dir.join("t.png"), &png).unwrap();
    load_str(&src, "fuzz.toml", &dir, &Overrides::default()).expect("the unmutated texture loads");
    let check = |input: &[u8]| {
        std::fs::write(dir.join("t.png"), input).unwrap();
        let r = timed(|| load_str(&src, "fuzz.toml", &dir, &Overrides::default()))?;
        if r.is_ok() {
            loaded();
        }
        if let Err(e) = r {
            let text = e.to_string();
            prop_assert_eq!(e.line(), Some(7), "{}", text);
            prop_assert!(text.contains("t.png"), "{}", text);
        }
        Ok(())
    };
    // Every mutation, plus the plain truncations: a PNG cut anywhere.
    let cut = (0..png.len()).prop_map({
        let png = png.clone();
        move |n| png[..n].to_vec()
    });
    let not_images = prop::collection::vec(any::<u8>(), 0..512);
    fuzz("texture", 200, prop_oneof![2 => mutated(vec![png]), 1 => cut, 1 => not_images], check);
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------- glTF extensions

/// A Draco stream of a quad: float positions (id 0), normals (1) and uvs (2).
fn draco_stream() -> Vec<u8> {
    use draco_core::{DataType, EncoderBuffer, EncoderOptions, FaceIndex, GeometryAttributeType, MeshEncoder};
    let mut mesh = draco_core::Mesh::new();
    let mut add = |kind, rows: &[&[f32]]| {
        let mut a = draco_core::PointAttribute::new();
        a.init(kind, rows[0].len() as u8, DataType::Float32, false, rows.len());
        for (i, v) in rows.iter().copied().flatten().enumerate() {
            a.buffer_mut().write(i * 4, &v.to_le_bytes());
        }
        mesh.add_attribute(a);
    };
    add(GeometryAttributeType::Position, &[&[0.0, 0.0, 0.0], &[1.0, 0.0, 0.0], &[1.0, 1.0, 0.0], &[0.0, 1.0, 0.0]]);
    let n: &[f32] = &[0.0, 0.0, 1.0];
    add(GeometryAttributeType::Normal, &[n; 4]);
    add(GeometryAttributeType::TexCoord, &[&[0.0, 0.0], &[1.0, 0.0], &[1.0, 1.0], &[0.0, 1.0]]);
    mesh.set_num_faces(2);
    mesh.set_face(FaceIndex(0), [0u32.into(), 1u32.into(), 2u32.into()]);
    mesh.set_face(FaceIndex(1), [0u32.into(), 2u32.into(), 3u32.into()]);
    let mut encoder = MeshEncoder::new();
    encoder.set_mesh(mesh);
    let mut buffer = EncoderBuffer::new();
    encoder.encode(&EncoderOptions::new(), &mut buffer).expect("encode");
    buffer.data().to_vec()
}

/// A GLB of the extensions Prism reads: a Draco primitive over `stream`, a
/// primitive of quantized accessors (shorts, normalized bytes), and a
/// point, a spot and a directional light.
fn ext_glb(stream: &[u8]) -> Vec<u8> {
    let mut bin = stream.to_vec();
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let quant_at = bin.len();
    for p in [[0i16, 0, 0], [2, 0, 0], [0, 2, 0]] {
        p.iter().for_each(|x| bin.extend(x.to_le_bytes()));
        bin.extend([0, 0]);
    }
    for _ in 0..3 {
        bin.extend([0u8, 0, 127, 0]);
    }
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0, 1, 2, 3, 4]}}],
"extensionsUsed": ["KHR_draco_mesh_compression", "KHR_mesh_quantization", "KHR_lights_punctual"],
"extensionsRequired": ["KHR_draco_mesh_compression", "KHR_mesh_quantization"],
"extensions": {{"KHR_lights_punctual": {{"lights": [{{"type": "point", "intensity": 100, "range": 4}},
  {{"type": "spot", "color": [1, 0.5, 0], "spot": {{"innerConeAngle": 0.1, "outerConeAngle": 0.5}}}},
  {{"type": "directional", "intensity": 3}}]}}}},
"nodes": [{{"mesh": 0}}, {{"mesh": 1, "scale": [0.5, 0.5, 0.5]}},
  {{"translation": [0, 3, 0], "extensions": {{"KHR_lights_punctual": {{"light": 0}}}}}},
  {{"rotation": [-0.7071, 0, 0, 0.7071], "extensions": {{"KHR_lights_punctual": {{"light": 1}}}}}},
  {{"extensions": {{"KHR_lights_punctual": {{"light": 2}}}}}}],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}, "indices": 3,
    "extensions": {{"KHR_draco_mesh_compression": {{"bufferView": 0,
      "attributes": {{"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2}}}}}}}}]}},
  {{"primitives": [{{"attributes": {{"POSITION": 4, "NORMAL": 5}}}}]}}],
"buffers": [{{"byteLength": {len}}}],
"bufferViews": [{{"buffer": 0, "byteOffset": 0, "byteLength": {slen}}},
  {{"buffer": 0, "byteOffset": {quant_at}, "byteLength": 24, "byteStride": 8}},
  {{"buffer": 0, "byteOffset": {norm_at}, "byteLength": 12, "byteStride": 4}}],
"accessors": [{{"componentType": 5126, "count": 4, "type": "VEC3"}},
  {{"componentType": 5126, "count": 4, "type": "VEC3"}},
  {{"componentType": 5126, "count": 4, "type": "VEC2"}},
  {{"componentType": 5123, "count": 6, "type": "SCALAR"}},
  {{"bufferView": 1, "componentType": 5122, "count": 3, "type": "VEC3"}},
  {{"bufferView": 2, "componentType": 5120, "normalized": true, "count": 3, "type": "VEC3"}}]}}
"#,
        len = bin.len(),
        slen = stream.len().max(1),
        norm_at = quant_at + 24,
    );
    glb(&json, &bin)
}

#[test]
fn fuzz_gltf_extensions() {
    let stream = draco_stream();
    let seed = ext_glb(&stream);
    let s = parse_gltf(&seed, Path::new("no-such-dir/fuzz.gltf")).unwrap_or_else(|e| panic!("the seed: {e}"));
    assert_eq!((s.meshes.len(), s.lights.len()), (2, 3));
    // The whole GLB mutated (its JSON, the quantized data, the stream), and
    // the Draco stream alone mutated inside a valid document.
    let streams = mutated(vec![stream]).prop_map(|s| ext_glb(&s));
    fuzz("gltf-extensions", 600, prop_oneof![1 => mutated(vec![seed]), 1 => streams], check_gltf);
}

// ---------------------------------------------------------------- glTF meshopt

/// The meshopt streams of a quad (all 4-byte strides, 4 vertices): positions
/// (attribute codec `version`), octahedral normals, colours (`COLOR` filter,
/// KHR only, else none) and `TRIANGLES` indices (u16).
fn meshopt_streams(version: u8, color_filter: bool) -> Vec<Vec<u8>> {
    use meshoptimizer_rs::codec::{IndexEncoding, VertexEncoding, encode_filter_color, encode_filter_oct};
    use meshoptimizer_rs::codec::{encode_index_buffer, encode_vertex_buffer};
    use meshoptimizer_rs::{Limits, Workspace};
    let mut ws = Workspace::new(Limits::default());
    let enc = VertexEncoding::new(version, 2).unwrap();
    let positions: Vec<u8> =
        [0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 1.0, 0.0].iter().flat_map(|x| x.to_le_bytes()).collect();
    let normals = encode_filter_oct(4, 4, 8, &[0.0, 0.0, 1.0, 0.0].repeat(4), &mut ws).unwrap();
    let rgba = [1.0f32, 0.5, 0.25, 1.0, 0.0, 1.0, 0.0, 1.0, 0.2, 0.4, 0.6, 1.0, 1.0, 1.0, 1.0, 1.0];
    let colors = if color_filter {
        encode_filter_color(4, 4, 8, &rgba, &mut ws).unwrap()
    } else {
        rgba.map(|c| (c * 255.0) as u8).to_vec()
    };
    vec![
        encode_vertex_buffer(&positions, 4, 12, enc, &mut ws).unwrap(),
        encode_vertex_buffer(&normals, 4, 4, enc, &mut ws).unwrap(),
        encode_vertex_buffer(&colors, 4, 4, enc, &mut ws).unwrap(),
        encode_index_buffer(&[0, 1, 2, 0, 2, 3], IndexEncoding::new(1).unwrap(), &mut ws).unwrap(),
    ]
}

/// The layout of each of [`meshopt_streams`]: count, stride, mode, filter.
const MESHOPT_VIEWS: [(u64, u64, &str, &str); 4] = [
    (4, 12, "ATTRIBUTES", "NONE"),
    (4, 4, "ATTRIBUTES", "OCTAHEDRAL"),
    (4, 4, "ATTRIBUTES", "COLOR"),
    (6, 2, "TRIANGLES", "NONE"),
];

/// A GLB of a quad whose four views are `streams`, compressed with extension
/// `name` in the layouts `views`, over a fallback buffer that holds no data.
fn meshopt_glb(name: &str, streams: &[Vec<u8>], views: &[(u64, u64, &str, &str)]) -> Vec<u8> {
    let (mut bin, mut parts, mut at) = (Vec::new(), Vec::new(), 0u64);
    for (s, &(count, stride, mode, filter)) in streams.iter().zip(views) {
        let filter = if filter == "COLOR" && name.starts_with("EXT") { "NONE" } else { filter };
        let length = count.saturating_mul(stride);
        parts.push(format!(
            r#"{{"buffer": 1, "byteOffset": {at}, "byteLength": {length}, "extensions": {{"{name}": {{"buffer": 0,
  "byteOffset": {}, "byteLength": {}, "byteStride": {stride}, "count": {count}, "mode": "{mode}", "filter": "{filter}"}}}}}}"#,
            bin.len(),
            s.len()
        ));
        at = at.saturating_add(length);
        bin.extend(s);
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
    }
    let json = format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
"extensionsUsed": ["{name}", "KHR_mesh_quantization"], "extensionsRequired": ["{name}", "KHR_mesh_quantization"],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "NORMAL": 1, "COLOR_0": 2}}, "indices": 3}}]}}],
"buffers": [{{"byteLength": {}}}, {{"byteLength": {}, "extensions": {{"{name}": {{"fallback": true}}}}}}],
"bufferViews": [{}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"}},
  {{"bufferView": 1, "componentType": 5120, "normalized": true, "count": 4, "type": "VEC3"}},
  {{"bufferView": 2, "componentType": 5121, "normalized": true, "count": 4, "type": "VEC4"}},
  {{"bufferView": 3, "componentType": 5123, "count": 6, "type": "SCALAR"}}]}}
"#,
        bin.len().max(1),
        at.max(1),
        parts.join(",\n  ")
    );
    glb(&json, &bin)
}

#[test]
fn fuzz_gltf_meshopt() {
    let khr = meshopt_streams(1, true);
    let ext = meshopt_streams(0, false);
    let layout_streams = (khr.clone(), ext.clone());
    let mut seeds = vec![
        meshopt_glb("KHR_meshopt_compression", &khr, &MESHOPT_VIEWS),
        meshopt_glb("EXT_meshopt_compression", &ext, &MESHOPT_VIEWS),
    ];
    // And gltfpack's own output (tests/data/meshopt).
    for f in ["robot-ext.glb", "robot-khr.glb"] {
        seeds.push(repo_file(&format!("crates/prism-scene/tests/data/meshopt/{f}")));
    }
    for seed in &seeds {
        let s = parse_gltf(seed, Path::new("no-such-dir/fuzz.gltf")).unwrap_or_else(|e| panic!("a seed: {e}"));
        assert!(!s.meshes.is_empty());
    }
    // One stream mutated inside a valid document.
    let one_stream = (0..4usize, mutated(khr.clone())).prop_map(move |(k, s)| {
        let mut streams = khr.clone();
        streams[k] = s;
        meshopt_glb("KHR_meshopt_compression", &streams, &MESHOPT_VIEWS)
    });
    // Valid streams under random layouts: counts and strides that disagree, other modes and filters.
    let count = prop_oneof![0u64..8, Just(3), Just(6), Just(1 << 20), Just(u64::from(u32::MAX)), Just(1 << 62)];
    let stride = prop_oneof![Just(0u64), Just(2), Just(3), Just(4), Just(6), Just(8), Just(12), Just(256), Just(260)];
    let mode = prop::sample::select(vec!["ATTRIBUTES", "TRIANGLES", "INDICES", "POINTS"]);
    let filter = prop::sample::select(vec!["NONE", "OCTAHEDRAL", "QUATERNION", "EXPONENTIAL", "COLOR", "BLUR"]);
    let layouts = (0..4usize, count, stride, mode, filter, any::<bool>()).prop_map(move |(k, c, s, m, f, v1)| {
        let mut views = MESHOPT_VIEWS;
        views[k] = (c, s, m, f);
        let (name, streams) = if v1 {
            ("KHR_meshopt_compression", &layout_streams.0)
        } else {
            ("EXT_meshopt_compression", &layout_streams.1)
        };
        meshopt_glb(name, streams, &views)
    });
    fuzz("gltf-meshopt", 600, prop_oneof![2 => mutated(seeds), 2 => one_stream, 1 => layouts], check_gltf);
}

#[test]
fn fuzz_embedded_textures() {
    let png = repo_file("scenes/textures/tiles.png");
    let dir = std::env::temp_dir().join(format!("prism-fuzz-embedded-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let doc = |image: &[u8]| {
        format!(
            r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
"meshes": [{{"primitives": [{{"attributes": {{"POSITION": 0, "TEXCOORD_0": 1}}, "material": 0}}]}}],
"materials": [{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0}}}},
  "normalTexture": {{"index": 0}}}}],
"textures": [{{"source": 0}}],
"images": [{{"uri": "data:image/png;base64,{}"}}],
"buffers": [{{"uri": "data:application/octet-stream;base64,{}", "byteLength": 60}}],
"bufferViews": [{{"buffer": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": 24}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}},
  {{"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC2"}}]}}"#,
            base64(image),
            base64(
                &[[0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
                    .iter()
                    .flatten()
                    .chain([0f32, 0.0, 1.0, 0.0, 0.0, 1.0].iter())
                    .flat_map(|x| x.to_le_bytes())
                    .collect::<Vec<u8>>()
            ),
        )
    };
    let src = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\n[[objects]]\ntype = \"mesh\"\nfile = \"t.gltf\"\n";
    std::fs::write(dir.join("t.gltf"), doc(&png)).unwrap();
    load_str(src, "fuzz.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("the unmutated model: {e}"));
    let check = |input: &[u8]| {
        std::fs::write(dir.join("t.gltf"), doc(input)).unwrap();
        match timed(|| load_str(src, "fuzz.toml", &dir, &Overrides::default()))? {
            Ok(_) => loaded(),
            Err(e) => {
                let text = format!("{e:#}");
                prop_assert!(text.contains("images[0]"), "{}", text);
            }
        }
        Ok(())
    };
    let cut = (0..png.len()).prop_map({
        let png = png.clone();
        move |n| png[..n].to_vec()
    });
    fuzz("embedded-texture", 150, prop_oneof![2 => mutated(vec![png]), 1 => cut], check);
    let _ = std::fs::remove_dir_all(&dir);
}

// ---------------------------------------------------------------- corpus

/// Whether the `target` reader refuses `input` (as the checks above call it).
fn refused(target: &str, input: &[u8]) -> bool {
    match target {
        "obj" => parse_obj(input, &obj_file()).is_err(),
        "ply" => parse_ply(input, Path::new("fuzz.ply")).is_err(),
        "gltf" => parse_gltf(input, Path::new("no-such-dir/fuzz.gltf")).is_err(),
        _ => {
            let base = manifest().join("../../scenes");
            load_str(&String::from_utf8_lossy(input), "fuzz.toml", &base, &Overrides::default()).is_err()
        }
    }
}

/// Every input the fuzzers found (and every hand-made absurd size field) is
/// refused with an error naming the file and a place in it, quickly; the few
/// named `*-loads` are valid files that once hung or panicked, and now load.
#[test]
fn corpus_inputs_are_refused_cleanly() {
    let root = manifest().join("tests/fuzz-corpus");
    let mut seen = 0;
    for (target, check) in [
        ("obj", check_obj as fn(&[u8]) -> Result<(), TestCaseError>),
        ("ply", check_ply),
        ("gltf", check_gltf),
        ("toml", check_toml),
    ] {
        let Ok(entries) = std::fs::read_dir(root.join(target)) else { continue };
        let mut paths: Vec<PathBuf> = entries.map(|e| e.unwrap().path()).collect();
        paths.sort();
        for path in paths {
            let input = std::fs::read(&path).unwrap();
            if let Err(e) = check(&input) {
                panic!("{}: {e}", path.display());
            }
            // A name ending in `-loads` is a valid file that once hung or panicked.
            let loads = path.file_stem().is_some_and(|s| s.to_string_lossy().ends_with("-loads"));
            assert_eq!(refused(target, &input), !loads, "{}: refused or loaded wrongly", path.display());
            seen += 1;
        }
    }
    assert!(seen > 0, "the corpus in {} is empty", root.display());
}

/// A document whose one mesh has `prims` primitives all reading the same
/// `n`-element index accessor (and the same three positions).
fn shared_accessor_doc(prims: usize, n: usize) -> Vec<u8> {
    let mut bin = Vec::new();
    for p in [[0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        p.iter().for_each(|x| bin.extend(x.to_le_bytes()));
    }
    for k in 0..n as u32 {
        bin.extend((k % 3).to_le_bytes());
    }
    let prim = r#"{"attributes": {"POSITION": 0}, "indices": 1}"#;
    let prims = vec![prim; prims].join(", ");
    format!(
        r#"{{"asset": {{"version": "2.0"}}, "scenes": [{{"nodes": [0]}}], "nodes": [{{"mesh": 0}}],
"meshes": [{{"primitives": [{prims}]}}],
"buffers": [{{"uri": "data:application/octet-stream;base64,{}", "byteLength": {}}}],
"bufferViews": [{{"buffer": 0, "byteLength": 36}}, {{"buffer": 0, "byteOffset": 36, "byteLength": {}}}],
"accessors": [{{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}},
  {{"bufferView": 1, "componentType": 5125, "count": {n}, "type": "SCALAR"}}]}}"#,
        base64(&bin),
        bin.len(),
        4 * n
    )
    .into_bytes()
}

/// Primitives may share an accessor, but a small file cannot expand without
/// bound by sharing one many times: past 16 elements per buffer byte it is
/// refused, at the accessor's JSON path, before the vectors are allocated.
#[test]
fn sharing_an_accessor_is_read_within_a_budget_of_the_file_size() {
    let n = 3 * 1365;
    let file = Path::new("shared.gltf");
    let few = parse_gltf(&shared_accessor_doc(8, n), file).unwrap();
    assert_eq!(few.meshes.len(), 8);
    assert!(few.meshes.iter().all(|m| m.triangles.len() == n / 3));
    // 16 elements per byte of the 36 + 4n byte buffer, plus 2^16; each
    // primitive reads 3 positions and n indices.
    let budget = 16 * (36 + 4 * n) + (1 << 16);
    let e = parse_gltf(&shared_accessor_doc(100, n), file).unwrap_err();
    let Location::Json(at) = &e.location else { panic!("{e}") };
    let p: usize =
        at.strip_prefix("meshes[0].primitives[").and_then(|r| r.strip_suffix("].indices")).unwrap().parse().unwrap();
    assert!(p * (n + 3) + 3 + n > budget && (p - 1) * (n + 3) + 3 + n <= budget, "{e}");
    assert!(e.message.contains("16 per byte"), "{e}");
}

/// A document placing a mesh of `prims` one-triangle primitives at `nodes` nodes.
fn placements_doc(prims: usize, nodes: usize) -> Vec<u8> {
    let mut bin = Vec::new();
    for p in [[0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        p.iter().for_each(|x| bin.extend(x.to_le_bytes()));
    }
    let prims = vec![r#"{"attributes":{"POSITION":0}}"#; prims].join(",");
    let node_list = vec![r#"{"mesh":0}"#; nodes].join(",");
    let roots: Vec<String> = (0..nodes).map(|n| n.to_string()).collect();
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scenes":[{{"nodes":[{}]}}],"nodes":[{node_list}],"meshes":[{{"primitives":[{prims}]}}],
"buffers":[{{"uri":"data:application/octet-stream;base64,{}","byteLength":36}}],
"bufferViews":[{{"buffer":0,"byteLength":36}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3"}}]}}"#,
        roots.join(","),
        base64(&bin)
    )
    .into_bytes()
}

/// Many nodes placing a mesh of few primitives is instancing and loads; a
/// small document multiplying thousands of primitives by thousands of nodes
/// is refused at a node before any instance is made (16 per JSON byte, plus 2^16).
#[test]
fn placements_are_bounded_by_the_document_size() {
    let file = Path::new("placed.gltf");
    let many_nodes = parse_gltf(&placements_doc(3, 3000), file).unwrap();
    assert_eq!(many_nodes.instances.len(), 9000);
    let doc = placements_doc(3000, 3000);
    let e = parse_gltf(&doc, file).unwrap_err();
    let Location::Json(at) = &e.location else { panic!("{e}") };
    let node: usize = at.strip_prefix("nodes[").and_then(|r| r.strip_suffix(']')).unwrap().parse().unwrap();
    let max = 16 * doc.len() + (1 << 16);
    assert!(node * 3000 <= max && (node + 1) * 3000 > max, "{e}");
    assert!(e.message.contains("absurd count"), "{e}");
}
