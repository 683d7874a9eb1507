//! Build script: the shipped JSON tables become static Rust tables, so that a process pays
//! nothing to set them up (no JSON parse, no hash maps at start-up) and keeps only what it
//! touches. The JSON files stay the one source of truth; the reading of the formats, the
//! perfect hash and the name index are the library's own modules, included here:
//!
//! - `data/schema/maya-nodes.json` -> `$OUT_DIR/schema_tables.rs` (every node type with its
//!   own attributes as written, and the resolution index: type and attribute names by perfect
//!   hash, per name the (type, attribute) candidates, per type its inheritance chain);
//! - `data/binary/node-type-ids.json` -> `$OUT_DIR/type_id_tables.rs` (the id -> entry and
//!   name -> id tables, made by the same merge as user files).

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

#[allow(dead_code)]
#[path = "src/schema/phf.rs"]
mod phf;

#[allow(dead_code)]
#[path = "src/schema/index.rs"]
mod index;

#[allow(dead_code)]
#[path = "src/schema/json.rs"]
mod json;

#[allow(dead_code)]
#[path = "src/binary/type_ids/merge.rs"]
mod type_id_merge;

use index::{Index, TypeNames};
use json::{RawDefault, TypeJson};
use phf::Phf;

const SCHEMA: &str = "data/schema/maya-nodes.json";
const TYPE_IDS: &str = "data/binary/node-type-ids.json";

fn main() {
    for f in [
        SCHEMA,
        TYPE_IDS,
        "src/schema/phf.rs",
        "src/schema/index.rs",
        "src/schema/json.rs",
        "src/binary/type_ids/merge.rs",
    ] {
        println!("cargo:rerun-if-changed={f}");
    }
    let out = PathBuf::from(std::env::var_os("OUT_DIR").expect("OUT_DIR is set by cargo"));
    write(&out.join("schema_tables.rs"), &schema_tables());
    write(&out.join("type_id_tables.rs"), &type_id_tables());
}

fn write(path: &Path, text: &str) {
    if std::fs::read_to_string(path).ok().as_deref() != Some(text) {
        std::fs::write(path, text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    }
}

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// `[a, b, ...]` of the items' Rust forms.
fn list<T>(items: impl IntoIterator<Item = T>, f: impl Fn(T) -> String) -> String {
    let mut s = String::from("[");
    for (i, it) in items.into_iter().enumerate() {
        if i > 0 {
            s.push_str(if i % 16 == 0 { ",\n" } else { ", " });
        }
        s.push_str(&f(it));
    }
    s.push(']');
    s
}

/// Strings interned into one table: each distinct string once, referred to by its index
/// (`u32`, [`NO`] for none), so that the generated tables hold integers, not pointers.
#[derive(Default)]
struct Pool {
    ids: HashMap<String, u32>,
    items: Vec<String>,
}

/// The index of no string (an absent optional one).
const NO: u32 = u32::MAX;

impl Pool {
    fn id(&mut self, s: &str) -> u32 {
        if let Some(&i) = self.ids.get(s) {
            return i;
        }
        let i = u32::try_from(self.items.len()).expect("under 4 G strings");
        assert!(i != NO);
        self.ids.insert(s.to_string(), i);
        self.items.push(s.to_string());
        i
    }

    fn opt(&mut self, s: Option<&str>) -> u32 {
        s.map_or(NO, |s| self.id(s))
    }
}

/// A `StrTable` literal of `items` (one text, the end offsets).
fn str_table_lit<S: AsRef<str>>(items: &[S]) -> String {
    let t = phf::StrTable::new(items);
    format!(
        "StrTable {{ text: Cow::Borrowed({:?}), ends: Cow::Borrowed(&{}) }}",
        t.text.as_ref(),
        list(t.ends.iter(), |e| e.to_string())
    )
}

fn phf_lit(p: &Phf) -> String {
    format!(
        "Phf {{ seed: {:#x}, disps: Cow::Borrowed(&{}), slots: Cow::Borrowed(&{}) }}",
        p.seed,
        list(p.disps.iter(), |(a, b)| format!("({a}, {b})")),
        list(p.slots.iter(), |s| s.to_string()),
    )
}

/// A `(start, count)` span of `len` items pushed from `start`.
fn span(start: usize, len: usize) -> String {
    format!("({start}, {len})")
}

fn schema_tables() -> String {
    let text = read(SCHEMA);
    let file: json::FileJson =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{SCHEMA}: {e}"));
    assert_eq!(file.format, 1, "{SCHEMA}: schema format 1");
    let mut types: Vec<(String, Option<String>, TypeJson)> = Vec::new();
    let mut known: HashSet<String> = HashSet::new();
    for (name, value) in file.types {
        let t: TypeJson =
            serde_json::from_value(value).unwrap_or_else(|e| panic!("{SCHEMA}: {name}: {e}"));
        let parent = match &t.parent {
            Some(serde_json::Value::Null) => None,
            Some(serde_json::Value::String(p)) if known.contains(p) => Some(p.clone()),
            other => panic!("{SCHEMA}: {name}: a parent known by then or null, not {other:?}"),
        };
        assert!(
            t.is_abstract.is_some(),
            "{SCHEMA}: {name}: \"abstract\" missing"
        );
        known.insert(name.clone());
        types.push((name, parent, t));
    }
    // Every string of the entries is interned into one table (STRS); the entries hold
    // indices into it and spans of the flat ATTRS / CHILDREN / ENUMS arrays: no pointer in
    // any of them, so nothing for the loader to relocate.
    let mut pool = Pool::default();
    let mut type_rows = Vec::with_capacity(types.len());
    let mut attr_rows: Vec<String> = Vec::new();
    let mut children: Vec<u32> = Vec::new();
    let mut enums: Vec<(u32, u32)> = Vec::new();
    let flag = |b: Option<bool>| format!("{b:?}");
    for (name, parent, t) in &types {
        let first = attr_rows.len();
        for a in t.attributes.iter().flatten() {
            let default = match a.raw_default() {
                Ok(RawDefault::None) => "DefaultRaw::None".to_string(),
                Ok(RawDefault::Bool(b)) => format!("DefaultRaw::Bool({b})"),
                Ok(RawDefault::Number { int, float }) => format!(
                    "DefaultRaw::Number {{ int: {int:?}, float: f64::from_bits({:#x}) }}",
                    float.to_bits()
                ),
                Ok(RawDefault::Str(v)) => format!("DefaultRaw::Str({})", pool.id(v)),
                Err(v) => panic!("{SCHEMA}: {name}.{}: default {v}", a.long),
            };
            let kids_at = children.len();
            for c in a.children.iter().flatten() {
                children.push(pool.id(c));
            }
            let enums_at = enums.len();
            for (i, l) in a.enum_pairs() {
                enums.push((pool.id(i), pool.id(l)));
            }
            attr_rows.push(format!(
                "AttrPacked {{ long: {}, short: {}, type_name: {}, unit: {}, multi: {}, \
                 parent: {}, children: {}, default: {default}, enum_names: {}, \
                 keyable: {}, storable: {}, readable: {}, writable: {}, \
                 used_as_color: {}, used_as_filename: {} }}",
                pool.id(&a.long),
                pool.id(&a.short),
                pool.id(&a.type_name),
                pool.opt(a.unit.as_deref()),
                flag(a.multi),
                pool.opt(a.parent.as_deref()),
                span(kids_at, children.len() - kids_at),
                span(enums_at, enums.len() - enums_at),
                flag(a.keyable),
                flag(a.storable),
                flag(a.readable),
                flag(a.writable),
                flag(a.used_as_color),
                flag(a.used_as_filename),
            ));
        }
        type_rows.push(format!(
            "TypeRaw {{ name: {}, parent: {}, is_abstract: {}, plugin: {}, attributes: {} }}",
            pool.id(name),
            pool.opt(parent.as_deref()),
            t.is_abstract.unwrap_or(false),
            pool.opt(t.plugin.as_deref()),
            span(first, attr_rows.len() - first),
        ));
    }
    let mut s = String::from("// Generated by build.rs from data/schema/maya-nodes.json.\n");
    let _ = writeln!(
        s,
        "pub(super) const TYPE_COUNT: usize = {};\n\
         pub(super) static TYPES: [TypeRaw; TYPE_COUNT] = [\n{}];\n\
         static ATTRS: [AttrPacked; {}] = [\n{}];\n\
         static CHILDREN: [u32; {}] = {};\n\
         static ENUMS: [(u32, u32); {}] = {};\n\
         static STRS: StrTable = {};",
        type_rows.len(),
        type_rows
            .iter()
            .map(|r| format!("{r},\n"))
            .collect::<String>(),
        attr_rows.len(),
        attr_rows
            .iter()
            .map(|r| format!("{r},\n"))
            .collect::<String>(),
        children.len(),
        list(children.iter(), |c| c.to_string()),
        enums.len(),
        list(enums.iter(), |(i, l)| format!("({i}, {l})")),
        str_table_lit(&pool.items),
    );
    let names: Vec<TypeNames<'_>> = types
        .iter()
        .map(|(name, parent, t)| TypeNames {
            name,
            parent: parent.as_deref(),
            attributes: t
                .attributes
                .iter()
                .flatten()
                .map(|a| (a.long.as_str(), a.short.as_str()))
                .collect(),
        })
        .collect();
    let ix = Index::build(&names);
    let names: Vec<&str> = ix.names.iter().collect();
    let type_names: Vec<&str> = ix.type_names.iter().collect();
    let _ = writeln!(
        s,
        "pub(super) static INDEX: Index = Index {{\n type_hash: {},\n type_names: {},\n \
         parents: Cow::Borrowed(&{}),\n chain_words: {},\n chains: Cow::Borrowed(&{}),\n name_hash: {},\n \
         names: {},\n starts: Cow::Borrowed(&{}),\n candidates: Cow::Borrowed(&{}),\n}};",
        phf_lit(&ix.type_hash),
        str_table_lit(&type_names),
        list(ix.parents.iter(), |p| p.to_string()),
        ix.chain_words,
        list(ix.chains.iter(), |w| format!("{w:#x}")),
        phf_lit(&ix.name_hash),
        str_table_lit(&names),
        list(ix.starts.iter(), |p| p.to_string()),
        list(ix.candidates.iter(), |(t, a)| format!("({t}, {a})")),
    );
    s
}

fn type_id_tables() -> String {
    let mut by_id = HashMap::new();
    let mut by_name = HashMap::new();
    type_id_merge::merge_text(&mut by_id, &mut by_name, &read(TYPE_IDS))
        .unwrap_or_else(|e| panic!("{TYPE_IDS}: {e}"));
    let mut entries: Vec<_> = by_id.into_iter().collect();
    entries.sort_by_key(|(id, _)| *id);
    let mut names: Vec<_> = by_name.into_iter().collect();
    names.sort();
    let id_keys: Vec<[u8; 4]> = entries.iter().map(|(id, _)| *id).collect();
    let name_keys: Vec<&str> = names.iter().map(|(n, _)| n.as_str()).collect();
    let mut pool = Pool::default();
    let rows: Vec<String> = entries
        .iter()
        .map(|(_, e)| {
            format!(
                "EntryRaw {{ name: {}, plugin: {}, evidence: {} }}",
                pool.id(&e.name),
                pool.opt(e.plugin.as_deref()),
                pool.opt(e.evidence.as_deref())
            )
        })
        .collect();
    let mut s = String::from("// Generated by build.rs from data/binary/node-type-ids.json.\n");
    let _ = writeln!(
        s,
        "const ID_COUNT: usize = {0};\nstatic IDS: [[u8; 4]; ID_COUNT] = {1};\n\
         static ENTRIES: [EntryRaw; ID_COUNT] = {2};\nstatic ID_HASH: Phf = {3};\n\
         static STRS: StrTable = {4};",
        id_keys.len(),
        list(id_keys.iter(), |id| format!("{id:?}")),
        list(rows.iter(), |r| r.clone()),
        phf_lit(&Phf::build(&id_keys)),
        str_table_lit(&pool.items),
    );
    let _ = writeln!(
        s,
        "static NAMES: StrTable = {};\nstatic NAME_IDS: [[u8; 4]; {}] = {};\nstatic NAME_HASH: Phf = {};",
        str_table_lit(&name_keys),
        names.len(),
        list(names.iter(), |(_, id)| format!("{id:?}")),
        phf_lit(&Phf::build(&name_keys)),
    );
    s
}
