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

use super::text::Text;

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
