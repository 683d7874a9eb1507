//! Decoding every setAttr of a document in file order, with the context each needs: the
//! node type of the createNode it follows (`None` under `select -ne`), the node's own
//! `addAttr` definitions, the `currentUnit` in force, and the type of the previous chunk
//! of the same attribute. What the scene model does lazily, done eagerly (for tests,
//! benchmarks, `to-json`-style dumps).

use super::add_attr::{link_children, parse_add_attr};
use super::decode::{decode_set_attr, DecodeContext, SetAttr, TypeSource};
use super::plug::PlugPath;
use crate::ascii::command::Command;
use crate::ascii::schema::{AttrDef, Schema};
use crate::ascii::{Document, Statement};
use crate::units::{AngularUnit, LinearUnit, TimeUnit, Units};
use crate::Result;

/// The units a `currentUnit` statement sets (unchanged ones stay as they were).
pub fn apply_current_unit(stmt: &Statement<'_>, units: &mut Units) -> Result<()> {
    let p = stmt.parse()?;
    for f in &p.flags {
        let Some(arg) = p.args_of(f).first() else {
            continue;
        };
        let v = String::from_utf8_lossy(&arg.bytes()).into_owned();
        let bad = |what: &str| {
            crate::Error::format_at(
                stmt.location_of(arg.span.start),
                format!("a {what} unit"),
                v.clone(),
            )
        };
        if f.is("l") {
            units.linear = LinearUnit::parse(&v).ok_or_else(|| bad("linear"))?;
        } else if f.is("a") {
            units.angular = AngularUnit::parse(&v).ok_or_else(|| bad("angular"))?;
        } else if f.is("t") {
            units.time = TimeUnit::parse(&v).ok_or_else(|| bad("time"))?;
        }
    }
    Ok(())
}

/// Walks a document's setAttr statements.
pub struct Walker<'d> {
    doc: &'d Document,
    schema: &'d Schema,
    units: Units,
    node_type: Option<String>,
    dynamic: Vec<AttrDef>,
    previous: Option<(PlugPath, String)>,
}

impl<'d> Walker<'d> {
    pub fn new(doc: &'d Document, schema: &'d Schema) -> Self {
        Walker {
            doc,
            schema,
            units: Units::default(),
            node_type: None,
            dynamic: Vec::new(),
            previous: None,
        }
    }

    /// Calls `f` with every setAttr statement and its decoding, in file order. Problems in
    /// statements that only set up context (createNode, addAttr, currentUnit) are given to
    /// `f` as errors of that statement.
    pub fn for_each(mut self, mut f: impl FnMut(Statement<'d>, Result<SetAttr>)) {
        let doc = self.doc;
        for stmt in doc.statements() {
            match stmt.command() {
                Command::CreateNode => {
                    self.dynamic.clear();
                    self.previous = None;
                    self.node_type = stmt.parse().ok().and_then(|p| {
                        p.args
                            .first()
                            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
                    });
                }
                Command::Select => {
                    self.dynamic.clear();
                    self.previous = None;
                    self.node_type = None;
                }
                Command::CurrentUnit => {
                    if let Err(e) = apply_current_unit(&stmt, &mut self.units) {
                        f(stmt, Err(e));
                    }
                }
                Command::AddAttr => match parse_add_attr(&stmt) {
                    Ok(a) => {
                        self.dynamic.push(a.def);
                        link_children(&mut self.dynamic);
                    }
                    Err(e) => f(stmt, Err(e)),
                },
                Command::SetAttr => {
                    let r = self.decode(&stmt);
                    f(stmt, r);
                }
                _ => {}
            }
        }
    }

    fn decode(&mut self, stmt: &Statement<'d>) -> Result<SetAttr> {
        // A continuation chunk: same attribute as the previous statement, next indices.
        let base =
            crate::ascii::value::decode::peek_plug(stmt.text()).map(|p| p.without_last_index());
        let inherited = match (&self.previous, &base) {
            (Some((prev, t)), Some(b)) if prev == b => Some(t.clone()),
            _ => None,
        };
        let ctx = DecodeContext::new(self.schema, &self.units)
            .with_node_type(self.node_type.as_deref())
            .with_dynamic(&self.dynamic)
            .with_inherited_type(inherited.as_deref());
        let r = decode_set_attr(stmt, &ctx);
        self.previous = match (&r, base) {
            (Ok(s), Some(b))
                if matches!(s.type_source, TypeSource::Explicit | TypeSource::Inherited) =>
            {
                s.type_name.clone().map(|t| (b, t))
            }
            _ => None,
        };
        r
    }
}
