//! Cheap looks at statements the scene loader meets by the million: the plug of a setAttr
//! (without touching its value) and the two plugs and flags of a connectAttr, read with the
//! allocation-free lexer instead of the full parser.

use std::borrow::Cow;

use crate::ascii::codepage::CodePage;
use crate::ascii::command::Command;
use crate::ascii::lexer::{Lexer, Token, TokenKind};
use crate::ascii::text;

/// A string or word token's text; strings are read per character of `cp` (a 0x5C trail
/// byte, as in Shift_JIS `表`, is part of its character, never an escape).
fn token_text(kind: TokenKind, raw: &[u8], cp: CodePage) -> Option<Cow<'_, [u8]>> {
    match kind {
        TokenKind::String => Some(text::unescape_in(raw, cp)),
        TokenKind::Word => Some(Cow::Borrowed(raw)),
        _ => None,
    }
}

/// The first positional argument of a statement of `command` (a setAttr's plug, an
/// addAttr-free select's node), skipping flags by the command's arity table. Stops at the
/// argument: the value after it is never read. `cp`: the file's code page.
pub(crate) fn first_arg(command: Command, text: &[u8], cp: CodePage) -> Option<Cow<'_, [u8]>> {
    let mut lexer = Lexer::new(text).with_code_page(cp);
    lexer.next()?.ok()?;
    loop {
        let t = lexer.next()?.ok()?;
        match t.kind {
            TokenKind::Flag => {
                let name = text.get(t.start + 1..t.end).unwrap_or_default();
                let arity = command.flag(name).map_or(0, |s| s.arity);
                for _ in 0..arity {
                    let a = lexer.next()?.ok()?;
                    if a.kind == TokenKind::Semicolon {
                        return None;
                    }
                }
            }
            TokenKind::String | TokenKind::Word => {
                return token_text(t.kind, t.bytes(text), cp);
            }
            _ => return None,
        }
    }
}

/// Reads the arguments of the flag token `flag`: its short name when `command` knows it,
/// and its last argument token (none for a flag without arguments or an unknown one).
/// None when the statement ends or fails to lex before the flag's arguments do.
fn flag(
    lexer: &mut Lexer<'_>,
    text: &[u8],
    command: Command,
    flag: &Token,
) -> Option<(Option<&'static str>, Option<Token>)> {
    let name = text.get(flag.start + 1..flag.end).unwrap_or_default();
    let spec = command.flag(name);
    let mut last = None;
    for _ in 0..spec.map_or(0, |s| s.arity) {
        last = Some(lexer.next()?.ok()?);
    }
    Some((spec.map(|s| s.short), last))
}

/// What a createNode says (type, `-n`, `-p`, `-s`), read without allocating.
pub(crate) struct Create<'a> {
    pub type_name: Cow<'a, [u8]>,
    pub name: Option<Cow<'a, [u8]>>,
    pub parent: Option<Cow<'a, [u8]>>,
    pub shared: bool,
}

pub(crate) fn create_node(text: &[u8], cp: CodePage) -> Option<Create<'_>> {
    let mut lexer = Lexer::new(text).with_code_page(cp);
    lexer.next()?.ok()?;
    let mut out = Create {
        type_name: Cow::Borrowed(&[]),
        name: None,
        parent: None,
        shared: false,
    };
    let mut have_type = false;
    while let Some(t) = lexer.next() {
        let t = t.ok()?;
        match t.kind {
            TokenKind::Semicolon => break,
            TokenKind::Flag => {
                let (short, arg) = flag(&mut lexer, text, Command::CreateNode, &t)?;
                let value = match arg {
                    Some(a) => Some(token_text(a.kind, a.bytes(text), cp)?),
                    None => None,
                };
                match short {
                    Some("n") => out.name = value,
                    Some("p") => out.parent = value,
                    Some("s") => out.shared = true,
                    _ => {}
                }
            }
            TokenKind::String | TokenKind::Word if !have_type => {
                out.type_name = token_text(t.kind, t.bytes(text), cp)?;
                have_type = true;
            }
            _ => return None,
        }
    }
    have_type.then_some(out)
}

/// What the connectAttr / disconnectAttr statement `id` of `doc` says.
pub(crate) fn link_of(
    doc: &crate::ascii::Document,
    id: crate::ascii::StatementId,
) -> Option<Link<'_>> {
    let s = doc.get(id)?;
    link(s.command(), s.text(), doc.code_page())
}

/// What a connectAttr or disconnectAttr says.
pub(crate) struct Link<'a> {
    pub src: Cow<'a, [u8]>,
    pub dst: Cow<'a, [u8]>,
    pub next_available: bool,
    pub force: bool,
    pub lock: Option<bool>,
}

/// The plugs and flags of a connectAttr / disconnectAttr (flags may come after the plugs).
pub(crate) fn link(command: Command, text: &[u8], cp: CodePage) -> Option<Link<'_>> {
    let mut lexer = Lexer::new(text).with_code_page(cp);
    lexer.next()?.ok()?;
    let mut plugs: [Option<Cow<'_, [u8]>>; 2] = [None, None];
    let mut count = 0;
    let mut out_flags = (false, false, None);
    while let Some(t) = lexer.next() {
        let t = t.ok()?;
        match t.kind {
            TokenKind::Semicolon => break,
            TokenKind::Flag => {
                let (short, arg) = flag(&mut lexer, text, command, &t)?;
                let value = arg.map(|a| a.bytes(text));
                match short {
                    Some("na") => out_flags.0 = true,
                    Some("f") => out_flags.1 = true,
                    Some("l") => out_flags.2 = value.and_then(text::parse_bool),
                    _ => {}
                }
            }
            TokenKind::String | TokenKind::Word => {
                if count < 2 {
                    plugs[count] = token_text(t.kind, t.bytes(text), cp);
                }
                count += 1;
            }
            _ => return None,
        }
    }
    let [Some(src), Some(dst)] = plugs else {
        return None;
    };
    Some(Link {
        src,
        dst,
        next_available: out_flags.0,
        force: out_flags.1,
        lock: out_flags.2,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plugs_without_values() {
        let p = first_arg(
            Command::SetAttr,
            b"setAttr -k off -s 3 \".v\" no;",
            CodePage::SingleByte,
        )
        .unwrap();
        assert_eq!(&*p, b".v");
        let p = first_arg(
            Command::SetAttr,
            b"setAttr \".vt[0:2]\" -type \"float3\" 1 2 3 4 5 6 7 8 9;",
            CodePage::SingleByte,
        )
        .unwrap();
        assert_eq!(&*p, b".vt[0:2]");
        assert!(first_arg(Command::SetAttr, b"setAttr -s;", CodePage::SingleByte).is_none());
        let l = link(
            Command::ConnectAttr,
            b"connectAttr \"a.o\" \"b.i\" -na -l on;",
            CodePage::SingleByte,
        )
        .unwrap();
        assert_eq!((&*l.src, &*l.dst), (&b"a.o"[..], &b"b.i"[..]));
        assert!(l.next_available && !l.force && l.lock == Some(true));
        assert!(link(
            Command::ConnectAttr,
            b"connectAttr \"a.o\";",
            CodePage::SingleByte
        )
        .is_none());
    }

    /// Issue 15: in Shift_JIS `表` is `95 5C`; read per byte, its trail byte escaped the
    /// closing quote and the node `表` vanished from the scene.
    #[test]
    fn names_ending_in_a_0x5c_trail_byte_are_read_per_character() {
        let sjis = CodePage::ShiftJis;
        let c = create_node(
            b"createNode transform -n \"\x95\x5c\" -p \"A\x95\x5cB\";",
            sjis,
        )
        .unwrap();
        assert_eq!(c.name.as_deref(), Some(&b"\x95\x5c"[..]));
        assert_eq!(c.parent.as_deref(), Some(&b"A\x95\x5cB"[..]));
        let l = link(
            Command::ConnectAttr,
            b"connectAttr \"\x95\x5c.t\" \"b.t\";",
            sjis,
        )
        .unwrap();
        assert_eq!((&*l.src, &*l.dst), (&b"\x95\x5c.t"[..], &b"b.t"[..]));
        let p = first_arg(Command::SetAttr, b"setAttr \"\x95\x5c.tx\" 1;", sjis).unwrap();
        assert_eq!(&*p, b"\x95\x5c.tx");
        // Per byte (a UTF-8 or single-byte file) the same bytes are an escaped quote.
        let c = create_node(
            b"createNode transform -n \"\x95\x5c\";",
            CodePage::SingleByte,
        );
        assert!(c.is_none_or(|c| c.name.as_deref() != Some(&b"\x95\x5c"[..])));
    }
}
