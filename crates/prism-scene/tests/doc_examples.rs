//! Every TOML example in docs/scene-format.md loads, so the reference stays true.

use prism_scene::{Overrides, load_str};
use std::path::Path;

/// The quoted names after `key = "` on the block's lines.
fn references<'a>(block: &'a str, key: &str) -> Vec<&'a str> {
    let prefix = format!("{key} = \"");
    block
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix(prefix.as_str()))
        .filter_map(|rest| rest.split('"').next())
        .collect()
}

/// The block plus whatever it uses but does not define: a camera, and
/// plain materials and textures for the names it references.
fn complete(block: &str) -> String {
    let mut src = String::new();
    let camera = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n\n";
    // `include` comes before any table, so a camera goes after it.
    let includes = block.trim_start().starts_with("include");
    if !block.contains("[camera]") && !includes {
        src.push_str(camera);
    }
    src.push_str(block);
    if includes {
        src.push('\n');
        src.push_str(camera);
    }
    for m in references(block, "material") {
        if !block.contains(&format!("[materials.{m}]")) && !src.contains(&format!("[materials.{m}]\n")) {
            src.push_str(&format!("\n[materials.{m}]\n"));
        }
    }
    for t in references(block, "texture") {
        if !block.contains(&format!("[textures.{t}]")) {
            src.push_str(&format!("\n[textures.{t}]\ntype = \"constant\"\ncolor = 0.5\n"));
        }
    }
    src
}

#[test]
fn every_toml_example_in_the_reference_loads() {
    let doc_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scene-format.md");
    let Ok(doc) = std::fs::read_to_string(&doc_path) else {
        return; // the reference lives in the workspace, not in a packaged crate
    };
    let dir = std::env::temp_dir().join(format!("prism-scene-doc-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("textures")).unwrap();
    image::RgbImage::from_pixel(2, 2, image::Rgb([200, 150, 100])).save(dir.join("textures/wood.png")).unwrap();
    image::RgbaImage::from_pixel(2, 2, image::Rgba([60, 150, 40, 128])).save(dir.join("textures/leaf.png")).unwrap();
    // The mesh files the examples name, committed beside the reference.
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    for entry in std::fs::read_dir(doc_path.with_file_name("meshes")).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), dir.join("meshes").join(entry.file_name())).unwrap();
    }

    let blocks: Vec<&str> =
        doc.split("```toml\n").skip(1).map(|rest| rest.split("```").next().expect("closed block")).collect();
    assert!(blocks.len() >= 20, "found only {} examples", blocks.len());
    for block in blocks {
        // The files an `include` example names, empty (each is a valid scene file).
        for name in block.split('"').skip(1).step_by(2).filter(|n| n.ends_with(".toml")) {
            let p = dir.join(name);
            std::fs::create_dir_all(p.parent().unwrap()).unwrap();
            std::fs::write(p, "").unwrap();
        }
        let src = complete(block);
        if let Err(e) = load_str(&src, "example.toml", &dir, &Overrides::default()) {
            panic!("a documented example does not load:\n{src}\n{e}");
        }
    }
    std::fs::remove_dir_all(dir).unwrap();
}
