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
    for (i, row) in CIE.iter().enumerate() {
        let l = 360.0 + 5.0 * i as f64;
        // The trapezoid rule: the end samples weigh half.
        let w = if i == 0 || i == CIE.len() - 1 { 0.5 } else { 1.0 };
        let d65 = row[3] as f64;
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

/// CIE 1931 2° colour-matching functions x̄, ȳ, z̄ and the CIE D65 illuminant
/// (relative), every 5 nm from 360 nm to 830 nm (the CIE's tabulated values).
#[rustfmt::skip]
const CIE: [[f32; 4]; 95] = [
    [0.0001299, 3.917e-06, 0.0006061, 46.6383], // 360
    [0.0002321, 6.965e-06, 0.001086, 49.3637], // 365
    [0.0004149, 1.239e-05, 0.001946, 52.0891], // 370
    [0.0007416, 2.202e-05, 0.003486, 51.0323], // 375
    [0.001368, 3.9e-05, 0.00645, 49.9755], // 380
    [0.002236, 6.4e-05, 0.01055, 52.3118], // 385
    [0.004243, 0.00012, 0.02005, 54.6482], // 390
    [0.00765, 0.000217, 0.03621, 68.7015], // 395
    [0.01431, 0.000396, 0.06785, 82.7549], // 400
    [0.02319, 0.00064, 0.1102, 87.1204], // 405
    [0.04351, 0.00121, 0.2074, 91.486], // 410
    [0.07763, 0.00218, 0.3713, 92.4589], // 415
    [0.13438, 0.004, 0.6456, 93.4318], // 420
    [0.21477, 0.0073, 1.03905, 90.057], // 425
    [0.2839, 0.0116, 1.3856, 86.6823], // 430
    [0.3285, 0.01684, 1.62296, 95.7736], // 435
    [0.34828, 0.023, 1.74706, 104.865], // 440
    [0.34806, 0.0298, 1.7826, 110.936], // 445
    [0.3362, 0.038, 1.77211, 117.008], // 450
    [0.3187, 0.048, 1.7441, 117.41], // 455
    [0.2908, 0.06, 1.6692, 117.812], // 460
    [0.2511, 0.0739, 1.5281, 116.336], // 465
    [0.19536, 0.09098, 1.28764, 114.861], // 470
    [0.1421, 0.1126, 1.0419, 115.392], // 475
    [0.09564, 0.13902, 0.81295, 115.923], // 480
    [0.05795, 0.1693, 0.6162, 112.367], // 485
    [0.03201, 0.20802, 0.46518, 108.811], // 490
    [0.0147, 0.2586, 0.3533, 109.082], // 495
    [0.0049, 0.323, 0.272, 109.354], // 500
    [0.0024, 0.4073, 0.2123, 108.578], // 505
    [0.0093, 0.503, 0.1582, 107.802], // 510
    [0.0291, 0.6082, 0.1117, 106.296], // 515
    [0.06327, 0.71, 0.07825, 104.79], // 520
    [0.1096, 0.7932, 0.05725, 106.239], // 525
    [0.1655, 0.862, 0.04216, 107.689], // 530
    [0.22575, 0.91485, 0.02984, 106.047], // 535
    [0.2904, 0.954, 0.0203, 104.405], // 540
    [0.3597, 0.9803, 0.0134, 104.225], // 545
    [0.43345, 0.99495, 0.00875, 104.046], // 550
    [0.51205, 1.0, 0.00575, 102.023], // 555
    [0.5945, 0.995, 0.0039, 100.0], // 560
    [0.6784, 0.9786, 0.00275, 98.1671], // 565
    [0.7621, 0.952, 0.0021, 96.3342], // 570
    [0.8425, 0.9154, 0.0018, 96.0611], // 575
    [0.9163, 0.87, 0.00165, 95.788], // 580
    [0.9786, 0.8163, 0.0014, 92.2368], // 585
    [1.0263, 0.757, 0.0011, 88.6856], // 590
    [1.0567, 0.6949, 0.001, 89.3459], // 595
    [1.0622, 0.631, 0.0008, 90.0062], // 600
    [1.0456, 0.5668, 0.0006, 89.8026], // 605
    [1.0026, 0.503, 0.00034, 89.5991], // 610
    [0.9384, 0.4412, 0.00024, 88.6489], // 615
    [0.85445, 0.381, 0.00019, 87.6987], // 620
    [0.7514, 0.321, 0.0001, 85.4936], // 625
    [0.6424, 0.265, 5e-05, 83.2886], // 630
    [0.5419, 0.217, 3e-05, 83.4939], // 635
    [0.4479, 0.175, 2e-05, 83.6992], // 640
    [0.3608, 0.1382, 1e-05, 81.863], // 645
    [0.2835, 0.107, 0.0, 80.0268], // 650
    [0.2187, 0.0816, 0.0, 80.1207], // 655
    [0.1649, 0.061, 0.0, 80.2146], // 660
    [0.1212, 0.04458, 0.0, 81.2462], // 665
    [0.0874, 0.032, 0.0, 82.2778], // 670
    [0.0636, 0.0232, 0.0, 80.281], // 675
    [0.04677, 0.017, 0.0, 78.2842], // 680
    [0.0329, 0.01192, 0.0, 74.0027], // 685
    [0.0227, 0.00821, 0.0, 69.7213], // 690
    [0.01584, 0.005723, 0.0, 70.6652], // 695
    [0.0113592, 0.004102, 0.0, 71.6091], // 700
    [0.00811092, 0.002929, 0.0, 72.979], // 705
    [0.00579035, 0.002091, 0.0, 74.349], // 710
    [0.00410946, 0.001484, 0.0, 67.9765], // 715
    [0.00289933, 0.001047, 0.0, 61.604], // 720
    [0.00204919, 0.00074, 0.0, 65.7448], // 725
    [0.00143997, 0.00052, 0.0, 69.8856], // 730
    [0.000999949, 0.0003611, 0.0, 72.4863], // 735
    [0.000690079, 0.0002492, 0.0, 75.087], // 740
    [0.000476021, 0.0001719, 0.0, 69.3398], // 745
    [0.000332301, 0.00012, 0.0, 63.5927], // 750
    [0.000234826, 8.48e-05, 0.0, 55.0054], // 755
    [0.000166151, 6e-05, 0.0, 46.4182], // 760
    [0.000117413, 4.24e-05, 0.0, 56.6118], // 765
    [8.30753e-05, 3e-05, 0.0, 66.8054], // 770
    [5.87065e-05, 2.12e-05, 0.0, 65.0941], // 775
    [4.15099e-05, 1.499e-05, 0.0, 63.3828], // 780
    [2.93533e-05, 1.06e-05, 0.0, 63.8434], // 785
    [2.06738e-05, 7.4657e-06, 0.0, 64.304], // 790
    [1.45598e-05, 5.2578e-06, 0.0, 61.8779], // 795
    [1.0254e-05, 3.7029e-06, 0.0, 59.4519], // 800
    [7.22146e-06, 2.6078e-06, 0.0, 55.7054], // 805
    [5.08587e-06, 1.8366e-06, 0.0, 51.959], // 810
    [3.58165e-06, 1.2934e-06, 0.0, 54.6998], // 815
    [2.52253e-06, 9.1093e-07, 0.0, 57.4406], // 820
    [1.77651e-06, 6.4153e-07, 0.0, 58.8765], // 825
    [1.25114e-06, 4.5181e-07, 0.0, 60.3125], // 830
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn d65_is_white_and_blackbodies_have_luminance_one() {
        let d65 = project(|l| CIE[((l - 360.0) / 5.0).round() as usize][3] as f64, Use::Illuminant);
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
