//! Tokens of a `.anim` file: words (optionally double-quoted), `;`, `{` and `}`, each with
//! its byte offset, line and column. `//` and `#` start comments that run to the end of
//! the line, wherever a token could start (as in Maya's reader).

use crate::error::Location;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Word,
    Semi,
    Open,
    Close,
}

#[derive(Debug, Clone)]
pub(crate) struct Token<'a> {
    pub kind: Kind,
    /// The word's text (without quotes), or the punctuation.
    pub text: &'a [u8],
    pub offset: usize,
    pub line: u32,
    pub column: u32,
    /// A lone `/` comment (Maya's reader takes it for `//`; strict mode refuses it).
    pub lone_slash_before: bool,
}

impl Token<'_> {
    pub fn location(&self) -> Location {
        Location::text(self.offset as u64, self.line, self.column)
    }

    pub fn text_lossy(&self) -> String {
        String::from_utf8_lossy(self.text).into_owned()
    }

    /// How an error message shows this token.
    pub fn describe(&self) -> String {
        match self.kind {
            Kind::Word => format!(
                "\"{}\"",
                crate::error::describe_bytes(self.text).trim_matches('"')
            ),
            Kind::Semi => "';'".into(),
            Kind::Open => "'{'".into(),
            Kind::Close => "'}'".into(),
        }
    }
}

/// Splits `bytes` into tokens. Never fails: an unterminated quote runs to the end of the
/// line, which the parser reports when the token does not fit.
pub(crate) fn tokenize(bytes: &[u8]) -> Vec<Token<'_>> {
    let mut tokens = Vec::new();
    let mut i = 0;
    let mut line = 1u32;
    let mut line_start = 0usize;
    let mut lone_slash = false;
    let column = |at: usize, line_start: usize| (at - line_start + 1) as u32;
    while i < bytes.len() {
        let b = bytes[i];
        match b {
            b'\n' => {
                i += 1;
                line += 1;
                line_start = i;
            }
            b' ' | b'\t' | b'\r' | 0x0b | 0x0c => i += 1,
            b'/' | b'#' => {
                if b == b'/' && bytes.get(i + 1) != Some(&b'/') {
                    lone_slash = true;
                }
                while i < bytes.len() && bytes[i] != b'\n' {
                    i += 1;
                }
            }
            b';' | b'{' | b'}' => {
                tokens.push(Token {
                    kind: match b {
                        b';' => Kind::Semi,
                        b'{' => Kind::Open,
                        _ => Kind::Close,
                    },
                    text: &bytes[i..i + 1],
                    offset: i,
                    line,
                    column: column(i, line_start),
                    lone_slash_before: std::mem::take(&mut lone_slash),
                });
                i += 1;
            }
            b'"' => {
                let start = i + 1;
                let mut end = start;
                while end < bytes.len() && bytes[end] != b'"' && bytes[end] != b'\n' {
                    end += 1;
                }
                tokens.push(Token {
                    kind: Kind::Word,
                    text: &bytes[start..end],
                    offset: i,
                    line,
                    column: column(i, line_start),
                    lone_slash_before: std::mem::take(&mut lone_slash),
                });
                i = if bytes.get(end) == Some(&b'"') {
                    end + 1
                } else {
                    end
                };
            }
            _ => {
                let start = i;
                while i < bytes.len()
                    && !matches!(
                        bytes[i],
                        b' ' | b'\t' | b'\r' | b'\n' | b';' | b'{' | b'}' | 0x0b | 0x0c
                    )
                {
                    i += 1;
                }
                tokens.push(Token {
                    kind: Kind::Word,
                    text: &bytes[start..i],
                    offset: start,
                    line,
                    column: column(start, line_start),
                    lone_slash_before: std::mem::take(&mut lone_slash),
                });
            }
        }
    }
    tokens
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_punctuation_comments_and_positions() {
        let t = tokenize(b"animVersion 1.1; // c\n# x\nanim \"a b\" 0 1 2;\nkeys {\r\n}");
        let words: Vec<String> = t.iter().map(|t| t.text_lossy()).collect();
        assert_eq!(
            words,
            [
                "animVersion",
                "1.1",
                ";",
                "anim",
                "a b",
                "0",
                "1",
                "2",
                ";",
                "keys",
                "{",
                "}"
            ]
        );
        assert_eq!((t[3].line, t[3].column), (3, 1));
        assert_eq!((t[4].line, t[4].column, t[4].offset), (3, 6, 31));
        assert_eq!(t[11].line, 5);
        assert!(!t[3].lone_slash_before);
        assert!(tokenize(b"/ note\nx")[0].lone_slash_before);
    }
}
