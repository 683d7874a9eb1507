//! What decoding an attribute value needs besides its bytes, and what it gives: the
//! definitions in force (the schema, the file's own `addAttr` attributes), the node type,
//! the units, the code page; and the decoded record ([`SetAttr`]: plug, flags, typed value,
//! where the type came from). Layer-independent: the .ma layer fills a [`SetAttr`] from a
//! setAttr statement, the .mb layer from an attribute chunk.

use std::borrow::Cow;
use std::collections::HashMap;

use super::plug::PlugPath;
use super::{AttrDef, AttrKind, Column, ColumnKind, NumericKind, Value};
use crate::schema::Schema;
use crate::units::Units;

/// The file's own attribute definitions (`addAttr`) of the node a statement acts on.
pub trait DynamicAttrs {
    /// The definition named `name` (long or short), if the node has one.
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>>;
}

/// No dynamic attributes.
#[derive(Debug, Clone, Copy, Default)]
pub struct NoDynamicAttrs;

impl DynamicAttrs for NoDynamicAttrs {
    fn attribute(&self, _: &str) -> Option<Cow<'_, AttrDef>> {
        None
    }
}

impl DynamicAttrs for [AttrDef] {
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>> {
        self.iter().find(|d| d.is_named(name)).map(Cow::Borrowed)
    }
}

impl DynamicAttrs for Vec<AttrDef> {
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>> {
        self.as_slice().attribute(name)
    }
}

/// A map from long and/or short names.
impl DynamicAttrs for HashMap<String, AttrDef> {
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>> {
        self.get(name)
            .or_else(|| self.values().find(|d| d.is_named(name)))
            .map(Cow::Borrowed)
    }
}

/// A closure returning owned definitions.
impl<F: Fn(&str) -> Option<AttrDef>> DynamicAttrs for F {
    fn attribute(&self, name: &str) -> Option<Cow<'_, AttrDef>> {
        self(name).map(Cow::Owned)
    }
}

/// What decoding needs besides the statement.
#[derive(Clone, Copy)]
pub struct DecodeContext<'a> {
    /// The type of the node the statement acts on (`None`: unknown, e.g. a `select -ne`
    /// of a node from a reference).
    pub node_type: Option<&'a str>,
    pub schema: &'a Schema,
    pub dynamic: &'a dyn DynamicAttrs,
    /// The file's `currentUnit` at this statement.
    pub units: &'a Units,
    /// The `-type` of the previous chunk of the same attribute, for continuation chunks.
    pub inherited_type: Option<&'a str>,
    /// The code page of strings; `None`: the statement's document's (UTF-8 for bytes).
    pub encoding: Option<&'static encoding_rs::Encoding>,
}

impl std::fmt::Debug for DecodeContext<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DecodeContext")
            .field("node_type", &self.node_type)
            .field("units", &self.units)
            .field("inherited_type", &self.inherited_type)
            .finish()
    }
}

static NO_DYNAMIC: NoDynamicAttrs = NoDynamicAttrs;

impl<'a> DecodeContext<'a> {
    /// A context with the given schema and units, no node type, no dynamic attributes.
    pub fn new(schema: &'a Schema, units: &'a Units) -> Self {
        DecodeContext {
            node_type: None,
            schema,
            dynamic: &NO_DYNAMIC,
            units,
            inherited_type: None,
            encoding: None,
        }
    }

    pub fn with_node_type(mut self, node_type: Option<&'a str>) -> Self {
        self.node_type = node_type;
        self
    }

    pub fn with_dynamic(mut self, dynamic: &'a dyn DynamicAttrs) -> Self {
        self.dynamic = dynamic;
        self
    }

    pub fn with_inherited_type(mut self, t: Option<&'a str>) -> Self {
        self.inherited_type = t;
        self
    }

    pub fn with_encoding(mut self, e: &'static encoding_rs::Encoding) -> Self {
        self.encoding = Some(e);
        self
    }

    /// The definition of a plug's attribute: dynamic first, then the schema.
    pub fn resolve(&self, plug: &PlugPath) -> Option<Cow<'a, AttrDef>> {
        let leaf = plug.leaf();
        if let Some(d) = self.dynamic.attribute(leaf) {
            return Some(d);
        }
        let node_type = self.node_type.unwrap_or("node");
        if plug.segments.len() <= 1 {
            return self.schema.attribute(node_type, leaf).map(Cow::Borrowed);
        }
        self.schema
            .attribute(node_type, &plug.names())
            .map(Cow::Borrowed)
    }
}

/// Where a value's type came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum TypeSource {
    /// `-type` in the statement.
    Explicit,
    /// The previous chunk's `-type`.
    Inherited,
    /// The file's `addAttr`.
    Dynamic,
    /// The schema.
    Schema,
    /// Nobody: the value is [`Value::Untyped`] or absent.
    None,
}

/// A decoded setAttr statement.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SetAttr {
    pub plug: PlugPath,
    /// `-s`: the multi's size.
    pub size: Option<u64>,
    /// The value's type: `-type`, inherited, or the attribute definition's.
    pub type_name: Option<String>,
    pub type_source: TypeSource,
    pub value: Option<Value>,
    /// `-k on/off`.
    pub keyable: Option<bool>,
    /// `-l on/off`.
    pub lock: Option<bool>,
    /// `-cb on/off`.
    pub channel_box: Option<bool>,
    /// `-av`.
    pub altered: bool,
    /// `-ch N` (capacity hint: Maya writes the face-vertex count of polyFaces chunks).
    pub capacity_hint: Option<u64>,
    /// `-ca on/off`.
    pub caching: Option<bool>,
    /// `-c`.
    pub clamp: bool,
    /// Flags setAttr does not have, as written (kept, never interpreted).
    pub unknown_flags: Vec<String>,
    /// True when neither the schema nor the file defines the attribute.
    pub unknown_attribute: bool,
    /// Long name of the resolved attribute.
    pub attribute: Option<String>,
    /// True when the attribute is the file's own (`addAttr`).
    pub dynamic: bool,
}

impl SetAttr {
    /// A statement setting nothing yet on `plug`: no flags, no value.
    pub fn empty(plug: PlugPath) -> SetAttr {
        SetAttr {
            plug,
            size: None,
            type_name: None,
            type_source: TypeSource::None,
            value: None,
            keyable: None,
            lock: None,
            channel_box: None,
            altered: false,
            capacity_hint: None,
            caching: None,
            clamp: false,
            unknown_flags: Vec::new(),
            unknown_attribute: false,
            attribute: None,
            dynamic: false,
        }
    }

    /// The value in internal units (cm, radians, seconds).
    pub fn internal_value(&self, units: &Units) -> Option<Value> {
        self.value.as_ref().map(|v| v.to_internal(units))
    }
}

/// The numbers of one element of `def`, leaf by leaf (None when a leaf is not numeric).
pub(crate) fn columns(def: &AttrDef, ctx: &DecodeContext<'_>) -> Option<Vec<Column>> {
    let mut out = Vec::new();
    leaf_columns(def, ctx, &mut out, 0)?;
    Some(out)
}

pub(crate) fn column_kind(kind: AttrKind) -> ColumnKind {
    match kind {
        AttrKind::Bool => ColumnKind::Bool,
        AttrKind::Int => ColumnKind::Int,
        AttrKind::Enum => ColumnKind::Enum,
        _ => ColumnKind::Float,
    }
}

fn leaf_columns(
    def: &AttrDef,
    ctx: &DecodeContext<'_>,
    out: &mut Vec<Column>,
    depth: usize,
) -> Option<()> {
    if depth > 8 || out.len() > 64 {
        return None;
    }
    match def.kind {
        AttrKind::Bool | AttrKind::Int | AttrKind::Enum | AttrKind::Float => out.push(Column {
            name: def.long.clone(),
            kind: column_kind(def.kind),
            unit: def.unit,
        }),
        AttrKind::NumericCompound | AttrKind::Compound => {
            let kids: Vec<Cow<'_, AttrDef>> = def
                .children
                .iter()
                .filter_map(|name| {
                    ctx.dynamic
                        .attribute(name)
                        .map(|d| Cow::Owned(d.into_owned()))
                        .or_else(|| {
                            ctx.schema
                                .attribute(ctx.node_type.unwrap_or("node"), name)
                                .map(Cow::Borrowed)
                        })
                })
                .collect();
            let full = kids.len() == def.children.len() && !kids.is_empty();
            if full {
                for k in kids {
                    if k.multi {
                        return None;
                    }
                    leaf_columns(&k, ctx, out, depth + 1)?;
                }
            } else {
                // No children known: a numeric compound still has its type's width.
                let kind = NumericKind::parse(&def.type_name)?;
                for i in 0..kind.len() {
                    out.push(Column {
                        name: i.to_string(),
                        kind: if kind.is_int() {
                            ColumnKind::Int
                        } else {
                            ColumnKind::Float
                        },
                        unit: def.unit,
                    });
                }
            }
        }
        _ => return None,
    }
    Some(())
}

/// Fills every compound's `children` from its children's `parent` (addAttr names the
/// parent on each child only), in definition order.
pub fn link_children(defs: &mut [AttrDef]) {
    let links: Vec<(String, String)> = defs
        .iter()
        .filter_map(|d| d.parent.clone().map(|p| (p, d.long.clone())))
        .collect();
    for (parent, child) in links {
        if let Some(p) = defs.iter_mut().find(|d| d.is_named(&parent)) {
            if !p.children.contains(&child) {
                p.children.push(child);
            }
        }
    }
    // Children name their parent by long or short name; keep the long one.
    let names: Vec<(String, String)> = defs
        .iter()
        .map(|d| (d.short.clone(), d.long.clone()))
        .collect();
    for d in defs.iter_mut() {
        if let Some(p) = &d.parent {
            if let Some((_, long)) = names.iter().find(|(s, _)| s == p) {
                d.parent = Some(long.clone());
            }
        }
    }
}
