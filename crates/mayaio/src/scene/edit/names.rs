//! Statements that name nodes: finding the names (whole node names and the node parts of
//! plugs) an edit could break, and rewriting those that no longer resolve to the node
//! they meant. The .ma layer's part of renames, reparenting and new nodes.

use std::collections::{HashMap, HashSet};
use std::ops::Range;

use super::EditReport;
use crate::ascii::command::Command;
use crate::ascii::edit::{self, Splices};
use crate::ascii::parse::{ArgKind, Parsed};
use crate::ascii::StatementId;
use crate::names;
use crate::scene::model::{NodeId, NONE};
use crate::scene::node::Node;
use crate::scene::Scene;
use crate::Result;

/// Maps a DAG path written before an edit to the same instance's path after it.
pub(super) type PathMap<'a> = &'a dyn Fn(&[u8]) -> Option<Vec<u8>>;

/// `path` with every component equal to `old` replaced by `new`.
pub(super) fn replace_component(path: &[u8], old: &[u8], new: &[u8]) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(path.len() + new.len());
    let mut changed = false;
    for (i, c) in path.split(|&b| b == b'|').enumerate() {
        if i > 0 {
            out.push(b'|');
        }
        if c == old {
            out.extend_from_slice(new);
            changed = true;
        } else {
            out.extend_from_slice(c);
        }
    }
    changed.then_some(out)
}

/// `path` with a leading `from` (a whole path prefix) replaced by `to`.
pub(super) fn replace_prefix(path: &[u8], from: &[u8], to: &[u8]) -> Option<Vec<u8>> {
    let rest = path.strip_prefix(from)?;
    if !(rest.is_empty() || rest[0] == b'|') {
        return None;
    }
    let mut out = to.to_vec();
    out.extend_from_slice(rest);
    Some(out)
}

/// A name (or the node part of a plug) inside a statement argument.
#[derive(Debug, Clone)]
pub(super) struct NameRef {
    pub stmt: StatementId,
    /// Span of the whole argument in the statement's text.
    pub span: Range<usize>,
    pub kind: ArgKind,
    /// The argument's value (unescaped).
    pub value: Vec<u8>,
    /// Length of the node part within `value` (the rest is `.attr`).
    pub node_len: usize,
    pub node: NodeId,
}

/// Which positional arguments of a statement hold node names or plugs.
fn name_args(p: &Parsed<'_>) -> Range<usize> {
    let n = p.args.len();
    match p.command {
        Command::Select | Command::Parent | Command::LockNode => 0..n,
        Command::ConnectAttr | Command::DisconnectAttr => 0..n.min(2),
        Command::Relationship => 1.min(n)..n,
        Command::SetAttr => 0..n.min(1),
        _ => 0..0,
    }
}

impl Scene {
    /// Statements of this file that may name any of `nodes` (members, their children's
    /// createNode `-p`, connections, relationships, parent and disconnectAttr statements).
    pub(super) fn mention_statements(&self, nodes: &HashSet<NodeId>) -> Vec<StatementId> {
        let mut out: Vec<StatementId> = Vec::new();
        let (ch, d) = (self.child_lists(), self.connection_lists());
        for &n in nodes {
            out.extend(self.model.members(n));
            let i = n as usize;
            if i + 1 < ch.start.len() {
                for &c in &ch.ids[ch.start[i] as usize..ch.start[i + 1] as usize] {
                    let create = self.model.nodes[c as usize].create;
                    if create != NONE {
                        out.push(create);
                    }
                }
            }
            for (start, ids) in [(&d.out_start, &d.out_ids), (&d.in_start, &d.in_ids)] {
                if i + 1 < start.len() {
                    for &k in &ids[start[i] as usize..start[i + 1] as usize] {
                        let c = &self.model.connections[k as usize];
                        if c.reference == NONE {
                            out.push(c.stmt);
                        }
                    }
                }
            }
        }
        for r in &self.model.relationships {
            if !r.deleted
                && (nodes.contains(&r.owner) || r.members.iter().any(|m| nodes.contains(m)))
            {
                out.push(r.stmt);
            }
        }
        out.extend(edit::statements_of(
            self.document(),
            &[Command::Parent, Command::DisconnectAttr],
        ));
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The name references inside statements (createNode `-p` included).
    pub(super) fn collect_refs(&self, stmts: &[StatementId]) -> Vec<NameRef> {
        let doc = self.document();
        let mut out = Vec::new();
        for &id in stmts {
            let Some(s) = doc.get(id) else { continue };
            let Ok(p) = s.parse() else { continue };
            let mut push = |arg: &crate::ascii::parse::Arg<'_>| {
                let value = arg.bytes().into_owned();
                let (node, _) = names::split_plug(&value);
                if node.is_empty() {
                    return;
                }
                if let Ok(n) = self.model.resolve(node) {
                    out.push(NameRef {
                        stmt: id,
                        span: arg.span.clone(),
                        kind: arg.kind,
                        node_len: node.len(),
                        value: value.clone(),
                        node: n,
                    });
                }
            };
            if p.command == Command::CreateNode {
                if let Some(a) = p.flag_value("parent") {
                    push(a);
                }
                continue;
            }
            if p.command == Command::SetAttr
                && p.args.first().is_some_and(|a| a.bytes().starts_with(b"."))
            {
                continue;
            }
            for i in name_args(&p) {
                push(&p.args[i]);
            }
        }
        out
    }

    /// After a change of the tables: rewrites references that no longer resolve to the
    /// node they meant. A DAG path names one instance of an instanced node: `map` turns
    /// such a path into that instance's new path (a renamed or moved component) and is
    /// used when the result names the same node; otherwise the node's shortest unique
    /// name is written.
    pub(super) fn fix_refs(
        &mut self,
        refs: Vec<NameRef>,
        map: Option<PathMap<'_>>,
        report: &mut EditReport,
    ) -> Result<()> {
        let mut by_stmt: HashMap<StatementId, Splices> = HashMap::new();
        for r in refs {
            if !self.model.live(r.node) || self.document().get(r.stmt).is_none() {
                continue;
            }
            let node_part = &r.value[..r.node_len];
            if self.model.resolve(node_part) == Ok(r.node) {
                continue;
            }
            let mapped = map
                .filter(|_| node_part.contains(&b'|'))
                .and_then(|m| m(node_part))
                .filter(|p| self.model.resolve(p) == Ok(r.node));
            let mut value = match mapped {
                Some(p) => p,
                None => {
                    let short = Node {
                        scene: self,
                        id: r.node,
                    }
                    .short_name();
                    self.encode(&short)
                }
            };
            value.extend_from_slice(&r.value[r.node_len..]);
            by_stmt
                .entry(r.stmt)
                .or_default()
                .push((r.span.clone(), edit::arg_text(r.kind, &value)));
        }
        for (id, edits) in by_stmt {
            edit::splice(self.doc_mut(), id, edits)?;
            report.changed.push(id);
        }
        Ok(())
    }

    /// The encoded DAG paths of a node (the world: none).
    pub(super) fn encoded_paths(&self, id: NodeId) -> Vec<Vec<u8>> {
        if id == NONE || !self.model.live(id) {
            return Vec::new();
        }
        Node { scene: self, id }
            .paths()
            .iter()
            .map(|p| self.encode(p))
            .collect()
    }
}

/// Replaces whole-name occurrences of `old` (as a DAG component, not part of a longer
/// name or another namespace's name) with `new` in MEL text.
pub(super) fn replace_name(text: &[u8], old: &[u8], new: &[u8]) -> Option<Vec<u8>> {
    let outside_name = |b: u8| !names::is_name_byte(b) && b != b':';
    names::replace_where(text, old, new, |at| {
        let end = at + old.len();
        (at == 0 || outside_name(text[at - 1])) && text.get(end).is_none_or(|&b| outside_name(b))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_names_only() {
        assert_eq!(
            replace_name(b"|a|pCube1.t pCube10 ns:pCube1 pCube1", b"pCube1", b"box").unwrap(),
            b"|a|box.t pCube10 ns:pCube1 box".to_vec()
        );
        assert!(replace_name(b"pCube10", b"pCube1", b"x").is_none());
    }

    #[test]
    fn instance_paths() {
        assert_eq!(
            replace_component(b"|pCube1|pCube2|pCube1", b"pCube1", b"box").unwrap(),
            b"|box|pCube2|box".to_vec()
        );
        assert!(replace_component(b"|pCube10|a", b"pCube1", b"box").is_none());
        assert_eq!(
            replace_prefix(b"|a|b|c", b"|a|b", b"|x|b").unwrap(),
            b"|x|b|c".to_vec()
        );
        assert_eq!(
            replace_prefix(b"|a|b", b"|a|b", b"|b").unwrap(),
            b"|b".to_vec()
        );
        assert!(replace_prefix(b"|a|bc", b"|a|b", b"|x").is_none());
    }
}
