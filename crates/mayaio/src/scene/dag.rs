//! DAG paths: children lists, full paths (one per instance), the shortest name that still
//! resolves to a node, and the world's children.

use super::model::{NodeId, NONE};
use super::node::Node;
use super::Scene;

/// Most paths listed for one node (instancing multiplies them).
const MAX_PATHS: usize = 10_000;

impl Scene {
    /// DAG nodes directly under the world, in creation order.
    pub fn roots(&self) -> Vec<Node<'_>> {
        let d = self.derived();
        let w = self.model.nodes.len();
        let (a, b) = (d.child_start[w] as usize, d.child_start[w + 1] as usize);
        d.child_ids[a..b]
            .iter()
            .map(|&id| Node { scene: self, id })
            .collect()
    }
}

impl<'s> Node<'s> {
    /// The full DAG path through first parents (`|group1|pCube1`); the name alone for DG
    /// nodes.
    pub fn path(&self) -> String {
        if !self.is_dag() {
            return self.name();
        }
        let m = &self.scene.model;
        let mut parts: Vec<&[u8]> = Vec::new();
        let mut cur = self.id;
        let mut guard = 0;
        while cur != NONE && guard < 100_000 {
            parts.push(&m.nodes[cur as usize].name);
            let p = m.nodes[cur as usize].parent;
            cur = if m.live(p) { p } else { NONE };
            guard += 1;
        }
        let mut out = Vec::new();
        for p in parts.iter().rev() {
            out.push(b'|');
            out.extend_from_slice(p);
        }
        self.scene.decode(&out)
    }

    /// Every full DAG path of the node (one per instance), first-parent path first.
    pub fn paths(&self) -> Vec<String> {
        if !self.is_dag() {
            return vec![self.name()];
        }
        let m = &self.scene.model;
        let mut done: Vec<Vec<u8>> = Vec::new();
        // (node, suffix below it)
        let mut stack: Vec<(NodeId, Vec<u8>, usize)> = vec![(self.id, Vec::new(), 0)];
        while let Some((node, suffix, depth)) = stack.pop() {
            if done.len() >= MAX_PATHS || depth > 10_000 {
                break;
            }
            let mut here = Vec::with_capacity(suffix.len() + 32);
            here.push(b'|');
            here.extend_from_slice(&m.nodes[node as usize].name);
            here.extend_from_slice(&suffix);
            let parents = m.parents(node);
            if m.under_world(node) {
                done.push(here.clone());
            }
            // Reverse so the first parent is explored first.
            for p in parents.into_iter().rev() {
                stack.push((p, here.clone(), depth + 1));
            }
        }
        // First-parent path first, the rest in discovery order.
        let first = self.path();
        let mut out: Vec<String> = done.iter().map(|p| self.scene.decode(p)).collect();
        if let Some(i) = out.iter().position(|p| *p == first) {
            out.remove(i);
        }
        out.insert(0, first);
        out
    }

    /// The shortest name that resolves to this node (`pCube1`, `group2|pCube1`,
    /// `|group1|pCube1`): what Maya writes in plugs.
    pub fn short_name(&self) -> String {
        let leaf = self.name();
        if !self.is_dag() || self.scene.model.resolve(self.name_bytes()) == Ok(self.id) {
            return leaf;
        }
        let full = self.path();
        let parts: Vec<&str> = full.trim_start_matches('|').split('|').collect();
        for k in 2..=parts.len() {
            let candidate = parts[parts.len() - k..].join("|");
            if self.scene.model.resolve(candidate.as_bytes()) == Ok(self.id) {
                return candidate;
            }
        }
        full
    }

    /// Descendants (children first, depth first), each once.
    pub fn descendants(&self) -> Vec<Node<'s>> {
        let mut out = Vec::new();
        let mut seen = std::collections::HashSet::new();
        let mut stack: Vec<Node<'s>> = self.children().into_iter().rev().collect();
        while let Some(n) = stack.pop() {
            if !seen.insert(n.id) {
                continue;
            }
            out.push(n);
            stack.extend(n.children().into_iter().rev());
        }
        out
    }
}
