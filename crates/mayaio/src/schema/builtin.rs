//! The shipped schema as static tables (made by `build.rs` from
//! `data/schema/maya-nodes.json`): each node type's own attributes as the file writes them,
//! and the resolution index. A type's `NodeType` (with its `AttrDef`s) is made on the first
//! lookup that lands on it, once per process; nothing is parsed or hashed at start-up.

use std::borrow::Cow;
use std::sync::OnceLock;

use super::index::Index;
use super::json::RawDefault;
use super::phf::{Phf, StrTable};
use super::{AttrDef, NodeType};

/// The index in `STRS` of no string (an absent optional one).
const NO: u32 = u32::MAX;

/// One node type as the file writes it. The generated tables hold no pointers (strings are
/// indices into `STRS`, lists are `(start, count)` spans of the flat arrays): nothing in them
/// is relocated when the executable is loaded.
pub(super) struct TypeRaw {
    name: u32,
    parent: u32,
    is_abstract: bool,
    plugin: u32,
    /// Span of `ATTRS`.
    attributes: (u32, u32),
}

/// One attribute entry of the generated tables (see [`AttrRaw`] for the fields).
struct AttrPacked {
    long: u32,
    short: u32,
    type_name: u32,
    unit: u32,
    multi: Option<bool>,
    parent: u32,
    /// Span of `CHILDREN` (string indices).
    children: (u32, u32),
    default: DefaultRaw,
    /// Span of `ENUMS` (index text, label).
    enum_names: (u32, u32),
    keyable: Option<bool>,
    storable: Option<bool>,
    readable: Option<bool>,
    writable: Option<bool>,
    used_as_color: Option<bool>,
    used_as_filename: Option<bool>,
}

/// A default as the file writes it, its string as an index into `STRS`.
// The shipped file has no string default today (`Str` unused); a data entry may add one.
#[allow(dead_code)]
enum DefaultRaw {
    None,
    Bool(bool),
    Number { int: Option<i64>, float: f64 },
    Str(u32),
}

/// One attribute entry as the file writes it (see the schema README for the keys).
pub(super) struct AttrRaw<'a> {
    pub long: &'a str,
    pub short: &'a str,
    pub type_name: &'a str,
    pub unit: Option<&'a str>,
    pub multi: Option<bool>,
    pub parent: Option<&'a str>,
    pub children: &'a [&'a str],
    pub default: RawDefault<'a>,
    /// (index text, label), in the map's (sorted text) order.
    pub enum_names: &'a [(&'a str, &'a str)],
    pub keyable: Option<bool>,
    pub storable: Option<bool>,
    pub readable: Option<bool>,
    pub writable: Option<bool>,
    pub used_as_color: Option<bool>,
    pub used_as_filename: Option<bool>,
}

include!(concat!(env!("OUT_DIR"), "/schema_tables.rs"));

/// String `i` of the shipped tables ("" for an index out of range: the build script writes
/// only valid ones, the tests check every entry).
fn text(i: u32) -> &'static str {
    STRS.get(i as usize).unwrap_or("")
}

/// An optional string of the shipped tables.
fn opt_text(i: u32) -> Option<&'static str> {
    (i != NO).then(|| text(i))
}

/// The items of a `(start, count)` span of a shipped array.
fn items<T>(table: &'static [T], (start, count): (u32, u32)) -> &'static [T] {
    let start = start as usize;
    table
        .get(start..start.saturating_add(count as usize))
        .unwrap_or(&[])
}

impl TypeRaw {
    fn attributes(&self) -> &'static [AttrPacked] {
        items(&ATTRS, self.attributes)
    }
}

static CELLS: [OnceLock<NodeType>; TYPE_COUNT] = [const { OnceLock::new() }; TYPE_COUNT];

/// One attribute at a time, for lookups ([`attribute`]): a type's table of cells is made on
/// the first lookup that lands on it, each `AttrDef` on the first lookup of it.
type AttrCells = Box<[OnceLock<Box<AttrDef>>]>;
static ATTR_CELLS: [OnceLock<AttrCells>; TYPE_COUNT] = [const { OnceLock::new() }; TYPE_COUNT];

/// The shipped index.
pub(super) fn index() -> &'static Index {
    &INDEX
}

/// The shipped type `i`, made on first use.
pub(super) fn node_type(i: u32) -> Option<&'static NodeType> {
    let cell = CELLS.get(i as usize)?;
    let raw = TYPES.get(i as usize)?;
    Some(cell.get_or_init(|| make(raw)))
}

/// Attribute `a` of the shipped type `i`, made on first use: a lookup makes only the
/// definitions it lands on, not the type's whole table (the type's own entry when
/// [`node_type`] made it already).
pub(super) fn attribute(i: u32, a: u32) -> Option<&'static AttrDef> {
    if let Some(t) = CELLS.get(i as usize)?.get() {
        return t.attributes.get(a as usize);
    }
    let raw = TYPES.get(i as usize)?;
    let cells = ATTR_CELLS.get(i as usize)?.get_or_init(|| {
        (0..raw.attributes().len())
            .map(|_| OnceLock::new())
            .collect()
    });
    let entry = raw.attributes().get(a as usize)?;
    Some(
        cells
            .get(a as usize)?
            .get_or_init(|| Box::new(make_attr(entry))),
    )
}

/// Every shipped type, made afresh (the base a user file is merged over).
pub(super) fn all_types() -> Vec<NodeType> {
    TYPES.iter().map(make).collect()
}

fn make(raw: &TypeRaw) -> NodeType {
    NodeType {
        name: text(raw.name).to_string(),
        parent: opt_text(raw.parent).map(str::to_string),
        is_abstract: raw.is_abstract,
        plugin: opt_text(raw.plugin).map(str::to_string),
        attributes: raw.attributes().iter().map(make_attr).collect(),
    }
}

fn make_attr(a: &AttrPacked) -> AttrDef {
    let children: Vec<&str> = items(&CHILDREN, a.children)
        .iter()
        .map(|&c| text(c))
        .collect();
    let enum_names: Vec<(&str, &str)> = items(&ENUMS, a.enum_names)
        .iter()
        .map(|&(i, l)| (text(i), text(l)))
        .collect();
    let raw = AttrRaw {
        long: text(a.long),
        short: text(a.short),
        type_name: text(a.type_name),
        unit: opt_text(a.unit),
        multi: a.multi,
        parent: opt_text(a.parent),
        children: &children,
        default: match a.default {
            DefaultRaw::None => RawDefault::None,
            DefaultRaw::Bool(b) => RawDefault::Bool(b),
            DefaultRaw::Number { int, float } => RawDefault::Number { int, float },
            DefaultRaw::Str(s) => RawDefault::Str(text(s)),
        },
        enum_names: &enum_names,
        keyable: a.keyable,
        storable: a.storable,
        readable: a.readable,
        writable: a.writable,
        used_as_color: a.used_as_color,
        used_as_filename: a.used_as_filename,
    };
    // The shipped file passes the checks (tests/schema_builtin.rs); a bad unit or enum
    // index there would leave the plain definition.
    super::attr_def(&raw).unwrap_or_else(|_| AttrDef::new(raw.long, raw.short, raw.type_name))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every string index and span of the generated tables is in range (`text` and `items`
    /// would otherwise answer "" and nothing).
    #[test]
    fn generated_tables_refer_only_to_what_they_hold() {
        let string = |i: u32| STRS.get(i as usize).is_some();
        let optional = |i: u32| i == NO || string(i);
        let span = |len: usize, (start, count): (u32, u32)| {
            (start as usize)
                .checked_add(count as usize)
                .is_some_and(|end| end <= len)
        };
        let mut attrs = 0;
        for t in &TYPES {
            assert!(string(t.name) && optional(t.parent) && optional(t.plugin));
            assert!(span(ATTRS.len(), t.attributes), "{}", text(t.name));
            attrs += t.attributes().len();
            for a in t.attributes() {
                assert!(string(a.long) && string(a.short) && string(a.type_name));
                assert!(optional(a.unit) && optional(a.parent));
                assert!(span(CHILDREN.len(), a.children) && span(ENUMS.len(), a.enum_names));
                assert!(items(&CHILDREN, a.children).iter().all(|&c| string(c)));
                assert!(items(&ENUMS, a.enum_names)
                    .iter()
                    .all(|&(i, l)| string(i) && string(l)));
                if let DefaultRaw::Str(s) = a.default {
                    assert!(string(s));
                }
            }
        }
        assert_eq!(attrs, ATTRS.len(), "every attribute belongs to one type");
        assert_eq!(INDEX.type_count(), TYPE_COUNT);
        for (i, t) in TYPES.iter().enumerate() {
            assert_eq!(INDEX.type_names.get(i), Some(text(t.name)));
        }
    }
}
