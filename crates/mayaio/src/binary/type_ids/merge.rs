//! The node type id table's format and its merge (one document over a table), the one
//! reading of the format: user files at run time, and the shipped file at build time
//! (`build.rs` includes this file and writes the merged table as static tables).
//! std and serde only.

use std::collections::HashMap;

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

/// Parses an id key: eight hex digits (`58000300`) or four printable characters (`XFRM`).
pub fn parse_id(key: &str) -> Option<[u8; 4]> {
    if key.len() == 8 && key.bytes().all(|b| b.is_ascii_hexdigit()) {
        return u32::from_str_radix(key, 16).ok().map(u32::to_be_bytes);
    }
    let b = key.as_bytes();
    (b.len() == 4 && b.iter().all(|c| (0x20..=0x7e).contains(c))).then(|| [b[0], b[1], b[2], b[3]])
}

/// Merges one document (JSON text) over the table: keys in sorted order, an entry for an id
/// replacing the one before whole (and its name's mapping). The error says what was wrong.
pub fn merge_text(
    by_id: &mut HashMap<[u8; 4], TypeEntry>,
    by_name: &mut HashMap<String, [u8; 4]>,
    text: &str,
) -> Result<(), String> {
    let doc: FileDoc = serde_json::from_str(text).map_err(|e| e.to_string())?;
    if doc.format != 1 {
        return Err(format!("format {}", doc.format));
    }
    let mut keys: Vec<_> = doc.types.into_iter().collect();
    keys.sort_by(|a, b| a.0.cmp(&b.0));
    for (key, entry) in keys {
        let id = parse_id(&key).ok_or_else(|| format!("id key {key:?}"))?;
        if entry.name.is_empty() {
            return Err(format!("an empty name for {key}"));
        }
        if let Some(old) = by_id.get(&id) {
            by_name.remove(&old.name);
        }
        by_name.insert(entry.name.clone(), id);
        by_id.insert(id, entry);
    }
    Ok(())
}
