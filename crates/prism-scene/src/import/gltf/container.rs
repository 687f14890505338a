//! The bytes around the JSON: the GLB container, data URIs, external files and buffers.

use super::super::Location;
use super::json::{Cx, Obj, R, element};
use crate::FileDigest;
use serde_json::Value;
use std::path::{Path, PathBuf};

const GLB_MAGIC: u32 = 0x4654_6C67; // "glTF"
const CHUNK_JSON: u32 = 0x4E4F_534A; // "JSON"
const CHUNK_BIN: u32 = 0x004E_4942; // "BIN\0"

/// The parts of a GLB file: its JSON chunk (with its byte offset) and its BIN chunk.
pub(super) struct Glb<'a> {
    pub json: &'a [u8],
    pub json_offset: u64,
    pub bin: Option<&'a [u8]>,
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
}

/// Splits a GLB file into its chunks, refusing a bad header or chunk lengths past the end.
pub(super) fn split_glb<'a>(cx: Cx<'_>, bytes: &'a [u8]) -> R<Glb<'a>> {
    let byte = |at: usize, msg: String| cx.located(Location::Byte(at as u64), msg);
    if bytes.len() < 12 {
        return Err(byte(0, format!("the file is {} bytes, shorter than the 12-byte GLB header", bytes.len())));
    }
    if u32_at(bytes, 0) != GLB_MAGIC {
        return Err(byte(
            0,
            format!("bad magic {:?}: a GLB file starts with \"glTF\"", String::from_utf8_lossy(&bytes[..4])),
        ));
    }
    let version = u32_at(bytes, 4);
    if version != 2 {
        return Err(byte(4, format!("GLB version {version}: Prism reads version 2 (glTF 2.0)")));
    }
    let length = u32_at(bytes, 8) as usize;
    if length > bytes.len() {
        return Err(byte(
            8,
            format!("the header's length {length} is past the end of the file ({} bytes)", bytes.len()),
        ));
    }
    let bytes = &bytes[..length];
    let mut at = 12;
    let mut json = None;
    let mut bin = None;
    while at < bytes.len() {
        if bytes.len() - at < 8 {
            return Err(byte(at, format!("a chunk header needs 8 bytes, the file has {} left", bytes.len() - at)));
        }
        let len = u32_at(bytes, at) as usize;
        let kind = u32_at(bytes, at + 4);
        let start = at + 8;
        if len > bytes.len() - start {
            return Err(byte(
                at,
                format!(
                    "chunk length {len} runs past the end of the file ({} bytes left after its header)",
                    bytes.len() - start
                ),
            ));
        }
        let data = &bytes[start..start + len];
        match kind {
            CHUNK_JSON if json.is_none() && at == 12 => json = Some((data, start as u64)),
            _ if at == 12 => {
                return Err(byte(
                    at + 4,
                    format!("the first chunk has type {kind:#010x}: a GLB file starts with its JSON chunk"),
                ));
            }
            CHUNK_BIN if bin.is_none() => bin = Some(data),
            // Further chunks are for extensions; the specification says to skip them.
            _ => {}
        }
        at = start + len;
    }
    let Some((json, json_offset)) = json else {
        return Err(byte(12, "the file has no chunks: a GLB file starts with its JSON chunk".into()));
    };
    Ok(Glb { json, json_offset, bin })
}

/// Decodes standard base64 (padding optional); the error says at which character it fails.
fn base64(text: &str) -> Result<Vec<u8>, String> {
    let text = text.trim_end_matches('=');
    let mut out = Vec::with_capacity(text.len() / 4 * 3 + 3);
    let (mut acc, mut bits) = (0u32, 0u32);
    for (i, c) in text.bytes().enumerate() {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return Err(format!("invalid base64 character {:?} at character {i} of the data", c as char)),
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
            acc &= (1 << bits) - 1;
        }
    }
    if bits == 6 {
        return Err("truncated base64 data (a lone final character)".into());
    }
    Ok(out)
}

/// What a `uri` names: embedded bytes (with their media type) or a file.
pub(super) enum Uri {
    Data { mime: String, bytes: Vec<u8> },
    File(PathBuf),
}

/// Resolves a `uri` at JSON path `at`: a base64 data URI, or a relative file path
/// (percent-decoded) resolved against `dir`. Other URLs are refused.
pub(super) fn resolve_uri(cx: Cx<'_>, at: &str, uri: &str, dir: &Path) -> R<Uri> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let Some((header, data)) = rest.split_once(',') else {
            return Err(cx.at(at, "a data URI needs a comma before its data"));
        };
        let Some(mime) = header.strip_suffix(";base64") else {
            return Err(cx.at(at, "only base64 data URIs (\"data:…;base64,…\") are supported"));
        };
        let bytes = base64(data).map_err(|e| cx.at(at, e))?;
        return Ok(Uri::Data { mime: mime.to_owned(), bytes });
    }
    if let Some((scheme, _)) = uri.split_once(':')
        && scheme.len() > 1
        && scheme.bytes().all(|b| b.is_ascii_alphanumeric() || b"+.-".contains(&b))
    {
        return Err(cx.at(at, format!("{scheme}: URIs are not read: only relative file paths and data URIs")));
    }
    let decoded = percent_decode(uri).map_err(|e| cx.at(at, e))?;
    Ok(Uri::File(dir.join(decoded)))
}

fn percent_decode(uri: &str) -> Result<String, String> {
    let b = uri.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = b.get(i + 1..i + 3).and_then(|h| std::str::from_utf8(h).ok());
            let Some(v) = hex.and_then(|h| u8::from_str_radix(h, 16).ok()) else {
                return Err(format!("bad percent escape at character {i} of the URI"));
            };
            out.push(v);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| "the URI's percent escapes are not UTF-8".into())
}

/// Reads a file a `uri` names, saying what it is for when it cannot.
pub(super) fn read_file(cx: Cx<'_>, at: &str, what: &str, path: &Path) -> R<Vec<u8>> {
    std::fs::read(path)
        .map_err(|e| cx.at(at, format!("cannot read {what} file {}: {}", path.display(), crate::error::io_reason(&e))))
}

/// A buffer of the document: its bytes, or a meshopt fallback that is not read.
pub(super) enum Buffer {
    Bytes(Vec<u8>),
    /// A buffer only compressed views name (`EXT_meshopt_compression`'s
    /// "fallback buffers"): tagged `fallback: true`, or without a `uri` in a
    /// file that uses the extension. Its bytes are never read, only its
    /// declared `byteLength` checked, so a placeholder of no data costs nothing.
    Fallback {
        byte_length: u64,
    },
}

impl Buffer {
    /// Its length in bytes, read or declared.
    pub fn len(&self) -> u64 {
        match self {
            Self::Bytes(b) => b.len() as u64,
            Self::Fallback { byte_length } => *byte_length,
        }
    }
}

/// Every buffer of the document, loaded and checked against its `byteLength`;
/// `meshopt` says whether the file uses meshopt compression, whose fallback
/// buffers are not read. Also returns the digests of the external buffer files read.
pub(super) fn load_buffers(
    cx: Cx<'_>,
    items: &[Value],
    dir: &Path,
    glb_bin: Option<&[u8]>,
    meshopt: bool,
) -> R<(Vec<Buffer>, Vec<FileDigest>)> {
    let mut out = Vec::with_capacity(items.len());
    let mut files = Vec::new();
    for i in 0..items.len() {
        let buffer: Obj = element(cx, items, i, "buffers")?;
        let declared = buffer.uint("byteLength")?;
        if declared == 0 {
            return Err(cx.at(&buffer.key_path("byteLength"), "must be at least 1"));
        }
        if super::meshopt::tagged_fallback(&buffer)? {
            out.push(Buffer::Fallback { byte_length: declared });
            continue;
        }
        let uri_at = buffer.key_path("uri");
        let (mut bytes, source) = match buffer.opt_str("uri")? {
            Some(uri) => match resolve_uri(cx, &uri_at, uri, dir)? {
                Uri::Data { bytes, .. } => (bytes, "its data URI".to_owned()),
                Uri::File(path) => {
                    let bytes = read_file(cx, &uri_at, "buffer", &path)?;
                    files.push(FileDigest::of(&path, &bytes));
                    (bytes, format!("file {}", path.display()))
                }
            },
            None => match glb_bin {
                Some(bin) if i == 0 => (bin.to_vec(), "the GLB BIN chunk".to_owned()),
                // The extension's placeholder: `{ "byteLength": N }`, which only compressed views may name.
                _ if meshopt => {
                    out.push(Buffer::Fallback { byte_length: declared });
                    continue;
                }
                _ => {
                    let why = if glb_bin.is_some() { "only buffers[0] may use it" } else { "the file has none" };
                    return Err(
                        cx.at(&uri_at, format!("missing: a buffer without a uri is the GLB BIN chunk, and {why}"))
                    );
                }
            },
        };
        if (bytes.len() as u64) < declared {
            return Err(cx.at(
                &buffer.path,
                format!("{source} holds {} bytes, shorter than its byteLength {declared}", bytes.len()),
            ));
        }
        // A GLB BIN chunk may be padded by up to 3 bytes; only the declared length is the buffer.
        bytes.truncate(declared as usize);
        out.push(Buffer::Bytes(bytes));
    }
    Ok((out, files))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_round_trips_all_paddings() {
        assert_eq!(base64("").unwrap(), b"");
        assert_eq!(base64("Zg==").unwrap(), b"f");
        assert_eq!(base64("Zm8=").unwrap(), b"fo");
        assert_eq!(base64("Zm9v").unwrap(), b"foo");
        assert_eq!(base64("Zm9vYg").unwrap(), b"foob");
        assert!(base64("Zm9v!").unwrap_err().contains("at character 4"));
        assert!(base64("Zm9vY").is_err());
    }

    #[test]
    fn percent_escapes_decode() {
        assert_eq!(percent_decode("a%20b.bin").unwrap(), "a b.bin");
        assert!(percent_decode("a%2").is_err());
        assert!(percent_decode("a%zzb").is_err());
    }
}
