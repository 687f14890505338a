//! `EXT_meshopt_compression` and its successor `KHR_meshopt_compression`:
//! buffer views whose bytes are meshoptimizer streams, decoded with
//! `meshoptimizer-rs` (a pure-Rust port of meshoptimizer 1.3's codecs).
//!
//! The view's extension names the compressed bytes (`buffer`, `byteOffset`,
//! `byteLength`), their layout (`count` elements of `byteStride` bytes), the
//! codec (`mode`: `ATTRIBUTES`, `TRIANGLES`, `INDICES`) and a filter applied
//! after it (`NONE`, `OCTAHEDRAL`, `QUATERNION`, `EXPONENTIAL`, and for KHR
//! `COLOR`). The decoded bytes replace the view's own, which lie in a fallback
//! buffer that is never read. The KHR extension is the EXT one plus version 1
//! of the attribute codec (header `0xa1`) and the `COLOR` filter; an EXT view
//! holding either is refused, as its specification says.
//!
//! A view is decoded when an accessor or image first reads it, once. Before
//! anything is allocated its decoded size (in 4-byte words) is charged to the
//! file's element budget (`Tables::charge`), and the decoder checks that the
//! stream is at least as long as its layout needs, so a small stream that
//! claims gigabytes is refused without the memory.

use super::accessor::Tables;
use super::container::Buffer;
use super::json::{Obj, R};
use meshoptimizer_rs::codec::{self, decode_vertex_version};
use meshoptimizer_rs::{Error, Limits, Workspace};
use serde_json::Value;

/// The two names of the extension, the ratified EXT one first.
pub(super) const NAMES: [&str; 2] = ["EXT_meshopt_compression", "KHR_meshopt_compression"];

/// Whether the document lists either name in `extensionsUsed` or `extensionsRequired`.
pub(super) fn used(root: &Obj) -> R<bool> {
    let mut any = false;
    for key in ["extensionsUsed", "extensionsRequired"] {
        any |= root.array(key)?.iter().any(|v| v.as_str().is_some_and(|s| NAMES.contains(&s)));
    }
    Ok(any)
}

/// Whether `buffer` is tagged as a fallback (`extensions.<name>.fallback: true`).
pub(super) fn tagged_fallback(buffer: &Obj) -> R<bool> {
    let Some(ext) = buffer.opt_obj("extensions")? else { return Ok(false) };
    for name in NAMES {
        if let Some(e) = ext.opt_obj(name)?
            && e.opt_bool("fallback")? == Some(true)
        {
            return Ok(true);
        }
    }
    Ok(false)
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Mode {
    Attributes,
    Triangles,
    Indices,
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Filter {
    None,
    Octahedral,
    Quaternion,
    Exponential,
    Color,
}

/// The bytes of `bufferViews[v]` (`view`, of `byte_length` and `byte_stride`)
/// decoded, or `None` when the view is not compressed.
pub(super) fn decoded<'a>(
    t: &Tables<'a>,
    v: usize,
    view: &Obj<'a>,
    byte_length: u64,
    byte_stride: Option<usize>,
) -> R<Option<&'a [u8]>> {
    let Some(exts) = view.opt_obj("extensions")? else { return Ok(None) };
    let found: Vec<&str> = NAMES.into_iter().filter(|n| exts.has(n)).collect();
    let name = match found[..] {
        [] => return Ok(None),
        [name] => name,
        _ => {
            return Err(t
                .cx
                .at(&exts.path, "a buffer view may use EXT_meshopt_compression or KHR_meshopt_compression, not both"));
        }
    };
    let cell = &t.decoded[v];
    if let Some(bytes) = cell.get() {
        return Ok(Some(bytes));
    }
    let ext = exts.opt_obj(name)?.ok_or_else(|| t.cx.at(&exts.key_path(name), "expected an object"))?;
    let bytes = decode(t, v, name, &ext, byte_length, byte_stride)?;
    Ok(Some(cell.get_or_init(|| bytes)))
}

/// Reads, checks and decodes the extension object `ext` (named `name`) of `bufferViews[v]`.
fn decode(t: &Tables, v: usize, name: &str, ext: &Obj, byte_length: u64, byte_stride: Option<usize>) -> R<Vec<u8>> {
    let cx = t.cx;
    let khr = name == NAMES[1];
    let b = ext.index("buffer", "buffers", t.buffers.len())?;
    let Buffer::Bytes(buffer) = &t.buffers[b] else {
        return Err(cx.at(
            &ext.key_path("buffer"),
            format!(
                "buffers[{b}] is a fallback buffer (no data is read from it); the compressed data must be in another"
            ),
        ));
    };
    let offset = ext.opt_uint("byteOffset")?.unwrap_or(0);
    let length = ext.uint("byteLength")?;
    let source = offset
        .checked_add(length)
        .filter(|&end| end <= buffer.len() as u64)
        .map(|end| &buffer[offset as usize..end as usize])
        .ok_or_else(|| {
            cx.at(
                &ext.path,
                format!(
                    "byteOffset {offset} + byteLength {length} is past the end of buffers[{b}] ({} bytes)",
                    buffer.len()
                ),
            )
        })?;
    let stride = ext.uint("byteStride")?;
    let count = ext.uint("count")?;
    let mode_at = ext.key_path("mode");
    let mode = match ext.opt_str("mode")? {
        Some("ATTRIBUTES") => Mode::Attributes,
        Some("TRIANGLES") => Mode::Triangles,
        Some("INDICES") => Mode::Indices,
        Some(other) => return Err(cx.at(&mode_at, format!("{other:?}: expected ATTRIBUTES, TRIANGLES or INDICES"))),
        None => return Err(cx.at(&mode_at, "missing (required)")),
    };
    let filter_at = ext.key_path("filter");
    let filter = match ext.opt_str("filter")? {
        None | Some("NONE") => Filter::None,
        Some("OCTAHEDRAL") => Filter::Octahedral,
        Some("QUATERNION") => Filter::Quaternion,
        Some("EXPONENTIAL") => Filter::Exponential,
        Some("COLOR") if khr => Filter::Color,
        Some("COLOR") => {
            return Err(
                cx.at(&filter_at, "COLOR is a filter of KHR_meshopt_compression, not of EXT_meshopt_compression")
            );
        }
        Some(other) => {
            let names = if khr {
                "NONE, OCTAHEDRAL, QUATERNION, EXPONENTIAL or COLOR"
            } else {
                "NONE, OCTAHEDRAL, QUATERNION or EXPONENTIAL"
            };
            return Err(cx.at(&filter_at, format!("{other:?}: expected {names}")));
        }
    };
    check_layout(ext, mode, filter, stride, count)?;
    let view_path = format!("bufferViews[{v}]");
    if !khr
        && let Some(s) = byte_stride
        && s as u64 != stride
    {
        return Err(cx.at(
            &format!("{view_path}.byteStride"),
            format!("{s}, but its {name} has byteStride {stride}: they must match"),
        ));
    }
    let bytes = count.checked_mul(stride);
    if bytes != Some(byte_length) {
        return Err(cx.at(
            &format!("{view_path}.byteLength"),
            format!(
                "{byte_length}, but its {name} decodes count {count} × byteStride {stride} bytes: they must be equal"
            ),
        ));
    }
    // byte_length is a real view of a buffer the file declared, so it fits in memory's address range.
    let (count, stride) = (count as usize, stride as usize);
    // Charged before anything is allocated: a huge layout over a tiny stream is refused here.
    t.spend(byte_length.div_ceil(4), &ext.path, || {
        format!(
            "decoding the {byte_length} bytes of bufferViews[{v}] from {length} compressed bytes would read more out of \
             this file than its element budget (16 four-byte words per byte of its buffers, plus 65536, shared with \
             its accessors): an absurd count"
        )
    })?;
    if mode == Mode::Attributes && !khr && decode_vertex_version(source) == Ok(1) {
        return Err(cx.at(
            &ext.path,
            "the stream is version 1 of the attribute codec (header byte 0xa1), which EXT_meshopt_compression does \
             not allow (KHR_meshopt_compression does)",
        ));
    }
    let what = match mode {
        Mode::Attributes => "ATTRIBUTES",
        Mode::Triangles => "TRIANGLES",
        Mode::Indices => "INDICES",
    };
    let fail = |e: Error, stage: &str| {
        let why = match e {
            Error::InvalidStream => {
                format!("is malformed or truncated: {length} bytes do not decode to {count} elements of {stride} bytes")
            }
            Error::UnsupportedVersion => format!(
                "has an unknown header byte {:#04x} (a codec version Prism does not decode)",
                source.first().copied().unwrap_or(0)
            ),
            Error::NumericalFailure => "holds a value the filter cannot decode (a zero-length vector)".to_owned(),
            other => format!("does not decode: {other}"),
        };
        cx.at(&ext.path, format!("the {what} stream of bufferViews[{v}] ({name}){stage} {why}"))
    };
    let mut ws =
        Workspace::new(Limits { max_bytes: (byte_length as usize).saturating_add(1 << 16), ..Limits::default() });
    let mut out = match mode {
        Mode::Attributes => codec::decode_vertex_buffer(count, stride, source, &mut ws),
        Mode::Triangles => codec::decode_index_buffer(count, stride, source, &mut ws),
        Mode::Indices => codec::decode_index_sequence(count, stride, source, &mut ws),
    }
    .map_err(|e| fail(e, ""))?;
    let filtered = match filter {
        Filter::None => Ok(()),
        Filter::Octahedral => codec::decode_filter_oct(&mut out, count, stride, &mut ws),
        Filter::Quaternion => codec::decode_filter_quat(&mut out, count, stride, &mut ws),
        Filter::Exponential => codec::decode_filter_exp(&mut out, count, stride, &mut ws),
        Filter::Color => codec::decode_filter_color(&mut out, count, stride, &mut ws),
    };
    filtered.map_err(|e| fail(e, ", after its filter,"))?;
    if out.len() as u64 != byte_length {
        return Err(cx.at(&ext.path, format!("decoded {} bytes, not the view's {byte_length}", out.len())));
    }
    Ok(out)
}

/// The specification's rules for `mode`, `filter`, `byteStride` and `count`,
/// each refusal at the property at fault.
fn check_layout(ext: &Obj, mode: Mode, filter: Filter, stride: u64, count: u64) -> R<()> {
    let at = |key: &str, msg: String| Err(ext.cx.at(&ext.key_path(key), msg));
    if count == 0 {
        return at("count", "must be at least 1".into());
    }
    match mode {
        Mode::Attributes if !(4..=256).contains(&stride) || !stride.is_multiple_of(4) => {
            return at("byteStride", format!("{stride}: ATTRIBUTES needs a multiple of 4 from 4 to 256"));
        }
        Mode::Triangles | Mode::Indices if stride != 2 && stride != 4 => {
            return at("byteStride", format!("{stride}: indices are 2 or 4 bytes"));
        }
        Mode::Triangles if !count.is_multiple_of(3) => {
            return at("count", format!("{count}: TRIANGLES needs a multiple of 3 indices"));
        }
        Mode::Triangles | Mode::Indices if filter != Filter::None => {
            return at("filter", "TRIANGLES and INDICES take no filter (NONE)".into());
        }
        _ => {}
    }
    let fits = match filter {
        Filter::None => true,
        Filter::Octahedral | Filter::Color => stride == 4 || stride == 8,
        Filter::Quaternion => stride == 8,
        Filter::Exponential => stride.is_multiple_of(4),
    };
    if !fits {
        let needs = match filter {
            Filter::Quaternion => "8",
            Filter::Exponential => "a multiple of 4",
            _ => "4 or 8",
        };
        let name = match ext.map.get("filter") {
            Some(Value::String(s)) => s.as_str(),
            _ => "the filter",
        };
        return at("filter", format!("{name} needs byteStride {needs}, and this view's is {stride}"));
    }
    Ok(())
}
