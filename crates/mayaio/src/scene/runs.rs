//! setAttr statements as plugs, a leaf the scene's value and node modules share: the plug a
//! statement sets, and the runs of statements that are one value (successive chunks of
//! one array, as Maya splits `.vt[0:165]`, `.vt[166:331]` ...).

use crate::ascii::command::Command;
use crate::ascii::value::decode::peek_plug_token;
use crate::ascii::Statement;
use crate::names;

/// The plug of a setAttr without the leading dot, node part dropped.
pub(crate) fn plug_of(s: &Statement<'_>) -> Option<Vec<u8>> {
    let p = crate::ascii::light::first_arg(Command::SetAttr, s.text(), s.document().code_page())?;
    let (node, attr) = names::split_plug(&p);
    let _ = node;
    Some(attr.to_vec())
}

/// The runs of `stmts` that are one value each: a statement alone, or successive chunks
/// of one array (same document, same plug but for the last index, each range starting
/// right after the one before ends).
pub(crate) fn runs(stmts: &[Statement<'_>]) -> Vec<std::ops::Range<usize>> {
    let chunks: Vec<_> = stmts.iter().map(chunk_of).collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < stmts.len() {
        let mut end = i + 1;
        while end < stmts.len()
            && std::ptr::eq(stmts[end - 1].document(), stmts[end].document())
            && continues(chunks[end - 1], chunks[end])
        {
            end += 1;
        }
        out.push(i..end);
        i = end;
    }
    out
}

/// The chunk a setAttr writes, read from its plug token without parsing the plug: the
/// plug without its last index, and that index's range (`".vt[0:165]"` gives `.vt`, 0,
/// 165). `None` unless the last index is a range.
fn chunk_of<'t>(s: &Statement<'t>) -> Option<(&'t [u8], u64, u64)> {
    let raw = peek_plug_token(s.text())?;
    let inner = raw.strip_suffix(b"\"").unwrap_or(raw);
    let body = inner.strip_suffix(b"]")?;
    let open = memchr::memrchr(b'[', body)?;
    let range = std::str::from_utf8(&body[open + 1..]).ok()?;
    let (a, b) = range.split_once(':')?;
    let (a, b) = (a.trim().parse().ok()?, b.trim().parse().ok()?);
    let base = &body[..open];
    Some((base.strip_prefix(b"\"").unwrap_or(base), a, b))
}

/// True when `next` is the chunk after `prev` of one array: same document, same plug but
/// for its last index, both ranges, `next` starting right after `prev` ends.
fn continues(prev: Option<(&[u8], u64, u64)>, next: Option<(&[u8], u64, u64)>) -> bool {
    match (prev, next) {
        (Some((a, _, a_end)), Some((b, b_start, _))) => {
            a_end.checked_add(1) == Some(b_start) && a == b
        }
        _ => false,
    }
}
