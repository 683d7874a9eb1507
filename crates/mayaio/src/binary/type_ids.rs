//! Node type ids -> node type names: the 4-byte group type of a node in a Maya binary file.
//!
//! Shipped as data (`data/binary/node-type-ids.json`, see its README), made into static
//! tables at build time (`build.rs`: the same merge as user files, looked up by perfect hash,
//! nothing parsed at start-up), and extensible by user files in the same format, merged over
//! it in order. An id nobody names stays unknown: the reader keeps it and its bytes and
//! reports it, never guesses.

use std::borrow::Cow;
use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::OnceLock;

use crate::error::{Error, Result};
use crate::iff::Tag;
use crate::schema::phf::{Phf, StrTable};

pub mod evidence;
mod merge;

pub use merge::{parse_id, TypeEntry};

/// One shipped entry as the file writes it, its strings as indices into `STRS` ([`NO`] for
/// none): the generated tables hold no pointers, so nothing in them is relocated when the
/// executable is loaded.
struct EntryRaw {
    name: u32,
    plugin: u32,
    evidence: u32,
}

/// The index in `STRS` of no string.
const NO: u32 = u32::MAX;

include!(concat!(env!("OUT_DIR"), "/type_id_tables.rs"));

/// The shipped entries, each made on first use.
static CELLS: [OnceLock<TypeEntry>; ID_COUNT] = [const { OnceLock::new() }; ID_COUNT];

/// The id -> name table.
#[derive(Debug, Clone)]
pub struct TypeIds {
    /// `None`: the shipped tables; `Some`: a table of its own (empty, or with user files
    /// merged in).
    owned: Option<Owned>,
}

/// An empty table.
impl Default for TypeIds {
    fn default() -> TypeIds {
        TypeIds {
            owned: Some(Owned::default()),
        }
    }
}

#[derive(Debug, Clone, Default)]
struct Owned {
    by_id: HashMap<[u8; 4], TypeEntry>,
    by_name: HashMap<String, [u8; 4]>,
}

/// The shipped entry index of an id.
fn shipped(id: [u8; 4]) -> Option<usize> {
    let i = ID_HASH.get(&id)? as usize;
    (IDS.get(i) == Some(&id)).then_some(i)
}

impl EntryRaw {
    /// The type name ("" for an index out of range: the build script writes only valid
    /// ones, the tests check every entry).
    fn name(&self) -> &'static str {
        STRS.get(self.name as usize).unwrap_or("")
    }

    fn plugin(&self) -> Option<&'static str> {
        (self.plugin != NO).then(|| STRS.get(self.plugin as usize).unwrap_or(""))
    }

    fn evidence(&self) -> Option<&'static str> {
        (self.evidence != NO).then(|| STRS.get(self.evidence as usize).unwrap_or(""))
    }
}

fn make(raw: &EntryRaw) -> TypeEntry {
    TypeEntry {
        name: raw.name().to_string(),
        plugin: raw.plugin().map(str::to_string),
        evidence: raw.evidence().map(str::to_string),
    }
}

impl TypeIds {
    /// The shipped table: static, nothing parsed.
    pub fn builtin() -> &'static TypeIds {
        static BUILT: TypeIds = TypeIds { owned: None };
        &BUILT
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
        let owned = self.owned.get_or_insert_with(|| Owned {
            by_id: IDS.iter().copied().zip(ENTRIES.iter().map(make)).collect(),
            by_name: NAMES.iter().map(|n| n.to_string()).zip(NAME_IDS).collect(),
        });
        merge::merge_text(&mut owned.by_id, &mut owned.by_name, text).map_err(|what| {
            Error::format(0, "a node type id table (format 1)", what).with_source(source)
        })
    }

    /// The entry of an id.
    pub fn get(&self, id: Tag) -> Option<&TypeEntry> {
        match &self.owned {
            Some(o) => o.by_id.get(&id.0),
            None => {
                let i = shipped(id.0)?;
                let raw = ENTRIES.get(i)?;
                Some(CELLS.get(i)?.get_or_init(|| make(raw)))
            }
        }
    }

    /// The type name of an id.
    pub fn name(&self, id: Tag) -> Option<&str> {
        match &self.owned {
            Some(o) => o.by_id.get(&id.0).map(|e| e.name.as_str()),
            None => ENTRIES.get(shipped(id.0)?).map(EntryRaw::name),
        }
    }

    /// The id of a type name.
    pub fn id(&self, name: &str) -> Option<Tag> {
        match &self.owned {
            Some(o) => o.by_name.get(name).copied().map(Tag),
            None => {
                let i = NAME_HASH.get(name.as_bytes())? as usize;
                (NAMES.get(i) == Some(name)).then(|| NAME_IDS.get(i).copied().map(Tag))?
            }
        }
    }

    pub fn len(&self) -> usize {
        match &self.owned {
            Some(o) => o.by_id.len(),
            None => IDS.len(),
        }
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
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

    const BUILTIN: &str = include_str!("../../data/binary/node-type-ids.json");

    #[test]
    fn static_tables_answer_as_the_json_merged_at_run_time() {
        let mut t = TypeIds::default();
        assert!(t.is_empty());
        t.merge("shipped", BUILTIN).unwrap();
        let b = TypeIds::builtin();
        let o = t.owned.as_ref().unwrap();
        assert_eq!(b.len(), t.len());
        for (id, e) in &o.by_id {
            assert_eq!(b.get(Tag(*id)), Some(e), "{id:?}");
            assert_eq!(b.name(Tag(*id)), Some(e.name.as_str()));
        }
        assert_eq!(NAMES.len(), o.by_name.len());
        for (name, id) in &o.by_name {
            assert_eq!(b.id(name), Some(Tag(*id)), "{name}");
        }
        // Every string index of the generated tables is in range.
        for e in &ENTRIES {
            assert!(STRS.get(e.name as usize).is_some());
            for i in [e.plugin, e.evidence] {
                assert!(i == NO || STRS.get(i as usize).is_some());
            }
        }
        // Misses: an id and names no entry has.
        assert_eq!(b.get(Tag(*b"zzzz")), None);
        assert_eq!(b.id("noSuchNodeType"), None);
        assert_eq!(b.id(""), None);
        // A clone merged over starts from every shipped entry.
        let mut c = b.clone();
        c.merge("empty.json", r#"{"format": 1, "types": {}}"#)
            .unwrap();
        assert_eq!(c.owned.as_ref().unwrap().by_id, o.by_id);
        assert_eq!(c.owned.as_ref().unwrap().by_name, o.by_name);
    }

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
        // By the attributes rule and from MayaSceneKit's facts (README "evidence").
        assert_eq!(b.name(Tag(*b"NSRF")), Some("nurbsSurface"));
        assert_eq!(b.name(Tag(*b"SPTL")), Some("spotLight"));
        assert_eq!(b.name(Tag(*b"PCUU")), Some("animCurveUU"));
        assert_eq!(b.name(Tag(*b"RTFT")), Some("file"));
        assert_eq!(
            b.get(Tag(*b"NSRF")).unwrap().evidence.as_deref(),
            Some("attributes")
        );
        assert_eq!(b.name(Tag(*b"SDSS")), Some("subdiv"));
        // Ambiguous by attributes (locator or motionTrailShape); a fact names it.
        assert_eq!(b.name(Tag(*b"LOCT")), Some("locator"));
        assert_eq!(
            b.get(Tag(*b"LOCT")).unwrap().evidence.as_deref(),
            Some("maya-node-list+attributes+structure")
        );
        assert_eq!(b.name(Tag([0, 0x11, 0x5d, 6])), Some("aiAOV"));
        // Named by a fact of Maya's own: the type id beside `aiStandardSurface` in the PLUG
        // records of the corpus `.mb` files (`maya-requires`, data/binary/README.md).
        assert_eq!(
            b.name(Tag([0, 0x11, 0x5d, 0x51])),
            Some("aiStandardSurface")
        );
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
