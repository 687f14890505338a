//! Damaged scene files never panic, and every error points inside the file.

use prism_scene::{Overrides, load_str};
use std::path::Path;

const SCENE: &str = r#"[render]
width = 8
height = 6
spp = 1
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
fresnel = true

[[objects]]
type = "quad"
origin = [-10, 0, -10]
edge_u = [0, 0, 20]
edge_v = [20, 0, 0]
material = "ground"

[[objects]]
type = "polygon"
vertices = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]
material = "glass"
transform = [{ translate = [1, 0, 0] }, { rotate = [0, 1, 0], degrees = 30 }, { scale = 2 }]

[[objects]]
type = "mesh"
positions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
indices = [[0, 1, 2]]
material = "glass"

[[lights]]
type = "spot"
position = [0, 4, 0]
look_at = [0, 0, 0]
"#;

/// Loads `src`; on error, checks the position lies inside it and renders.
fn try_load(src: &str) {
    if let Err(e) = load_str(src, "s.toml", Path::new(""), &Overrides::default()) {
        let lines = src.split('\n').count();
        if let Some(line) = e.line() {
            assert!(line >= 1 && line <= lines, "line {line} of {lines}: {e}");
            assert!(e.column().is_some_and(|c| c >= 1), "{e}");
        }
        assert!(e.to_string().starts_with("error: "));
    }
}

#[test]
fn the_scene_itself_loads() {
    load_str(SCENE, "s.toml", Path::new(""), &Overrides::default()).unwrap();
}

#[test]
fn every_truncation_is_handled() {
    for (i, _) in SCENE.char_indices() {
        try_load(&SCENE[..i]);
    }
}

#[test]
fn every_missing_line_is_handled() {
    let lines: Vec<&str> = SCENE.lines().collect();
    for skip in 0..lines.len() {
        let src: Vec<&str> = lines.iter().enumerate().filter(|&(i, _)| i != skip).map(|(_, l)| *l).collect();
        try_load(&src.join("\n"));
    }
}

#[test]
fn every_value_replaced_by_odd_ones_is_handled() {
    let odd = ["0", "-1", "\"x\"", "[]", "[0, 0, 0]", "{ a = 1 }", "nan", "1e39", "true", "[[1, 2, 3]]"];
    for (i, line) in SCENE.lines().enumerate() {
        let Some((key, _)) = line.split_once(" = ") else { continue };
        for v in odd {
            let src: Vec<String> = SCENE
                .lines()
                .enumerate()
                .map(|(j, l)| if j == i { format!("{key} = {v}") } else { l.to_owned() })
                .collect();
            try_load(&src.join("\n"));
        }
    }
}
