//! The scene's tables: nodes, the name index, DAG parents, connections, relationships.
//! Everything refers to statements by id; values stay in the statements until asked for.
//!
//! Deleting marks entries dead instead of moving anything, so node and connection ids stay
//! valid for the life of a scene.

use std::hash::BuildHasher;

use hashbrown::HashTable;

use super::index::ChildIndex;
use super::names::{self, NamePath};
use crate::ascii::StatementId;

/// A node's index in its scene. Stable: deleting a node never renumbers the others.
pub type NodeId = u32;

/// "None" for the `u32` links below.
pub(crate) const NONE: u32 = u32::MAX;

#[cfg(test)]
thread_local! {
    /// Counts steps of name resolution, so that tests can bound its work by an operation
    /// count instead of a time. Nothing outside tests.
    pub(crate) static OPS: std::cell::Cell<u64> = const { std::cell::Cell::new(0) };
}

#[inline]
pub(crate) fn count_op(n: u64) {
    #[cfg(test)]
    OPS.with(|c| c.set(c.get() + n));
    #[cfg(not(test))]
    let _ = n;
}

/// Where a node comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Origin {
    /// `createNode` in this file.
    Created,
    /// One of the nodes every Maya scene has (`:time1`, `:initialShadingGroup`), addressed by
    /// `select -ne` or a plug.
    Default,
    /// Created by a referenced file that was loaded.
    Referenced,
    /// Named by this file (select, plug, parent) but created in a reference that was not
    /// loaded (deferred, missing, or loading not asked for).
    Unloaded,
    /// Named by this file but created nowhere mayaio can see.
    Unknown,
}

pub(crate) const SHARED: u8 = 1;
pub(crate) const LOCKED: u8 = 2;
pub(crate) const DELETED: u8 = 4;
/// Known to be a DAG node (by type, by `-p`, by having children).
pub(crate) const DAG: u8 = 8;
/// Has entries in the child index (a new entry then checks for an old one first).
pub(crate) const INDEXED: u8 = 16;

/// The world, as a parent in the child index.
pub(crate) const WORLD: NodeId = NONE;

#[derive(Debug, Clone)]
pub(crate) struct NodeData {
    /// The leaf name as Maya stores it: namespace included, no leading `:`.
    pub name: Box<[u8]>,
    /// Index into [`Model::types`], or NONE when unknown.
    pub type_id: u32,
    pub origin: Origin,
    /// The createNode statement (NONE for nodes not created here).
    pub create: StatementId,
    /// The `rename -uid` statement (NONE when there is none).
    pub uuid: StatementId,
    pub flags: u8,
    /// The first DAG parent (NONE: under the world, or not a DAG node).
    pub parent: NodeId,
    /// The reference a Referenced / Unloaded node belongs to (index into the scene's
    /// references), NONE otherwise.
    pub reference: u32,
    /// For Referenced nodes: the node's id in the referenced scene.
    pub source: NodeId,
    /// Next node with the same leaf name (the name index's chain).
    pub same_name: NodeId,
}

impl NodeData {
    pub fn has(&self, flag: u8) -> bool {
        self.flags & flag != 0
    }
}

pub(crate) const NEXT_AVAILABLE: u8 = 1;
pub(crate) const FORCE: u8 = 2;
pub(crate) const LOCK: u8 = 4;
pub(crate) const CONN_DELETED: u8 = 8;

/// One connection: `connectAttr` in this file, or one of a loaded reference's.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ConnData {
    /// The connectAttr statement, in this file or (with `reference`) in the reference's.
    pub stmt: StatementId,
    pub src: NodeId,
    pub dst: NodeId,
    pub flags: u8,
    /// NONE for this file's connections, else the reference that made it.
    pub reference: u32,
    /// For a reference's connection: its index in the referenced scene.
    pub source: u32,
}

/// A `relationship` statement (light linking and its kin).
#[derive(Debug, Clone)]
pub(crate) struct RelData {
    pub stmt: StatementId,
    pub owner: NodeId,
    pub members: Vec<NodeId>,
    pub deleted: bool,
}

/// Why a name does not name exactly one node.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ResolveError {
    /// No node has this name (or the path does not lead to one).
    NotFound,
    /// Several nodes match (Maya: "More than one object matches name"); their ids.
    Ambiguous(Vec<NodeId>),
    /// The name is not a valid node name or path.
    Invalid,
}

/// Names come from files: a hasher seeded per process, so that no file can make its
/// names collide on purpose (an unseeded hash turns the name index quadratic).
pub(crate) fn hash_name(name: &[u8]) -> u64 {
    static HASHER: std::sync::OnceLock<hashbrown::DefaultHashBuilder> =
        std::sync::OnceLock::new();
    HASHER.get_or_init(Default::default).hash_one(name)
}

/// One leaf name in the name index: its chain of nodes (in the order they got the name)
/// and how many there are.
#[derive(Debug, Clone, Copy)]
struct NameEntry {
    head: NodeId,
    tail: NodeId,
    count: u32,
}

/// The tables.
#[derive(Default)]
pub(crate) struct Model {
    pub nodes: Vec<NodeData>,
    /// Parents beyond the first (instancing), by node.
    pub extra_parents: rustc_hash::FxHashMap<NodeId, Vec<NodeId>>,
    /// Leaf name -> first and last node of that name (linked by [`NodeData::same_name`]).
    names: HashTable<NameEntry>,
    /// Children by (parent, leaf name), for resolving paths from the top.
    children: ChildIndex,
    pub types: Vec<Box<[u8]>>,
    type_index: HashTable<u32>,
    /// Member statements of each node in document order (its block after createNode or
    /// select, the select statements themselves, setAttrs naming it), as (node, statement)
    /// pairs in the order they were met; [`Model::finish`] groups them by node.
    pub member_pairs: Vec<(NodeId, StatementId)>,
    pub member_start: Vec<u32>,
    pub member_ids: Vec<StatementId>,
    /// Members added by edits after the grouping.
    pub extra_members: rustc_hash::FxHashMap<NodeId, Vec<StatementId>>,
    pub connections: Vec<ConnData>,
    pub relationships: Vec<RelData>,
}

impl Model {
    pub fn node(&self, id: NodeId) -> Option<&NodeData> {
        self.nodes.get(id as usize)
    }

    pub fn live(&self, id: NodeId) -> bool {
        self.node(id).is_some_and(|n| !n.has(DELETED))
    }

    pub fn intern_type(&mut self, name: &[u8]) -> u32 {
        let h = hash_name(name);
        let types = &self.types;
        if let Some(&t) = self.type_index.find(h, |&t| &*types[t as usize] == name) {
            return t;
        }
        let t = self.types.len() as u32;
        self.types.push(name.into());
        let types = &self.types;
        self.type_index
            .insert_unique(h, t, |&t| hash_name(&types[t as usize]));
        t
    }

    pub fn type_id(&self, name: &[u8]) -> Option<u32> {
        let types = &self.types;
        self.type_index
            .find(hash_name(name), |&t| &*types[t as usize] == name)
            .copied()
    }

    pub fn type_name(&self, id: NodeId) -> Option<&[u8]> {
        let t = self.node(id)?.type_id;
        self.types.get(t as usize).map(|b| &**b)
    }

    /// Adds a node (not yet parented: whoever gives it its parents, or none, then calls
    /// [`Model::index_parents`]); returns its id.
    pub fn add_node(&mut self, name: &[u8], type_id: u32, origin: Origin) -> NodeId {
        let id = self.nodes.len() as NodeId;
        self.nodes.push(NodeData {
            name: name.into(),
            type_id,
            origin,
            create: NONE,
            uuid: NONE,
            flags: 0,
            parent: NONE,
            reference: NONE,
            source: NONE,
            same_name: NONE,
        });
        self.link_name(id);
        id
    }

    /// Appends a node to the chain of its current name (so lookups list nodes in the order
    /// they got the name), in constant time.
    fn link_name(&mut self, id: NodeId) {
        let nodes = &self.nodes;
        let name = &nodes[id as usize].name;
        let h = hash_name(name);
        match self.names.find_mut(h, |e| nodes[e.head as usize].name == *name) {
            Some(e) => {
                let tail = e.tail;
                e.tail = id;
                e.count += 1;
                self.nodes[tail as usize].same_name = id;
            }
            None => {
                self.names.insert_unique(
                    h,
                    NameEntry {
                        head: id,
                        tail: id,
                        count: 1,
                    },
                    |e| hash_name(&nodes[e.head as usize].name),
                );
            }
        }
        self.nodes[id as usize].same_name = NONE;
    }

    fn unlink_name(&mut self, id: NodeId) {
        let name = self.nodes[id as usize].name.clone();
        let h = hash_name(&name);
        let next = self.nodes[id as usize].same_name;
        let nodes = &self.nodes;
        let Ok(entry) = self
            .names
            .find_entry(h, |e| *nodes[e.head as usize].name == *name)
        else {
            return;
        };
        let e = *entry.get();
        if e.head == id {
            if next == NONE {
                entry.remove();
            } else {
                let e = entry.into_mut();
                e.head = next;
                e.count -= 1;
            }
        } else {
            // Not the first: find the one before it (renames and deletions only).
            let mut cur = e.head;
            let mut found = false;
            while cur != NONE {
                let n = self.nodes[cur as usize].same_name;
                if n == id {
                    self.nodes[cur as usize].same_name = next;
                    found = true;
                    break;
                }
                cur = n;
            }
            if found {
                let nodes = &self.nodes;
                if let Some(e) = self
                    .names
                    .find_mut(h, |e| *nodes[e.head as usize].name == *name)
                {
                    e.count -= 1;
                    if e.tail == id {
                        e.tail = cur;
                    }
                }
            }
        }
        self.nodes[id as usize].same_name = NONE;
    }

    /// Renames a node in the tables (the statements are the caller's business).
    pub fn rename(&mut self, id: NodeId, new: &[u8]) {
        self.unlink_name(id);
        self.nodes[id as usize].name = new.into();
        self.link_name(id);
        self.index_parents(id);
    }

    /// Marks a node deleted and drops it from the name index.
    pub fn remove(&mut self, id: NodeId) {
        self.unlink_name(id);
        self.nodes[id as usize].flags |= DELETED;
    }

    fn name_entry(&self, leaf: &[u8]) -> Option<NameEntry> {
        let nodes = &self.nodes;
        self.names
            .find(hash_name(leaf), |e| &*nodes[e.head as usize].name == leaf)
            .copied()
    }

    /// How many live nodes have this leaf name.
    pub fn name_count(&self, leaf: &[u8]) -> usize {
        self.name_entry(leaf).map_or(0, |e| e.count as usize)
    }

    /// Live nodes whose leaf name is exactly `leaf`, in the order they got it.
    pub fn named(&self, leaf: &[u8]) -> Vec<NodeId> {
        let mut out = Vec::new();
        let mut cur = self.name_entry(leaf).map_or(NONE, |e| e.head);
        while cur != NONE {
            if !self.nodes[cur as usize].has(DELETED) {
                out.push(cur);
            }
            cur = self.nodes[cur as usize].same_name;
        }
        out
    }

    /// The first live node with this leaf name, and whether there are others.
    fn first_named(&self, leaf: &[u8]) -> (NodeId, bool) {
        match self.name_entry(leaf) {
            Some(e) if !self.nodes[e.head as usize].has(DELETED) => (e.head, e.count > 1),
            Some(_) => {
                let v = self.named(leaf);
                (v.first().copied().unwrap_or(NONE), v.len() > 1)
            }
            None => (NONE, false),
        }
    }

    pub fn parents(&self, id: NodeId) -> Vec<NodeId> {
        let Some(n) = self.node(id) else {
            return Vec::new();
        };
        let mut out = Vec::new();
        if n.parent != NONE {
            out.push(n.parent);
        }
        if let Some(extra) = self.extra_parents.get(&id) {
            out.extend(extra.iter().copied());
        }
        out.retain(|&p| self.live(p));
        out
    }

    /// Calls `f` with each live parent of `id` (no allocation).
    fn each_parent(&self, id: NodeId, mut f: impl FnMut(NodeId)) {
        let Some(n) = self.node(id) else { return };
        if n.parent != NONE && self.live(n.parent) {
            f(n.parent);
        }
        if let Some(extra) = self.extra_parents.get(&id) {
            for &p in extra {
                if p != NONE && self.live(p) {
                    f(p);
                }
            }
        }
    }

    /// True when `id` sits directly under the world on at least one of its paths.
    pub fn under_world(&self, id: NodeId) -> bool {
        let Some(n) = self.node(id) else { return false };
        n.parent == NONE
            || !self.live(n.parent)
            || self
                .extra_parents
                .get(&id)
                .is_some_and(|e| e.contains(&NONE))
    }

    /// True when `parent` (WORLD: the world) is one of `id`'s parents.
    fn has_parent(&self, id: NodeId, parent: NodeId) -> bool {
        if parent == WORLD {
            return self.under_world(id);
        }
        self.node(id).is_some_and(|n| n.parent == parent)
            || self
                .extra_parents
                .get(&id)
                .is_some_and(|e| e.contains(&parent))
    }

    /// Records a node's current parents and name in the child index. Everything that gives
    /// a node a parent (or none: the world) or a new name calls this.
    pub(crate) fn index_parents(&mut self, child: NodeId) {
        let Some(n) = self.nodes.get_mut(child as usize) else {
            return;
        };
        let dedupe = n.flags & INDEXED != 0;
        n.flags |= INDEXED;
        let h = hash_name(&n.name);
        let first = n.parent;
        let key = |p: NodeId| if p == NONE || !self.live(p) { WORLD } else { p };
        let mut ks = vec![key(first)];
        if let Some(extra) = self.extra_parents.get(&child) {
            ks.extend(extra.iter().map(|&p| key(p)));
        }
        for k in ks {
            self.children.insert(k, h, child, dedupe);
        }
    }

    /// Live nodes named `name` that have `parent` (WORLD: the world) among their parents,
    /// appended to `out` (possibly more than once).
    pub(crate) fn children_named(&self, parent: NodeId, name: &[u8], out: &mut Vec<NodeId>) {
        for c in self.children.candidates(parent, hash_name(name)) {
            if self.live(c) && *self.nodes[c as usize].name == *name && self.has_parent(c, parent)
            {
                out.push(c);
            }
        }
    }

    /// Room for `nodes` nodes without rehashing.
    pub fn reserve(&mut self, nodes: usize) {
        self.nodes.reserve(nodes);
        let ns = &self.nodes;
        self.names
            .reserve(nodes, |e| hash_name(&ns[e.head as usize].name));
        self.children.reserve(nodes);
    }

    /// True when some live node that `pred` accepts has this leaf name.
    pub fn any_named(&self, leaf: &[u8], mut pred: impl FnMut(&NodeData) -> bool) -> bool {
        let mut cur = self.name_entry(leaf).map_or(NONE, |e| e.head);
        while cur != NONE {
            let n = &self.nodes[cur as usize];
            if !n.has(DELETED) && pred(n) {
                return true;
            }
            cur = n.same_name;
        }
        false
    }

    /// Maya's name resolution: `|a|b` from the world, `a|b` any path ending so, `b` the node
    /// of that leaf name, `ns:b` in namespace `ns`, `:b` in the root namespace.
    pub fn resolve(&self, name: &[u8]) -> Result<NodeId, ResolveError> {
        if !name.is_empty() && memchr::memchr(b'|', name).is_none() {
            // The common case, a plain leaf name: no path to split.
            let leaf = names::strip_root_namespace(name);
            if leaf.is_empty() {
                return Err(ResolveError::Invalid);
            }
            return self.by_leaf(leaf);
        }
        let path = NamePath::parse(name).ok_or(ResolveError::Invalid)?;
        if path.components.len() == 1 && !path.absolute {
            return self.by_leaf(path.leaf());
        }
        let hits = self.matches(path.absolute, &path.components, usize::MAX);
        #[cfg(debug_assertions)]
        self.check_against_scan(&path, &hits);
        match hits.len() {
            0 => Err(ResolveError::NotFound),
            1 => Ok(hits[0]),
            _ => Err(ResolveError::Ambiguous(hits)),
        }
    }

    fn by_leaf(&self, leaf: &[u8]) -> Result<NodeId, ResolveError> {
        match self.first_named(leaf) {
            (NONE, _) => Err(ResolveError::NotFound),
            (id, false) => Ok(id),
            (_, true) => Err(ResolveError::Ambiguous(self.named(leaf))),
        }
    }

    /// The nodes a path names (components top down, without root-namespace colons), in id
    /// order; the search stops once more than `max` are known (`max` 1: "is it unique?").
    ///
    /// Near-linear: an absolute path is walked from the world child by child through the
    /// child index; a relative one starts at the component the fewest nodes have, checks
    /// each such node's ancestors against the components above, then walks down. The work
    /// is the start's node count times the path's length, not the product of every
    /// component's count.
    pub(crate) fn matches(&self, absolute: bool, comps: &[&[u8]], max: usize) -> Vec<NodeId> {
        let k = comps.len();
        if k == 0 {
            return Vec::new();
        }
        count_op(1);
        let (anchor, starts) = if absolute {
            let mut s = Vec::new();
            self.children_named(WORLD, comps[0], &mut s);
            s.sort_unstable();
            s.dedup();
            (0, s)
        } else {
            let m = (0..k)
                .min_by_key(|&i| self.name_count(comps[i]))
                .unwrap_or(0);
            (m, Vec::new())
        };
        let mut hits: Vec<NodeId> = Vec::new();
        let mut level: Vec<NodeId> = Vec::new();
        let mut next: Vec<NodeId> = Vec::new();
        let mut visit = |x: NodeId, hits: &mut Vec<NodeId>| -> bool {
            count_op(1);
            if !absolute && anchor > 0 && !self.ancestors_match(x, &comps[..anchor]) {
                return true;
            }
            level.clear();
            level.push(x);
            for c in &comps[anchor + 1..] {
                next.clear();
                for &p in &level {
                    count_op(1);
                    self.children_named(p, c, &mut next);
                }
                next.sort_unstable();
                next.dedup();
                std::mem::swap(&mut level, &mut next);
                if level.is_empty() {
                    return true;
                }
            }
            hits.extend_from_slice(&level);
            if hits.len() > max {
                hits.sort_unstable();
                hits.dedup();
                if hits.len() > max {
                    return false;
                }
            }
            true
        };
        if absolute {
            for x in starts {
                if !visit(x, &mut hits) {
                    break;
                }
            }
        } else {
            let mut cur = self.name_entry(comps[anchor]).map_or(NONE, |e| e.head);
            while cur != NONE {
                if !self.nodes[cur as usize].has(DELETED) && !visit(cur, &mut hits) {
                    break;
                }
                cur = self.nodes[cur as usize].same_name;
            }
        }
        hits.sort_unstable();
        hits.dedup();
        hits
    }

    /// Does some chain of `x`'s ancestors carry the names `above` (bottom up: the last one
    /// is `x`'s parent)? Level by level over sets, so instancing cannot make it exponential.
    fn ancestors_match(&self, x: NodeId, above: &[&[u8]]) -> bool {
        let mut level = vec![x];
        let mut next = Vec::new();
        for c in above.iter().rev() {
            next.clear();
            for &n in &level {
                count_op(1);
                self.each_parent(n, |p| {
                    if *self.nodes[p as usize].name == **c {
                        next.push(p);
                    }
                });
            }
            next.sort_unstable();
            next.dedup();
            std::mem::swap(&mut level, &mut next);
            if level.is_empty() {
                return false;
            }
        }
        true
    }

    /// Debug builds check the indexed resolution against a plain scan of every node of the
    /// leaf's name (small scenes only): a table change that forgot to update the child
    /// index shows up in any test that resolves a path afterwards.
    #[cfg(debug_assertions)]
    fn check_against_scan(&self, path: &NamePath<'_>, hits: &[NodeId]) {
        if self.nodes.len() > 2000 || path.components.len() > 64 {
            return;
        }
        let rest = &path.components[..path.components.len() - 1];
        let mut want: Vec<NodeId> = self
            .named(path.leaf())
            .into_iter()
            .filter(|&id| self.path_matches(id, rest, path.absolute))
            .collect();
        want.sort_unstable();
        assert_eq!(
            hits,
            &want[..],
            "child index out of step with the tables for {:?}",
            path
        );
    }

    /// Does some path of `id` end with `components` (the last component being `id`'s own
    /// name, already matched)? With `absolute`, the path must start at the world.
    #[cfg(debug_assertions)]
    fn path_matches(&self, id: NodeId, components: &[&[u8]], absolute: bool) -> bool {
        let Some((last, rest)) = components.split_last() else {
            return !absolute || self.under_world(id);
        };
        self.parents(id).into_iter().any(|p| {
            *self.nodes[p as usize].name == **last && self.path_matches(p, rest, absolute)
        })
    }

    /// Groups the member pairs by node (a stable counting sort).
    pub fn finish(&mut self) {
        let n = self.nodes.len();
        let mut start = vec![0u32; n + 1];
        for &(node, _) in &self.member_pairs {
            if let Some(c) = start.get_mut(node as usize + 1) {
                *c += 1;
            }
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut ids = vec![0u32; self.member_pairs.len()];
        for &(node, stmt) in &self.member_pairs {
            if let Some(f) = fill.get_mut(node as usize) {
                ids[*f as usize] = stmt;
                *f += 1;
            }
        }
        self.member_start = start;
        self.member_ids = ids;
        self.member_pairs = Vec::new();
    }

    /// A node's member statements (grouped ones, then those added by edits).
    pub fn members(&self, id: NodeId) -> impl Iterator<Item = StatementId> + '_ {
        let i = id as usize;
        let grouped = match (self.member_start.get(i), self.member_start.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.member_ids[a as usize..b as usize],
            _ => &[],
        };
        let extra = self
            .extra_members
            .get(&id)
            .map(|v| v.as_slice())
            .unwrap_or_default();
        grouped.iter().chain(extra.iter()).copied()
    }

    pub fn add_member(&mut self, id: NodeId, stmt: StatementId) {
        if self.member_start.is_empty() {
            self.member_pairs.push((id, stmt));
        } else {
            self.extra_members.entry(id).or_default().push(stmt);
        }
    }

    /// The node's name as a component check helper: true when a name is the node's leaf.
    pub fn leaf_is(&self, id: NodeId, leaf: &[u8]) -> bool {
        self.node(id)
            .is_some_and(|n| *n.name == *names::strip_root_namespace(leaf))
    }
}
