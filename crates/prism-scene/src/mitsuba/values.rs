//! Mitsuba's value syntax: numbers, lists (`"0.1, 0.2 0.3"`), spectra, and
//! the transform operations, in f64 as Mitsuba's parser reads them.

use crate::error::{At, ErrorKind, Problem, Res};
use crate::spectrum;
use prism::Vec3;

/// The byte offset of 1-based `row`, `col` (characters) in `text`.
pub(crate) fn offset_of(text: &str, row: usize, col: usize) -> usize {
    let line_start: usize = text.split_inclusive('\n').take(row.saturating_sub(1)).map(str::len).sum();
    let line = &text[line_start.min(text.len())..];
    line_start + line.char_indices().nth(col.saturating_sub(1)).map_or(line.len(), |(i, _)| i)
}

pub(crate) fn bad(at: &At, expected: &str, found: &str) -> Problem {
    Problem::new(
        ErrorKind::Syntax { format: "Mitsuba XML", message: format!("expected {expected}, found `{found}`") },
        at.clone(),
    )
}

pub(crate) fn float(s: &str, at: &At) -> Res<f64> {
    let t = s.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(bad(at, "a number", s)),
    }
}

pub(crate) fn integer(s: &str, at: &At) -> Res<i64> {
    s.trim().parse::<i64>().map_err(|_| bad(at, "an integer", s))
}

pub(crate) fn boolean(s: &str, at: &At) -> Res<bool> {
    match s.trim().to_ascii_lowercase().as_str() {
        "true" | "1" => Ok(true),
        "false" | "0" => Ok(false),
        _ => Err(bad(at, "`true` or `false`", s)),
    }
}

/// Numbers separated by commas and/or white space.
pub(crate) fn floats(s: &str, at: &At) -> Res<Vec<f64>> {
    s.split(|c: char| c == ',' || c.is_whitespace()).filter(|t| !t.is_empty()).map(|t| float(t, at)).collect()
}

pub(crate) fn vec3_f64(s: &str, at: &At) -> Res<[f64; 3]> {
    match floats(s, at)?[..] {
        [x, y, z] => Ok([x, y, z]),
        _ => Err(bad(at, "three numbers", s)),
    }
}

pub(crate) fn vec3(s: &str, at: &At) -> Res<Vec3> {
    let [x, y, z] = vec3_f64(s, at)?;
    Ok(Vec3::new(x as f32, y as f32, z as f32))
}

/// `rgb`: three numbers, or one for grey.
pub(crate) fn rgb(s: &str, at: &At) -> Res<Vec3> {
    match floats(s, at)?[..] {
        [g] => Ok(Vec3::splat(g as f32)),
        [r, g, b] => Ok(Vec3::new(r as f32, g as f32, b as f32)),
        _ => Err(bad(at, "one number or three", s)),
    }
}

/// Whether a spectrum of this property name is not clamped to [0, 1] (an
/// index of refraction; Mitsuba's `is_unbounded_spectrum`).
pub(crate) fn unbounded(name: &str) -> bool {
    matches!(name, "eta" | "k" | "int_ior" | "ext_ior")
}

/// `spectrum`: one number (uniform) or `wavelength:value` pairs, as linear
/// sRGB the way Mitsuba's RGB variants convert them.
pub(crate) fn spectrum(s: &str, at: &At, emitter: bool, unbounded: bool) -> Res<Vec3> {
    let to_vec = |c: [f64; 3]| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32);
    if !s.contains(':') {
        let v = float(s, at)?;
        // A uniform emitter spectrum is not white in sRGB: Mitsuba gives the
        // colour of a flat spectrum, `xyz_to_srgb(1, 1, 1)`.
        return Ok(if emitter && !unbounded {
            to_vec(spectrum::xyz_to_srgb([1.0; 3]).map(|c| c * v))
        } else {
            Vec3::splat(v as f32)
        });
    }
    let mut wavelengths = Vec::new();
    let mut values = Vec::new();
    for pair in s.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let Some((w, v)) = pair.split_once(':') else { return Err(bad(at, "`wavelength:value` pairs", s)) };
        let (w, v) = (float(w, at)?, float(v, at)?);
        if wavelengths.last().is_some_and(|&last| w <= last) {
            return Err(bad(at, "wavelengths in increasing order", s));
        }
        wavelengths.push(w);
        values.push(v * spectrum::CIE_Y_NORMALIZATION);
    }
    if wavelengths.len() < 2 {
        return Err(bad(at, "at least two `wavelength:value` pairs", s));
    }
    let bounded = !(emitter || unbounded);
    let d65 = !emitter || unbounded;
    Ok(to_vec(spectrum::list_to_srgb(&wavelengths, &values, bounded, d65)))
}

/// A row-major 4×4 matrix.
pub(crate) type Mat = [[f64; 4]; 4];

pub(crate) const IDENTITY: Mat =
    [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];

pub(crate) fn mul(a: &Mat, b: &Mat) -> Mat {
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = (0..4).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

pub(crate) fn translate(t: [f64; 3]) -> Mat {
    let mut m = IDENTITY;
    for i in 0..3 {
        m[i][3] = t[i];
    }
    m
}

pub(crate) fn scale(s: [f64; 3]) -> Mat {
    let mut m = IDENTITY;
    for i in 0..3 {
        m[i][i] = s[i];
    }
    m
}

/// Rotation by `degrees` about `axis` (normalised; right-handed).
pub(crate) fn rotate(axis: [f64; 3], degrees: f64) -> Mat {
    let n = (axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]).sqrt();
    let [x, y, z] = axis.map(|a| a / n);
    let (s, c) = degrees.to_radians().sin_cos();
    let t = 1.0 - c;
    [
        [x * x * t + c, x * y * t - z * s, x * z * t + y * s, 0.0],
        [y * x * t + z * s, y * y * t + c, y * z * t - x * s, 0.0],
        [z * x * t - y * s, z * y * t + x * s, z * z * t + c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

/// A matrix written row by row (`n` = 4, or 3 for a linear part).
pub(crate) fn matrix(v: &[f64], n: usize) -> Mat {
    let mut m = IDENTITY;
    for i in 0..n {
        for j in 0..n {
            m[i][j] = v[i * n + j];
        }
    }
    m
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

fn normalize(a: [f64; 3]) -> Option<[f64; 3]> {
    let n = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    (n > 0.0 && n.is_finite()).then(|| a.map(|x| x / n))
}

/// Mitsuba's `lookat`: columns `left = up × dir`, `up' = dir × left`, `dir`,
/// `origin` (camera space looks down +z with +x to the left of the image).
pub(crate) fn look_at(origin: [f64; 3], target: [f64; 3], up: [f64; 3]) -> Option<Mat> {
    let dir = normalize(sub(target, origin))?;
    let left = normalize(cross(normalize(up)?, dir))?;
    let new_up = cross(dir, left);
    let mut m = IDENTITY;
    for i in 0..3 {
        m[i][0] = left[i];
        m[i][1] = new_up[i];
        m[i][2] = dir[i];
        m[i][3] = origin[i];
    }
    Some(m)
}

/// `m` applied to a point.
/// The determinant of the linear part (negative for a mirroring transform).
pub(crate) fn determinant(m: &Mat) -> f64 {
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

pub(crate) fn point(m: &Mat, p: [f64; 3]) -> [f64; 3] {
    let r = |i: usize| m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3];
    let w = r(3);
    [r(0) / w, r(1) / w, r(2) / w]
}

/// `m` applied to a direction.
pub(crate) fn dir(m: &Mat, d: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * d[0] + m[i][1] * d[1] + m[i][2] * d[2])
}

pub(crate) fn to_vec3(a: [f64; 3]) -> Vec3 {
    Vec3::new(a[0] as f32, a[1] as f32, a[2] as f32)
}

/// The matrix as 16 f32, row by row (the TOML `matrix` layout).
pub(crate) fn to_f32(m: &Mat) -> [f32; 16] {
    let mut out = [0.0f32; 16];
    for i in 0..4 {
        for j in 0..4 {
            out[i * 4 + j] = m[i][j] as f32;
        }
    }
    out
}
