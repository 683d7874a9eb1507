//! Semantic edits. Each goes through the document's lossless editor: the statements it
//! touches are spliced (only the changed argument's bytes are rewritten) or written anew
//! in Maya's style, and every other byte of the file stays as it was. Each returns an
//! [`EditReport`] naming the statements it changed, inserted and deleted.
//!
//! Names in statements that an edit could break (a renamed node, a reparented node's
//! paths, a new node that makes a short name ambiguous) are checked after the change: a
//! name that no longer resolves to the node it meant is rewritten to that node's shortest
//! unique name.

use std::collections::{HashMap, HashSet};
use std::ops::Range;

use super::build;
use super::model::{self, ConnData, NodeId, Origin, NONE};
use super::names;
use super::node::Node;
use super::Scene;
use crate::ascii::command::Command;
use crate::ascii::format::{Stmt, Value};
use crate::ascii::parse::{ArgKind, Parsed};
use crate::ascii::{text, Document, StatementId};
use crate::{Error, Result};

/// Byte-range replacements to make in one statement's text.
type Splices = Vec<(Range<usize>, Vec<u8>)>;

/// Maps a DAG path written before an edit to the same instance's path after it.
type PathMap<'a> = &'a dyn Fn(&[u8]) -> Option<Vec<u8>>;

/// Attributes of DAG nodes that have one element per instance: a plug on such an
/// attribute written through a DAG path means that instance's element.
fn per_instance_attr(attr: &[u8]) -> bool {
    let end = attr
        .iter()
        .position(|&b| b == b'[' || b == b'.')
        .unwrap_or(attr.len());
    // With an explicit index the element is named by number, not by the path.
    if attr.get(end) == Some(&b'[') {
        return false;
    }
    matches!(
        &attr[..end],
        b"iog"
            | b"instObjGroups"
            | b"wm"
            | b"worldMatrix"
            | b"wim"
            | b"worldInverseMatrix"
            | b"pm"
            | b"parentMatrix"
            | b"pim"
            | b"parentInverseMatrix"
            | b"w"
            | b"worldMesh"
            | b"ws"
            | b"worldSpace"
    )
}

/// `path` with every component equal to `old` replaced by `new`.
fn replace_component(path: &[u8], old: &[u8], new: &[u8]) -> Option<Vec<u8>> {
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
fn replace_prefix(path: &[u8], from: &[u8], to: &[u8]) -> Option<Vec<u8>> {
    let rest = path.strip_prefix(from)?;
    if !(rest.is_empty() || rest[0] == b'|') {
        return None;
    }
    let mut out = to.to_vec();
    out.extend_from_slice(rest);
    Some(out)
}

/// What an edit did to the document.
#[derive(Debug, Clone, Default, PartialEq, Eq, serde::Serialize)]
pub struct EditReport {
    /// Statements whose text changed (ids kept).
    pub changed: Vec<StatementId>,
    pub inserted: Vec<StatementId>,
    pub deleted: Vec<StatementId>,
}

impl EditReport {
    /// The report of this edit followed by `later` (on the same scene): a statement
    /// inserted and later deleted is not mentioned, one inserted and later changed is
    /// inserted, one changed and later deleted is deleted.
    pub fn merge(mut self, later: EditReport) -> EditReport {
        self.changed.extend(later.changed);
        self.inserted.extend(later.inserted);
        self.deleted.extend(later.deleted);
        self.finish()
    }

    fn finish(mut self) -> Self {
        for v in [&mut self.changed, &mut self.inserted, &mut self.deleted] {
            v.sort_unstable();
            v.dedup();
        }
        let deleted: HashSet<_> = self.deleted.iter().copied().collect();
        let inserted: HashSet<_> = self.inserted.iter().copied().collect();
        // Inserted then deleted: as if never there; inserted then changed: inserted.
        self.changed
            .retain(|c| !deleted.contains(c) && !inserted.contains(c));
        self.inserted.retain(|c| !deleted.contains(c));
        self.deleted.retain(|c| !inserted.contains(c));
        self
    }
}

/// A node to create.
#[derive(Debug, Clone, Default)]
pub struct NewNode {
    pub type_name: String,
    pub name: String,
    /// The DAG parent (a name that resolves).
    pub parent: Option<String>,
    /// `-s`.
    pub shared: bool,
    /// Written as `rename -uid` when given.
    pub uuid: Option<String>,
}

/// How to reparent.
#[derive(Debug, Clone, Copy, Default)]
pub struct ReparentOptions {
    /// `-add`: add an instance instead of moving.
    pub add: bool,
    /// `-r`: keep the local transform (Maya then keeps world position only without it).
    pub relative: bool,
}

/// How to connect.
#[derive(Debug, Clone, Copy, Default)]
pub struct ConnectOptions {
    /// Replace an existing incoming connection of the destination.
    pub force: bool,
    /// `-l on`.
    pub lock: bool,
    /// `-na`.
    pub next_available: bool,
}

/// A reference to add.
#[derive(Debug, Clone, Default)]
pub struct NewReference {
    pub path: String,
    pub namespace: String,
    /// `-rfn` (default: the namespace + `RN`).
    pub reference_node: Option<String>,
    /// `-typ` (default: from the extension, `mayaAscii` / `mayaBinary`).
    pub file_type: Option<String>,
    /// `-dr 1`.
    pub deferred: bool,
    /// `-op` (default `v=0;`).
    pub options: Option<String>,
}

/// Document-order positions of statement ids (one pass over the document).
pub(crate) fn positions(doc: &Document, ids: &[StatementId]) -> Vec<usize> {
    let want: HashSet<StatementId> = ids.iter().copied().collect();
    let mut at = HashMap::with_capacity(ids.len());
    for (i, s) in doc.statements().enumerate() {
        if want.contains(&s.id()) {
            at.insert(s.id(), i);
        }
    }
    ids.iter()
        .map(|id| at.get(id).copied().unwrap_or(usize::MAX))
        .collect()
}

fn invalid(msg: impl Into<String>) -> Error {
    Error::Invalid(msg.into())
}

/// A name (or the node part of a plug) inside a statement argument.
#[derive(Debug, Clone)]
struct NameRef {
    stmt: StatementId,
    /// Span of the whole argument in the statement's text.
    span: Range<usize>,
    kind: ArgKind,
    /// The argument's value (unescaped).
    value: Vec<u8>,
    /// Length of the node part within `value` (the rest is `.attr`).
    node_len: usize,
    node: NodeId,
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

/// Splices argument replacements into a statement's text.
fn splice(
    doc: &mut Document,
    id: StatementId,
    mut edits: Vec<(Range<usize>, Vec<u8>)>,
) -> Result<()> {
    let Some(s) = doc.get(id) else {
        return Err(invalid(format!("statement {id} is gone")));
    };
    let mut text = s.text().to_vec();
    edits.sort_by_key(|e| std::cmp::Reverse(e.0.start));
    for (range, bytes) in edits {
        if range.end <= text.len() && range.start <= range.end {
            text.splice(range, bytes);
        }
    }
    doc.replace(id, text)
}

/// The text of an argument holding `value`: a bareword stays a bareword when it can.
fn arg_text(kind: ArgKind, value: &[u8]) -> Vec<u8> {
    let bare_ok = !value.is_empty()
        && value
            .iter()
            .all(|&b| names::is_name_byte(b) || matches!(b, b':' | b'|' | b'.' | b'[' | b']'));
    if kind == ArgKind::Word && bare_ok {
        value.to_vec()
    } else {
        text::quote(value)
    }
}

impl Scene {
    fn node_or_err(&self, name: &str) -> Result<NodeId> {
        Ok(self.get(name)?.id)
    }

    fn own_node(&self, name: &str, what: &str) -> Result<NodeId> {
        let id = self.node_or_err(name)?;
        let n = &self.model.nodes[id as usize];
        match n.origin {
            Origin::Created => Ok(id),
            Origin::Referenced | Origin::Unloaded => Err(invalid(format!(
                "cannot {what} '{name}': it comes from a reference (edit the referenced file)"
            ))),
            Origin::Default => Err(invalid(format!(
                "cannot {what} '{name}': it is one of Maya's default nodes"
            ))),
            Origin::Unknown => Err(invalid(format!(
                "cannot {what} '{name}': this file names it but never creates it"
            ))),
        }
    }

    /// Statement ids by command, in document order.
    fn statements_of(&self, commands: &[Command]) -> Vec<StatementId> {
        self.document()
            .statements()
            .filter(|s| commands.contains(&s.command()))
            .map(|s| s.id())
            .collect()
    }

    /// Statements of this file that may name any of `nodes` (members, their children's
    /// createNode `-p`, connections, relationships, parent and disconnectAttr statements).
    fn mention_statements(&self, nodes: &HashSet<NodeId>) -> Vec<StatementId> {
        let mut out: Vec<StatementId> = Vec::new();
        let d = self.derived();
        for &n in nodes {
            out.extend(self.model.members(n));
            let i = n as usize;
            if i + 1 < d.child_start.len() {
                for &c in &d.child_ids[d.child_start[i] as usize..d.child_start[i + 1] as usize] {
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
        out.extend(self.statements_of(&[Command::Parent, Command::DisconnectAttr]));
        out.sort_unstable();
        out.dedup();
        out
    }

    /// The name references inside statements (createNode `-p` included).
    fn collect_refs(&self, stmts: &[StatementId]) -> Vec<NameRef> {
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
    fn fix_refs(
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
                .push((r.span.clone(), arg_text(r.kind, &value)));
        }
        for (id, edits) in by_stmt {
            splice(self.doc_mut(), id, edits)?;
            report.changed.push(id);
        }
        Ok(())
    }

    /// The encoded DAG paths of a node (the world: none).
    fn encoded_paths(&self, id: NodeId) -> Vec<Vec<u8>> {
        if id == NONE || !self.model.live(id) {
            return Vec::new();
        }
        Node { scene: self, id }
            .paths()
            .iter()
            .map(|p| self.encode(p))
            .collect()
    }

    /// The last statement of the node section (createNode and select blocks, parent
    /// statements) before the first connection, relationship or metadata statement.
    fn node_section_end(&self) -> Option<StatementId> {
        let mut last = None;
        let mut last_header = None;
        for s in self.document().statements() {
            match s.command() {
                Command::ConnectAttr
                | Command::DisconnectAttr
                | Command::Relationship
                | Command::DataStructure
                | Command::ApplyMetadata => break,
                Command::File | Command::Requires | Command::CurrentUnit | Command::FileInfo => {
                    last_header = Some(s.id())
                }
                Command::Other => {}
                _ => last = Some(s.id()),
            }
        }
        last.or(last_header)
    }

    /// The last statement inside a createNode block (where Maya puts new nodes: before the
    /// `select -ne` blocks of default nodes).
    fn create_section_end(&self) -> Option<StatementId> {
        let mut last = None;
        let mut in_create = false;
        for s in self.document().statements() {
            match s.command() {
                Command::CreateNode => {
                    in_create = true;
                    last = Some(s.id());
                }
                Command::Select | Command::Parent => in_create = false,
                Command::ConnectAttr | Command::DisconnectAttr | Command::Relationship => break,
                c if c.acts_on_current_node() && in_create => last = Some(s.id()),
                _ => {}
            }
        }
        last
    }

    fn header_end(&self, commands: &[Command]) -> Option<StatementId> {
        let mut last = None;
        for s in self.document().statements() {
            if commands.contains(&s.command()) {
                last = Some(s.id());
            }
            if s.command() == Command::CreateNode {
                break;
            }
        }
        last
    }

    fn insert_after_or_start(
        &mut self,
        anchor: Option<StatementId>,
        text: Vec<u8>,
    ) -> Result<StatementId> {
        match anchor {
            Some(a) => self.doc_mut().insert_after(a, text),
            None => match self.document().statements().next().map(|s| s.id()) {
                Some(first) => self.doc_mut().insert_before(first, text),
                None => self.doc_mut().push(text),
            },
        }
    }

    fn stmt_text(&self, stmt: &Stmt) -> Vec<u8> {
        stmt.to_bytes(&self.document().style())
    }

    /// The last statement of a node's blocks in this file (None when it has none).
    fn block_end(&self, id: NodeId) -> Option<StatementId> {
        let doc = self.document();
        let mut members: Vec<StatementId> = self
            .model
            .members(id)
            .filter(|&m| {
                doc.get(m).is_some_and(|s| {
                    (s.command().acts_on_current_node() || s.command() == Command::Select)
                        && s.node_context().is_some_and(|c| {
                            c.id() == self.model.nodes[id as usize].create
                                || (c.command() == Command::Select
                                    && self.model.members(id).any(|x| x == c.id()))
                        })
                })
            })
            .collect();
        let create = self.model.nodes[id as usize].create;
        if create != NONE {
            members.push(create);
        }
        if members.is_empty() {
            return None;
        }
        let pos = positions(doc, &members);
        let (_, last) = pos
            .into_iter()
            .zip(members)
            .filter(|(p, _)| *p != usize::MAX)
            .max()?;
        // New setAttrs go before a block's closing lockNode (a locked node refuses them).
        let s = doc.get(last)?;
        if s.command() == Command::LockNode {
            return Some(last).filter(|_| false).or_else(|| {
                let mut prev = None;
                for st in doc.statements() {
                    if st.id() == last {
                        break;
                    }
                    prev = Some(st.id());
                }
                prev
            });
        }
        Some(last)
    }

    // ----- attributes -----

    /// Sets an attribute of a node: `values` as written in the file (file units), with an
    /// optional `-type`. An existing setAttr of exactly this plug that nothing later
    /// overrides gets its values replaced (its flags kept); otherwise a new setAttr goes at
    /// the end of the node's block (a `select -ne` block for nodes this file does not
    /// create).
    pub fn set_attr(
        &mut self,
        node: &str,
        attr: &str,
        type_name: Option<&str>,
        values: &[Value],
    ) -> Result<EditReport> {
        let id = self.node_or_err(node)?;
        let plug = attr.strip_prefix('.').unwrap_or(attr);
        if plug.is_empty() || plug.contains(|c: char| c.is_whitespace() || c == '"') {
            return Err(invalid(format!("'{attr}' is not an attribute name")));
        }
        let mut report = EditReport::default();
        let type_name = type_name
            .map(str::to_string)
            .or_else(|| (values.len() == 3 && known_double3(plug)).then(|| "double3".to_string()));
        // The last statement setting this plug or an overlapping one.
        let n = Node { scene: self, id };
        let doc = self.document();
        let mut last_overlap = None;
        for s in n
            .statements()
            .into_iter()
            .filter(|s| s.command() == Command::SetAttr)
        {
            let Some(p) = super::node::plug_of(&s) else {
                continue;
            };
            let has_value = s.parse().is_ok_and(|pp| pp.args.len() > 1);
            if !has_value {
                continue;
            }
            let exact = super::node::plug_matches(&p, plug.as_bytes(), true);
            let overlap = exact
                || super::node::plug_matches(&p, plug.as_bytes(), false)
                || super::node::plug_matches(plug.as_bytes(), &p, false);
            if overlap {
                last_overlap = Some((s.id(), exact));
            }
        }
        let _ = doc;
        if let Some((sid, true)) = last_overlap {
            let s = self
                .document()
                .get(sid)
                .ok_or_else(|| invalid("statement gone"))?;
            let p = s.parse()?;
            let existing_type = p.flag_value("type").map(|a| a.bytes().into_owned());
            if type_name.is_none()
                || existing_type.as_deref() == type_name.as_deref().map(str::as_bytes)
            {
                let mut args = vec![Value::Raw(p.args[0].raw.to_vec())];
                args.extend(values.iter().cloned());
                self.doc_mut().set_args(sid, &args)?;
                report.changed.push(sid);
                return Ok(report.finish());
            }
        }
        let mut stmt = Stmt::new("setAttr").arg(format!(".{plug}").as_str());
        if let Some(t) = &type_name {
            stmt = stmt.flag("type", [t.as_str()]);
        }
        stmt = stmt.args(values.iter().cloned());
        let text = self.stmt_text(&stmt);
        match self.block_end(id) {
            Some(anchor) => {
                let new = self.doc_mut().insert_after(anchor, text)?;
                self.model.add_member(id, new);
                report.inserted.push(new);
            }
            None => {
                let name = n.short_name();
                let select = Stmt::new("select")
                    .switch("ne")
                    .arg(Value::Str(self.encode(&name)));
                let select_text = self.stmt_text(&select);
                let anchor = self.node_section_end();
                let sel = self.insert_after_or_start(anchor, select_text)?;
                let new = self.doc_mut().insert_after(sel, text)?;
                self.model.add_member(id, sel);
                self.model.add_member(id, new);
                report.inserted.extend([sel, new]);
            }
        }
        self.invalidate();
        Ok(report.finish())
    }

    // ----- nodes -----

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
        let is_dag = parent.is_some() || super::defaults::is_dag_type(type_bytes);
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
        let anchor = self
            .create_section_end()
            .or_else(|| self.node_section_end());
        let mut report = EditReport::default();
        let created = self.insert_after_or_start(anchor, text)?;
        report.inserted.push(created);
        let type_id = self.model.intern_type(type_bytes);
        let id = self.model.add_node(&name, type_id, Origin::Created);
        {
            let n = &mut self.model.nodes[id as usize];
            n.create = created;
            n.parent = parent.unwrap_or(NONE);
            if new.shared {
                n.flags |= model::SHARED;
            }
            if is_dag {
                n.flags |= model::DAG;
            }
        }
        if let Some(p) = parent {
            self.model.nodes[p as usize].flags |= model::DAG;
        }
        self.model.index_parents(id);
        if let Some(uuid) = &new.uuid {
            let r = Stmt::new("rename").switch("uid").arg(uuid.as_str());
            let t = self.stmt_text(&r);
            let rid = self.doc_mut().insert_after(created, t)?;
            self.model.nodes[id as usize].uuid = rid;
            self.model.add_member(id, rid);
            report.inserted.push(rid);
        }
        self.invalidate();
        self.fix_refs(refs, None, &mut report)?;
        self.invalidate();
        Ok((id, report.finish()))
    }

    /// Deletes a node this file creates with every statement that refers to it: its
    /// createNode and blocks, connections, relationships, selects, parent statements, and
    /// its DAG children unless they have another parent (those lose the `-p`).
    pub fn delete_node(&mut self, name: &str) -> Result<EditReport> {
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
            doomed.extend(self.model.members(v));
        }
        for c in &self.model.connections {
            if c.flags & model::CONN_DELETED == 0
                && c.reference == NONE
                && (victims.contains(&c.src) || victims.contains(&c.dst))
            {
                doomed.insert(c.stmt);
            }
        }
        for r in &self.model.relationships {
            if !r.deleted
                && (victims.contains(&r.owner) || r.members.iter().any(|m| victims.contains(m)))
            {
                doomed.insert(r.stmt);
            }
        }
        // Parent and disconnectAttr statements naming a victim anywhere.
        let scan =
            self.statements_of(&[Command::Parent, Command::DisconnectAttr, Command::LockNode]);
        for r in self.collect_refs(&scan) {
            if victims.contains(&r.node) {
                doomed.insert(r.stmt);
            }
        }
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
        let parent_stmts = self.statements_of(&[Command::Parent]);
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
        let mut report = EditReport::default();
        let mut doomed: Vec<StatementId> = doomed.into_iter().collect();
        doomed.sort_unstable();
        for sid in doomed {
            if self.document().get(sid).is_some() {
                self.doc_mut().delete(sid)?;
                report.deleted.push(sid);
            }
        }
        // Tables.
        for c in &mut self.model.connections {
            if victims.contains(&c.src) || victims.contains(&c.dst) {
                c.flags |= model::CONN_DELETED;
            }
        }
        for r in &mut self.model.relationships {
            if victims.contains(&r.owner) || r.members.iter().any(|m| victims.contains(m)) {
                r.deleted = true;
            }
        }
        for &d in &descendants {
            if !victims.contains(&d) {
                for v in &victims {
                    build::remove_parent(&mut self.model, d, *v);
                }
            }
        }
        for &v in &victims {
            self.model.remove(v);
        }
        self.invalidate();
        for (d, heir) in moves {
            self.rehome(d, heir, &mut report)?;
        }
        self.invalidate();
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
                && per_instance_attr(attr)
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
            for c in &mut self.model.connections {
                if c.stmt == sid && c.reference == NONE {
                    c.flags |= model::CONN_DELETED;
                }
            }
        }
        self.invalidate();
        self.fix_refs(fix, None, &mut report)?;
        self.invalidate();
        Ok(report.finish())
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
            splice(
                self.doc_mut(),
                create,
                vec![(flag_span.start..arg_span.end, Vec::new())],
            )?;
            report.changed.push(create);
            return Ok(());
        }
        let heir_create = self.model.nodes[heir as usize].create;
        let pos = positions(self.document(), &[heir_create, create]);
        let heir_name = self.encode(
            &Node {
                scene: self,
                id: heir,
            }
            .short_name(),
        );
        if heir_create == NONE || pos[0] < pos[1] {
            splice(
                self.doc_mut(),
                create,
                vec![(arg_span, arg_text(arg_kind, &heir_name))],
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
        let order = positions(self.document(), &creates);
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
                    t.splice(start..end, arg_text(arg_kind, &heir_name));
                }
            } else if let Some(t) = texts.first_mut() {
                // A descendant's `-p` may name a path through the deleted node: name its
                // parent afresh.
                let parent = self.model.nodes[n as usize].parent;
                let span = crate::ascii::parse::parse(t)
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
                    t.splice(span, arg_text(kind, &name));
                }
            }
            let mut mapping: HashMap<StatementId, StatementId> = HashMap::new();
            for (&old, text) in block.iter().zip(texts) {
                let new = self.doc_mut().insert_after(anchor, text)?;
                self.doc_mut().delete(old)?;
                report.deleted.push(old);
                report.inserted.push(new);
                mapping.insert(old, new);
                anchor = new;
            }
            let data = &mut self.model.nodes[n as usize];
            data.create = mapping.get(&data.create).copied().unwrap_or(data.create);
            data.uuid = mapping.get(&data.uuid).copied().unwrap_or(data.uuid);
            let i = n as usize;
            if i + 1 < self.model.member_start.len() {
                let (a, b) = (
                    self.model.member_start[i] as usize,
                    self.model.member_start[i + 1] as usize,
                );
                for m in &mut self.model.member_ids[a..b] {
                    *m = mapping.get(m).copied().unwrap_or(*m);
                }
            }
            if let Some(extra) = self.model.extra_members.get_mut(&n) {
                for m in extra {
                    *m = mapping.get(m).copied().unwrap_or(*m);
                }
            }
        }
        Ok(())
    }

    /// Renames a node this file creates; every statement naming it (or a path through it)
    /// is updated.
    pub fn rename_node(&mut self, name: &str, new_name: &str) -> Result<EditReport> {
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
        self.invalidate();
        if let Some(s) = self.document().get(create) {
            let p = s.parse()?;
            if let Some(a) = p.flag_value("name") {
                let span = a.span.clone();
                let kind = a.kind;
                splice(self.doc_mut(), create, vec![(span, arg_text(kind, &new))])?;
                report.changed.push(create);
            }
        }
        let rename_in_path = |path: &[u8]| replace_component(path, &old_name, &new);
        self.fix_refs(refs, Some(&rename_in_path), &mut report)?;
        // Reference edits hold names inside MEL text: rewrite whole-name matches.
        for sid in reference_edits {
            if self.rewrite_strings(sid, |t| replace_name(t, &old_name, &new))? {
                report.changed.push(sid);
            }
        }
        self.invalidate();
        Ok(report.finish())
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

    /// Rewrites every string argument of a statement with `f` (None: unchanged).
    fn rewrite_strings(
        &mut self,
        id: StatementId,
        f: impl Fn(&[u8]) -> Option<Vec<u8>>,
    ) -> Result<bool> {
        let edits: Vec<(Range<usize>, Vec<u8>)> = {
            let Some(s) = self.document().get(id) else {
                return Ok(false);
            };
            let p = s.parse()?;
            p.args
                .iter()
                .chain(p.flag_args.iter())
                .filter(|a| a.kind == ArgKind::String)
                .filter_map(|a| f(&a.bytes()).map(|v| (a.span.clone(), text::quote(&v))))
                .collect()
        };
        if edits.is_empty() {
            return Ok(false);
        }
        splice(self.doc_mut(), id, edits)?;
        Ok(true)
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
                        edits.push((a.span.clone(), arg_text(kind, &r)));
                    }
                }
                (edits, is_file)
            };
            let _ = is_file;
            if !edits.is_empty() {
                splice(self.doc_mut(), sid, edits)?;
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
        self.invalidate();
        Ok(report.finish())
    }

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
        let anchor = self.node_section_end();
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
        let new = self.insert_after_or_start(anchor, text)?;
        report.inserted.push(new);
        let order = positions(self.document(), &[new]);
        let at = order.first().copied().unwrap_or(usize::MAX);
        let pos = positions(self.document(), &mentions);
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
            build::add_parent(&mut self.model, c, p.unwrap_or(NONE));
        } else {
            build::reparent(&mut self.model, c, old_parent, p.unwrap_or(NONE));
        }
        self.model.nodes[c as usize].flags |= model::DAG;
        if let Some(p) = p {
            self.model.nodes[p as usize].flags |= model::DAG;
        }
        self.model.add_member(c, new);
        self.invalidate();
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
        self.invalidate();
        Ok(report.finish())
    }

    // ----- connections -----

    fn split_plug_arg(&self, plug: &str) -> Result<(NodeId, String)> {
        let (node, attr) = plug
            .split_once('.')
            .ok_or_else(|| invalid(format!("'{plug}' is not a plug (node.attribute)")))?;
        if attr.is_empty() {
            return Err(invalid(format!("'{plug}' has no attribute")));
        }
        Ok((self.node_or_err(node)?, attr.to_string()))
    }

    fn plug_text(&self, node: NodeId, attr: &str) -> Vec<u8> {
        let mut v = self.encode(
            &Node {
                scene: self,
                id: node,
            }
            .short_name(),
        );
        v.push(b'.');
        v.extend_from_slice(&self.encode(attr));
        v
    }

    /// The live connection `src.a -> dst.b` (attributes compared as written or by their
    /// other spelling).
    fn find_connection(&self, src: NodeId, sa: &str, dst: NodeId, da: &str) -> Option<usize> {
        self.model
            .connections
            .iter()
            .enumerate()
            .find_map(|(i, c)| {
                (c.flags & model::CONN_DELETED == 0 && c.src == src && c.dst == dst)
                    .then(|| super::connections::plug_attrs(self.document(), &self.references, c))
                    .flatten()
                    .filter(|(a, b)| {
                        super::node::plug_matches(a, sa.as_bytes(), true)
                            && super::node::plug_matches(b, da.as_bytes(), true)
                    })
                    .map(|_| i)
            })
    }

    /// Connects `src` (`node.attr`) to `dst`, after the file's last connectAttr.
    pub fn connect(&mut self, src: &str, dst: &str, options: ConnectOptions) -> Result<EditReport> {
        let (s, sa) = self.split_plug_arg(src)?;
        let (d, da) = self.split_plug_arg(dst)?;
        if self.find_connection(s, &sa, d, &da).is_some() {
            return Err(invalid(format!("{src} is already connected to {dst}")));
        }
        let mut report = EditReport::default();
        let existing: Vec<usize> = self
            .model
            .connections
            .iter()
            .enumerate()
            .filter_map(|(i, c)| {
                (c.flags & model::CONN_DELETED == 0 && c.dst == d)
                    .then(|| super::connections::plug_attrs(self.document(), &self.references, c))
                    .flatten()
                    .filter(|(_, b)| super::node::plug_matches(b, da.as_bytes(), true))
                    .map(|_| i)
            })
            .collect();
        let mut force = false;
        if !existing.is_empty() && !options.next_available {
            if !options.force {
                return Err(invalid(format!(
                    "{dst} already has an incoming connection (use force)"
                )));
            }
            for i in existing {
                let c = self.model.connections[i];
                if c.reference == NONE {
                    self.doc_mut().delete(c.stmt)?;
                    report.deleted.push(c.stmt);
                } else {
                    force = true;
                }
                self.model.connections[i].flags |= model::CONN_DELETED;
            }
        }
        let mut stmt = Stmt::new("connectAttr")
            .arg(Value::Str(self.plug_text(s, &sa)))
            .arg(Value::Str(self.plug_text(d, &da)));
        if options.next_available {
            stmt = stmt.switch("na");
        }
        if options.lock {
            stmt = stmt.flag("l", [Value::Word("on".into())]);
        }
        if force {
            stmt = stmt.switch("f");
        }
        let text = self.stmt_text(&stmt);
        let anchor = self
            .statements_of(&[Command::ConnectAttr])
            .last()
            .copied()
            .or_else(|| self.node_section_end());
        let id = self.insert_after_or_start(anchor, text)?;
        report.inserted.push(id);
        let mut flags = 0;
        if options.next_available {
            flags |= model::NEXT_AVAILABLE;
        }
        if options.lock {
            flags |= model::LOCK;
        }
        if force {
            flags |= model::FORCE;
        }
        self.model.connections.push(ConnData {
            stmt: id,
            src: s,
            dst: d,
            flags,
            reference: NONE,
            source: NONE,
        });
        self.invalidate();
        Ok(report.finish())
    }

    /// Breaks `src -> dst`: deletes this file's connectAttr, or writes a disconnectAttr
    /// for a connection a reference makes.
    pub fn disconnect(&mut self, src: &str, dst: &str) -> Result<EditReport> {
        let (s, sa) = self.split_plug_arg(src)?;
        let (d, da) = self.split_plug_arg(dst)?;
        let mut report = EditReport::default();
        let found = self.find_connection(s, &sa, d, &da);
        if let Some(i) = found {
            let c = self.model.connections[i];
            self.model.connections[i].flags |= model::CONN_DELETED;
            if c.reference == NONE {
                self.doc_mut().delete(c.stmt)?;
                report.deleted.push(c.stmt);
                self.invalidate();
                return Ok(report.finish());
            }
        } else {
            let foreign = |n: NodeId| {
                matches!(
                    self.model.nodes[n as usize].origin,
                    Origin::Unloaded | Origin::Referenced
                )
            };
            if !foreign(s) && !foreign(d) {
                return Err(invalid(format!("{src} is not connected to {dst}")));
            }
        }
        let stmt = Stmt::new("disconnectAttr")
            .arg(Value::Str(self.plug_text(s, &sa)))
            .arg(Value::Str(self.plug_text(d, &da)));
        let text = self.stmt_text(&stmt);
        let first_connect = self.statements_of(&[Command::ConnectAttr]).first().copied();
        let id = match first_connect {
            Some(f) => self.doc_mut().insert_before(f, text)?,
            None => {
                let anchor = self.node_section_end();
                self.insert_after_or_start(anchor, text)?
            }
        };
        report.inserted.push(id);
        self.invalidate();
        Ok(report.finish())
    }

    // ----- requires and fileInfo -----

    /// Adds (or replaces) a `requires` line.
    pub fn add_requires(
        &mut self,
        plugin: &str,
        version: &str,
        node_types: &[&str],
        data_types: &[&str],
    ) -> Result<EditReport> {
        let mut stmt = Stmt::new("requires");
        for t in node_types {
            stmt = stmt.flag("nodeType", [*t]);
        }
        for t in data_types {
            stmt = stmt.flag("dataType", [*t]);
        }
        stmt = stmt.arg(plugin).arg(version);
        let text = self.stmt_text(&stmt);
        let mut report = EditReport::default();
        let existing: Vec<StatementId> = self
            .requires
            .iter()
            .filter(|r| r.plugin == plugin)
            .map(|r| r.statement)
            .collect();
        if let Some((&first, rest)) = existing.split_first() {
            self.doc_mut().replace(first, text)?;
            report.changed.push(first);
            self.delete_into(rest, &mut report)?;
        } else {
            let anchor = self.header_end(&[Command::File, Command::Requires]);
            let id = self.insert_after_or_start(anchor, text)?;
            report.inserted.push(id);
        }
        self.rescan_header();
        Ok(report.finish())
    }

    /// Removes the `requires` lines of a plug-in.
    pub fn remove_requires(&mut self, plugin: &str) -> Result<EditReport> {
        let ids: Vec<StatementId> = self
            .requires
            .iter()
            .filter(|r| r.plugin == plugin)
            .map(|r| r.statement)
            .collect();
        if ids.is_empty() {
            return Err(invalid(format!("the scene does not require '{plugin}'")));
        }
        self.delete_header_statements(ids)
    }

    /// Sets a `fileInfo` key (replacing its statement, or adding one after the others).
    pub fn set_file_info(&mut self, key: &str, value: &str) -> Result<EditReport> {
        let mut report = EditReport::default();
        let existing: Vec<StatementId> = self
            .file_info
            .iter()
            .filter(|f| f.key == key)
            .map(|f| f.statement)
            .collect();
        let args = [Value::Str(self.encode(key)), Value::Str(self.encode(value))];
        if let Some((&last, rest)) = existing.split_last() {
            self.doc_mut().set_args(last, &args)?;
            report.changed.push(last);
            self.delete_into(rest, &mut report)?;
        } else {
            let stmt = Stmt::new("fileInfo").args(args);
            let text = self.stmt_text(&stmt);
            let anchor = self.header_end(&[
                Command::File,
                Command::Requires,
                Command::CurrentUnit,
                Command::FileInfo,
            ]);
            let id = self.insert_after_or_start(anchor, text)?;
            report.inserted.push(id);
        }
        self.rescan_header();
        Ok(report.finish())
    }

    /// Removes a `fileInfo` key.
    pub fn remove_file_info(&mut self, key: &str) -> Result<EditReport> {
        let ids: Vec<StatementId> = self
            .file_info
            .iter()
            .filter(|f| f.key == key)
            .map(|f| f.statement)
            .collect();
        if ids.is_empty() {
            return Err(invalid(format!("no fileInfo '{key}'")));
        }
        self.delete_header_statements(ids)
    }

    /// Deletes header statements (requires, fileInfo) and re-reads the header tables.
    fn delete_header_statements(&mut self, ids: Vec<StatementId>) -> Result<EditReport> {
        let mut report = EditReport::default();
        self.delete_into(&ids, &mut report)?;
        self.rescan_header();
        Ok(report.finish())
    }

    /// Deletes statements, recording them in `report`.
    fn delete_into(&mut self, ids: &[StatementId], report: &mut EditReport) -> Result<()> {
        for &id in ids {
            self.doc_mut().delete(id)?;
            report.deleted.push(id);
        }
        Ok(())
    }

    /// Re-reads requires and fileInfo statements (few, at the top).
    fn rescan_header(&mut self) {
        let mut requires = Vec::new();
        let mut info: Vec<super::FileInfo> = Vec::new();
        for s in self.document().statements() {
            match s.command() {
                Command::Requires => {
                    if let Ok(p) = s.parse() {
                        requires.push(build_requirement(s.id(), &p));
                    }
                }
                Command::FileInfo => {
                    if let Ok(p) = s.parse() {
                        let a = |i: usize| {
                            p.args
                                .get(i)
                                .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
                        };
                        if let Some(k) = p.flag_value("remove") {
                            let k = String::from_utf8_lossy(&k.bytes()).into_owned();
                            info.retain(|f| f.key != k);
                        } else if let (Some(key), Some(value)) = (a(0), a(1)) {
                            info.push(super::FileInfo {
                                statement: s.id(),
                                key,
                                value,
                            });
                        }
                    }
                }
                Command::CreateNode => break,
                _ => {}
            }
        }
        self.requires = requires;
        self.file_info = info;
    }

    // ----- references -----

    /// Adds a file reference (preload record, `file -r`, and its reference node); the
    /// scene's tables are rebuilt (loading it if the scene's options ask).
    pub fn add_reference(&mut self, new: &NewReference) -> Result<EditReport> {
        let ns = new.namespace.strip_prefix(':').unwrap_or(&new.namespace);
        if !names::is_valid_namespace(ns.as_bytes()) {
            return Err(invalid(format!(
                "'{}' is not a valid namespace",
                new.namespace
            )));
        }
        if self.find_reference(ns).is_some() {
            return Err(invalid(format!("a reference with namespace '{ns}' exists")));
        }
        let rfn = new
            .reference_node
            .clone()
            .unwrap_or_else(|| format!("{}RN", ns.replace(':', "_")));
        if !names::is_valid_node_name(rfn.as_bytes())
            || !self.model.named(rfn.as_bytes()).is_empty()
        {
            return Err(invalid(format!(
                "'{rfn}' cannot be the reference node's name"
            )));
        }
        let file_type = new.file_type.clone().unwrap_or_else(|| {
            if new.path.to_ascii_lowercase().ends_with(".mb") {
                "mayaBinary".into()
            } else {
                "mayaAscii".into()
            }
        });
        let options = new.options.clone().unwrap_or_else(|| "v=0;".into());
        let path = self.encode(&new.path);
        let record = |reference: bool| {
            let mut s = Stmt::new("file");
            if reference {
                s = s.switch("r");
            } else {
                s = s.flag("rdi", [Value::Int(1)]);
            }
            s = s.flag("ns", [ns]);
            if reference && new.deferred {
                s = s.flag("dr", [Value::Int(1)]);
            }
            s.flag("rfn", [rfn.as_str()])
                .flag("op", [options.as_str()])
                .flag("typ", [file_type.as_str()])
                .arg(Value::Str(path.clone()))
        };
        let mut report = EditReport::default();
        let pre = self.stmt_text(&record(false));
        let refr = self.stmt_text(&record(true));
        let last_file = self.header_end(&[Command::File]);
        let a = match last_file {
            Some(l) => self.doc_mut().insert_after(l, pre)?,
            None => self.insert_after_or_start(None, pre)?,
        };
        let b = self.doc_mut().insert_after(a, refr)?;
        report.inserted.extend([a, b]);
        let node = Stmt::new("createNode")
            .arg(Value::Word("reference".into()))
            .flag("n", [rfn.as_str()]);
        let node_text = self.stmt_text(&node);
        let anchor = self
            .create_section_end()
            .or_else(|| self.node_section_end())
            .unwrap_or(b);
        let c = self.doc_mut().insert_after(anchor, node_text)?;
        let ed = format!(
            "setAttr \".ed\" -type \"dataReferenceEdits\" {}{}\t\t{}{}\t\t{} 0;",
            String::from_utf8_lossy(self.document().newline().bytes()),
            "",
            String::from_utf8_lossy(&text::quote(rfn.as_bytes())),
            String::from_utf8_lossy(self.document().newline().bytes()),
            String::from_utf8_lossy(&text::quote(rfn.as_bytes())),
        );
        let d = self.doc_mut().insert_after(c, ed)?;
        let e = self.doc_mut().insert_after(d, "lockNode -l 1 ;")?;
        report.inserted.extend([c, d, e]);
        self.rebuild();
        Ok(report.finish())
    }

    fn reference_or_err(&self, key: &str) -> Result<usize> {
        self.find_reference(key)
            .ok_or_else(|| invalid(format!("no reference with node, namespace or path '{key}'")))
    }

    /// Points a reference at another file (its `file -r` and preload records).
    pub fn retarget_reference(&mut self, key: &str, new_path: &str) -> Result<EditReport> {
        let i = self.reference_or_err(key)?;
        let r = &self.references[i];
        let mut stmts = vec![r.statement];
        stmts.extend(r.preload);
        let old_path = r.path.clone();
        let lower = new_path.to_ascii_lowercase();
        let new_type = if lower.ends_with(".mb") {
            Some("mayaBinary")
        } else if lower.ends_with(".ma") || lower.ends_with(".ma.gz") {
            Some("mayaAscii")
        } else {
            None
        };
        let path = self.encode(new_path);
        let mut report = EditReport::default();
        for sid in stmts {
            let edits = {
                let s = self
                    .document()
                    .get(sid)
                    .ok_or_else(|| invalid("statement gone"))?;
                let p = s.parse()?;
                let mut edits = Vec::new();
                if let Some(last) = p.args.last() {
                    if String::from_utf8_lossy(&last.bytes()) == old_path {
                        edits.push((last.span.clone(), text::quote(&path)));
                    }
                }
                if let (Some(t), Some(a)) = (new_type, p.flag_value("type")) {
                    if *a.bytes() != *t.as_bytes() {
                        edits.push((a.span.clone(), text::quote(t.as_bytes())));
                    }
                }
                edits
            };
            if !edits.is_empty() {
                splice(self.doc_mut(), sid, edits)?;
                report.changed.push(sid);
            }
        }
        self.rebuild();
        Ok(report.finish())
    }

    /// Removes a reference: its `file` statements, its reference node, and every statement
    /// of this file that names its nodes (selects and their blocks, connections,
    /// relationships, parent statements).
    pub fn remove_reference(&mut self, key: &str) -> Result<EditReport> {
        let i = self.reference_or_err(key)?;
        let r = &self.references[i];
        let mut doomed: HashSet<StatementId> = HashSet::new();
        doomed.insert(r.statement);
        doomed.extend(r.preload);
        doomed.extend(r.nested.iter().map(|n| n.statement));
        let rfn = r.reference_node.clone();
        let mut nodes: HashSet<NodeId> = (0..self.model.nodes.len() as NodeId)
            .filter(|&n| self.model.live(n) && self.model.nodes[n as usize].reference == i as u32)
            .collect();
        if let Some(rfn) = &rfn {
            if let Ok(id) = self.model.resolve(rfn.as_bytes()) {
                nodes.insert(id);
                let create = self.model.nodes[id as usize].create;
                if create != NONE {
                    doomed.insert(create);
                }
            }
        }
        for &n in &nodes {
            doomed.extend(self.model.members(n));
        }
        for c in &self.model.connections {
            if c.reference == NONE
                && c.flags & model::CONN_DELETED == 0
                && (nodes.contains(&c.src) || nodes.contains(&c.dst))
            {
                doomed.insert(c.stmt);
            }
        }
        for rel in &self.model.relationships {
            if !rel.deleted
                && (nodes.contains(&rel.owner) || rel.members.iter().any(|m| nodes.contains(m)))
            {
                doomed.insert(rel.stmt);
            }
        }
        let scan =
            self.statements_of(&[Command::Parent, Command::DisconnectAttr, Command::LockNode]);
        for nr in self.collect_refs(&scan) {
            if nodes.contains(&nr.node) {
                doomed.insert(nr.stmt);
            }
        }
        // A reference node's block ends with an unindented `lockNode -l 1 ;`.
        let mut report = EditReport::default();
        let mut doomed: Vec<StatementId> = doomed.into_iter().collect();
        doomed.sort_unstable();
        for sid in doomed {
            if self.document().get(sid).is_some() {
                self.doc_mut().delete(sid)?;
                report.deleted.push(sid);
            }
        }
        self.rebuild();
        Ok(report.finish())
    }
}

fn build_requirement(id: StatementId, p: &Parsed<'_>) -> super::Requirement {
    let list = |flag: &str| -> Vec<String> {
        p.flag_values(flag)
            .flat_map(|args| args.iter())
            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
            .collect()
    };
    let a = |i: usize| {
        p.args
            .get(i)
            .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
            .unwrap_or_default()
    };
    super::Requirement {
        statement: id,
        plugin: a(0),
        version: a(1),
        node_types: list("nodeType"),
        data_types: list("dataType"),
    }
}

/// Attributes whose three-number values Maya writes as `-type "double3"`.
fn known_double3(plug: &str) -> bool {
    matches!(
        plug,
        "t" | "translate"
            | "r"
            | "rotate"
            | "s"
            | "scale"
            | "sh"
            | "shear"
            | "rp"
            | "rotatePivot"
            | "rpt"
            | "rotatePivotTranslate"
            | "sp"
            | "scalePivot"
            | "spt"
            | "scalePivotTranslate"
            | "ra"
            | "rotateAxis"
            | "jo"
            | "jointOrient"
            | "is"
            | "inverseScale"
    )
}

/// Replaces whole-name occurrences of `old` (as a DAG component, not part of a longer
/// name or another namespace's name) with `new` in MEL text.
fn replace_name(text: &[u8], old: &[u8], new: &[u8]) -> Option<Vec<u8>> {
    let mut out: Option<Vec<u8>> = None;
    let mut copied = 0;
    let mut i = 0;
    while let Some(k) = memchr::memmem::find(&text[i..], old) {
        let at = i + k;
        let end = at + old.len();
        let before_ok = at == 0 || {
            let b = text[at - 1];
            !names::is_name_byte(b) && b != b':'
        };
        let after_ok = text
            .get(end)
            .is_none_or(|&b| !names::is_name_byte(b) && b != b':');
        if before_ok && after_ok {
            let o = out.get_or_insert_with(Vec::new);
            o.extend_from_slice(&text[copied..at]);
            o.extend_from_slice(new);
            copied = end;
        }
        i = at + 1;
    }
    let mut o = out?;
    o.extend_from_slice(&text[copied..]);
    Some(o)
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
        assert!(per_instance_attr(b"iog"));
        assert!(per_instance_attr(b"iog.og[0].gco"));
        assert!(per_instance_attr(b"worldMatrix"));
        assert!(!per_instance_attr(b"wm[1]"), "an explicit element");
        assert!(!per_instance_attr(b"i"));
        assert!(!per_instance_attr(b"iogx"));
    }
}
