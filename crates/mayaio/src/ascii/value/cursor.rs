//! Reading value tokens straight from a statement's bytes: numbers parsed in place (no
//! allocation per number), strings borrowed unless they hold escapes. The token rules are
//! the lexer's ([`crate::ascii::lexer`]): whitespace and comments separate tokens, barewords
//! end at whitespace, `;`, quotes, parentheses, braces and commas.

use std::borrow::Cow;

use crate::ascii::codepage::CodePage;
use crate::ascii::{lexer, scan, text};

/// A decoding problem at a byte offset of the statement's text.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DecodeError {
    pub offset: usize,
    pub expected: String,
    pub found: String,
}

pub type DResult<T> = Result<T, DecodeError>;

/// A string value: its start offset, its raw bytes as written, and its unescaped bytes.
pub type StringToken<'a> = (usize, &'a [u8], Cow<'a, [u8]>);

pub(crate) fn err<T>(
    offset: usize,
    expected: impl Into<String>,
    found: impl Into<String>,
) -> DResult<T> {
    Err(DecodeError {
        offset,
        expected: expected.into(),
        found: found.into(),
    })
}

/// Byte classes: 1 whitespace, 2 other bareword terminators, 4 `/` (may start a comment).
static CLASS: [u8; 256] = {
    let mut t = [0u8; 256];
    t[b' ' as usize] = 1;
    t[b'\t' as usize] = 1;
    t[b'\n' as usize] = 1;
    t[b'\r' as usize] = 1;
    t[0x0b] = 1;
    t[0x0c] = 1;
    t[b';' as usize] = 2;
    t[b'"' as usize] = 2;
    t[b'(' as usize] = 2;
    t[b')' as usize] = 2;
    t[b'{' as usize] = 2;
    t[b'}' as usize] = 2;
    t[b',' as usize] = 2;
    t[0] = 2;
    t[b'/' as usize] = 4;
    t
};

#[inline]
fn is_space(b: u8) -> bool {
    CLASS[b as usize] == 1
}

/// What the next token is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Next {
    End,
    Semicolon,
    String,
    Paren,
    Brace,
    Comma,
    /// A bareword: number, word or flag (see [`Cursor::bareword`]).
    Bare,
    Other,
}

/// A position in a statement's text.
#[derive(Debug, Clone)]
pub(crate) struct Cursor<'a> {
    pub text: &'a [u8],
    pub pos: usize,
    /// Where reading stops (the statement's end, or the first flag after the values).
    pub end: usize,
    /// How the file's strings group bytes into characters: in a double-byte code page a
    /// 0x5C trail byte belongs to its character and never escapes what follows.
    pub cp: CodePage,
}

/// Powers of ten exactly representable as doubles.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parses a decimal number exactly when that is cheap (Clinger's fast path: at most 15
/// significant digits... up to 2^53 and a power of ten below 1e23), else `None`.
#[inline]
fn fast_f64(s: &[u8]) -> Option<f64> {
    let (neg, digits) = match s.first()? {
        b'-' => (true, &s[1..]),
        b'+' => (false, &s[1..]),
        _ => (false, s),
    };
    let mut mantissa: u64 = 0;
    let mut count = 0usize;
    let mut frac = 0i32;
    let mut i = 0;
    let mut seen_dot = false;
    let mut any = false;
    while let Some(&b) = digits.get(i) {
        if b.is_ascii_digit() {
            any = true;
            if count < 19 {
                mantissa = mantissa * 10 + (b - b'0') as u64;
                if mantissa != 0 {
                    count += 1;
                }
            } else {
                return None;
            }
            if seen_dot {
                frac += 1;
            }
        } else if b == b'.' && !seen_dot {
            seen_dot = true;
        } else {
            break;
        }
        i += 1;
    }
    if !any {
        return None;
    }
    let mut exp: i32 = 0;
    if let Some(&b) = digits.get(i) {
        if b != b'e' && b != b'E' {
            return None;
        }
        i += 1;
        let mut eneg = false;
        match digits.get(i) {
            Some(b'-') => {
                eneg = true;
                i += 1
            }
            Some(b'+') => i += 1,
            _ => {}
        }
        let start = i;
        while let Some(&d) = digits.get(i) {
            if !d.is_ascii_digit() || i - start > 4 {
                return None;
            }
            exp = exp * 10 + (d - b'0') as i32;
            i += 1;
        }
        if i == start || i != digits.len() {
            return None;
        }
        if eneg {
            exp = -exp;
        }
    }
    if mantissa > (1u64 << 53) {
        return None;
    }
    let e = exp - frac;
    let m = mantissa as f64;
    let v = if mantissa == 0 {
        0.0
    } else if (0..=22).contains(&e) {
        m * POW10[e as usize]
    } else if (-22..0).contains(&e) {
        m / POW10[(-e) as usize]
    } else {
        return None;
    };
    Some(if neg { -v } else { v })
}

/// Parses a number token the way Maya spells numbers (see [`lexer::is_number`]).
#[inline]
pub(crate) fn parse_number(s: &[u8]) -> Option<f64> {
    if let Some(v) = fast_f64(s) {
        return Some(v);
    }
    // std's parser is exact and fast; it also takes inf/nan spellings, like the lexer.
    let st = std::str::from_utf8(s).ok()?;
    if let Ok(v) = st.parse::<f64>() {
        return Some(v);
    }
    if !lexer::is_number(s) {
        return None;
    }
    text::parse_f64(s)
}

/// Parses an integer token (also `1e+2`-style integral doubles Maya never writes but MEL
/// accepts).
#[inline]
pub(crate) fn parse_int(s: &[u8]) -> Option<i64> {
    let (neg, digits) = match s.first()? {
        b'-' => (true, &s[1..]),
        b'+' => (false, &s[1..]),
        _ => (false, s),
    };
    if !digits.is_empty() && digits.len() <= 18 && digits.iter().all(u8::is_ascii_digit) {
        let mut v: i64 = 0;
        for &d in digits {
            v = v * 10 + (d - b'0') as i64;
        }
        return Some(if neg { -v } else { v });
    }
    let f = parse_number(s)?;
    (f.fract() == 0.0 && f.abs() < 9.2e18).then_some(f as i64)
}

impl<'a> Cursor<'a> {
    pub fn new(text: &'a [u8], pos: usize) -> Self {
        Cursor {
            text,
            pos,
            end: text.len(),
            cp: CodePage::SingleByte,
        }
    }

    /// The same cursor reading strings per character of code page `cp`.
    pub fn in_code_page(mut self, cp: CodePage) -> Self {
        self.cp = cp;
        self
    }

    /// Past the string opening at `open` ([`scan::string_end_in`]), with the single-byte
    /// code page's quote-to-quote scan inlined here: value decoding ends a string per
    /// string value, and the double-byte walk made the shared function too large to inline.
    #[inline(always)]
    fn string_end(&self, open: usize) -> Result<usize, (scan::Problem, usize)> {
        if self.cp.is_double_byte() {
            scan::string_end_in(self.text, open, self.cp)
        } else {
            scan::string_end(self.text, open)
        }
    }

    /// Skips whitespace and comments.
    #[inline(always)]
    pub fn skip_space(&mut self) {
        let t = self.text;
        loop {
            while self.pos < self.end && is_space(t[self.pos]) {
                self.pos += 1;
            }
            if self.pos + 1 < self.end && t[self.pos] == b'/' {
                match t[self.pos + 1] {
                    b'/' => {
                        self.pos = memchr::memchr(b'\n', &t[self.pos..self.end])
                            .map_or(self.end, |i| self.pos + i);
                        continue;
                    }
                    b'*' => {
                        self.pos = memchr::memmem::find(&t[self.pos + 2..self.end], b"*/")
                            .map_or(self.end, |i| self.pos + 2 + i + 2);
                        continue;
                    }
                    _ => {}
                }
            }
            return;
        }
    }

    /// The kind of the next token (after skipping space).
    #[inline(always)]
    pub fn peek(&mut self) -> Next {
        self.skip_space();
        match self.text.get(self.pos) {
            _ if self.pos >= self.end => Next::End,
            None => Next::End,
            Some(b';') => Next::Semicolon,
            Some(b'"') => Next::String,
            Some(b'(') => Next::Paren,
            Some(b'{') => Next::Brace,
            Some(b',') => Next::Comma,
            Some(b')') | Some(b'}') | Some(0) => Next::Other,
            Some(_) => Next::Bare,
        }
    }

    /// True at the end of the values: `;`, the end, or a flag (flags after values).
    #[inline]
    pub fn at_values_end(&mut self) -> bool {
        match self.peek() {
            Next::End | Next::Semicolon => true,
            Next::Bare => self.peek_flag().is_some(),
            _ => false,
        }
    }

    /// The bareword at the cursor (call after [`Cursor::peek`] said `Bare`), without moving.
    #[inline(always)]
    fn bare_span(&self) -> (usize, usize) {
        let t = self.text;
        let start = self.pos;
        let mut p = start;
        while p < self.end {
            let class = CLASS[t[p] as usize];
            if class != 0 && (class != 4 || matches!(t.get(p + 1), Some(b'/') | Some(b'*'))) {
                break;
            }
            p += 1;
        }
        (start, p)
    }

    /// If the next token is a flag (`-type`), its name without the dash.
    pub fn peek_flag(&mut self) -> Option<&'a [u8]> {
        if self.peek() != Next::Bare {
            return None;
        }
        let (s, e) = self.bare_span();
        let w = &self.text[s..e];
        (lexer::classify(w) == lexer::TokenKind::Flag).then(|| &w[1..])
    }

    /// Takes the next bareword (number, word or flag).
    #[inline(always)]
    pub fn bareword(&mut self) -> Option<(usize, &'a [u8])> {
        if self.peek() != Next::Bare {
            return None;
        }
        let (s, e) = self.bare_span();
        self.pos = e;
        Some((s, &self.text[s..e]))
    }

    /// A description of the next token, for errors.
    pub fn describe_next(&mut self) -> String {
        match self.peek() {
            Next::End => "end of statement".into(),
            Next::Semicolon => "';'".into(),
            Next::Bare => {
                let (s, e) = self.bare_span();
                crate::error::describe_bytes(&self.text[s..e])
            }
            Next::String => {
                let end = self.string_end(self.pos).unwrap_or(self.end).min(self.end);
                let s = &self.text[self.pos..end];
                crate::error::describe_bytes(&s[..s.len().min(40)])
            }
            _ => crate::error::describe_bytes(
                &self.text[self.pos..(self.pos + 1).min(self.text.len())],
            ),
        }
    }

    /// The next number.
    #[inline]
    pub fn f64(&mut self, what: &str) -> DResult<f64> {
        let at = self.pos;
        if let Some((s, w)) = self.bareword() {
            if let Some(v) = parse_number(w) {
                return Ok(v);
            }
            return err(s, what, crate::error::describe_bytes(w));
        }
        self.pos = at;
        let found = self.describe_next();
        err(self.pos, what, found)
    }

    /// The next integer.
    #[inline]
    pub fn i64(&mut self, what: &str) -> DResult<i64> {
        let at = self.pos;
        if let Some((s, w)) = self.bareword() {
            if let Some(v) = parse_int(w) {
                return Ok(v);
            }
            return err(s, what, crate::error::describe_bytes(w));
        }
        self.pos = at;
        let found = self.describe_next();
        err(self.pos, what, found)
    }

    /// The next count (a non-negative integer that the remaining bytes could hold:
    /// each counted item needs at least `min_bytes` bytes), against allocation bombs.
    pub fn count(&mut self, what: &str, min_bytes: usize) -> DResult<usize> {
        let at = self.pos;
        let n = self.i64(what)?;
        if n < 0 {
            return err(at, what, n.to_string());
        }
        let room = (self.end.saturating_sub(self.pos)) / min_bytes.max(1) + 1;
        if n as u64 > room as u64 {
            return err(
                at,
                format!("{what} that the statement's bytes can hold"),
                n.to_string(),
            );
        }
        Ok(n as usize)
    }

    /// The next boolean: `yes/no`, `on/off`, `true/false` or a number (non-zero is true).
    pub fn bool(&mut self, what: &str) -> DResult<bool> {
        let at = self.pos;
        if let Some((s, w)) = self.bareword() {
            if let Some(b) = text::parse_bool(w) {
                return Ok(b);
            }
            if let Some(v) = parse_number(w) {
                return Ok(v != 0.0);
            }
            return err(s, what, crate::error::describe_bytes(w));
        }
        self.pos = at;
        let found = self.describe_next();
        err(self.pos, what, found)
    }

    /// The next bareword as text.
    pub fn word(&mut self, what: &str) -> DResult<(usize, &'a [u8])> {
        match self.bareword() {
            Some(x) => Ok(x),
            None => {
                let found = self.describe_next();
                err(self.pos, what, found)
            }
        }
    }

    /// The next string (`"..."` or `( "a" + "b" )`), escapes resolved; also a bareword
    /// when `allow_word` (reference edits write some node names unquoted). Returns the
    /// token's start offset, its raw bytes and the value.
    pub fn string(&mut self, what: &str, allow_word: bool) -> DResult<StringToken<'a>> {
        match self.peek() {
            Next::String => {
                let start = self.pos;
                let end = match self.string_end(start) {
                    Ok(e) if e <= self.end => e,
                    _ => {
                        return err(
                            start,
                            "'\"' closing the string opened here",
                            "end of statement",
                        )
                    }
                };
                self.pos = end;
                let raw = &self.text[start..end];
                Ok((start, raw, text::unescape_in(raw, self.cp)))
            }
            Next::Paren => {
                let start = self.pos;
                let mut out = Vec::new();
                self.pos += 1;
                let mut expect_string = true;
                loop {
                    match self.peek() {
                        Next::String if expect_string => {
                            let s = self.pos;
                            let e = match self.string_end(s) {
                                Ok(e) if e <= self.end => e,
                                _ => {
                                    return err(
                                        s,
                                        "'\"' closing the string opened here",
                                        "end of statement",
                                    )
                                }
                            };
                            text::unescape_into_in(&self.text[s + 1..e - 1], &mut out, self.cp);
                            self.pos = e;
                            expect_string = false;
                        }
                        Next::Bare if !expect_string => {
                            let (s, w) = self.bareword().unwrap_or((self.pos, b""));
                            if w != b"+" {
                                return err(
                                    s,
                                    "'+' or ')' in a string concatenation",
                                    crate::error::describe_bytes(w),
                                );
                            }
                            expect_string = true;
                        }
                        Next::Other if !expect_string && self.text.get(self.pos) == Some(&b')') => {
                            self.pos += 1;
                            return Ok((start, &self.text[start..self.pos], Cow::Owned(out)));
                        }
                        _ => {
                            let found = self.describe_next();
                            return err(
                                self.pos,
                                "a string concatenation ( \"a\" + \"b\" )",
                                found,
                            );
                        }
                    }
                }
            }
            Next::Bare if allow_word => {
                let (s, w) = self.bareword().unwrap_or((self.pos, b""));
                Ok((s, w, Cow::Borrowed(w)))
            }
            _ => {
                let found = self.describe_next();
                err(self.pos, what, found)
            }
        }
    }

    /// Skips a `{ ... }` group (strings inside may hold braces) and returns its bytes.
    pub fn braces(&mut self) -> DResult<(usize, &'a [u8])> {
        if self.peek() != Next::Brace {
            let found = self.describe_next();
            return err(self.pos, "'{'", found);
        }
        let start = self.pos;
        let mut depth = 0usize;
        while self.pos < self.end {
            match self.text[self.pos] {
                b'"' => match self.string_end(self.pos) {
                    Ok(e) if e <= self.end => {
                        self.pos = e;
                        continue;
                    }
                    _ => {
                        return err(
                            self.pos,
                            "'\"' closing the string opened here",
                            "end of statement",
                        )
                    }
                },
                b'{' => depth += 1,
                b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        self.pos += 1;
                        return Ok((start, &self.text[start..self.pos]));
                    }
                }
                _ => {}
            }
            self.pos += 1;
        }
        err(start, "'}' closing this brace", "end of statement")
    }

    /// Takes one token of any kind (for opaque payloads and unknown records).
    pub fn skip_token(&mut self) -> DResult<()> {
        match self.peek() {
            Next::String | Next::Paren => self.string("a value", false).map(|_| ()),
            Next::Brace => self.braces().map(|_| ()),
            Next::Bare => {
                self.bareword();
                Ok(())
            }
            Next::Comma | Next::Other => {
                self.pos += 1;
                Ok(())
            }
            Next::End | Next::Semicolon => {
                let found = self.describe_next();
                err(self.pos, "a value", found)
            }
        }
    }

    /// Consumes the `;` (and nothing else may follow but space).
    pub fn finish(&mut self) -> DResult<()> {
        match self.peek() {
            Next::End => Ok(()),
            Next::Semicolon => {
                self.pos += 1;
                Ok(())
            }
            _ => {
                let found = self.describe_next();
                err(self.pos, "the end of the values (';')", found)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::excessive_precision)]
    fn numbers_parse_exactly() {
        for s in [
            "0",
            "-0",
            "1",
            "-1.5",
            ".5",
            "1e+20",
            "-1e+30",
            "3.4028234663852886e+38",
            "0.99999997156724674",
            "1.0433200969828249e-07",
            "-4.2066309562858749e-16",
            "12345678901234567890",
            "1.",
            "5e-324",
            "inf",
            "-1.#INF",
            "123456789012345.6789",
        ] {
            let want = text::parse_f64(s.as_bytes()).unwrap();
            let got = parse_number(s.as_bytes()).unwrap();
            assert!(
                got == want || (got.is_nan() && want.is_nan()),
                "{s}: {got} vs {want}"
            );
            assert_eq!(got.is_sign_negative(), want.is_sign_negative(), "{s}");
        }
        for s in ["", "-", "e5", "1e", "1.2.3", "--1", "abc", "1x"] {
            assert!(parse_number(s.as_bytes()).is_none(), "{s}");
        }
        assert_eq!(parse_int(b"-42"), Some(-42));
        assert_eq!(parse_int(b"1e2"), Some(100));
        assert_eq!(parse_int(b"1.5"), None);
    }

    #[test]
    fn strings_and_concatenations() {
        let t = b"\"a\\\"b\" ( \"x\" + \"y\\n\" ) word {\"}\" {1}} ;";
        let mut c = Cursor::new(t, 0);
        assert_eq!(&*c.string("s", false).unwrap().2, b"a\"b");
        assert_eq!(&*c.string("s", false).unwrap().2, b"xy\n");
        assert!(c.string("s", false).is_err());
        assert_eq!(c.string("s", true).unwrap().1, b"word");
        assert_eq!(c.braces().unwrap().1, b"{\"}\" {1}}");
        assert!(c.at_values_end());
        c.finish().unwrap();
        let mut c = Cursor::new(b"1 // c\n /* d */ 2 -k", 0);
        assert_eq!(c.f64("n").unwrap(), 1.0);
        assert_eq!(c.f64("n").unwrap(), 2.0);
        assert!(c.at_values_end());
        assert_eq!(c.peek_flag(), Some(&b"k"[..]));
        let mut c = Cursor::new(b"99999999999", 0);
        assert!(c.count("a count", 2).is_err());
    }
}
