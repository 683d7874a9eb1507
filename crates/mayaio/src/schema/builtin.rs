//! The shipped schema as static tables (made by `build.rs` from
//! `data/schema/maya-nodes.json`): each node type's own attributes as the file writes them,
//! and the resolution index. A type's `NodeType` (with its `AttrDef`s) is made on the first
//! lookup that lands on it, once per process; nothing is parsed or hashed at start-up.

use std::borrow::Cow;
use std::sync::OnceLock;

use super::index::Index;
use super::json::RawDefault;
use super::phf::Phf;
use super::{AttrDef, NodeType};

/// One node type as the file writes it.
pub(super) struct TypeRaw {
    pub name: &'static str,
    pub parent: Option<&'static str>,
    pub is_abstract: bool,
    pub plugin: Option<&'static str>,
    pub attributes: &'static [AttrRaw<'static>],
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
    let cells = ATTR_CELLS
        .get(i as usize)?
        .get_or_init(|| (0..raw.attributes.len()).map(|_| OnceLock::new()).collect());
    let entry = raw.attributes.get(a as usize)?;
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
        name: raw.name.to_string(),
        parent: raw.parent.map(str::to_string),
        is_abstract: raw.is_abstract,
        plugin: raw.plugin.map(str::to_string),
        attributes: raw.attributes.iter().map(make_attr).collect(),
    }
}

fn make_attr(a: &AttrRaw<'_>) -> AttrDef {
    // The shipped file passes the checks (tests/schema_builtin.rs); a bad unit or enum
    // index there would leave the plain definition.
    super::attr_def(a).unwrap_or_else(|_| AttrDef::new(a.long, a.short, a.type_name))
}
