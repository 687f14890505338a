//! `prism compare`, run as a user would, on small images written here.

use prism::Image;
use prism::math::Color;
use prism_io::compare::compare;
use prism_io::{read_image, write_image};
use std::process::{Command, Output};

mod common;
use common::TempDir;

fn prism(dir: &TempDir, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_prism")).args(args).current_dir(&dir.0).output().expect("the prism binary runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

fn solid(w: u32, h: u32, c: Color) -> Image {
    Image { width: w, height: h, pixels: vec![c; (w * h) as usize] }
}

/// A smooth colourful 24×16 pattern.
fn pattern() -> Image {
    let (w, h) = (24, 16);
    let pixels = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| Color::new(x as f32 / w as f32, y as f32 / h as f32, 0.3 + 0.2 * ((x + y) % 3) as f32))
        .collect();
    Image { width: w, height: h, pixels }
}

/// The number after `"key": ` in a JSON object.
fn json_number(json: &str, key: &str) -> f64 {
    let pat = format!("\"{key}\": ");
    let start = json.find(&pat).unwrap_or_else(|| panic!("no {key} in {json}")) + pat.len();
    let rest = &json[start..];
    let end = rest.find([',', '}']).unwrap();
    rest[..end].trim().parse().unwrap_or_else(|e| panic!("{key}: {e} in {json}"))
}

/// The three numbers of `"key": [r, g, b]`.
fn json_triple(json: &str, key: &str) -> [f64; 3] {
    let pat = format!("\"{key}\": [");
    let start = json.find(&pat).unwrap_or_else(|| panic!("no {key} in {json}")) + pat.len();
    let rest = &json[start..];
    let v: Vec<f64> = rest[..rest.find(']').unwrap()].split(',').map(|s| s.trim().parse().unwrap()).collect();
    [v[0], v[1], v[2]]
}

fn compare_json(d: &TempDir, a: &str, b: &str) -> String {
    let o = prism(d, &["compare", a, b, "--json"]);
    assert!(o.status.success(), "{}{}", text(&o.stdout), text(&o.stderr));
    let out = text(&o.stdout);
    assert_eq!(out.lines().count(), 1, "one JSON line: {out}");
    assert!(out.starts_with('{') && out.trim_end().ends_with('}'), "{out}");
    out
}

#[test]
fn identical_images_have_every_error_zero() {
    let d = TempDir::new("cmp-same");
    write_image(&d.path("a.exr"), &pattern()).unwrap();
    write_image(&d.path("b.pfm"), &pattern()).unwrap();
    let json = compare_json(&d, "a.exr", "b.pfm");
    for key in ["rmse", "relmse", "relmse_pbrt", "mae", "flip"] {
        assert_eq!(json_number(&json, key), 0.0, "{key}: {json}");
    }
    assert_eq!(json_number(&json, "width"), 24.0);
    assert_eq!(json_triple(&json, "mean_reference"), json_triple(&json, "mean_test"));
    // The text form says the same.
    let o = prism(&d, &["compare", "a.exr", "b.pfm"]);
    assert!(o.status.success());
    let out = text(&o.stdout);
    for line in ["rmse:        0.000000", "mae:         0.000000", "flip:        0.000000", "24x16"] {
        assert!(out.contains(line), "{line}: {out}");
    }
}

#[test]
fn a_constant_offset_gives_exact_rmse_and_mae() {
    let d = TempDir::new("cmp-offset");
    // Values exact in binary: the offset is 1/8 in every channel.
    let a = solid(8, 4, Color::new(0.25, 0.5, 1.0));
    let b = solid(8, 4, Color::new(0.375, 0.625, 1.125));
    write_image(&d.path("a.pfm"), &a).unwrap();
    write_image(&d.path("b.pfm"), &b).unwrap();
    let json = compare_json(&d, "a.pfm", "b.pfm");
    assert_eq!(json_number(&json, "rmse"), 0.125);
    assert_eq!(json_number(&json, "mae"), 0.125);
    let rel = [0.25f64, 0.5, 1.0].iter().map(|a| 0.125f64.powi(2) / (a * a + 0.01)).sum::<f64>() / 3.0;
    assert!((json_number(&json, "relmse") - rel).abs() < 1e-12, "{json}");
    let pbrt = [0.25f64, 0.5, 1.0].iter().map(|a| 0.125f64.powi(2) / (a + 0.01).powi(2)).sum::<f64>() / 3.0;
    assert!((json_number(&json, "relmse_pbrt") - pbrt).abs() < 1e-12, "{json}");
    assert_eq!(json_triple(&json, "mean_reference"), [0.25, 0.5, 1.0]);
    assert_eq!(json_triple(&json, "mean_test"), [0.375, 0.625, 1.125]);
    // The text form gives the per-channel ratio of the means.
    let out = text(&prism(&d, &["compare", "a.pfm", "b.pfm"]).stdout);
    assert!(out.contains("+50.000% +25.000% +12.500%"), "{out}");
}

#[test]
fn flip_of_black_and_white_is_near_its_maximum() {
    let (m, map) = compare(&solid(8, 8, Color::ZERO), &solid(8, 8, Color::ONE));
    // The reference implementation gives 0.96739 for flat black against white.
    assert!(m.flip > 0.95 && m.flip <= 1.0, "{}", m.flip);
    assert!(map.iter().all(|v| (v - map[0]).abs() < 1e-6));
    // FLIP is symmetric for flat images and never above 1.
    let (back, _) = compare(&solid(8, 8, Color::ONE), &solid(8, 8, Color::ZERO));
    assert!((back.flip - m.flip).abs() < 1e-6);
}

#[test]
fn flip_grows_with_the_perturbation() {
    let reference = pattern();
    let mut prev = 0.0;
    for step in 1..=6 {
        // A brightening square in the middle, stronger each step.
        let mut test = reference.clone();
        for y in 5..11 {
            for x in 8..16 {
                let i = (y * test.width + x) as usize;
                test.pixels[i] = (test.pixels[i] + Color::splat(0.08 * step as f32)).min(Color::ONE);
            }
        }
        let (m, _) = compare(&reference, &test);
        assert!(m.flip > prev, "step {step}: {} after {prev}", m.flip);
        assert!(m.flip < 1.0);
        prev = m.flip;
    }
}

#[test]
fn hdr_flip_sees_errors_above_one_that_ldr_flip_clamps_away() {
    let d = TempDir::new("cmp-hdr");
    // Both images saturate a clamping display; only their brightness differs.
    let a = pattern();
    let bright =
        |img: &Image, k: f32| Image { pixels: img.pixels.iter().map(|&c| c * k + Color::ONE).collect(), ..img.clone() };
    write_image(&d.path("a.exr"), &bright(&a, 4.0)).unwrap();
    write_image(&d.path("b.exr"), &bright(&a, 8.0)).unwrap();
    let o = prism(&d, &["compare", "a.exr", "b.exr", "--json", "--hdr", "--diff", "hdr.png"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let json = text(&o.stdout);
    assert_eq!(json_number(&json, "flip"), 0.0, "{json}");
    let hdr = json_number(&json, "hdr_flip");
    assert!(hdr > 0.05 && hdr <= 1.0, "{json}");
    assert!(json.contains("\"hdr_exposures\": {\"start\": "), "{json}");
    let diff = read_image(&d.path("hdr.png")).unwrap();
    assert!(diff.pixels.iter().any(|c| c.x > 0.05), "the diff shows the HDR map");
    // Identical HDR images: 0; without --hdr the key is null.
    let json = compare_json(&d, "a.exr", "a.exr");
    assert!(json.contains("\"hdr_flip\": null"), "{json}");
    let o = prism(&d, &["compare", "a.exr", "a.exr", "--hdr"]);
    let out = text(&o.stdout);
    assert!(out.contains("hdr_flip:    0.000000"), "{out}");
}

#[test]
fn different_sizes_are_refused_naming_both_files() {
    let d = TempDir::new("cmp-size");
    write_image(&d.path("a.png"), &solid(8, 4, Color::ONE)).unwrap();
    write_image(&d.path("b.png"), &solid(4, 8, Color::ONE)).unwrap();
    let o = prism(&d, &["compare", "a.png", "b.png", "--diff", "d.png"]);
    assert_eq!(o.status.code(), Some(1));
    let err = text(&o.stderr);
    assert!(
        err.contains("different sizes") && err.contains("'a.png' is 8x4") && err.contains("'b.png' is 4x8"),
        "{err}"
    );
    assert!(o.stdout.is_empty());
    assert_eq!(d.entries(), ["a.png", "b.png"], "no diff image");
    // A missing file is one clear error too.
    let o = prism(&d, &["compare", "a.png", "nope.exr"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(text(&o.stderr).contains("nope.exr"), "{}", text(&o.stderr));
}

#[test]
fn diff_writes_the_flip_map_in_magma() {
    let d = TempDir::new("cmp-diff");
    let a = pattern();
    let mut b = a.clone();
    b.pixels[5 * 24 + 5] = Color::ONE;
    write_image(&d.path("a.png"), &a).unwrap();
    write_image(&d.path("b.png"), &b).unwrap();
    let o = prism(&d, &["compare", "a.png", "b.png", "--diff", "flip.png"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("wrote flip.png"));
    let diff = read_image(&d.path("flip.png")).unwrap();
    assert_eq!((diff.width, diff.height), (24, 16));
    // Far from the change the error is near zero (magma's black), at it bright.
    let lum = |c: Color| 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
    assert!(lum(diff.get(5, 5)) > 10.0 * lum(diff.get(22, 14)), "{:?} vs {:?}", diff.get(5, 5), diff.get(22, 14));
    let bytes = diff.to_srgb8();
    let far = &bytes[(14 * 24 + 22) * 3..(14 * 24 + 22) * 3 + 3];
    assert!(far.iter().all(|&v| v < 40), "{far:?}");
}

#[test]
fn help_explains_every_metric() {
    let d = TempDir::new("cmp-help");
    let o = prism(&d, &["compare", "--help"]);
    assert!(o.status.success());
    let out = text(&o.stdout);
    for s in [
        "<A>",
        "<B>",
        "--diff <OUT>",
        "--json",
        "rmse",
        "relmse",
        "(a-b)^2 / (a^2 + 0.01)",
        "(a-b)^2 / (a + 0.01)^2",
        "mae",
        "FLIP",
        "magma",
    ] {
        assert!(out.contains(s), "{s}: {out}");
    }
    let top = text(&prism(&d, &["--help"]).stdout);
    assert!(top.contains("compare") && top.contains("prism compare ref.exr test.exr"), "{top}");
    assert_eq!(prism(&d, &["compare", "a.png"]).status.code(), Some(2));
}
