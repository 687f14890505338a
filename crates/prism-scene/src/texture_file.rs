//! Image textures from PNG, JPEG, TGA or BMP files (and Radiance HDR and
//! OpenEXR for radiance), sRGB-decoded to linear RGB.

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

/// A reader of `bytes` (format from their content, else, as TGA has no
/// signature, from `path`'s extension) whose header declares at most
/// [`MAX_PIXELS`], with the decoder's allocations bounded.
fn reader<'a>(bytes: &'a [u8], path: Option<&Path>) -> Result<image::ImageReader<Cursor<&'a [u8]>>, String> {
    let open = || {
        let mut r = image::ImageReader::new(Cursor::new(bytes)).with_guessed_format().map_err(|e| io_reason(&e))?;
        if r.format().is_none()
            && let Some(format) = path.and_then(|p| image::ImageFormat::from_path(p).ok())
        {
            r.set_format(format);
        }
        Ok::<_, String>(r)
    };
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

/// Reads and decodes `path` (format from its content, or its extension),
/// ignoring alpha.
pub(crate) fn load(path: &Path) -> Result<(ImageTexture, FileDigest), String> {
    let (bytes, digest) = read(path)?;
    Ok((convert(reader(&bytes, Some(path))?.decode())?, digest))
}

/// Reads and decodes `path` with its 8-bit values as they are, `v/255`
/// (Mitsuba's `raw` bitmaps: normal and bump maps are data, not colours).
pub(crate) fn load_raw(path: &Path) -> Result<(ImageTexture, FileDigest), String> {
    let (bytes, digest) = read(path)?;
    Ok((convert_with(reader(&bytes, Some(path))?.decode(), |v| f32::from(v) / 255.0)?, digest))
}

/// Decodes an image held in memory with its 8-bit values as they are, `v/255`
/// (as [`load_raw`]).
pub(crate) fn decode_raw(bytes: &[u8]) -> Result<ImageTexture, String> {
    convert_with(reader(bytes, None)?.decode(), |v| f32::from(v) / 255.0)
}

/// Reads `path`'s alpha channel, its 8-bit values as they are (`v/255`,
/// glTF's alpha is linear), grey in every channel; `None` where the image
/// has no alpha (it is opaque).
pub(crate) fn load_alpha(path: &Path) -> Result<(Option<ImageTexture>, FileDigest), String> {
    let (bytes, digest) = read(path)?;
    Ok((alpha_of(reader(&bytes, Some(path))?.decode())?, digest))
}

/// An image held in memory's alpha channel, as [`load_alpha`].
pub(crate) fn decode_alpha(bytes: &[u8]) -> Result<Option<ImageTexture>, String> {
    alpha_of(reader(bytes, None)?.decode())
}

fn alpha_of(decoded: image::ImageResult<image::DynamicImage>) -> Result<Option<ImageTexture>, String> {
    let decoded = decoded.map_err(reason)?;
    if !decoded.color().has_alpha() {
        return Ok(None);
    }
    let rgba = decoded.into_rgba8();
    if rgba.width() == 0 || rgba.height() == 0 {
        return Err("the image has no pixels".into());
    }
    let alpha = rgba.pixels().map(|p| p[3]).collect();
    Ok(Some(ImageTexture::from_bytes(rgba.width(), rgba.height(), 1, alpha, table(|v| f32::from(v) / 255.0))))
}

/// Reads an image whose values are radiance: Radiance HDR and OpenEXR are
/// linear already; 8-bit formats are sRGB-decoded.
pub(crate) fn load_linear(path: &Path) -> Result<(ImageTexture, FileDigest), String> {
    let (bytes, digest) = read(path)?;
    Ok((decode_linear(&bytes, path)?, digest))
}

fn decode_linear(bytes: &[u8], path: &Path) -> Result<ImageTexture, String> {
    let reader = reader(bytes, Some(path))?;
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
    Ok(ImageTexture::new(rgb.width(), rgb.height(), pixels))
}

/// Decodes an image held in memory (format from its content), ignoring alpha.
pub(crate) fn decode(bytes: &[u8]) -> Result<ImageTexture, String> {
    convert(reader(bytes, None)?.decode())
}

fn convert(decoded: image::ImageResult<image::DynamicImage>) -> Result<ImageTexture, String> {
    convert_with(decoded, |v| srgb_to_linear(f32::from(v) / 255.0))
}

/// The image's RGB as 8-bit values (a grey image's one channel), each
/// read as `value` gives: the decoder's buffer kept as it is where it is
/// already 8-bit RGB or grey.
fn convert_with(
    decoded: image::ImageResult<image::DynamicImage>,
    value: impl Fn(u8) -> f32,
) -> Result<ImageTexture, String> {
    use image::DynamicImage::{ImageLuma8, ImageLumaA8};
    let decoded = decoded.map_err(reason)?;
    let (w, h) = (decoded.width(), decoded.height());
    if w == 0 || h == 0 {
        return Err("the image has no pixels".into());
    }
    let (channels, bytes) = match decoded {
        ImageLuma8(g) => (1, g.into_raw()),
        ImageLumaA8(_) => (1, decoded.into_luma8().into_raw()),
        _ => (3, decoded.into_rgb8().into_raw()),
    };
    Ok(ImageTexture::from_bytes(w, h, channels, bytes, table(value)))
}

/// The value of each byte.
fn table(value: impl Fn(u8) -> f32) -> [f32; 256] {
    std::array::from_fn(|b| value(b as u8))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// TGA has no signature, so a `.tga` file is read by its extension; BMP
    /// by its content. Both decode to the same linear texels as PNG.
    #[test]
    fn tga_and_bmp_textures_decode() {
        let img = image::RgbImage::from_raw(2, 1, vec![255, 0, 0, 0, 128, 255]).unwrap();
        let dir = std::env::temp_dir().join(format!("prism-texture-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for (name, format) in [("t.tga", image::ImageFormat::Tga), ("t.bmp", image::ImageFormat::Bmp)] {
            let mut bytes = Vec::new();
            img.write_to(&mut Cursor::new(&mut bytes), format).unwrap();
            let path = dir.join(name);
            std::fs::write(&path, &bytes).unwrap();
            let (tex, _) = load(&path).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert_eq!((tex.width(), tex.height()), (2, 1), "{name}");
            assert_eq!(tex.pixel(0), Vec3::new(1.0, 0.0, 0.0), "{name}");
            assert_eq!(tex.pixel(1), Vec3::new(0.0, srgb_to_linear(128.0 / 255.0), 1.0), "{name}");
        }
        // Without an extension that names it, TGA bytes are not guessed.
        let mut tga = Vec::new();
        img.write_to(&mut Cursor::new(&mut tga), image::ImageFormat::Tga).unwrap();
        assert!(decode(&tga).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
