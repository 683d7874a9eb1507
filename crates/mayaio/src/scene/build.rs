//! The loader: one pass over the document's statements in order, keeping Maya's "current
//! node" (set by createNode and select) and resolving names against the nodes made so far,
//! as Maya does while it reads a file.

use super::defaults;
use super::light;
use super::model::{self, ConnData, Model, NodeId, Origin, RelData, ResolveError, NONE};
use super::names::{self, NamePath};
use super::references;
use super::{FileInfo, Requirement, Scene};
use crate::ascii::command::Command;
use crate::ascii::parse::Parsed;
use crate::ascii::{Document, Statement, StatementId};
use crate::error::{Diagnostic, Severity};
use crate::units::{AngularUnit, LinearUnit, TimeUnit, Units};

/// Everything the loader writes, borrowed from the scene apart from its document.
pub(crate) struct Builder<'s> {
    pub doc: &'s Document,
    pub model: &'s mut Model,
    pub references: &'s mut Vec<super::Reference>,
    pub problems: &'s mut Vec<Diagnostic>,
    pub current: NodeId,
    /// `file -rdi` preload records waiting for their `file -r` statement.
    pub pending: Vec<references::PreloadRecord>,
    /// The next number to try for an unnamed node, by type (`transform` -> 3).
    pub unnamed: rustc_hash::FxHashMap<Vec<u8>, u64>,
    /// Problems past [`MAX_PROBLEMS`]: counted, with the first one's location and the
    /// worst severity, for the closing problem that says how many were not listed.
    pub dropped: (usize, Option<crate::error::Location>, Severity),
}

/// Most problems listed per scene: a broken file can hold millions of bad statements; a
/// bounded list says enough, and one more problem says how many were left out.
pub(crate) const MAX_PROBLEMS: usize = 10_000;

pub(crate) fn build(scene: &mut Scene, opener: &crate::io::Opener) {
    let Scene {
        doc,
        model,
        references,
        requires,
        file_info,
        unit_changes,
        problems,
        foreign,
        options,
        path,
        ancestry,
        ..
    } = scene;
    let mut b = Builder {
        doc,
        model,
        references,
        problems,
        current: NONE,
        pending: Vec::new(),
        unnamed: Default::default(),
        dropped: (0, None, Severity::Info),
    };
    let context = references::LoadContext {
        options,
        path: path.as_deref(),
        ancestry,
        opener,
    };
    let mut units = Units::default();
    let creates = b
        .doc
        .statements()
        .filter(|s| s.command() == Command::CreateNode)
        .count();
    b.model.reserve(creates + 64);
    b.model
        .member_pairs
        .reserve(b.doc.len().saturating_sub(creates));
    for s in b.doc.statements() {
        let id = s.id();
        match s.command() {
            Command::SetAttr => b.set_attr(&s),
            Command::ConnectAttr | Command::DisconnectAttr => b.link(&s),
            Command::CreateNode => b.create_node(&s),
            Command::Rename => b.rename(&s),
            Command::Select => b.select(&s),
            Command::AddAttr | Command::Instanceable => b.member_of_current(&s),
            Command::LockNode => b.lock_node(&s),
            Command::Parent => b.parent(&s),
            Command::Relationship => b.relationship(&s),
            Command::File => references::on_file_statement(&mut b, &s, &context),
            Command::Requires => {
                if let Some(r) = b.parsed(&s).map(|p| requirement(id, &p)) {
                    requires.push(r);
                }
            }
            Command::CurrentUnit => {
                if let Some(p) = b.parsed(&s) {
                    units = current_unit(&p, units, &mut b, &s);
                    unit_changes.push((id, units.clone()));
                }
            }
            Command::FileInfo => {
                if let Some(p) = b.parsed(&s) {
                    file_info_statement(id, &p, file_info);
                }
            }
            Command::DataStructure | Command::ApplyMetadata => {}
            Command::Other => foreign.push(id),
        }
    }
    b.model.finish();
    b.report_dropped();
}

fn string_arg(p: &Parsed<'_>, i: usize) -> Option<String> {
    p.args
        .get(i)
        .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
}

fn requirement(id: StatementId, p: &Parsed<'_>) -> Requirement {
    let list = |flag: &str| -> Vec<String> {
        p.flag_values(flag)
            .flat_map(|args| args.iter())
            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
            .collect()
    };
    Requirement {
        statement: id,
        plugin: string_arg(p, 0).unwrap_or_default(),
        version: string_arg(p, 1).unwrap_or_default(),
        node_types: list("nodeType"),
        data_types: list("dataType"),
    }
}

fn file_info_statement(id: StatementId, p: &Parsed<'_>, out: &mut Vec<FileInfo>) {
    if let Some(key) = p
        .flag_value("remove")
        .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
    {
        out.retain(|f| f.key != key);
        return;
    }
    if let (Some(key), Some(value)) = (string_arg(p, 0), string_arg(p, 1)) {
        out.push(FileInfo {
            statement: id,
            key,
            value,
        });
    }
}

fn current_unit(p: &Parsed<'_>, mut units: Units, b: &mut Builder<'_>, s: &Statement<'_>) -> Units {
    let word = |flag: &str| {
        p.flag_value(flag)
            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
    };
    if let Some(l) = word("linear") {
        match LinearUnit::parse(&l) {
            Some(u) => units.linear = u,
            None => b.problem(
                s,
                Severity::Warning,
                "unknown-unit",
                format!("unknown linear unit '{l}'"),
            ),
        }
    }
    if let Some(a) = word("angle") {
        match AngularUnit::parse(&a) {
            Some(u) => units.angular = u,
            None => b.problem(
                s,
                Severity::Warning,
                "unknown-unit",
                format!("unknown angular unit '{a}'"),
            ),
        }
    }
    if let Some(t) = word("time") {
        match TimeUnit::parse(&t) {
            Some(u) => units.time = u,
            None => b.problem(
                s,
                Severity::Warning,
                "unknown-unit",
                format!("unknown time unit '{t}'"),
            ),
        }
    }
    units
}

impl Builder<'_> {
    pub(crate) fn problem(
        &mut self,
        s: &Statement<'_>,
        severity: Severity,
        code: &'static str,
        message: impl Into<String>,
    ) {
        self.push_problem(Diagnostic::new(severity, code, s.location(), message));
    }

    /// Lists a problem, or counts it past [`MAX_PROBLEMS`].
    fn push_problem(&mut self, d: Diagnostic) {
        if self.problems.len() < MAX_PROBLEMS {
            self.problems.push(d);
        } else {
            self.dropped.0 += 1;
            self.dropped.1.get_or_insert(d.location);
            self.dropped.2 = self.dropped.2.max(d.severity);
        }
    }

    /// The closing problem that says how many were counted but not listed.
    fn report_dropped(&mut self) {
        let (n, Some(at), severity) = self.dropped.clone() else {
            return;
        };
        self.problems.push(Diagnostic::new(
            severity,
            "too-many-problems",
            at,
            format!("{n} more problem(s) from here on are not listed (at most {MAX_PROBLEMS} are)"),
        ));
    }

    pub(crate) fn parsed<'d>(&mut self, s: &Statement<'d>) -> Option<Parsed<'d>> {
        match s.parse() {
            Ok(p) => Some(p),
            Err(e) => {
                let mut d = Diagnostic::new(
                    Severity::Error,
                    "unparsable-statement",
                    s.location(),
                    e.to_string(),
                );
                if let Some(loc) = e.location() {
                    d.location = loc.clone();
                }
                self.push_problem(d);
                None
            }
        }
    }

    fn member_of_current(&mut self, s: &Statement<'_>) {
        if self.current == NONE {
            self.problem(
                s,
                Severity::Warning,
                "no-current-node",
                format!("{} before any createNode or select", s.command()),
            );
            return;
        }
        self.model.add_member(self.current, s.id());
    }

    fn set_attr(&mut self, s: &Statement<'_>) {
        let plug = light::first_arg(Command::SetAttr, s.text());
        match plug.as_deref() {
            Some(p) if !p.starts_with(b".") && !p.is_empty() => {
                // An absolute plug (`setAttr "pCube1.tx" 1;`) names its node itself.
                let (node, _) = names::split_plug(p);
                let node = node.to_vec();
                let id = self.node_for(&node, s);
                if id != NONE {
                    self.model.add_member(id, s.id());
                }
            }
            _ => self.member_of_current(s),
        }
    }

    /// The node a name resolves to; a placeholder when no node has the name yet (nodes
    /// of unloaded references, Maya's default nodes).
    pub(crate) fn node_for(&mut self, name: &[u8], s: &Statement<'_>) -> NodeId {
        match self.model.resolve(name) {
            Ok(id) => id,
            Err(ResolveError::Ambiguous(ids)) => {
                self.problem(
                    s,
                    Severity::Warning,
                    "ambiguous-name",
                    format!(
                        "more than one node matches '{}' ({} nodes); using the first",
                        String::from_utf8_lossy(name),
                        ids.len()
                    ),
                );
                ids[0]
            }
            Err(ResolveError::Invalid) => {
                self.problem(
                    s,
                    Severity::Error,
                    "invalid-name",
                    format!("'{}' is not a node name", String::from_utf8_lossy(name)),
                );
                NONE
            }
            Err(ResolveError::NotFound) => self.placeholder(name),
        }
    }

    /// Makes the nodes a name needs: the longest leading part of the path that names
    /// exactly one node is kept, the components after it are made below it. Component by
    /// component from the top: once a prefix names one node, the next prefix names
    /// exactly that node's children of the next name.
    fn placeholder(&mut self, name: &[u8]) -> NodeId {
        let Some(path) = NamePath::parse(name) else {
            return NONE;
        };
        let mut parent = NONE;
        let mut found = Vec::new();
        let mut existing = 0;
        for (i, comp) in path.components.iter().enumerate() {
            found.clear();
            if i == 0 {
                found = self.model.matches(path.absolute, &path.components[..1], 1);
            } else {
                self.model.children_named(parent, comp, &mut found);
                found.sort_unstable();
                found.dedup();
            }
            if found.len() != 1 {
                break;
            }
            parent = found[0];
            existing = i + 1;
        }
        for comp in &path.components[existing..] {
            let (origin, reference) = references::owner_of(self.references, comp);
            let (origin, type_id) = match (origin, defaults::default_node_type(comp)) {
                (Origin::Unknown, Some(t)) if path.components.len() == 1 => {
                    (Origin::Default, self.model.intern_type(t.as_bytes()))
                }
                (o, _) => (o, NONE),
            };
            let id = self.model.add_node(comp, type_id, origin);
            let n = &mut self.model.nodes[id as usize];
            n.reference = reference;
            if path.components.len() > 1 {
                n.flags |= model::DAG;
            }
            if parent != NONE {
                n.parent = parent;
                self.model.nodes[parent as usize].flags |= model::DAG;
            }
            self.model.index_parents(id);
            parent = id;
        }
        parent
    }

    fn create_node(&mut self, s: &Statement<'_>) {
        let Some(c) = light::create_node(s.text()) else {
            // Let the full parser say what is wrong.
            if self.parsed(s).is_some() {
                self.problem(
                    s,
                    Severity::Error,
                    "missing-type",
                    "createNode without a node type",
                );
            }
            self.current = NONE;
            return;
        };
        let type_name = c.type_name.into_owned();
        let name = match c.name {
            Some(a) => a.into_owned(),
            None => {
                // Maya names an unnamed node after its type: transform1, transform2 ...
                // Counting on from the last number given to the type keeps a file of
                // many unnamed nodes linear.
                let next = self.unnamed.entry(type_name.clone()).or_insert(1);
                loop {
                    let candidate = format!("{}{}", String::from_utf8_lossy(&type_name), *next);
                    *next += 1;
                    if self.model.name_count(candidate.as_bytes()) == 0 {
                        break candidate.into_bytes();
                    }
                }
            }
        };
        let name = names::strip_root_namespace(&name).to_vec();
        let parent = match c.parent {
            Some(pn) => self.node_for(&pn, s),
            None => NONE,
        };
        let shared = c.shared;
        let type_id = self.model.intern_type(&type_name);
        if shared {
            let mut same = Vec::new();
            self.model.children_named(parent, &name, &mut same);
            let existing = same
                .into_iter()
                .filter(|&id| self.model.nodes[id as usize].parent == parent)
                .min();
            if let Some(id) = existing {
                let n = &mut self.model.nodes[id as usize];
                n.flags |= model::SHARED;
                if n.origin != Origin::Created && n.origin != Origin::Referenced {
                    n.origin = Origin::Created;
                    n.create = s.id();
                    n.type_id = type_id;
                }
                self.current = id;
                return;
            }
        }
        let is_dag = parent != NONE || defaults::is_dag_type(&type_name);
        if !is_dag && self.model.any_named(&name, |n| n.origin == Origin::Created) {
            self.problem(
                s,
                Severity::Warning,
                "duplicate-name",
                format!(
                    "a node named '{}' already exists (Maya would rename this one)",
                    String::from_utf8_lossy(&name)
                ),
            );
        }
        let id = self.model.add_node(&name, type_id, Origin::Created);
        let n = &mut self.model.nodes[id as usize];
        n.create = s.id();
        n.parent = parent;
        if shared {
            n.flags |= model::SHARED;
        }
        if is_dag {
            n.flags |= model::DAG;
        }
        if parent != NONE {
            self.model.nodes[parent as usize].flags |= model::DAG;
        }
        self.model.index_parents(id);
        self.current = id;
    }

    fn rename(&mut self, s: &Statement<'_>) {
        // `rename -uid "..."` is one per node: keep the statement, read the UUID on demand.
        // Maya writes `-uid`; `-uuid` is the same flag's long name.
        let is_uid = memchr::memmem::find(s.text(), b"-uid").is_some()
            || memchr::memmem::find(s.text(), b"-uuid").is_some();
        let p = if is_uid { None } else { self.parsed(s) };
        if is_uid {
            if self.current == NONE {
                self.problem(
                    s,
                    Severity::Warning,
                    "no-current-node",
                    "rename -uid before any createNode or select",
                );
                return;
            }
            self.model.nodes[self.current as usize].uuid = s.id();
            self.model.add_member(self.current, s.id());
            return;
        }
        let Some(p) = p else { return };
        let (target, new) = match p.args.as_slice() {
            [old, new, ..] => (self.node_for(&old.bytes(), s), new.bytes().into_owned()),
            [new] => (self.current, new.bytes().into_owned()),
            [] => return,
        };
        if target == NONE {
            return;
        }
        self.model.rename(target, names::strip_root_namespace(&new));
        self.model.add_member(target, s.id());
    }

    fn select(&mut self, s: &Statement<'_>) {
        let Some(p) = self.parsed(s) else {
            self.current = NONE;
            return;
        };
        let Some(first) = p.args.first() else {
            self.current = NONE;
            return;
        };
        let name = first.bytes().into_owned();
        let id = self.node_for(&name, s);
        if id != NONE {
            self.model.add_member(id, s.id());
        }
        self.current = id;
    }

    fn lock_node(&mut self, s: &Statement<'_>) {
        let Some(p) = self.parsed(s) else { return };
        let lock = p
            .flag_value("lock")
            .is_none_or(|a| a.to_bool() != Some(false));
        let targets: Vec<NodeId> = if p.args.is_empty() {
            vec![self.current]
        } else {
            let names: Vec<Vec<u8>> = p.args.iter().map(|a| a.bytes().into_owned()).collect();
            names.iter().map(|n| self.node_for(n, s)).collect()
        };
        for t in targets {
            if t == NONE {
                continue;
            }
            let n = &mut self.model.nodes[t as usize];
            if lock {
                n.flags |= model::LOCKED;
            } else {
                n.flags &= !model::LOCKED;
            }
            self.model.add_member(t, s.id());
        }
    }

    /// Is `maybe` `of` or one of its ancestors? Each ancestor is visited once (instancing
    /// shares them), so the work is bounded by the number of ancestors, at any depth.
    fn is_ancestor(&self, maybe: NodeId, of: NodeId) -> bool {
        let mut stack = vec![of];
        let mut seen = rustc_hash::FxHashSet::default();
        while let Some(n) = stack.pop() {
            if n == maybe {
                return true;
            }
            if seen.insert(n) {
                stack.extend(self.model.parents(n));
            }
        }
        false
    }

    fn parent(&mut self, s: &Statement<'_>) {
        let Some(p) = self.parsed(s) else { return };
        let world = p.has_flag("world");
        let add = p.has_flag("addObject");
        let remove = p.has_flag("removeObject");
        let names_: Vec<Vec<u8>> = p.args.iter().map(|a| a.bytes().into_owned()).collect();
        let (children, parent_name) = if world || remove {
            (&names_[..], None)
        } else {
            match names_.split_last() {
                Some((last, rest)) if !rest.is_empty() => (rest, Some(last)),
                _ => {
                    self.problem(
                        s,
                        Severity::Error,
                        "parent-arguments",
                        "parent needs a child and a parent (or -w)",
                    );
                    return;
                }
            }
        };
        let new_parent = match parent_name {
            Some(n) => {
                let id = self.node_for(n, s);
                if id == NONE {
                    return;
                }
                id
            }
            None => NONE,
        };
        for child_name in children {
            let child = self.node_for(child_name, s);
            if child == NONE {
                continue;
            }
            // The instance a path names: `|a|b` is b under a.
            let via = NamePath::parse(child_name)
                .filter(|path| path.components.len() > 1)
                .and_then(|path| {
                    let parent_comp = path.components[path.components.len() - 2];
                    self.model
                        .parents(child)
                        .into_iter()
                        .find(|&q| self.model.leaf_is(q, parent_comp))
                });
            if new_parent != NONE && self.is_ancestor(child, new_parent) {
                self.problem(
                    s,
                    Severity::Error,
                    "parent-cycle",
                    "parenting a node under its own descendant",
                );
                continue;
            }
            self.model.nodes[child as usize].flags |= model::DAG;
            if new_parent != NONE {
                self.model.nodes[new_parent as usize].flags |= model::DAG;
            }
            if remove {
                remove_parent(
                    self.model,
                    child,
                    via.unwrap_or(self.model.nodes[child as usize].parent),
                );
            } else if add {
                add_parent(self.model, child, new_parent);
            } else {
                let old = via.unwrap_or(self.model.nodes[child as usize].parent);
                reparent(self.model, child, old, new_parent);
            }
            self.model.add_member(child, s.id());
        }
    }

    fn link(&mut self, s: &Statement<'_>) {
        let command = s.command();
        let Some(l) = light::link(command, s.text()) else {
            // Let the full parser say what is wrong.
            if self.parsed(s).is_some() {
                self.problem(
                    s,
                    Severity::Error,
                    "link-arguments",
                    format!("{command} needs two plugs"),
                );
            }
            return;
        };
        let src_node = names::split_plug(&l.src).0;
        let dst_node = names::split_plug(&l.dst).0;
        if src_node.is_empty() || dst_node.is_empty() {
            self.problem(
                s,
                Severity::Error,
                "relative-plug",
                format!("{command} plugs must name their nodes"),
            );
            return;
        }
        let src = self.node_for(src_node, s);
        let dst = self.node_for(dst_node, s);
        if src == NONE || dst == NONE {
            return;
        }
        if command == Command::DisconnectAttr {
            let src_attr = names::split_plug(&l.src).1.to_vec();
            let dst_attr = names::split_plug(&l.dst).1.to_vec();
            let doc = self.doc;
            let refs = &*self.references;
            let hit = self.model.connections.iter_mut().rev().find(|c| {
                c.flags & model::CONN_DELETED == 0
                    && c.src == src
                    && c.dst == dst
                    && super::connections::plug_attrs(doc, refs, c)
                        .is_some_and(|(a, b)| a == src_attr && b == dst_attr)
            });
            if let Some(c) = hit {
                c.flags |= model::CONN_DELETED;
            }
            return;
        }
        let mut flags = 0;
        if l.next_available {
            flags |= model::NEXT_AVAILABLE;
        }
        if l.force {
            flags |= model::FORCE;
        }
        if l.lock == Some(true) {
            flags |= model::LOCK;
        }
        self.model.connections.push(ConnData {
            stmt: s.id(),
            src,
            dst,
            flags,
            reference: NONE,
            source: NONE,
        });
    }

    fn relationship(&mut self, s: &Statement<'_>) {
        let Some(p) = self.parsed(s) else { return };
        let names_: Vec<Vec<u8>> = p
            .args
            .iter()
            .skip(1)
            .map(|a| a.bytes().into_owned())
            .collect();
        let Some((owner, members)) = names_.split_first() else {
            self.problem(
                s,
                Severity::Error,
                "relationship-arguments",
                "relationship needs a type and an owner",
            );
            return;
        };
        let owner = self.node_for(names::split_plug(owner).0, s);
        let members = members
            .iter()
            .map(|m| self.node_for(names::split_plug(m).0, s))
            .filter(|&m| m != NONE)
            .collect();
        self.model.relationships.push(RelData {
            stmt: s.id(),
            owner,
            members,
            deleted: false,
        });
    }
}

/// A node's parents as a set (NONE stands for the world): the first parent, then the
/// extra ones of instancing.
fn parent_set(model: &Model, child: NodeId) -> Vec<NodeId> {
    let mut set = vec![model.nodes[child as usize].parent];
    if let Some(e) = model.extra_parents.get(&child) {
        set.extend(e.iter().copied());
    }
    set
}

fn store_parent_set(model: &mut Model, child: NodeId, mut set: Vec<NodeId>) {
    set.dedup();
    // A real parent goes first when there is one, so that `parent` names a node.
    if let Some(i) = set.iter().position(|&p| p != NONE) {
        set.swap(0, i);
    }
    let mut it = set.into_iter();
    model.nodes[child as usize].parent = it.next().unwrap_or(NONE);
    let rest: Vec<NodeId> = it.collect();
    if rest.is_empty() {
        model.extra_parents.remove(&child);
    } else {
        model.extra_parents.insert(child, rest);
    }
    model.index_parents(child);
}

/// Adds an instance of `child` under `parent` (NONE: the world), as `parent -add` does.
pub(crate) fn add_parent(model: &mut Model, child: NodeId, parent: NodeId) {
    let mut set = parent_set(model, child);
    if !set.contains(&parent) {
        set.push(parent);
    }
    store_parent_set(model, child, set);
}

/// Moves the instance of `child` under `old` to `new` (NONE: the world), as `parent` does.
pub(crate) fn reparent(model: &mut Model, child: NodeId, old: NodeId, new: NodeId) {
    let mut set = parent_set(model, child);
    match set.iter().position(|&p| p == old) {
        Some(i) => set[i] = new,
        None => set[0] = new,
    }
    let mut seen = Vec::with_capacity(set.len());
    for p in set {
        if !seen.contains(&p) {
            seen.push(p);
        }
    }
    store_parent_set(model, child, seen);
}

/// Removes the instance of `child` under `parent`, as `parent -rm` does.
pub(crate) fn remove_parent(model: &mut Model, child: NodeId, parent: NodeId) {
    let mut set = parent_set(model, child);
    if let Some(i) = set.iter().position(|&p| p == parent) {
        set.remove(i);
    }
    store_parent_set(model, child, set);
}
