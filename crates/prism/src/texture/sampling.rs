//! How an image texture is read: wrap modes per axis, the texel filter for
//! magnification and minification, the mip pyramid and the level a
//! footprint chooses, the uv set and an affine uv transform (glTF's
//! `sampler` and `KHR_texture_transform`, Mitsuba's bitmap `filter_type`
//! and `wrap_mode`).
//!
//! A lookup knows the width of the ray's footprint in uv (0 where it is not
//! known: the finest level). Measured in texels of the base image, its
//! base-2 logarithm is the level λ: λ ≤ 0 magnifies (the `mag` filter on the
//! base image), λ > 0 minifies (the `min` filter, on level ⌊λ⌉ or between
//! ⌊λ⌋ and ⌊λ⌋ + 1 with a `mip` filter: trilinear for linear–linear).

use super::ImageTexture;
use crate::math::Affine2;
use crate::math::{Color, Vec2};
use glam::DVec3;

/// What a coordinate outside `[0, 1]` reads.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// The image tiles (glTF `REPEAT`).
    #[default]
    Repeat,
    /// The image tiles, every other copy mirrored (glTF `MIRRORED_REPEAT`).
    Mirror,
    /// The edge texels extend (glTF `CLAMP_TO_EDGE`).
    Clamp,
}

/// How the texels around a point are combined (within a level, or between
/// two levels of the pyramid).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TexelFilter {
    /// The one texel (level) the point falls in.
    Nearest,
    /// Linear interpolation of the two nearest texels (levels) on each axis.
    #[default]
    Linear,
}

/// How an image texture is sampled. The default is what Prism always did:
/// repeat on both axes, bilinear, no mipmapping, the first uv set, no
/// transform.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImageSampler {
    /// Wrapping along u and along v.
    pub wrap: [Wrap; 2],
    /// The filter where a texel covers more than the footprint.
    pub mag: TexelFilter,
    /// The filter within a level where the footprint covers more than a texel.
    pub min: TexelFilter,
    /// How levels of the mip pyramid are chosen; `None`: the base image
    /// alone (no pyramid is built).
    pub mip: Option<TexelFilter>,
    /// Which uv set the texture reads: 0 the shape's uvs, 1 a mesh's second
    /// set (its `uv1` attribute; the first set where it has none).
    pub uv_set: u8,
    /// Applied to the uv (after [`crate::Texture::Image`]'s `scale`), in
    /// Prism's uv space (v up).
    pub transform: Affine2,
}

impl Default for ImageSampler {
    fn default() -> Self {
        Self {
            wrap: [Wrap::Repeat; 2],
            mag: TexelFilter::Linear,
            min: TexelFilter::Linear,
            mip: None,
            uv_set: 0,
            transform: Affine2::IDENTITY,
        }
    }
}

/// The name of the mesh attribute that holds a mesh's second uv set.
pub const UV1: &str = "uv1";

impl Wrap {
    /// The continuous coordinate in texels along an axis of `n` texels.
    #[inline]
    fn coord(self, t: f32, n: usize) -> f32 {
        let t = match self {
            Wrap::Repeat => t.rem_euclid(1.0),
            Wrap::Mirror => t.rem_euclid(2.0),
            Wrap::Clamp => t.clamp(0.0, 1.0),
        };
        t * n as f32
    }

    /// Texel `i` of an axis of `n` texels, wrapped into `0..n`.
    #[inline]
    fn index(self, i: isize, n: usize) -> usize {
        let n = n as isize;
        let i = match self {
            Wrap::Repeat => i.rem_euclid(n),
            Wrap::Mirror => {
                let m = i.rem_euclid(2 * n);
                if m >= n { 2 * n - 1 - m } else { m }
            }
            Wrap::Clamp => i.clamp(0, n - 1),
        };
        i as usize
    }
}

impl ImageTexture {
    /// The texel at column `x`, row `y` (rows down the image), wrapped.
    #[inline]
    fn texel(&self, x: isize, y: isize, wrap: [Wrap; 2]) -> Color {
        let (w, h) = (self.width as usize, self.height as usize);
        self.pixel(wrap[1].index(y, h) * w + wrap[0].index(x, w))
    }

    /// The four texels around `uv` (`v = 0` the bottom row) in the order
    /// (x0, y0), (x1, y0), (x0, y1), (x1, y1) with rows counted down the
    /// image, and the point's fractions `(fx, fy)` between them.
    #[inline]
    pub(super) fn cell_wrapped(&self, uv: Vec2, wrap: [Wrap; 2]) -> ([Color; 4], f32, f32) {
        let x = wrap[0].coord(uv.x, self.width as usize) - 0.5;
        let y = wrap[1].coord(1.0 - uv.y, self.height as usize) - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (xi, yi) = (x0 as isize, y0 as isize);
        let px = |dx: isize, dy: isize| self.texel(xi + dx, yi + dy, wrap);
        ([px(0, 0), px(1, 0), px(0, 1), px(1, 1)], x - x0, y - y0)
    }

    /// The image at `uv` through `filter`, wrapped as `wrap` says.
    #[inline]
    pub fn sample(&self, uv: Vec2, filter: TexelFilter, wrap: [Wrap; 2]) -> Color {
        match filter {
            TexelFilter::Nearest => {
                let x = wrap[0].coord(uv.x, self.width as usize).floor() as isize;
                let y = wrap[1].coord(1.0 - uv.y, self.height as usize).floor() as isize;
                self.texel(x, y, wrap)
            }
            TexelFilter::Linear => {
                let ([c00, c10, c01, c11], fx, fy) = self.cell_wrapped(uv, wrap);
                c00.lerp(c10, fx).lerp(c01.lerp(c11, fx), fy)
            }
        }
    }

    /// The coarser levels of the mip pyramid, each half the size of the one
    /// before on each axis (rounded down, at least 1) down to 1 × 1, each
    /// texel the exact box-filtered mean of the area it covers in the level
    /// before (an odd size's texels straddle source texels, weighted by
    /// their overlap), so every level keeps the image's mean.
    pub fn pyramid(&self) -> Vec<ImageTexture> {
        let mut levels: Vec<ImageTexture> = Vec::new();
        loop {
            let prev = levels.last().unwrap_or(self);
            if prev.width == 1 && prev.height == 1 {
                return levels;
            }
            let next = prev.halved();
            levels.push(next);
        }
    }

    /// The next level of [`ImageTexture::pyramid`].
    fn halved(&self) -> ImageTexture {
        let (w, h) = (self.width as usize, self.height as usize);
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        if w % 2 == 0 && h % 2 == 0 {
            // Each texel the mean of a 2×2 block: the same values as the
            // general filter below (four f32 sum exactly in f64), without
            // its weights, for the sizes nearly every texture has.
            let px = |x: usize, y: usize| self.pixel(y * w + x).as_dvec3();
            let pixels = (0..nh)
                .flat_map(|y| (0..nw).map(move |x| (x, y)))
                .map(|(x, y)| {
                    let sum = px(2 * x, 2 * y) + px(2 * x + 1, 2 * y) + px(2 * x, 2 * y + 1) + px(2 * x + 1, 2 * y + 1);
                    (sum * 0.25).as_vec3a()
                })
                .collect();
            return ImageTexture::new(nw as u32, nh as u32, pixels);
        }
        let src: Vec<DVec3> = self.pixels().map(|c| c.as_dvec3()).collect();
        // Along x, then along y: the box filter is separable.
        let rows = box_axis(&src, w, h, nw, Layout { step: 1, line: w }, Layout { step: 1, line: nw });
        let cols = box_axis(&rows, h, nw, nh, Layout { step: nw, line: 1 }, Layout { step: nw, line: 1 });
        ImageTexture::new(nw as u32, nh as u32, cols.iter().map(|c| c.as_vec3a()).collect())
    }
}

/// Where texel `i` of line `l` lies in a buffer: at `l·line + i·step`.
#[derive(Clone, Copy)]
struct Layout {
    step: usize,
    line: usize,
}

/// Box-filters `lines` lines of `n` texels of `src` (laid out as `from`)
/// down to `m` texels each (laid out as `to`).
fn box_axis(src: &[DVec3], n: usize, lines: usize, m: usize, from: Layout, to: Layout) -> Vec<DVec3> {
    let s = n as f64 / m as f64;
    let mut out = vec![DVec3::ZERO; m * lines];
    for l in 0..lines {
        for j in 0..m {
            let (a, b) = (j as f64 * s, (j + 1) as f64 * s);
            let mut sum = DVec3::ZERO;
            for i in a.floor() as usize..(b.ceil() as usize).min(n) {
                let weight = (b.min(i as f64 + 1.0) - a.max(i as f64)).max(0.0);
                sum += src[l * from.line + i * from.step] * weight;
            }
            out[l * to.line + j * to.step] = sum / s;
        }
    }
    out
}

/// The image `base` with its pyramid `levels` at `uv`, for a footprint
/// `width` wide in uv (0: unknown, the base image), sampled as `s` says.
#[inline]
pub(super) fn filtered(base: &ImageTexture, levels: &[ImageTexture], s: &ImageSampler, uv: Vec2, width: f32) -> Color {
    let texels = width * base.width.max(base.height) as f32;
    if !(texels > 1.0) {
        return base.sample(uv, s.mag, s.wrap);
    }
    let Some(between) = s.mip.filter(|_| !levels.is_empty()) else {
        return base.sample(uv, s.min, s.wrap);
    };
    let level = |i: usize| if i == 0 { base } else { &levels[(i - 1).min(levels.len() - 1)] };
    let lambda = texels.log2().min(levels.len() as f32);
    match between {
        TexelFilter::Nearest => level((lambda + 0.5) as usize).sample(uv, s.min, s.wrap),
        TexelFilter::Linear => {
            let l0 = lambda.floor();
            let f = lambda - l0;
            let c0 = level(l0 as usize).sample(uv, s.min, s.wrap);
            if f == 0.0 {
                return c0;
            }
            c0.lerp(level(l0 as usize + 1).sample(uv, s.min, s.wrap), f)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Texture;
    use crate::math::Vec3;

    /// A `w × h` image of grey values `f(x, y)` (rows down).
    fn grey(w: u32, h: u32, f: impl Fn(u32, u32) -> f32) -> ImageTexture {
        let pixels = (0..h).flat_map(|y| (0..w).map(move |x| (x, y))).map(|(x, y)| Vec3::splat(f(x, y))).collect();
        ImageTexture::new(w, h, pixels)
    }

    /// Texels 0, 1, 2, 3 along u.
    fn ramp() -> ImageTexture {
        grey(4, 1, |x, _| x as f32)
    }

    fn at(img: &ImageTexture, u: f32, filter: TexelFilter, wrap: Wrap) -> f32 {
        img.sample(Vec2::new(u, 0.5), filter, [wrap, Wrap::Repeat]).x
    }

    /// Outside [0, 1], repeat tiles, mirror reflects every other tile,
    /// clamp holds the edge texel.
    #[test]
    fn each_wrap_mode_reads_its_texel_outside_the_unit_square() {
        let img = ramp();
        let n = TexelFilter::Nearest;
        // u = 1.125 is texel 4.5 (0.5 into the next tile); u = −0.125 is texel −0.5.
        assert_eq!([1.125, -0.125, 2.375].map(|u| at(&img, u, n, Wrap::Repeat)), [0.0, 3.0, 1.0]);
        assert_eq!([1.125, -0.125, 2.375].map(|u| at(&img, u, n, Wrap::Mirror)), [3.0, 0.0, 1.0]);
        assert_eq!([1.125, -0.125, 2.375].map(|u| at(&img, u, n, Wrap::Clamp)), [3.0, 0.0, 3.0]);
        // Mirror's second tile runs backwards: u = 1.625 is texel 6.5 → 1.
        assert_eq!(at(&img, 1.625, n, Wrap::Mirror), 1.0);
        // v wraps the same way, down the rows: 1 × 2 texels, top row 1.
        let col = grey(1, 2, |_, y| if y == 0 { 1.0 } else { 0.0 });
        let v = |v: f32, w: Wrap| col.sample(Vec2::new(0.5, v), n, [Wrap::Repeat, w]).x;
        assert_eq!(
            [v(0.75, Wrap::Repeat), v(1.25, Wrap::Repeat), v(1.25, Wrap::Mirror), v(1.25, Wrap::Clamp)],
            [1.0, 0.0, 1.0, 1.0]
        );
    }

    /// Nearest reads the texel the point is in; linear interpolates the two
    /// texel centres around it, the edge one held under clamp and the
    /// opposite edge's under repeat.
    #[test]
    fn nearest_and_linear_at_known_texels() {
        let img = ramp();
        // u = 0.3 is texel coordinate 1.2: in texel 1, 0.7 of the way from centre 0 to centre 1.
        assert_eq!(at(&img, 0.3, TexelFilter::Nearest, Wrap::Repeat), 1.0);
        assert!((at(&img, 0.3, TexelFilter::Linear, Wrap::Repeat) - 0.7).abs() < 1e-6);
        // u = 0.05 is 0.2: 0.3 before texel 0's centre.
        assert_eq!(at(&img, 0.05, TexelFilter::Linear, Wrap::Clamp), 0.0);
        assert!((at(&img, 0.05, TexelFilter::Linear, Wrap::Repeat) - 0.3 * 3.0).abs() < 1e-6);
        assert!((at(&img, 0.05, TexelFilter::Linear, Wrap::Mirror) - 0.0).abs() < 1e-6);
        // At a centre both agree.
        assert_eq!(at(&img, 0.625, TexelFilter::Linear, Wrap::Repeat), 2.0);
    }

    /// Each level halves each side (rounding down) to 1 × 1; every texel is
    /// the box mean of what it covers, straddled texels weighted by overlap,
    /// so every level keeps the image's mean.
    #[test]
    fn the_pyramid_is_box_filtered_at_any_size() {
        let img = grey(4, 4, |x, y| (x + 4 * y) as f32);
        let levels = img.pyramid();
        assert_eq!(levels.iter().map(|l| (l.width, l.height)).collect::<Vec<_>>(), [(2, 2), (1, 1)]);
        assert_eq!(levels[0].pixel(0).x, (0.0 + 1.0 + 4.0 + 5.0) / 4.0);
        assert_eq!(levels[1].pixel(0).x, 7.5);
        // 5 texels to 2: each covers 2.5 of them.
        let odd = grey(5, 1, |x, _| [1.0, 2.0, 4.0, 8.0, 16.0][x as usize]);
        let l = &odd.pyramid()[0];
        assert_eq!((l.width, l.height), (2, 1));
        assert!((l.pixel(0).x - (1.0 + 2.0 + 0.5 * 4.0) / 2.5).abs() < 1e-6);
        assert!((l.pixel(1).x - (0.5 * 4.0 + 8.0 + 16.0) / 2.5).abs() < 1e-6);
        let mean = |i: &ImageTexture| i.pixels().map(|c| f64::from(c.x)).sum::<f64>() / i.pixels().len() as f64;
        for (w, h) in [(5, 3), (7, 1), (1, 9), (6, 10), (33, 17)] {
            let img = grey(w, h, |x, y| ((x * 7 + y * 13) % 11) as f32 / 10.0);
            let levels = img.pyramid();
            let last = levels.last().unwrap();
            assert_eq!((last.width, last.height), (1, 1), "{w}×{h}");
            assert_eq!(levels.len() as u32, 32 - w.max(h).leading_zeros() - 1, "{w}×{h}");
            for l in &levels {
                assert!((mean(l) - mean(&img)).abs() < 1e-6, "{w}×{h} level {}×{}", l.width, l.height);
            }
        }
        assert!(grey(1, 1, |_, _| 1.0).pyramid().is_empty());
        // Even sizes take the 2×2 mean: the general filter's values, bit for bit.
        let img = grey(6, 4, |x, y| ((x * 7 + y * 13) % 11) as f32 / 3.0 + 0.1);
        let src: Vec<DVec3> = img.pixels().map(|c| c.as_dvec3()).collect();
        let rows = box_axis(&src, 6, 4, 3, Layout { step: 1, line: 6 }, Layout { step: 1, line: 3 });
        let cols = box_axis(&rows, 4, 3, 2, Layout { step: 3, line: 1 }, Layout { step: 3, line: 1 });
        let general: Vec<Color> = cols.iter().map(|c| c.as_vec3a()).collect();
        assert_eq!(img.pyramid()[0].pixels().collect::<Vec<_>>(), general);
    }

    /// An image kept as bytes reads each byte through its table, grey ones
    /// on all three channels, and samples and mipmaps to the same bits as
    /// the same values stored as `f32`.
    #[test]
    fn byte_images_read_through_their_table_as_f32_images_do() {
        let table: [f32; 256] = std::array::from_fn(|b| (b as f32 / 255.0).powf(2.2));
        let (w, h) = (6u32, 4u32);
        let bytes: Vec<u8> = (0..w * h * 3).map(|i| (i * 37 % 256) as u8).collect();
        let rgb = ImageTexture::from_bytes(w, h, 3, bytes.clone(), table);
        let floats: Vec<Color> = bytes
            .chunks(3)
            .map(|b| Color::new(table[b[0] as usize], table[b[1] as usize], table[b[2] as usize]))
            .collect();
        let f32s = ImageTexture::new(w, h, floats.clone());
        assert_eq!(rgb.pixels().collect::<Vec<_>>(), floats);
        assert_eq!(rgb.pyramid(), f32s.pyramid());
        let s = ImageSampler { mip: Some(TexelFilter::Linear), ..ImageSampler::default() };
        for (uv, width) in [(Vec2::new(0.3, 0.7), 0.0), (Vec2::new(0.61, 0.12), 0.4), (Vec2::new(1.4, -0.2), 0.05)] {
            assert_eq!(filtered(&rgb, &rgb.pyramid(), &s, uv, width), filtered(&f32s, &f32s.pyramid(), &s, uv, width));
        }
        let grey = ImageTexture::from_bytes(2, 1, 1, vec![0, 200], table);
        assert_eq!(grey.pixel(1), Color::splat(table[200]));
    }

    /// The level is log₂ of the footprint in base texels: one texel or less
    /// magnifies, 2^k texels reads level k alone, between two powers
    /// trilinear interpolates, nearest-mip rounds.
    #[test]
    fn the_footprint_chooses_the_level() {
        // A one-texel checker: every level past the base is exactly its mean.
        let img = grey(8, 8, |x, y| ((x + y) % 2) as f32);
        let levels = img.pyramid();
        let tri = ImageSampler { mip: Some(TexelFilter::Linear), ..ImageSampler::default() };
        let uv = Vec2::new(0.5 / 8.0, 1.0 - 0.5 / 8.0); // the centre of the top-left texel (0)
        let f = |s: &ImageSampler, texels: f32| filtered(&img, &levels, s, uv, texels / 8.0).x;
        assert_eq!(f(&tri, 0.0), 0.0);
        assert_eq!(f(&tri, 1.0), 0.0);
        assert_eq!(f(&tri, 2.0), 0.5);
        assert_eq!(f(&tri, 64.0), 0.5);
        assert!((f(&tri, 2f32.sqrt()) - 0.25).abs() < 1e-6, "halfway from level 0 to 1");
        let near = ImageSampler { mip: Some(TexelFilter::Nearest), ..tri };
        assert_eq!(f(&near, 2f32.powf(0.4)), 0.0);
        assert_eq!(f(&near, 2f32.powf(0.6)), 0.5);
        // Without mipmapping a minified lookup stays on the base image (its
        // min filter), as before.
        let flat = ImageSampler::default();
        assert_eq!(f(&flat, 64.0), 0.0);
        let t = Texture::image(img.clone(), Vec3::ONE, Vec2::ONE, tri);
        assert_eq!(t.eval_filtered(uv, Vec3::ZERO, 4.0 / 8.0), Vec3::splat(0.5));
        assert_eq!(t.eval(uv, Vec3::ZERO), Vec3::ZERO);
    }

    /// The transform maps the uv before the lookup: an offset of half the
    /// image, a quarter turn, a scale, each checked at one texel of a 2 × 2
    /// image whose texels are 0, 1 (top row) and 2, 3.
    #[test]
    fn the_transform_moves_a_known_texel() {
        let img = grey(2, 2, |x, y| (x + 2 * y) as f32);
        let nearest = ImageSampler { mag: TexelFilter::Nearest, ..ImageSampler::default() };
        let at = |transform: Affine2, uv: Vec2| {
            Texture::image(img.clone(), Vec3::ONE, Vec2::ONE, ImageSampler { transform, ..nearest })
                .eval(uv, Vec3::ZERO)
                .x
        };
        // (0.25, 0.25) is the bottom-left texel, 2.
        let p = Vec2::new(0.25, 0.25);
        assert_eq!(at(Affine2::IDENTITY, p), 2.0);
        assert_eq!(at(Affine2::from_translation(Vec2::new(0.5, 0.0)), p), 3.0);
        assert_eq!(at(Affine2::from_translation(Vec2::new(0.0, 0.5)), p), 0.0);
        // A quarter turn counter-clockwise about (0.5, 0.5) takes (0.25, 0.25) to (0.75, 0.25).
        let turn = Affine2::from_translation(Vec2::splat(0.5))
            * Affine2::from_angle(std::f32::consts::FRAC_PI_2)
            * Affine2::from_translation(Vec2::splat(-0.5));
        assert_eq!(at(turn, p), 3.0);
        // Doubling the uv takes (0.3, 0.3) to (0.6, 0.6): the top-right texel.
        assert_eq!(at(Affine2::from_scale(Vec2::splat(2.0)), Vec2::splat(0.3)), 1.0);
    }

    /// The gradient follows the transform by the chain rule: finite
    /// differences of the lookup through a rotated, scaled, offset map.
    #[test]
    fn the_gradient_follows_the_transform() {
        let img = grey(5, 4, |x, y| (x * x) as f32 * 0.1 + (y * 3 + x) as f32 * 0.05);
        let transform = Affine2::from_scale_angle_translation(Vec2::new(1.5, 0.7), 0.6, Vec2::new(0.1, -0.2));
        let s = ImageSampler { transform, wrap: [Wrap::Mirror, Wrap::Clamp], ..ImageSampler::default() };
        let t = Texture::image(img, Vec3::ONE, Vec2::new(1.0, 2.0), s);
        let f = |uv: Vec2| crate::texture::luminance(t.eval(uv, Vec3::ZERO));
        for uv in [Vec2::new(0.3, 0.2), Vec2::new(0.55, 0.1)] {
            let e = 1e-3;
            let du = (f(uv + Vec2::new(e, 0.0)) - f(uv - Vec2::new(e, 0.0))) / (2.0 * e);
            let dv = (f(uv + Vec2::new(0.0, e)) - f(uv - Vec2::new(0.0, e))) / (2.0 * e);
            let g = t.gradient(uv);
            assert!((g.x - du).abs() < 5e-3 * du.abs().max(1.0), "{uv}: ∂u {} vs {du}", g.x);
            assert!((g.y - dv).abs() < 5e-3 * dv.abs().max(1.0), "{uv}: ∂v {} vs {dv}", g.y);
        }
    }
}
