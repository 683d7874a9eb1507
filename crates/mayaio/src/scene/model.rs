//! The scene's tables: nodes, the name index, DAG parents, connections, relationships.
//! Everything refers to the layer's records by id ([`RecordId`]); values stay in the
//! records until asked for.
//!
//! The tables change only through the methods of the "mutation API" section below (the
//! loader's [`super::build::ModelBuilder`] and the edits both use them); nothing else
//! writes a field. Deleting marks entries dead instead of moving anything, so node and
//! connection ids stay valid for the life of a scene.

use std::hash::{BuildHasher, Hash};

use std::sync::OnceLock;

use hashbrown::HashTable;
use rustc_hash::FxBuildHasher;

use super::layer::RecordId;
use super::names::{self, NamePath};

mod derived;

/// The record id type of the tables (a statement id for the .ma layer).
type StatementId = RecordId;

/// A node's index in its scene. Stable: deleting a node never renumbers the others.
pub type NodeId = u32;

/// "None" for the `u32` links below.
pub(crate) const NONE: u32 = u32::MAX;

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

fn hash_name(name: &[u8]) -> u64 {
    FxBuildHasher.hash_one(name)
}

/// The tables.
#[derive(Default)]
pub(crate) struct Model {
    pub nodes: Vec<NodeData>,
    /// Parents beyond the first (instancing), by node.
    pub extra_parents: rustc_hash::FxHashMap<NodeId, Vec<NodeId>>,
    /// Leaf name -> first node of that name (then [`NodeData::same_name`]).
    names: HashTable<NodeId>,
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
    /// Indexes over the tables, made on first use; every change of the tables through
    /// the mutation API drops them.
    derived: OnceLock<Derived>,
}

/// Indexes computed on first use and dropped by changes of the tables.
#[derive(Default)]
pub(crate) struct Derived {
    /// DAG children per node (CSR), the world's children last.
    pub child_start: Vec<u32>,
    pub child_ids: Vec<NodeId>,
    /// Connection indices by source node and by destination node (CSR).
    pub out_start: Vec<u32>,
    pub out_ids: Vec<u32>,
    pub in_start: Vec<u32>,
    pub in_ids: Vec<u32>,
}

impl Model {
    /// The indexes over the tables (DAG children, connections by node), made on first use.
    pub fn derived(&self) -> &Derived {
        self.derived.get_or_init(|| derived::derive(self))
    }

    /// The tables changed: the indexes over them are made again on next use.
    fn changed(&mut self) {
        self.derived.take();
    }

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

    /// Adds a node (not yet parented); returns its id.
    pub fn add_node(&mut self, name: &[u8], type_id: u32, origin: Origin) -> NodeId {
        self.changed();
        let id = self.nodes.len() as NodeId;
        let h = hash_name(name);
        let nodes = &self.nodes;
        let head = self
            .names
            .find(h, |&n| &*nodes[n as usize].name == name)
            .copied();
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
        match head {
            // Append at the chain's end so that lookups list nodes in creation order.
            Some(mut cur) => {
                while self.nodes[cur as usize].same_name != NONE {
                    cur = self.nodes[cur as usize].same_name;
                }
                self.nodes[cur as usize].same_name = id;
            }
            None => {
                let nodes = &self.nodes;
                self.names
                    .insert_unique(h, id, |&n| hash_name(&nodes[n as usize].name));
            }
        }
        id
    }

    fn unlink_name(&mut self, id: NodeId) {
        let name = self.nodes[id as usize].name.clone();
        let h = hash_name(&name);
        let next = self.nodes[id as usize].same_name;
        let nodes = &self.nodes;
        let Ok(entry) = self
            .names
            .find_entry(h, |&n| *nodes[n as usize].name == *name)
        else {
            return;
        };
        let head = *entry.get();
        if head == id {
            if next == NONE {
                entry.remove();
            } else {
                *entry.into_mut() = next;
            }
        } else {
            let mut cur = head;
            while cur != NONE {
                let n = self.nodes[cur as usize].same_name;
                if n == id {
                    self.nodes[cur as usize].same_name = next;
                    break;
                }
                cur = n;
            }
        }
        self.nodes[id as usize].same_name = NONE;
    }

    /// Renames a node in the tables (the statements are the caller's business).
    pub fn rename(&mut self, id: NodeId, new: &[u8]) {
        self.changed();
        self.unlink_name(id);
        let h = hash_name(new);
        let nodes = &self.nodes;
        let head = self
            .names
            .find(h, |&n| &*nodes[n as usize].name == new)
            .copied();
        self.nodes[id as usize].name = new.into();
        match head {
            Some(mut cur) => {
                while self.nodes[cur as usize].same_name != NONE {
                    cur = self.nodes[cur as usize].same_name;
                }
                self.nodes[cur as usize].same_name = id;
            }
            None => {
                let nodes = &self.nodes;
                self.names
                    .insert_unique(h, id, |&n| hash_name(&nodes[n as usize].name));
            }
        }
    }

    /// Marks a node deleted and drops it from the name index.
    pub fn remove(&mut self, id: NodeId) {
        self.changed();
        self.unlink_name(id);
        self.nodes[id as usize].flags |= DELETED;
    }

    /// Live nodes whose leaf name is exactly `leaf`, in creation order.
    pub fn named(&self, leaf: &[u8]) -> Vec<NodeId> {
        let nodes = &self.nodes;
        let mut out = Vec::new();
        let mut cur = self
            .names
            .find(hash_name(leaf), |&n| &*nodes[n as usize].name == leaf)
            .copied()
            .unwrap_or(NONE);
        while cur != NONE {
            if !self.nodes[cur as usize].has(DELETED) {
                out.push(cur);
            }
            cur = self.nodes[cur as usize].same_name;
        }
        out
    }

    /// The first live node with this leaf name (fast path for unique names).
    fn first_named(&self, leaf: &[u8]) -> (NodeId, bool) {
        let nodes = &self.nodes;
        let mut cur = self
            .names
            .find(hash_name(leaf), |&n| &*nodes[n as usize].name == leaf)
            .copied()
            .unwrap_or(NONE);
        while cur != NONE && self.nodes[cur as usize].has(DELETED) {
            cur = self.nodes[cur as usize].same_name;
        }
        if cur == NONE {
            return (NONE, false);
        }
        let mut next = self.nodes[cur as usize].same_name;
        while next != NONE && self.nodes[next as usize].has(DELETED) {
            next = self.nodes[next as usize].same_name;
        }
        (cur, next != NONE)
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

    /// Does some path of `id` end with `components` (the last component being `id`'s own
    /// name, already matched)? With `absolute`, the path must start at the world.
    fn path_matches(&self, id: NodeId, components: &[&[u8]], absolute: bool, depth: usize) -> bool {
        // `components` excludes the node itself; check its parents against the rest.
        if depth > 4096 {
            return false;
        }
        let Some((last, rest)) = components.split_last() else {
            return !absolute || self.under_world(id);
        };
        self.parents(id).into_iter().any(|p| {
            *self.nodes[p as usize].name == **last
                && self.path_matches(p, rest, absolute, depth + 1)
        })
    }

    /// Room for `nodes` nodes without rehashing.
    pub fn reserve(&mut self, nodes: usize) {
        self.nodes.reserve(nodes);
        let ns = &self.nodes;
        self.names
            .reserve(nodes, |&n| hash_name(&ns[n as usize].name));
    }

    /// True when some live node other than those `skip` accepts has this leaf name.
    pub fn any_named(&self, leaf: &[u8], mut pred: impl FnMut(&NodeData) -> bool) -> bool {
        let nodes = &self.nodes;
        let mut cur = self
            .names
            .find(hash_name(leaf), |&n| &*nodes[n as usize].name == leaf)
            .copied()
            .unwrap_or(NONE);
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
            return match self.first_named(leaf) {
                (NONE, _) => Err(ResolveError::NotFound),
                (id, false) => Ok(id),
                (_, true) => Err(ResolveError::Ambiguous(self.named(leaf))),
            };
        }
        let path = NamePath::parse(name).ok_or(ResolveError::Invalid)?;
        let leaf = path.leaf();
        if path.components.len() == 1 && !path.absolute {
            return match self.first_named(leaf) {
                (NONE, _) => Err(ResolveError::NotFound),
                (id, false) => Ok(id),
                (_, true) => Err(ResolveError::Ambiguous(self.named(leaf))),
            };
        }
        let rest = &path.components[..path.components.len() - 1];
        let hits: Vec<NodeId> = self
            .named(leaf)
            .into_iter()
            .filter(|&id| self.path_matches(id, rest, path.absolute, 0))
            .collect();
        match hits.len() {
            0 => Err(ResolveError::NotFound),
            1 => Ok(hits[0]),
            _ => Err(ResolveError::Ambiguous(hits)),
        }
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

    // ----- the mutation API: every change of the tables goes through these -----

    /// Adds a node with its first parent (NONE: none) and flags; the parent becomes a DAG
    /// node. Returns its id.
    pub fn insert_node(&mut self, n: NodeSpec<'_>) -> NodeId {
        let id = self.add_node(n.name, n.type_id, n.origin);
        let d = &mut self.nodes[id as usize];
        d.create = n.create;
        d.parent = n.parent;
        d.flags = n.flags;
        d.reference = n.reference;
        d.source = n.source;
        if n.parent != NONE {
            self.mark_dag(n.parent);
        }
        id
    }

    /// Sets (`on`) or clears flags of a node.
    pub fn set_flags(&mut self, id: NodeId, flags: u8, on: bool) {
        self.changed();
        if let Some(n) = self.nodes.get_mut(id as usize) {
            if on {
                n.flags |= flags;
            } else {
                n.flags &= !flags;
            }
        }
    }

    /// Marks a node as a DAG node.
    pub fn mark_dag(&mut self, id: NodeId) {
        self.set_flags(id, DAG, true);
    }

    /// A node's `rename -uid` record.
    pub fn set_uuid(&mut self, id: NodeId, record: StatementId) {
        if let Some(n) = self.nodes.get_mut(id as usize) {
            n.uuid = record;
        }
    }

    /// A node that was named before it was created (a placeholder, a default node) is
    /// created by `record` with this type after all (`createNode -s` of an existing name).
    pub fn adopt_creation(&mut self, id: NodeId, record: StatementId, type_id: u32) {
        if let Some(n) = self.nodes.get_mut(id as usize) {
            n.origin = Origin::Created;
            n.create = record;
            n.type_id = type_id;
        }
    }

    /// A placeholder of an unloaded reference (a node this file names) becomes the proxy of
    /// node `source` of the loaded file, with its type and flags; its DAG parents are the
    /// loaded file's from now on.
    pub fn adopt_proxy(&mut self, id: NodeId, type_id: u32, flags: u8, source: NodeId) {
        self.changed();
        self.clear_parents(id);
        if let Some(n) = self.nodes.get_mut(id as usize) {
            n.origin = Origin::Referenced;
            n.type_id = type_id;
            n.flags = (n.flags & DELETED) | flags;
            n.source = source;
        }
    }

    /// A proxy of an unloaded reference's node becomes a placeholder again: known by name
    /// only (no type, no parents, no source).
    pub fn make_placeholder(&mut self, id: NodeId) {
        self.changed();
        self.clear_parents(id);
        if let Some(n) = self.nodes.get_mut(id as usize) {
            n.origin = Origin::Unloaded;
            n.type_id = NONE;
            n.flags &= DELETED;
            n.source = NONE;
        }
    }

    fn clear_parents(&mut self, id: NodeId) {
        self.changed();
        if let Some(n) = self.nodes.get_mut(id as usize) {
            n.parent = NONE;
        }
        self.extra_parents.remove(&id);
    }

    /// Records moved to new ids (an edit rewrote a node's block elsewhere): the node's
    /// creation, UUID and member records follow.
    pub fn remap_records(
        &mut self,
        id: NodeId,
        map: &rustc_hash::FxHashMap<StatementId, StatementId>,
    ) {
        let at = |r: &mut StatementId| {
            if let Some(&n) = map.get(r) {
                *r = n;
            }
        };
        if let Some(d) = self.nodes.get_mut(id as usize) {
            at(&mut d.create);
            at(&mut d.uuid);
        }
        let i = id as usize;
        if i + 1 < self.member_start.len() {
            let (a, b) = (
                self.member_start[i] as usize,
                self.member_start[i + 1] as usize,
            );
            self.member_ids[a..b].iter_mut().for_each(at);
        }
        if let Some(extra) = self.extra_members.get_mut(&id) {
            extra.iter_mut().for_each(at);
        }
    }

    /// A node's parents as a set (NONE stands for the world): the first parent, then the
    /// extra ones of instancing.
    fn parent_set(&self, child: NodeId) -> Vec<NodeId> {
        let mut set = vec![self.nodes[child as usize].parent];
        if let Some(e) = self.extra_parents.get(&child) {
            set.extend(e.iter().copied());
        }
        set
    }

    fn store_parent_set(&mut self, child: NodeId, set: Vec<NodeId>) {
        self.changed();
        let mut seen = Vec::with_capacity(set.len());
        for p in set {
            if !seen.contains(&p) {
                seen.push(p);
            }
        }
        // A real parent goes first when there is one, so that `parent` names a node.
        if let Some(i) = seen.iter().position(|&p| p != NONE) {
            seen.swap(0, i);
        }
        let mut it = seen.into_iter();
        self.nodes[child as usize].parent = it.next().unwrap_or(NONE);
        let rest: Vec<NodeId> = it.collect();
        if rest.is_empty() {
            self.extra_parents.remove(&child);
        } else {
            self.extra_parents.insert(child, rest);
        }
    }

    /// Adds an instance of `child` under `parent` (NONE: the world), as `parent -add` does.
    pub fn add_parent(&mut self, child: NodeId, parent: NodeId) {
        let mut set = self.parent_set(child);
        if !set.contains(&parent) {
            set.push(parent);
        }
        self.store_parent_set(child, set);
    }

    /// Moves the instance of `child` under `old` to `new` (NONE: the world), as `parent`
    /// does.
    pub fn reparent(&mut self, child: NodeId, old: NodeId, new: NodeId) {
        let mut set = self.parent_set(child);
        match set.iter().position(|&p| p == old) {
            Some(i) => set[i] = new,
            None => set[0] = new,
        }
        self.store_parent_set(child, set);
    }

    /// Removes the instance of `child` under `parent`, as `parent -rm` does.
    pub fn remove_parent(&mut self, child: NodeId, parent: NodeId) {
        let mut set = self.parent_set(child);
        if let Some(i) = set.iter().position(|&p| p == parent) {
            set.remove(i);
        }
        self.store_parent_set(child, set);
    }

    /// A proxy's first parent (a node made with no parent at all, not an instance under
    /// the world, which [`Model::add_parent`] would keep beside the new one).
    pub fn set_first_parent(&mut self, child: NodeId, parent: NodeId) {
        self.changed();
        self.nodes[child as usize].parent = parent;
        self.mark_dag(parent);
    }

    /// Adds a connection; returns its index.
    pub fn add_connection(&mut self, c: ConnData) -> u32 {
        self.changed();
        self.connections.push(c);
        (self.connections.len() - 1) as u32
    }

    /// Marks a connection broken (disconnected or deleted).
    pub fn kill_connection(&mut self, index: usize) {
        self.changed();
        if let Some(c) = self.connections.get_mut(index) {
            c.flags |= CONN_DELETED;
        }
    }

    /// Breaks every live connection `pred` accepts.
    pub fn kill_connections_where(&mut self, mut pred: impl FnMut(&ConnData) -> bool) {
        self.changed();
        for c in &mut self.connections {
            if c.flags & CONN_DELETED == 0 && pred(c) {
                c.flags |= CONN_DELETED;
            }
        }
    }

    /// Adds a relationship.
    pub fn add_relationship(&mut self, r: RelData) {
        self.relationships.push(r);
    }

    /// Marks every live relationship `pred` accepts deleted.
    pub fn kill_relationships_where(&mut self, mut pred: impl FnMut(&RelData) -> bool) {
        for r in &mut self.relationships {
            if !r.deleted && pred(r) {
                r.deleted = true;
            }
        }
    }

    /// After reference `index` left the scene's list: later references' indices move down
    /// one, and what pointed at `index` points at none.
    pub fn forget_reference(&mut self, index: u32) {
        let fix = |r: &mut u32| {
            if *r == index {
                *r = NONE;
            } else if *r != NONE && *r > index {
                *r -= 1;
            }
        };
        for n in &mut self.nodes {
            fix(&mut n.reference);
        }
        for c in &mut self.connections {
            fix(&mut c.reference);
        }
    }
}

/// What [`Model::insert_node`] makes.
pub(crate) struct NodeSpec<'a> {
    pub name: &'a [u8],
    pub type_id: u32,
    pub origin: Origin,
    /// The record that creates it (NONE for nodes created nowhere here).
    pub create: StatementId,
    /// The first DAG parent (NONE: none).
    pub parent: NodeId,
    pub flags: u8,
    pub reference: u32,
    pub source: NodeId,
}

impl<'a> NodeSpec<'a> {
    /// A node of `origin` named `name`, of type `type_id`, with nothing else yet.
    pub fn new(name: &'a [u8], type_id: u32, origin: Origin) -> Self {
        NodeSpec {
            name,
            type_id,
            origin,
            create: NONE,
            parent: NONE,
            flags: 0,
            reference: NONE,
            source: NONE,
        }
    }
}
