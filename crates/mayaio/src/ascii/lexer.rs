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

#[inline]
fn is_space(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\n' | b'\r' | 0x0b | 0x0c)
}

#[inline]
fn ends_bareword(b: u8) -> bool {
    is_space(b) || matches!(b, b';' | b'"' | b'(' | b')' | b'{' | b'}' | b',' | 0)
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
            if ends_bareword(b) {
                break;
            }
            if b == b'/' && matches!(text.get(p + 1), Some(b'/') | Some(b'*')) {
                break;
            }
            p += 1;
        }
        p
    }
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
