//! Node type ids -> node type names: the 4-byte group type of a node in a Maya binary file.
//!
//! Shipped as data (`data/binary/node-type-ids.json`, see its README) and extensible by
//! user files in the same format, merged over it in order. An id nobody names stays
//! unknown: the reader keeps it and its bytes and reports it, never guesses.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::OnceLock;

use crate::error::{Error, Result};
use crate::iff::Tag;

const BUILTIN: &str = include_str!("../../data/binary/node-type-ids.json");
const BUILTIN_NAME: &str = "node-type-ids.json (shipped)";

/// What a table entry says about one id.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct TypeEntry {
    /// The node type name (`transform`, `decomposeMatrix`).
    pub name: String,
    /// The plug-in that registers the type, when it is not Maya's own.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub plugin: Option<String>,
    /// How the id was established (`pair`: a .mb and its .ma twin saved by Maya;
    /// `default-name`: Maya's default node names in Maya-written files; `user`: a user file).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evidence: Option<String>,
}

#[derive(serde::Deserialize)]
struct FileDoc {
    format: u32,
    #[serde(default)]
    types: HashMap<String, TypeEntry>,
}

/// The id -> name table.
#[derive(Debug, Clone, Default)]
pub struct TypeIds {
    by_id: HashMap<[u8; 4], TypeEntry>,
    by_name: HashMap<String, [u8; 4]>,
}

/// Parses an id key: eight hex digits (`58000300`) or four printable characters (`XFRM`).
pub fn parse_id(key: &str) -> Option<[u8; 4]> {
    if key.len() == 8 && key.bytes().all(|b| b.is_ascii_hexdigit()) {
        return u32::from_str_radix(key, 16).ok().map(u32::to_be_bytes);
    }
    let b = key.as_bytes();
    (b.len() == 4 && b.iter().all(|c| (0x20..=0x7e).contains(c))).then(|| [b[0], b[1], b[2], b[3]])
}

impl TypeIds {
    /// The shipped table, parsed once.
    pub fn builtin() -> &'static TypeIds {
        static BUILT: OnceLock<TypeIds> = OnceLock::new();
        BUILT.get_or_init(|| {
            let mut t = TypeIds::default();
            // Checked by the unit test below; an empty table is the only safe fallback.
            if t.merge(BUILTIN_NAME, BUILTIN).is_err() {
                t = TypeIds::default();
            }
            t
        })
    }

    /// The shipped table with user files merged over it in order (an entry for an id
    /// replaces the shipped one whole).
    pub fn with_user_files(paths: &[PathBuf]) -> Result<TypeIds> {
        let mut t = TypeIds::builtin().clone();
        for p in paths {
            let text =
                std::fs::read_to_string(p).map_err(|e| Error::io(p.display().to_string(), e))?;
            t.merge(&p.display().to_string(), &text)?;
        }
        Ok(t)
    }

    /// Merges one document (JSON text) over this table.
    pub fn merge(&mut self, source: &str, text: &str) -> Result<()> {
        let bad = |what: String| {
            Error::format(0, "a node type id table (format 1)", what).with_source(source)
        };
        let doc: FileDoc = serde_json::from_str(text).map_err(|e| bad(e.to_string()))?;
        if doc.format != 1 {
            return Err(bad(format!("format {}", doc.format)));
        }
        let mut keys: Vec<_> = doc.types.into_iter().collect();
        keys.sort_by(|a, b| a.0.cmp(&b.0));
        for (key, entry) in keys {
            let id = parse_id(&key).ok_or_else(|| bad(format!("id key {key:?}")))?;
            if entry.name.is_empty() {
                return Err(bad(format!("an empty name for {key}")));
            }
            if let Some(old) = self.by_id.get(&id) {
                self.by_name.remove(&old.name);
            }
            self.by_name.insert(entry.name.clone(), id);
            self.by_id.insert(id, entry);
        }
        Ok(())
    }

    /// The entry of an id.
    pub fn get(&self, id: Tag) -> Option<&TypeEntry> {
        self.by_id.get(&id.0)
    }

    /// The type name of an id.
    pub fn name(&self, id: Tag) -> Option<&str> {
        self.get(id).map(|e| e.name.as_str())
    }

    /// The id of a type name.
    pub fn id(&self, name: &str) -> Option<Tag> {
        self.by_name.get(name).copied().map(Tag)
    }

    pub fn len(&self) -> usize {
        self.by_id.len()
    }

    pub fn is_empty(&self) -> bool {
        self.by_id.is_empty()
    }
}

/// How tools show a type id: its four letters when they are printable, otherwise eight
/// hex digits, followed by the type name when known (`58000300 decomposeMatrix`).
pub fn describe(id: Tag, table: &TypeIds) -> String {
    let shown = if id.is_valid() { id.text() } else { id.hex() };
    match table.name(id) {
        Some(n) => format!("{shown} {n}"),
        None => shown,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_table_parses_and_names_known_ids() {
        let mut t = TypeIds::default();
        t.merge("shipped", BUILTIN).unwrap();
        assert!(t.len() >= 500, "{}", t.len());
        let b = TypeIds::builtin();
        assert_eq!(b.name(Tag(*b"XFRM")), Some("transform"));
        assert_eq!(b.name(Tag(*b"DMSH")), Some("mesh"));
        assert_eq!(b.name(Tag([0x58, 0, 3, 0])), Some("decomposeMatrix"));
        assert_eq!(b.name(Tag([0, 0x11, 0x5c, 0])), Some("aiOptions"));
        assert_eq!(b.id("joint"), Some(Tag(*b"JOIN")));
        assert_eq!(
            describe(Tag([0x58, 0, 3, 0]), b),
            "58000300 decomposeMatrix"
        );
        assert_eq!(describe(Tag([1, 2, 3, 4]), b), "01020304");
    }

    #[test]
    fn user_entries_replace_shipped_ones() {
        let mut t = TypeIds::builtin().clone();
        t.merge(
            "user.json",
            r#"{"format": 1, "types": {"01020304": {"name": "studioNode", "plugin": "studio"},
                "XFRM": {"name": "transform", "evidence": "user"}}}"#,
        )
        .unwrap();
        assert_eq!(t.name(Tag([1, 2, 3, 4])), Some("studioNode"));
        assert_eq!(
            t.get(Tag(*b"XFRM")).unwrap().evidence.as_deref(),
            Some("user")
        );
        let err = t.merge(
            "bad.json",
            r#"{"format": 1, "types": {"xyz": {"name": "a"}}}"#,
        );
        assert!(err.unwrap_err().to_string().contains("bad.json"));
    }
}
