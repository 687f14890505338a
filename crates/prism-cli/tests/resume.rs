//! Renders that are never lost: interrupted by SIGINT and resumed, stopped by
//! a time limit, split into sample ranges and crops and merged, killed with
//! SIGKILL at random moments. Final images are compared byte for byte (EXR)
//! with one uninterrupted render.

mod common;
use common::TempDir;
use prism_io::checkpoint;
use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const CORNELL: &str = include_str!("../../../scenes/cornell.toml");
/// Small and long enough (many samples) to be interrupted while it runs.
/// One sample per pass, so that a signal is never far from a pass boundary.
const LONG: &[&str] = &["--width", "16", "--height", "12", "--spp", "2048", "--threads", "2", "--pass-spp", "1"];
const SHORT: &[&str] = &["--width", "20", "--height", "14", "--spp", "12", "-q"];

fn prism(dir: &TempDir, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prism")).args(args).current_dir(&dir.0).output().expect("the prism binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn ok(o: &Output) {
    assert!(o.status.success(), "prism failed: {}", stderr(o));
}

fn render(dir: &TempDir, out: &str, base: &[&str], extra: &[&str]) -> Output {
    let mut args = vec!["render", "scene.toml", "-o", out];
    args.extend_from_slice(base);
    args.extend_from_slice(extra);
    prism(dir, &args)
}

fn bytes(dir: &TempDir, name: &str) -> Vec<u8> {
    std::fs::read(dir.path(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn setup(tag: &str) -> TempDir {
    let dir = TempDir::new(tag);
    dir.write("scene.toml", CORNELL);
    dir
}

fn wait_for(path: &Path, limit: Duration) {
    let start = Instant::now();
    while !path.exists() {
        assert!(start.elapsed() < limit, "{} never appeared", path.display());
        std::thread::sleep(Duration::from_millis(2));
    }
}

/// Starts a long render writing after every pass and sends it `signal` (INT
/// or TERM) `delay` after its first image appeared; returns how many samples
/// it had done.
fn interrupt(dir: &TempDir, args: &[&str], signal: &str, delay: Duration) -> u32 {
    let out = dir.path("int.exr");
    let _ = std::fs::remove_file(&out);
    let child = Command::new(env!("CARGO_BIN_EXE_prism"))
        .args(args)
        .current_dir(&dir.0)
        .stderr(Stdio::piped())
        .spawn()
        .expect("the prism binary runs");
    wait_for(&out, Duration::from_secs(20));
    std::thread::sleep(delay);
    let killed = Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.contains("interrupted after") && err.contains("prism render --resume int.exr.ckpt"), "{err}");
    let ck = checkpoint::read(&dir.path("int.exr.ckpt")).unwrap();
    assert!(!ck.is_complete());
    ck.film.samples.end
}

#[test]
fn interrupted_and_resumed_renders_are_bit_identical_at_several_points() {
    let dir = setup("resume");
    ok(&render(&dir, "full.exr", LONG, &["-q"]));
    let full = bytes(&dir, "full.exr");
    let mut args = vec!["render", "scene.toml", "-o", "int.exr", "--write-every", "0"];
    args.extend_from_slice(LONG);
    let mut points = Vec::new();
    for (signal, delay) in [("INT", 0), ("TERM", 40), ("INT", 150)] {
        let done = interrupt(&dir, &args, signal, Duration::from_millis(delay));
        points.push(done);
        let o = prism(&dir, &["render", "--resume", "int.exr.ckpt", "-q"]);
        ok(&o);
        assert_eq!(bytes(&dir, "int.exr"), full, "SIG{signal} after {done} samples");
        assert!(!dir.path("int.exr.ckpt").exists(), "a finished render leaves no checkpoint");
    }
    // Interrupted twice: the resumed render is interrupted again.
    let first = interrupt(&dir, &args, "INT", Duration::from_millis(20));
    let resume = ["render", "--resume", "int.exr.ckpt", "--write-every", "0", "--threads", "1"];
    let second = interrupt(&dir, &resume, "TERM", Duration::from_millis(20));
    assert!(second > first, "the resumed render made progress: {first} then {second}");
    ok(&prism(&dir, &["render", "--resume", "int.exr.ckpt", "-q"]));
    assert_eq!(bytes(&dir, "int.exr"), full);
    eprintln!("interrupted after {points:?}, then {first} and {second} samples per pixel");
}

#[test]
fn a_time_limit_stops_with_a_checkpoint_and_exit_status_0() {
    let dir = setup("time");
    ok(&render(&dir, "full.exr", LONG, &["-q"]));
    let o = render(&dir, "t.exr", LONG, &["--time-limit", "0"]);
    ok(&o);
    assert!(stderr(&o).contains("time limit reached after 1 of 2048 samples"), "{}", stderr(&o));
    let ck = checkpoint::read(&dir.path("t.exr.ckpt")).unwrap();
    assert_eq!(ck.film.samples, 0..1);
    ok(&prism(&dir, &["render", "--resume", "t.exr.ckpt", "-o", "t2.exr", "-q"]));
    assert_eq!(bytes(&dir, "t2.exr"), bytes(&dir, "full.exr"));
}

#[test]
fn merged_sample_ranges_and_crops_equal_one_render() {
    let dir = setup("merge");
    ok(&render(&dir, "full.exr", SHORT, &[]));
    ok(&render(&dir, "full.png", SHORT, &["--tonemap", "filmic"]));
    let full = bytes(&dir, "full.exr");
    for (i, ranges) in [&["0..5", "5..12"][..], &["0..3", "3..4", "4..12"]].iter().enumerate() {
        let mut parts = Vec::new();
        for r in ranges.iter() {
            let name = format!("s{i}-{r}.exr");
            ok(&render(&dir, &name, SHORT, &["--samples", r]));
            parts.push(name);
        }
        let mut args = vec!["merge", "-o", "m.exr"];
        args.extend(parts.iter().rev().map(String::as_str));
        ok(&prism(&dir, &args));
        assert_eq!(bytes(&dir, "m.exr"), full, "{ranges:?}");
    }
    let mut args = vec!["merge".to_string(), "-o".into(), "crops.exr".into()];
    for c in ["0,0,9,5", "9,0,20,5", "0,5,9,14", "9,5,20,14"] {
        let name = format!("c{c}.exr");
        ok(&render(&dir, &name, SHORT, &["--crop", c, "--tonemap", "filmic"]));
        args.push(format!("{name}.ckpt"));
    }
    let o = prism(&dir, &args.iter().map(String::as_str).collect::<Vec<_>>());
    ok(&o);
    assert!(stderr(&o).contains("merged 4 parts (20x14, 12 spp) into crops.exr"), "{}", stderr(&o));
    assert_eq!(bytes(&dir, "crops.exr"), full);
    // 8-bit outputs take the parts' tone curve.
    args[2] = "crops.png".into();
    ok(&prism(&dir, &args.iter().map(String::as_str).collect::<Vec<_>>()));
    assert_eq!(bytes(&dir, "crops.png"), bytes(&dir, "full.png"));
}

#[test]
fn mismatched_parts_are_refused_naming_the_files_and_the_difference() {
    let dir = setup("refuse");
    ok(&render(&dir, "a.exr", SHORT, &["--samples", "0..6"]));
    ok(&render(&dir, "b.exr", SHORT, &["--samples", "6..12"]));
    ok(&render(&dir, "seed.exr", SHORT, &["--samples", "6..12", "--seed", "5"]));
    ok(&render(&dir, "over.exr", SHORT, &["--samples", "5..12"]));
    ok(&render(&dir, "late.exr", SHORT, &["--samples", "7..12"]));
    ok(&render(&dir, "left.exr", SHORT, &["--crop", "0,0,12,14"]));
    ok(&render(&dir, "top.exr", SHORT, &["--crop", "0,0,20,4"]));
    dir.write("other.toml", &CORNELL.replace("[render]", "[render]\n# another scene"));
    ok(&prism(
        &dir,
        &[
            "render",
            "other.toml",
            "-o",
            "other.exr",
            "--samples",
            "6..12",
            "--width",
            "20",
            "--height",
            "14",
            "--spp",
            "12",
            "-q",
        ],
    ));
    let refused = |parts: &[&str], want: &[&str]| {
        let mut args = vec!["merge", "-o", "m.exr"];
        args.extend_from_slice(parts);
        let o = prism(&dir, &args);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{parts:?}: {err}");
        for w in want {
            assert!(err.contains(w), "{parts:?}: '{w}' not in {err}");
        }
        assert!(!dir.path("m.exr").exists(), "{parts:?} wrote an image");
    };
    refused(&["a.exr", "seed.exr"], &["'seed.exr.ckpt'", "'a.exr.ckpt'", "different settings (seed 5 vs"]);
    refused(&["a.exr", "other.exr"], &["'other.exr.ckpt'", "different scenes (the scene files differ", "other.toml"]);
    refused(&["a.exr", "over.exr"], &["'a.exr.ckpt' (samples 0..6", "'over.exr.ckpt' (samples 5..12", "same samples"]);
    refused(&["left.exr", "top.exr"], &["crop 0,0,12,14", "crop 0,0,20,4", "same samples of the same pixels"]);
    refused(&["a.exr", "late.exr"], &["pixel (0, 0) has samples [0..6, 7..12]"]);
    refused(&["a.exr"], &["not all 12 samples", "'a.exr.ckpt' (samples 0..6"]);
    refused(&["a.exr", "nothing.exr"], &["cannot read checkpoint 'nothing.exr.ckpt'"]);
    ok(&prism(&dir, &["merge", "a.exr", "b.exr.ckpt", "-o", "m.exr"]));

    // A render whose scene file changed since its checkpoint is not resumed.
    ok(&render(&dir, "r.exr", SHORT, &["--time-limit", "0"]));
    dir.write("scene.toml", &CORNELL.replace("[render]", "[render]\n# edited"));
    let o = prism(&dir, &["render", "--resume", "r.exr.ckpt"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("scene.toml' has changed since checkpoint 'r.exr.ckpt'"), "{err}");
    // Nor a damaged checkpoint; and bad ranges and crops are refused up front.
    let mut b = bytes(&dir, "r.exr.ckpt");
    let n = b.len() / 2;
    b[n] ^= 0x40;
    std::fs::write(dir.path("r.exr.ckpt"), b).unwrap();
    let o = prism(&dir, &["render", "--resume", "r.exr.ckpt"]);
    assert!(stderr(&o).contains("damaged or incomplete"), "{}", stderr(&o));
    let o = render(&dir, "x.exr", SHORT, &["--samples", "0..13"]);
    assert!(stderr(&o).contains("goes past the 12 samples per pixel"), "{}", stderr(&o));
    let o = render(&dir, "x.exr", SHORT, &["--crop", "0,0,21,3"]);
    assert!(stderr(&o).contains("does not fit the 20x14 image"), "{}", stderr(&o));
    let o = prism(&dir, &["render", "--resume", "a.exr.ckpt", "--seed", "3"]);
    assert!(stderr(&o).contains("takes every setting from the checkpoint"), "{}", stderr(&o));
}

/// A small, seeded generator for the kill times (no dependency for it).
struct Lcg(u64);

impl Lcg {
    fn below(&mut self, n: u64) -> u64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 33) % n
    }
}

#[test]
fn renders_killed_at_random_moments_leave_only_whole_files() {
    const KILLS: usize = 30;
    let dir = setup("kill");
    let seed = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos() as u64;
    let mut rng = Lcg(seed);
    let (mut images, mut checkpoints, mut temps) = (0, 0, 0);
    let mut args = vec!["render", "scene.toml", "-o", "k.exr", "--write-every", "0", "-q"];
    args.extend_from_slice(LONG);
    for i in 0..KILLS {
        let mut child = Command::new(env!("CARGO_BIN_EXE_prism")).args(&args).current_dir(&dir.0).spawn().unwrap();
        std::thread::sleep(Duration::from_millis(5 + rng.below(120)));
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        for name in dir.entries() {
            let path = dir.path(&name);
            match name.as_str() {
                "scene.toml" => {}
                "k.exr" => {
                    let img = prism_io::read_image(&path).unwrap_or_else(|e| panic!("kill {i}: {e:#}"));
                    assert_eq!((img.width, img.height), (16, 12), "kill {i}");
                    images += 1;
                }
                "k.exr.ckpt" => {
                    let ck = checkpoint::read(&path).unwrap_or_else(|e| panic!("kill {i}: {e:#}"));
                    assert_eq!((ck.film.width, ck.film.height), (16, 12), "kill {i}");
                    checkpoints += 1;
                }
                other => {
                    let temp = checkpoint_or_image_temp(other);
                    assert!(temp, "kill {i} left '{other}'");
                    temps += 1;
                }
            }
        }
    }
    eprintln!(
        "{KILLS} kills (seed {seed}): afterwards an image {images} times, a checkpoint {checkpoints} times, \
         {temps} temporary files, all whole"
    );
    assert!(checkpoints > 0, "no render lived long enough to write a checkpoint");
    // The last checkpoint still resumes to the uninterrupted image, and the
    // next render sweeps the dead renders' temporary files away.
    ok(&render(&dir, "full.exr", LONG, &["-q"]));
    if dir.path("k.exr.ckpt").exists() {
        ok(&prism(&dir, &["render", "--resume", "k.exr.ckpt", "-q"]));
        assert_eq!(bytes(&dir, "k.exr"), bytes(&dir, "full.exr"));
    }
    ok(&render(&dir, "k.exr", SHORT, &[]));
    let left: Vec<String> = dir.entries().into_iter().filter(|n| checkpoint_or_image_temp(n)).collect();
    assert!(left.is_empty(), "{left:?}");
}

fn checkpoint_or_image_temp(name: &str) -> bool {
    ["k.exr", "k.exr.ckpt"].iter().any(|t| prism_io::atomic::temp_file_pid(name, t).is_some())
}

/// A scene is its files, not its scene file alone: a part rendered after a
/// mesh it places changed is refused at merge, and so is resuming; moved
/// together to another folder, the parts still merge (paths are relative).
#[test]
fn a_changed_mesh_is_another_scene_and_parts_travel_with_their_folder() {
    let dir = TempDir::new("mesh-identity");
    std::fs::create_dir_all(dir.path("meshes")).unwrap();
    let tri = "v -1 -1 -3\nv 1 -1 -3\nv 0 1 -3\nf 1 2 3\n";
    dir.write("meshes/tri.obj", tri);
    dir.write(
        "scene.toml",
        "[render]\nwidth = 12\nheight = 8\nspp = 4\n[camera]\neye = [0, 0, 0]\nlook_at = [0, 0, -1]\n\
         [materials.m]\ncolor = 0.8\n[[objects]]\ntype = \"mesh\"\nfile = \"meshes/tri.obj\"\nmaterial = \"m\"\n\
         [[lights]]\ntype = \"point\"\nposition = [0, 0, 0]\n",
    );
    let part = |out: &str, samples: &str| prism(&dir, &["render", "scene.toml", "-o", out, "--samples", samples, "-q"]);
    ok(&part("a.exr", "0..2"));
    // The mesh changes (one vertex moves): the second part sees another scene.
    dir.write("meshes/tri.obj", &tri.replace("v 0 1 -3", "v 0 1.5 -3"));
    ok(&part("b.exr", "2..4"));
    let o = prism(&dir, &["merge", "a.exr", "b.exr", "-o", "m.exr"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("different scenes ('meshes/tri.obj' differs"), "{err}");
    let o = prism(&dir, &["render", "--resume", "a.exr.ckpt"]);
    assert!(stderr(&o).contains("'meshes/tri.obj' differs"), "{}", stderr(&o));
    // With the mesh as it was, the parts merge, from another folder too.
    dir.write("meshes/tri.obj", tri);
    ok(&part("b.exr", "2..4"));
    ok(&prism(&dir, &["render", "scene.toml", "-o", "whole.exr", "-q"]));
    let moved = TempDir::new("mesh-identity-moved");
    for f in ["scene.toml", "a.exr.ckpt", "b.exr.ckpt"] {
        std::fs::copy(dir.path(f), moved.path(f)).unwrap();
    }
    std::fs::create_dir_all(moved.path("meshes")).unwrap();
    std::fs::copy(dir.path("meshes/tri.obj"), moved.path("meshes/tri.obj")).unwrap();
    ok(&prism(&moved, &["merge", "a.exr.ckpt", "b.exr.ckpt", "-o", "m.exr"]));
    assert_eq!(bytes(&moved, "m.exr"), bytes(&dir, "whole.exr"));
    let text = String::from_utf8_lossy(&bytes(&moved, "a.exr.ckpt")).into_owned();
    assert!(text.contains("\nscene scene.toml\n") || text.contains("scene scene.toml\n"), "relative scene path");
    assert!(text.contains(" meshes/tri.obj\n"), "the mesh is named relative to the scene");
}
