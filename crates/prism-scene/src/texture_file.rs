//! Image textures from PNG or JPEG files, sRGB-decoded to linear RGB.

use crate::FileDigest;
use crate::error::io_reason;
use prism::image::srgb_to_linear;
use prism::{ImageTexture, Vec3};
use std::io::Cursor;
use std::path::Path;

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
    let reader = image::ImageReader::new(Cursor::new(&bytes)).with_guessed_format().map_err(|e| io_reason(&e))?;
    Ok((convert_with(reader.decode(), |v| f32::from(v) / 255.0)?, digest))
}

/// Decodes an image held in memory with its 8-bit values as they are, `v/255`
/// (as [`load_raw`]).
pub(crate) fn decode_raw(bytes: &[u8]) -> Result<ImageTexture, String> {
    let reader = image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| io_reason(&e))?;
    convert_with(reader.decode(), |v| f32::from(v) / 255.0)
}

/// Reads an image whose values are radiance: Radiance HDR and OpenEXR are
/// linear already; 8-bit formats are sRGB-decoded.
pub(crate) fn load_linear(path: &Path) -> Result<(ImageTexture, FileDigest), String> {
    let (bytes, digest) = read(path)?;
    Ok((decode_linear(&bytes)?, digest))
}

fn decode_linear(bytes: &[u8]) -> Result<ImageTexture, String> {
    let reader = image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| io_reason(&e))?;
    let float = matches!(reader.format(), Some(image::ImageFormat::Hdr | image::ImageFormat::OpenExr));
    if !float {
        return convert(reader.decode());
    }
    let decoded = reader.decode().map_err(|e| match e {
        image::ImageError::IoError(e) => io_reason(&e),
        other => other.to_string(),
    })?;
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
    let reader = image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| io_reason(&e))?;
    convert(reader.decode())
}

fn convert(decoded: image::ImageResult<image::DynamicImage>) -> Result<ImageTexture, String> {
    convert_with(decoded, |v| srgb_to_linear(f32::from(v) / 255.0))
}

/// The image's RGB, each 8-bit value mapped by `value`.
fn convert_with(
    decoded: image::ImageResult<image::DynamicImage>,
    value: impl Fn(u8) -> f32,
) -> Result<ImageTexture, String> {
    let decoded = decoded.map_err(|e| match e {
        image::ImageError::IoError(e) => io_reason(&e),
        other => other.to_string(),
    })?;
    let rgb = decoded.to_rgb8();
    if rgb.width() == 0 || rgb.height() == 0 {
        return Err("the image has no pixels".into());
    }
    let lut: Vec<f32> = (0..=255u8).map(value).collect();
    let pixels = rgb.pixels().map(|p| Vec3::new(lut[p[0] as usize], lut[p[1] as usize], lut[p[2] as usize])).collect();
    Ok(ImageTexture { width: rgb.width(), height: rgb.height(), pixels })
}

/// Reads `path` and keeps only its alpha channel, `a/255` in all three
/// channels (glTF's `specularTexture` and `sheenRoughnessTexture` keep their
/// value there); an image without alpha is opaque, 1.
pub(crate) fn load_alpha(path: &Path) -> Result<(ImageTexture, FileDigest), String> {
    let (bytes, digest) = read(path)?;
    Ok((decode_alpha(&bytes)?, digest))
}

/// Decodes an image held in memory to its alpha channel (as [`load_alpha`]).
pub(crate) fn decode_alpha(bytes: &[u8]) -> Result<ImageTexture, String> {
    let reader = image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| io_reason(&e))?;
    let decoded = reader.decode().map_err(|e| match e {
        image::ImageError::IoError(e) => io_reason(&e),
        other => other.to_string(),
    })?;
    let rgba = decoded.to_rgba8();
    if rgba.width() == 0 || rgba.height() == 0 {
        return Err("the image has no pixels".into());
    }
    let pixels = rgba.pixels().map(|p| Vec3::splat(f32::from(p[3]) / 255.0)).collect();
    Ok(ImageTexture { width: rgba.width(), height: rgba.height(), pixels })
}
