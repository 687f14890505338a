//! Buffer views and accessors: every bound checked before a byte is read or a
//! vector sized from a count.

use super::container::Buffer;
use super::json::{Cx, R, element};
use super::meshopt;
use serde_json::Value;
use std::cell::{Cell, OnceCell};

/// Accessors without a buffer view read as zeros; more elements than this is
/// an absurd count rather than a mesh.
const MAX_ZERO_ELEMENTS: u64 = 1 << 24;

/// Elements a file may have read out of it per byte of its buffers: each
/// byte read once is at most one element, so this lets one accessor be
/// shared by many primitives while a small file cannot expand without bound.
const ELEMENTS_PER_BYTE: u64 = 16;

/// Elements any file may have read beyond that (zero-filled accessors too).
const ELEMENTS_FREE: u64 = 1 << 16;

/// The top-level arrays accessors read through.
pub(super) struct Tables<'a> {
    pub cx: Cx<'a>,
    pub accessors: &'a [Value],
    pub views: &'a [Value],
    pub buffers: &'a [Buffer],
    /// Each buffer view's bytes once decoded, for views compressed with
    /// meshopt (`meshopt.rs`): decoded when an accessor or image first reads them.
    pub decoded: &'a [OnceCell<Vec<u8>>],
    /// Elements that may still be read out of the file (see [`Tables::charge`]).
    budget: Cell<u64>,
}

impl<'a> Tables<'a> {
    /// The tables over `buffers`, with `decoded` one cell per buffer view.
    pub fn new(
        cx: Cx<'a>,
        accessors: &'a [Value],
        views: &'a [Value],
        buffers: &'a [Buffer],
        decoded: &'a [OnceCell<Vec<u8>>],
    ) -> Self {
        // Only bytes read count: a fallback buffer's declared length is no data.
        let bytes: u64 = buffers.iter().filter(|b| matches!(b, Buffer::Bytes(_))).map(Buffer::len).sum();
        let budget = Cell::new(bytes.saturating_mul(ELEMENTS_PER_BYTE).saturating_add(ELEMENTS_FREE));
        Self { cx, accessors, views, buffers, decoded, budget }
    }

    /// Charges `acc`'s elements, before they are read into a vector, to the
    /// file's budget of [`ELEMENTS_PER_BYTE`] per buffer byte (plus
    /// [`ELEMENTS_FREE`]): accessors re-read by many primitives, or zero-filled
    /// ones of huge counts, are refused before anything is allocated.
    pub fn charge(&self, acc: &Accessor, at: &str) -> R<()> {
        self.spend(acc.count as u64, at, || {
            format!(
                "reading the {} elements of accessors[{}] would read more elements out of this file than \
                 {ELEMENTS_PER_BYTE} per byte of its buffers (plus {ELEMENTS_FREE}): an accessor shared by too \
                 many primitives, or an absurd count",
                acc.count, acc.index
            )
        })
    }

    /// Takes `n` elements from the budget, or refuses at `at` with `why`.
    pub fn spend(&self, n: u64, at: &str, why: impl FnOnce() -> String) -> R<()> {
        let left = self.budget.get();
        if n > left {
            return Err(self.cx.at(at, why()));
        }
        self.budget.set(left - n);
        Ok(())
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Component {
    I8,
    U8,
    I16,
    U16,
    U32,
    F32,
}

impl Component {
    fn from_code(code: u64) -> Option<Self> {
        Some(match code {
            5120 => Self::I8,
            5121 => Self::U8,
            5122 => Self::I16,
            5123 => Self::U16,
            5125 => Self::U32,
            5126 => Self::F32,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Self::I8 | Self::U8 => 1,
            Self::I16 | Self::U16 => 2,
            Self::U32 | Self::F32 => 4,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::I8 => "BYTE (5120)",
            Self::U8 => "UNSIGNED_BYTE (5121)",
            Self::I16 => "SHORT (5122)",
            Self::U16 => "UNSIGNED_SHORT (5123)",
            Self::U32 => "UNSIGNED_INT (5125)",
            Self::F32 => "FLOAT (5126)",
        }
    }
}

/// A checked accessor: `count` elements of `width` components, each element
/// at `offset + k·stride` in `data` (all in bounds), or all zeros without data.
pub(super) struct Accessor<'a> {
    pub index: usize,
    pub component: Component,
    pub normalized: bool,
    pub type_name: &'a str,
    pub count: usize,
    data: Option<(&'a [u8], usize, usize)>,
}

/// Views `bufferViews[v]`: the bytes of its buffer it covers (decoded, for a
/// view compressed with meshopt), and its stride.
pub(super) fn view<'a>(t: &Tables<'a>, v: usize) -> R<(&'a [u8], Option<usize>)> {
    let view = element(t.cx, t.views, v, "bufferViews")?;
    let b = view.index("buffer", "buffers", t.buffers.len())?;
    let offset = view.opt_uint("byteOffset")?.unwrap_or(0);
    let length = view.uint("byteLength")?;
    if length == 0 {
        return Err(t.cx.at(&view.key_path("byteLength"), "must be at least 1"));
    }
    let buffer = &t.buffers[b];
    let end = offset.checked_add(length).filter(|&e| e <= buffer.len()).ok_or_else(|| {
        t.cx.at(
            &view.path,
            format!(
                "byteOffset {offset} + byteLength {length} is past the end of buffers[{b}] ({} bytes)",
                buffer.len()
            ),
        )
    })?;
    let stride = match view.opt_uint("byteStride")? {
        None => None,
        Some(s) if (4..=252).contains(&s) && s % 4 == 0 => Some(s as usize),
        Some(s) => {
            return Err(t.cx.at(&view.key_path("byteStride"), format!("{s}: must be a multiple of 4 from 4 to 252")));
        }
    };
    if let Some(bytes) = meshopt::decoded(t, v, &view, length, stride)? {
        return Ok((bytes, stride));
    }
    match buffer {
        Buffer::Bytes(bytes) => Ok((&bytes[offset as usize..end as usize], stride)),
        Buffer::Fallback { .. } => Err(t.cx.at(
            &view.key_path("buffer"),
            format!(
                "buffers[{b}] is a meshopt fallback buffer, which holds no data Prism reads: only a view \
                 compressed with EXT_meshopt_compression or KHR_meshopt_compression may name it"
            ),
        )),
    }
}

/// Checks `accessors[a]` against its buffer view.
pub(super) fn accessor<'a>(t: &Tables<'a>, a: usize) -> R<Accessor<'a>> {
    let acc = element(t.cx, t.accessors, a, "accessors")?;
    let code = acc.uint("componentType")?;
    let component = Component::from_code(code)
        .ok_or_else(|| t.cx.at(&acc.key_path("componentType"), format!("{code} is not a glTF component type")))?;
    let type_name = acc.opt_str("type")?.ok_or_else(|| t.cx.at(&acc.key_path("type"), "missing (required)"))?;
    let width = match type_name {
        "SCALAR" => 1,
        "VEC2" => 2,
        "VEC3" => 3,
        "VEC4" | "MAT2" => 4,
        "MAT3" => 9,
        "MAT4" => 16,
        _ => return Err(t.cx.at(&acc.key_path("type"), format!("{type_name:?} is not a glTF accessor type"))),
    };
    let normalized = acc.opt_bool("normalized")?.unwrap_or(false);
    let count = acc.uint("count")?;
    if count == 0 {
        return Err(t.cx.at(&acc.key_path("count"), "must be at least 1"));
    }
    if acc.has("sparse") {
        return Err(t.cx.at(&acc.key_path("sparse"), "sparse accessors are not supported"));
    }
    let elem = width * component.size();
    let offset = acc.opt_uint("byteOffset")?.unwrap_or(0);
    let Some(v) = acc.opt_index("bufferView", "bufferViews", t.views.len())? else {
        if count > MAX_ZERO_ELEMENTS {
            return Err(t.cx.at(
                &acc.key_path("count"),
                format!("{count} elements without a bufferView: an absurd count (at most {MAX_ZERO_ELEMENTS})"),
            ));
        }
        return Ok(Accessor { index: a, component, normalized, type_name, count: count as usize, data: None });
    };
    let (bytes, stride) = view(t, v)?;
    let stride = stride.unwrap_or(elem);
    if stride < elem {
        return Err(t.cx.at(
            &format!("bufferViews[{v}].byteStride"),
            format!("{stride} is smaller than the {elem}-byte elements of accessors[{a}] ({type_name})"),
        ));
    }
    // u64 arithmetic: count and offset come from the file and may be huge.
    let end = (count - 1)
        .checked_mul(stride as u64)
        .and_then(|x| x.checked_add(offset))
        .and_then(|x| x.checked_add(elem as u64));
    if end.is_none_or(|e| e > bytes.len() as u64) {
        return Err(t.cx.at(
            &acc.path,
            format!(
                "byteOffset {offset} + (count {count} − 1) × stride {stride} + element {elem} bytes is past the end \
                 of bufferViews[{v}] ({} bytes)",
                bytes.len()
            ),
        ));
    }
    let data = Some((bytes, offset as usize, stride));
    Ok(Accessor { index: a, component, normalized, type_name, count: count as usize, data })
}

impl Accessor<'_> {
    /// "VEC2 of UNSIGNED_SHORT (5123)", for messages.
    pub fn describe(&self) -> String {
        let norm = if self.normalized { "normalized " } else { "" };
        format!("accessors[{}] is {} of {norm}{}", self.index, self.type_name, self.component.name())
    }

    /// Component `c` of element `k` as a number (raw integer or float), in bounds by construction.
    fn raw(&self, k: usize, c: usize) -> f64 {
        let Some((bytes, offset, stride)) = self.data else { return 0.0 };
        let at = offset + k * stride + c * self.component.size();
        let b = &bytes[at..at + self.component.size()];
        match self.component {
            Component::I8 => f64::from(b[0] as i8),
            Component::U8 => f64::from(b[0]),
            Component::I16 => f64::from(i16::from_le_bytes([b[0], b[1]])),
            Component::U16 => f64::from(u16::from_le_bytes([b[0], b[1]])),
            Component::U32 => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            Component::F32 => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        }
    }

    /// Integer component of an index accessor.
    pub fn uint(&self, k: usize) -> u32 {
        self.raw(k, 0) as u32
    }

    /// Element `k` as floats, normalized integers mapped to 0..1 (unsigned) or −1..1 (signed).
    pub fn floats<const N: usize>(&self, k: usize) -> [f32; N] {
        let scale = match (self.normalized, self.component) {
            (true, Component::U8) => 1.0 / 255.0,
            (true, Component::U16) => 1.0 / 65535.0,
            (true, Component::I8) => 1.0 / 127.0,
            (true, Component::I16) => 1.0 / 32767.0,
            _ => 1.0,
        };
        let mut out = [0.0; N];
        for (c, o) in out.iter_mut().enumerate() {
            let x = self.raw(k, c);
            *o = (if self.normalized { (x * scale).max(-1.0) } else { x }) as f32;
        }
        out
    }
}
