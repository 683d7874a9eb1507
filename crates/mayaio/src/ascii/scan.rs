//! The statement scanner: finds where each statement starts and ends, and nothing more.
//!
//! This is the hot loop of every read. It jumps with `memchr` from one byte that matters to
//! the next (`;` ends a statement, `"` opens a string, `/` may open a comment), never
//! allocates and never looks at a token. Statements holding `{` or `}` (rare: plug-in
//! payloads and foreign MEL) are rescanned byte by byte so that a `;` inside braces does not
//! end them. The lexer ([`super::lexer`]) follows exactly the same rules for strings and
//! comments, so a statement the scanner delimits always lexes from its first byte to its `;`.

use memchr::{memchr, memchr3, memmem};

use super::codepage::CodePage;
use super::command::Command;

/// What stopped a statement or gap from being complete.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Problem {
    /// A `"` without its closing `"`.
    UnterminatedString,
    /// A `/*` without its `*/`.
    UnterminatedComment,
    /// A `{` without its `}`.
    UnclosedBrace,
    /// The input ended before the statement's `;`.
    MissingSemicolon,
}

impl Problem {
    /// What the reader expected, for error messages.
    pub fn expected(self) -> &'static str {
        match self {
            Problem::UnterminatedString => "'\"' closing the string opened here",
            Problem::UnterminatedComment => "'*/' closing the comment opened here",
            Problem::UnclosedBrace => "'}' closing the brace opened here",
            Problem::MissingSemicolon => "';' ending the statement that starts here",
        }
    }
}

/// One step of the scan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scan {
    /// A complete statement: `start` is its first byte, `end` is one past its `;`;
    /// `gap_lines` line breaks lie between the scan position and `start`, `lines` inside.
    Statement {
        start: usize,
        end: usize,
        gap_lines: usize,
        lines: usize,
    },
    /// Only whitespace and comments remain.
    End,
    /// (Streaming only) the data ended inside a statement or comment that starts at `from`:
    /// call again with more data.
    NeedMore { from: usize },
    /// (At end of input) a statement or comment that cannot end: everything from `start` on.
    /// `at` is the offset of the construct that is open (the quote, the `/*`, the `{`).
    Broken {
        start: usize,
        problem: Problem,
        at: usize,
        in_statement: bool,
    },
}

#[inline]
fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r' | 0x0b | 0x0c)
}

/// Scans the next statement at or after `pos`. With `eof == false` the data may continue
/// past its end, and anything open at the end gives [`Scan::NeedMore`]. Strings are read
/// byte by byte (UTF-8 and single-byte code pages); see [`next_in`].
pub fn next(data: &[u8], pos: usize, eof: bool) -> Scan {
    next_in(data, pos, eof, CodePage::SingleByte)
}

/// [`next`] for a file in code page `cp`: in the double-byte code pages a string's
/// backslashes are found per character ([`super::codepage`]).
pub fn next_in(data: &[u8], pos: usize, eof: bool, cp: CodePage) -> Scan {
    // Two copies of the scan: with the code page a constant, the single-byte one (UTF-8
    // and every single-byte code page, nearly every file) has no code-page test per
    // string and inlines the string scan into the loop.
    if cp.is_double_byte() {
        scan_next(data, pos, eof, cp)
    } else {
        scan_next(data, pos, eof, CodePage::SingleByte)
    }
}

#[inline(always)]
fn scan_next(data: &[u8], pos: usize, eof: bool, cp: CodePage) -> Scan {
    let (gap, gap_lines) = skip_gap_counting(data, pos);
    let start = match gap {
        Gap::At(p) => p,
        Gap::End => return Scan::End,
        Gap::Open(at) => {
            return if eof {
                Scan::Broken {
                    start: at,
                    problem: Problem::UnterminatedComment,
                    at,
                    in_statement: false,
                }
            } else {
                Scan::NeedMore { from: at }
            }
        }
        Gap::MaybeComment(at) => {
            if eof {
                // A lone '/' at the very end is a one-byte statement without ';'.
                return Scan::Broken {
                    start: at,
                    problem: Problem::MissingSemicolon,
                    at,
                    in_statement: true,
                };
            }
            return Scan::NeedMore { from: at };
        }
    };
    let braced = |data: &[u8]| match braced_statement_end_in(data, start, cp) {
        Ok(end) => Scan::Statement {
            start,
            end,
            gap_lines,
            lines: count_newlines(&data[start..end]),
        },
        Err((problem, at)) => open_statement(start, problem, at, eof),
    };
    match statement_end_in(data, start, cp) {
        Ok(end) => {
            let body = data.get(start..end).unwrap_or_default();
            let (lines, brace) = profile(body);
            if !brace {
                return Scan::Statement {
                    start,
                    end,
                    gap_lines,
                    lines,
                };
            }
            braced(data)
        }
        Err((problem, at)) => {
            // The fast scan ran off the end; braces may still close it differently (a block
            // statement of foreign MEL ends at its '}'), so let the careful scan decide.
            if profile(data.get(start..).unwrap_or_default()).1 {
                return braced(data);
            }
            open_statement(start, problem, at, eof)
        }
    }
}

fn open_statement(start: usize, problem: Problem, at: usize, eof: bool) -> Scan {
    if eof {
        Scan::Broken {
            start,
            problem,
            at,
            in_statement: true,
        }
    } else {
        Scan::NeedMore { from: start }
    }
}

/// Where a gap of whitespace and comments ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Gap {
    /// The next statement starts here.
    At(usize),
    /// Only trivia until the end of the data.
    End,
    /// A `/*` comment at this offset is still open at the end of the data.
    Open(usize),
    /// The data ends with a `/` that may start a comment.
    MaybeComment(usize),
}

/// Skips whitespace and comments.
#[inline]
pub fn skip_gap(data: &[u8], pos: usize) -> Gap {
    skip_gap_counting(data, pos).0
}

/// [`skip_gap`], also counting the line breaks skipped.
#[inline(always)]
pub fn skip_gap_counting(data: &[u8], mut pos: usize) -> (Gap, usize) {
    let mut lines = 0;
    loop {
        while let Some(&b) = data.get(pos) {
            if !is_space(b) {
                break;
            }
            lines += usize::from(b == b'\n');
            pos += 1;
        }
        match data.get(pos) {
            None => return (Gap::End, lines),
            Some(b'/') => match data.get(pos + 1) {
                Some(b'/') => match memchr(b'\n', data.get(pos + 2..).unwrap_or_default()) {
                    Some(i) => {
                        pos = pos + 2 + i + 1;
                        lines += 1;
                    }
                    None => return (Gap::End, lines),
                },
                Some(b'*') => match memmem::find(data.get(pos + 2..).unwrap_or_default(), b"*/") {
                    Some(i) => {
                        lines += count_newlines(&data[pos + 2..pos + 2 + i]);
                        pos = pos + 2 + i + 2;
                    }
                    None => return (Gap::Open(pos), lines),
                },
                Some(_) => return (Gap::At(pos), lines),
                None => return (Gap::MaybeComment(pos), lines),
            },
            Some(_) => return (Gap::At(pos), lines),
        }
    }
}

/// The end (one past `;`) of the statement starting at `start`, ignoring braces; on failure
/// the open construct and its offset.
#[inline]
pub fn statement_end(data: &[u8], start: usize) -> Result<usize, (Problem, usize)> {
    statement_end_in(data, start, CodePage::SingleByte)
}

/// [`statement_end`] in code page `cp`.
#[inline(always)]
pub fn statement_end_in(
    data: &[u8],
    start: usize,
    cp: CodePage,
) -> Result<usize, (Problem, usize)> {
    let mut pos = start;
    loop {
        let rest = data.get(pos..).unwrap_or_default();
        let Some(i) = memchr3(b';', b'"', b'/', rest) else {
            return Err((Problem::MissingSemicolon, start));
        };
        let p = pos + i;
        match data.get(p) {
            Some(b';') => return Ok(p + 1),
            Some(b'"') => pos = string_end_in(data, p, cp)?,
            _ => pos = comment_end(data, p)?,
        }
    }
}

/// One past the closing quote of the string whose opening quote is at `open`.
///
/// A backslash escapes the byte after it, so a quote closes the string exactly when an even
/// number of backslashes precedes it. Jumping from quote to quote (rather than stopping at
/// every backslash) keeps script nodes, whose strings are full of `\n`, fast.
#[inline(always)]
pub fn string_end(data: &[u8], open: usize) -> Result<usize, (Problem, usize)> {
    let body = open + 1;
    let mut pos = body;
    loop {
        let rest = data.get(pos..).unwrap_or_default();
        let Some(i) = memchr(b'"', rest) else {
            return Err((Problem::UnterminatedString, open));
        };
        let q = pos + i;
        let backslashes = data[body..q]
            .iter()
            .rev()
            .take_while(|&&b| b == b'\\')
            .count();
        if backslashes % 2 == 0 {
            return Ok(q + 1);
        }
        pos = q + 1;
    }
}

/// [`string_end`] in code page `cp`: in a double-byte code page the string is walked one
/// character at a time, so that a trail byte 0x5C neither escapes the byte after it nor
/// hides the closing quote, and a backslash escapes the whole character after it.
///
/// Always inlined, so that its single-byte case is the quote-to-quote jump of
/// [`string_end`] in the caller's loop; the double-byte walk is out of line.
#[inline(always)]
pub fn string_end_in(data: &[u8], open: usize, cp: CodePage) -> Result<usize, (Problem, usize)> {
    if cp.is_double_byte() {
        string_end_double_byte(data, open, cp)
    } else {
        string_end(data, open)
    }
}

/// [`string_end_in`] for a double-byte code page: one character at a time.
#[inline(never)]
fn string_end_double_byte(
    data: &[u8],
    open: usize,
    cp: CodePage,
) -> Result<usize, (Problem, usize)> {
    let mut i = open + 1;
    while let Some(&b) = data.get(i) {
        match b {
            b'"' => return Ok(i + 1),
            b'\\' => {
                if i + 1 >= data.len() {
                    break;
                }
                i += 1 + cp.char_len(data, i + 1);
            }
            _ => i += cp.char_len(data, i),
        }
    }
    Err((Problem::UnterminatedString, open))
}

/// Past a comment starting at the `/` at `p` (or just past the `/` when none starts there).
#[inline]
fn comment_end(data: &[u8], p: usize) -> Result<usize, (Problem, usize)> {
    match data.get(p + 1) {
        Some(b'/') => Ok(match memchr(b'\n', data.get(p + 2..).unwrap_or_default()) {
            Some(i) => p + 2 + i + 1,
            None => data.len(),
        }),
        Some(b'*') => match memmem::find(data.get(p + 2..).unwrap_or_default(), b"*/") {
            Some(i) => Ok(p + 2 + i + 2),
            None => Err((Problem::UnterminatedComment, p)),
        },
        _ => Ok(p + 1),
    }
}

/// The careful scan for statements with braces: `;` ends the statement only outside braces;
/// a statement of foreign MEL that is a block (`{ ... }`, `proc f() { ... }`) ends at the
/// brace that closes it, as MEL's own grammar says.
pub fn braced_statement_end(data: &[u8], start: usize) -> Result<usize, (Problem, usize)> {
    braced_statement_end_in(data, start, CodePage::SingleByte)
}

/// [`braced_statement_end`] in code page `cp`.
pub fn braced_statement_end_in(
    data: &[u8],
    start: usize,
    cp: CodePage,
) -> Result<usize, (Problem, usize)> {
    let grammar_command = command_at(data, start).is_grammar();
    let mut depth: usize = 0;
    let mut first_open = start;
    let mut pos = start;
    while let Some(&b) = data.get(pos) {
        match b {
            b'"' => {
                pos = string_end_in(data, pos, cp)?;
                continue;
            }
            b'/' => {
                pos = comment_end(data, pos)?;
                continue;
            }
            b'{' => {
                if depth == 0 {
                    first_open = pos;
                }
                depth += 1;
            }
            b'}' if depth > 0 => {
                depth -= 1;
                if depth == 0 && !grammar_command {
                    return Ok(pos + 1);
                }
            }
            b';' if depth == 0 => return Ok(pos + 1),
            _ => {}
        }
        pos += 1;
    }
    if depth > 0 {
        Err((Problem::UnclosedBrace, first_open))
    } else {
        Err((Problem::MissingSemicolon, start))
    }
}

/// The command word of the statement starting at `start`: the bytes up to the first
/// whitespace, `;`, quote, parenthesis, brace or comment.
#[inline]
pub fn command_word(data: &[u8], start: usize) -> &[u8] {
    let rest = data.get(start..).unwrap_or_default();
    let len = rest
        .iter()
        .take(64)
        .position(|&b| is_space(b) || matches!(b, b';' | b'"' | b'(' | b')' | b'{' | b'}' | b'/'))
        .unwrap_or(rest.len().min(64));
    rest.get(..len).unwrap_or_default()
}

/// Number of `\n` bytes.
#[inline]
pub fn count_newlines(bytes: &[u8]) -> usize {
    if bytes.len() < 4096 {
        profile(bytes).0
    } else {
        memchr::memchr_iter(b'\n', bytes).count()
    }
}

/// Line breaks in `bytes`, and whether it holds `{` or `}`: one vectorisable pass.
///
/// Fixed 32-byte blocks with byte-wide counters compile to vector compares; the tail is
/// copied into a zeroed block so that short statements (most of them) take the same path.
#[inline]
pub fn profile(bytes: &[u8]) -> (usize, bool) {
    #[inline(always)]
    fn block(b: &[u8; 32]) -> (u8, u8) {
        let mut n = 0u8;
        let mut brace = 0u8;
        for &c in b {
            n += u8::from(c == b'\n');
            brace |= u8::from(c == b'{') | u8::from(c == b'}');
        }
        (n, brace)
    }
    let mut lines = 0usize;
    let mut brace = 0u8;
    let mut blocks = bytes.chunks_exact(32);
    for b in &mut blocks {
        let (n, br) = block(b.try_into().unwrap_or(&[0; 32]));
        lines += n as usize;
        brace |= br;
    }
    let rest = blocks.remainder();
    if !rest.is_empty() {
        let mut tail = [0u8; 32];
        tail[..rest.len()].copy_from_slice(rest);
        let (n, br) = block(&tail);
        lines += n as usize;
        brace |= br;
    }
    (lines, brace != 0)
}

/// The grammar command of the statement starting at `start`, from its leading identifier
/// (cheaper than [`command_word`]: only identifiers can be grammar commands).
#[inline]
pub fn command_at(data: &[u8], start: usize) -> Command {
    let rest = data.get(start..).unwrap_or_default();
    let head = &rest[..rest.len().min(16)];
    let len = head
        .iter()
        .position(|b| !b.is_ascii_alphabetic())
        .unwrap_or(head.len());
    match rest.get(len) {
        // The word must end where a bareword ends, or it is a longer foreign word.
        None => Command::from_word(&rest[..len]),
        Some(&b) if is_space(b) || matches!(b, b';' | b'"' | b'(' | b')' | b'{' | b'}' | b'/') => {
            Command::from_word(&rest[..len])
        }
        Some(_) => Command::Other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(data: &[u8]) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        let mut pos = 0;
        while let Scan::Statement { start, end, .. } = next(data, pos, true) {
            out.push((start, end));
            pos = end;
        }
        out
    }

    #[test]
    fn splits_statements_outside_strings_and_comments() {
        let data = b"//Maya ASCII\n/* a; \"b */ setAttr \".a;\" 1; // c;\n\tsetAttr \"x\" -type \"string\" \"a\\\";b\";";
        let got = all(data);
        assert_eq!(got.len(), 2);
        assert_eq!(&data[got[0].0..got[0].1], b"setAttr \".a;\" 1;");
        assert_eq!(
            &data[got[1].0..got[1].1],
            b"setAttr \"x\" -type \"string\" \"a\\\";b\";"
        );
    }

    /// Issue 15: in Shift_JIS, GBK and Big5 the second byte of a character can be `\`.
    #[test]
    fn trail_bytes_0x5c_do_not_escape_in_double_byte_code_pages() {
        // setAttr ".s" -type "string" "表"; setAttr ".t" 1;  (表 = 95 5C in Shift_JIS)
        let data = b"setAttr \".s\" -type \"string\" \"\x95\x5c\"; setAttr \".t\" 1;";
        let stmts = |cp| {
            let mut out = Vec::new();
            let mut pos = 0;
            while let Scan::Statement { start, end, .. } = next_in(data, pos, true, cp) {
                out.push((start, end));
                pos = end;
            }
            out
        };
        // Read per byte, the trail byte escapes the closing quote and the string runs on to
        // the end of the file: no statement ends.
        assert_eq!(stmts(CodePage::SingleByte).len(), 0);
        let sjis = stmts(CodePage::ShiftJis);
        assert_eq!(sjis.len(), 2);
        assert!(data[sjis[0].0..sjis[0].1].ends_with(b"\x95\x5c\";"));
        assert_eq!(&data[sjis[1].0..sjis[1].1], b"setAttr \".t\" 1;");
        // The same bytes in GBK (81 5C is a character there too) and Big5 (B3 5C).
        for (cp, ch) in [(CodePage::Gbk, b"\x81\x5c"), (CodePage::Big5, b"\xb3\x5c")] {
            let mut s = b"\"".to_vec();
            s.extend_from_slice(ch);
            s.extend_from_slice(b"\";");
            assert_eq!(string_end_in(&s, 0, cp), Ok(4), "{cp:?}");
        }
        // A real escape after a double-byte character: "表\"" is 表 and a quote.
        let s = b"\"\x95\x5c\\\"\"";
        assert_eq!(string_end_in(s, 0, CodePage::ShiftJis), Ok(s.len()));
        // A backslash escapes a whole character: "\表" then the quote.
        let s = b"\"\\\x95\x5c\"";
        assert_eq!(string_end_in(s, 0, CodePage::ShiftJis), Ok(s.len()));
        assert_eq!(
            string_end_in(b"\"\x95\x5c", 0, CodePage::ShiftJis),
            Err((Problem::UnterminatedString, 0))
        );
    }

    #[test]
    fn braces_hold_semicolons_and_blocks_end_foreign_statements() {
        let data =
            b"setAttr \".p\" -type \"x\" { 1; 2 };\nproc f() { print 1; }\nsetAttr \".a\" 1;";
        let got = all(data);
        let texts: Vec<&[u8]> = got.iter().map(|&(s, e)| &data[s..e]).collect();
        assert_eq!(
            texts,
            vec![
                &b"setAttr \".p\" -type \"x\" { 1; 2 };"[..],
                b"proc f() { print 1; }",
                b"setAttr \".a\" 1;"
            ]
        );
    }

    #[test]
    fn open_constructs_are_broken_at_eof_and_need_more_otherwise() {
        assert_eq!(
            next(b"a \"xx", 0, true),
            Scan::Broken {
                start: 0,
                problem: Problem::UnterminatedString,
                at: 2,
                in_statement: true
            }
        );
        assert_eq!(next(b"a \"xx", 0, false), Scan::NeedMore { from: 0 });
        assert_eq!(
            next(b" /* x", 0, true),
            Scan::Broken {
                start: 1,
                problem: Problem::UnterminatedComment,
                at: 1,
                in_statement: false
            }
        );
        assert_eq!(
            next(b"select -ne x", 0, true),
            Scan::Broken {
                start: 0,
                problem: Problem::MissingSemicolon,
                at: 0,
                in_statement: true
            }
        );
        assert_eq!(next(b"x; /", 2, false), Scan::NeedMore { from: 3 });
        assert_eq!(next(b"x;\n// end", 2, true), Scan::End);
        assert!(matches!(
            next(b"a { b", 0, true),
            Scan::Broken {
                problem: Problem::UnclosedBrace,
                at: 2,
                ..
            }
        ));
        assert!(matches!(
            next(b"a \"\\", 0, true),
            Scan::Broken {
                problem: Problem::UnterminatedString,
                ..
            }
        ));
    }
}
