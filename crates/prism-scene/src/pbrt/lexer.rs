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
