//! The real `prism` binary, run as a user would: small images in fresh
//! temporary directories.

use prism_io::read_image;
use std::fs;
use std::path::Path;
use std::process::{Command, Output};

mod common;
use common::TempDir;

/// A mirror sphere on a floor, 32×18: the centre pixel sees the mirror.
const SCENE: &str = r#"
[render]
width = 32
height = 18
spp = 2
background = [0.2, 0.3, 0.5]

[camera]
eye = [0, 1, 6]
look_at = [0, 1, 0]

[materials.floor]
color = 0.7

[materials.mirror]
color = 1.0
kd = 0.0
ka = 0.0
kr = 0.9

[[objects]]
name = "floor"
type = "plane"
material = "floor"

[[objects]]
name = "ball"
type = "sphere"
center = [0, 1, 0]
radius = 1
material = "mirror"

[[lights]]
type = "point"
position = [3, 5, 4]
"#;

fn prism(dir: &TempDir, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prism")).args(args).current_dir(&dir.0).output().expect("the prism binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn assert_ok(o: &Output) {
    assert!(o.status.success(), "failed: {}{}", stdout(o), stderr(o));
}

fn assert_size(path: &Path, w: u32, h: u32) {
    let img = read_image(path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
    assert_eq!((img.width, img.height), (w, h), "{}", path.display());
}

#[test]
fn renders_every_format_at_the_requested_size() {
    let d = TempDir::new("formats");
    d.write("scene.toml", SCENE);
    for out in ["a.png", "a.ppm", "a.exr", "a.pfm", "b.PNG"] {
        let o = prism(&d, &["render", "scene.toml", "-o", out, "--width", "24", "--height", "10"]);
        assert_ok(&o);
        let err = stderr(&o);
        assert!(err.contains("rendered 24x10, 2 spp in "), "{err}");
        assert!(err.contains(" Mrays/s, "), "{err}");
        assert!(err.contains(&format!("wrote {out}")), "{err}");
        assert_size(&d.path(out), 24, 10);
    }
    assert_eq!(d.entries(), ["a.exr", "a.pfm", "a.png", "a.ppm", "b.PNG", "scene.toml"]);
}

#[test]
fn the_default_output_is_the_scene_stem_in_the_current_directory() {
    let d = TempDir::new("default-out");
    fs::create_dir(d.path("scenes")).unwrap();
    d.write("scenes/mirror.toml", SCENE);
    let o = prism(&d, &["render", "scenes/mirror.toml", "--quiet"]);
    assert_ok(&o);
    assert_eq!(stderr(&o), "", "--quiet prints nothing");
    assert_size(&d.path("mirror.png"), 32, 18);
}

#[test]
fn thread_counts_give_identical_images() {
    let d = TempDir::new("threads");
    d.write("scene.toml", SCENE);
    assert_ok(&prism(&d, &["render", "scene.toml", "-o", "1.pfm", "-t", "1", "-q"]));
    assert_ok(&prism(&d, &["render", "scene.toml", "-o", "2.pfm", "-t", "2", "-q"]));
    assert_eq!(fs::read(d.path("1.pfm")).unwrap(), fs::read(d.path("2.pfm")).unwrap());
}

#[test]
fn a_missing_scene_file_is_one_clear_error() {
    let d = TempDir::new("missing");
    let o = prism(&d, &["render", "nope.toml"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("nope.toml"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(d.entries().is_empty(), "{:?}", d.entries());
}

#[test]
fn a_bad_scene_names_the_file_and_line_and_writes_nothing() {
    let d = TempDir::new("bad");
    d.write("bad.toml", "[render]\nwidth = 32\nbogus = 1\n");
    let o = prism(&d, &["render", "bad.toml", "-o", "out.png"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("bad.toml:3"), "{err}");
    assert!(err.contains("bogus"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(d.entries(), ["bad.toml"]);
    // `check` reports it the same way.
    let o = prism(&d, &["check", "bad.toml"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("bad.toml:3"), "{}", stderr(&o));
}

#[test]
fn an_unknown_extension_fails_before_rendering() {
    let d = TempDir::new("ext");
    d.write("scene.toml", SCENE);
    let o = prism(&d, &["render", "scene.toml", "-o", "out.tiff"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("unknown image extension '.tiff'"), "{err}");
    assert!(!err.contains("rendered"), "{err}");
    assert_eq!(d.entries(), ["scene.toml"]);
}

/// A unit cube whose faces name a material that no library defines.
const CUBE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n\
                    usemtl Default\nf 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n";

#[test]
fn a_model_file_renders_alone_with_one_warning_and_strict_refuses_it() {
    let d = TempDir::new("model");
    d.write("cube.obj", CUBE);
    let o = prism(&d, &["render", "cube.obj", "--width", "32", "--height", "24", "--spp", "1"]);
    assert_ok(&o);
    let err = stderr(&o);
    let warning = "warning: cube.obj: 6 faces use undefined material `Default` (first at line 9): the file reads no \
                   material library (`mtllib`); the default material is used\n";
    assert_eq!(err.matches("warning:").count(), 1, "{err}");
    assert!(err.starts_with(warning), "{err}");
    assert_size(&d.path("cube.png"), 32, 24);
    for command in ["render", "check"] {
        let o = prism(&d, &[command, "cube.obj", "--strict", "--width", "8", "--height", "8"]);
        assert_eq!(o.status.code(), Some(1), "{command}");
        let err = stderr(&o);
        assert!(err.contains("cube.obj:9: 6 faces use undefined material `Default`"), "{err}");
        assert!(err.contains("`--strict` refuses what a mesh importer would repair"), "{err}");
        assert!(!err.contains("warning:") && !err.contains("rendered"), "{err}");
    }
    let o = prism(&d, &["check", "cube.obj"]);
    assert_ok(&o);
    assert!(stdout(&o).starts_with("cube.obj: ok\n"), "{}", stdout(&o));
    assert_eq!(d.entries(), ["cube.obj", "cube.png"]);
}

#[test]
fn a_missing_output_directory_fails_before_rendering() {
    let d = TempDir::new("outdir");
    d.write("scene.toml", SCENE);
    let o = prism(&d, &["render", "scene.toml", "-o", "no/such/dir/out.png"]);
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(err.contains("does not exist"), "{err}");
    assert!(!err.contains("rendered"), "{err}");
}

#[test]
fn check_prints_the_summary() {
    let d = TempDir::new("check");
    d.write("scene.toml", SCENE);
    let o = prism(&d, &["check", "scene.toml", "--stats"]);
    assert_ok(&o);
    let out = stdout(&o);
    assert!(out.starts_with("scene.toml: ok\n"), "{out}");
    // The loader's summary: counts and the image settings.
    assert!(out.contains("objects:  2 "), "{out}");
    assert!(out.contains("32x18, 2 spp"), "{out}");
    // What --stats adds.
    assert!(out.contains("shapes:   1 plane, 1 sphere\n"), "{out}");
    assert!(out.contains("lights:   1 point\n"), "{out}");
    assert!(out.contains("background [0.2, 0.3, 0.5]"), "{out}");
    assert!(out.contains("load:     "), "{out}");
}

#[test]
fn explain_shows_the_reflected_ray_of_a_mirror_pixel() {
    let d = TempDir::new("explain");
    d.write("scene.toml", SCENE);
    let o = prism(&d, &["explain", "scene.toml", "--pixel", "16,9"]);
    assert_ok(&o);
    let out = stdout(&o);
    assert!(out.contains("[1] primary ray"), "{out}");
    assert!(out.contains("hits \"ball\""), "{out}");
    assert!(out.contains("[2] reflected ray"), "{out}");
    assert!(out.contains("sRGB 8-bit"), "{out}");
    let o = prism(&d, &["explain", "scene.toml", "--pixel", "16,9", "--sample", "1"]);
    assert_ok(&o);
    assert!(stdout(&o).contains("sample 1 of 2"), "{}", stdout(&o));
}

#[test]
fn check_counts_area_lights() {
    let d = TempDir::new("check-area");
    d.write(
        "scene.toml",
        "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.lamp]\ntype = \"diffuse\"\nemission = 2\n\
         [[objects]]\ntype = \"sphere\"\nmaterial = \"lamp\"\n",
    );
    let o = prism(&d, &["check", "scene.toml"]);
    assert_ok(&o);
    assert!(stdout(&o).contains("0 lights, 1 area light"), "{}", stdout(&o));
}

#[test]
fn explain_says_what_its_tree_means_for_a_path_traced_scene() {
    let d = TempDir::new("explain-path");
    d.write("scene.toml", SCENE);
    let o = prism(&d, &["explain", "scene.toml", "--pixel", "16,9", "--integrator", "path"]);
    assert_ok(&o);
    let out = stdout(&o);
    assert!(out.contains("integrator path"), "{out}");
    assert!(out.contains("random walks"), "{out}");
    assert!(out.contains("renders as linear"), "{out}");
}

#[test]
fn explain_refuses_pixels_outside_the_image() {
    let d = TempDir::new("explain-bad");
    d.write("scene.toml", SCENE);
    let o = prism(&d, &["explain", "scene.toml", "--pixel", "32,0"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("outside the 32x18 image"), "{}", stderr(&o));
    // Malformed syntax is a usage error, as clap reports them.
    let o = prism(&d, &["explain", "scene.toml", "--pixel", "3;4"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("expected X,Y"), "{}", stderr(&o));
}

#[test]
fn help_lists_the_commands() {
    let d = TempDir::new("help");
    let o = prism(&d, &["--help"]);
    assert_ok(&o);
    let out = stdout(&o);
    for cmd in ["render", "check", "explain", "showcase", "Examples:"] {
        assert!(out.contains(cmd), "{cmd}: {out}");
    }
    let o = prism(&d, &["render", "--help"]);
    assert_ok(&o);
    assert!(stdout(&o).contains("--spp <N>"), "{}", stdout(&o));
    assert_eq!(prism(&d, &["render"]).status.code(), Some(2));
    assert_eq!(prism(&d, &["frobnicate"]).status.code(), Some(2));
}

#[test]
fn each_tone_map_writes_an_image_and_only_8_bit_outputs_change() {
    let d = TempDir::new("tonemap");
    d.write("scene.toml", SCENE);
    let render = |out: &str, extra: &[&str]| {
        let mut args = vec!["render", "scene.toml", "-o", out, "-q"];
        args.extend_from_slice(extra);
        assert_ok(&prism(&d, &args));
        read_image(&d.path(out)).unwrap()
    };
    let plain = render("plain.png", &[]);
    let clamp = render("clamp.png", &["--tonemap", "clamp", "--exposure", "0"]);
    assert_eq!(clamp, plain, "clamp at 0 stops is the default");
    let sum = |img: &prism::Image| img.pixels.iter().map(|c| c.x + c.y + c.z).sum::<f32>();
    let mut seen = vec![];
    for map in ["clamp", "reinhard", "filmic"] {
        let img = render(&format!("{map}.ppm"), &["--tonemap", map]);
        assert_eq!((img.width, img.height), (32, 18), "{map}");
        let brighter = render(&format!("{map}-up.png"), &["--tonemap", map, "--exposure", "1"]);
        let darker = render(&format!("{map}-down.png"), &["--tonemap", map, "--exposure=-1"]);
        assert!(sum(&brighter) > sum(&img) && sum(&img) > sum(&darker), "{map}: exposure orders brightness");
        seen.push(sum(&img));
    }
    // Reinhard compresses everything below 1, so its image is the darkest.
    assert!(seen[1] < seen[0] && seen[1] < seen[2], "{seen:?}");
    // Float outputs keep the rendered values.
    let lin = render("lin.exr", &[]);
    assert_eq!(render("lin-mapped.exr", &["--tonemap", "reinhard", "--exposure", "3"]), lin);
    let o = prism(&d, &["render", "scene.toml", "--tonemap", "aces"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("reinhard"), "{}", stderr(&o));
    let help = stdout(&prism(&d, &["render", "--help"]));
    assert!(help.contains("--tonemap <MAP>") && help.contains("--exposure <STOPS>"), "{help}");
    assert!(help.contains("EXR and PFM stay linear"), "{help}");
}

#[test]
fn the_showcase_renders_small() {
    let d = TempDir::new("showcase");
    let o = prism(&d, &["showcase", "--width", "64", "--height", "36", "--spp", "1"]);
    assert_ok(&o);
    assert_size(&d.path("prism.png"), 64, 36);
}

#[test]
fn no_arguments_render_the_showcase_to_prism_png() {
    let d = TempDir::new("noargs");
    let o = prism(&d, &[]);
    assert_ok(&o);
    assert!(stderr(&o).contains("wrote prism.png"), "{}", stderr(&o));
    assert_size(&d.path("prism.png"), 640, 360);
    assert_eq!(d.entries(), ["prism.png"]);
}

/// A scene whose mesh file and texture do not exist: an error about them
/// would mean they were loaded before the settings were checked.
const UNLOADED: &str = r#"
[camera]
eye = [0, 0, 5]
look_at = [0, 0, 0]

[textures.t]
type = "image"
file = "missing.png"

[materials.m]
texture = "t"

[[objects]]
type = "mesh"
file = "missing.ply"
material = "m"
"#;

/// Runs `prism render` and checks it fails with exit code 1, quickly, naming
/// `wanted`, without touching the mesh or texture and without writing a file.
fn refused_quickly(d: &TempDir, args: &[&str], wanted: &[&str]) {
    let start = std::time::Instant::now();
    let o = prism(d, args);
    let took = start.elapsed();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
    for w in wanted {
        assert!(err.contains(w), "{args:?}: no {w:?} in {err}");
    }
    assert!(!err.contains("missing."), "{args:?}: loaded files before checking the settings: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(took < std::time::Duration::from_secs(5), "{args:?} took {took:?}");
    assert!(!d.path("out.png").exists());
}

#[test]
fn absurd_settings_in_the_file_are_refused_at_their_line_before_loading_anything() {
    let d = TempDir::new("absurd-file");
    // With sane settings the loader does reach the missing files.
    d.write("sane.toml", UNLOADED);
    let o = prism(&d, &["render", "sane.toml", "-o", "out.png"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).contains("missing."), "{}", stderr(&o));
    let cases = [
        (
            "size.toml",
            "width = 100000\nheight = 100000",
            "size.toml:3:9",
            "`width` in [render] must be between 1 and 32768",
        ),
        ("spp.toml", "spp = 1000000000000", "spp.toml:3:7", "`spp` in [render] must be between 1 and 1048576"),
        (
            "depth.toml",
            "max_depth = 1000000000",
            "depth.toml:3:13",
            "`max_depth` in [render] must be between 1 and 1024",
        ),
    ];
    for (name, settings, at, message) in cases {
        d.write(name, &format!("\n[render]\n{settings}\n{UNLOADED}"));
        refused_quickly(&d, &["render", name, "-o", "out.png"], &[at, message]);
    }
}

#[test]
fn absurd_settings_on_the_command_line_are_refused_by_flag_before_loading_anything() {
    let d = TempDir::new("absurd-flags");
    d.write("s.toml", UNLOADED);
    let cases = [
        ("--width", "100000", "`width` must be between 1 and 32768, found 100000 (from `--width`)"),
        ("--height", "100000", "`height` must be between 1 and 32768, found 100000 (from `--height`)"),
        ("--spp", "2000000", "`spp` must be between 1 and 1048576, found 2000000 (from `--spp`)"),
        ("--max-depth", "1000000000", "`max_depth` must be between 1 and 1024, found 1000000000 (from `--max-depth`)"),
    ];
    for (flag, value, message) in cases {
        refused_quickly(&d, &["render", "s.toml", "-o", "out.png", flag, value], &[message]);
    }
    // Past u32 the flag itself does not parse: a usage error, exit code 2.
    let o = prism(&d, &["render", "s.toml", "-o", "out.png", "--spp", "1000000000000"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--spp"), "{}", stderr(&o));
}
