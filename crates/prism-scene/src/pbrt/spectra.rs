//! pbrt-v4's spectra as RGB: `rgb` values, `blackbody` temperatures, named
//! spectra (metals, glasses, D65) and inline wavelength-value pairs.
//!
//! pbrt-v4 renders spectrally and writes its image through the CIE 1931
//! observer into sRGB, so an RGB renderer that follows it needs each
//! spectrum's RGB as that film would see it:
//!
//! - an `rgb` light colour becomes an `RGBIlluminantSpectrum` (the colour
//!   times the colour space's D65 illuminant) and every light's scale is
//!   divided by `SpectrumToPhotometric`, which for such a spectrum is the
//!   luminance of the D65 illuminant alone (`lights.cpp`, `spectrum.cpp`):
//!   the film then sees the `rgb` value itself, times `scale`;
//! - other light spectra (blackbody, D65, inline) are divided by their own
//!   luminance, so the film sees the spectrum's chromaticity at luminance 1:
//!   RGB = sRGB(XYZ(s) / Y(s));
//! - a reflectance spectrum is seen under the illuminant: RGB =
//!   sRGB(XYZ(s · D65) / Y(D65)), so a constant reflectance c is (c, c, c).
//!
//! The integrals use the CIE's 5 nm tables; against pbrt-v4's 1 nm sums
//! they differ by about 1e-5 (a 2700 K blackbody: 1.93479 0.80357 0.19184).

use super::Ctx;
use super::params::{Param, Ty, Values};
use crate::description::Val;
use crate::error::{ErrorKind, Problem, Res};
use prism::Vec3;

/// What a spectrum describes, which decides how it becomes RGB.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Use {
    /// A reflectance in [0, 1].
    Albedo,
    /// An index of refraction or absorption: any value ≥ 0.
    Unbounded,
    /// A light's emission, normalised to luminance 1.
    Illuminant,
}

/// The spectrum parameter `p` (an `rgb`, `blackbody` or `spectrum` with
/// one value) as RGB.
pub(super) fn rgb(p: &Param, use_: Use, what: &str, ctx: &mut Ctx) -> Res<Val<Vec3>> {
    let at = p.all_at();
    let out = |v: Vec3| Ok(Val::new(v, at.clone()));
    let bad = |msg: String| Err(Problem::new(ErrorKind::OutOfRange(msg), at.clone()));
    match (p.ty, &p.values) {
        (Ty::Rgb, Values::Num(v)) => {
            if v.len() != 3 {
                return bad(format!("\"{}\" of {what} takes one colour (3 numbers), found {}", p.title(), v.len()));
            }
            let c = Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32);
            if c.min_element() < 0.0 {
                return bad(format!("\"{}\" of {what} has a negative component: {c}", p.title()));
            }
            if use_ == Use::Albedo && c.max_element() > 1.0 {
                return bad(format!("\"{}\" of {what} is a reflectance and has a component above 1: {c}", p.title()));
            }
            out(c)
        }
        (Ty::Blackbody, Values::Num(v)) => {
            if v.len() != 1 {
                return bad(format!("\"{}\" of {what} takes one temperature, found {} values", p.title(), v.len()));
            }
            if !(v[0] > 0.0) {
                return bad(format!("the temperature of \"{}\" of {what} must be > 0 K, found {}", p.title(), v[0]));
            }
            let t = v[0];
            // pbrt normalises a blackbody to a peak of 1 (Wien's law).
            let peak = planck(2.897_772_1e-3 / t * 1e9, t);
            out(project(|l| planck(l, t) / peak, use_))
        }
        (Ty::Spectrum, Values::Str(names)) => {
            let name = &names[0];
            if names.len() != 1 {
                return bad(format!("\"{}\" of {what} takes one spectrum name, found {}", p.title(), names.len()));
            }
            if let Some(v) = metal(name).filter(|_| use_ == Use::Unbounded) {
                return out(v);
            }
            if name == "stdillum-D65" && use_ == Use::Illuminant {
                return out(Vec3::ONE);
            }
            ctx.unsupported(
                format!("the spectrum `{name}` for {what} (Prism has RGB data for metal-Ag, -Al, -Au, -Cu eta and k, and stdillum-D65 for lights)"),
                "grey 1",
                &at,
            )?;
            out(Vec3::ONE)
        }
        (Ty::Spectrum, Values::Num(v)) => {
            let pairs: Vec<(f64, f64)> = v.chunks(2).map(|c| (c[0], c[1])).collect();
            if let Some(w) = pairs.windows(2).find(|w| w[1].0 <= w[0].0) {
                return bad(format!(
                    "the wavelengths of \"{}\" of {what} must increase, but {} follows {}",
                    p.title(),
                    w[1].0,
                    w[0].0
                ));
            }
            if pairs.iter().any(|q| q.1 < 0.0) {
                return bad(format!("\"{}\" of {what} has a negative value", p.title()));
            }
            if use_ == Use::Unbounded {
                if pairs.iter().all(|q| q.1 == pairs[0].1) {
                    return out(Vec3::splat(pairs[0].1 as f32));
                }
                ctx.unsupported(
                    format!("a varying spectrum for {what} (an index of refraction has no single RGB)"),
                    "its reflectance-weighted RGB",
                    &at,
                )?;
            }
            let f = |l: f64| piecewise(&pairs, l);
            out(project(f, if use_ == Use::Illuminant { Use::Illuminant } else { Use::Albedo }))
        }
        _ => Err(Problem::new(
            ErrorKind::WrongType {
                key: p.name.clone(),
                context: what.to_owned(),
                expected: "a spectrum".into(),
                found: format!("`{}`", p.ty.name()),
            },
            at.clone(),
        )),
    }
}

/// pbrt's `PiecewiseLinearSpectrum`: linear between the samples, 0 outside.
fn piecewise(pairs: &[(f64, f64)], l: f64) -> f64 {
    let (first, last) = (pairs[0], pairs[pairs.len() - 1]);
    if l < first.0 || l > last.0 {
        return 0.0;
    }
    match pairs.windows(2).find(|w| l <= w[1].0) {
        Some(w) => {
            let t = (l - w[0].0) / (w[1].0 - w[0].0);
            w[0].1 + t * (w[1].1 - w[0].1)
        }
        None => last.1,
    }
}

/// Planck's law at `l` nm and `t` K (pbrt's `Blackbody`).
fn planck(l: f64, t: f64) -> f64 {
    const C: f64 = 299_792_458.0;
    const H: f64 = 6.626_069_57e-34;
    const KB: f64 = 1.380_648_8e-23;
    let l = l * 1e-9;
    2.0 * H * C * C / (l.powi(5) * ((H * C / (l * KB * t)).exp() - 1.0))
}

/// The RGB the film sees of spectrum `f` (a function of the wavelength in
/// nm) used as `use_` (see the module's documentation).
fn project(f: impl Fn(f64) -> f64, use_: Use) -> Vec3 {
    let (mut xyz, mut norm) = ([0.0f64; 3], 0.0f64);
    // The CIE tables Mitsuba's spectra use too (`crate::spectrum`).
    let (cie, d65s) = (&crate::spectrum::CIE_XYZ, &crate::spectrum::D65);
    for (i, row) in cie.iter().enumerate() {
        let l = 360.0 + 5.0 * i as f64;
        // The trapezoid rule: the end samples weigh half.
        let w = if i == 0 || i == cie.len() - 1 { 0.5 } else { 1.0 };
        let d65 = d65s[i] as f64;
        let s = f(l) * if use_ == Use::Illuminant { 1.0 } else { d65 };
        for c in 0..3 {
            xyz[c] += w * s * row[c] as f64;
        }
        norm += w * row[1] as f64 * if use_ == Use::Illuminant { f(l) } else { d65 };
    }
    if !(norm > 0.0) {
        return Vec3::ZERO;
    }
    let [x, y, z] = xyz.map(|v| v / norm);
    // XYZ to linear sRGB (IEC 61966-2-1, D65 white).
    Vec3::new(
        (3.240_454_2 * x - 1.537_138_5 * y - 0.498_531_4 * z) as f32,
        (-0.969_266_0 * x + 1.876_010_8 * y + 0.041_556_0 * z) as f32,
        (0.055_643_4 * x - 0.204_025_9 * y + 1.057_225_2 * z) as f32,
    )
    .max(Vec3::ZERO)
}

/// pbrt's `metal-X-eta` and `metal-X-k` for the metals Prism has RGB data of.
pub(super) fn metal(name: &str) -> Option<Vec3> {
    let rest = name.strip_prefix("metal-")?;
    let (metal, part) = rest.rsplit_once('-')?;
    if !["Ag", "Al", "Au", "Cu"].contains(&metal) {
        return None;
    }
    let (eta, k) = prism::bsdf::metal(metal)?;
    match part {
        "eta" => Some(eta),
        "k" => Some(k),
        _ => None,
    }
}

/// pbrt's named glasses: their index of refraction at 550 nm (pbrt-v4
/// disperses light through them; an RGB renderer takes one index).
pub(super) fn glass(name: &str) -> Option<f32> {
    Some(match name {
        "glass-BK7" => 1.518_54,
        "glass-BAF10" => 1.673_05,
        "glass-FK51A" => 1.487_80,
        "glass-LASF9" => 1.855_81,
        "glass-F5" => 1.677_09,
        "glass-F10" => 1.733_57,
        "glass-F11" => 1.791_12,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d65_is_white_and_blackbodies_have_luminance_one() {
        let d65 = project(|l| crate::spectrum::D65[((l - 360.0) / 5.0).round() as usize] as f64, Use::Illuminant);
        assert!((d65 - Vec3::ONE).abs().max_element() < 5e-4, "{d65}");
        let warm = project(|l| planck(l, 2700.0), Use::Illuminant);
        assert!((warm - Vec3::new(1.934_79, 0.803_57, 0.191_84)).abs().max_element() < 1e-3, "{warm}");
        let y = 0.212_639 * warm.x + 0.715_169 * warm.y + 0.072_192 * warm.z;
        assert!((y - 1.0).abs() < 1e-3);
        // A constant reflectance is grey under D65.
        let grey = project(|_| 0.4, Use::Albedo);
        assert!((grey - Vec3::splat(0.4)).abs().max_element() < 1e-4, "{grey}");
    }

    #[test]
    fn named_metals_and_glasses() {
        assert_eq!(metal("metal-Cu-eta"), prism::bsdf::metal("Cu").map(|m| m.0));
        assert_eq!(metal("metal-Au-k"), prism::bsdf::metal("Au").map(|m| m.1));
        assert_eq!(metal("metal-CuZn-eta"), None);
        assert_eq!(glass("glass-BK7"), Some(1.518_54));
        assert!((piecewise(&[(400.0, 1.0), (500.0, 3.0)], 450.0) - 2.0).abs() < 1e-12);
        assert_eq!(piecewise(&[(400.0, 1.0), (500.0, 3.0)], 390.0), 0.0);
    }
}
