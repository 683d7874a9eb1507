//! Reading ATOM files, with the `.anim` reader's grammar (the same lexer, statements and
//! `animData` blocks, so both formats accept and refuse the same things there).
//!
//! Strict mode (the default) accepts what Maya writes and the format description allows,
//! and refuses anything else with its line and column. Lenient mode reads on past
//! deviations and reports each as a located warning:
//!
//! | deviation | lenient reading |
//! |---|---|
//! | no `atomVersion`, or one other than 1.0 | read as 1.0 |
//! | unknown keyword at the top level or in a node block | the statement is skipped |
//! | an entry with only one attribute name | the leaf is the name's last part |
//! | a node line without depth or child count | 0 |
//! | a value that is not a number in a `cached` block | skipped |
//! | missing closing braces at the end | closed |
//!
//! Everything is kept: every node block (also several of the same name), every entry in
//! order, the embedded edits file byte for byte.

use super::{AtomAttr, AtomFile, AtomHeader, AtomNode, AttrData, NodeKind, ATOM_VERSION};
use crate::anim::file::lexer::{Kind, Token};
use crate::anim::file::read::{is_header_keyword, HeaderUnits, Parser, Stmt};
use crate::anim::file::ReadOptions;
use crate::diagnostic::Code;
use crate::error::Diagnostic;
use crate::Result;

/// ATOM's own header keywords (besides those it shares with `.anim`).
const HEADER_KEYWORDS: [&str; 4] = ["atomVersion", "mayaVersion", "mayaSceneFile", "offlineFile"];

/// Reads the ATOM file `name` (any [`crate::io`] logical name; `.gz` by content).
pub fn read(name: &str, options: &ReadOptions) -> Result<(AtomFile, Vec<Diagnostic>)> {
    let data = crate::io::read(name)?;
    let (file, mut diags) = read_bytes(&data, options).map_err(|e| e.with_source(name))?;
    for d in &mut diags {
        d.location.source.get_or_insert_with(|| name.to_string());
    }
    Ok((file, diags))
}

/// Reads ATOM text from memory.
pub fn read_bytes(bytes: &[u8], options: &ReadOptions) -> Result<(AtomFile, Vec<Diagnostic>)> {
    let mut p = Parser::new(bytes, options);
    let file = file(&mut p, bytes)?;
    Ok((file, p.diags))
}

fn file(p: &mut Parser<'_>, bytes: &[u8]) -> Result<AtomFile> {
    let first = p.peek().cloned();
    let mut header = AtomHeader::default();
    let mut has_version = false;
    while let Some(word) = p.peek_word() {
        if !is_header_keyword(word, &HEADER_KEYWORDS) {
            break;
        }
        has_version |= word == b"atomVersion";
        header_statement(p, &mut header)?;
    }
    if !has_version {
        let loc = p.location_of(first.as_ref());
        let found = Parser::describe(first.as_ref());
        p.off_spec(
            Code::MissingVersion,
            loc,
            "atomVersion (the first statement)",
            &found,
        )?;
        header.atom_version = ATOM_VERSION.to_string();
    }
    p.note_unstated_units(&HeaderUnits::of_atom(&mut header));
    let anim_header = header.to_anim_header();
    let mut out = AtomFile {
        header,
        ..AtomFile::default()
    };
    while let Some(token) = p.peek().cloned() {
        if token.kind == Kind::Word {
            if let Some(kind) = NodeKind::from_keyword(token.text) {
                out.nodes.push(node(p, kind, &anim_header)?);
                continue;
            }
            match token.text {
                b"animLayers" => {
                    out.layers = layer_list(p)?;
                    continue;
                }
                b"offlineFileData" => {
                    let start = token.offset + token.text.len();
                    let rest = bytes.get(start..).unwrap_or_default();
                    // One separator after the keyword, as Maya writes it.
                    let rest = rest.strip_prefix(b" ").unwrap_or(rest);
                    out.offline_data = Some(rest.to_vec());
                    break;
                }
                word if is_header_keyword(word, &HEADER_KEYWORDS) => {
                    p.off_spec(
                        Code::HeaderInBody,
                        token.location(),
                        "a node block (header keywords come first)",
                        &token.describe(),
                    )?;
                    header_statement(p, &mut out.header)?;
                    continue;
                }
                _ => {}
            }
        }
        p.off_spec(
            Code::UnknownKeyword,
            token.location(),
            "dagNode, node, shape, animLayer, animLayers or offlineFileData",
            &token.describe(),
        )?;
        p.skip_statement();
    }
    Ok(out)
}

fn header_statement(p: &mut Parser<'_>, header: &mut AtomHeader) -> Result<()> {
    // Free text is read as it is, up to the `;`: paths may start with `/`, and Maya's
    // version strings hold `#` (`2013 IB#2 x64`).
    if let Some(keyword) = p.peek().cloned() {
        if matches!(
            keyword.text,
            b"mayaSceneFile" | b"offlineFile" | b"mayaVersion"
        ) {
            if let Some(raw) = p.raw_value(&keyword) {
                let text = String::from_utf8_lossy(raw.trim_ascii()).into_owned();
                match keyword.text {
                    b"mayaSceneFile" => header.scene_file = Some(text),
                    b"offlineFile" => header.offline_file = Some(text),
                    _ => header.maya_version = text,
                }
                return Ok(());
            }
        }
    }
    let stmt = p.statement()?;
    p.require_semi(&stmt)?;
    let keyword = stmt.words[0].text_lossy();
    let joined = || {
        stmt.words[1..]
            .iter()
            .map(|t| t.text_lossy())
            .collect::<Vec<_>>()
            .join(" ")
    };
    match keyword.as_str() {
        "mayaVersion" => {
            header.maya_version = joined();
            return Ok(());
        }
        "mayaSceneFile" => {
            header.scene_file = Some(joined());
            return Ok(());
        }
        "offlineFile" => {
            header.offline_file = Some(joined());
            return Ok(());
        }
        _ => {}
    }
    let Some(value) = p.one_value(&stmt)? else {
        return Ok(());
    };
    let text = value.text_lossy();
    match keyword.as_str() {
        "atomVersion" => {
            if text != ATOM_VERSION {
                p.off_spec(
                    Code::Version,
                    value.location(),
                    "atomVersion 1.0",
                    &value.describe(),
                )?;
            }
            header.atom_version = text;
        }
        _ => p.shared_header(&keyword, &value, HeaderUnits::of_atom(header))?,
    }
    Ok(())
}

/// `animLayers { A B ... }`.
fn layer_list(p: &mut Parser<'_>) -> Result<Vec<String>> {
    p.advance();
    p.expect_brace(Kind::Open)?;
    let words = braced_words(p)?;
    Ok(words.iter().map(|t| t.text_lossy()).collect())
}

/// The words up to the `}` that closes a value list (consumed). A `;` inside is off the
/// format; the end of the file closes the list in lenient mode.
fn braced_words<'a>(p: &mut Parser<'a>) -> Result<Vec<Token<'a>>> {
    let mut words = Vec::new();
    loop {
        let Some(t) = p.peek().cloned() else {
            let eof = p.eof.clone();
            p.off_spec(Code::MissingBrace, eof, "'}'", "end of file")?;
            return Ok(words);
        };
        match t.kind {
            Kind::Close => {
                p.advance();
                return Ok(words);
            }
            Kind::Word => {
                words.push(t);
                p.advance();
            }
            Kind::Open | Kind::Semi => {
                p.off_spec(
                    Code::StrayToken,
                    t.location(),
                    "a value or '}'",
                    &t.describe(),
                )?;
                p.advance();
            }
        }
    }
}

fn node(
    p: &mut Parser<'_>,
    kind: NodeKind,
    header: &crate::anim::file::Header,
) -> Result<AtomNode> {
    let keyword = p.peek().cloned();
    p.advance();
    p.expect_brace(Kind::Open)?;
    let stmt = p.statement()?;
    p.require_semi(&stmt)?;
    let line = stmt
        .words
        .first()
        .or(keyword.as_ref())
        .map_or(0, |t| t.line);
    let mut out = AtomNode::new(kind, "", 0, 0);
    out.line = line;
    match stmt.words.first() {
        Some(name) => out.name = name.text_lossy(),
        None => {
            let at = keyword
                .as_ref()
                .map_or_else(|| p.eof.clone(), Token::end_location);
            p.off_spec(
                Code::MissingName,
                at,
                "the node's name, depth and child count",
                "nothing",
            )?;
        }
    }
    for (i, what) in ["depth", "child count"].iter().enumerate() {
        match stmt.words.get(i + 1) {
            Some(t) => {
                let n = p.integer(t, what)?;
                if i == 0 {
                    out.depth = n;
                } else {
                    out.child_count = n;
                }
            }
            None => {
                let at = stmt
                    .words
                    .last()
                    .map_or_else(|| p.eof.clone(), Token::end_location);
                p.off_spec(Code::FieldCount, at, &format!("the node's {what}"), "';'")?;
                break;
            }
        }
    }
    if let Some(extra) = stmt.words.get(3) {
        p.off_spec(
            Code::FieldCount,
            extra.location(),
            "';' after the name, depth and child count",
            &extra.describe(),
        )?;
    }
    loop {
        let Some(t) = p.peek().cloned() else {
            let eof = p.eof.clone();
            p.off_spec(
                Code::MissingBrace,
                eof,
                &format!("'}}' closing {} {}", kind.keyword(), out.name),
                "end of file",
            )?;
            break;
        };
        match t.kind {
            Kind::Close => {
                p.advance();
                break;
            }
            Kind::Word if matches!(t.text, b"static" | b"cached" | b"anim") => {
                out.attributes.push(attribute(p, header)?);
            }
            Kind::Word => {
                p.off_spec(
                    Code::UnknownKeyword,
                    t.location(),
                    "static, cached, anim or '}'",
                    &t.describe(),
                )?;
                p.skip_statement();
            }
            Kind::Open | Kind::Semi => {
                p.off_spec(
                    Code::StrayToken,
                    t.location(),
                    "an attribute entry",
                    &t.describe(),
                )?;
                p.advance();
            }
        }
    }
    Ok(out)
}

/// `static|cached|anim FULL LEAF INDEX [LAYER];` and its value block or `animData`.
fn attribute(p: &mut Parser<'_>, header: &crate::anim::file::Header) -> Result<AtomAttr> {
    let stmt: Stmt<'_> = p.statement()?;
    p.require_semi(&stmt)?;
    let keyword = stmt.words[0].clone();
    let rest = &stmt.words[1..];
    let is_number = |t: &Token<'_>| {
        std::str::from_utf8(t.text)
            .ok()
            .and_then(|s| s.parse::<f64>().ok())
            .is_some()
    };
    let names: Vec<&Token<'_>> = rest.iter().take_while(|t| !is_number(t)).take(2).collect();
    let (attribute, leaf) = match names.as_slice() {
        [full, leaf] => (full.text_lossy(), leaf.text_lossy()),
        [one] => {
            p.off_spec(
                Code::FieldCount,
                one.end_location(),
                "the leaf attribute name after the full one",
                "one name",
            )?;
            let full = one.text_lossy();
            let leaf = full.rsplit('.').next().unwrap_or(&full).to_string();
            (full, leaf)
        }
        _ => {
            p.off_spec(
                Code::FieldCount,
                keyword.end_location(),
                "the attribute's full and leaf names and its index",
                "no names",
            )?;
            (String::new(), String::new())
        }
    };
    let after_names = &rest[names.len()..];
    let index = match after_names.first() {
        Some(t) => p.integer(t, "the attribute index")?,
        None => {
            let at = rest.last().unwrap_or(&keyword).end_location();
            p.off_spec(Code::FieldCount, at, "the attribute index", "';'")?;
            0
        }
    };
    let layer = after_names.get(1).map(|t| t.text_lossy());
    if let Some(extra) = after_names.get(2) {
        p.off_spec(
            Code::FieldCount,
            extra.location(),
            "';' after the index (and an animation layer's name)",
            &extra.describe(),
        )?;
    }
    let data = match keyword.text {
        b"anim" => {
            if p.peek_word() != Some(b"animData") {
                let next = p.peek().cloned();
                let (loc, found) = (
                    p.location_of(next.as_ref()),
                    Parser::describe(next.as_ref()),
                );
                p.off_spec(Code::MissingAnimData, loc, "animData", &found)?;
                return Ok(AtomAttr {
                    attribute,
                    leaf,
                    index,
                    layer,
                    data: AttrData::Static(Vec::new()),
                    line: keyword.line,
                });
            }
            AttrData::Curve(p.anim_data(header)?)
        }
        kind => {
            p.expect_brace(Kind::Open)?;
            let words = braced_words(p)?;
            if kind == b"static" {
                AttrData::Static(words.iter().map(|t| t.text_lossy()).collect())
            } else {
                let mut values = Vec::with_capacity(words.len());
                for w in &words {
                    if let Some(v) = p.number(w, "a baked value")? {
                        values.push(v);
                    }
                }
                AttrData::Cached(values)
            }
        }
    };
    Ok(AtomAttr {
        attribute,
        leaf,
        index,
        layer,
        data,
        line: keyword.line,
    })
}
