//! Reparenting: moving a DAG node under another (or the world), or adding an instance.

use std::collections::HashSet;

use super::names::{replace_prefix, PathMap};
use super::{invalid, EditReport, ReparentOptions};
use crate::ascii::edit;
use crate::ascii::format::{Stmt, Value};
use crate::ascii::StatementId;
use crate::scene::model::{NodeId, NONE};
use crate::scene::node::Node;
use crate::scene::Scene;
use crate::Result;

impl Scene {
    /// Moves a node under another (None: the world), or adds an instance with
    /// `options.add`. A `parent` statement is written at the end of the node section;
    /// later statements that named the node by a path that changed are updated.
    pub fn reparent(
        &mut self,
        child: &str,
        parent: Option<&str>,
        options: ReparentOptions,
    ) -> Result<EditReport> {
        let c = self.node_or_err(child)?;
        let p = match parent {
            Some(p) => Some(self.node_or_err(p)?),
            None => None,
        };
        if let Some(p) = p {
            let mut stack = vec![p];
            while let Some(x) = stack.pop() {
                if x == c {
                    return Err(invalid(format!(
                        "'{child}' is an ancestor of the new parent"
                    )));
                }
                stack.extend(self.model.parents(x));
            }
            let cname = self.model.nodes[c as usize].name.clone();
            if self
                .model
                .named(&cname)
                .iter()
                .any(|&o| o != c && self.model.parents(o).contains(&p))
            {
                return Err(invalid(format!(
                    "the new parent already has a child named '{child}'"
                )));
            }
        }
        let anchor = edit::node_section_end(self.document());
        let cnode = Node { scene: self, id: c };
        let mut stmt = Stmt::new("parent");
        let is_shape = cnode.is_dag() && !cnode.is_transform() && cnode.type_name().is_some();
        if is_shape {
            stmt = stmt.switch("s");
        }
        if options.relative || is_shape {
            stmt = stmt.switch("r");
        }
        if options.add {
            stmt = stmt.switch("add");
        }
        if p.is_none() {
            stmt = stmt.switch("w");
        }
        stmt = stmt.arg(Value::Str(self.encode(&cnode.short_name())));
        if let Some(p) = p {
            let pn = Node { scene: self, id: p }.short_name();
            stmt = stmt.arg(Value::Str(self.encode(&pn)));
        }
        let text = self.stmt_text(&stmt);
        // References after the new statement that may stop resolving.
        let mut affected: HashSet<NodeId> = HashSet::from([c]);
        affected.extend(cnode.descendants().iter().map(|n| n.id));
        let mentions = self.mention_statements(&affected);
        let mut report = EditReport::default();
        let new = edit::insert_after_or_start(self.doc_mut(), anchor, text)?;
        report.inserted.push(new);
        let order = edit::positions(self.document(), &[new]);
        let at = order.first().copied().unwrap_or(usize::MAX);
        let pos = edit::positions(self.document(), &mentions);
        let later: Vec<StatementId> = mentions
            .into_iter()
            .zip(pos)
            .filter(|&(_, q)| q != usize::MAX && q > at)
            .map(|(s, _)| s)
            .collect();
        let refs = self.collect_refs(&later);
        let old_parent = self.model.nodes[c as usize].parent;
        let leaf = self.model.nodes[c as usize].name.to_vec();
        let under = |paths: Vec<Vec<u8>>| -> Vec<Vec<u8>> {
            if paths.is_empty() {
                return vec![[b"|".as_slice(), &leaf].concat()];
            }
            paths
                .into_iter()
                .map(|p| [p.as_slice(), b"|", &leaf].concat())
                .collect()
        };
        // The moved instance's paths before the move.
        let old_paths = under(self.encoded_paths(old_parent));
        if options.add {
            self.model.add_parent(c, p.unwrap_or(NONE));
        } else {
            self.model.reparent(c, old_parent, p.unwrap_or(NONE));
        }
        self.model.mark_dag(c);
        if let Some(p) = p {
            self.model.mark_dag(p);
        }
        self.model.add_member(c, new);
        let new_path = under(self.encoded_paths(p.unwrap_or(NONE)))
            .into_iter()
            .next()
            .unwrap_or_default();
        let moved = |path: &[u8]| {
            old_paths
                .iter()
                .find_map(|from| replace_prefix(path, from, &new_path))
        };
        let map: Option<PathMap<'_>> = (!options.add).then_some(&moved);
        self.fix_refs(refs, map, &mut report)?;
        Ok(self.edited(report))
    }
}
