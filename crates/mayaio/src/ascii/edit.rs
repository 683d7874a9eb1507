//! The .ma layer's edit primitives, at the level of statements: where Maya puts new
//! statements (the ends of the header, node and connection sections), splicing new bytes
//! into one argument of a statement, and how an argument holding a name is written. The
//! scene's edits ([`crate::scene`]) decide what changes and use these to render it.

use std::collections::{HashMap, HashSet};
use std::ops::Range;

use super::command::Command;
use super::parse::ArgKind;
use super::{text, Document, StatementId};
use crate::{Error, Result};

/// Byte-range replacements to make in one statement's text.
pub(crate) type Splices = Vec<(Range<usize>, Vec<u8>)>;

/// Document-order positions of statement ids (one pass over the document); `usize::MAX`
/// for ids that are gone.
pub(crate) fn positions(doc: &Document, ids: &[StatementId]) -> Vec<usize> {
    let want: HashSet<StatementId> = ids.iter().copied().collect();
    let mut at = HashMap::with_capacity(ids.len());
    for (i, s) in doc.statements().enumerate() {
        if want.contains(&s.id()) {
            at.insert(s.id(), i);
        }
    }
    ids.iter()
        .map(|id| at.get(id).copied().unwrap_or(usize::MAX))
        .collect()
}

/// Splices argument replacements into a statement's text.
pub(crate) fn splice(doc: &mut Document, id: StatementId, mut edits: Splices) -> Result<()> {
    let Some(s) = doc.get(id) else {
        return Err(Error::Invalid(format!("statement {id} is gone")));
    };
    let mut text = s.text().to_vec();
    edits.sort_by_key(|e| std::cmp::Reverse(e.0.start));
    for (range, bytes) in edits {
        if range.end <= text.len() && range.start <= range.end {
            text.splice(range, bytes);
        }
    }
    doc.replace(id, text)
}

/// The text of an argument holding `value`: a bareword stays a bareword when it can.
pub(crate) fn arg_text(kind: ArgKind, value: &[u8]) -> Vec<u8> {
    let bare_ok = !value.is_empty()
        && value.iter().all(|&b| {
            crate::names::is_name_byte(b) || matches!(b, b':' | b'|' | b'.' | b'[' | b']')
        });
    if kind == ArgKind::Word && bare_ok {
        value.to_vec()
    } else {
        text::quote(value)
    }
}

/// Statement ids by command, in document order.
pub(crate) fn statements_of(doc: &Document, commands: &[Command]) -> Vec<StatementId> {
    doc.statements()
        .filter(|s| commands.contains(&s.command()))
        .map(|s| s.id())
        .collect()
}

/// The last statement of the node section (createNode and select blocks, parent
/// statements) before the first connection, relationship or metadata statement.
pub(crate) fn node_section_end(doc: &Document) -> Option<StatementId> {
    let mut last = None;
    let mut last_header = None;
    for s in doc.statements() {
        match s.command() {
            Command::ConnectAttr
            | Command::DisconnectAttr
            | Command::Relationship
            | Command::DataStructure
            | Command::ApplyMetadata => break,
            Command::File | Command::Requires | Command::CurrentUnit | Command::FileInfo => {
                last_header = Some(s.id())
            }
            Command::Other => {}
            _ => last = Some(s.id()),
        }
    }
    last.or(last_header)
}

/// The last statement inside a createNode block (where Maya puts new nodes: before the
/// `select -ne` blocks of default nodes).
pub(crate) fn create_section_end(doc: &Document) -> Option<StatementId> {
    let mut last = None;
    let mut in_create = false;
    for s in doc.statements() {
        match s.command() {
            Command::CreateNode => {
                in_create = true;
                last = Some(s.id());
            }
            Command::Select | Command::Parent => in_create = false,
            Command::ConnectAttr | Command::DisconnectAttr | Command::Relationship => break,
            c if c.acts_on_current_node() && in_create => last = Some(s.id()),
            _ => {}
        }
    }
    last
}

/// The last header statement of one of `commands` before the first createNode.
pub(crate) fn header_end(doc: &Document, commands: &[Command]) -> Option<StatementId> {
    let mut last = None;
    for s in doc.statements() {
        if commands.contains(&s.command()) {
            last = Some(s.id());
        }
        if s.command() == Command::CreateNode {
            break;
        }
    }
    last
}

/// Inserts a statement after `anchor`, or first in the file without one.
pub(crate) fn insert_after_or_start(
    doc: &mut Document,
    anchor: Option<StatementId>,
    text: Vec<u8>,
) -> Result<StatementId> {
    match anchor {
        Some(a) => doc.insert_after(a, text),
        None => match doc.statements().next().map(|s| s.id()) {
            Some(first) => doc.insert_before(first, text),
            None => doc.push(text),
        },
    }
}

/// The statement before `id` in document order.
pub(crate) fn previous(doc: &Document, id: StatementId) -> Option<StatementId> {
    let mut prev = None;
    for s in doc.statements() {
        if s.id() == id {
            return prev;
        }
        prev = Some(s.id());
    }
    None
}

/// Rewrites every string argument of a statement with `f` (None: unchanged); true when
/// something changed.
pub(crate) fn rewrite_strings(
    doc: &mut Document,
    id: StatementId,
    f: impl Fn(&[u8]) -> Option<Vec<u8>>,
) -> Result<bool> {
    let edits: Splices = {
        let Some(s) = doc.get(id) else {
            return Ok(false);
        };
        let p = s.parse()?;
        p.args
            .iter()
            .chain(p.flag_args.iter())
            .filter(|a| a.kind == ArgKind::String)
            .filter_map(|a| f(&a.bytes()).map(|v| (a.span.clone(), text::quote(&v))))
            .collect()
    };
    if edits.is_empty() {
        return Ok(false);
    }
    splice(doc, id, edits)?;
    Ok(true)
}
