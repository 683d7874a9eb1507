//! Big arrays written as several statements: `setAttr -s 1200 ".vt[0:165]" ...`,
//! `setAttr ".vt[166:331]" ...`, ... Continuation chunks drop `-type` (and `-s`); they
//! inherit the type of the chunk before. [`decode_chunks`] decodes the statements of one
//! attribute in order and concatenates their values.

use super::decode::decode_set_attr;
use crate::ascii::Statement;
use crate::value::merge::{append, single_as_elements};
use crate::value::{DecodeContext, Index, SetAttr, TypeSource};
use crate::{Error, Result};

/// Decodes the successive setAttr statements of one attribute (same plug but for the last
/// index) and concatenates their values: element ranges, polyFaces, lists and untyped
/// numbers append; the result's plug covers the first to the last index written, its `-s`
/// and flags are the first chunk's.
pub fn decode_chunks<'d>(
    stmts: impl IntoIterator<Item = Statement<'d>>,
    ctx: &DecodeContext<'_>,
) -> Result<SetAttr> {
    let mut iter = stmts.into_iter();
    let Some(first_stmt) = iter.next() else {
        return Err(Error::Invalid(
            "decode_chunks needs at least one statement".into(),
        ));
    };
    let mut merged = decode_set_attr(&first_stmt, ctx)?;
    let mut first_converted = false;
    let inherited = match merged.type_source {
        TypeSource::Explicit | TypeSource::Inherited => merged.type_name.clone(),
        _ => None,
    };
    let base = merged.plug.without_last_index();
    let mut last_bound = merged
        .plug
        .last_index()
        .and_then(|i| i.bounds())
        .map(|b| b.1);
    let first_bound = merged
        .plug
        .last_index()
        .and_then(|i| i.bounds())
        .map(|b| b.0);
    for stmt in iter {
        let c = ctx.with_inherited_type(inherited.as_deref().or(ctx.inherited_type));
        let next = decode_set_attr(&stmt, &c)?;
        if next.plug.without_last_index() != base {
            return Err(Error::format_at(
                stmt.location(),
                format!("a chunk of {base}"),
                next.plug.to_string(),
            ));
        }
        if let Some(b) = next.plug.last_index().and_then(|i| i.bounds()) {
            last_bound = Some(b.1);
        }
        if !first_converted {
            merged.value = merged
                .value
                .take()
                .map(|v| single_as_elements(&merged.plug, v));
            first_converted = true;
        }
        let next_value = next.value.map(|v| single_as_elements(&next.plug, v));
        append(&mut merged.value, next_value)
            .map_err(|what| Error::format_at(stmt.location(), what, "another kind of value"))?;
    }
    if let (Some(a), Some(b)) = (first_bound, last_bound) {
        if b >= a {
            merged.plug = merged.plug.with_last_index(Index::Range(a, b));
        }
    }
    Ok(merged)
}
