//! Typed attribute values of a scene's nodes: the value decoder fed with what the scene
//! knows about each setAttr statement — the node's type, its `addAttr` definitions, the
//! `currentUnit` in force where the statement stands, the file's code page — with runs of
//! chunks (`.fc[0:499]`, `.fc[500:999]` ...) decoded as one value.
//!
//! Nothing here is computed at load time: a value is decoded when asked for.

use std::sync::Arc;

use super::node::{Attr, Node};
use super::plug::plug_matches;
use super::runs::runs;
use super::Scene;
use crate::ascii::value::{
    decode_chunks, decode_set_attr, link_children, parse_add_attr, DecodeContext, NurbsCurve,
    SetAttr, Value,
};
use crate::ascii::Statement;
use crate::scene::mesh::{nurbs_curve_from_values, Mesh};
use crate::schema::{AttrDef, Schema};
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

    /// Decodes every node's values at once and hands each node's ([`Node::values`]) to
    /// `f`, keeping only what `f` returns (in [`Scene::nodes`] order); the nodes are shared
    /// out over `threads` threads (0: one per core, 1: this thread only). A `.mb` scene's
    /// values come from its chunks (its `.ma` form is not made).
    pub fn decode_all<T, F>(&self, threads: usize, f: F) -> Vec<T>
    where
        T: Send,
        F: Fn(Node<'_>, Values<'_>) -> T + Sync,
    {
        use rayon::prelude::*;
        let nodes: Vec<Node<'_>> = self.nodes().collect();
        let reader = self.value_reader();
        if threads == 1 {
            return nodes.into_iter().map(|n| f(n, reader.values(&n))).collect();
        }
        let run = || nodes.par_iter().map(|n| f(*n, reader.values(n))).collect();
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build();
        match pool {
            Ok(pool) => pool.install(run),
            Err(_) => run(),
        }
    }
}

/// A node's setAttr statements with their decoded values ([`Node::decoded`]).
pub type DecodedValues<'s> = Vec<(Statement<'s>, Result<SetAttr>)>;

/// Where a decoded value stands in its file ([`Node::values`]).
#[derive(Debug, Clone, Copy)]
pub enum ValueAt<'s> {
    /// A setAttr statement of a `.ma` (or of the `.ma` form of a `.mb` that was edited,
    /// or of a referenced node).
    Statement(Statement<'s>),
    /// The attribute chunk of a `.mb` the value starts in (the byte offset of its header).
    Chunk(u64),
}

impl<'s> ValueAt<'s> {
    /// The line of the statement (None for a chunk).
    pub fn line(&self) -> Option<u32> {
        match self {
            ValueAt::Statement(s) => s.line(),
            ValueAt::Chunk(_) => None,
        }
    }

    /// The statement (None for a chunk).
    pub fn statement(&self) -> Option<Statement<'s>> {
        match self {
            ValueAt::Statement(s) => Some(*s),
            ValueAt::Chunk(_) => None,
        }
    }
}

/// A node's decoded values and where each stands ([`Node::values`]).
pub type Values<'s> = Vec<(ValueAt<'s>, Result<SetAttr>)>;

/// Answers value queries of many nodes of one scene: a `.mb` scene's chunks are read
/// once ([`Scene::value_reader`]).
pub struct ValueReader<'s> {
    mb: Option<super::mb::values::MbValues<'s>>,
}

impl<'s> ValueReader<'s> {
    /// `node`'s values: from the `.mb` chunks when they can answer, else from the
    /// statements (see [`Node::values`]).
    pub fn values(&self, node: &Node<'s>) -> Values<'s> {
        if let Some(c) = self.mb.as_ref().and_then(|m| m.node(&node.mb_ref())) {
            return c
                .values
                .into_iter()
                .map(|v| (ValueAt::Chunk(v.offset), v.value))
                .collect();
        }
        node.decoded()
            .into_iter()
            .map(|(s, r)| (ValueAt::Statement(s), r))
            .collect()
    }
}

impl Scene {
    /// A reader of node values ([`ValueReader::values`]) that reads a `.mb` scene's
    /// chunks once for all its queries.
    pub fn value_reader(&self) -> ValueReader<'_> {
        ValueReader {
            mb: super::mb::values::MbValues::of(self),
        }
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
    /// run of chunks of one array is one entry (keyed by its first statement). On a `.mb`
    /// scene this makes its `.ma` form (the statements): [`Node::values`] does not.
    pub fn decoded(&self) -> DecodedValues<'s> {
        decode_statements(self, &self.set_attr_statements())
    }

    /// Every value the file sets on this node, decoded, in the order Maya runs them (as
    /// [`Node::decoded`]), each with where it stands: on an unedited `.mb` scene, straight
    /// from its chunks (no `.ma` form made), else from the statements.
    pub fn values(&self) -> Values<'s> {
        self.scene.value_reader().values(self)
    }

    /// This node's values from the chunks of its `.mb` (`None`: the statements answer).
    pub(crate) fn chunk_values(&self) -> Option<super::mb::values::ChunkValues> {
        super::mb::values::MbValues::of(self.scene)?.node(&self.mb_ref())
    }

    /// The definition of an attribute path (`t`, `uvst[0].uvsp`, `imageName`): the file's
    /// own (`addAttr`) first, then the schema's for the node's type.
    pub fn definition(&self, attr: &str) -> Option<AttrDef> {
        self.definition_with(attr, &self.dynamic_attributes())
    }

    /// [`Node::definition`] with the node's dynamic attributes given.
    fn definition_with(&self, attr: &str, dynamic: &[AttrDef]) -> Option<AttrDef> {
        let attr = attr.strip_prefix('.').unwrap_or(attr);
        let path = crate::value::PlugPath::parse(attr).ok()?;
        if let Some(d) = dynamic.iter().find(|d| d.is_named(path.leaf())) {
            return Some(d.clone());
        }
        let schema = self.scene().schema();
        let node_type = self.type_name().unwrap_or("node");
        schema
            .attribute(node_type, &path.names())
            .or_else(|| schema.attribute(node_type, path.leaf()))
            .cloned()
    }

    /// The value the file gives attribute `name` (long or short name), decoded; `None`
    /// when no statement sets it. See [`Attr::value`].
    pub fn value(&self, name: &str) -> Result<Option<Value>> {
        if let Some(c) = self.chunk_values() {
            return Ok(chunk_attr(self, name, c)?.and_then(|a| a.value()));
        }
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
    /// The `currentUnit` in force at the attribute's last statement (in the file that
    /// holds it: this scene's or a referenced one's).
    pub fn units(&self) -> Units {
        let scene = self.node.scene();
        let Some(last) = self.statements.last() else {
            return scene.units();
        };
        source_chain(&self.node)
            .into_iter()
            .find(|s| std::ptr::eq(s.document(), last.document()))
            .unwrap_or(scene)
            .units_at(last.id())
    }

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
        Ok(pick_value(
            self.decode()?,
            &self.name,
            self.alias.as_deref(),
        ))
    }
}

/// The value of an attribute's decoded groups ([`Attr::value`]): that of the only group,
/// else that of the last group setting exactly the attribute (`name` or `alias`).
fn pick_value(mut groups: Vec<SetAttr>, name: &str, alias: Option<&str>) -> Option<Value> {
    if groups.len() == 1 {
        return groups.pop().and_then(|g| g.value);
    }
    let names: Vec<&str> = std::iter::once(name).chain(alias).collect();
    groups
        .into_iter()
        .rev()
        .find(|g| {
            let plug = g.plug.attribute_path();
            names
                .iter()
                .any(|n| plug_matches(plug.as_bytes(), n.as_bytes(), true))
        })
        .and_then(|g| g.value)
}

/// An attribute of a `.mb` node as its chunks set it ([`Node::attr`] from the chunks):
/// the groups whose plug is the attribute or an element or child of it.
struct ChunkAttr {
    name: String,
    alias: Option<String>,
    groups: Vec<SetAttr>,
}

impl ChunkAttr {
    fn value(&self) -> Option<Value> {
        pick_value(self.groups.clone(), &self.name, self.alias.as_deref())
    }

    /// The flags the groups give ([`Attr::flags`]): the last group that sets each wins.
    fn flags(&self) -> super::node::AttrFlags {
        let mut f = super::node::AttrFlags::default();
        for g in &self.groups {
            if g.keyable.is_some() {
                f.keyable = g.keyable;
            }
            if g.lock.is_some() {
                f.locked = g.lock;
            }
            if g.channel_box.is_some() {
                f.channel_box = g.channel_box;
            }
            f.altered_value |= g.altered;
            if let Some(n) = g.size {
                f.size.get_or_insert(n as i64);
            }
            if g.type_source == crate::value::TypeSource::Explicit {
                if let Some(t) = &g.type_name {
                    f.type_name.get_or_insert_with(|| t.clone());
                }
            }
        }
        f
    }
}

/// The attribute `name` of `node` from its chunk values `c` (None when none sets it);
/// a value of it that does not decode is the error, as [`Attr::decode`] gives.
fn chunk_attr(
    node: &Node<'_>,
    name: &str,
    c: super::mb::values::ChunkValues,
) -> Result<Option<ChunkAttr>> {
    let names = super::node::dynamic_names(&c.dynamic);
    let spellings = node.spellings_with(name, &names);
    let groups: Vec<SetAttr> = c
        .values
        .into_iter()
        .filter(|v| {
            spellings
                .iter()
                .any(|w| plug_matches(v.plug.as_bytes(), w.as_bytes(), false))
        })
        .map(|v| v.value)
        .collect::<Result<_>>()?;
    let mut spellings = spellings.into_iter();
    let name = spellings.next().unwrap_or_default();
    Ok((!groups.is_empty()).then(|| ChunkAttr {
        name,
        alias: spellings.next(),
        groups,
    }))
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
    for run in runs(stmts) {
        let (i, end) = (run.start, run.end);
        let first = stmts[i];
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

/// The units values are read in.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ValueUnits {
    /// The file's `currentUnit` where the value stands.
    #[default]
    File,
    /// Centimetres, radians, seconds.
    Internal,
}

/// What one attribute of a node reads as ([`Node::read`]): what `mayaio get`, Python's
/// `node[...]` and `Node.attr` show.
#[derive(Debug, Clone, Default)]
pub struct Reading {
    /// The value, when one group of statements (or the last one setting exactly the
    /// attribute) gives it; the schema's default when the file does not set it.
    pub value: Option<Value>,
    /// When the file sets only parts (elements or children) separately: every group.
    pub groups: Vec<SetAttr>,
    /// True when `value` is the schema's default (the file does not set the attribute).
    pub default: bool,
    /// True when the file sets the attribute (or part of it).
    pub set: bool,
    /// The attribute's definition (the file's `addAttr`, else the schema's).
    pub definition: Option<AttrDef>,
    /// The flags the file's setAttrs give it (`-l`, `-k`, `-cb` ...).
    pub flags: super::node::AttrFlags,
}

impl Reading {
    /// The value's Maya type (`double3`, `string` ...), when known.
    pub fn type_name(&self) -> Option<String> {
        self.value
            .as_ref()
            .map(|v| v.type_name().to_string())
            .or_else(|| self.groups.first().and_then(|g| g.type_name.clone()))
            .or_else(|| {
                (self.default)
                    .then(|| self.definition.as_ref().map(|d| d.type_name.clone()))
                    .flatten()
            })
    }
}

impl<'s> Node<'s> {
    /// Attribute `attr` (long or short name, elements, children) as the file sets it, in
    /// `units`; when the file does not set it, the schema's default (see [`Reading`]).
    /// Long and short names read the same on every face.
    pub fn read(&self, attr: &str, units: ValueUnits) -> Result<Reading> {
        match self.chunk_values() {
            Some(c) => self.read_chunks(attr, units, c),
            None => self.read_statements(attr, units),
        }
    }

    /// [`Node::read`] answered from the statements (on a `.mb`, from its `.ma` form: the
    /// oracle of the chunk answers).
    #[doc(hidden)]
    pub fn read_statements(&self, attr: &str, units: ValueUnits) -> Result<Reading> {
        let definition = self.definition(attr);
        let Some(a) = self.attr(attr) else {
            return Ok(unset_reading(definition, &self.scene().units(), units));
        };
        let value = a.value()?;
        set_reading(
            value,
            || a.decode(),
            units,
            &a.units(),
            definition,
            a.flags(),
        )
    }

    /// [`Node::read`] answered from the node's `.mb` chunks.
    fn read_chunks(
        &self,
        attr: &str,
        units: ValueUnits,
        c: super::mb::values::ChunkValues,
    ) -> Result<Reading> {
        let definition = self.definition_with(attr, &c.dynamic);
        let file_units = self.scene().units();
        let Some(a) = chunk_attr(self, attr, c)? else {
            return Ok(unset_reading(definition, &file_units, units));
        };
        let groups = || Ok(a.groups.clone());
        set_reading(a.value(), groups, units, &file_units, definition, a.flags())
    }
}

/// The reading of an attribute the file does not set: the schema's default, if any.
fn unset_reading(definition: Option<AttrDef>, file: &Units, units: ValueUnits) -> Reading {
    let value = definition
        .as_ref()
        .and_then(|d| default_value(d, file, units));
    Reading {
        default: value.is_some(),
        value,
        definition,
        ..Reading::default()
    }
}

/// The reading of an attribute the file sets: its `value` in `units`, else (only elements
/// or children set apart) its `groups`, each in `units`.
fn set_reading(
    value: Option<Value>,
    groups: impl FnOnce() -> Result<Vec<SetAttr>>,
    units: ValueUnits,
    file: &Units,
    definition: Option<AttrDef>,
    flags: super::node::AttrFlags,
) -> Result<Reading> {
    let convert = |v: Value| match units {
        ValueUnits::File => v,
        ValueUnits::Internal => v.to_internal(file),
    };
    let value = value.map(convert);
    let mut groups = if value.is_none() {
        groups()?
    } else {
        Vec::new()
    };
    for g in &mut groups {
        g.value = g.value.take().map(convert);
    }
    Ok(Reading {
        value,
        groups,
        default: false,
        set: true,
        definition,
        flags,
    })
}

/// A schema default as a value: defaults are in internal units, shown in the file's
/// `units` unless internal ones are asked for.
fn default_value(def: &AttrDef, file: &Units, units: ValueUnits) -> Option<Value> {
    use crate::schema::DefaultValue;
    use crate::value::{Text, UnitKind};
    let factor = if units == ValueUnits::Internal || def.unit == UnitKind::None {
        1.0
    } else {
        def.unit.factor(file)
    };
    Some(match def.default.as_ref()? {
        DefaultValue::Bool(b) => Value::Bool(*b),
        DefaultValue::Int(i) => Value::Int(*i),
        DefaultValue::Float(f) => Value::Float {
            value: f / factor,
            unit: def.unit,
        },
        DefaultValue::String(s) => Value::String(Text::from_utf8_str(s.as_str())),
    })
}
