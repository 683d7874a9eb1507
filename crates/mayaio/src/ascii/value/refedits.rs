//! Decoding reference edits (`dataReferenceEdits`, `sceneEdits`) from setAttr text; the
//! record types and their codes are [`crate::value::refedits`].

use super::cursor::{err, Cursor, DResult, Next};
pub use crate::value::refedits::*;
use crate::value::Text;

fn text_arg(
    c: &mut Cursor<'_>,
    what: &str,
    enc: &'static encoding_rs::Encoding,
) -> DResult<EditArg> {
    let (start, raw, s) = c.string(what, true)?;
    Ok(EditArg::Text {
        text: Text::new(s.into_owned(), enc),
        span: start..start + raw.len(),
    })
}

fn int_arg(c: &mut Cursor<'_>, what: &str) -> DResult<EditArg> {
    c.skip_space();
    let start = c.pos;
    let value = c.i64(what)?;
    Ok(EditArg::Int {
        value,
        span: start..c.pos,
    })
}

fn is_int_token(c: &mut Cursor<'_>) -> bool {
    if c.peek() != Next::Bare {
        return false;
    }
    let save = c.pos;
    let ok = c
        .bareword()
        .is_some_and(|(_, w)| super::cursor::parse_int(w).is_some());
    c.pos = save;
    ok
}

/// Reads one record whose code was just read. `last_in_section` guards the heuristic for
/// unknown codes (see the module docs) from eating the next section's header.
fn record(
    c: &mut Cursor<'_>,
    code: i64,
    start: usize,
    enc: &'static encoding_rs::Encoding,
    last_in_section: bool,
) -> DResult<RefEdit> {
    let kind = RefEditKind::from_code(code);
    let mut args = Vec::new();
    let strings = |c: &mut Cursor<'_>, n: usize, args: &mut Vec<EditArg>| -> DResult<()> {
        for _ in 0..n {
            args.push(text_arg(c, "an edit argument (a string)", enc)?);
        }
        Ok(())
    };
    match kind {
        RefEditKind::Parent
        | RefEditKind::SetAttr
        | RefEditKind::ConnectAttr
        | RefEditKind::DeleteAttr => strings(c, 3, &mut args)?,
        RefEditKind::AddAttr => strings(c, 4, &mut args)?,
        RefEditKind::Lock | RefEditKind::Unlock => strings(c, 2, &mut args)?,
        RefEditKind::Placeholder => {
            let mode = int_arg(c, "a placeholder edit mode")?;
            let n = if mode.as_int() == Some(0) { 6 } else { 4 };
            args.push(mode);
            strings(c, n, &mut args)?;
        }
        RefEditKind::Relationship => {
            strings(c, 2, &mut args)?;
            let at = c.pos;
            let count = int_arg(c, "a member count")?;
            let n = count.as_int().unwrap_or(0);
            if n < 0 || n as usize > c.end.saturating_sub(c.pos) / 3 + 1 {
                return err(at, "a member count the statement can hold", n.to_string());
            }
            args.push(count);
            strings(c, n as usize, &mut args)?;
            if is_int_token(c) {
                args.push(int_arg(c, "a number")?);
            }
        }
        RefEditKind::Unknown(_) => loop {
            if !matches!(c.peek(), Next::String | Next::Paren) {
                break;
            }
            if last_in_section {
                // A string followed by a count starts the next section.
                let save = c.pos;
                c.string("a string", false)?;
                let header = is_int_token(c);
                c.pos = save;
                if header {
                    break;
                }
            }
            args.push(text_arg(c, "an edit argument", enc)?);
        },
    }
    Ok(RefEdit {
        kind,
        args,
        span: start..c.pos,
    })
}

fn edit_list(
    c: &mut Cursor<'_>,
    count: usize,
    enc: &'static encoding_rs::Encoding,
) -> DResult<Vec<RefEdit>> {
    let mut edits = Vec::with_capacity(count.min(1 << 16));
    for i in 0..count {
        c.skip_space();
        let start = c.pos;
        let code = c.i64("an edit code")?;
        edits.push(record(c, code, start, enc, i + 1 == count)?);
    }
    Ok(edits)
}

pub(crate) fn reference_edits(
    c: &mut Cursor<'_>,
    enc: &'static encoding_rs::Encoding,
) -> DResult<ReferenceEdits> {
    let (_, _, owner) = c.string("the owning reference node's name", true)?;
    let owner = Text::new(owner.into_owned(), enc);
    let mut sections = Vec::new();
    while !c.at_values_end() {
        let (_, _, node) = c.string("a reference node's name", true)?;
        let n = c.count("an edit count", 4)?;
        let edits = edit_list(c, n, enc)?;
        sections.push(EditSection {
            reference_node: Text::new(node.into_owned(), enc),
            edits,
        });
    }
    Ok(ReferenceEdits { owner, sections })
}

pub(crate) fn scene_edits(
    c: &mut Cursor<'_>,
    enc: &'static encoding_rs::Encoding,
) -> DResult<SceneEdits> {
    let (_, _, manager) = c.string("the edits manager's name", true)?;
    let na = c.count("an assembly count", 3)?;
    let mut assemblies = Vec::with_capacity(na);
    for _ in 0..na {
        let (_, _, s) = c.string("an assembly name", true)?;
        assemblies.push(Text::new(s.into_owned(), enc));
    }
    let ne = c.count("an edit count", 6)?;
    let mut edits = Vec::with_capacity(ne);
    for i in 0..ne {
        let flags = c.i64("an edit's flags")?;
        let at = c.pos;
        let assembly = c.i64("an assembly index")?;
        if assembly < 0 || assembly as usize >= na.max(1) {
            return err(
                at,
                format!("an assembly index below {na}"),
                assembly.to_string(),
            );
        }
        c.skip_space();
        let start = c.pos;
        let code = c.i64("an edit code")?;
        let edit = record(c, code, start, enc, i + 1 == ne)?;
        edits.push(SceneEdit {
            flags,
            assembly,
            edit,
        });
    }
    Ok(SceneEdits {
        manager: Text::new(manager.into_owned(), enc),
        assemblies,
        edits,
    })
}
