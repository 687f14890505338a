//! Textures for a material's base colour.

use crate::math::{Color, Vec2, Vec3};

mod sampling;
pub use sampling::{ImageSampler, TexelFilter, UV1, Wrap};

/// Index of a texture in [`crate::Scene::textures`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TextureId(pub u32);

/// Linear RGB pixels, row 0 at the top, decoded by the caller (the library
/// never reads files).
///
/// An 8-bit image keeps its bytes and reads each through a table of 256
/// values when sampled ([`ImageTexture::from_bytes`]): a quarter of the
/// memory of three `f32` (a twelfth for one channel), the values exactly
/// those the table gives. Load time is mostly the kernel handing out
/// zeroed pages, so memory is load time too.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageTexture {
    width: u32,
    height: u32,
    texels: Texels,
}

/// How an [`ImageTexture`] stores its texels.
#[derive(Clone, Debug, PartialEq)]
enum Texels {
    /// Linear RGB.
    Linear(Vec<[f32; 3]>),
    /// `channels` (1: grey, 3: RGB) bytes per texel, each read through `decode`.
    Bytes { bytes: Vec<u8>, channels: usize, decode: Box<[f32; 256]> },
}

impl ImageTexture {
    /// An image of `width × height` linear RGB `pixels`, row-major from the
    /// top.
    ///
    /// # Panics
    /// If a side is 0 or `pixels` is not `width × height` long (a caller's
    /// broken invariant: the readers check sizes first).
    pub fn new(width: u32, height: u32, pixels: Vec<Color>) -> Self {
        assert!(width > 0 && height > 0 && pixels.len() == width as usize * height as usize, "image size");
        Self { width, height, texels: Texels::Linear(pixels.into_iter().map(|c| c.to_array()).collect()) }
    }

    /// An image of `width × height` texels of `channels` bytes each (1: a
    /// grey value used for all three channels, 3: RGB), row-major from the
    /// top; a byte `b` reads as `decode[b]` (sRGB decoding, or `b/255`).
    ///
    /// # Panics
    /// If a side is 0, `channels` is not 1 or 3, or `bytes` is not
    /// `width × height × channels` long.
    pub fn from_bytes(width: u32, height: u32, channels: usize, bytes: Vec<u8>, decode: [f32; 256]) -> Self {
        assert!(matches!(channels, 1 | 3), "channels");
        assert!(width > 0 && height > 0 && bytes.len() == width as usize * height as usize * channels, "image size");
        Self { width, height, texels: Texels::Bytes { bytes, channels, decode: Box::new(decode) } }
    }

    /// Width in pixels (> 0).
    #[inline]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels (> 0).
    #[inline]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The linear RGB value of texel `i` (row-major from the top).
    #[inline]
    pub fn pixel(&self, i: usize) -> Color {
        match &self.texels {
            Texels::Linear(v) => Color::from_array(v[i]),
            Texels::Bytes { bytes, channels: 3, decode } => {
                let b = &bytes[3 * i..3 * i + 3];
                Color::new(decode[b[0] as usize], decode[b[1] as usize], decode[b[2] as usize])
            }
            Texels::Bytes { bytes, decode, .. } => Color::splat(decode[bytes[i] as usize]),
        }
    }

    /// Every texel's linear RGB value, row-major from the top.
    pub fn pixels(&self) -> impl ExactSizeIterator<Item = Color> + '_ {
        (0..self.width as usize * self.height as usize).map(|i| self.pixel(i))
    }

    /// The four texels around `uv` with repeat wrapping (see
    /// [`ImageTexture::cell_wrapped`]).
    fn cell(&self, uv: Vec2) -> ([Color; 4], f32, f32) {
        self.cell_wrapped(uv, [Wrap::Repeat; 2])
    }

    /// Bilinear lookup with repeat wrapping; `v = 0` is the bottom row.
    pub fn lookup(&self, uv: Vec2) -> Color {
        let ([c00, c10, c01, c11], fx, fy) = self.cell(uv);
        let top = c00.lerp(c10, fx);
        let bottom = c01.lerp(c11, fx);
        top.lerp(bottom, fy)
    }

    /// The gradient `(∂f/∂u, ∂f/∂v)` of the bilinear interpolation of the
    /// luminance `f` of `c·tint` at `uv` ([`ImageTexture::lookup`]'s texels),
    /// as Mitsuba's bitmap `eval_1_grad`: the slope of the bilinear patch
    /// the point lies in, per pixel, times the resolution. `v` runs up the
    /// image, so its derivative is the negative of the one down the rows.
    pub fn gradient(&self, uv: Vec2, tint: Color) -> Vec2 {
        self.gradient_wrapped(uv, tint, [Wrap::Repeat; 2])
    }

    /// [`ImageTexture::gradient`] with the texels wrapped as `wrap` says.
    pub fn gradient_wrapped(&self, uv: Vec2, tint: Color, wrap: [Wrap; 2]) -> Vec2 {
        let (corners, fx, fy) = self.cell_wrapped(uv, wrap);
        let [f00, f10, f01, f11] = corners.map(|c| luminance(c * tint));
        let df_dx = (1.0 - fy) * (f10 - f00) + fy * (f11 - f01);
        let df_dy = (1.0 - fx) * (f01 - f00) + fx * (f11 - f10);
        Vec2::new(df_dx * self.width as f32, -df_dy * self.height as f32)
    }
}

/// Luminance of linear sRGB (Mitsuba's `luminance`: the Y of CIE XYZ).
#[inline]
pub fn luminance(c: Color) -> f32 {
    0.212_671 * c.x + 0.715_160 * c.y + 0.072_169 * c.z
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
    /// An image mapped by uv, multiplied by `tint`; made by
    /// [`Texture::image`], which builds the mip pyramid the sampler asks for.
    Image {
        /// The pixels.
        image: ImageTexture,
        /// Multiplier.
        tint: Color,
        /// uv repeats per unit.
        scale: Vec2,
        /// Wrapping, filtering, uv set and transform.
        sampler: ImageSampler,
        /// The coarser levels of `image`'s mip pyramid
        /// ([`ImageTexture::pyramid`]); empty without mipmapping.
        mips: Vec<ImageTexture>,
    },
    /// The hit mesh's attribute `name` ([`crate::MeshAttribute`]: a vertex
    /// colour interpolated over the triangle, or a face's own), times
    /// `scale`: Mitsuba's `mesh_attribute`. It has a value only at a hit
    /// ([`crate::Scene::texture_at`]); the scene builder refuses it on an
    /// object whose mesh lacks the attribute, and [`Texture::eval`], which
    /// knows no hit, gives black.
    Attribute {
        /// The attribute's name (`vertex_color`, `face_color`, …).
        name: String,
        /// Multiplier.
        scale: f32,
    },
}

impl Texture {
    /// An image texture sampled as `sampler` says, with its mip pyramid
    /// when the sampler mipmaps.
    pub fn image(image: ImageTexture, tint: Color, scale: Vec2, sampler: ImageSampler) -> Self {
        let mips = if sampler.mip.is_some() { image.pyramid() } else { Vec::new() };
        Texture::Image { image, tint, scale, sampler, mips }
    }

    /// The uv set the texture reads and whether its lookup takes a
    /// footprint (it mipmaps); `None` for textures that read no uv.
    pub fn uv_use(&self) -> Option<(u8, bool)> {
        match self {
            Texture::Image { sampler, .. } => Some((sampler.uv_set.min(1), sampler.mip.is_some())),
            Texture::Checker2d { .. } => Some((0, false)),
            _ => None,
        }
    }

    /// Whether [`Texture::eval`] reads its object-space point argument.
    pub fn uses_point(&self) -> bool {
        matches!(self, Texture::Checker3d { .. })
    }

    /// Whether [`Texture::eval`] reads its `uv` argument.
    pub fn uses_uv(&self) -> bool {
        matches!(self, Texture::Checker2d { .. } | Texture::Image { .. })
    }

    /// The mean colour over the surface: an image's texels' mean times its
    /// tint, a checkerboard's two colours' (what a textured light's power
    /// for its selection assumes).
    pub fn mean(&self) -> Color {
        match self {
            Texture::Constant(c) => *c,
            Texture::Checker2d { even, odd, .. } | Texture::Checker3d { even, odd, .. } => 0.5 * (*even + *odd),
            Texture::Image { image, tint, .. } => {
                let sum = image.pixels().fold(glam::DVec3::ZERO, |s, c| s + c.as_dvec3());
                (sum / image.pixels().len() as f64).as_vec3a() * *tint
            }
            // Known only at hits; a textured light refuses it.
            Texture::Attribute { scale, .. } => Color::splat(*scale),
        }
    }

    /// The attribute an [`Texture::Attribute`] reads.
    pub fn attribute(&self) -> Option<&str> {
        match self {
            Texture::Attribute { name, .. } => Some(name),
            _ => None,
        }
    }

    /// The colour at surface coordinates `uv` and object-space point `p`
    /// (black for [`Texture::Attribute`], which needs a hit).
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
            Texture::Image { .. } => self.eval_filtered(uv, p, 0.0),
            Texture::Attribute { .. } => Color::ZERO,
        }
    }

    /// [`Texture::eval`] for a footprint `width` wide in uv (0: unknown): a
    /// mipmapped image reads the level the footprint chooses.
    pub fn eval_filtered(&self, uv: Vec2, p: Vec3, width: f32) -> Color {
        let Texture::Image { image, tint, scale, sampler, mips } = self else {
            return self.eval(uv, p);
        };
        let st = sampler.transform.transform_point2(uv * *scale);
        let width = if width > 0.0 { width * stretch(sampler, *scale) } else { 0.0 };
        sampling::filtered(image, mips, sampler, st, width) * *tint
    }

    /// The gradient in uv of the texture's scalar value (the luminance of
    /// its colour), as Mitsuba's `eval_1_grad`: an image's is its bilinear
    /// patch's slope ([`ImageTexture::gradient`]); constants and
    /// checkerboards, piecewise constant, have none, and neither has a mesh
    /// attribute (Mitsuba's `mesh_attribute` has no `eval_1_grad`).
    pub fn gradient(&self, uv: Vec2) -> Vec2 {
        match self {
            Texture::Image { image, tint, scale, sampler, .. } => {
                let st = sampler.transform.transform_point2(uv * *scale);
                let g = image.gradient_wrapped(st, *tint, sampler.wrap);
                // The chain rule through st = A·(uv ∘ scale) + b: ∇uv = diag(scale)·Aᵀ·∇st.
                sampler.transform.matrix2.transpose().mul_vec2(g) * *scale
            }
            Texture::Constant(_)
            | Texture::Checker2d { .. }
            | Texture::Checker3d { .. }
            | Texture::Attribute { .. } => Vec2::ZERO,
        }
    }
}

/// How much the scale and the transform stretch a length in uv at most
/// (the longer of the images of the two axes), so a footprint is not
/// filtered too finely along the stretched axis.
#[inline]
fn stretch(s: &ImageSampler, scale: Vec2) -> f32 {
    let m = s.transform.matrix2;
    (m.x_axis * scale.x).length().max((m.y_axis * scale.y).length())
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

    /// The gradient is the slope of the bilinear lookup: a ramp along u has
    /// ∂f/∂u = its rise per image width, and the finite difference of
    /// `lookup` inside a patch matches the gradient there, in u and in v.
    #[test]
    fn image_gradient_is_the_lookups_slope() {
        let (w, h) = (4u32, 3u32);
        let pixels = (0..h)
            .flat_map(|y| (0..w).map(move |x| Vec3::splat((x * x) as f32 * 0.1 + (y * 3 + x) as f32 * 0.05)))
            .collect();
        let image = ImageTexture::new(w, h, pixels);
        let t = Texture::image(image, Vec3::new(0.5, 1.0, 2.0), Vec2::new(1.0, 2.0), ImageSampler::default());
        let f = |uv: Vec2| luminance(t.eval(uv, Vec3::ZERO));
        for uv in [Vec2::new(0.3, 0.2), Vec2::new(0.55, 0.4), Vec2::new(0.7, 0.1)] {
            let e = 1e-3;
            let du = (f(uv + Vec2::new(e, 0.0)) - f(uv - Vec2::new(e, 0.0))) / (2.0 * e);
            let dv = (f(uv + Vec2::new(0.0, e)) - f(uv - Vec2::new(0.0, e))) / (2.0 * e);
            let g = t.gradient(uv);
            assert!((g.x - du).abs() < 2e-3 * du.abs().max(1.0), "{uv}: ∂u {} vs {du}", g.x);
            assert!((g.y - dv).abs() < 2e-3 * dv.abs().max(1.0), "{uv}: ∂v {} vs {dv}", g.y);
        }
        assert_eq!(Texture::Constant(Vec3::ONE).gradient(Vec2::new(0.3, 0.3)), Vec2::ZERO);
    }

    #[test]
    fn image_lookup_hits_pixel_centres_and_wraps() {
        let image = ImageTexture::new(2, 1, vec![Vec3::ZERO, Vec3::ONE]);
        let t = Texture::image(image, Vec3::ONE, Vec2::ONE, ImageSampler::default());
        assert_eq!(t.eval(Vec2::new(0.25, 0.5), Vec3::ZERO), Vec3::ZERO);
        assert_eq!(t.eval(Vec2::new(0.75, 0.5), Vec3::ZERO), Vec3::ONE);
        assert_eq!(t.eval(Vec2::new(1.75, 0.5), Vec3::ZERO), Vec3::ONE);
        assert!((t.eval(Vec2::new(0.5, 0.5), Vec3::ZERO) - Vec3::splat(0.5)).length() < 1e-6);
    }
}
