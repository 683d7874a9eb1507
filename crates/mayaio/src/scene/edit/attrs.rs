//! Typed attribute edits: [`Scene::set_value`], the one way a new value gets into a scene
//! (the CLI's `set`, Python's `set_attr` and `node[...] = ...`, and the animation bridge
//! all come here).
//!
//! 1. The attribute's definition is found (the file's `addAttr`, the schema, the `-type`
//!    the file already writes for it, or a type given in [`SetOptions`]), long and short
//!    names alike.
//! 2. The input is typed by it ([`crate::value::input`]): enum labels become
//!    indices, units are converted, counts are checked, `nan`/`inf` refused.
//! 3. The value is rendered only through the .ma writer ([`crate::ascii::value::write`]),
//!    chunked as Maya chunks big arrays (500 numbers a statement: 166 float3 elements, 250
//!    float2), strings on one line.
//! 4. The statements are decoded again and must render to the same bytes; only then does
//!    the document change: the setAttr that sets exactly this plug (and that nothing later
//!    overrides) is replaced, its flags kept, or new ones go at the end of the node's
//!    block (a `select -ne` block for nodes this file does not create).

use super::{invalid, EditReport};
use crate::ascii::command::Command;
use crate::ascii::format::{Stmt, Style, Value as Arg};
use crate::ascii::value::write::{set_attr_stmts, WriteOptions};
use crate::ascii::value::{decode_set_attr_bytes, peek_plug};
use crate::ascii::{edit, Statement, StatementId};
use crate::scene::model::NodeId;
use crate::scene::node::Node;
use crate::scene::plug::plug_matches;
use crate::scene::Scene;
use crate::value::attr::columns;
use crate::value::input::{Target, Typed};
use crate::value::merge::append;
use crate::value::{
    AttrKind, DecodeContext, Index, PlugPath, SetAttr, TypeSource, UnitKind, Value,
};
use crate::Result;

pub use crate::value::input::{InputItem, ValueInput};

/// How [`Scene::set_value`] types its input.
#[derive(Debug, Clone, Default)]
pub struct SetOptions {
    /// The value's type (`double3`, `string`, `doubleArray` ...) for attributes nobody
    /// defines (plug-in attributes); it overrides the definition when given.
    pub type_name: Option<String>,
    /// The numbers are in internal units (centimetres, radians, seconds): they are
    /// converted to the file's `currentUnit`.
    pub internal: bool,
}

/// Where new statements go.
enum Place {
    /// Replace this statement (it sets exactly the plug and nothing later overrides it).
    Replace(StatementId, Box<SetAttr>),
    /// After the end of the node's block.
    After(StatementId),
    /// In a new `select -ne` block at the end of the node section.
    NewBlock,
}

/// A value checked and rendered, ready to go into the document.
struct Planned {
    node: NodeId,
    place: Place,
    texts: Vec<Vec<u8>>,
}

fn style_of(scene: &Scene) -> Style {
    scene.document().style()
}

impl Scene {
    /// Sets attribute `attr` (long or short name, with elements and children: `t`,
    /// `translate`, `vt[3]`, `vt[0:7]`, `uvst[0].uvsp[0:3]`) of `node` to `input`, typed by
    /// the attribute's definition; see the module docs. The document changes only when the
    /// new statements read back to the same value.
    pub fn set_value(
        &mut self,
        node: &str,
        attr: &str,
        input: &ValueInput,
        options: &SetOptions,
    ) -> Result<EditReport> {
        let id = self.node_or_err(node)?;
        self.set_node_value(id, attr, input, options)
    }

    /// [`Scene::set_value`] on a node by id.
    pub fn set_node_value(
        &mut self,
        node: NodeId,
        attr: &str,
        input: &ValueInput,
        options: &SetOptions,
    ) -> Result<EditReport> {
        if !self.model.live(node) {
            return Err(invalid(format!("there is no node {node} in the scene")));
        }
        let planned = self.plan_value(node, attr, input, options)?;
        // A .mb scene: the value typed and written in the .ma form goes to its chunk.
        self.mb_begin();
        let report = self.write_planned(planned);
        match report {
            Ok(r) => self.mb_after_set(node, attr).map(|()| r),
            Err(e) => {
                self.mb_after_set_failed();
                Err(e)
            }
        }
    }

    /// [`Scene::set_value`] for setAttr-style arguments (file units), with an optional
    /// type: the arguments are typed by the attribute as user input is.
    pub fn set_attr(
        &mut self,
        node: &str,
        attr: &str,
        type_name: Option<&str>,
        values: &[Arg],
    ) -> Result<EditReport> {
        let items = values
            .iter()
            .map(|v| match v {
                Arg::Str(b) => match std::str::from_utf8(b) {
                    Ok(t) if self.layer.encoding() == encoding_rs::UTF_8 || t.is_ascii() => {
                        InputItem::Text(t.to_string())
                    }
                    _ => InputItem::Bytes(b.clone()),
                },
                Arg::Int(i) => InputItem::Int(*i),
                Arg::Float(f) => InputItem::Float(*f),
                Arg::Bool(b) => InputItem::Bool(*b),
                Arg::Word(w) => InputItem::Text(w.clone()),
                Arg::Raw(r) => InputItem::Text(String::from_utf8_lossy(r).into_owned()),
            })
            .collect();
        let options = SetOptions {
            type_name: type_name.map(str::to_string),
            internal: false,
        };
        self.set_value(node, attr, &ValueInput::Items(items), &options)
    }

    fn plan_value(
        &self,
        id: NodeId,
        attr: &str,
        input: &ValueInput,
        options: &SetOptions,
    ) -> Result<Planned> {
        let n = Node { scene: self, id };
        let name = attr.strip_prefix('.').unwrap_or(attr);
        if name.is_empty() || name.contains(|c: char| c.is_whitespace() || c == '"') {
            return Err(invalid(format!("'{attr}' is not an attribute name")));
        }
        let plug = PlugPath::parse(name)
            .map_err(|e| invalid(format!("'{attr}' is not an attribute name ({e})")))?;
        if plug
            .segments
            .iter()
            .any(|s| s.indices.contains(&Index::All))
        {
            return Err(invalid(format!(
                "'{attr}': give the elements ([0:7]), not [*]"
            )));
        }
        let dynamic = n.dynamic_attributes();
        let def = n.definition(name);
        let existing = self.last_setting(&n, name);
        // The type: given, the definition's, what the file writes, what it decodes to.
        let file_type = existing.as_ref().and_then(|(_, s)| match s.type_source {
            TypeSource::Explicit | TypeSource::Inherited => s.type_name.clone(),
            _ => s
                .value
                .as_ref()
                .filter(|v| !matches!(v, Value::Untyped(_) | Value::Opaque(_)))
                .map(|v| v.type_name().to_string()),
        });
        let def_type = def.as_ref().map(|d| d.type_name.clone()).filter(|t| {
            !matches!(AttrKind::of_type(t), AttrKind::Generic | AttrKind::Message)
                || file_type.is_none()
        });
        let type_name = options.type_name.clone().or(def_type).or(file_type);
        let last = plug.segments.last();
        if def.as_ref().is_some_and(|d| d.multi) && last.is_some_and(|s| s.indices.is_empty()) {
            return Err(invalid(format!(
                "{name} is a multi attribute: name an element or a range ({name}[0], \
                 {name}[0:7])"
            )));
        }
        let place = self.place_for(&n, name, existing);
        let at = match &place {
            Place::Replace(s, _) | Place::After(s) => Some(*s),
            Place::NewBlock => edit::node_section_end(self.document()),
        };
        let units = match at {
            Some(s) => self.units_at(s),
            None => self.units(),
        };
        let schema = self.schema();
        let ctx = DecodeContext::new(schema, &units)
            .with_node_type(n.type_name())
            .with_dynamic(&dynamic)
            .with_encoding(self.layer.encoding());
        let unit = def.as_ref().map_or(UnitKind::None, |d| d.unit);
        let target = Target {
            type_name: type_name.clone(),
            def: def.as_ref(),
            columns: def
                .as_ref()
                .filter(|d| d.kind == AttrKind::Compound)
                .and_then(|d| columns(d, &ctx)),
            elements: plug.has_range().then(|| plug.element_count()).flatten(),
            unit,
            to_file: if options.internal && unit != UnitKind::None {
                1.0 / unit.factor(&units)
            } else {
                1.0
            },
            encoding: self.layer.encoding(),
            typed_elements: match &place {
                Place::Replace(_, s) => s.type_source == TypeSource::Explicit,
                _ => type_name
                    .as_deref()
                    .is_some_and(|t| AttrKind::of_type(t) == AttrKind::NumericCompound),
            },
        };
        // The plug as the file writes it: a replaced statement keeps its own; a new one
        // gets the short name, as Maya writes every plug (`.t`, not `.translate`).
        let plug_text = match &place {
            Place::Replace(_, s) => format!(".{}", s.plug.attribute_path()),
            _ => {
                let shortest = n.spellings(name).into_iter().min_by_key(String::len);
                format!(".{}", shortest.as_deref().unwrap_or(name))
            }
        };
        let value = match input {
            ValueInput::Value(v) => {
                let v = if options.internal {
                    v.to_file_units(&units)
                } else {
                    v.clone()
                };
                target.check(v)?
            }
            ValueInput::Items(items) => match target.items(items)? {
                Typed::Value(v) => v,
                Typed::LayerText => {
                    self.value_from_text(&plug_text, type_name.as_deref(), items, &ctx)?
                }
            },
        };
        let value = with_plug_ranges(value, &plug);
        let mut opts = match &place {
            Place::Replace(_, s) => WriteOptions::from_set_attr(s),
            _ => WriteOptions::default(),
        };
        if let (Some(size), Value::Elements(e)) = (opts.size, &value) {
            let top = e.ranges.iter().map(|r| r.1 + 1).max().unwrap_or(0);
            opts.size = Some(size.max(top));
        }
        if matches!(value, Value::Elements(_)) {
            opts.force_type = target.typed_elements;
        }
        let write_plug = PlugPath::parse(&plug_text)
            .map_err(|e| invalid(format!("'{attr}' is not an attribute name ({e})")))?;
        let style = style_of(self);
        let stmts = set_attr_stmts(&write_plug, &value, &opts, &style);
        let texts: Vec<Vec<u8>> = stmts.iter().map(|s| s.to_bytes(&style)).collect();
        read_back(&texts, &ctx, &opts, &style)?;
        Ok(Planned {
            node: id,
            place,
            texts,
        })
    }

    /// A value of a data type from the user's words, read with the .ma value syntax
    /// (records like polyFaces' `f 4 0 1 2 3`, `"xform"` matrices ...).
    fn value_from_text(
        &self,
        plug: &str,
        type_name: Option<&str>,
        items: &[InputItem],
        ctx: &DecodeContext<'_>,
    ) -> Result<Value> {
        let mut stmt = Stmt::new("setAttr").arg(plug);
        if let Some(t) = type_name {
            stmt = stmt.flag("type", [t]);
        }
        for item in items {
            stmt = stmt.arg(match item {
                InputItem::Text(t) if is_token(t) => Arg::Raw(t.as_bytes().to_vec()),
                InputItem::Text(t) => Arg::Str(self.encode(t)),
                InputItem::Bytes(b) => Arg::Str(b.clone()),
                InputItem::Int(i) => Arg::Int(*i),
                InputItem::Float(f) => Arg::Float(*f),
                InputItem::Bool(b) => Arg::Bool(*b),
            });
        }
        let text = stmt.to_bytes(&style_of(self));
        let decoded = decode_set_attr_bytes(&text, ctx).map_err(|e| {
            invalid(format!(
                "the value is not a {} ({e})",
                type_name.unwrap_or("value of this attribute")
            ))
        })?;
        decoded
            .value
            .ok_or_else(|| invalid("no value given".to_string()))
    }

    /// The last statement of this file that sets `attr` of the node (by either name) or
    /// part of it, decoded, when it sets exactly `attr` and has a value.
    fn last_setting(&self, n: &Node<'_>, attr: &str) -> Option<(StatementId, SetAttr)> {
        let (sid, exact) = self.last_overlap(n, attr)?;
        if !exact {
            return None;
        }
        let a = n.attr(attr)?;
        let dynamic = n.dynamic_attributes();
        let units = self.units_at(sid);
        let ctx = DecodeContext::new(self.schema(), &units)
            .with_node_type(n.type_name())
            .with_dynamic(&dynamic);
        let s = self.document().get(sid)?;
        let inherited = a
            .flags()
            .type_name
            .filter(|_| peek_plug(s.text()).is_some_and(|p| p.has_range()));
        let ctx = ctx.with_inherited_type(inherited.as_deref());
        crate::ascii::value::decode_set_attr(&s, &ctx)
            .ok()
            .map(|d| (sid, d))
    }

    /// The last of this file's setAttrs with a value that sets `attr` (any spelling) or an
    /// overlapping part of it, and whether it sets exactly `attr`.
    fn last_overlap(&self, n: &Node<'_>, attr: &str) -> Option<(StatementId, bool)> {
        let spellings = n.spellings(attr);
        let doc = self.document();
        let mut last = None;
        for s in n
            .statements()
            .into_iter()
            .filter(|s| s.command() == Command::SetAttr && std::ptr::eq(s.document(), doc))
        {
            let Some(p) = crate::scene::node::plug_of(&s) else {
                continue;
            };
            if !has_value(&s) {
                continue;
            }
            let exact = spellings
                .iter()
                .any(|w| plug_matches(&p, w.as_bytes(), true));
            let overlap = exact
                || spellings.iter().any(|w| {
                    plug_matches(&p, w.as_bytes(), false) || plug_matches(w.as_bytes(), &p, false)
                });
            if overlap {
                last = Some((s.id(), exact));
            }
        }
        last
    }

    fn place_for(
        &self,
        n: &Node<'_>,
        attr: &str,
        existing: Option<(StatementId, SetAttr)>,
    ) -> Place {
        if let Some((sid, s)) = existing {
            return Place::Replace(sid, Box::new(s));
        }
        let _ = attr;
        match self.block_end(n.id) {
            Some(anchor) => Place::After(anchor),
            None => Place::NewBlock,
        }
    }

    fn write_planned(&mut self, p: Planned) -> Result<EditReport> {
        let mut report = EditReport::default();
        let mut texts = p.texts.into_iter();
        let Some(first) = texts.next() else {
            return Err(invalid("nothing to write"));
        };
        let mut inserted = Vec::new();
        let mut anchor = match p.place {
            Place::Replace(sid, _) => {
                self.doc_mut().replace(sid, first)?;
                report.changed.push(sid);
                sid
            }
            Place::After(a) => {
                let id = self.doc_mut().insert_after(a, first)?;
                inserted.push(id);
                id
            }
            Place::NewBlock => {
                let name = self.encoded_short_name(p.node);
                let select = Stmt::new("select").switch("ne").arg(Arg::Str(name));
                let select_text = self.stmt_text(&select);
                let at = edit::node_section_end(self.document());
                let sel = edit::insert_after_or_start(self.doc_mut(), at, select_text)?;
                inserted.push(sel);
                let id = self.doc_mut().insert_after(sel, first)?;
                inserted.push(id);
                id
            }
        };
        for t in texts {
            anchor = self.doc_mut().insert_after(anchor, t)?;
            inserted.push(anchor);
        }
        for &id in &inserted {
            self.model.add_member(p.node, id);
        }
        report.inserted.extend(inserted);
        Ok(self.edited(report))
    }
}

/// True when a setAttr statement sets a value (not only flags or a size).
fn has_value(s: &Statement<'_>) -> bool {
    s.parse().is_ok_and(|p| p.args.len() > 1)
}

/// A word the .ma syntax reads as itself: a number or a bare record word (`f`, `mu`).
fn is_token(t: &str) -> bool {
    !t.is_empty()
        && (t.parse::<f64>().is_ok_and(f64::is_finite)
            || t.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_'))
}

/// Element values carry the ranges of the plug they are written to.
fn with_plug_ranges(v: Value, plug: &PlugPath) -> Value {
    match v {
        Value::Elements(mut e) if e.ranges.is_empty() => {
            if let Some((a, b)) = plug.last_index().and_then(|i| i.bounds()) {
                e.ranges = vec![(a, b)];
            }
            Value::Elements(e)
        }
        v => v,
    }
}

/// Decodes the new statements and renders the result again: the bytes must be the same,
/// or the value does not read back and nothing is written.
fn read_back(
    texts: &[Vec<u8>],
    ctx: &DecodeContext<'_>,
    opts: &WriteOptions,
    style: &Style,
) -> Result<()> {
    let fail = |why: String| {
        invalid(format!(
            "the new value does not read back ({why}); nothing written: check the values, \
             or give the type"
        ))
    };
    let mut merged: Option<SetAttr> = None;
    let mut inherited: Option<String> = None;
    for t in texts {
        let c = ctx.with_inherited_type(inherited.as_deref());
        let d = decode_set_attr_bytes(t, &c).map_err(|e| fail(e.to_string()))?;
        if inherited.is_none() && d.type_source == TypeSource::Explicit {
            inherited = d.type_name.clone();
        }
        match &mut merged {
            None => merged = Some(d),
            Some(m) => {
                let next = d
                    .value
                    .map(|v| crate::value::merge::single_as_elements(&d.plug, v));
                append(&mut m.value, next).map_err(fail)?;
            }
        }
    }
    let Some(m) = merged else {
        return Err(fail("no statement".into()));
    };
    let Some(value) = &m.value else {
        return Err(fail("no value".into()));
    };
    if matches!(value, Value::Opaque(_)) && !texts.iter().any(|t| has_type_flag(t)) {
        return Err(fail("the values are not numbers".into()));
    }
    let plug = texts
        .first()
        .and_then(|t| peek_plug(t))
        .ok_or_else(|| fail("no plug".into()))?;
    let plug = match (plug.last_index(), value) {
        (Some(Index::Range(a, _)), Value::Elements(e)) => {
            let n = e.count as u64;
            plug.with_last_index(Index::Range(a, a + n.saturating_sub(1)))
        }
        _ => plug,
    };
    let again: Vec<Vec<u8>> = set_attr_stmts(&plug, value, opts, style)
        .iter()
        .map(|s| s.to_bytes(style))
        .collect();
    if again != texts {
        return Err(fail(format!(
            "it reads back as {}",
            String::from_utf8_lossy(again.first().map_or(&[][..], |t| t.as_slice()))
        )));
    }
    Ok(())
}

fn has_type_flag(t: &[u8]) -> bool {
    memchr::memmem::find(t, b" -type ").is_some() || memchr::memmem::find(t, b" -typ ").is_some()
}
