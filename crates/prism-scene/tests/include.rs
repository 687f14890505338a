//! `include`: scene files made of several files. Errors in an included file
//! name that file, its line and column, and the chain of includes; paths are
//! relative to the file that writes them.

use prism_scene::{ErrorKind, Overrides, load_file};
use std::path::{Path, PathBuf};

/// A fresh folder with `files` (name, text) written into it.
fn folder(tag: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("prism-include-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    for (name, text) in files {
        let p = dir.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    dir
}

fn load(dir: &Path) -> Result<prism_scene::Loaded, prism_scene::Error> {
    load_file(&dir.join("main.toml"), &Overrides::default())
}

const CAMERA: &str = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n";

/// A 2×2 PNG, for a texture named from an included file.
fn png(path: &Path) {
    let bytes = [255u8, 0, 0, 0, 255, 0, 0, 0, 255, 255, 255, 255];
    let img = image::RgbImage::from_raw(2, 2, bytes.to_vec()).unwrap();
    img.save(path).unwrap();
}

#[test]
fn included_files_add_their_materials_objects_and_lights() {
    let dir = folder(
        "ok",
        &[
            (
                "main.toml",
                &format!(
                    "include = [\"looks/materials.toml\", \"lights.toml\"]\n{CAMERA}[[objects]]\ntype = \"sphere\"\nmaterial = \"wood\"\n"
                ),
            ),
            (
                "looks/materials.toml",
                "[textures.grain]\ntype = \"image\"\nfile = \"grain.png\"\n[materials.wood]\ntexture = \"grain\"\n\
                 [[objects]]\ntype = \"plane\"\nmaterial = \"wood\"\n",
            ),
            ("lights.toml", "[[lights]]\ntype = \"point\"\nposition = [0, 3, 0]\n"),
        ],
    );
    png(&dir.join("looks/grain.png"));
    let l = load(&dir).unwrap_or_else(|e| panic!("{e}"));
    // The included file's object first, then the including file's.
    let names: Vec<&str> = l.scene.objects().iter().map(|o| o.name.as_str()).collect();
    assert_eq!(names[0], format!("plane 0 in {}", dir.join("looks/materials.toml").display()));
    assert_eq!(names[1], "sphere 1");
    assert_eq!((l.scene.lights().len(), l.scene.materials().len()), (1, 1));
    // Every file is part of the scene's identity, relative to the scene.
    let files: Vec<String> = l.files.iter().map(|f| f.path.display().to_string()).collect();
    assert_eq!(files, ["main.toml", "looks/materials.toml", "lights.toml", "looks/grain.png"]);
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn an_error_in_an_included_file_names_it_and_the_include_chain() {
    let dir = folder(
        "chain",
        &[
            ("main.toml", &format!("include = \"a/first.toml\"\n{CAMERA}")),
            ("a/first.toml", "# first\ninclude = [\"../b/second.toml\"]\n"),
            ("b/second.toml", "[materials.red]\ncolor = [1, 0, 0]\ncolr = 1\n"),
        ],
    );
    let e = load(&dir).unwrap_err();
    let text = e.to_string();
    let second = dir.join("a/../b/second.toml");
    assert!(e.file().ends_with("second.toml"), "{text}");
    assert_eq!((e.line(), e.column()), (Some(3), Some(1)), "{text}");
    assert!(text.contains(&format!("--> {}:3:1", second.display())), "{text}");
    assert!(text.contains("unknown key `colr` in material `red`"), "{text}");
    let chain: Vec<(String, usize, usize)> = e.included_from().to_vec();
    assert_eq!(chain.len(), 2, "{text}");
    assert!(chain[0].0.ends_with("first.toml") && (chain[0].1, chain[0].2) == (2, 12), "{chain:?}");
    assert!(chain[1].0.ends_with("main.toml") && (chain[1].1, chain[1].2) == (1, 11), "{chain:?}");
    assert!(text.contains("= note: included from ") && text.contains("first.toml:2:12"), "{text}");
    assert!(text.contains("main.toml:1:11"), "{text}");
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn cycles_duplicates_and_missing_files_are_refused() {
    let dir = folder(
        "bad",
        &[
            ("main.toml", &format!("include = \"a.toml\"\n{CAMERA}")),
            ("a.toml", "include = \"b.toml\"\n"),
            ("b.toml", "include = \"a.toml\"\n"),
        ],
    );
    let e = load(&dir).unwrap_err();
    assert!(
        matches!(e.kind(), ErrorKind::Conflict(m) if m.contains("`a.toml` includes itself (through 2 includes)")),
        "{e}"
    );
    assert!(e.file().ends_with("b.toml") && e.line() == Some(1), "{e}");

    // The scene file itself, included again.
    std::fs::write(dir.join("b.toml"), "include = \"main.toml\"\n").unwrap();
    std::fs::write(dir.join("main.toml"), format!("include = \"b.toml\"\n{CAMERA}")).unwrap();
    let e = load(&dir).unwrap_err();
    assert!(e.to_string().contains("`main.toml` includes itself (through 2 includes)"), "{e}");

    std::fs::write(dir.join("b.toml"), "[materials.red]\n").unwrap();
    std::fs::write(dir.join("main.toml"), format!("include = \"b.toml\"\n{CAMERA}[materials.red]\n")).unwrap();
    let e = load(&dir).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("material `red` is defined twice"), "{text}");
    assert!(e.file().ends_with("main.toml") && e.line() == Some(5), "{text}");
    assert!(text.contains("the first is at ") && text.contains("b.toml:1:1"), "{text}");

    std::fs::write(dir.join("b.toml"), CAMERA).unwrap();
    std::fs::write(dir.join("main.toml"), format!("include = \"b.toml\"\n{CAMERA}")).unwrap();
    let e = load(&dir).unwrap_err();
    assert!(e.to_string().contains("`[camera]` is given twice"), "{e}");

    std::fs::write(dir.join("main.toml"), format!("include = [\"b.toml\", \"nope.toml\"]\n{CAMERA}")).unwrap();
    let e = load(&dir).unwrap_err();
    assert!(matches!(e.kind(), ErrorKind::ReadFile { .. }), "{e}");
    assert_eq!((e.line(), e.column()), (Some(1), Some(22)), "{e}");
    assert!(e.to_string().contains("nope.toml"), "{e}");

    std::fs::write(dir.join("main.toml"), format!("include = 3\n{CAMERA}")).unwrap();
    let e = load(&dir).unwrap_err();
    assert!(e.to_string().contains("expected a file name or an array of file names"), "{e}");
    std::fs::remove_dir_all(dir).unwrap();
}
