//! pbrt-v4's tokens: bare words (directives, numbers, `true`/`false`),
//! quoted strings, `[` and `]`; `#` starts a comment to the end of the line.
//!
//! As pbrt-v4's tokenizer (`parser.cpp`): a bare word runs to the next space,
//! quote or bracket; a string may not cross a line end and knows the escapes
//! `\b \f \n \r \t \\ \' \"`. Every token carries its byte span, and the
//! [`Input`] reads the files of an `Include` as one stream of tokens, so a
//! directive's parameters may even continue in the file after the include.

use crate::error::{At, ErrorKind, Problem, Res};
use crate::source::{FileId, SourceMap, Span};
use std::ops::Range;

/// What a token is.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Tok {
    /// A directive name, a number or `true`/`false`.
    Word,
    /// A quoted string, escapes decoded.
    Str(String),
    /// `[`.
    Open,
    /// `]`.
    Close,
}

/// A token and where it is.
#[derive(Clone, Debug)]
pub(super) struct Token {
    pub tok: Tok,
    pub span: Span,
}

impl Token {
    pub fn at(&self) -> At {
        At::Src(self.span.clone())
    }

    /// The token's text as written (for a string: with its quotes).
    pub fn text<'a>(&self, sources: &'a SourceMap) -> &'a str {
        &sources.get(self.span.file).text[self.span.range.clone()]
    }

    /// "`text`" for messages, shortened when long.
    pub fn describe(&self, sources: &SourceMap) -> String {
        let t = self.text(sources);
        match t.char_indices().nth(40) {
            Some((i, _)) => format!("`{}...`", &t[..i]),
            None => format!("`{t}`"),
        }
    }
}

pub(super) fn syntax(message: impl Into<String>, at: At) -> Problem {
    Problem::new(ErrorKind::Syntax { format: "pbrt", message: message.into() }, at)
}

/// The next token of `text` from byte `pos` on, and the position after it.
pub(super) fn next_token(text: &str, file: FileId, pos: &mut usize) -> Res<Option<Token>> {
    let b = text.as_bytes();
    let span = |range| Span { file, range };
    loop {
        let start = *pos;
        let Some(&c) = b.get(start) else { return Ok(None) };
        match c {
            b' ' | b'\t' | b'\n' | b'\r' => *pos += 1,
            b'#' => {
                while *pos < b.len() && b[*pos] != b'\n' && b[*pos] != b'\r' {
                    *pos += 1;
                }
            }
            b'[' | b']' => {
                *pos += 1;
                let tok = if c == b'[' { Tok::Open } else { Tok::Close };
                return Ok(Some(Token { tok, span: span(start..start + 1) }));
            }
            b'"' => {
                let mut s = String::new();
                let mut i = start + 1;
                let mut run = i;
                loop {
                    match b.get(i) {
                        None => {
                            return Err(syntax(
                                "unterminated string: the file ends before its closing quote",
                                At::Src(span(start..b.len())),
                            ));
                        }
                        Some(b'\n') | Some(b'\r') => {
                            return Err(syntax(
                                "unterminated string: a string must end on the line it starts",
                                At::Src(span(start..i)),
                            )
                            .hint("add the closing `\"`"));
                        }
                        Some(b'"') => {
                            s.push_str(&text[run..i]);
                            *pos = i + 1;
                            return Ok(Some(Token { tok: Tok::Str(s), span: span(start..i + 1) }));
                        }
                        Some(b'\\') => {
                            s.push_str(&text[run..i]);
                            let decoded = match b.get(i + 1) {
                                Some(b'b') => '\u{8}',
                                Some(b'f') => '\u{c}',
                                Some(b'n') => '\n',
                                Some(b'r') => '\r',
                                Some(b't') => '\t',
                                Some(b'\\') => '\\',
                                Some(b'\'') => '\'',
                                Some(b'"') => '"',
                                _ => {
                                    let end = text[i + 1..].chars().next().map_or(i + 1, |ch| i + 1 + ch.len_utf8());
                                    return Err(syntax(
                                        "unknown escape in a string",
                                        At::Src(span(i..end.min(b.len()))),
                                    )
                                    .hint(r#"pbrt strings know \b \f \n \r \t \\ \' and \""#));
                                }
                            };
                            s.push(decoded);
                            i += 2;
                            run = i;
                        }
                        Some(_) => i += 1,
                    }
                }
            }
            _ => {
                let mut i = start;
                while i < b.len() && !matches!(b[i], b' ' | b'\t' | b'\n' | b'\r' | b'"' | b'[' | b']') {
                    i += 1;
                }
                *pos = i;
                return Ok(Some(Token { tok: Tok::Word, span: span(start..i) }));
            }
        }
    }
}

/// A word as a number, as the token path reads it: an integer (digits with
/// an optional sign, within i32 when `integer`), or with `integer` false any
/// decimal number that Rust reads and that fits an f32 (not `inf` or `nan`).
fn parse_number(w: &[u8], integer: bool) -> Option<f64> {
    let digits = w.strip_prefix(b"-").or_else(|| w.strip_prefix(b"+")).unwrap_or(w);
    if !digits.is_empty() && digits.len() <= 9 && digits.iter().all(u8::is_ascii_digit) {
        let v = digits.iter().fold(0i64, |v, &d| v * 10 + i64::from(d - b'0'));
        return Some(if w[0] == b'-' { -v } else { v } as f64);
    }
    if integer || !w.iter().all(|&c| c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.' | b'e' | b'E')) {
        return None;
    }
    if let Some(v) = fast_decimal(w) {
        return Some(v);
    }
    let v: f64 = std::str::from_utf8(w).ok()?.parse().ok()?;
    (v.is_finite() && v.abs() <= f64::from(f32::MAX)).then_some(v)
}

/// 10⁰ … 10¹⁵, each exact in f64.
const POW10: [f64; 16] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15];

/// `[-]digits.digits` with at most 15 digits in all, read exactly: the
/// digits are an integer below 2⁵³ and the power of ten at most 10¹⁵, both
/// exact in f64, so their quotient is the correctly rounded value (Clinger's
/// fast path), the value `str::parse` gives. `None` for anything else.
fn fast_decimal(w: &[u8]) -> Option<f64> {
    let (neg, rest) = match w.first()? {
        b'-' => (true, &w[1..]),
        b'+' => (false, &w[1..]),
        _ => (false, w),
    };
    let dot = rest.iter().position(|&c| c == b'.')?;
    let (int, frac) = (&rest[..dot], &rest[dot + 1..]);
    if int.len() + frac.len() > 15 || int.len() + frac.len() == 0 {
        return None;
    }
    let mut m = 0u64;
    for &c in int.iter().chain(frac) {
        if !c.is_ascii_digit() {
            return None;
        }
        m = m * 10 + u64::from(c - b'0');
    }
    let v = m as f64 / POW10[frac.len()];
    Some(if neg { -v } else { v })
}

/// The token stream of the scene file and the files it includes: `Include`
/// pushes a file, its end pops it.
pub(super) struct Input {
    /// The files being read, the innermost last, each with its position.
    stack: Vec<(FileId, usize)>,
    back: Option<Token>,
}

impl Input {
    pub fn new(root: FileId) -> Self {
        Self { stack: vec![(root, 0)], back: None }
    }

    /// The next token of the innermost file, or of the file that included
    /// it once it ends; `None` at the end of the scene file.
    pub fn next(&mut self, sources: &SourceMap) -> Res<Option<Token>> {
        if let Some(t) = self.back.take() {
            return Ok(Some(t));
        }
        while let Some((file, pos)) = self.stack.last_mut() {
            let text = &sources.get(*file).text;
            if let Some(t) = next_token(text, *file, pos)? {
                return Ok(Some(t));
            }
            self.stack.pop();
        }
        Ok(None)
    }

    /// The numbers of a `[ … ]` list whose `[` was just read, up to and
    /// with its `]`, read straight from the text (the token path costs a
    /// token per number; a million-triangle mesh is millions of them), each
    /// with its byte range. `None`, with nothing consumed, when the list
    /// holds anything the token path must judge: a string, a nested `[`, a
    /// word that is not a number (or, with `integers`, not an integer), a
    /// number too large for an f32, the end of the file.
    pub fn number_list(&mut self, sources: &SourceMap, integers: bool) -> Option<(Vec<f64>, Vec<Range<usize>>)> {
        if self.back.is_some() {
            return None;
        }
        let (file, pos) = *self.stack.last()?;
        let text = &sources.get(file).text;
        let b = text.as_bytes();
        let (mut values, mut spans) = (Vec::new(), Vec::new());
        let mut i = pos;
        loop {
            let c = *b.get(i)?;
            match c {
                b' ' | b'\t' | b'\n' | b'\r' => i += 1,
                b'#' => {
                    while i < b.len() && b[i] != b'\n' && b[i] != b'\r' {
                        i += 1;
                    }
                }
                b']' => {
                    self.stack.last_mut().expect("read above").1 = i + 1;
                    return Some((values, spans));
                }
                b'"' | b'[' => return None,
                _ => {
                    // One pass over the word: the digits as an integer, where
                    // the dot is, and whether anything else is there.
                    let start = i;
                    let neg = c == b'-';
                    if c == b'-' || c == b'+' {
                        i += 1;
                    }
                    let (mut m, mut digits, mut dot, mut plain) = (0u64, 0usize, None, true);
                    while i < b.len() && !matches!(b[i], b' ' | b'\t' | b'\n' | b'\r' | b'"' | b'[' | b']') {
                        let d = b[i].wrapping_sub(b'0');
                        if d < 10 {
                            m = m.wrapping_mul(10).wrapping_add(u64::from(d));
                            digits += 1;
                        } else if b[i] == b'.' && dot.is_none() {
                            dot = Some(digits);
                        } else {
                            plain = false;
                        }
                        i += 1;
                    }
                    let exact = plain && digits > 0 && digits <= 15;
                    let v = match (exact, dot) {
                        // Clinger's fast path: both exact in f64, one rounding.
                        (true, None) if !integers || digits <= 9 => m as f64,
                        (true, Some(d)) if !integers => m as f64 / POW10[digits - d],
                        _ => parse_number(&b[start..i], integers)?,
                    };
                    values.push(if neg && exact { -v } else { v });
                    spans.push(start..i);
                }
            }
        }
    }

    /// Gives a token back to be read again.
    pub fn unget(&mut self, t: Token) {
        debug_assert!(self.back.is_none());
        self.back = Some(t);
    }

    /// The next token, which must be there: `what` says what is expected
    /// after `after`.
    pub fn require(&mut self, sources: &SourceMap, what: &str, after: &Token) -> Res<Token> {
        match self.next(sources)? {
            Some(t) => Ok(t),
            None => Err(syntax(format!("the file ends where {what} is expected"), after.at())),
        }
    }

    /// Reads `file` next, from its start: its tokens come before the rest of
    /// the including file's.
    pub fn push(&mut self, file: FileId) {
        // `Include` reads its file name without reading ahead.
        debug_assert!(self.back.is_none());
        self.stack.push((file, 0));
    }

    /// How many files are open (the scene file is 1).
    pub fn depth(&self) -> usize {
        self.stack.len()
    }

    /// The files open, outermost first.
    pub fn files(&self) -> impl Iterator<Item = FileId> + '_ {
        self.stack.iter().map(|(f, _)| *f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fast_number_path_reads_what_str_parse_reads() {
        for w in [
            "0.5",
            "-1.25",
            "123456.789012",
            "0.000001",
            "+3.",
            ".5",
            "-0.0",
            "1.7976931",
            "999999999999999.",
            "12",
            "-7",
        ] {
            let want: f64 = w.parse().unwrap();
            assert_eq!(parse_number(w.as_bytes(), false).map(f64::to_bits), Some(want.to_bits()), "{w}");
        }
        // Not numbers, or for the token path to judge.
        for w in ["1e39", "inf", "nan", "1.2.3", "--1", "0x10", ""] {
            assert!(parse_number(w.as_bytes(), false).is_none_or(|v| v == w.parse::<f64>().unwrap()), "{w}");
        }
        assert_eq!(parse_number(b"1.5", true), None);
        assert_eq!(parse_number(b"-42", true), Some(-42.0));
    }

    fn all(text: &str) -> Res<Vec<(Tok, std::ops::Range<usize>)>> {
        let mut pos = 0;
        let mut out = Vec::new();
        while let Some(t) = next_token(text, FileId(0), &mut pos)? {
            out.push((t.tok, t.span.range));
        }
        Ok(out)
    }

    #[test]
    fn words_strings_brackets_and_comments() {
        let t = all("Shape \"sphere\"# c\n[1 -2.5e3]\"a\\\"b\"x").unwrap();
        assert_eq!(
            t,
            vec![
                (Tok::Word, 0..5),
                (Tok::Str("sphere".into()), 6..14),
                (Tok::Open, 18..19),
                (Tok::Word, 19..20),
                (Tok::Word, 21..27),
                (Tok::Close, 27..28),
                (Tok::Str("a\"b".into()), 28..34),
                (Tok::Word, 34..35),
            ]
        );
    }

    #[test]
    fn bad_strings_are_refused_with_their_place() {
        let e = all("Film \"rgb").unwrap_err();
        assert!(matches!(&*e.kind, ErrorKind::Syntax { message, .. } if message.starts_with("unterminated string")));
        assert_eq!(e.at.start(), Some(5));
        let e = all("\"ab\ncd\"").unwrap_err();
        assert!(e.hint.is_some());
        let e = all("\"a\\qb\"").unwrap_err();
        assert_eq!(e.at.start(), Some(2));
    }
}
