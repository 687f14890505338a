//! Image texture sampling from the TOML keys (`wrap`, `filter`, `uv_set`,
//! `offset`, `rotation`) and Mitsuba's bitmap `filter_type` / `wrap_mode`
//! to the render: the keys reach the sampler and `prism convert` keeps
//! them, bad values are refused at their line, and a mipmapped checker far
//! away renders its mean grey at 1 spp where the bilinear one aliases,
//! while a near one keeps its texels.

use prism::{Image, TexelFilter, Texture, Threads, Vec2, Wrap};
use prism_scene::{Overrides, load_str};
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-texture-sampling-{}", std::process::id())).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A `n × n` checker of one-texel cells, black and white, in `dir`.
fn checker_png(dir: &Path, n: u32) {
    let img = image::GrayImage::from_fn(n, n, |x, y| image::Luma([if (x + y) % 2 == 0 { 255 } else { 0 }]));
    img.save(dir.join("checker.png")).unwrap();
}

/// A scene of the 2 × 2 quad at z = 0 textured with `checker.png` under
/// `keys`, with the ambient-only Phong material the ray caster shows as
/// its colour, seen head on from distance 3 through a view `view` units tall.
fn scene(keys: &str, view: f64) -> String {
    let fov = 2.0 * (view / 2.0 / 3.0).atan().to_degrees();
    format!(
        "[render]\nwidth = 16\nheight = 16\nspp = 1\nintegrator = \"raycast\"\nambient = 1\n\
         [camera]\neye = [0, 0, 3]\nlook_at = [0, 0, 0]\nfov = {fov}\n\n\
         [textures.checker]\ntype = \"image\"\nfile = \"checker.png\"\n{keys}\n\n\
         [materials.flat]\ntexture = \"checker\"\nka = 1\nkd = 0\n\n\
         [[objects]]\ntype = \"quad\"\nmaterial = \"flat\"\norigin = [-1, -1, 0]\nedge_u = [2, 0, 0]\nedge_v = [0, 2, 0]\n"
    )
}

fn render(dir: &Path, src: &str, threads: usize) -> Image {
    let l = load_str(src, "t.toml", dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    prism::render(&l.scene, &l.settings, &Threads::new(threads).unwrap()).expect("render").0
}

/// Mean and standard deviation of the red channel.
fn stats(img: &Image) -> (f64, f64) {
    let v: Vec<f64> = (0..img.height)
        .flat_map(|y| (0..img.width).map(move |x| (x, y)))
        .map(|(x, y)| f64::from(img.get(x, y).x))
        .collect();
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    (mean, (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt())
}

/// 64 one-texel cells across 16 pixels is 4 texels a pixel (level 2): the
/// trilinear lookup gives every pixel the checker's mean (the levels past
/// the base are exactly ½) at one sample a pixel; the bilinear one reads
/// the base image wherever the sample falls and aliases. Seen from near
/// (8 texels across the 16 pixels), the trilinear texture keeps its
/// texels. The same bits on 1 and 3 threads.
#[test]
fn a_far_mipmapped_checker_is_its_mean_and_a_near_one_keeps_detail() {
    let dir = tmp("far");
    checker_png(&dir, 64);
    let far = render(&dir, &scene("filter = \"trilinear\"", 2.0), 2);
    let (mean, sd) = stats(&far);
    assert!((mean - 0.5).abs() < 1e-3 && sd < 1e-3, "trilinear far: mean {mean}, sd {sd}");
    let aliased = render(&dir, &scene("", 2.0), 2);
    let (_, sd) = stats(&aliased);
    assert!(sd > 0.15, "bilinear far aliases: sd {sd}");
    // Near, a texel spans two pixels: the lookup magnifies the base image,
    // exactly as without mipmapping.
    let near = render(&dir, &scene("filter = \"trilinear\"", 0.25), 2);
    let (mean, sd) = stats(&near);
    assert!(sd > 0.1 && (mean - 0.5).abs() < 0.1, "trilinear near: mean {mean}, sd {sd}");
    assert_eq!(near, render(&dir, &scene("", 0.25), 2));
    assert_eq!(render(&dir, &scene("filter = \"trilinear\"", 2.0), 1), far);
    assert_eq!(render(&dir, &scene("filter = \"trilinear\"", 2.0), 3), far);
}

fn sampler_of(dir: &Path, keys: &str) -> prism::ImageSampler {
    let l = load_str(&scene(keys, 2.0), "t.toml", dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}"));
    let t = l.scene.textures().iter().find(|t| matches!(t, Texture::Image { .. })).expect("an image texture");
    let Texture::Image { sampler, mips, .. } = t else { unreachable!() };
    assert_eq!(mips.is_empty(), sampler.mip.is_none(), "the pyramid is built exactly when it is used");
    *sampler
}

#[test]
fn the_toml_keys_reach_the_sampler() {
    let dir = tmp("keys");
    checker_png(&dir, 4);
    let s = sampler_of(&dir, "");
    assert_eq!(s, prism::ImageSampler::default());
    let s = sampler_of(&dir, "wrap = \"mirror\"\nfilter = \"nearest\"\nuv_set = 1");
    assert_eq!(
        (s.wrap, s.mag, s.min, s.mip, s.uv_set),
        ([Wrap::Mirror; 2], TexelFilter::Nearest, TexelFilter::Nearest, None, 1)
    );
    let s = sampler_of(&dir, "wrap = [\"clamp\", \"repeat\"]\nfilter = \"trilinear\"");
    assert_eq!((s.wrap, s.mip), ([Wrap::Clamp, Wrap::Repeat], Some(TexelFilter::Linear)));
    // A quarter turn, then the offset: (1, 0) goes to (0, 1) + (0.5, 0).
    let s = sampler_of(&dir, "rotation = 90\noffset = [0.5, 0]");
    assert!((s.transform.transform_point2(Vec2::X) - Vec2::new(0.5, 1.0)).length() < 1e-6);
}

#[test]
fn bad_sampler_keys_are_refused_at_their_line() {
    let dir = tmp("bad");
    checker_png(&dir, 4);
    for (keys, says) in [
        ("wrap = \"mirrored\"", "unknown wrap mode `mirrored`"),
        ("wrap = [\"clamp\"]", "wrap"),
        ("filter = \"ewa\"", "unknown image filter `ewa`"),
        ("uv_set = 2", "uv_set"),
        ("rotation = nan", "rotation"),
    ] {
        let src = scene(keys, 2.0);
        let line = 1 + src.lines().position(|l| l == keys).unwrap();
        let e = load_str(&src, "t.toml", &dir, &Overrides::default()).err().unwrap_or_else(|| panic!("{keys} loads"));
        let text = e.to_string();
        assert!(text.contains(says), "{keys}: {text}");
        assert!(text.contains(&format!("t.toml:{line}:")), "{keys}: the line of the key ({line}), got {text}");
    }
}

/// `prism convert` writes the keys back, and the file it writes builds the same sampler.
#[test]
fn convert_keeps_the_sampler() {
    let dir = tmp("convert");
    checker_png(&dir, 4);
    let keys =
        "wrap = [\"mirror\", \"clamp\"]\nfilter = \"trilinear\"\nuv_set = 1\noffset = [0.25, -0.5]\nrotation = 30";
    let src = scene(keys, 2.0);
    let l = load_str(&src, "t.toml", &dir, &Overrides::default()).unwrap();
    std::fs::write(dir.join("t.toml"), &src).unwrap();
    let written = prism_scene::convert_file(&dir.join("t.toml"), &Overrides::default(), &dir.join("out.toml"))
        .unwrap_or_else(|e| panic!("{e}"))
        .toml;
    for k in ["wrap = [\"mirror\", \"clamp\"]", "filter = \"trilinear\"", "uv_set = 1", "rotation = 30"] {
        assert!(written.contains(k), "{k} in\n{written}");
    }
    let again = load_str(&written, "t.toml", &dir, &Overrides::default()).unwrap_or_else(|e| panic!("{e}\n{written}"));
    assert_eq!(again.scene.textures(), l.scene.textures());
}

#[test]
fn mitsuba_bitmap_filter_and_wrap_modes_are_mapped() {
    let dir = tmp("mitsuba");
    checker_png(&dir, 4);
    let xml = |props: &str| {
        format!(
            "<scene version=\"3.0.0\">\n<sensor type=\"perspective\"><transform name=\"to_world\">\
             <lookat origin=\"0,0,3\" target=\"0,0,0\" up=\"0,1,0\"/></transform></sensor>\n<bsdf type=\"diffuse\" id=\"d\">\n<texture type=\"bitmap\" name=\"reflectance\">\n\
             <string name=\"filename\" value=\"checker.png\"/>\n{props}\n</texture>\n</bsdf>\n\
             <shape type=\"rectangle\"><ref id=\"d\"/></shape>\n</scene>\n"
        )
    };
    let load = |props: &str| {
        std::fs::write(dir.join("s.xml"), xml(props)).unwrap();
        prism_scene::load_file(&dir.join("s.xml"), &Overrides::default())
    };
    let l = load("<string name=\"filter_type\" value=\"nearest\"/>\n<string name=\"wrap_mode\" value=\"mirror\"/>")
        .unwrap_or_else(|e| panic!("{e}"));
    let Some(Texture::Image { sampler, .. }) = l.scene.textures().iter().find(|t| matches!(t, Texture::Image { .. }))
    else {
        panic!("no image texture")
    };
    assert_eq!(
        (sampler.wrap, sampler.mag, sampler.min),
        ([Wrap::Mirror; 2], TexelFilter::Nearest, TexelFilter::Nearest)
    );
    let Err(e) = load("<string name=\"wrap_mode\" value=\"black\"/>") else { panic!("black is refused") };
    assert!(e.to_string().contains("unknown bitmap wrap_mode `black`"), "{e}");
}
