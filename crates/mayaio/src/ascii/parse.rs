//! The statement parser: command word, flags with their arguments (by the command's flag
//! table), positional arguments, each with its exact byte span. Runs lazily, on one
//! statement's bytes, when someone asks for more than the command.

use std::borrow::Cow;
use std::ops::Range;

use super::codepage::CodePage;
use super::command::{Command, FlagSpec};
use super::lexer::{LexError, Lexer, Token, TokenKind};
use super::text;

/// What an argument is, lexically.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ArgKind {
    /// `"text"`.
    String,
    /// `( "a" + "b" + ... )`: one string written in pieces.
    Concat,
    Number,
    /// A bareword (`yes`, `centimeter`, `:time1`, polyFaces' `f`).
    Word,
    /// Any other parenthesised expression (foreign MEL only), kept whole.
    Group,
    /// A `{ ... }` list, kept whole.
    Braces,
}

/// One argument: its kind and its bytes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Arg<'a> {
    pub kind: ArgKind,
    /// The argument's bytes as written (quotes, parentheses and escapes included).
    pub raw: &'a [u8],
    /// Span in the statement's text.
    pub span: Range<usize>,
    /// The code page the statement was lexed in; escapes are resolved per character of it.
    pub code_page: CodePage,
}

impl<'a> Arg<'a> {
    /// The string value for strings and concatenations (escapes resolved, pieces joined);
    /// the raw bytes for every other kind. Borrowed when nothing needed resolving.
    pub fn bytes(&self) -> Cow<'a, [u8]> {
        match self.kind {
            ArgKind::String => text::unescape_in(self.raw, self.code_page),
            ArgKind::Concat => {
                let mut out = Vec::new();
                for inner in self.pieces() {
                    text::unescape_into_in(inner, &mut out, self.code_page);
                }
                Cow::Owned(out)
            }
            _ => Cow::Borrowed(self.raw),
        }
    }

    /// The inner bytes (between the quotes, escapes unresolved) of each string of a
    /// string or concatenation, in order; nothing for every other kind. [`Arg::bytes`] is
    /// their unescaped forms joined.
    pub fn pieces(&self) -> impl Iterator<Item = &'a [u8]> + 'a {
        let raw = self.raw;
        let inner = |s: &'a [u8]| s.get(1..s.len().saturating_sub(1)).unwrap_or_default();
        // The lexer only makes strings that close: both quotes are there.
        let single = (self.kind == ArgKind::String).then(|| inner(raw));
        let concat = (self.kind == ArgKind::Concat).then(|| {
            Lexer::new(raw)
                .with_code_page(self.code_page)
                .flatten()
                .filter(|t| t.kind == TokenKind::String)
                .map(move |t| inner(t.bytes(raw)))
        });
        single.into_iter().chain(concat.into_iter().flatten())
    }

    /// [`Arg::bytes`] decoded with the file's code page (malformed bytes become U+FFFD).
    pub fn decode(&self, encoding: &'static encoding_rs::Encoding) -> String {
        let bytes = self.bytes();
        let (text, _, _) = encoding.decode(&bytes);
        text.into_owned()
    }

    /// True for strings and concatenations.
    pub fn is_string(&self) -> bool {
        matches!(self.kind, ArgKind::String | ArgKind::Concat)
    }

    /// The number, for number tokens.
    pub fn to_f64(&self) -> Option<f64> {
        (self.kind == ArgKind::Number).then(|| text::parse_f64(self.raw))?
    }

    /// The integer, for integer tokens.
    pub fn to_i64(&self) -> Option<i64> {
        (self.kind == ArgKind::Number).then(|| text::parse_i64(self.raw))?
    }

    /// The boolean, for `yes/no`, `on/off`, `true/false`, `1/0`.
    pub fn to_bool(&self) -> Option<bool> {
        match self.kind {
            ArgKind::Word | ArgKind::Number => text::parse_bool(self.raw),
            _ => None,
        }
    }
}

/// One flag and where its arguments are.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Flag<'a> {
    /// The name as written, without the dash (`n`, `name`, `type`).
    pub name: &'a [u8],
    /// The table entry, when the command knows this flag.
    pub spec: Option<&'static FlagSpec>,
    /// Span of the flag token (dash included) in the statement's text.
    pub span: Range<usize>,
    /// Index range of the flag's arguments in [`Parsed::flag_args`].
    pub args: Range<usize>,
    /// How many positional arguments come before this flag (flags may follow them:
    /// `connectAttr "a.o" "b.i" -na;`).
    pub position: usize,
}

impl Flag<'_> {
    /// The canonical short name when known, else the name as written.
    pub fn short(&self) -> Cow<'_, str> {
        match self.spec {
            Some(s) => Cow::Borrowed(s.short),
            None => String::from_utf8_lossy(self.name),
        }
    }

    /// True when this flag is `name` by its short or long name (or, when unknown, as
    /// written).
    pub fn is(&self, name: &str) -> bool {
        match self.spec {
            Some(s) => s.short == name || s.long == name,
            None => self.name == name.as_bytes(),
        }
    }
}

/// A parsed statement.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Parsed<'a> {
    /// The statement's text (command word to `;`).
    pub text: &'a [u8],
    pub command: Command,
    /// The command word as written.
    pub word: &'a [u8],
    /// Flags in order of appearance.
    pub flags: Vec<Flag<'a>>,
    /// Every flag's arguments, back to back; [`Flag::args`] indexes here.
    pub flag_args: Vec<Arg<'a>>,
    /// Positional arguments in order.
    pub args: Vec<Arg<'a>>,
}

impl<'a> Parsed<'a> {
    /// The arguments of `flag`.
    pub fn args_of(&self, flag: &Flag<'a>) -> &[Arg<'a>] {
        self.flag_args.get(flag.args.clone()).unwrap_or_default()
    }

    /// The first flag called `name` (short or long).
    pub fn flag(&self, name: &str) -> Option<&Flag<'a>> {
        self.flags.iter().find(|f| f.is(name))
    }

    /// True when the statement has flag `name`.
    pub fn has_flag(&self, name: &str) -> bool {
        self.flag(name).is_some()
    }

    /// The first argument of the first flag called `name`.
    pub fn flag_value(&self, name: &str) -> Option<&Arg<'a>> {
        self.flag(name).and_then(|f| self.args_of(f).first())
    }

    /// Every flag called `name` with its arguments (for repeatable flags such as
    /// `requires -nodeType`).
    pub fn flag_values<'s>(&'s self, name: &'s str) -> impl Iterator<Item = &'s [Arg<'a>]> + 's {
        self.flags
            .iter()
            .filter(move |f| f.is(name))
            .map(move |f| self.args_of(f))
    }

    /// Flags the command's table does not know.
    pub fn unknown_flags(&self) -> impl Iterator<Item = &Flag<'a>> {
        self.flags.iter().filter(|f| f.spec.is_none())
    }
}

/// A parse error inside a statement; `offset` is relative to the statement's text.
pub type ParseError = LexError;

fn describe(text: &[u8], t: &Token) -> String {
    crate::error::describe_bytes(t.bytes(text))
}

/// Parses one statement's text (from its command word to its `;`), strings read byte by
/// byte (UTF-8 and single-byte code pages).
pub fn parse(text: &[u8]) -> Result<Parsed<'_>, ParseError> {
    parse_in(text, CodePage::SingleByte)
}

/// [`parse`] for a statement of a file in code page `cp` (see [`super::codepage`]).
pub fn parse_in(text: &[u8], cp: CodePage) -> Result<Parsed<'_>, ParseError> {
    let mut parsed = Parsed::empty(text);
    // Every argument kept: the uncapped copy of the loop, without the cap's checks.
    parse_into::<false>(text, usize::MAX, cp, &mut parsed)?;
    Ok(parsed)
}

/// [`parse`] that keeps only the first `keep` positional arguments (every token is still
/// lexed and checked) and returns how many there were: bounded memory for a statement of
/// any size (a 500 MB setAttr), at scan speed.
pub fn parse_capped(text: &[u8], keep: usize) -> Result<(Parsed<'_>, usize), ParseError> {
    parse_capped_in(text, keep, CodePage::SingleByte)
}

/// [`parse_capped`] in code page `cp`.
pub fn parse_capped_in(
    text: &[u8],
    keep: usize,
    cp: CodePage,
) -> Result<(Parsed<'_>, usize), ParseError> {
    let mut parsed = Parsed::empty(text);
    let total = parse_capped_into(text, keep, cp, &mut parsed)?;
    Ok((parsed, total))
}

impl<'a> Parsed<'a> {
    /// A parse of nothing yet, to be filled by [`parse_capped_into`].
    pub fn empty(text: &'a [u8]) -> Parsed<'a> {
        Parsed {
            text,
            command: Command::Other,
            word: &[],
            flags: Vec::new(),
            flag_args: Vec::new(),
            args: Vec::new(),
        }
    }
}

/// [`parse_capped_in`] into `parsed`, whose vectors are cleared and reused: a scan over
/// every statement of a file allocates nothing per statement. Returns the positional
/// count; after an error `parsed` holds what was parsed before it.
pub fn parse_capped_into<'a>(
    text: &'a [u8],
    keep: usize,
    cp: CodePage,
    parsed: &mut Parsed<'a>,
) -> Result<usize, ParseError> {
    parse_into::<true>(text, keep, cp, parsed)
}

/// The parser's loop, in two copies: `CAPPED` false for [`parse_in`] (every argument kept,
/// `keep` unused), true for [`parse_capped_into`]. Always inlined into both, so the
/// per-token work of a plain parse is what it was before the cap existed.
#[inline(always)]
fn parse_into<'a, const CAPPED: bool>(
    text: &'a [u8],
    keep: usize,
    cp: CodePage,
    parsed: &mut Parsed<'a>,
) -> Result<usize, ParseError> {
    parsed.text = text;
    parsed.command = Command::Other;
    parsed.word = &[];
    parsed.flags.clear();
    parsed.flag_args.clear();
    parsed.args.clear();
    let mut total = 0usize;
    let mut lexer = Lexer::new(text).with_code_page(cp);
    let first = match lexer.next() {
        Some(t) => t?,
        None => {
            return Err(LexError {
                offset: 0,
                expected: "a command word",
                found: "end of statement".into(),
            })
        }
    };
    if first.kind != TokenKind::Word {
        return Err(LexError {
            offset: first.start,
            expected: "a command word",
            found: describe(text, &first),
        });
    }
    let word = first.bytes(text);
    let command = Command::from_word(word);
    let lenient = command == Command::Other;
    parsed.command = command;
    parsed.word = word;
    let mut ended = false;
    loop {
        if CAPPED && !ended && parsed.args.len() >= keep {
            // Past the kept arguments plain numbers and words are only counted.
            total += lexer.skip_plain_words();
        }
        let Some(token) = lexer.next() else {
            break;
        };
        let token = token?;
        if ended {
            if lenient {
                // A foreign block statement (`{ ... }`) may be followed by nothing at all,
                // but a stray token after ';' is kept as an argument.
                if !CAPPED || parsed.args.len() < keep {
                    parsed.args.push(simple_arg(text, &token, cp));
                }
                total += usize::from(CAPPED);
                continue;
            }
            return Err(LexError {
                offset: token.start,
                expected: "nothing after the statement's ';'",
                found: describe(text, &token),
            });
        }
        match token.kind {
            TokenKind::Semicolon => ended = true,
            TokenKind::Flag => {
                let name = text.get(token.start + 1..token.end).unwrap_or_default();
                let spec = command.flag(name);
                let arity = spec.map_or(0, |s| s.arity);
                let first_arg = parsed.flag_args.len();
                for _ in 0..arity {
                    let next = match lexer.next() {
                        Some(t) => t?,
                        None => {
                            return Err(LexError {
                                offset: text.len(),
                                expected: "an argument of this flag",
                                found: "end of statement".into(),
                            })
                        }
                    };
                    if next.kind == TokenKind::Semicolon {
                        return Err(LexError {
                            offset: next.start,
                            expected: "an argument of the flag before",
                            found: "';'".into(),
                        });
                    }
                    let arg = value(text, next, &mut lexer, lenient)?;
                    parsed.flag_args.push(arg);
                }
                parsed.flags.push(Flag {
                    name,
                    spec,
                    span: token.start..token.end,
                    args: first_arg..parsed.flag_args.len(),
                    position: if CAPPED { total } else { parsed.args.len() },
                });
            }
            _ => {
                let arg = value(text, token, &mut lexer, lenient)?;
                if !CAPPED || parsed.args.len() < keep {
                    parsed.args.push(arg);
                }
                // Uncapped, the count is the kept arguments' (no counter in the loop).
                total += usize::from(CAPPED);
            }
        }
    }
    if !ended && !lenient {
        return Err(LexError {
            offset: text.len(),
            expected: "';'",
            found: "end of statement".into(),
        });
    }
    Ok(if CAPPED { total } else { parsed.args.len() })
}

#[inline(always)]
fn simple_arg<'a>(text: &'a [u8], t: &Token, code_page: CodePage) -> Arg<'a> {
    let kind = match t.kind {
        TokenKind::String => ArgKind::String,
        TokenKind::Number => ArgKind::Number,
        _ => ArgKind::Word,
    };
    Arg {
        kind,
        raw: t.bytes(text),
        span: t.start..t.end,
        code_page,
    }
}

/// One argument starting with `first`; groups consume tokens up to their closing token.
///
/// The single-token arguments (nearly every one) are made here, inlined into the parser's
/// loop; groups go out of line to [`group_value`].
#[inline(always)]
fn value<'a>(
    text: &'a [u8],
    first: Token,
    lexer: &mut Lexer<'a>,
    lenient: bool,
) -> Result<Arg<'a>, ParseError> {
    match first.kind {
        TokenKind::String | TokenKind::Number | TokenKind::Word | TokenKind::Flag => {
            Ok(simple_arg(text, &first, lexer.code_page()))
        }
        _ => group_value(lexer, text, first, lenient),
    }
}

/// [`value`] for every token that is not an argument by itself: `(` and `{` groups, and
/// anything else (an argument only in lenient statements).
#[inline(never)]
fn group_value<'a>(
    lexer: &mut Lexer<'a>,
    text: &'a [u8],
    first: Token,
    lenient: bool,
) -> Result<Arg<'a>, ParseError> {
    match first.kind {
        TokenKind::LParen | TokenKind::LBrace => {
            let (open, close) = if first.kind == TokenKind::LParen {
                (TokenKind::LParen, TokenKind::RParen)
            } else {
                (TokenKind::LBrace, TokenKind::RBrace)
            };
            let mut depth = 1usize;
            // A concatenation is exactly `( "s" (+ "s")* )`.
            let mut concat = first.kind == TokenKind::LParen;
            let mut expect_string = true;
            let mut end;
            loop {
                let t = match lexer.next() {
                    Some(t) => t?,
                    None => {
                        return Err(LexError {
                            offset: first.start,
                            expected: if close == TokenKind::RParen {
                                "')' closing this parenthesis"
                            } else {
                                "'}' closing this brace"
                            },
                            found: "end of statement".into(),
                        })
                    }
                };
                end = t.end;
                if t.kind == open {
                    depth += 1;
                    concat = false;
                } else if t.kind == close {
                    depth -= 1;
                    if depth == 0 {
                        if expect_string {
                            concat = false;
                        }
                        break;
                    }
                } else if t.kind == TokenKind::Semicolon && close == TokenKind::RParen {
                    return Err(LexError {
                        offset: first.start,
                        expected: "')' closing this parenthesis",
                        found: "';'".into(),
                    });
                } else if concat {
                    match (expect_string, t.kind) {
                        (true, TokenKind::String) => expect_string = false,
                        (false, TokenKind::Plus) => expect_string = true,
                        _ => concat = false,
                    }
                }
            }
            let kind = if close == TokenKind::RBrace {
                ArgKind::Braces
            } else if concat {
                ArgKind::Concat
            } else {
                ArgKind::Group
            };
            if kind == ArgKind::Group && !lenient {
                return Err(LexError {
                    offset: first.start,
                    expected: "a string concatenation ( \"a\" + \"b\" )",
                    found: crate::error::describe_bytes(
                        text.get(first.start..end).unwrap_or_default(),
                    ),
                });
            }
            Ok(Arg {
                kind,
                raw: text.get(first.start..end).unwrap_or_default(),
                span: first.start..end,
                code_page: lexer.code_page(),
            })
        }
        _ if lenient => Ok(simple_arg(text, &first, lexer.code_page())),
        _ => Err(LexError {
            offset: first.start,
            expected: "an argument or flag",
            found: describe(text, &first),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_take_their_arity_and_may_follow_arguments() {
        let p = parse(b"connectAttr \"a.o\" \"b.i\" -na;").unwrap();
        assert_eq!(p.command, Command::ConnectAttr);
        assert_eq!(p.args.len(), 2);
        assert_eq!(p.flags[0].position, 2);
        assert!(p.flags[0].is("nextAvailable"));

        let p = parse(b"createNode transform -s -n \"persp\" -p \"|a\";").unwrap();
        assert_eq!(p.args.len(), 1);
        assert_eq!(&*p.flag_value("name").unwrap().bytes(), b"persp");
        assert_eq!(&*p.flag_value("p").unwrap().bytes(), b"|a");
        assert!(p.has_flag("shared"));

        let p = parse(b"setAttr -k off \".v\" -type \"double3\" 1e+20 -1 .5 ;").unwrap();
        assert_eq!(p.flag_value("k").unwrap().to_bool(), Some(false));
        assert_eq!(p.args.len(), 4);
        assert_eq!(p.args[1].to_f64(), Some(1e20));
        assert_eq!(p.args[2].to_i64(), Some(-1));

        let p = parse(b"requires -nodeType \"a\" -nodeType \"b\" \"plug\" \"1.0\";").unwrap();
        assert_eq!(p.flag_values("nodeType").count(), 2);
        assert_eq!(p.args.len(), 2);
    }

    #[test]
    fn concatenated_strings_join() {
        let p = parse(b"setAttr \".b\" -type \"string\" (\n\t\t\"ab\\n\" \n\t\t+ \"c\");").unwrap();
        let a = &p.args[1];
        assert_eq!(a.kind, ArgKind::Concat);
        assert_eq!(&*a.bytes(), b"ab\nc");
    }

    #[test]
    fn unknown_flags_are_kept() {
        let p = parse(b"setAttr -zz \".a\" 1;").unwrap();
        assert_eq!(p.unknown_flags().count(), 1);
        assert_eq!(p.args.len(), 2);
    }

    #[test]
    fn errors() {
        assert!(parse(b"\"x\";").is_err());
        assert_eq!(parse(b"createNode -n;").unwrap_err().offset, 13);
        assert!(parse(b"setAttr \".a\" (1 + 2);").is_err());
        assert!(parse(b"setAttr \".a\" 1").is_err());
        assert!(parse(b"setAttr \".a\" 1; 2").is_err());
        assert!(parse(b"setAttr \".a\" ( \"x\" ;").is_err());
        // Foreign MEL is parsed leniently.
        let p = parse(b"python(\"import os; \" + $cmd);").unwrap();
        assert_eq!(p.command, Command::Other);
        assert_eq!(p.args[0].kind, ArgKind::Group);
    }

    #[test]
    fn braces_nest() {
        let p = parse(b"setAttr \".p\" -type \"t\" { {1, 2}, \"}\" };").unwrap();
        assert_eq!(p.args[1].kind, ArgKind::Braces);
        assert_eq!(p.args[1].raw, b"{ {1, 2}, \"}\" }");
    }
}
