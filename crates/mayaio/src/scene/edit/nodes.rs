//! Node edits: create, delete (with everything that refers to the node), rename, and
//! renaming a namespace.

use std::collections::HashSet;

use super::names::{replace_component, replace_name};
use super::{invalid, EditReport, NewNode};
use crate::ascii::command::Command;
use crate::ascii::edit;
use crate::ascii::format::{Stmt, Value};
use crate::ascii::parse::ArgKind;
use crate::ascii::StatementId;
use crate::names;
use crate::scene::defaults;
use crate::scene::model::{self, NodeId, Origin, NONE};
use crate::scene::node::Node;
use crate::scene::plug;
use crate::scene::Scene;
use crate::Result;

impl Scene {
    /// Deletes the statements still in the document, in file-id order; the report lists
    /// them.
    pub(super) fn delete_statements(&mut self, doomed: HashSet<StatementId>) -> Result<EditReport> {
        let mut report = EditReport::default();
        let mut doomed: Vec<StatementId> = doomed.into_iter().collect();
        doomed.sort_unstable();
        for sid in doomed {
            if self.document().get(sid).is_some() {
                self.doc_mut().delete(sid)?;
                report.deleted.push(sid);
            }
        }
        Ok(report)
    }

    /// Adds to `doomed` the statements that go with `nodes` when they go: each node's
    /// member statements (setAttr, addAttr ...), the file's own connections and
    /// relationships that touch one, and the parent / disconnectAttr / lockNode statements
    /// anywhere that name one. (A node's createNode statement is the caller's to add.)
    pub(super) fn statements_about(
        &self,
        nodes: &HashSet<NodeId>,
        doomed: &mut HashSet<StatementId>,
    ) {
        for &n in nodes {
            doomed.extend(self.model.members(n));
        }
        for c in &self.model.connections {
            if c.flags & model::CONN_DELETED == 0
                && c.reference == NONE
                && (nodes.contains(&c.src) || nodes.contains(&c.dst))
            {
                doomed.insert(c.stmt);
            }
        }
        for r in &self.model.relationships {
            if !r.deleted
                && (nodes.contains(&r.owner) || r.members.iter().any(|m| nodes.contains(m)))
            {
                doomed.insert(r.stmt);
            }
        }
        let scan = edit::statements_of(
            self.document(),
            &[Command::Parent, Command::DisconnectAttr, Command::LockNode],
        );
        for r in self.collect_refs(&scan) {
            if nodes.contains(&r.node) {
                doomed.insert(r.stmt);
            }
        }
    }

    /// Creates a node after the last createNode block; returns its id and the report.
    pub fn create_node(&mut self, new: &NewNode) -> Result<(NodeId, EditReport)> {
        if new.type_name.is_empty() || !new.type_name.bytes().all(names::is_name_byte) {
            return Err(invalid(format!(
                "'{}' is not a node type name",
                new.type_name
            )));
        }
        let name = self.encode(&new.name);
        if !names::is_valid_node_name(&name) {
            return Err(invalid(format!("'{}' is not a valid node name", new.name)));
        }
        let name = names::strip_root_namespace(&name).to_vec();
        let parent = match &new.parent {
            Some(p) => Some(self.node_or_err(p)?),
            None => None,
        };
        let type_bytes = new.type_name.as_bytes();
        let is_dag = parent.is_some() || defaults::is_dag_type(type_bytes);
        for other in self.model.named(&name) {
            let o = &self.model.nodes[other as usize];
            let siblings = o.parent == parent.unwrap_or(NONE);
            if !is_dag || !o.has(model::DAG) || siblings {
                return Err(invalid(format!(
                    "a node named '{}' already exists here ({})",
                    new.name,
                    Node {
                        scene: self,
                        id: other
                    }
                    .path()
                )));
            }
        }
        // Short names of same-named nodes may become ambiguous: note them first.
        let same: HashSet<NodeId> = self.model.named(&name).into_iter().collect();
        let refs = if same.is_empty() {
            Vec::new()
        } else {
            let stmts = self.mention_statements(&same);
            self.collect_refs(&stmts)
        };
        let mut stmt = Stmt::new("createNode")
            .arg(Value::Word(new.type_name.clone()))
            .flag("n", [Value::Str(name.clone())]);
        if new.shared {
            stmt = stmt.switch("s");
        }
        if let Some(p) = parent {
            let pname = Node { scene: self, id: p }.short_name();
            stmt = stmt.flag("p", [Value::Str(self.encode(&pname))]);
        }
        let text = self.stmt_text(&stmt);
        let doc = self.document();
        let anchor = edit::create_section_end(doc).or_else(|| edit::node_section_end(doc));
        let mut report = EditReport::default();
        let created = edit::insert_after_or_start(self.doc_mut(), anchor, text)?;
        report.inserted.push(created);
        let uuid_record = match &new.uuid {
            Some(uuid) => {
                let r = Stmt::new("rename").switch("uid").arg(uuid.as_str());
                let t = self.stmt_text(&r);
                let rid = self.doc_mut().insert_after(created, t)?;
                report.inserted.push(rid);
                Some(rid)
            }
            None => None,
        };
        let opener = crate::io::Opener::new();
        let mut b = self.builder(&opener);
        let id = b.new_node(
            created,
            type_bytes,
            &name,
            parent.unwrap_or(NONE),
            new.shared,
        );
        if let Some(rid) = uuid_record {
            b.uuid_of(id, rid);
        }
        self.fix_refs(refs, None, &mut report)?;
        Ok((id, self.edited(report)))
    }

    /// Deletes a node this file creates with every statement that refers to it: its
    /// createNode and blocks, connections, relationships, selects, parent statements, and
    /// its DAG children unless they have another parent (those lose the `-p`).
    ///
    /// In a `.mb` scene the node groups, connections, relationship entries and instance
    /// parentings go from the `.mb` bytes too, byte-exact ([`crate::binary::layer`]).
    pub fn delete_node(&mut self, name: &str) -> Result<EditReport> {
        let id = self.own_node(name, "delete")?;
        match self.mb_plan_delete(id)? {
            Some(planned) => self.mb_delete_mirrored(planned, |s| s.delete_node_ma(name)),
            None => self.delete_node_ma(name),
        }
    }

    fn delete_node_ma(&mut self, name: &str) -> Result<EditReport> {
        let id = self.own_node(name, "delete")?;
        if self.model.type_name(id) == Some(b"reference") {
            return Err(invalid(format!(
                "'{name}' is a reference node: remove the reference instead"
            )));
        }
        // Victims: the node and descendants all of whose parents are victims.
        let mut victims: HashSet<NodeId> = HashSet::from([id]);
        let descendants: Vec<NodeId> = Node { scene: self, id }
            .descendants()
            .iter()
            .map(|n| n.id)
            .collect();
        loop {
            let before = victims.len();
            for &d in &descendants {
                if !victims.contains(&d) {
                    let parents = self.model.parents(d);
                    let at_world = self.model.nodes[d as usize].has(model::DAG)
                        && self
                            .model
                            .extra_parents
                            .get(&d)
                            .is_some_and(|e| e.contains(&NONE));
                    if !parents.is_empty()
                        && !at_world
                        && parents.iter().all(|p| victims.contains(p))
                    {
                        victims.insert(d);
                    }
                }
            }
            if victims.len() == before {
                break;
            }
        }
        for &v in &victims {
            if self.model.nodes[v as usize].origin != Origin::Created {
                return Err(invalid(format!(
                    "cannot delete '{name}': its child '{}' comes from a reference",
                    Node { scene: self, id: v }.path()
                )));
            }
        }
        let doc = self.document();
        let mut doomed: HashSet<StatementId> = HashSet::new();
        for &v in &victims {
            let n = &self.model.nodes[v as usize];
            if n.create != NONE {
                doomed.insert(n.create);
            }
        }
        self.statements_about(&victims, &mut doomed);
        // Survivors created under a victim (instanced elsewhere too) move under their
        // first surviving parent; the `parent -add` that made that instance goes.
        let mut moves: Vec<(NodeId, NodeId)> = Vec::new();
        for &d in &descendants {
            if victims.contains(&d) {
                continue;
            }
            let create = self.model.nodes[d as usize].create;
            let Some(s) = doc.get(create) else { continue };
            let Ok(p) = s.parse() else { continue };
            let Some(a) = p.flag_value("parent") else {
                continue;
            };
            if !self
                .model
                .resolve(&a.bytes())
                .is_ok_and(|pid| victims.contains(&pid))
            {
                continue;
            }
            let mut set = vec![self.model.nodes[d as usize].parent];
            set.extend(
                self.model
                    .extra_parents
                    .get(&d)
                    .cloned()
                    .unwrap_or_default(),
            );
            let heir = set
                .into_iter()
                .find(|p| !victims.contains(p))
                .unwrap_or(NONE);
            moves.push((d, heir));
        }
        let parent_stmts = edit::statements_of(self.document(), &[Command::Parent]);
        for &pid in &parent_stmts {
            let Some(s) = doc.get(pid) else { continue };
            let Ok(p) = s.parse() else { continue };
            if !p.has_flag("addObject") || p.args.is_empty() {
                continue;
            }
            let world = p.has_flag("world");
            let resolve =
                |a: &crate::ascii::parse::Arg<'_>| self.model.resolve(&a.bytes()).unwrap_or(NONE);
            let (children, parent) = if world {
                (&p.args[..], NONE)
            } else {
                (
                    &p.args[..p.args.len() - 1],
                    p.args.last().map(resolve).unwrap_or(NONE),
                )
            };
            if children.len() == 1
                && moves
                    .iter()
                    .any(|&(c, h)| c == resolve(&children[0]) && h == parent)
            {
                doomed.insert(pid);
            }
        }
        let mut survivors: HashSet<NodeId> = HashSet::new();
        for &(d, _) in &moves {
            survivors.insert(d);
            survivors.extend(
                Node { scene: self, id: d }
                    .descendants()
                    .iter()
                    .map(|n| n.id),
            );
        }
        let fix = if survivors.is_empty() {
            Vec::new()
        } else {
            let m = self.mention_statements(&survivors);
            self.collect_refs(&m)
        };
        let mut report = self.delete_statements(doomed)?;
        // Tables.
        self.model
            .kill_connections_where(|c| victims.contains(&c.src) || victims.contains(&c.dst));
        self.model.kill_relationships_where(|r| {
            victims.contains(&r.owner) || r.members.iter().any(|m| victims.contains(m))
        });
        for &d in &descendants {
            if !victims.contains(&d) {
                for v in &victims {
                    self.model.remove_parent(d, *v);
                }
            }
        }
        for &v in &victims {
            self.model.remove(v);
        }
        for (d, heir) in moves {
            self.rehome(d, heir, &mut report)?;
        }
        // A per-instance plug through a deleted node (`|pCube1|pCubeShape1.iog`) was the
        // connection of an instance that is gone: it goes with it.
        let mut dead_instance: Vec<StatementId> = Vec::new();
        for r in &fix {
            let node_part = &r.value[..r.node_len];
            let attr = r.value.get(r.node_len + 1..).unwrap_or_default();
            let is_connection = self.document().get(r.stmt).is_some_and(|s| {
                matches!(s.command(), Command::ConnectAttr | Command::DisconnectAttr)
            });
            if is_connection
                && self.model.live(r.node)
                && node_part.contains(&b'|')
                && plug::per_instance_attr(attr)
                && self.model.resolve(node_part) != Ok(r.node)
            {
                dead_instance.push(r.stmt);
            }
        }
        dead_instance.sort_unstable();
        dead_instance.dedup();
        for sid in dead_instance {
            self.doc_mut().delete(sid)?;
            report.deleted.push(sid);
            self.model
                .kill_connections_where(|c| c.stmt == sid && c.reference == NONE);
        }
        self.fix_refs(fix, None, &mut report)?;
        Ok(self.edited(report))
    }

    /// Gives a node whose createNode names a deleted parent a valid `-p`: its surviving
    /// parent `heir` (NONE: the world). When the heir is created later in the file, the
    /// node's blocks, and those of its descendants, move to after the heir's block.
    fn rehome(&mut self, d: NodeId, heir: NodeId, report: &mut EditReport) -> Result<()> {
        let create = self.model.nodes[d as usize].create;
        let (flag_span, arg_span, arg_kind) = {
            let s = self
                .document()
                .get(create)
                .ok_or_else(|| invalid("statement gone"))?;
            let p = s.parse()?;
            let f = p.flag("parent").ok_or_else(|| invalid("no -p"))?;
            let a = p.args_of(f).first().ok_or_else(|| invalid("no -p value"))?;
            (f.span.clone(), a.span.clone(), a.kind)
        };
        if heir == NONE {
            // Under the world: the flag goes (the space before it stays; it still parses).
            edit::splice(
                self.doc_mut(),
                create,
                vec![(flag_span.start..arg_span.end, Vec::new())],
            )?;
            report.changed.push(create);
            return Ok(());
        }
        let heir_create = self.model.nodes[heir as usize].create;
        let pos = edit::positions(self.document(), &[heir_create, create]);
        let heir_name = self.encode(
            &Node {
                scene: self,
                id: heir,
            }
            .short_name(),
        );
        if heir_create == NONE || pos[0] < pos[1] {
            edit::splice(
                self.doc_mut(),
                create,
                vec![(arg_span, edit::arg_text(arg_kind, &heir_name))],
            )?;
            report.changed.push(create);
            return Ok(());
        }
        let Some(mut anchor) = self.block_end(heir) else {
            return Err(invalid("the new parent has no block"));
        };
        let mut group: Vec<NodeId> = vec![d];
        group.extend(
            Node { scene: self, id: d }
                .descendants()
                .iter()
                .map(|n| n.id),
        );
        let creates: Vec<StatementId> = group
            .iter()
            .map(|&n| self.model.nodes[n as usize].create)
            .collect();
        let order = edit::positions(self.document(), &creates);
        let mut group: Vec<(usize, NodeId)> = order
            .into_iter()
            .zip(group)
            .filter(|&(p, n)| {
                p != usize::MAX
                    && p < pos[0]
                    && self.model.nodes[n as usize].origin == Origin::Created
            })
            .collect();
        group.sort_unstable();
        for (_, n) in group {
            let create = self.model.nodes[n as usize].create;
            let doc = self.document();
            let block: Vec<StatementId> = std::iter::once(create)
                .chain(self.model.members(n).filter(|&m| {
                    doc.get(m).is_some_and(|s| {
                        s.node_context().is_some_and(|c| c.id() == create) && m != create
                    })
                }))
                .collect();
            let mut texts: Vec<Vec<u8>> = block
                .iter()
                .filter_map(|&b| doc.get(b).map(|s| s.text().to_vec()))
                .collect();
            if n == d {
                let start = arg_span.start;
                let end = arg_span.end;
                if let Some(t) = texts.first_mut() {
                    t.splice(start..end, edit::arg_text(arg_kind, &heir_name));
                }
            } else if let Some(t) = texts.first_mut() {
                // A descendant's `-p` may name a path through the deleted node: name its
                // parent afresh.
                let parent = self.model.nodes[n as usize].parent;
                let span = crate::ascii::parse::parse_in(t, doc.code_page())
                    .ok()
                    .and_then(|p| p.flag_value("parent").map(|a| (a.span.clone(), a.kind)));
                if let (Some((span, kind)), true) = (span, self.model.live(parent)) {
                    let name = self.encode(
                        &Node {
                            scene: self,
                            id: parent,
                        }
                        .short_name(),
                    );
                    t.splice(span, edit::arg_text(kind, &name));
                }
            }
            let mut mapping = rustc_hash::FxHashMap::default();
            for (&old, text) in block.iter().zip(texts) {
                let new = self.doc_mut().insert_after(anchor, text)?;
                self.doc_mut().delete(old)?;
                report.deleted.push(old);
                report.inserted.push(new);
                mapping.insert(old, new);
                anchor = new;
            }
            self.model.remap_records(n, &mapping);
        }
        Ok(())
    }

    /// Renames a node this file creates; every statement naming it (or a path through it)
    /// is updated.
    ///
    /// In a `.mb` scene the `CREA` chunks (the node's name, its children's parent) and
    /// every connection and relationship naming it change too, byte-exact.
    pub fn rename_node(&mut self, name: &str, new_name: &str) -> Result<EditReport> {
        let id = self.own_node(name, "rename")?;
        match self.mb_plan_rename(id, new_name)? {
            Some(bytes) => self.mb_mirrored(bytes, |s| s.rename_node_ma(name, new_name)),
            None => self.rename_node_ma(name, new_name),
        }
    }

    fn rename_node_ma(&mut self, name: &str, new_name: &str) -> Result<EditReport> {
        let id = self.own_node(name, "rename")?;
        let new = self.encode(new_name);
        if !names::is_valid_node_name(&new) {
            return Err(invalid(format!("'{new_name}' is not a valid node name")));
        }
        let new = names::strip_root_namespace(&new).to_vec();
        let node = &self.model.nodes[id as usize];
        if *node.name == *new {
            return Ok(EditReport::default());
        }
        let is_dag = node.has(model::DAG);
        let my_parents = self.model.parents(id);
        for other in self.model.named(&new) {
            let o = &self.model.nodes[other as usize];
            let sibling = self.model.parents(other) == my_parents;
            if !is_dag || !o.has(model::DAG) || sibling {
                return Err(invalid(format!(
                    "a node named '{new_name}' already exists ({})",
                    Node {
                        scene: self,
                        id: other
                    }
                    .path()
                )));
            }
        }
        let mut affected: HashSet<NodeId> = HashSet::from([id]);
        affected.extend(Node { scene: self, id }.descendants().iter().map(|n| n.id));
        // Nodes sharing the new name: their short names may stop being unique.
        affected.extend(self.model.named(&new));
        let stmts = self.mention_statements(&affected);
        let refs = self.collect_refs(&stmts);
        let mut report = EditReport::default();
        let create = self.model.nodes[id as usize].create;
        let reference_edits = self.reference_edit_statements();
        let old_name = self.model.nodes[id as usize].name.to_vec();
        self.model.rename(id, &new);
        if let Some(s) = self.document().get(create) {
            let p = s.parse()?;
            if let Some(a) = p.flag_value("name") {
                let span = a.span.clone();
                let kind = a.kind;
                edit::splice(
                    self.doc_mut(),
                    create,
                    vec![(span, edit::arg_text(kind, &new))],
                )?;
                report.changed.push(create);
            }
        }
        let rename_in_path = |path: &[u8]| replace_component(path, &old_name, &new);
        self.fix_refs(refs, Some(&rename_in_path), &mut report)?;
        // Reference edits hold names inside MEL text: rewrite whole-name matches.
        for sid in reference_edits {
            if edit::rewrite_strings(self.doc_mut(), sid, |t| replace_name(t, &old_name, &new))? {
                report.changed.push(sid);
            }
        }
        Ok(self.edited(report))
    }

    /// The setAttr statements holding reference edits (`.ed` of reference nodes).
    fn reference_edit_statements(&self) -> Vec<StatementId> {
        let Some(t) = self.model.type_id(b"reference") else {
            return Vec::new();
        };
        let mut out = Vec::new();
        for (i, n) in self.model.nodes.iter().enumerate() {
            if n.type_id != t || n.has(model::DELETED) {
                continue;
            }
            for m in self.model.members(i as NodeId) {
                if let Some(s) = self.document().get(m) {
                    if s.command() == Command::SetAttr
                        && memchr::memmem::find(s.text(), b"dataReferenceEdits").is_some()
                    {
                        out.push(m);
                    }
                }
            }
        }
        out
    }

    /// Renames a namespace everywhere: node names, plugs, parents, selects, relationships,
    /// `file -ns`, reference edits. Nested namespaces (`old:sub`) follow.
    pub fn rename_namespace(&mut self, old: &str, new: &str) -> Result<EditReport> {
        let old_b = self.encode(old.strip_prefix(':').unwrap_or(old));
        let new_b = self.encode(new.strip_prefix(':').unwrap_or(new));
        if !names::is_valid_namespace(&new_b) || !names::is_valid_namespace(&old_b) {
            return Err(invalid(format!("'{new}' is not a valid namespace")));
        }
        let members: Vec<NodeId> = (0..self.model.nodes.len() as NodeId)
            .filter(|&i| self.model.live(i))
            .filter(|&i| {
                names::renamespace(&self.model.nodes[i as usize].name, &old_b, &new_b).is_some()
            })
            .collect();
        let in_refs = self.references.iter().any(|r| {
            r.namespace
                .as_deref()
                .map(|n| n.strip_prefix(':').unwrap_or(n))
                == Some(old.strip_prefix(':').unwrap_or(old))
        });
        if members.is_empty() && !in_refs {
            return Err(invalid(format!("no namespace '{old}' in the scene")));
        }
        for &m in &members {
            let renamed = names::renamespace(&self.model.nodes[m as usize].name, &old_b, &new_b)
                .unwrap_or_default();
            if !self.model.named(&renamed).is_empty() {
                return Err(invalid(format!(
                    "renaming would clash with the existing node '{}'",
                    self.decode(&renamed)
                )));
            }
        }
        let mut needle = old_b.clone();
        needle.push(b':');
        let candidates: Vec<StatementId> = self
            .document()
            .statements()
            .filter(|s| {
                matches!(
                    s.command(),
                    Command::CreateNode
                        | Command::Select
                        | Command::Parent
                        | Command::ConnectAttr
                        | Command::DisconnectAttr
                        | Command::Relationship
                        | Command::LockNode
                        | Command::Rename
                        | Command::File
                        | Command::SetAttr
                ) && memchr::memmem::find(s.text(), &needle).is_some()
                    || s.command() == Command::File
            })
            .map(|s| s.id())
            .collect();
        let mut report = EditReport::default();
        for sid in candidates {
            let (edits, is_file) = {
                let s = self
                    .document()
                    .get(sid)
                    .ok_or_else(|| invalid("statement gone"))?;
                let p = s.parse()?;
                let is_file = p.command == Command::File;
                let mut edits = Vec::new();
                for a in p.args.iter().chain(p.flag_args.iter()) {
                    if !matches!(a.kind, ArgKind::String | ArgKind::Word | ArgKind::Concat) {
                        continue;
                    }
                    let v = a.bytes();
                    let replaced =
                        if is_file && p.flag_value("namespace").is_some_and(|f| f.span == a.span) {
                            let v_ns = names::strip_root_namespace(&v);
                            if v_ns == old_b.as_slice() {
                                Some(new_b.clone())
                            } else {
                                names::renamespace(&v, &old_b, &new_b)
                            }
                        } else if is_file && p.args.last().is_some_and(|l| l.span == a.span) {
                            None // the path
                        } else {
                            names::renamespace_text(&v, &old_b, &new_b)
                        };
                    if let Some(r) = replaced {
                        let kind = if a.kind == ArgKind::Concat {
                            ArgKind::String
                        } else {
                            a.kind
                        };
                        edits.push((a.span.clone(), edit::arg_text(kind, &r)));
                    }
                }
                (edits, is_file)
            };
            let _ = is_file;
            if !edits.is_empty() {
                edit::splice(self.doc_mut(), sid, edits)?;
                report.changed.push(sid);
            }
        }
        for m in members {
            let renamed = names::renamespace(&self.model.nodes[m as usize].name, &old_b, &new_b)
                .unwrap_or_default();
            self.model.rename(m, &renamed);
        }
        let old_s = old.strip_prefix(':').unwrap_or(old).to_string();
        for r in &mut self.references {
            if let Some(ns) = &r.namespace {
                let bare = ns.strip_prefix(':').unwrap_or(ns);
                if bare == old_s {
                    r.namespace = Some(new.strip_prefix(':').unwrap_or(new).to_string());
                } else if let Some(rest) = bare.strip_prefix(&format!("{old_s}:")) {
                    r.namespace = Some(format!("{}:{rest}", new.strip_prefix(':').unwrap_or(new)));
                }
            }
        }
        Ok(self.edited(report))
    }
}
