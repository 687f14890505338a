//! Spectra in an RGB renderer: how Mitsuba 3's RGB variants turn a spectrum
//! written in a scene (`<spectrum value="400:0.1, 500:0.5, …">`) into the
//! linear sRGB colour they render with, so that Prism renders such files as
//! Mitsuba's `scalar_rgb` does (`spectrum_list_to_srgb` in Mitsuba's
//! `src/core/spectrum.cpp`, called from its XML parser).
//!
//! The tables are the CIE 1931 2° colour-matching functions and the CIE D65
//! illuminant, every 5 nm from 360 to 830 nm (public CIE data; these are the
//! values Mitsuba 3.9 evaluates, read back through its `cie1931_xyz`); the
//! pbrt-v4 front end integrates its spectra against the same tables.

/// First and last wavelength of the tables, nm.
const CIE_MIN: f64 = 360.0;
const CIE_MAX: f64 = 830.0;
const CIE_SAMPLES: usize = 95;

/// Scales the CIE curves so that a unit spectrum has luminance 1 (Mitsuba's
/// `MI_CIE_Y_NORMALIZATION`: the integral of ȳ by its 1000-step sum).
pub(crate) const CIE_Y_NORMALIZATION: f64 = 1.0 / 106.750_259_399_414_06;
/// Scales D65 (relative to 100 at 560 nm) to luminance 1.
const CIE_D65_NORMALIZATION: f64 = 1.0 / 98.99741751876255;

/// x̄, ȳ, z̄ at 360, 365, …, 830 nm.
#[rustfmt::skip]
pub(crate) const CIE_XYZ: [[f32; 3]; CIE_SAMPLES] = [
    [0.0001299, 3.917e-6, 0.0006061],
    [0.0002321, 6.965e-6, 0.001086],
    [0.0004149, 1.239e-5, 0.001946],
    [0.0007416, 2.202e-5, 0.003486],
    [0.001368, 3.9e-5, 0.006450001],
    [0.002236, 6.4e-5, 0.01054999],
    [0.004243, 0.00012, 0.02005001],
    [0.00765, 0.000217, 0.03621],
    [0.01431, 0.000396, 0.06785001],
    [0.02319, 0.00064, 0.1102],
    [0.04351, 0.00121, 0.2074],
    [0.07763, 0.00218, 0.3713],
    [0.13438, 0.004, 0.6456],
    [0.21477, 0.0073, 1.0390501],
    [0.2839, 0.0116, 1.3856],
    [0.3285, 0.01684, 1.62296],
    [0.34828, 0.023, 1.74706],
    [0.34806, 0.0298, 1.7826],
    [0.3362, 0.038, 1.77211],
    [0.3187, 0.048, 1.7441],
    [0.2908, 0.06, 1.6692],
    [0.2511, 0.0739, 1.5281],
    [0.19536, 0.09098, 1.28764],
    [0.1421, 0.1126, 1.0419],
    [0.09564, 0.13902, 0.8129501],
    [0.05795001, 0.1693, 0.6162],
    [0.03201, 0.20802, 0.46518],
    [0.0147, 0.2586, 0.3533],
    [0.0049, 0.323, 0.272],
    [0.0024, 0.4073, 0.2123],
    [0.0093, 0.503, 0.1582],
    [0.0291, 0.6082, 0.1117],
    [0.06327, 0.71, 0.07824999],
    [0.1096, 0.7932, 0.05725001],
    [0.1655, 0.862, 0.04216],
    [0.2257499, 0.9148501, 0.02984],
    [0.2904, 0.954, 0.0203],
    [0.3597, 0.9803, 0.0134],
    [0.4334499, 0.9949501, 0.008749999],
    [0.5120501, 1.0, 0.005749999],
    [0.5945, 0.995, 0.0039],
    [0.6784, 0.9786, 0.002749999],
    [0.7621, 0.952, 0.0021],
    [0.8425, 0.9154, 0.0018],
    [0.9163, 0.87, 0.001650001],
    [0.9786, 0.8163, 0.0014],
    [1.0263, 0.757, 0.0011],
    [1.0567, 0.6949, 0.001],
    [1.0622, 0.631, 0.0008],
    [1.0456, 0.5668, 0.0006],
    [1.0026, 0.503, 0.00034],
    [0.9384, 0.4412, 0.00024],
    [0.8544499, 0.381, 0.00019],
    [0.7514, 0.321, 1e-4],
    [0.6424, 0.265, 4.999999e-5],
    [0.5419, 0.217, 3e-5],
    [0.4479, 0.175, 2e-5],
    [0.3608, 0.1382, 1e-5],
    [0.2835, 0.107, 0.0],
    [0.2187, 0.0816, 0.0],
    [0.1649, 0.061, 0.0],
    [0.1212, 0.04458, 0.0],
    [0.0874, 0.032, 0.0],
    [0.0636, 0.0232, 0.0],
    [0.04677, 0.017, 0.0],
    [0.0329, 0.01192, 0.0],
    [0.0227, 0.00821, 0.0],
    [0.01584, 0.005723, 0.0],
    [0.01135916, 0.004102, 0.0],
    [0.008110916, 0.002929, 0.0],
    [0.005790346, 0.002091, 0.0],
    [0.004109457, 0.001484, 0.0],
    [0.002899327, 0.001047, 0.0],
    [0.00204919, 0.00074, 0.0],
    [0.001439971, 0.00052, 0.0],
    [0.0009999493, 0.0003611, 0.0],
    [0.0006900786, 0.0002492, 0.0],
    [0.0004760213, 0.0001719, 0.0],
    [0.0003323011, 0.00012, 0.0],
    [0.0002348261, 8.48e-5, 0.0],
    [0.0001661505, 6e-5, 0.0],
    [0.000117413, 4.24e-5, 0.0],
    [8.307527e-5, 3e-5, 0.0],
    [5.870652e-5, 2.12e-5, 0.0],
    [4.150994e-5, 1.499e-5, 0.0],
    [2.935326e-5, 1.06e-5, 0.0],
    [2.067383e-5, 7.4657e-6, 0.0],
    [1.455977e-5, 5.2578e-6, 0.0],
    [1.025398e-5, 3.7029e-6, 0.0],
    [7.221456e-6, 2.6078e-6, 0.0],
    [5.085868e-6, 1.8366e-6, 0.0],
    [3.581652e-6, 1.2934e-6, 0.0],
    [2.522525e-6, 9.1093e-7, 0.0],
    [1.776509e-6, 6.4153e-7, 0.0],
    [1.251141e-6, 4.5181e-7, 0.0],
];

/// The D65 illuminant at 360, 365, …, 830 nm, 100 at 560 nm.
#[rustfmt::skip]
pub(crate) const D65: [f32; CIE_SAMPLES] = [
    46.6383, 49.3637, 52.0891, 51.0323, 49.9755, 52.3118, 54.6482,
    68.7015, 82.7549, 87.1204, 91.486, 92.4589, 93.4318, 90.057,
    86.6823, 95.7736, 104.865, 110.936, 117.008, 117.41, 117.812,
    116.336, 114.861, 115.392, 115.923, 112.367, 108.811, 109.082,
    109.354, 108.578, 107.802, 106.296, 104.79, 106.239, 107.689,
    106.047, 104.405, 104.225, 104.046, 102.023, 100.0, 98.1671,
    96.3342, 96.0611, 95.788, 92.2368, 88.6856, 89.3459, 90.0062,
    89.8026, 89.5991, 88.6489, 87.6987, 85.4936, 83.2886, 83.4939,
    83.6992, 81.863, 80.0268, 80.1207, 80.2146, 81.2462, 82.2778,
    80.281, 78.2842, 74.0027, 69.7213, 70.6652, 71.6091, 72.979,
    74.349, 67.9765, 61.604, 65.7448, 69.8856, 72.4863, 75.087,
    69.3398, 63.5927, 55.0054, 46.4182, 56.6118, 66.8054, 65.0941,
    63.3828, 63.8434, 64.304, 61.8779, 59.4519, 55.7054, 51.959,
    54.6998, 57.4406, 58.8765, 60.3125
];

/// Linear interpolation of a 5 nm table at `w` nm (0 outside the table).
fn lerp_table(w: f64, at: impl Fn(usize) -> f64) -> f64 {
    if !(CIE_MIN..=CIE_MAX).contains(&w) {
        return 0.0;
    }
    // In f32, as Mitsuba evaluates the tables.
    let t = ((w as f32 - CIE_MIN as f32) * ((CIE_SAMPLES - 1) as f32 / (CIE_MAX - CIE_MIN) as f32)) as f64;
    let i0 = (t as usize).min(CIE_SAMPLES - 2);
    let w1 = t - i0 as f64;
    (1.0 - w1) * at(i0) + w1 * at(i0 + 1)
}

fn cie_xyz(w: f64) -> [f64; 3] {
    [0, 1, 2].map(|c| lerp_table(w, |i| f64::from(CIE_XYZ[i][c])))
}

fn cie_d65(w: f64) -> f64 {
    lerp_table(w, |i| f64::from(D65[i])) * CIE_D65_NORMALIZATION
}

/// CIE XYZ → linear sRGB (Rec. 709 primaries, D65 white), Mitsuba's matrix.
pub(crate) fn xyz_to_srgb(xyz: [f64; 3]) -> [f64; 3] {
    const M: [[f64; 3]; 3] =
        [[3.240479, -1.537150, -0.498535], [-0.969256, 1.875991, 0.041556], [0.055648, -0.204043, 1.057311]];
    M.map(|r| r[0] * xyz[0] + r[1] * xyz[1] + r[2] * xyz[2])
}

/// A piecewise-linear spectrum (`wavelengths` increasing, nm) as linear
/// sRGB: integrated against the CIE curves in 1000 steps over 360–830 nm
/// (zero outside the given range), times D65 when `d65` (a reflectance, so
/// that it renders under white light as in a spectral render), converted to
/// sRGB; negative channels are clamped to 0, and to at most 1 when `bounded`.
/// Values are already scaled by [`CIE_Y_NORMALIZATION`] by the caller where
/// Mitsuba scales them.
pub(crate) fn list_to_srgb(wavelengths: &[f64], values: &[f64], bounded: bool, d65: bool) -> [f64; 3] {
    let (Some(&first), Some(&last)) = (wavelengths.first(), wavelengths.last()) else { return [0.0; 3] };
    let mut xyz = [0.0f64; 3];
    const STEPS: usize = 1000;
    for i in 0..STEPS {
        let w = CIE_MIN + (i as f64 / (STEPS - 1) as f64) * (CIE_MAX - CIE_MIN);
        if w < first || w > last {
            continue;
        }
        // The last interval whose start is at or below w.
        let n = wavelengths.len();
        let v = if n < 2 {
            values[0]
        } else {
            let k = wavelengths.partition_point(|&x| x <= w).saturating_sub(1).min(n - 2);
            let (w0, w1, v0, v1) = (wavelengths[k], wavelengths[k + 1], values[k], values[k + 1]);
            ((w - w1) * v0 + (w0 - w) * v1) / (w0 - w1)
        };
        let s = v * if d65 { cie_d65(w) } else { 1.0 };
        let c = cie_xyz(w);
        for j in 0..3 {
            xyz[j] += c[j] * s;
        }
    }
    let xyz = xyz.map(|x| x * (CIE_MAX - CIE_MIN) / STEPS as f64);
    xyz_to_srgb(xyz).map(|c| if bounded { c.clamp(0.0, 1.0) } else { c.max(0.0) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_constant_reflectance_stays_grey() {
        // Mitsuba: a flat reflectance of 0.78 over 400–700 nm, times D65.
        let v: Vec<f64> = [0.78; 4].iter().map(|v| v * CIE_Y_NORMALIZATION).collect();
        let c = list_to_srgb(&[400.0, 500.0, 600.0, 700.0], &v, true, true);
        for ch in c {
            assert!((ch - 0.78).abs() < 0.03, "{c:?}");
        }
    }

    #[test]
    fn the_y_normalisation_gives_a_flat_spectrum_luminance_one() {
        let v = [CIE_Y_NORMALIZATION; 2];
        let xyz_y: f64 = {
            let c = list_to_srgb(&[360.0, 830.0], &v, false, false);
            0.212671 * c[0] + 0.715160 * c[1] + 0.072169 * c[2]
        };
        assert!((xyz_y - 1.0).abs() < 1e-3, "{xyz_y}");
    }
}

#[cfg(test)]
mod mitsuba_values {
    use super::*;

    /// The colours Mitsuba 3.9.1's `scalar_rgb` gives the spectra of its
    /// `bsdf_spheres` test scenes (read back with `mi.traverse`).
    #[test]
    fn spectra_convert_as_mitsuba_converts_them() {
        let w = [400.0, 500.0, 600.0, 700.0];
        let scaled = |v: [f64; 4]| v.map(|x| x * CIE_Y_NORMALIZATION);
        let emitter = list_to_srgb(&w, &scaled([0.0, 8.0, 15.6, 18.4]), false, false);
        let reflectance = list_to_srgb(&w, &scaled([0.78; 4]), true, true);
        for (got, want) in emitter.iter().zip([20.7108, 10.8546, 2.77115]) {
            assert!((got - want).abs() < 1e-4 * want, "{emitter:?}");
        }
        for (got, want) in reflectance.iter().zip([0.776367, 0.77981, 0.776029]) {
            assert!((got - want).abs() < 1e-5, "{reflectance:?}");
        }
    }
}
