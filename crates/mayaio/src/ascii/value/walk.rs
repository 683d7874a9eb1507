//! Decoding every setAttr of a document in file order, with the context each needs: the
//! node type of the createNode it follows (`None` under `select -ne`), the node's own
//! `addAttr` definitions, the `currentUnit` in force, and the type of the previous chunk
//! of the same attribute. What the scene model does lazily, done eagerly (for tests,
//! benchmarks, `to-json`-style dumps).

use super::add_attr::parse_add_attr;
use super::decode::decode_set_attr;
use crate::ascii::command::Command;
use crate::ascii::{Document, Statement};
use crate::schema::{AttrDef, Schema};
use crate::units::{AngularUnit, LinearUnit, TimeUnit, Units};
use crate::value::link_children;
use crate::value::{DecodeContext, SetAttr, TypeSource};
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
    /// The plug token of the previous typed statement without its last index, and its
    /// type (buffers reused from statement to statement).
    previous_base: Vec<u8>,
    previous_type: Option<String>,
}

/// A plug token without its last index (`".vt[0:165]"` -> `".vt`), for comparing chunks.
fn token_base(raw: &[u8]) -> &[u8] {
    let inner = raw.strip_suffix(b"\"").unwrap_or(raw);
    match inner.strip_suffix(b"]") {
        Some(body) => match memchr::memrchr(b'[', body) {
            Some(i) => &body[..i],
            None => inner,
        },
        None => inner,
    }
}

impl<'d> Walker<'d> {
    pub fn new(doc: &'d Document, schema: &'d Schema) -> Self {
        Walker {
            doc,
            schema,
            units: Units::default(),
            node_type: None,
            dynamic: Vec::new(),
            previous_base: Vec::new(),
            previous_type: None,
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
                    self.previous_type = None;
                    self.node_type = stmt.parse().ok().and_then(|p| {
                        p.args
                            .first()
                            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
                    });
                }
                Command::Select => {
                    self.dynamic.clear();
                    self.previous_type = None;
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
        let base = crate::ascii::value::decode::peek_plug_token(stmt.text()).map(token_base);
        let inherited = match (&self.previous_type, base) {
            (Some(t), Some(b)) if b == self.previous_base.as_slice() => Some(t.as_str()),
            _ => None,
        };
        let ctx = DecodeContext::new(self.schema, &self.units)
            .with_node_type(self.node_type.as_deref())
            .with_dynamic(&self.dynamic)
            .with_inherited_type(inherited);
        let r = decode_set_attr(stmt, &ctx);
        match (&r, base) {
            (Ok(s), Some(b))
                if matches!(s.type_source, TypeSource::Explicit | TypeSource::Inherited) =>
            {
                self.previous_base.clear();
                self.previous_base.extend_from_slice(b);
                if self.previous_type.as_deref() != s.type_name.as_deref() {
                    self.previous_type = s.type_name.clone();
                }
            }
            _ => self.previous_type = None,
        }
        r
    }
}
