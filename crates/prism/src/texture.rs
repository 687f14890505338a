//! Textures for a material's base colour.

use crate::math::{Color, Vec2, Vec3};

/// Index of a texture in [`crate::Scene::textures`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TextureId(pub u32);

/// Linear RGB pixels, row 0 at the top, decoded by the caller (the library
/// never reads files).
#[derive(Clone, Debug, PartialEq)]
pub struct ImageTexture {
    /// Width in pixels (> 0).
    pub width: u32,
    /// Height in pixels (> 0).
    pub height: u32,
    /// `width × height` linear RGB values, row-major from the top.
    pub pixels: Vec<Color>,
}

impl ImageTexture {
    /// Bilinear lookup with repeat wrapping; `v = 0` is the bottom row.
    pub fn lookup(&self, uv: Vec2) -> Color {
        let (w, h) = (self.width as usize, self.height as usize);
        let x = uv.x.rem_euclid(1.0) * w as f32 - 0.5;
        let y = (1.0 - uv.y.rem_euclid(1.0)) * h as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let px = |xi: f32, yi: f32| {
            let xi = (xi as isize).rem_euclid(w as isize) as usize;
            let yi = (yi as isize).rem_euclid(h as isize) as usize;
            self.pixels[yi * w + xi]
        };
        let top = px(x0, y0).lerp(px(x0 + 1.0, y0), fx);
        let bottom = px(x0, y0 + 1.0).lerp(px(x0 + 1.0, y0 + 1.0), fx);
        top.lerp(bottom, fy)
    }
}

/// A colour that varies over a surface.
#[derive(Clone, Debug, PartialEq)]
pub enum Texture {
    /// The same colour everywhere.
    Constant(Color),
    /// A checkerboard in uv: cell `(⌊u·scale⌋ + ⌊v·scale⌋)` even → `even`.
    Checker2d {
        /// Colour of the even cells.
        even: Color,
        /// Colour of the odd cells.
        odd: Color,
        /// Cells per unit of uv.
        scale: f32,
    },
    /// A solid checkerboard in object space: cells of size `1/scale`,
    /// `⌊x⌋ + ⌊y⌋ + ⌊z⌋` even → `even`.
    Checker3d {
        /// Colour of the even cells.
        even: Color,
        /// Colour of the odd cells.
        odd: Color,
        /// Cells per object-space unit.
        scale: f32,
    },
    /// An image mapped by uv, multiplied by `tint`.
    Image {
        /// The pixels.
        image: ImageTexture,
        /// Multiplier.
        tint: Color,
        /// uv repeats per unit.
        scale: Vec2,
    },
}

impl Texture {
    /// Whether [`Texture::eval`] reads its object-space point argument.
    pub fn uses_point(&self) -> bool {
        matches!(self, Texture::Checker3d { .. })
    }

    /// Whether [`Texture::eval`] reads its `uv` argument.
    pub fn uses_uv(&self) -> bool {
        matches!(self, Texture::Checker2d { .. } | Texture::Image { .. })
    }

    /// The colour at surface coordinates `uv` and object-space point `p`.
    pub fn eval(&self, uv: Vec2, p: Vec3) -> Color {
        match self {
            Texture::Constant(c) => *c,
            Texture::Checker2d { even, odd, scale } => {
                let s = (uv * *scale).floor();
                if parity(s.x + s.y) { *odd } else { *even }
            }
            Texture::Checker3d { even, odd, scale } => {
                let s = (p * *scale).floor();
                if parity(s.x + s.y + s.z) { *odd } else { *even }
            }
            Texture::Image { image, tint, scale } => image.lookup(uv * *scale) * *tint,
        }
    }
}

/// True when the integer-valued `v` is odd (exact for |v| < 2²⁴, and for
/// larger values, where the cells are below f32 resolution anyway, stable).
#[inline]
fn parity(v: f32) -> bool {
    (v as i64) & 1 == 1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checker_parity_matches_the_whitted_spec() {
        let t = Texture::Checker3d { even: Vec3::ONE, odd: Vec3::ZERO, scale: 1.0 };
        assert_eq!(t.eval(Vec2::ZERO, Vec3::new(0.5, 0.0, 0.5)), Vec3::ONE);
        assert_eq!(t.eval(Vec2::ZERO, Vec3::new(-0.5, 0.0, 0.5)), Vec3::ZERO);
        assert_eq!(t.eval(Vec2::ZERO, Vec3::new(-0.5, 0.0, -0.5)), Vec3::ONE);
    }

    #[test]
    fn image_lookup_hits_pixel_centres_and_wraps() {
        let image = ImageTexture { width: 2, height: 1, pixels: vec![Vec3::ZERO, Vec3::ONE] };
        let t = Texture::Image { image, tint: Vec3::ONE, scale: Vec2::ONE };
        assert_eq!(t.eval(Vec2::new(0.25, 0.5), Vec3::ZERO), Vec3::ZERO);
        assert_eq!(t.eval(Vec2::new(0.75, 0.5), Vec3::ZERO), Vec3::ONE);
        assert_eq!(t.eval(Vec2::new(1.75, 0.5), Vec3::ZERO), Vec3::ONE);
        assert!((t.eval(Vec2::new(0.5, 0.5), Vec3::ZERO) - Vec3::splat(0.5)).length() < 1e-6);
    }
}
