//! Tokens of a statement (or any Maya ASCII text), with byte spans, without allocating.
//!
//! The rules match the scanner's ([`super::scan`]): `//` and `/*` start comments anywhere
//! outside strings, a backslash in a string escapes the next byte. Barewords run until
//! whitespace, `;`, a quote, a parenthesis, a brace, a comma or a comment; a bareword is a
//! number when it reads as one (`1e+20`, `-.5`, `inf`, `1.#INF`), a flag when it is a dash
//! followed by a letter, `+` alone is the concatenation operator, anything else is a word.

use memchr::{memchr, memmem};

use super::codepage::CodePage;

/// What a token is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TokenKind {
    /// A bareword: `yes`, `centimeter`, `:defaultLightSet`, `f`.
    Word,
    Number,
    /// `-name` (the span includes the dash).
    Flag,
    /// A double-quoted string (the span includes the quotes).
    String,
    LParen,
    RParen,
    Plus,
    LBrace,
    RBrace,
    Comma,
    Semicolon,
    /// `//...` (without the newline) or `/* ... */`. Only with [`Lexer::with_trivia`].
    Comment,
    /// A run of whitespace. Only with [`Lexer::with_trivia`].
    Space,
}

/// A token: its kind and byte span in the lexed text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Token {
    pub kind: TokenKind,
    pub start: usize,
    pub end: usize,
}

impl Token {
    /// The token's bytes in `text` (the slice that was lexed).
    pub fn bytes<'a>(&self, text: &'a [u8]) -> &'a [u8] {
        text.get(self.start..self.end).unwrap_or_default()
    }
}

/// A lexical error: where (offset in the lexed text), what was expected, what was found.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct LexError {
    pub offset: usize,
    pub expected: &'static str,
    pub found: String,
}

/// An iterator over the tokens of a byte slice.
#[derive(Debug, Clone)]
pub struct Lexer<'a> {
    text: &'a [u8],
    pos: usize,
    trivia: bool,
    failed: bool,
    code_page: CodePage,
}

/// Byte classes of [`CLASS`]: part of a bareword, whitespace, a byte that ends a bareword
/// and starts another token, `/` (a comment when `/` or `*` follows).
const WORD: u8 = 0;
const SPACE: u8 = 1;
const STOP: u8 = 2;
const SLASH: u8 = 3;

/// The class of every byte (one lookup per byte in the hot loops).
static CLASS: [u8; 256] = {
    let mut t = [WORD; 256];
    let spaces = [b' ', b'\t', b'\n', b'\r', 0x0b, 0x0c];
    let mut i = 0;
    while i < spaces.len() {
        t[spaces[i] as usize] = SPACE;
        i += 1;
    }
    let stops = [b';', b'"', b'(', b')', b'{', b'}', b',', 0];
    let mut i = 0;
    while i < stops.len() {
        t[stops[i] as usize] = STOP;
        i += 1;
    }
    t[b'/' as usize] = SLASH;
    t
};

#[inline]
fn class(b: u8) -> u8 {
    CLASS[b as usize]
}

#[inline]
fn is_space(b: u8) -> bool {
    class(b) == SPACE
}

/// True when the `/` at `p` starts a comment.
#[inline]
fn comment_at(text: &[u8], p: usize) -> bool {
    matches!(text.get(p + 1), Some(b'/') | Some(b'*'))
}

impl<'a> Lexer<'a> {
    /// Significant tokens only (whitespace and comments skipped).
    pub fn new(text: &'a [u8]) -> Self {
        Lexer {
            text,
            pos: 0,
            trivia: false,
            failed: false,
            code_page: CodePage::SingleByte,
        }
    }

    /// Reads strings per character of `cp` (the file's code page; see
    /// [`super::codepage`]), as the scanner does for the same file.
    pub fn with_code_page(mut self, cp: CodePage) -> Self {
        self.code_page = cp;
        self
    }

    /// Every token, whitespace and comments included: the spans tile the text.
    pub fn with_trivia(text: &'a [u8]) -> Self {
        Lexer {
            trivia: true,
            ..Lexer::new(text)
        }
    }

    /// The code page strings are read in.
    pub fn code_page(&self) -> CodePage {
        self.code_page
    }

    /// The offset the next token will start at (or after skipped trivia).
    pub fn position(&self) -> usize {
        self.pos
    }

    fn token(
        &mut self,
        kind: TokenKind,
        start: usize,
        end: usize,
    ) -> Option<Result<Token, LexError>> {
        self.pos = end;
        Some(Ok(Token { kind, start, end }))
    }

    fn fail(
        &mut self,
        offset: usize,
        expected: &'static str,
        found: String,
    ) -> Option<Result<Token, LexError>> {
        self.failed = true;
        Some(Err(LexError {
            offset,
            expected,
            found,
        }))
    }

    fn bareword_end(&self, start: usize) -> usize {
        let text = self.text;
        let mut p = start;
        while let Some(&b) = text.get(p) {
            match class(b) {
                WORD => {}
                SLASH if !comment_at(text, p) => {}
                _ => break,
            }
            p += 1;
        }
        p
    }

    /// Skips a run of plain barewords (numbers and words; no flag, no lone `+`) and the
    /// whitespace around them, and returns how many it skipped; stops before any other
    /// token (string, flag, `;`, parenthesis, comment, ...) or error, which [`Lexer::next`]
    /// then gives. The same tokens `next` would give, counted without being classified:
    /// the fast path for the values of a huge setAttr. Does nothing with trivia.
    pub fn skip_plain_words(&mut self) -> usize {
        if self.failed || self.trivia {
            return 0;
        }
        let text = self.text;
        let mut pos = self.pos;
        let mut count = 0;
        // Blocks of plain words and whitespace are counted without a branch per byte; the
        // rest goes token by token until the end of the next block.
        let mut careful_until = 0;
        while let Some(&first) = text.get(pos) {
            if pos >= careful_until {
                let (end, n) = clean_blocks(text, pos);
                count += n;
                pos = end;
                careful_until = pos + BLOCK;
                continue;
            }
            match class(first) {
                SPACE => {
                    pos += 1;
                    continue;
                }
                STOP => break,
                SLASH if comment_at(text, pos) => break,
                _ => {}
            }
            let start = pos;
            pos = self.bareword_end(start);
            // Only `-` and a letter can start a flag (`-inf` is a number); `+` alone is
            // the concatenation operator: both go back to `next`.
            let plain = match first {
                b'-' if text
                    .get(start + 1)
                    .is_some_and(|&c| c.is_ascii_alphabetic() || c == b'_') =>
                {
                    classify(text.get(start..pos).unwrap_or_default()) != TokenKind::Flag
                }
                b'+' => pos - start != 1,
                _ => true,
            };
            if !plain {
                pos = start;
                break;
            }
            count += 1;
        }
        self.pos = pos;
        count
    }
}

/// Bytes per block of [`clean_blocks`].
const BLOCK: usize = 64;

/// Counts the words in whole blocks of [`BLOCK`] bytes from `pos` (a token start or
/// whitespace) that hold only plain words and whitespace: no byte that ends a bareword
/// other than whitespace, no `/`, no `+` and no `-` before a letter or `_` (a flag). Returns
/// where it stopped (before the first other block, at a word start or whitespace) and the
/// count. Each block is classified with comparisons only, which the compiler vectorizes.
fn clean_blocks(text: &[u8], start: usize) -> (usize, usize) {
    #[inline]
    fn space(b: u8) -> bool {
        (b == b' ') | (b.wrapping_sub(9) < 5)
    }
    #[inline]
    fn dirty_at(b: u8, next: u8) -> bool {
        let special = (b == b';')
            | (b == b'"')
            | (b == b'(')
            | (b == b')')
            | (b == b'{')
            | (b == b'}')
            | (b == b',')
            | (b == 0)
            | (b == b'/')
            | (b == b'+');
        let flag = (b == b'-') & (((next | 0x20).wrapping_sub(b'a') < 26) | (next == b'_'));
        special | flag
    }
    let mut pos = start;
    let mut count = 0;
    // Whether the last clean block ends in a blank.
    let mut before_space = true;
    // The word start at `pos` counted by the last clean block (it belongs to what follows).
    let mut at_end = 0;
    while let Some(window) = text.get(pos..pos + BLOCK + 1) {
        // The same two-byte window at each of the BLOCK positions, no branch: the compiler
        // vectorizes it whole. A word start is counted where a blank is followed by a
        // non-blank, so at block positions 1..=BLOCK (the last is the next block's first).
        let mut dirty = 0u8;
        let mut starts = 0u8;
        for i in 0..BLOCK {
            let (b, next) = (window[i], window[i + 1]);
            dirty |= dirty_at(b, next) as u8;
            starts = starts.wrapping_add((space(b) & !space(next)) as u8);
        }
        if dirty != 0 {
            break;
        }
        if pos == start {
            // A word at `start` itself is new (the caller's promise).
            count += !space(window[0]) as usize;
        }
        count += starts as usize;
        at_end = (space(window[BLOCK - 1]) & !space(window[BLOCK])) as usize;
        pos += BLOCK;
        before_space = space(window[BLOCK - 1]);
    }
    count -= at_end;
    // A word running on past the last clean block is left whole for the caller.
    if pos > start && !before_space && text.get(pos).is_some_and(|&b| !space(b)) {
        while pos > start && text.get(pos - 1).is_some_and(|&b| !space(b)) {
            pos -= 1;
        }
        count -= 1;
    }
    (pos, count)
}

impl<'a> Iterator for Lexer<'a> {
    type Item = Result<Token, LexError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        let text = self.text;
        loop {
            let start = self.pos;
            let &b = text.get(start)?;
            if is_space(b) {
                let mut end = start + 1;
                while text.get(end).is_some_and(|&c| is_space(c)) {
                    end += 1;
                }
                if self.trivia {
                    return self.token(TokenKind::Space, start, end);
                }
                self.pos = end;
                continue;
            }
            if b == b'/' {
                let end = match text.get(start + 1) {
                    Some(b'/') => Some(
                        memchr(b'\n', text.get(start + 2..).unwrap_or_default())
                            .map_or(text.len(), |i| start + 2 + i),
                    ),
                    Some(b'*') => {
                        match memmem::find(text.get(start + 2..).unwrap_or_default(), b"*/") {
                            Some(i) => Some(start + 2 + i + 2),
                            None => {
                                return self.fail(
                                    start,
                                    "'*/' closing this comment",
                                    "end of input".into(),
                                )
                            }
                        }
                    }
                    _ => None,
                };
                if let Some(end) = end {
                    if self.trivia {
                        return self.token(TokenKind::Comment, start, end);
                    }
                    self.pos = end;
                    continue;
                }
            }
            let single = |k| Some(k);
            let kind = match b {
                b'"' => None,
                b'(' => single(TokenKind::LParen),
                b')' => single(TokenKind::RParen),
                b'{' => single(TokenKind::LBrace),
                b'}' => single(TokenKind::RBrace),
                b',' => single(TokenKind::Comma),
                b';' => single(TokenKind::Semicolon),
                0 => {
                    return self.fail(start, "a token", "a NUL byte".into());
                }
                _ => None,
            };
            if let Some(kind) = kind {
                return self.token(kind, start, start + 1);
            }
            if b == b'"' {
                // The scanner's own rule, so that both always agree on where strings end.
                return match super::scan::string_end_in(text, start, self.code_page) {
                    Ok(end) => self.token(TokenKind::String, start, end),
                    Err(_) => self.fail(
                        start,
                        "'\"' closing the string opened here",
                        "end of input".into(),
                    ),
                };
            }
            let end = self.bareword_end(start);
            let word = text.get(start..end).unwrap_or_default();
            let kind = classify(word);
            return self.token(kind, start, end);
        }
    }
}

/// Classifies a bareword.
pub fn classify(word: &[u8]) -> TokenKind {
    if word == b"+" {
        TokenKind::Plus
    } else if is_number(word) {
        TokenKind::Number
    } else if word.len() >= 2
        && word[0] == b'-'
        && (word[1].is_ascii_alphabetic() || word[1] == b'_')
    {
        TokenKind::Flag
    } else {
        TokenKind::Word
    }
}

/// True for the number forms Maya writes: decimal integers and floats with optional
/// exponent (`1e+20`), and the non-finite spellings of C libraries (`inf`, `nan`,
/// `1.#INF`, `-1.#IND`).
pub fn is_number(word: &[u8]) -> bool {
    let unsigned = match word.first() {
        Some(b'-') | Some(b'+') => &word[1..],
        _ => word,
    };
    if unsigned.is_empty() {
        return false;
    }
    if matches!(
        unsigned,
        b"inf" | b"INF" | b"Inf" | b"nan" | b"NAN" | b"NaN" | b"infinity" | b"Infinity"
    ) {
        return true;
    }
    let mut i = 0;
    let digits = |i: &mut usize| {
        let s = *i;
        while unsigned.get(*i).is_some_and(u8::is_ascii_digit) {
            *i += 1;
        }
        *i - s
    };
    let int_digits = digits(&mut i);
    let mut frac_digits = 0;
    if unsigned.get(i) == Some(&b'.') {
        i += 1;
        if unsigned.get(i) == Some(&b'#') {
            // MSVC's 1.#INF, 1.#QNAN, -1.#IND, optionally followed by digits (1.#INF00).
            let rest = &unsigned[i + 1..];
            let letters = rest.iter().take_while(|b| b.is_ascii_uppercase()).count();
            return int_digits > 0 && letters > 0 && rest[letters..].iter().all(u8::is_ascii_digit);
        }
        frac_digits = digits(&mut i);
    }
    if int_digits + frac_digits == 0 {
        return false;
    }
    if matches!(unsigned.get(i), Some(b'e') | Some(b'E')) {
        i += 1;
        if matches!(unsigned.get(i), Some(b'+') | Some(b'-')) {
            i += 1;
        }
        if digits(&mut i) == 0 {
            return false;
        }
    }
    i == unsigned.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &[u8]) -> Vec<(TokenKind, String)> {
        Lexer::new(text)
            .map(|t| {
                let t = t.unwrap();
                (t.kind, String::from_utf8_lossy(t.bytes(text)).into_owned())
            })
            .collect()
    }

    #[test]
    fn lexes_the_surprises_of_real_files() {
        use TokenKind::*;
        let got =
            kinds(b"setAttr \".t\" -type \"double3\" 1e+20 -1e+30 3.4028234663852886e+38 -.5 ;");
        let want = [
            (Word, "setAttr"),
            (String, "\".t\""),
            (Flag, "-type"),
            (String, "\"double3\""),
            (Number, "1e+20"),
            (Number, "-1e+30"),
            (Number, "3.4028234663852886e+38"),
            (Number, "-.5"),
            (Semicolon, ";"),
        ];
        assert_eq!(got.len(), want.len());
        for (g, w) in got.iter().zip(want) {
            assert_eq!((g.0, g.1.as_str()), w);
        }
        let got =
            kinds(b"( \"a\\\"\" +\"b\" ) {1, 2} :defaultLightSet |a|b -inf 1.#INF a//c\n/* x */ -");
        let k: Vec<TokenKind> = got.iter().map(|g| g.0).collect();
        assert_eq!(
            k,
            vec![
                LParen, String, Plus, String, RParen, LBrace, Number, Comma, Number, RBrace, Word,
                Word, Number, Number, Word, Word
            ]
        );
        assert_eq!(got[14].1, "a");
    }

    #[test]
    fn trivia_tiles_the_text() {
        let text = b"a /* c */ \"s\" // d\n ;";
        let mut end = 0;
        for t in Lexer::with_trivia(text) {
            let t = t.unwrap();
            assert_eq!(t.start, end);
            end = t.end;
        }
        assert_eq!(end, text.len());
    }

    #[test]
    fn strings_are_read_per_character_of_the_code_page() {
        // "A表" in Shift_JIS, then another string: 表's trail byte is no escape.
        let text = b"\"A\x95\x5c\" \"c\"";
        let tokens: Vec<Token> = Lexer::new(text)
            .with_code_page(CodePage::ShiftJis)
            .map(Result::unwrap)
            .collect();
        assert_eq!(tokens.len(), 2);
        assert_eq!(tokens[0].bytes(text), b"\"A\x95\x5c\"");
        // Per byte, the trail byte escapes the quote: the first string ends at the second's
        // opening quote.
        let per_byte = Lexer::new(text).next().unwrap().unwrap();
        assert_eq!(per_byte.bytes(text), b"\"A\x95\x5c\" \"");
    }

    #[test]
    fn errors_are_located() {
        let e = Lexer::new(b"a \"open").find_map(Result::err).unwrap();
        assert_eq!(e.offset, 2);
        let e = Lexer::new(b"a /* open").find_map(Result::err).unwrap();
        assert_eq!(e.offset, 2);
        let e = Lexer::new(b"a \0").find_map(Result::err).unwrap();
        assert_eq!(e.offset, 2);
        assert_eq!(Lexer::new(b"\"\\").count(), 1);
    }

    #[test]
    fn skipping_plain_words_counts_what_next_gives() {
        let text: &[u8] =
            b"1 2.5 -3 e5 -inf yes |a:b 1/2 +4\t\n.5 + 7 --a -.5 -_x 8 -flag 8; \"s\" 9 a//c\n 1 /* x */ 2 -";
        let mut fast = Lexer::new(text);
        let mut slow = Lexer::new(text);
        loop {
            let skipped = fast.skip_plain_words();
            for _ in 0..skipped {
                let t = slow.next().unwrap().unwrap();
                assert!(
                    matches!(t.kind, TokenKind::Number | TokenKind::Word),
                    "{t:?}"
                );
            }
            let (a, b) = (fast.next(), slow.next());
            assert_eq!(a, b);
            if a.is_none() {
                break;
            }
        }
        // Long runs (the block path) with every kind of byte at every position.
        let pieces: [&[u8]; 14] = [
            b"0.5", b"-12.25", b"f", b"mu", b" ", b"\n\t\t", b"-inf", b"1e+20", b"-x", b"+",
            b"\"s\"", b"(", b"/", b"3",
        ];
        let mut seed = 12345u64;
        for _ in 0..300 {
            let mut text = Vec::new();
            for _ in 0..200 {
                seed = seed
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let r = (seed >> 33) as usize;
                // Mostly plain numbers and spaces, now and then something else.
                let i = if r.is_multiple_of(16) {
                    r / 16 % pieces.len()
                } else {
                    [0, 1, 4, 13][r % 4]
                };
                text.extend_from_slice(pieces[i]);
                if !r.is_multiple_of(3) {
                    text.push(b' ');
                }
            }
            let mut fast = Lexer::new(&text);
            let mut slow = Lexer::new(&text);
            loop {
                for _ in 0..fast.skip_plain_words() {
                    let t = slow.next().unwrap().unwrap();
                    assert!(matches!(t.kind, TokenKind::Number | TokenKind::Word));
                }
                let (a, b) = (fast.next(), slow.next());
                assert_eq!(a, b, "{}", String::from_utf8_lossy(&text));
                if a.is_none() {
                    break;
                }
            }
        }
        let mut l = Lexer::new(b"1 2 3 +");
        assert_eq!(l.skip_plain_words(), 3);
        assert_eq!(l.next().unwrap().unwrap().kind, TokenKind::Plus);
        let mut l = Lexer::new(b"1 2\0 3");
        assert_eq!(l.skip_plain_words(), 2);
        assert!(l.next().unwrap().is_err());
    }

    #[test]
    fn numbers() {
        for n in [
            "0", "-1", "1.", ".5", "1e5", "1E-5", "-1.#IND", "1.#INF00", "nan", "+3",
        ] {
            assert!(is_number(n.as_bytes()), "{n}");
        }
        for n in [
            "-", "e5", "1e", "1e+", "1.2.3", "--1", "1.#", "0x10", "1+2", ".",
        ] {
            assert!(!is_number(n.as_bytes()), "{n}");
        }
    }
}
