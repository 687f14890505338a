//! The arguments of the transform directives: bare numbers, pbrt's
//! column-major matrices, and the `LookAt` and `Rotate` matrices as pbrt-v4
//! builds them (`util/transform.cpp`).

use super::lexer::{Input, Tok, Token, syntax};
use crate::error::{ErrorKind, Problem, Res};
use crate::source::SourceMap;
use prism::Vec3;
use prism::math::{Mat4, Vec4};

/// `Translate x y z`.
pub(super) fn translate(v: [f32; 3]) -> Mat4 {
    Mat4::from_cols(Vec4::X, Vec4::Y, Vec4::Z, Vec4::new(v[0], v[1], v[2], 1.0))
}

/// `Scale x y z`.
pub(super) fn scale(v: [f32; 3]) -> Mat4 {
    Mat4::from_diagonal(Vec4::new(v[0], v[1], v[2], 1.0))
}

/// pbrt's `LookAt`: the world-to-camera transform of a camera at `v[0..3]`
/// looking at `v[3..6]` with `v[6..9]` up, camera space left-handed (x right,
/// y up, z forward).
pub(super) fn look_at(v: &[f32; 9]) -> Result<Mat4, String> {
    let (pos, look, up) = (Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5]), Vec3::new(v[6], v[7], v[8]));
    let dir = (look - pos).try_normalize().ok_or("`LookAt` looks from a point at itself")?;
    let up = up.try_normalize().ok_or("the up vector of `LookAt` is zero")?;
    let right = up
        .cross(dir)
        .try_normalize()
        .ok_or_else(|| format!("the up vector {up} and the viewing direction {dir} of `LookAt` point the same way"))?;
    let new_up = dir.cross(right);
    let world_from_camera = Mat4::from_cols(right.extend(0.0), new_up.extend(0.0), dir.extend(0.0), pos.extend(1.0));
    Ok(world_from_camera.inverse())
}

/// pbrt's `Rotate`: `degrees` about the unit `axis`, right-handed.
pub(super) fn rotate(degrees: f32, a: Vec3) -> Mat4 {
    let (s, c) = degrees.to_radians().sin_cos();
    let t = 1.0 - c;
    Mat4::from_cols(
        Vec4::new(a.x * a.x * t + c, a.x * a.y * t + a.z * s, a.x * a.z * t - a.y * s, 0.0),
        Vec4::new(a.x * a.y * t - a.z * s, a.y * a.y * t + c, a.y * a.z * t + a.x * s, 0.0),
        Vec4::new(a.x * a.z * t + a.y * s, a.y * a.z * t - a.x * s, a.z * a.z * t + c, 0.0),
        Vec4::W,
    )
}

/// `N` bare numbers.
pub(super) fn numbers<const N: usize>(input: &mut Input, sources: &SourceMap, t: &Token) -> Res<[f32; N]> {
    let mut out = [0.0; N];
    let name = t.text(sources).to_owned();
    for (i, v) in out.iter_mut().enumerate() {
        let n = input.require(sources, &format!("{N} numbers after `{name}`"), t)?;
        *v = number(&n, sources).ok_or_else(|| {
            syntax(format!("`{name}` takes {N} numbers; value {} is {}", i + 1, n.describe(sources)), n.at())
        })?;
    }
    Ok(out)
}

fn number(t: &Token, sources: &SourceMap) -> Option<f32> {
    let s = t.text(sources);
    if t.tok != Tok::Word || !s.bytes().all(|c| c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.' | b'e' | b'E')) {
        return None;
    }
    s.parse::<f32>().ok().filter(|v| v.is_finite())
}

/// `[ 16 numbers ]`, column-major as pbrt writes matrices: the translation
/// is numbers 13 to 15.
pub(super) fn matrix(input: &mut Input, sources: &SourceMap, t: &Token) -> Res<Mat4> {
    let name = t.text(sources).to_owned();
    let open = input.require(sources, "`[`", t)?;
    if open.tok != Tok::Open {
        return Err(syntax(format!("`{name}` takes 16 numbers in brackets: [ m00 m01 ... ]"), open.at()));
    }
    let mut m = [0.0f32; 16];
    for (i, v) in m.iter_mut().enumerate() {
        let n = input.require(sources, "16 numbers", t)?;
        *v = number(&n, sources).ok_or_else(|| {
            syntax(format!("`{name}` takes 16 numbers; value {} is {}", i + 1, n.describe(sources)), n.at())
        })?;
    }
    let close = input.require(sources, "`]`", t)?;
    if close.tok != Tok::Close {
        return Err(syntax(format!("`{name}` takes exactly 16 numbers"), close.at()));
    }
    let mat = Mat4::from_cols_array(&m);
    if mat.row(3) != Vec4::W {
        return Err(Problem::new(ErrorKind::Transform(format!("the matrix of `{name}` is projective")), t.at())
            .hint("Prism renders affine transforms: numbers 4, 8 and 12 must be 0 and number 16 must be 1"));
    }
    Ok(mat)
}
