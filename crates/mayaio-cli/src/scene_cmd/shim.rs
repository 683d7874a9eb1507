//! TEMPORARY: the attribute decoding the library's `scene::values` bridge provides, until
//! it lands on main (then inherent methods win and this file goes).

use mayaio::ascii::scene::{Attr, Node};
use mayaio::ascii::schema::Schema;
use mayaio::ascii::value::{decode_chunks, link_children, parse_add_attr, DecodeContext, SetAttr};
use mayaio::ascii::Statement;

pub(crate) trait AttrValues {
    fn decode(&self) -> mayaio::Result<Vec<SetAttr>>;
    fn value(&self) -> mayaio::Result<Option<mayaio::ascii::value::Value>>;
}

fn base_of(s: &Statement<'_>) -> Option<String> {
    mayaio::ascii::value::peek_plug(s.text()).map(|p| p.without_last_index().to_string())
}

fn dynamic(node: &Node<'_>) -> Vec<mayaio::ascii::value::AttrDef> {
    let mut defs: Vec<_> = node
        .add_attr_statements()
        .iter()
        .filter_map(|s| parse_add_attr(s).ok().map(|a| a.def))
        .collect();
    link_children(&mut defs);
    defs
}

/// Statements in chunk runs: consecutive statements of one attribute but for the last index.
pub(crate) fn runs<'s>(stmts: &[Statement<'s>]) -> Vec<Vec<Statement<'s>>> {
    let mut out: Vec<Vec<Statement<'s>>> = Vec::new();
    let mut last: Option<String> = None;
    for s in stmts {
        let base = base_of(s);
        let chunk = base.is_some()
            && base == last
            && mayaio::ascii::value::peek_plug(s.text()).is_some_and(|p| p.has_range());
        match out.last_mut() {
            Some(run) if chunk => run.push(*s),
            _ => out.push(vec![*s]),
        }
        last = base;
    }
    out
}

pub(crate) fn decode_runs(
    node: &Node<'_>,
    stmts: &[Statement<'_>],
) -> Vec<(usize, mayaio::Result<SetAttr>)> {
    let defs = dynamic(node);
    let schema = Schema::builtin();
    runs(stmts)
        .into_iter()
        .map(|run| {
            let units = node.scene().units_at(run[0].id());
            let ctx = DecodeContext::new(schema, &units)
                .with_node_type(node.type_name())
                .with_dynamic(&defs);
            (run.len(), decode_chunks(run, &ctx))
        })
        .collect()
}

impl AttrValues for Attr<'_> {
    fn decode(&self) -> mayaio::Result<Vec<SetAttr>> {
        decode_runs(&self.node, &self.statements)
            .into_iter()
            .map(|(_, r)| r)
            .collect()
    }

    fn value(&self) -> mayaio::Result<Option<mayaio::ascii::value::Value>> {
        let groups = self.decode()?;
        let exact: Vec<&SetAttr> = groups
            .iter()
            .filter(|g| {
                let p = g.plug.attribute_path();
                let p = p.strip_prefix('.').unwrap_or(&p);
                p == self.name
                    || self.alias.as_deref() == Some(p)
                    || g.attribute.as_deref() == Some(self.name.as_str())
                        && g.plug.segments.len() == 1
                        && g.plug.last_index().is_none()
            })
            .collect();
        Ok(match exact.as_slice() {
            [one] => one.value.clone(),
            _ => None,
        })
    }
}

pub(crate) trait NodeValues<'s> {
    fn decoded(&self) -> Vec<(Statement<'s>, mayaio::Result<SetAttr>)>;
}

impl<'s> NodeValues<'s> for Node<'s> {
    fn decoded(&self) -> Vec<(Statement<'s>, mayaio::Result<SetAttr>)> {
        let stmts = self.set_attr_statements();
        let mut out = Vec::new();
        let mut at = 0;
        for (len, r) in decode_runs(self, &stmts) {
            out.push((stmts[at], r));
            at += len;
        }
        out
    }
}
