//! Image files: writers for every output format, chosen by extension, and a
//! reader for the formats `prism compare` and the tests need.
//!
//! Every write goes to a temporary file next to the target ([`crate::atomic`]),
//! is flushed and fsynced, then renamed over the target: a crash or a full
//! disk never leaves a half-written image under the requested name.

use crate::Error;
use crate::atomic::{Temp, write_atomic};
use prism::image::srgb_to_linear;
use prism::math::Color;
use prism::{Image, ToneMap};
use std::fs::File;
use std::io::{BufRead, BufReader, Seek, Write};
use std::path::Path;

/// An image file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// 8-bit sRGB PNG.
    Png,
    /// Binary PPM (P6), 8-bit sRGB.
    Ppm,
    /// OpenEXR, linear 32-bit float RGB.
    Exr,
    /// Portable float map, linear 32-bit float RGB.
    Pfm,
}

/// Extensions Prism writes, for messages.
pub const EXTENSIONS: &str = ".png, .ppm, .exr or .pfm";

impl Format {
    /// The format named by a path's extension (case-insensitive); the error
    /// says what is wrong with the name.
    pub fn of(path: &Path) -> Result<Self, String> {
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("ppm") => Ok(Format::Ppm),
            Some("exr") => Ok(Format::Exr),
            Some("pfm") => Ok(Format::Pfm),
            Some(other) => Err(format!("unknown image extension '.{other}' (use {EXTENSIONS})")),
            None => Err(format!("no image extension (use {EXTENSIONS})")),
        }
    }

    /// The format an output path names, or the error of writing it.
    pub fn from_path(path: &Path) -> Result<Self, Error> {
        Self::of(path).map_err(|why| Error::write(path, why))
    }

    /// Whether the format stores linear floats (else 8-bit sRGB).
    pub fn is_float(self) -> bool {
        matches!(self, Format::Exr | Format::Pfm)
    }
}

/// Writes `image` to `path` in the format its extension names, atomically.
pub fn write_image(path: &Path, image: &Image) -> Result<(), Error> {
    write_image_mapped(path, image, ToneMap::Clamp, 0.0)
}

/// [`write_image`] with an exposure (in stops) and a tone curve for the 8-bit
/// formats; EXR and PFM store the linear values and ignore both.
pub fn write_image_mapped(path: &Path, image: &Image, map: ToneMap, exposure_stops: f32) -> Result<(), Error> {
    let format = Format::from_path(path)?;
    write_atomic(path, |w| encode_mapped(format, image, map, exposure_stops, w))
}

/// Checks, before a long render, that `path` names a known format and that a
/// file can be created next to it.
pub fn check_writable(path: &Path) -> Result<(), Error> {
    Format::from_path(path)?;
    if path.is_dir() {
        return Err(Error::write(path, "it is a directory"));
    }
    // Creating (and removing) the temporary now finds a missing or read-only
    // directory before the render rather than after it.
    Temp::create(path)?;
    Ok(())
}

/// Encodes `image` in `format` into `w`; the error says why.
pub fn encode<W: Write + Seek>(format: Format, image: &Image, w: &mut W) -> Result<(), String> {
    encode_mapped(format, image, ToneMap::Clamp, 0.0, w)
}

/// [`encode`] with an exposure and a tone curve for the 8-bit formats.
pub fn encode_mapped<W: Write + Seek>(
    format: Format,
    image: &Image,
    map: ToneMap,
    exposure_stops: f32,
    w: &mut W,
) -> Result<(), String> {
    let bytes = || image.to_srgb8_mapped(map, exposure_stops);
    match format {
        Format::Png => encode_png(image, &bytes(), w),
        Format::Ppm => encode_ppm(image, &bytes(), w).map_err(|e| crate::io_reason(&e)),
        Format::Exr => encode_exr(image, w),
        Format::Pfm => encode_pfm(image, w).map_err(|e| crate::io_reason(&e)),
    }
}

fn encode_png<W: Write>(image: &Image, bytes: &[u8], w: &mut W) -> Result<(), String> {
    use image::ImageEncoder;
    image::codecs::png::PngEncoder::new(w)
        .write_image(bytes, image.width, image.height, image::ExtendedColorType::Rgb8)
        .map_err(|e| format!("PNG encoding failed: {e}"))
}

fn encode_ppm<W: Write>(image: &Image, bytes: &[u8], w: &mut W) -> std::io::Result<()> {
    write!(w, "P6\n{} {}\n255\n", image.width, image.height)?;
    w.write_all(bytes)
}

fn encode_pfm<W: Write>(image: &Image, w: &mut W) -> std::io::Result<()> {
    // A negative scale means little-endian; rows run from the bottom up.
    write!(w, "PF\n{} {}\n-1.0\n", image.width, image.height)?;
    let mut row = Vec::with_capacity(image.width as usize * 12);
    for y in (0..image.height).rev() {
        row.clear();
        for x in 0..image.width {
            for v in image.get(x, y).to_array() {
                row.extend_from_slice(&v.to_le_bytes());
            }
        }
        w.write_all(&row)?;
    }
    Ok(())
}

fn encode_exr<W: Write + Seek>(image: &Image, w: &mut W) -> Result<(), String> {
    use exr::prelude::*;
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let c = image.get(x as u32, y as u32);
        (c.x, c.y, c.z)
    });
    // ZIP is lossless, so the file holds exactly the rendered floats.
    exr::prelude::Image::from_encoded_channels(
        (image.width as usize, image.height as usize),
        Encoding::SMALL_LOSSLESS,
        channels,
    )
    .write()
    .to_buffered(w)
    .map_err(|e| format!("EXR encoding failed: {e}"))
}

/// Reads an image as linear RGB: `.exr` and `.pfm` as stored, `.png` and
/// `.ppm` decoded from sRGB.
pub fn read_image(path: &Path) -> Result<Image, Error> {
    let fail = |why: String| Error::ReadImage { path: path.to_owned(), why };
    let format = Format::of(path).map_err(|_| fail(format!("unknown extension (use {EXTENSIONS})")))?;
    let open = || File::open(path).map(BufReader::new).map_err(|e| crate::io_reason(&e));
    let read = || match format {
        Format::Png => read_png(path),
        Format::Exr => read_exr(path),
        Format::Pfm => read_pfm(&mut open()?),
        Format::Ppm => {
            let (w, h, bytes) = read_ppm_bytes(&mut open()?)?;
            Ok(from_srgb8(w, h, &bytes))
        }
    };
    read().map_err(fail)
}

fn read_png(path: &Path) -> Result<Image, String> {
    let reader = image::ImageReader::open(path).map_err(|e| crate::io_reason(&e))?;
    let img = reader.with_guessed_format().map_err(|e| crate::io_reason(&e))?.decode().map_err(|e| e.to_string())?;
    let img = img.to_rgb32f();
    let pixels = img.pixels().map(|p| Color::from_array(p.0.map(srgb_to_linear))).collect();
    Ok(Image { width: img.width(), height: img.height(), pixels })
}

fn read_exr(path: &Path) -> Result<Image, String> {
    let img = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |size, _| Image::new(size.width() as u32, size.height() as u32),
        |image: &mut Image, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            let i = pos.y() * image.width as usize + pos.x();
            image.pixels[i] = Color::new(r, g, b);
        },
    )
    .map_err(|e| e.to_string())?;
    Ok(img.layer_data.channel_data.pixels)
}

fn from_srgb8(width: u32, height: u32, bytes: &[u8]) -> Image {
    let pixels = bytes
        .chunks_exact(3)
        .map(|c| Color::from_array([c[0], c[1], c[2]].map(|v| srgb_to_linear(v as f32 / 255.0))))
        .collect();
    Image { width, height, pixels }
}

/// Reads the whitespace-separated header fields of a PPM or PFM file, then
/// the single whitespace byte that ends the header.
fn header_fields<R: BufRead>(r: &mut R, n: usize) -> Result<Vec<String>, String> {
    let mut fields = Vec::new();
    let mut cur = String::new();
    let mut comment = false;
    loop {
        let mut b = [0u8];
        if r.read(&mut b).map_err(|e| crate::io_reason(&e))? == 0 {
            return Err("truncated header".into());
        }
        let c = b[0] as char;
        if comment {
            comment = c != '\n';
            continue;
        }
        if c == '#' && cur.is_empty() {
            comment = true;
        } else if c.is_ascii_whitespace() {
            if !cur.is_empty() {
                fields.push(std::mem::take(&mut cur));
                if fields.len() == n {
                    return Ok(fields);
                }
            }
        } else {
            if cur.len() >= 32 {
                return Err("malformed header".into());
            }
            cur.push(c);
        }
    }
}

fn parse_size(w: &str, h: &str) -> Result<(u32, u32), String> {
    let parse = |s: &str| s.parse::<u32>().ok().filter(|&v| v > 0);
    match (parse(w), parse(h)) {
        (Some(w), Some(h)) if w as u64 * h as u64 <= 1 << 30 => Ok((w, h)),
        _ => Err(format!("bad image size '{w} {h}'")),
    }
}

/// Reads a binary PPM (P6, maxval 255): width, height and the RGB bytes.
pub fn read_ppm_bytes<R: BufRead>(r: &mut R) -> Result<(u32, u32, Vec<u8>), String> {
    let f = header_fields(r, 4)?;
    if f[0] != "P6" {
        return Err("not a binary PPM (P6) file".into());
    }
    let (w, h) = parse_size(&f[1], &f[2])?;
    if f[3] != "255" {
        return Err("only 8-bit PPM (maxval 255) is supported".into());
    }
    let mut bytes = vec![0; w as usize * h as usize * 3];
    r.read_exact(&mut bytes).map_err(|_| "truncated pixel data".to_string())?;
    Ok((w, h, bytes))
}

/// Reads a PFM file (colour "PF" or grey "Pf", either byte order).
pub fn read_pfm<R: BufRead>(r: &mut R) -> Result<Image, String> {
    let f = header_fields(r, 4)?;
    let channels = match f[0].as_str() {
        "PF" => 3,
        "Pf" => 1,
        _ => return Err("not a PFM file".into()),
    };
    let (w, h) = parse_size(&f[1], &f[2])?;
    let scale: f32 = f[3]
        .parse()
        .ok()
        .filter(|s: &f32| *s != 0.0 && s.is_finite())
        .ok_or_else(|| format!("bad PFM scale '{}'", f[3]))?;
    let mut data = vec![0u8; w as usize * h as usize * channels * 4];
    r.read_exact(&mut data).map_err(|_| "truncated pixel data".to_string())?;
    let value = |i: usize| {
        let b: [u8; 4] = data[i * 4..i * 4 + 4].try_into().expect("4 bytes");
        if scale < 0.0 { f32::from_le_bytes(b) } else { f32::from_be_bytes(b) }
    };
    let mut image = Image::new(w, h);
    for y in 0..h as usize {
        // The file's first row is the bottom of the image.
        let row = h as usize - 1 - y;
        for x in 0..w as usize {
            let i = (row * w as usize + x) * channels;
            image.pixels[y * w as usize + x] =
                if channels == 3 { Color::new(value(i), value(i + 1), value(i + 2)) } else { Color::splat(value(i)) };
        }
    }
    Ok(image)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;
    use std::path::PathBuf;
    use std::sync::atomic::{AtomicU64, Ordering};

    /// A fresh directory under the system temp dir, removed on drop.
    struct TempDir(PathBuf);

    impl TempDir {
        fn new(tag: &str) -> Self {
            static N: AtomicU64 = AtomicU64::new(0);
            let p = std::env::temp_dir().join(format!(
                "prism-output-{tag}-{}-{}",
                std::process::id(),
                N.fetch_add(1, Ordering::Relaxed)
            ));
            fs::create_dir_all(&p).unwrap();
            Self(p)
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = fs::remove_dir_all(&self.0);
        }
    }

    /// 3×2, with values that exercise the encodings: exact sRGB endpoints,
    /// a mid grey, out-of-range and fractional floats.
    fn sample() -> Image {
        Image {
            width: 3,
            height: 2,
            pixels: vec![
                Color::new(0.0, 0.5, 1.0),
                Color::new(2.0, -1.0, 0.25),
                Color::new(0.1, 0.2, 0.3),
                Color::new(1.0, 0.0, 0.0),
                Color::new(0.0, 1.0, 0.0),
                Color::new(1e-3, 123.456, 0.75),
            ],
        }
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> =
            fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        v.sort();
        v
    }

    #[test]
    fn formats_follow_the_extension_case_insensitively() {
        assert_eq!(Format::from_path(Path::new("a.PNG")).unwrap(), Format::Png);
        assert_eq!(Format::from_path(Path::new("d/a.Exr")).unwrap(), Format::Exr);
        assert_eq!(Format::from_path(Path::new("a.ppm")).unwrap(), Format::Ppm);
        assert_eq!(Format::from_path(Path::new("a.pfm")).unwrap(), Format::Pfm);
        let e = Format::from_path(Path::new("a.tiff")).unwrap_err().to_string();
        assert!(e.contains("'.tiff'") && e.contains(".png"), "{e}");
        let e = Format::from_path(Path::new("a")).unwrap_err().to_string();
        assert!(e.contains("no image extension"), "{e}");
    }

    #[test]
    fn png_holds_the_srgb_bytes() {
        let d = TempDir::new("png");
        let p = d.0.join("a.png");
        write_image(&p, &sample()).unwrap();
        let back = image::open(&p).unwrap().to_rgb8();
        assert_eq!(back.dimensions(), (3, 2));
        assert_eq!(back.into_raw(), sample().to_srgb8());
        assert_eq!(entries(&d.0), ["a.png"]);
        // Reading decodes to linear: each value within one 8-bit step.
        let lin = read_image(&p).unwrap();
        let expect: Vec<u8> = sample().to_srgb8();
        assert_eq!(lin.to_srgb8(), expect);
    }

    #[test]
    fn ppm_holds_the_srgb_bytes() {
        let d = TempDir::new("ppm");
        let p = d.0.join("a.ppm");
        write_image(&p, &sample()).unwrap();
        let raw = fs::read(&p).unwrap();
        assert!(raw.starts_with(b"P6\n3 2\n255\n"));
        let (w, h, bytes) = read_ppm_bytes(&mut &raw[..]).unwrap();
        assert_eq!((w, h), (3, 2));
        assert_eq!(bytes, sample().to_srgb8());
        assert_eq!(read_image(&p).unwrap().to_srgb8(), sample().to_srgb8());
    }

    #[test]
    fn exr_holds_the_exact_floats() {
        let d = TempDir::new("exr");
        let p = d.0.join("a.exr");
        write_image(&p, &sample()).unwrap();
        assert_eq!(read_image(&p).unwrap(), sample());
        assert_eq!(entries(&d.0), ["a.exr"]);
    }

    #[test]
    fn pfm_holds_the_exact_floats_bottom_row_first() {
        let d = TempDir::new("pfm");
        let p = d.0.join("a.pfm");
        write_image(&p, &sample()).unwrap();
        let raw = fs::read(&p).unwrap();
        let header = b"PF\n3 2\n-1.0\n";
        assert!(raw.starts_with(header));
        assert_eq!(raw.len(), header.len() + 3 * 2 * 3 * 4);
        // The first stored pixel is the bottom-left one, little-endian.
        let first = f32::from_le_bytes(raw[header.len()..header.len() + 4].try_into().unwrap());
        assert_eq!(first, sample().get(0, 1).x);
        assert_eq!(read_image(&p).unwrap(), sample());
    }

    #[test]
    fn big_endian_and_grey_pfm_are_read() {
        let mut raw = b"Pf\n2 1\n1.0\n".to_vec();
        for v in [0.5f32, 3.0] {
            raw.extend_from_slice(&v.to_be_bytes());
        }
        let img = read_pfm(&mut &raw[..]).unwrap();
        assert_eq!(img.pixels, [Color::splat(0.5), Color::splat(3.0)]);
    }

    #[test]
    fn malformed_files_are_errors_not_panics() {
        assert!(read_pfm(&mut &b"PF\n2 2\n-1.0\n\0\0"[..]).is_err());
        assert!(read_pfm(&mut &b"PF\n0 2\n-1.0\n"[..]).is_err());
        assert!(read_pfm(&mut &b"PF\n2 2\n0\n"[..]).is_err());
        assert!(read_ppm_bytes(&mut &b"P3\n1 1\n255\n"[..]).is_err());
        assert!(read_ppm_bytes(&mut &b"P6\n1 1\n65535\n"[..]).is_err());
        assert!(read_ppm_bytes(&mut &b"P6\n99999 99999\n255\n"[..]).is_err());
        assert!(read_ppm_bytes(&mut &b"P6"[..]).is_err());
    }

    #[test]
    fn overwrites_atomically_and_leaves_no_temporary() {
        let d = TempDir::new("over");
        let p = d.0.join("a.pfm");
        fs::write(&p, b"old").unwrap();
        write_image(&p, &sample()).unwrap();
        assert_eq!(read_image(&p).unwrap(), sample());
        assert_eq!(entries(&d.0), ["a.pfm"]);
    }

    #[test]
    fn failed_writes_leave_nothing_behind() {
        let d = TempDir::new("fail");
        let target = d.0.join("a.png");
        let e = write_atomic(&target, |w| {
            w.write_all(b"partial").map_err(|e| e.to_string())?;
            Err("disk on fire".to_string())
        })
        .unwrap_err();
        assert!(e.to_string().contains("disk on fire"));
        assert!(entries(&d.0).is_empty());
        let missing = d.0.join("no/such/dir/a.png");
        let e = write_image(&missing, &sample()).unwrap_err().to_string();
        assert!(e.contains("does not exist"), "{e}");
        let e = check_writable(&d.0.join("a.jpg")).unwrap_err().to_string();
        assert!(e.contains("unknown image extension"), "{e}");
        check_writable(&target).unwrap();
        assert!(entries(&d.0).is_empty());
    }
}
