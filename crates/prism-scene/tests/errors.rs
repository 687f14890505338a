//! Bad scenes are refused with the line, column and a useful message.
//!
//! Sources start on line 1 (no leading newline), so the expected line numbers
//! can be read off the test text.

use prism_scene::{Error, ErrorKind, Overrides, load_file, load_str};
use std::path::Path;

fn fail(src: &str) -> Error {
    match load_str(src, "scene.toml", Path::new(""), &Overrides::default()) {
        Ok(_) => panic!("loaded, but should have failed:\n{src}"),
        Err(e) => e,
    }
}

/// Asserts the position and that the rendered message contains each phrase.
#[track_caller]
fn check(e: &Error, line: usize, column: usize, phrases: &[&str]) {
    let text = e.to_string();
    assert_eq!((e.line(), e.column()), (Some(line), Some(column)), "position of:\n{text}");
    assert!(text.contains(&format!("--> scene.toml:{line}:{column}")), "{text}");
    for p in phrases {
        assert!(text.contains(p), "missing {p:?} in:\n{text}");
    }
}

const CAM: &str = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n";

fn scene(rest: &str) -> String {
    format!("{CAM}{rest}")
}

#[test]
fn unknown_key_with_hint_renders_like_rustc() {
    let e = fail(&scene("[materials.red]\ncolr = [1, 0, 0]\n"));
    assert_eq!(
        e.to_string(),
        "error: unknown key `colr` in material `red`\n \
         --> scene.toml:5:1\n  |\n5 | colr = [1, 0, 0]\n  | ^^^^\n  = hint: did you mean `color`?"
    );
    assert!(matches!(e.kind(), ErrorKind::UnknownKey { key, .. } if key == "colr"));
    assert_eq!(e.file(), "scene.toml");
}

#[test]
fn unknown_key_of_another_object_type() {
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"box\"\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nradius = 2\nmaterial = \"m\"\n",
    ));
    check(
        &e,
        9,
        1,
        &[
            "unknown key `radius` in object `box 0`",
            "hint: `radius` is a key of `sphere`, `disk`, `cylinder` objects; a box takes `min`, `max`",
        ],
    );
}

#[test]
fn unknown_top_level_and_transform_keys() {
    let e = fail(&scene("[[object]]\ntype = \"sphere\"\n"));
    check(&e, 4, 3, &["unknown key `object` in the scene file", "did you mean `objects`?"]);
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\ntransform = [{ tranlate = [1, 0, 0] }]\n",
    ));
    check(
        &e,
        8,
        16,
        &["unknown key `tranlate` in transform entry 1 of object `sphere 0`", "did you mean `translate`?"],
    );
}

#[test]
fn wrong_type() {
    let e = fail("[camera]\neye = [0, 0, 5]\nlook_at = \"origin\"\n");
    check(
        &e,
        3,
        11,
        &[
            "wrong type for `look_at` in [camera]: expected a vector [x, y, z] of 3 numbers, found a string (\"origin\")",
        ],
    );
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"triangle\"\nmaterial = \"m\"\nvertices = [[0, 0, 0], [1, 0, \"x\"], [0, 1, 0]]\n",
    ));
    check(&e, 8, 31, &["wrong type for `vertices[1][2]`", "expected a number"]);
    let e = fail("[render]\nwidth = 640.0\n[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n");
    check(&e, 2, 9, &["expected an integer, found a float (640.0)"]);
}

#[test]
fn missing_required_key_points_at_the_table() {
    let e = fail(&scene("[materials.m]\n\n[[objects]]\ntype = \"sphere\"\nradius = 2\n"));
    check(&e, 6, 1, &["missing required key `material` in object `sphere 0`", "6 | [[objects]]", "  | ^^^^^^^^^^^"]);
    let e = fail("[camera]\neye = [0, 0, 5]\n");
    check(&e, 1, 1, &["missing required key `look_at` in [camera]"]);
}

#[test]
fn missing_camera_has_no_line() {
    let e = fail("[render]\nspp = 1\n");
    assert_eq!((e.line(), e.column()), (None, None));
    assert_eq!(
        e.to_string(),
        "error: missing required key `camera` in the scene file\n --> scene.toml\n  \
         = hint: add a `[camera]` table with `eye` and `look_at`"
    );
}

#[test]
fn undefined_material_hints_the_nearest_name() {
    let e = fail(&scene("[materials.red]\n[materials.blue]\n[[objects]]\ntype = \"sphere\"\nmaterial = \"rde\"\n"));
    check(&e, 8, 12, &["undefined material `rde` in object `sphere 0`", "hint: did you mean `red`?"]);
    let e = fail(&scene("[materials.red]\n[materials.blue]\n[[objects]]\ntype = \"sphere\"\nmaterial = \"glass\"\n"));
    check(&e, 8, 12, &["hint: defined materials: `red`, `blue`"]);
}

#[test]
fn undefined_texture() {
    let e = fail(&scene(
        "[textures.checks]\ntype = \"checker3d\"\neven = 1\nodd = 0\n[materials.m]\ntexture = \"chekcs\"\n",
    ));
    check(&e, 9, 11, &["undefined texture `chekcs` in material `m`", "did you mean `checks`?"]);
}

#[test]
fn bad_object_type_hints_the_nearest() {
    let e = fail(&scene("[materials.m]\n[[objects]]\ntype = \"sphre\"\nmaterial = \"m\"\n"));
    check(&e, 6, 8, &["unknown object type `sphre`", "hint: did you mean `sphere`?"]);
    let e = fail(&scene("[materials.m]\n[[objects]]\ntype = \"cone\"\nmaterial = \"m\"\n"));
    check(
        &e,
        6,
        8,
        &["hint: expected one of `sphere`, `plane`, `quad`, `polygon`, `box`, `triangle`, `disk`, `cylinder`, `mesh`"],
    );
}

#[test]
fn bad_integrator_lists_the_choices() {
    let e = fail("[render]\nintegrator = \"montecarlo\"\n[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n");
    check(
        &e,
        2,
        14,
        &[
            "unknown integrator `montecarlo`",
            "expected one of `raycast`, `whitted`, `path`, `debug-normal`, `debug-depth`, `debug-object`, `debug-albedo`",
        ],
    );
}

#[test]
fn radius_must_be_positive() {
    let e = fail(&scene("[materials.m]\n[[objects]]\ntype = \"sphere\"\nradius = 0\nmaterial = \"m\"\n"));
    check(&e, 7, 10, &["`radius` in object `sphere 0` must be greater than 0, found 0"]);
}

#[test]
fn syntax_errors_point_at_the_token() {
    let e = fail("[render]\nspp = \n[camera]\n");
    check(&e, 2, 7, &["invalid TOML: string values must be quoted"]);
    let e = fail("[render]\nwidth = 10\nwidth = 20\n");
    check(&e, 3, 1, &["invalid TOML: duplicate key `width`"]);
}

#[test]
fn nan_and_inf_are_refused() {
    let e = fail(&scene("[materials.m]\n[[objects]]\ntype = \"sphere\"\nradius = nan\nmaterial = \"m\"\n"));
    check(&e, 7, 10, &["must be a finite number, found nan"]);
    let e = fail("[camera]\neye = [0, -inf, 5]\nlook_at = [0, 0, 0]\n");
    check(&e, 2, 11, &["`eye[1]` in [camera] must be a finite number, found -inf"]);
}

#[test]
fn singular_scale() {
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\ntransform = [\n  { translate = [1, 2, 3] },\n  { scale = [1, 0, 1] },\n]\n",
    ));
    check(&e, 10, 13, &["scale [1, 0, 1] of object `sphere 0` is singular"]);
}

#[test]
fn rotate_without_degrees_and_two_operations() {
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\ntransform = [{ rotate = [0, 1, 0] }]\n",
    ));
    check(&e, 8, 14, &["missing required key `degrees` in transform entry 1 of object `sphere 0`", "degrees = 90"]);
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\ntransform = [{ translate = [1, 0, 0], scale = 2 }]\n",
    ));
    check(&e, 8, 39, &["has two operations, `translate` and `scale`"]);
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\ntransform = [{ degrees = 2 }]\n",
    ));
    check(&e, 8, 16, &["`degrees` without `rotate`"]);
}

#[test]
fn missing_texture_file_points_at_the_file_line() {
    let e = fail(&scene(
        "[textures.wood]\ntype = \"image\"\nfile = \"textures/wood.png\"\n[materials.m]\ntexture = \"wood\"\n",
    ));
    check(&e, 6, 8, &["cannot read texture image `textures/wood.png`: No such file or directory"]);
}

#[test]
fn mesh_index_out_of_range() {
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"mesh\"\nmaterial = \"m\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [[0, 1, 2], [2, 1, 3]]\n",
    ));
    check(
        &e,
        9,
        30,
        &["index 3 in `indices` of object `mesh 0` is out of range: the mesh has 3 positions", "run from 0 to 2"],
    );
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"mesh\"\nmaterial = \"m\"\npositions = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]\nindices = [[0, 1, 2]]\nnormals = [[0, 0, 1]]\n",
    ));
    check(&e, 10, 11, &["`normals` of object `mesh 0` has 1 entries, but there are 3 positions"]);
}

#[test]
fn non_planar_and_concave_polygons() {
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\nname = \"roof\"\ntype = \"polygon\"\nmaterial = \"m\"\nvertices = [[0, 0, 0], [1, 0, 0], [1, 1, 0.2], [0, 1, 0]]\n",
    ));
    check(&e, 9, 12, &["object `roof`: the polygon is not planar"]);
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"polygon\"\nmaterial = \"m\"\nvertices = [[0, 0, 0], [2, 0, 0], [1, 0.5, 0], [2, 2, 0], [0, 2, 0]]\n",
    ));
    check(&e, 8, 35, &["the polygon is not convex at vertex 2"]);
}

#[test]
fn render_ranges() {
    let e = fail("[render]\nwidth = 0\n[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n");
    check(&e, 2, 9, &["`width` in [render] must be between 1 and 32768, found 0"]);
    let e = fail("[render]\nspp = 2000000\n[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n");
    check(&e, 2, 7, &["`spp` in [render] must be between 1 and 1048576"]);
    let e = fail("[render]\nmax_depth = 0\n[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n");
    check(&e, 2, 13, &["`max_depth` in [render] must be between 1 and 1024"]);
}

#[test]
fn camera_problems() {
    let e = fail("[camera]\neye = [1, 2, 3]\nlook_at = [1, 2, 3]\n");
    check(&e, 3, 11, &["`look_at` in [camera] is the same point as `eye`"]);
    let e = fail("[camera]\neye = [0, 5, 0]\nlook_at = [0, 0, 0]\nup = [0, 2, 0]\n");
    check(&e, 4, 6, &["`up` [0, 2, 0] in [camera] is zero or parallel"]);
    let e = fail("[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 180\n");
    check(&e, 4, 7, &["`fov` in [camera] must be strictly between 0 and 180 degrees"]);
    let e = fail("[camera]\nprojection = \"orthographic\"\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 30\n");
    check(&e, 5, 1, &["`fov` does not apply to an orthographic camera"]);
}

#[test]
fn material_problems() {
    let e = fail(&scene("[materials.glass]\nior = -1.5\n"));
    check(&e, 5, 7, &["`ior` in material `glass` must be greater than 0, found -1.5"]);
    let e = fail(&scene("[textures.t]\ntype = \"constant\"\ncolor = 1\n[materials.m]\ncolor = 1\ntexture = \"t\"\n"));
    check(&e, 9, 1, &["material `m` has both `color` and `texture`"]);
}

#[test]
fn degenerate_shapes() {
    let obj = |body: &str| fail(&scene(&format!("[materials.m]\n[[objects]]\nmaterial = \"m\"\n{body}")));
    let e = obj("type = \"quad\"\norigin = [0, 0, 0]\nedge_u = [0, 0, 0]\nedge_v = [0, 1, 0]\n");
    check(&e, 9, 10, &["`edge_u` of object `quad 0` has zero length"]);
    let e = obj("type = \"box\"\nmin = [0, 0, 0]\nmax = [1, 0, 1]\n");
    check(&e, 9, 7, &["must exceed `min` on every axis, but on y 0 >= 0"]);
    let e = obj("type = \"triangle\"\nvertices = [[0, 0, 0], [1, 1, 1], [2, 2, 2]]\n");
    check(&e, 8, 12, &["collinear"]);
    let e = obj("type = \"plane\"\nnormal = [0, 0, 0]\n");
    check(&e, 8, 10, &["the `normal` of object `plane 0` is zero"]);
}

#[test]
fn light_problems() {
    let e =
        fail(&scene("[[lights]]\ntype = \"spot\"\nposition = [0, 1, 0]\ndirection = [0, -1, 0]\ninner_angle = 40\n"));
    check(&e, 8, 15, &["`inner_angle` in light 0 (spot) must be between 0 and `outer_angle` (30), found 40"]);
    let e = fail(&scene("[[lights]]\ntype = \"directional\"\ndirection = [0, 0, 0]\n"));
    check(&e, 6, 13, &["the `direction` of light 0 (directional) is zero"]);
    let e = fail(&scene("[[lights]]\ntype = \"point\"\nposition = [0, 1, 0]\nfalloff = \"quadratic\"\n"));
    check(&e, 7, 11, &["unknown falloff `quadratic`", "expected one of `none`, `inverse_square`"]);
}

#[test]
fn missing_scene_file() {
    let e = load_file(Path::new("no/such/scene.toml"), &Overrides::default()).unwrap_err();
    assert_eq!(e.to_string(), "error: cannot read scene file `no/such/scene.toml`: No such file or directory");
    assert_eq!(e.line(), None);
}

#[test]
fn tables_of_the_wrong_shape() {
    let e = fail(&scene("[objects]\ntype = \"sphere\"\n"));
    check(
        &e,
        4,
        1,
        &["wrong type for `objects` in the scene file: expected an array of tables ([[objects]]), found a table"],
    );
    let e = fail(&format!("materials = 5\n{CAM}"));
    check(&e, 1, 13, &["expected a table of named materials ([materials.NAME]), found an integer (5)"]);
    let e = fail(&scene("[materials]\nred = 0.5\n"));
    check(&e, 5, 7, &["wrong type for `materials.red`", "expected a table, found a float (0.5)"]);
    let e = fail(&scene(
        "[materials.m]\n[[objects]]\ntype = \"sphere\"\nmaterial = \"m\"\ntransform = { translate = [1, 0, 0] }\n",
    ));
    check(&e, 8, 13, &["expected a list of transform entries"]);
}

#[test]
fn an_emissive_plane_is_refused_at_its_object() {
    let e = fail(
        "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.lamp]\ntype = \"diffuse\"\nemission = 1\n\
         [[objects]]\ntype = \"plane\"\npoint = [0, 0, 0]\nnormal = [0, 1, 0]\nmaterial = \"lamp\"\n",
    );
    check(&e, 7, 1, &["cannot emit light", "infinite plane", "use a quad"]);
}

#[test]
fn unknown_material_types_and_metals_list_the_choices() {
    let e = fail("[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.m]\ntype = \"metal\"\n");
    check(&e, 5, 8, &["unknown material type `metal`", "`conductor`"]);
    let e =
        fail("[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.m]\ntype = \"conductor\"\nmetal = \"Gold\"\n");
    check(&e, 6, 9, &["unknown metal `Gold`", "Au"]);
    let e = fail("[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\n[materials.m]\ntype = \"diffuse\"\nalpha = 0.1\n");
    check(&e, 6, 1, &["`alpha`", "conductor"]);
}

#[test]
fn microfacet_keys_are_checked() {
    let e = fail(&scene("[materials.m]\ntype = \"conductor\"\nalpha = 0.1\ndistribution = \"beckman\"\n"));
    check(&e, 7, 16, &["unknown microfacet distribution `beckman`", "did you mean `beckmann`?"]);
    // A plastic's roughness is one number: its rough coat is tabulated per material.
    let e = fail(&scene(
        "[textures.t]\ntype = \"constant\"\ncolor = 0.2\n[materials.m]\ntype = \"plastic\"\nalpha = \"t\"\n",
    ));
    check(&e, 9, 9, &["`alpha`", "a number", "tabulated once per material"]);
    let e = fail(&scene("[materials.m]\ntype = \"plastic\"\nalpha = -0.1\n"));
    check(&e, 6, 9, &["`alpha`", "must be >= 0"]);
    let e = fail(&scene("[materials.m]\ntype = \"diffuse\"\nnonlinear = true\n"));
    check(&e, 6, 1, &["`nonlinear`", "plastic"]);
}
