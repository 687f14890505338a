//! Colour spaces of the metrics: sRGB, CIE XYZ (D65), the opponent space
//! YCxCz and CIE L\*a\*b\*, in `f32` as NVIDIA's FLIP computes them.

/// The D65 white point in XYZ.
pub(crate) const WHITE: [f32; 3] = [0.950_428_55, 1.0, 1.088_900_4];

pub use prism::image::{linear_to_srgb, srgb_to_linear};

/// Linear sRGB to CIE XYZ (D65).
pub fn linear_rgb_to_xyz(c: [f32; 3]) -> [f32; 3] {
    const M: [[f32; 3]; 3] = [
        [10_135_552.0 / 24_577_794.0, 8_788_810.0 / 24_577_794.0, 4_435_075.0 / 24_577_794.0],
        [2_613_072.0 / 12_288_897.0, 8_788_810.0 / 12_288_897.0, 887_015.0 / 12_288_897.0],
        [1_425_312.0 / 73_733_382.0, 8_788_810.0 / 73_733_382.0, 70_074_185.0 / 73_733_382.0],
    ];
    mul(&M, c)
}

/// CIE XYZ (D65) to linear sRGB, the inverse of [`linear_rgb_to_xyz`].
pub fn xyz_to_linear_rgb(c: [f32; 3]) -> [f32; 3] {
    const M: [[f32; 3]; 3] = [
        [3.241_003_3, -1.537_398_9, -0.498_615_86],
        [-0.969_224_33, 1.875_930_1, 0.041_554_224],
        [0.055_639_423, -0.204_011_2, 1.057_148_9],
    ];
    mul(&M, c)
}

fn mul(m: &[[f32; 3]; 3], c: [f32; 3]) -> [f32; 3] {
    m.map(|row| row[0] * c[0] + row[1] * c[1] + row[2] * c[2])
}

/// XYZ to the opponent space YCxCz (a linearised L\*a\*b\*).
pub fn xyz_to_ycxcz(c: [f32; 3]) -> [f32; 3] {
    let [x, y, z] = [c[0] / WHITE[0], c[1] / WHITE[1], c[2] / WHITE[2]];
    [116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)]
}

/// The inverse of [`xyz_to_ycxcz`].
pub fn ycxcz_to_xyz(c: [f32; 3]) -> [f32; 3] {
    let y = (c[0] + 16.0) / 116.0;
    let x = y + c[1] / 500.0;
    let z = y - c[2] / 200.0;
    [x * WHITE[0], y * WHITE[1], z * WHITE[2]]
}

/// XYZ to CIE L\*a\*b\* (D65).
pub fn xyz_to_lab(c: [f32; 3]) -> [f32; 3] {
    const DELTA: f32 = 6.0 / 29.0;
    let f = |v: f32| if v > DELTA * DELTA * DELTA { v.cbrt() } else { v / (3.0 * DELTA * DELTA) + 4.0 / 29.0 };
    let [x, y, z] = [f(c[0] / WHITE[0]), f(c[1] / WHITE[1]), f(c[2] / WHITE[2])];
    [116.0 * y - 16.0, 500.0 * (x - y), 200.0 * (y - z)]
}

/// The inverse of [`xyz_to_lab`].
pub fn lab_to_xyz(c: [f32; 3]) -> [f32; 3] {
    const DELTA: f32 = 6.0 / 29.0;
    let y = (c[0] + 16.0) / 116.0;
    let f = |v: f32| if v > DELTA { v * v * v } else { 3.0 * DELTA * DELTA * (v - 4.0 / 29.0) };
    [f(y + c[1] / 500.0) * WHITE[0], f(y) * WHITE[1], f(y - c[2] / 200.0) * WHITE[2]]
}

/// CIE L\*a\*b\* (D65) of an 8-bit sRGB pixel: what the golden tests'
/// colour difference ΔE\*ab measures in.
pub fn srgb8_to_lab(rgb: [u8; 3]) -> [f32; 3] {
    xyz_to_lab(linear_rgb_to_xyz(rgb.map(|v| srgb_to_linear(f32::from(v) / 255.0))))
}

/// The CIE 1976 colour difference ΔE\*ab of two 8-bit sRGB pixels: their
/// Euclidean distance in L\*a\*b\* (2.3 is about one just noticeable difference).
pub fn delta_e(a: [u8; 3], b: [u8; 3]) -> f32 {
    let (a, b) = (srgb8_to_lab(a), srgb8_to_lab(b));
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn delta_e_has_the_known_values() {
        let close = |a: f32, b: f32| (a - b).abs() < 0.05;
        assert_eq!(delta_e([10, 200, 30], [10, 200, 30]), 0.0);
        let white = srgb8_to_lab([255, 255, 255]);
        assert!(close(white[0], 100.0) && close(white[1], 0.0) && close(white[2], 0.0), "{white:?}");
        assert!(close(delta_e([0, 0, 0], [255, 255, 255]), 100.0));
        // Pure sRGB red is L* 53.24, a* 80.09, b* 67.20.
        let red = srgb8_to_lab([255, 0, 0]);
        assert!(close(red[0], 53.24) && close(red[1], 80.09) && close(red[2], 67.20), "{red:?}");
        // One 8-bit step of mid grey is well under a just noticeable difference.
        let step = delta_e([128, 128, 128], [129, 129, 129]);
        assert!(step > 0.2 && step < 0.5, "{step}");
    }
}
