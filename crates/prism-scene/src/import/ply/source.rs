//! The body, value by value: ASCII (one element instance per line) or
//! binary in either byte order, behind one [`Source`] trait so the body is
//! read by one generic loop.

use super::header::Scalar;
use crate::import::Location;

/// Why a value could not be read.
pub(super) enum ValueError {
    /// The data ends (binary) or the line ends (ASCII) before the value.
    End,
    /// Text that is not a number of the declared type.
    Malformed(String),
}

/// The body, value by value.
pub(super) trait Source {
    /// Moves to the next element instance; false when the data has ended.
    fn start(&mut self) -> bool;
    /// A value of type `t` as `f32` (ASCII floats correctly rounded).
    fn float(&mut self, t: Scalar) -> Result<f32, ValueError>;
    /// A value of integer type `t`.
    fn int(&mut self, t: Scalar) -> Result<i64, ValueError>;
    /// Skips one value of type `t`.
    fn skip(&mut self, t: Scalar) -> Result<(), ValueError>;
    /// Ends the element instance; `Err` with the surplus text when an ASCII
    /// line holds more values than the element declares.
    fn finish(&mut self) -> Result<(), String>;
    /// Where the last value read (or the next, after `start`) is.
    fn here(&self) -> Location;
    /// Where the data ended.
    fn end_location(&self) -> Location;
    /// Bytes that could hold the rest of the data, for capping allocations.
    fn remaining(&self) -> usize;
    /// Bytes per element instance at least, given its binary minimum.
    fn min_size(&self, binary: usize) -> usize;
    /// A description of data after the last element, if any.
    fn trailing(&mut self) -> Option<String>;
}

pub(super) struct Ascii<'a> {
    pub bytes: &'a [u8],
    pub pos: usize,
    pub line: usize,
}

impl Ascii<'_> {
    fn token(&mut self) -> Option<&[u8]> {
        let b = self.bytes;
        while self.pos < b.len() && matches!(b[self.pos], b' ' | b'\t' | b'\r') {
            self.pos += 1;
        }
        if self.pos >= b.len() || b[self.pos] == b'\n' {
            return None;
        }
        let start = self.pos;
        while self.pos < b.len() && !matches!(b[self.pos], b' ' | b'\t' | b'\r' | b'\n') {
            self.pos += 1;
        }
        Some(&b[start..self.pos])
    }
}

fn text(tok: &[u8]) -> String {
    String::from_utf8_lossy(tok).into_owned()
}

/// A decimal integer with an optional sign, by hand: the hot loop of ASCII faces.
pub(super) fn parse_int(tok: &[u8]) -> Option<i64> {
    let (neg, digits) = match tok.first()? {
        b'-' => (true, &tok[1..]),
        b'+' => (false, &tok[1..]),
        _ => (false, tok),
    };
    if digits.is_empty() || digits.len() > 18 {
        // 18 digits always fit; longer is refused rather than checked.
        return None;
    }
    let mut v: i64 = 0;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        v = v * 10 + i64::from(d - b'0');
    }
    Some(if neg { -v } else { v })
}

impl Source for Ascii<'_> {
    fn start(&mut self) -> bool {
        // Skip blank lines.
        let b = self.bytes;
        let mut p = self.pos;
        let mut line = self.line;
        loop {
            while p < b.len() && matches!(b[p], b' ' | b'\t' | b'\r') {
                p += 1;
            }
            if p < b.len() && b[p] == b'\n' {
                p += 1;
                line += 1;
                continue;
            }
            break;
        }
        self.pos = p;
        self.line = line;
        p < b.len()
    }

    fn float(&mut self, t: Scalar) -> Result<f32, ValueError> {
        let tok = self.token().ok_or(ValueError::End)?;
        let s = std::str::from_utf8(tok).map_err(|_| ValueError::Malformed(text(tok)))?;
        let v = match t {
            Scalar::F32 => s.parse::<f32>().ok(),
            Scalar::F64 => s.parse::<f64>().ok().map(|v| v as f32),
            _ => parse_int(tok).map(|v| v as f32),
        };
        v.ok_or_else(|| ValueError::Malformed(s.to_owned()))
    }

    fn int(&mut self, _t: Scalar) -> Result<i64, ValueError> {
        let tok = self.token().ok_or(ValueError::End)?;
        parse_int(tok).ok_or_else(|| ValueError::Malformed(text(tok)))
    }

    fn skip(&mut self, _t: Scalar) -> Result<(), ValueError> {
        self.token().map(|_| ()).ok_or(ValueError::End)
    }

    fn finish(&mut self) -> Result<(), String> {
        if let Some(tok) = self.token() {
            let extra = text(tok);
            return Err(extra);
        }
        if self.pos < self.bytes.len() {
            self.pos += 1; // the newline
            self.line += 1;
        }
        Ok(())
    }

    fn here(&self) -> Location {
        Location::Line(self.line)
    }

    fn end_location(&self) -> Location {
        Location::Line(self.line)
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn min_size(&self, _binary: usize) -> usize {
        2 // one digit and a newline
    }

    fn trailing(&mut self) -> Option<String> {
        self.start().then(|| format!("ignored text after the last element, from line {}", self.line))
    }
}

/// A binary body; `BE` selects big-endian. Offsets in errors count from the
/// start of the file (`base` is the header's length).
pub(super) struct Binary<'a, const BE: bool> {
    pub bytes: &'a [u8],
    pub pos: usize,
    pub last: usize,
    pub base: usize,
}

impl<const BE: bool> Binary<'_, BE> {
    #[inline(always)]
    fn take<const N: usize>(&mut self) -> Result<[u8; N], ValueError> {
        self.last = self.pos;
        let Some(b) = self.bytes.get(self.pos..self.pos + N) else {
            return Err(ValueError::End);
        };
        self.pos += N;
        let mut a: [u8; N] = b.try_into().expect("N bytes");
        if BE {
            a.reverse();
        }
        Ok(a)
    }

    #[inline(always)]
    fn value(&mut self, t: Scalar) -> Result<f64, ValueError> {
        Ok(match t {
            Scalar::I8 => f64::from(i8::from_le_bytes(self.take()?)),
            Scalar::U8 => f64::from(u8::from_le_bytes(self.take()?)),
            Scalar::I16 => f64::from(i16::from_le_bytes(self.take()?)),
            Scalar::U16 => f64::from(u16::from_le_bytes(self.take()?)),
            Scalar::I32 => f64::from(i32::from_le_bytes(self.take()?)),
            Scalar::U32 => f64::from(u32::from_le_bytes(self.take()?)),
            Scalar::F32 => f64::from(f32::from_le_bytes(self.take()?)),
            Scalar::F64 => f64::from_le_bytes(self.take()?),
        })
    }
}

impl<const BE: bool> Source for Binary<'_, BE> {
    fn start(&mut self) -> bool {
        self.last = self.pos;
        self.pos < self.bytes.len()
    }

    #[inline]
    fn float(&mut self, t: Scalar) -> Result<f32, ValueError> {
        match t {
            Scalar::F32 => Ok(f32::from_le_bytes(self.take()?)),
            _ => self.value(t).map(|v| v as f32),
        }
    }

    #[inline]
    fn int(&mut self, t: Scalar) -> Result<i64, ValueError> {
        Ok(match t {
            Scalar::I8 => i64::from(i8::from_le_bytes(self.take()?)),
            Scalar::U8 => i64::from(u8::from_le_bytes(self.take()?)),
            Scalar::I16 => i64::from(i16::from_le_bytes(self.take()?)),
            Scalar::U16 => i64::from(u16::from_le_bytes(self.take()?)),
            Scalar::I32 => i64::from(i32::from_le_bytes(self.take()?)),
            Scalar::U32 => i64::from(u32::from_le_bytes(self.take()?)),
            // The header refuses float counts and indices; a float read as an
            // integer elsewhere is truncated.
            Scalar::F32 | Scalar::F64 => self.value(t)? as i64,
        })
    }

    fn skip(&mut self, t: Scalar) -> Result<(), ValueError> {
        self.last = self.pos;
        if self.bytes.len() - self.pos < t.size() {
            return Err(ValueError::End);
        }
        self.pos += t.size();
        Ok(())
    }

    fn finish(&mut self) -> Result<(), String> {
        Ok(())
    }

    fn here(&self) -> Location {
        Location::Byte((self.base + self.last) as u64)
    }

    fn end_location(&self) -> Location {
        Location::Byte((self.base + self.bytes.len()) as u64)
    }

    fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }

    fn min_size(&self, binary: usize) -> usize {
        binary
    }

    fn trailing(&mut self) -> Option<String> {
        let n = self.bytes.len() - self.pos;
        (n > 0).then(|| format!("ignored {n} bytes after the last element"))
    }
}
