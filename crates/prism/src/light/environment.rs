//! An environment light at infinity: a constant colour, an equirectangular
//! image (latitude–longitude, Mitsuba 3's `envmap` convention), importance
//! sampled by a 2-D distribution over its pixels weighted by `sin θ`, or a
//! square image in the equal-area octahedral layout (pbrt-v4's), sampled by
//! the distribution of its pixels alone.

use super::distribution::Distribution2D;
use super::equal_area;
use crate::math::{Color, Transform, Vec2, Vec3};
use crate::sampler::square_to_sphere;
use crate::settings::{Named, named_text};
use crate::texture::ImageTexture;
use std::f32::consts::PI;

/// How an environment image covers the sphere of directions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Mapping {
    /// Latitude–longitude, +y up (Mitsuba 3's `envmap`): any aspect ratio,
    /// looked up bilinearly.
    #[default]
    Equirectangular,
    /// Clarberg's equal-area octahedral map, +z at the centre (pbrt-v4's
    /// image `infinite` light): a square image, each pixel the same solid
    /// angle, looked up nearest-pixel as pbrt-v4 does.
    EqualArea,
}

impl Named for Mapping {
    const WHAT: &'static str = "environment mapping";
    const ALL: &'static [Self] = &[Mapping::Equirectangular, Mapping::EqualArea];
    fn name(self) -> &'static str {
        match self {
            Mapping::Equirectangular => "equirectangular",
            Mapping::EqualArea => "equal_area",
        }
    }
}
named_text!(Mapping);

/// Light arriving from infinitely far away in every direction.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    image: Option<ImageTexture>,
    mapping: Mapping,
    scale: Color,
    to_world: Transform,
    dist: Option<Distribution2D>,
    average: Color,
    /// `average` over `scale`: the image's own mean, so another scale
    /// ([`Environment::rescaled`]) gives the average a build of it gives.
    mean: Color,
}

impl Environment {
    /// A uniform environment of radiance `radiance`.
    pub fn constant(radiance: Color) -> Self {
        Self {
            image: None,
            mapping: Mapping::Equirectangular,
            scale: radiance,
            to_world: Transform::IDENTITY,
            dist: None,
            average: radiance,
            mean: Color::ONE,
        }
    }

    /// A square equal-area octahedral map ([`Mapping::EqualArea`]; row 0 at
    /// the top, `v = 0`) times `scale`, turned by `to_world`. Direction `d` in
    /// the map's frame reads the pixel under `equal_area::sphere_to_square(d)`.
    /// Each pixel subtends `4π / (w·h)`, so its pixels' own values are the
    /// exact sampling weights, and their mean the exact average. `None` when
    /// the image is not square.
    pub fn equal_area(image: ImageTexture, scale: Color, to_world: Transform) -> Option<Self> {
        if image.width() != image.height() {
            return None;
        }
        let clean = |c: Color| if c.is_finite() { c.max(Color::ZERO) } else { Color::ZERO };
        let (w, h) = (image.width() as usize, image.height() as usize);
        let weights: Vec<f32> = image.pixels().map(|c| clean(c).max_element()).collect();
        let mut sum = [0.0f64; 3];
        for c in image.pixels() {
            let c = clean(c);
            sum[0] += f64::from(c.x);
            sum[1] += f64::from(c.y);
            sum[2] += f64::from(c.z);
        }
        let n = (w * h) as f64;
        let mean = Color::new((sum[0] / n) as f32, (sum[1] / n) as f32, (sum[2] / n) as f32);
        let dist = Some(Distribution2D::new(&weights, w, h));
        Some(Self {
            image: Some(image),
            mapping: Mapping::EqualArea,
            scale,
            to_world,
            dist,
            average: scale * mean,
            mean,
        })
    }

    /// An equirectangular map (row 0 = straight up, +y) times `scale`, turned by
    /// `to_world` (a rotation). Direction `d` in the map's frame reads pixel
    /// `u = atan2(d.x, −d.z) / 2π` (mod 1), `v = acos(d.y) / π` from the top,
    /// as Mitsuba 3's `envmap`.
    pub fn map(image: ImageTexture, scale: Color, to_world: Transform) -> Self {
        let (w, h) = (image.width() as usize, image.height() as usize);
        let clean = |c: Color| if c.is_finite() { c.max(Color::ZERO) } else { Color::ZERO };
        let lum = |x: usize, y: usize| clean(image.pixel(y * w + x)).max_element();
        // The sampling density is constant over cells of the image grid; a
        // cell's weight is the largest pixel the bilinear lookup can read
        // there (rows at j/(h − 1), so a cell spans parts of two or three
        // rows, and one column either side), so that it is never 0 where the
        // radiance is not.
        let rows = (h.max(2) - 1) as f32;
        let mut weights = Vec::with_capacity(w * h);
        for y in 0..h {
            let sin = (PI * (y as f32 + 0.5) / h as f32).sin();
            let r0 = ((y as f32 / h as f32) * rows).floor() as usize;
            let r1 = ((((y + 1) as f32 / h as f32) * rows).ceil() as usize).min(h - 1);
            for x in 0..w {
                let mut m = 0.0f32;
                for r in r0..=r1 {
                    for dx in [w - 1, 0, 1] {
                        m = m.max(lum((x + dx) % w, r));
                    }
                }
                weights.push(m * sin);
            }
        }
        // ∫ L dω of the bilinear lookup: along u the mean of each row; along
        // θ each row is a hat between its neighbours (θ_j = πj/(h − 1)),
        // weighted by sin θ in closed form.
        let mut sum = [0.0f64; 3];
        let step = std::f64::consts::PI / f64::from(rows);
        for j in 0..h {
            let mut row = [0.0f64; 3];
            for x in 0..w {
                let c = clean(image.pixel(j * w + x));
                row[0] += f64::from(c.x);
                row[1] += f64::from(c.y);
                row[2] += f64::from(c.z);
            }
            let t = j as f64 * step;
            let mut weight = 0.0;
            if j > 0 {
                let a = t - step;
                weight += ((t.sin() - a.sin()) - step * t.cos()) / step;
            }
            if j + 1 < h {
                let b = t + step;
                weight += (step * t.cos() - (b.sin() - t.sin())) / step;
            }
            for c in 0..3 {
                sum[c] += row[c] / w as f64 * weight;
            }
        }
        // ∫ sin θ dθ over [0, π] is 2 (a halving, exact in floating point).
        let mean = Color::new(sum[0] as f32, sum[1] as f32, sum[2] as f32) / 2.0;
        let dist = Some(Distribution2D::new(&weights, w, h));
        Self {
            image: Some(image),
            mapping: Mapping::Equirectangular,
            scale,
            to_world,
            dist,
            average: scale * mean,
            mean,
        }
    }

    /// The same environment times `scale` instead (a light's colour and
    /// intensity edited): the image and its sampling tables are kept, which
    /// depend on the image alone, and the result is what a build with
    /// `scale` makes, bit for bit.
    pub fn rescaled(&self, scale: Color) -> Self {
        if self.image.is_none() {
            return Self::constant(scale);
        }
        Self { scale, average: scale * self.mean, ..self.clone() }
    }

    /// Whether it is the same in every direction (no image).
    pub fn is_constant(&self) -> bool {
        self.image.is_none()
    }

    /// Mean radiance over the sphere of directions.
    pub fn average(&self) -> Color {
        self.average
    }

    /// Radiance arriving along `-dir`, i.e. seen looking in unit direction `dir`.
    #[inline]
    pub fn eval(&self, dir: Vec3) -> Color {
        match &self.image {
            None => self.scale,
            Some(img) => match self.mapping {
                Mapping::Equirectangular => lookup(img, to_uv(self.to_local(dir))).max(Color::ZERO) * self.scale,
                Mapping::EqualArea => {
                    nearest(img, equal_area::sphere_to_square(self.to_local(dir))).max(Color::ZERO) * self.scale
                }
            },
        }
    }

    /// A direction to look in with its radiance and solid-angle density.
    pub fn sample(&self, u: Vec2) -> Option<(Vec3, Color, f32)> {
        match &self.dist {
            None => Some((square_to_sphere(u), self.scale, 1.0 / (4.0 * PI))),
            Some(d) if self.mapping == Mapping::EqualArea => {
                let uv = d.sample(u);
                let pdf = d.pdf(uv) / (4.0 * PI);
                if !(pdf > 0.0) {
                    return None;
                }
                let local = equal_area::square_to_sphere(uv);
                let dir = if self.to_world.is_identity() { local } else { self.to_world.vector(local).normalize() };
                Some((dir, nearest(self.image.as_ref()?, uv).max(Color::ZERO) * self.scale, pdf))
            }
            Some(d) => {
                let uv = d.sample(u);
                let (phi, theta) = (2.0 * PI * uv.x, PI * uv.y);
                let sin = theta.sin();
                if !(sin > 0.0) {
                    return None;
                }
                let local = Vec3::new(sin * phi.sin(), theta.cos(), -sin * phi.cos());
                let pdf = d.pdf(uv) / (2.0 * PI * PI * sin);
                if !(pdf > 0.0) {
                    return None;
                }
                let dir = self.to_world.vector(local).normalize();
                Some((dir, self.eval(dir), pdf))
            }
        }
    }

    /// Solid-angle density of [`Environment::sample`] returning `dir`.
    pub fn pdf(&self, dir: Vec3) -> f32 {
        match &self.dist {
            None => 1.0 / (4.0 * PI),
            Some(d) if self.mapping == Mapping::EqualArea => {
                d.pdf(equal_area::sphere_to_square(self.to_local(dir))) / (4.0 * PI)
            }
            Some(d) => {
                let local = self.to_local(dir);
                let sin = (1.0 - local.y * local.y).max(0.0).sqrt();
                if !(sin > 0.0) {
                    return 0.0;
                }
                d.pdf(to_uv(local)) / (2.0 * PI * PI * sin)
            }
        }
    }

    fn to_local(&self, dir: Vec3) -> Vec3 {
        if self.to_world.is_identity() { dir } else { self.to_world.inverse_vector(dir).normalize() }
    }
}

/// Mitsuba 3's `envmap` lookup, bilinear: in u, texel centres at
/// `(i + ½)/w`, wrapping around; in v, rows at `j/(h − 1)`, the top row
/// straight up and the bottom row straight down (it is not the image-texture
/// convention of [`ImageTexture::lookup`]).
fn lookup(img: &ImageTexture, uv: Vec2) -> Color {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let u = uv.x - 0.5 / w as f32;
    let x = (u - u.floor()) * w as f32;
    let y = (uv.y - uv.y.floor()) * (h.max(2) - 1) as f32;
    let x0 = (x as usize).min(w - 1);
    let y0 = (y as usize).min(h.saturating_sub(2));
    let (fx, fy) = (x - x0 as f32, y - y0 as f32);
    let x1 = if x0 + 1 == w { 0 } else { x0 + 1 };
    let y1 = (y0 + 1).min(h - 1);
    let px = |xi: usize, yi: usize| img.pixel(yi * w + xi);
    let top = px(x0, y0) * (1.0 - fx) + px(x1, y0) * fx;
    let bottom = px(x0, y1) * (1.0 - fx) + px(x1, y1) * fx;
    top * (1.0 - fy) + bottom * fy
}

/// pbrt-v4's `LookupNearest`: the pixel under `uv`, row 0 at `v = 0`.
fn nearest(img: &ImageTexture, uv: Vec2) -> Color {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let x = ((uv.x * w as f32) as usize).min(w - 1);
    let y = ((uv.y * h as f32) as usize).min(h - 1);
    img.pixel(y * w + x)
}

#[inline]
fn to_uv(d: Vec3) -> Vec2 {
    let u = (d.x.atan2(-d.z) / (2.0 * PI)).rem_euclid(1.0);
    let v = d.y.clamp(-1.0, 1.0).acos() / PI;
    Vec2::new(u, v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sampler::Rng;

    fn test_map() -> ImageTexture {
        let (w, h) = (16, 8);
        let pixels = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                if (x, y) == (3, 2) { Color::splat(50.0) } else { Color::new(0.2, 0.3, 0.4) * (1 + x % 3) as f32 }
            })
            .collect();
        ImageTexture::new(w as u32, h as u32, pixels)
    }

    #[test]
    fn a_rescaled_map_is_the_map_built_at_that_scale() {
        let rot = Transform::rotate(Vec3::Y, 30.0).unwrap();
        let (a, b) = (Color::new(1.0, 0.9, 0.8), Color::new(0.3, 1.7, 0.05));
        assert_eq!(Environment::map(test_map(), a, rot).rescaled(b), Environment::map(test_map(), b, rot));
        let square = ImageTexture::new(8, 8, test_map().pixels().take(64).collect());
        let built = |s| Environment::equal_area(square.clone(), s, rot).unwrap();
        assert_eq!(built(a).rescaled(b), built(b));
        assert_eq!(Environment::constant(a).rescaled(b), Environment::constant(b));
        assert_ne!(built(a).average(), built(b).average(), "the scale shows");
    }

    #[test]
    fn mapping_follows_mitsuba() {
        // Straight up is the top row; −z is u = 0, +x is u = 1/4.
        assert!((to_uv(Vec3::Y).y).abs() < 1e-6);
        assert!((to_uv(-Vec3::Z).x).abs() < 1e-6);
        assert!((to_uv(Vec3::X).x - 0.25).abs() < 1e-6);
        assert!((to_uv(-Vec3::Y).y - 1.0).abs() < 1e-6);
    }

    #[test]
    fn importance_sampling_is_consistent_and_unbiased() {
        let rot = Transform::rotate(Vec3::Y, 30.0).unwrap();
        let env = Environment::map(test_map(), Color::ONE, rot);
        let mut rng = Rng::for_sample(7, 7, 7);
        let n = 200_000;
        let mut mean = 0.0f64;
        // The density recomputed from the direction agrees, except for the
        // rare direction that rounds into the neighbouring pixel.
        let mut disagree = 0;
        for _ in 0..n {
            let (d, l, pdf) = env.sample(Vec2::new(rng.next_f32(), rng.next_f32())).unwrap();
            if (env.pdf(d) - pdf).abs() > 2e-3 * pdf {
                disagree += 1;
            }
            mean += (l.x / pdf) as f64;
        }
        assert!(disagree < n / 1000, "{disagree} of {n} densities disagree");
        // E[L/pdf] = ∫ L dω = 4π · average (exact for the bilinear lookup).
        let expect = 4.0 * std::f64::consts::PI * env.average().x as f64;
        assert!((mean / n as f64 - expect).abs() < 0.01 * expect, "{} vs {expect}", mean / n as f64);
        // Uniform sampling of a constant map is exact.
        let c = Environment::constant(Color::splat(2.0));
        let (d, l, pdf) = c.sample(Vec2::new(0.3, 0.6)).unwrap();
        assert_eq!((l, pdf, c.pdf(d)), (Color::splat(2.0), 1.0 / (4.0 * PI), 1.0 / (4.0 * PI)));
    }

    #[test]
    fn equal_area_maps_sample_their_pixels_exactly() {
        let (w, h) = (8, 8);
        let pixels = (0..w * h).map(|i| if i == 36 { Color::splat(40.0) } else { Color::new(0.1, 0.2, 0.3) }).collect();
        let image = ImageTexture::new(w as u32, h as u32, pixels);
        let rot = Transform::rotate(Vec3::X, -90.0).unwrap();
        let env = Environment::equal_area(image.clone(), Color::splat(2.0), rot).unwrap();
        // The map's +z, the square's centre (pixel 4, 4), is turned to +y.
        assert_eq!(env.eval(Vec3::Y), Color::splat(80.0));
        assert_eq!(env.eval(-Vec3::Y), image.pixel(0) * 2.0);
        let mut rng = Rng::for_sample(3, 1, 4);
        let n = 100_000;
        let mut mean = 0.0f64;
        for _ in 0..n {
            let (d, l, pdf) = env.sample(Vec2::new(rng.next_f32(), rng.next_f32())).unwrap();
            assert!((env.pdf(d) - pdf).abs() <= 1e-3 * pdf || env.eval(d) != l, "pdf of {d}");
            mean += f64::from(l.z / pdf);
        }
        // Sampling in proportion to each pixel's largest channel (blue here):
        // every estimate of the blue channel is the same, 4π · average.
        let expect = 4.0 * std::f64::consts::PI * f64::from(env.average().z);
        assert!((mean / f64::from(n) - expect).abs() < 1e-3 * expect, "{} vs {expect}", mean / f64::from(n));
        let wide = ImageTexture::new(4, 2, vec![Color::ONE; 8]);
        assert!(Environment::equal_area(wide, Color::ONE, Transform::IDENTITY).is_none());
    }
}
