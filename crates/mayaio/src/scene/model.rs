//! The scene's tables: nodes, the name index, DAG parents, connections, relationships.
//! Everything refers to statements by id; values stay in the statements until asked for.
//!
//! Deleting marks entries dead instead of moving anything, so node and connection ids stay
//! valid for the life of a scene.

use std::hash::{BuildHasher, Hash};

use hashbrown::HashTable;
use rustc_hash::FxBuildHasher;

use super::names::{self, NamePath};
use crate::ascii::StatementId;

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

    /// Adds a node (not yet parented); returns its id.
    pub fn add_node(&mut self, name: &[u8], type_id: u32, origin: Origin) -> NodeId {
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
}
