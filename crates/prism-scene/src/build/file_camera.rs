//! A `[camera]` taken from a model file (`file = "model.glb"`, `name`): the
//! eye, view and projection of a camera the file places (a glTF node's
//! `camera`), in the file's own space, as `--camera` takes one for a model
//! rendered alone.

use crate::FileDigest;
use crate::description::FileCameraDesc;
use crate::error::{ErrorKind, Problem, Res};
use crate::import::{self, CameraProjection, ImportedCamera, ReadOptions};
use crate::source::SourceMap;
use prism::math::Mat4;
use prism::{Projection, Vec3};

/// A file camera's eye, a point it looks at (one unit along its −z), its up
/// and its projection, with the digests of the files read for it.
pub(super) struct FileView {
    pub eye: Vec3,
    pub look_at: Vec3,
    pub up: Vec3,
    pub projection: Projection,
    /// The files read: the model file and its buffers.
    pub files: Vec<FileDigest>,
}

/// The camera `c` names, read from its file.
pub(super) fn read(c: &FileCameraDesc, sources: &SourceMap) -> Res<FileView> {
    let path = sources.dir_of(&c.file.at).join(&c.file.v);
    let model = import::read_mesh(&path, &ReadOptions::default())
        .map_err(|e| Problem::new(ErrorKind::Import(e), c.file.at.clone()))?;
    let name = |cam: &ImportedCamera| if cam.name.is_empty() { cam.node.clone() } else { cam.name.clone() };
    let chosen = match &c.name {
        None => model.cameras.first().ok_or_else(|| {
            Problem::new(ErrorKind::Camera(format!("`{}` places no camera", c.file.v)), c.file.at.clone())
                .hint("glTF files place cameras with a node's `camera`; give `eye` and `look_at` instead of `file`")
        })?,
        Some(wanted) => {
            model.cameras.iter().find(|cam| cam.name == wanted.v || cam.node == wanted.v).ok_or_else(|| {
                let names: Vec<String> = model.cameras.iter().map(name).collect();
                let hint = if names.is_empty() {
                    format!("`{}` places no camera", c.file.v)
                } else {
                    format!(
                        "its cameras are {} (leave out `name` for the first)",
                        crate::hint::list(names.iter().map(String::as_str))
                    )
                };
                Problem::new(
                    ErrorKind::Camera(format!("`{}` has no camera named `{}`", c.file.v, wanted.v)),
                    wanted.at.clone(),
                )
                .hint(hint)
            })?
        }
    };
    let m = Mat4::from_cols_array(&chosen.matrix);
    let eye = m.transform_point3a(Vec3::ZERO);
    let bad = |what: &str| {
        Problem::new(
            ErrorKind::Camera(format!("the transform of camera `{}` in `{}` {what}", name(chosen), c.file.v)),
            c.file.at.clone(),
        )
    };
    let forward =
        m.transform_vector3a(Vec3::NEG_Z).try_normalize().ok_or_else(|| bad("squashes its view direction"))?;
    let up = m.transform_vector3a(Vec3::Y).try_normalize().ok_or_else(|| bad("squashes its up direction"))?;
    let projection = match chosen.projection {
        CameraProjection::Perspective { yfov, .. } => Projection::Perspective { vfov: yfov.to_degrees() },
        CameraProjection::Orthographic { ymag, .. } => Projection::Orthographic { height: 2.0 * ymag },
    };
    Ok(FileView { eye, look_at: eye + forward, up, projection, files: model.files.clone() })
}
