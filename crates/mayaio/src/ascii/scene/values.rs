//! Typed attribute values of a scene's nodes: the value decoder fed with what the scene
//! knows about each setAttr statement — the node's type, its `addAttr` definitions, the
//! `currentUnit` in force where the statement stands, the file's code page — with runs of
//! chunks (`.fc[0:499]`, `.fc[500:999]` ...) decoded as one value.
//!
//! Nothing here is computed at load time: a value is decoded when asked for.

use std::sync::Arc;

use super::node::{plug_matches, plug_of, Attr, Node};
use super::Scene;
use crate::ascii::mesh::{nurbs_curve_from_values, Mesh};
use crate::ascii::schema::{AttrDef, Schema};
use crate::ascii::value::{
    decode_chunks, decode_set_attr, link_children, parse_add_attr, DecodeContext, Index,
    NurbsCurve, PlugPath, SetAttr, Value,
};
use crate::ascii::Statement;
use crate::units::Units;
use crate::Result;

impl Scene {
    /// The attribute definitions values are typed with: the one given in
    /// [`super::LoadOptions::schema`], else the built-in schema.
    pub fn schema(&self) -> &Schema {
        self.options
            .schema
            .as_deref()
            .unwrap_or_else(|| Schema::builtin())
    }

    /// Types later decodes with `schema` (e.g. the built-in one extended by studio files,
    /// [`Schema::with_user_files`]).
    pub fn set_schema(&mut self, schema: Schema) {
        self.options.schema = Some(Arc::new(schema));
    }
}

impl<'s> Node<'s> {
    /// The node's dynamic attribute definitions (`addAttr`), compound children linked to
    /// their parents. Statements that do not decode are left out (`check` reports them).
    pub fn dynamic_attributes(&self) -> Vec<AttrDef> {
        let mut defs: Vec<AttrDef> = self
            .add_attr_statements()
            .iter()
            .filter_map(|s| parse_add_attr(s).ok().map(|a| a.def))
            .collect();
        link_children(&mut defs);
        defs
    }

    /// Every setAttr that applies to this node, decoded, in the order Maya runs them; a
    /// run of chunks of one array is one entry (keyed by its first statement).
    pub fn decoded(&self) -> Vec<(Statement<'s>, Result<SetAttr>)> {
        decode_statements(self, &self.set_attr_statements())
    }

    /// The value the file gives attribute `name` (long or short name), decoded; `None`
    /// when no statement sets it. See [`Attr::value`].
    pub fn value(&self, name: &str) -> Result<Option<Value>> {
        match self.attr(name) {
            Some(a) => a.value(),
            None => Ok(None),
        }
    }

    /// The polygon mesh a mesh node carries in the file (`.vt`, `.pt`, `.ed`, `.fc`, UV
    /// sets, normals); `None` for other node types and for meshes whose geometry comes
    /// only from their inputs (construction history).
    pub fn mesh(&self) -> Result<Option<Mesh>> {
        if self.type_name() != Some("mesh") {
            return Ok(None);
        }
        let decoded = self.ok_values()?;
        let carries = decoded.iter().any(|s| {
            s.plug.segments.len() == 1 && matches!(s.plug.leaf(), "vt" | "vrts" | "fc" | "face")
        });
        if !carries {
            return Ok(None);
        }
        Mesh::from_set_attrs(decoded.iter()).map(Some)
    }

    /// The curve a nurbsCurve node stores (`.cc` or `.cr`), if any.
    pub fn nurbs_curve(&self) -> Result<Option<NurbsCurve>> {
        if self.type_name() != Some("nurbsCurve") {
            return Ok(None);
        }
        let decoded = self.ok_values()?;
        Ok(nurbs_curve_from_values(
            decoded
                .iter()
                .filter_map(|s| s.value.as_ref().map(|v| (&s.plug, v))),
        ))
    }

    /// Every decoded setAttr, the first decoding error returned instead.
    fn ok_values(&self) -> Result<Vec<SetAttr>> {
        self.decoded().into_iter().map(|(_, r)| r).collect()
    }
}

impl<'s> Attr<'s> {
    /// The attribute's setAttr statements decoded, in order, each run of chunks as one
    /// value (element ranges, polyFaces and lists concatenated, `-type` inherited from the
    /// first chunk). Values are in the file's units ([`SetAttr::internal_value`] converts).
    pub fn decode(&self) -> Result<Vec<SetAttr>> {
        decode_statements(&self.node, &self.statements)
            .into_iter()
            .map(|(_, r)| r)
            .collect()
    }

    /// The attribute's value: that of the only group of statements setting it, else that
    /// of the last statement setting exactly this attribute (the last setAttr wins, as in
    /// Maya). `None` when only elements or children are set separately (e.g. `.pt[3]`,
    /// `.pt[7]`): [`Attr::decode`] gives those.
    pub fn value(&self) -> Result<Option<Value>> {
        let mut groups = self.decode()?;
        if groups.len() == 1 {
            return Ok(groups.pop().and_then(|g| g.value));
        }
        let names: Vec<&str> = std::iter::once(self.name.as_str())
            .chain(self.alias.as_deref())
            .collect();
        Ok(groups
            .into_iter()
            .rev()
            .find(|g| {
                let plug = g.plug.attribute_path();
                names
                    .iter()
                    .any(|n| plug_matches(plug.as_bytes(), n.as_bytes(), true))
            })
            .and_then(|g| g.value))
    }
}

/// Decodes `stmts` (setAttrs of `node`, from this scene's document or from the files its
/// references were loaded from) with the context of each.
fn decode_statements<'s>(
    node: &Node<'s>,
    stmts: &[Statement<'s>],
) -> Vec<(Statement<'s>, Result<SetAttr>)> {
    let dynamic = node.dynamic_attributes();
    let node_type = node.type_name();
    let chain = source_chain(node);
    let mut out = Vec::with_capacity(stmts.len());
    let mut i = 0;
    while i < stmts.len() {
        let first = stmts[i];
        let mut end = i + 1;
        while end < stmts.len() && continues(&stmts[end - 1], &stmts[end]) {
            end += 1;
        }
        let scene = chain
            .iter()
            .find(|s| std::ptr::eq(s.document(), first.document()))
            .copied()
            .unwrap_or(node.scene());
        let units: Units = scene.units_at(first.id());
        let ctx = DecodeContext::new(scene.schema(), &units)
            .with_node_type(node_type)
            .with_dynamic(&dynamic)
            .with_encoding(first.document().encoding());
        let decoded = if end - i == 1 {
            decode_set_attr(&first, &ctx)
        } else {
            decode_chunks(stmts[i..end].iter().copied(), &ctx)
        };
        out.push((first, decoded));
        i = end;
    }
    out
}

/// The scenes a node's statements can come from: its own, then those of the referenced
/// files it is defined in.
fn source_chain<'s>(node: &Node<'s>) -> Vec<&'s Scene> {
    let mut chain = vec![node.scene()];
    let mut at = node.source();
    while let Some(n) = at {
        if chain.len() > 64 {
            break;
        }
        chain.push(n.scene());
        at = n.source();
    }
    chain
}

/// True when `next` is the chunk after `prev` of one array: same document, same plug but
/// for its last index, both ranges, `next` starting right after `prev` ends.
fn continues(prev: &Statement<'_>, next: &Statement<'_>) -> bool {
    if !std::ptr::eq(prev.document(), next.document()) {
        return false;
    }
    let (Some(a), Some(b)) = (plug_path(prev), plug_path(next)) else {
        return false;
    };
    match (a.last_index(), b.last_index()) {
        (Some(Index::Range(_, a_end)), Some(Index::Range(b_start, _))) => {
            a_end.checked_add(1) == Some(b_start)
                && a.without_last_index() == b.without_last_index()
        }
        _ => false,
    }
}

/// The plug a setAttr names (node part dropped).
fn plug_path(s: &Statement<'_>) -> Option<PlugPath> {
    let plug = plug_of(s)?;
    PlugPath::parse(&format!(".{}", String::from_utf8_lossy(&plug))).ok()
}
