//! Reference edits: `-type "dataReferenceEdits"` on reference nodes and `-type
//! "sceneEdits"` on assembly edit managers.
//!
//! dataReferenceEdits: the owning reference node, then sections `"<reference node>" <edit
//! count>`, each followed by its edits. An edit is a code and its arguments; the codes and
//! arities below are the ones Maya writes (checked on Maya-written files):
//!
//! | code | edit | arguments |
//! |---:|---|---|
//! | 0 | parent | child, new parent, flags (`"-s -r "`) |
//! | 1 | addAttr | node, long name, short name, flags (` -ci 1 -at "double"`) |
//! | 2 | setAttr | node, attribute, the value as setAttr arguments (` -type "double3" 0 0 0`) |
//! | 3 | connectAttr | source plug, destination plug, flags (`-na`) |
//! | 4 | deleteAttr | node, attribute, flags |
//! | 5 | connection through a placeholder | mode, reference node, then with mode 0: source plug, destination plug, source placeholder, destination placeholder, extra; other modes: plug, placeholder, extra |
//! | 7 | relationship | kind (`link`, `shadowLink`, `ignore` ...), relationship node, member count, members, a trailing number |
//! | 8 | lock | node, attribute |
//! | 9 | unlock | node, attribute |
//!
//! Records of any other code are kept as [`RefEditKind::Unknown`] with the strings that
//! follow them. Node names are usually quoted; some Maya versions write them bare, which
//! is accepted. Every argument keeps its byte span in the statement, for rewriting.

use std::ops::Range;

use super::cursor::{err, Cursor, DResult, Next};
use super::Text;

/// What an edit does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "camelCase")]
pub enum RefEditKind {
    Parent,
    AddAttr,
    SetAttr,
    ConnectAttr,
    DeleteAttr,
    /// A connection to or from the scene through the reference node's placeholder list.
    Placeholder,
    Relationship,
    Lock,
    Unlock,
    Unknown(i64),
}

impl RefEditKind {
    pub fn from_code(code: i64) -> RefEditKind {
        match code {
            0 => RefEditKind::Parent,
            1 => RefEditKind::AddAttr,
            2 => RefEditKind::SetAttr,
            3 => RefEditKind::ConnectAttr,
            4 => RefEditKind::DeleteAttr,
            5 => RefEditKind::Placeholder,
            7 => RefEditKind::Relationship,
            8 => RefEditKind::Lock,
            9 => RefEditKind::Unlock,
            other => RefEditKind::Unknown(other),
        }
    }

    pub fn code(self) -> i64 {
        match self {
            RefEditKind::Parent => 0,
            RefEditKind::AddAttr => 1,
            RefEditKind::SetAttr => 2,
            RefEditKind::ConnectAttr => 3,
            RefEditKind::DeleteAttr => 4,
            RefEditKind::Placeholder => 5,
            RefEditKind::Relationship => 7,
            RefEditKind::Lock => 8,
            RefEditKind::Unlock => 9,
            RefEditKind::Unknown(c) => c,
        }
    }

    /// The MEL command the edit stands for.
    pub fn name(self) -> &'static str {
        match self {
            RefEditKind::Parent => "parent",
            RefEditKind::AddAttr => "addAttr",
            RefEditKind::SetAttr => "setAttr",
            RefEditKind::ConnectAttr => "connectAttr",
            RefEditKind::DeleteAttr => "deleteAttr",
            RefEditKind::Placeholder => "connectAttr (placeholder)",
            RefEditKind::Relationship => "relationship",
            RefEditKind::Lock => "lock",
            RefEditKind::Unlock => "unlock",
            RefEditKind::Unknown(_) => "unknown",
        }
    }
}

/// One argument of an edit.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum EditArg {
    /// A string (or a bare name), decoded.
    Text {
        text: Text,
        /// Byte span of the token in the statement's text.
        #[serde(skip)]
        span: Range<usize>,
    },
    Int {
        value: i64,
        #[serde(skip)]
        span: Range<usize>,
    },
}

impl EditArg {
    pub fn as_str(&self) -> Option<&str> {
        match self {
            EditArg::Text { text, .. } => std::str::from_utf8(&text.bytes).ok(),
            EditArg::Int { .. } => None,
        }
    }

    /// The decoded text of a string argument.
    pub fn text(&self) -> Option<std::borrow::Cow<'_, str>> {
        match self {
            EditArg::Text { text, .. } => Some(text.text()),
            EditArg::Int { .. } => None,
        }
    }

    pub fn as_int(&self) -> Option<i64> {
        match self {
            EditArg::Int { value, .. } => Some(*value),
            EditArg::Text { .. } => None,
        }
    }

    pub fn span(&self) -> Range<usize> {
        match self {
            EditArg::Text { span, .. } | EditArg::Int { span, .. } => span.clone(),
        }
    }
}

/// One edit record.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RefEdit {
    pub kind: RefEditKind,
    /// The arguments after the code, in order (the mode of a placeholder edit and the
    /// member count of a relationship edit included).
    pub args: Vec<EditArg>,
    /// Byte span of the whole record in the statement's text.
    #[serde(skip)]
    pub span: Range<usize>,
}

impl RefEdit {
    /// The string arguments, in order.
    pub fn strings(&self) -> Vec<&str> {
        self.args.iter().filter_map(EditArg::as_str).collect()
    }

    /// The node or plug the edit acts on first (child of a parent edit, node of setAttr,
    /// addAttr, deleteAttr, lock; source of connectAttr; the reference-side plug of a
    /// placeholder edit; the relationship node).
    pub fn target(&self) -> Option<&str> {
        match self.kind {
            RefEditKind::Placeholder => self.args.get(2).and_then(EditArg::as_str),
            RefEditKind::Relationship => self.args.get(1).and_then(EditArg::as_str),
            _ => self.args.first().and_then(EditArg::as_str),
        }
    }

    /// For setAttr edits: the attribute and its value text (setAttr arguments).
    pub fn set_attr(&self) -> Option<(&str, &str)> {
        if self.kind != RefEditKind::SetAttr {
            return None;
        }
        Some((self.args.get(1)?.as_str()?, self.args.get(2)?.as_str()?))
    }
}

/// The edits recorded for one reference node.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EditSection {
    pub reference_node: Text,
    pub edits: Vec<RefEdit>,
}

/// A decoded `dataReferenceEdits` value.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReferenceEdits {
    /// The reference node that owns the edits.
    pub owner: Text,
    pub sections: Vec<EditSection>,
}

impl ReferenceEdits {
    /// Every edit of every section.
    pub fn edits(&self) -> impl Iterator<Item = &RefEdit> {
        self.sections.iter().flat_map(|s| s.edits.iter())
    }
}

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

/// One edit of a `sceneEdits` value.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SceneEdit {
    /// The number Maya writes before the assembly index (1 in every file seen).
    pub flags: i64,
    /// Index into [`SceneEdits::assemblies`].
    pub assembly: i64,
    pub edit: RefEdit,
}

/// A decoded `sceneEdits` value: the edits manager, the assemblies it edits, the edits.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SceneEdits {
    pub manager: Text,
    pub assemblies: Vec<Text>,
    pub edits: Vec<SceneEdit>,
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
