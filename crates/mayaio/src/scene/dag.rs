//! DAG paths: children lists, full paths (one per instance), the shortest name that still
//! resolves to a node, and the world's children.

use super::model::{NodeId, NONE};
use super::node::Node;
use super::Scene;

/// Most paths [`Node::paths`] lists for one node (instancing multiplies them);
/// [`Node::path_count`] gives the number.
pub const MAX_PATHS: usize = 10_000;

/// Longest relative name [`Node::short_name`] tries (in DAG levels) before it settles for
/// the full path. Real scenes need a few; only same-named nodes nested deep need more.
pub const SHORT_NAME_MAX_LEVELS: usize = 64;

/// Deepest path that outputs listing every node (`to-json`, `ls --long`, `tree --json`)
/// write whole by default; deeper ones are written as their last this-many components
/// ([`Node::path_within`]), counted and reported, unless the caller asks for full paths.
pub const OUTPUT_PATH_LEVELS: usize = 64;

impl Scene {
    /// DAG nodes directly under the world, in creation order.
    pub fn roots(&self) -> Vec<Node<'_>> {
        let d = self.child_lists();
        let w = self.model.nodes.len();
        let (a, b) = (d.start[w] as usize, d.start[w + 1] as usize);
        d.ids[a..b]
            .iter()
            .map(|&id| Node { scene: self, id })
            .collect()
    }
}

impl<'s> Node<'s> {
    /// The full DAG path through first parents (`|group1|pCube1`); the name alone for DG
    /// nodes. Any depth (work and size grow with it: listing every node's path of a deep
    /// DAG is quadratic, which is why outputs use [`Node::path_within`]).
    pub fn path(&self) -> String {
        self.path_within(usize::MAX).0
    }

    /// The full path when it has at most `max_levels` levels (true), else its last
    /// `max_levels` components as a relative name without the leading `|` (false): what
    /// outputs that list every node write, so that their size stays proportional to the
    /// input's on a deep DAG ([`OUTPUT_PATH_LEVELS`] by default). The name alone for DG
    /// nodes.
    pub fn path_within(&self, max_levels: usize) -> (String, bool) {
        if !self.is_dag() {
            return (self.name(), true);
        }
        let max = max_levels.max(1);
        // One level more than kept tells whether the path is whole.
        let mut chain = self.chain_upto(max.saturating_add(1));
        let whole = chain.len() <= max;
        chain.truncate(max);
        chain.reverse();
        (self.join(&chain, whole), whole)
    }

    /// The names of `chain` (top down) joined with `|`, with a leading `|` when `absolute`.
    pub(crate) fn join(&self, chain: &[NodeId], absolute: bool) -> String {
        let m = &self.scene.model;
        let len: usize = chain
            .iter()
            .map(|&id| m.nodes[id as usize].name.len() + 1)
            .sum();
        let mut out = Vec::with_capacity(len);
        for &id in chain {
            if absolute || !out.is_empty() {
                out.push(b'|');
            }
            out.extend_from_slice(&m.nodes[id as usize].name);
        }
        self.scene.decode(&out)
    }

    /// How many levels the node's first path has (1: directly under the world); 1 for DG
    /// nodes.
    pub fn depth(&self) -> usize {
        if self.is_dag() {
            self.first_chain().len()
        } else {
            1
        }
    }

    /// The node and its first parents up to the world, this node first. The loader and
    /// the edits never make a parent cycle; should the tables hold one, the walk stops
    /// after as many steps as there are nodes.
    pub(crate) fn first_chain(&self) -> Vec<NodeId> {
        self.chain_upto(self.scene.model.nodes.len().saturating_add(1))
    }

    /// The first `limit` entries of [`Node::first_chain`], walking no further.
    fn chain_upto(&self, limit: usize) -> Vec<NodeId> {
        let m = &self.scene.model;
        let mut out = Vec::new();
        let mut cur = self.id;
        while cur != NONE && out.len() < limit {
            super::model::count_op(1);
            out.push(cur);
            let p = m.nodes[cur as usize].parent;
            cur = if m.live(p) { p } else { NONE };
        }
        out
    }

    /// Every full DAG path of the node (one per instance), first-parent path first. At
    /// most [`MAX_PATHS`]: instancing multiplies paths (a ladder of instanced groups has
    /// 2^levels); [`Node::path_count`] says how many there are, so a caller can tell a
    /// shortened list.
    pub fn paths(&self) -> Vec<String> {
        self.paths_within(usize::MAX).0
    }

    /// [`Node::paths`] with each path as [`Node::path_within`] writes it; false when some
    /// path was shortened.
    pub fn paths_within(&self, max_levels: usize) -> (Vec<String>, bool) {
        if !self.is_dag() {
            return (vec![self.name()], true);
        }
        let mut whole = true;
        let paths = self
            .instance_chains_within(MAX_PATHS, max_levels)
            .iter()
            .map(|(chain, fits)| {
                whole &= fits;
                self.join(chain, *fits)
            })
            .collect();
        (paths, whole)
    }

    /// The number of full DAG paths the node has (one per instance; saturating), without
    /// listing them.
    pub fn path_count(&self) -> u64 {
        if !self.is_dag() {
            return 1;
        }
        let m = &self.scene.model;
        // Paths to the world from each ancestor, memoised (instancing shares ancestors).
        let mut memo: rustc_hash::FxHashMap<NodeId, u64> = Default::default();
        let mut stack = vec![(self.id, false)];
        let mut on_stack = rustc_hash::FxHashSet::default();
        while let Some((n, expanded)) = stack.pop() {
            if memo.contains_key(&n) {
                continue;
            }
            let parents = m.parents(n);
            if expanded {
                on_stack.remove(&n);
                let mut c = u64::from(m.under_world(n));
                for p in parents {
                    c = c.saturating_add(memo.get(&p).copied().unwrap_or(0));
                }
                memo.insert(n, c);
                continue;
            }
            on_stack.insert(n);
            stack.push((n, true));
            for p in parents {
                if !memo.contains_key(&p) && !on_stack.contains(&p) {
                    stack.push((p, false));
                }
            }
        }
        memo.get(&self.id).copied().unwrap_or(1)
    }

    /// The node's instance paths as node ids from the world down, first-parent path first,
    /// at most `max`. Depth first with one shared trail, so the work is the size of what is
    /// listed.
    pub(crate) fn instance_chains(&self, max: usize) -> Vec<Vec<NodeId>> {
        self.instance_chains_within(max, usize::MAX)
            .into_iter()
            .map(|(c, _)| c)
            .collect()
    }

    /// [`Node::instance_chains`] walking at most `levels` nodes up: a trail that reaches
    /// `levels` nodes and goes on above is listed once, as its last `levels` nodes, marked
    /// `false` (not whole). Instance paths that differ only above the cut are the same
    /// shortened path, listed once; the work is at most `levels` steps per listed path, so
    /// listing every node of a deep chain is linear, not quadratic (issue 17).
    pub(crate) fn instance_chains_within(
        &self,
        max: usize,
        levels: usize,
    ) -> Vec<(Vec<NodeId>, bool)> {
        let m = &self.scene.model;
        let levels = levels.max(1);
        let mut out: Vec<(Vec<NodeId>, bool)> = Vec::new();
        // The trail from this node up, and for each entry the parents left to explore.
        let mut trail: Vec<NodeId> = vec![self.id];
        let mut todo: Vec<Vec<NodeId>> = Vec::new();
        let mut on_trail = rustc_hash::FxHashSet::default();
        on_trail.insert(self.id);
        let expand = |trail: &Vec<NodeId>, out: &mut Vec<(Vec<NodeId>, bool)>| {
            let top = *trail.last().unwrap_or(&self.id);
            super::model::count_op(1);
            if m.under_world(top) && out.len() < max {
                super::model::count_op(trail.len() as u64);
                out.push((trail.iter().rev().copied().collect(), true));
            }
            let mut ps = m.parents(top);
            if trail.len() >= levels {
                if !ps.is_empty() && out.len() < max {
                    super::model::count_op(trail.len() as u64);
                    out.push((trail.iter().rev().copied().collect(), false));
                }
                return Vec::new();
            }
            ps.reverse();
            ps
        };
        // `todo[i]` holds the parents of `trail[i]` not explored yet.
        todo.push(expand(&trail, &mut out));
        while let Some(top) = todo.last_mut() {
            let Some(next) = top.pop() else {
                todo.pop();
                if let Some(n) = trail.pop() {
                    on_trail.remove(&n);
                }
                continue;
            };
            if out.len() >= max {
                break;
            }
            if !on_trail.insert(next) {
                continue;
            }
            trail.push(next);
            todo.push(expand(&trail, &mut out));
        }
        // First-parent path first, the others in discovery order.
        let mut first = self.chain_upto(levels.saturating_add(1));
        let whole = first.len() <= levels;
        first.truncate(levels);
        first.reverse();
        if let Some(i) = out.iter().position(|(c, w)| *c == first && *w == whole) {
            let f = out.remove(i);
            out.insert(0, f);
        }
        out
    }

    /// The shortest name that resolves to this node (`pCube1`, `group2|pCube1`,
    /// `|group1|pCube1`): what Maya writes in plugs. Suffixes of the first path are tried
    /// up to [`SHORT_NAME_MAX_LEVELS`] components, each with a uniqueness check that stops
    /// at the second match; past that, the full path (which also resolves to the node).
    pub fn short_name(&self) -> String {
        self.short_name_within(usize::MAX).0
    }

    /// [`Node::short_name`] for outputs that list every node: when no suffix of up to
    /// [`SHORT_NAME_MAX_LEVELS`] levels is unique, the path as [`Node::path_within`]
    /// writes it (false when shortened), so that the work and the size per node stay
    /// bounded on a deep DAG of same-named nodes.
    pub fn short_name_within(&self, max_levels: usize) -> (String, bool) {
        let m = &self.scene.model;
        let leaf = self.name_bytes();
        if !self.is_dag() || m.name_count(leaf) <= 1 {
            return (self.name(), true);
        }
        // Only the suffixes tried are needed: no walk to the world.
        let chain = self.chain_upto(SHORT_NAME_MAX_LEVELS);
        let comps: Vec<&[u8]> = chain
            .iter()
            .rev()
            .map(|&id| &*m.nodes[id as usize].name)
            .collect();
        let d = comps.len();
        for k in 2..=d.min(SHORT_NAME_MAX_LEVELS) {
            let suffix = &comps[d - k..];
            if m.matches(false, suffix, 1) == [self.id] {
                return (self.scene.decode(&suffix.join(&b'|')), true);
            }
        }
        self.path_within(max_levels)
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
