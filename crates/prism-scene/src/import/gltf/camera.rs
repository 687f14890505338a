//! glTF cameras (`cameras[i]`, placed by a node's `camera`): the
//! perspective `yfov` and `aspectRatio`, the orthographic `xmag` and `ymag`,
//! and the node's world transform. A camera looks down its local −Z with +Y
//! up (glTF 2.0, 3.10); `znear` and `zfar` are checked and not used (Prism
//! does not clip). A camera the specification does not allow is skipped with
//! a warning naming the first such place: the file's meshes still load, and
//! only a render that asks for that camera fails (it is not there).

use super::Warnings;
use super::json::{Cx, Obj, R, element};
use crate::import::{CameraProjection, ImportedCamera};
use serde_json::Value;

/// The cameras the scene's nodes place, in the order visited.
pub(super) struct Cameras<'a> {
    cx: Cx<'a>,
    cameras: &'a [Value],
    placed: Vec<ImportedCamera>,
    skipped: usize,
    first_fault: String,
}

impl<'a> Cameras<'a> {
    pub fn new(cx: Cx<'a>, cameras: &'a [Value]) -> Self {
        Self { cx, cameras, placed: Vec::new(), skipped: 0, first_fault: String::new() }
    }

    /// The camera of `node` (named `name`, at world matrix `matrix`), if it has one.
    pub fn place(&mut self, node: &Obj, name: &str, matrix: [f32; 16]) -> R<()> {
        let Some(c) = node.opt_index("camera", "cameras", self.cameras.len())? else { return Ok(()) };
        match camera(self.cx, self.cameras, c, name, matrix) {
            Ok(cam) => self.placed.push(cam),
            Err(e) => {
                if self.skipped == 0 {
                    self.first_fault = match &e.location {
                        crate::import::Location::Json(p) => format!("at {p}: {}", e.message),
                        _ => e.message.clone(),
                    };
                }
                self.skipped += 1;
            }
        }
        Ok(())
    }

    pub fn finish(self, warn: &mut Warnings) -> Vec<ImportedCamera> {
        let what = format!("malformed camera placement(s) skipped (the first: {})", self.first_fault);
        warn.add_n(&what, self.skipped);
        self.placed
    }
}

/// Camera `c` of `cameras` as a node named `node_name` places it with world
/// matrix `matrix` (column-major).
fn camera(cx: Cx<'_>, cameras: &[Value], c: usize, node_name: &str, matrix: [f32; 16]) -> R<ImportedCamera> {
    let cam = element(cx, cameras, c, "cameras")?;
    let kind = cam.opt_str("type")?.ok_or_else(|| cx.at(&cam.key_path("type"), "missing (required)"))?;
    let projection = match kind {
        "perspective" => {
            let p = section(&cam, "perspective")?;
            let yfov = positive(&p, "yfov")?.ok_or_else(|| cx.at(&p.key_path("yfov"), "missing (required)"))?;
            if yfov >= std::f64::consts::PI {
                return Err(
                    cx.at(&p.key_path("yfov"), format!("{yfov} radians is not a field of view: it must be below π"))
                );
            }
            let aspect = positive(&p, "aspectRatio")?;
            let znear = positive(&p, "znear")?.ok_or_else(|| cx.at(&p.key_path("znear"), "missing (required)"))?;
            if let Some(zfar) = positive(&p, "zfar")?
                && zfar <= znear
            {
                return Err(cx.at(&p.key_path("zfar"), format!("{zfar} must be greater than znear ({znear})")));
            }
            CameraProjection::Perspective { yfov: yfov as f32, aspect: aspect.map(|a| a as f32) }
        }
        "orthographic" => {
            let o = section(&cam, "orthographic")?;
            let mut mag = [0.0f32; 2];
            for (m, key) in mag.iter_mut().zip(["xmag", "ymag"]) {
                let v = o.opt_f64(key)?.ok_or_else(|| cx.at(&o.key_path(key), "missing (required)"))?;
                if v == 0.0 {
                    return Err(cx.at(&o.key_path(key), "must not be 0"));
                }
                *m = v.abs() as f32;
            }
            for key in ["znear", "zfar"] {
                if o.opt_f64(key)?.is_none() {
                    return Err(cx.at(&o.key_path(key), "missing (required)"));
                }
            }
            CameraProjection::Orthographic { xmag: mag[0], ymag: mag[1] }
        }
        other => {
            return Err(cx.at(
                &cam.key_path("type"),
                format!("unknown camera type {other:?}: expected \"perspective\" or \"orthographic\""),
            ));
        }
    };
    let name = cam.opt_str("name")?.unwrap_or_default().to_owned();
    Ok(ImportedCamera { name, node: node_name.to_owned(), projection, matrix })
}

/// The `perspective` or `orthographic` object a camera of that type needs.
fn section<'a>(cam: &Obj<'a>, key: &str) -> R<Obj<'a>> {
    cam.opt_obj(key)?.ok_or_else(|| cam.cx.at(&cam.key_path(key), format!("missing: a {key} camera needs it")))
}

/// A number > 0, or `None` when absent.
fn positive(o: &Obj, key: &str) -> R<Option<f64>> {
    match o.opt_f64(key)? {
        Some(v) if v <= 0.0 => Err(o.cx.at(&o.key_path(key), format!("must be greater than 0, found {v}"))),
        v => Ok(v),
    }
}
