//! Image textures from PNG or JPEG files, sRGB-decoded to linear RGB.

use crate::FileDigest;
use crate::error::io_reason;
use prism::image::srgb_to_linear;
use prism::{ImageTexture, Vec3};
use std::io::Cursor;
use std::path::Path;

/// The most pixels an image texture may have: 2²⁷ (11585² or so), 1.5 GiB
/// as the renderer holds it (three f32 a pixel). A corrupt or hostile
/// header that declares more is refused before anything is allocated.
pub(crate) const MAX_PIXELS: u64 = 1 << 27;

/// The most bytes a decoder may allocate for one image.
const MAX_ALLOC: u64 = 1 << 30;

/// A reader of `bytes` (format from their content) whose header declares
/// at most [`MAX_PIXELS`], with the decoder's allocations bounded.
fn reader(bytes: &[u8]) -> Result<image::ImageReader<Cursor<&[u8]>>, String> {
    let open = || image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| io_reason(&e));
    let (w, h) = open()?.into_dimensions().map_err(reason)?;
    let pixels = u64::from(w) * u64::from(h);
    if pixels > MAX_PIXELS {
        return Err(format!("the image declares {w} × {h} pixels, more than the {MAX_PIXELS} Prism reads"));
    }
    let mut r = open()?;
    let mut limits = image::Limits::default();
    limits.max_alloc = Some(MAX_ALLOC);
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    r.limits(limits);
    Ok(r)
}

/// A decoder's error as a reason.
fn reason(e: image::ImageError) -> String {
    match e {
        image::ImageError::IoError(e) => io_reason(&e),
        other => other.to_string(),
    }
}

/// The file's bytes and their digest.
fn read(path: &Path) -> Result<(Vec<u8>, FileDigest), String> {
    let bytes = std::fs::read(path).map_err(|e| io_reason(&e))?;
    let digest = FileDigest::of(path, &bytes);
    Ok((bytes, digest))
}

/// Reads and decodes `path` (format from its content), ignoring alpha.
pub(crate) fn load(path: &Path) -> Result<(ImageTexture, FileDigest), String> {
    let (bytes, digest) = read(path)?;
    Ok((decode(&bytes)?, digest))
}

/// Reads and decodes `path` with its 8-bit values as they are, `v/255`
/// (Mitsuba's `raw` bitmaps: normal and bump maps are data, not colours).
pub(crate) fn load_raw(path: &Path) -> Result<(ImageTexture, FileDigest), String> {
    let (bytes, digest) = read(path)?;
    Ok((convert_with(reader(&bytes)?.decode(), |v| f32::from(v) / 255.0)?, digest))
}

/// Decodes an image held in memory with its 8-bit values as they are, `v/255`
/// (as [`load_raw`]).
pub(crate) fn decode_raw(bytes: &[u8]) -> Result<ImageTexture, String> {
    convert_with(reader(bytes)?.decode(), |v| f32::from(v) / 255.0)
}

/// Reads an image whose values are radiance: Radiance HDR and OpenEXR are
/// linear already; 8-bit formats are sRGB-decoded.
pub(crate) fn load_linear(path: &Path) -> Result<(ImageTexture, FileDigest), String> {
    let (bytes, digest) = read(path)?;
    Ok((decode_linear(&bytes)?, digest))
}

fn decode_linear(bytes: &[u8]) -> Result<ImageTexture, String> {
    let reader = reader(bytes)?;
    let float = matches!(reader.format(), Some(image::ImageFormat::Hdr | image::ImageFormat::OpenExr));
    if !float {
        return convert(reader.decode());
    }
    let decoded = reader.decode().map_err(reason)?;
    let rgb = decoded.to_rgb32f();
    if rgb.width() == 0 || rgb.height() == 0 {
        return Err("the image has no pixels".into());
    }
    let pixels = rgb
        .pixels()
        .map(|p| {
            let c = Vec3::new(p[0], p[1], p[2]);
            if c.is_finite() { c.max(Vec3::ZERO) } else { Vec3::ZERO }
        })
        .collect();
    Ok(ImageTexture { width: rgb.width(), height: rgb.height(), pixels })
}

/// Decodes an image held in memory (format from its content), ignoring alpha.
pub(crate) fn decode(bytes: &[u8]) -> Result<ImageTexture, String> {
    convert(reader(bytes)?.decode())
}

fn convert(decoded: image::ImageResult<image::DynamicImage>) -> Result<ImageTexture, String> {
    convert_with(decoded, |v| srgb_to_linear(f32::from(v) / 255.0))
}

/// The image's RGB, each 8-bit value mapped by `value`.
fn convert_with(
    decoded: image::ImageResult<image::DynamicImage>,
    value: impl Fn(u8) -> f32,
) -> Result<ImageTexture, String> {
    let decoded = decoded.map_err(reason)?;
    let rgb = decoded.to_rgb8();
    if rgb.width() == 0 || rgb.height() == 0 {
        return Err("the image has no pixels".into());
    }
    let lut: Vec<f32> = (0..=255u8).map(value).collect();
    let pixels = rgb.pixels().map(|p| Vec3::new(lut[p[0] as usize], lut[p[1] as usize], lut[p[2] as usize])).collect();
    Ok(ImageTexture { width: rgb.width(), height: rgb.height(), pixels })
}
