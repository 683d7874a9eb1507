//! File references: the `file -r` statements (with their `-rdi` preload records), where
//! the referenced files are (relative to the referencing file, search paths, environment
//! variables, Windows <-> POSIX root mappings), and the optional recursive loading that
//! makes referenced nodes addressable through their namespace.
//!
//! Nothing a referenced file holds is ever executed either: it is read as a scene like
//! any other.

use crate::diagnostic::Code;
use std::path::{Path, PathBuf};

use super::build::ModelBuilder;
use super::layer::{RecordId, Records};
use super::model::{self, ConnData, NodeId, NodeSpec, Origin, NONE};
use super::resolve;
use super::{LoadOptions, Scene};
use crate::error::Severity;
use crate::names;

pub use super::resolve::{expand_vars, map_root, resolve_path, RootMapping, SearchOptions};

/// The record id of a reference's statements (a statement id for the .ma layer).
type StatementId = RecordId;

/// Which references to read when a scene loads.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ReferenceMode {
    /// List references; read none (the default).
    #[default]
    None,
    /// Read the references Maya would load on open (not the deferred ones), recursively.
    Loaded,
    /// Read every reference, deferred ones too.
    All,
}

/// What became of a reference.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case", tag = "status", content = "detail")]
pub enum ReferenceStatus {
    /// Listed; loading was not asked for.
    NotLoaded,
    /// Deferred (`-dr 1`) and left unloaded.
    Deferred,
    /// Read; its nodes are in the scene.
    Loaded,
    /// The file could not be found (the candidates tried are in [`Reference::tried`]).
    Missing,
    /// The file is already being loaded further up: a reference cycle.
    Cycle,
    /// A Maya binary file: listed with its path, not read (a later part of mayaio).
    Binary,
    /// Another kind of file (`-typ` names it): listed only.
    Unsupported(String),
    /// More levels of nesting than allowed.
    TooDeep,
    /// The file was found but could not be read.
    Failed(String),
    /// Every candidate lay outside the folders the resolver is confined to.
    Refused(String),
}

/// A `file -r` statement and what it led to.
#[derive(Debug, serde::Serialize)]
pub struct Reference {
    /// The `file -r` statement.
    pub statement: StatementId,
    /// The `file -rdi` preload record of the same reference node, if any.
    pub preload: Option<StatementId>,
    /// The path as written.
    pub path: String,
    /// `-ns`.
    pub namespace: Option<String>,
    /// `-rpr`: the old-style renaming prefix.
    pub prefix: Option<String>,
    /// `-rfn`: the reference node.
    pub reference_node: Option<String>,
    /// `-typ` (`mayaAscii`, `mayaBinary` ...).
    pub file_type: Option<String>,
    /// `-op`.
    pub options: Option<String>,
    /// `-dr 1`.
    pub deferred: bool,
    /// Nested references the preload records list under this one: (depth, namespace,
    /// reference node, path, deferred).
    pub nested: Vec<PreloadRecord>,
    /// Where the file was found.
    pub resolved: Option<PathBuf>,
    /// Which rule found it (`as written`, `relative to the scene`, `search path`, `file
    /// name in the scene's folder` ...).
    pub resolved_by: Option<&'static str>,
    /// The candidates tried, in order.
    pub tried: Vec<String>,
    pub status: ReferenceStatus,
    /// The referenced scene, when loaded.
    #[serde(skip)]
    pub scene: Option<Box<Scene>>,
}

/// A `file -rdi N` record for a nested reference.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct PreloadRecord {
    pub statement: StatementId,
    pub depth: u32,
    pub namespace: Option<String>,
    pub reference_node: Option<String>,
    pub path: String,
    pub deferred: bool,
}

impl Reference {
    /// A reference record as a layer reads it (not resolved, not loaded yet).
    pub fn new(
        statement: StatementId,
        path: String,
        namespace: Option<String>,
        reference_node: Option<String>,
        file_type: Option<String>,
        options: Option<String>,
        deferred: bool,
    ) -> Reference {
        Reference {
            statement,
            preload: None,
            path,
            namespace,
            prefix: None,
            reference_node,
            file_type,
            options,
            deferred,
            nested: Vec::new(),
            resolved: None,
            resolved_by: None,
            tried: Vec::new(),
            status: ReferenceStatus::NotLoaded,
            scene: None,
        }
    }

    /// True for Maya binary references (by `-typ`, else by extension).
    pub fn is_binary(&self) -> bool {
        match self.file_type.as_deref() {
            Some(t) => t == "mayaBinary",
            None => self.path.to_ascii_lowercase().ends_with(".mb"),
        }
    }

    /// True for Maya ASCII references (by `-typ`, else by extension).
    pub fn is_ascii(&self) -> bool {
        match self.file_type.as_deref() {
            Some(t) => t == "mayaAscii",
            None => {
                let l = self.path.to_ascii_lowercase();
                l.ends_with(".ma") || l.ends_with(".ma.gz")
            }
        }
    }
}

/// What the loader needs to read references.
#[derive(Clone, Copy)]
pub(crate) struct LoadContext<'a> {
    pub options: &'a LoadOptions,
    pub path: Option<&'a Path>,
    pub ancestry: &'a [PathBuf],
    pub opener: &'a crate::io::Opener,
}

/// The reference (and its origin) a node name belongs to, by namespace or prefix: for
/// nodes a file names but does not create.
pub(crate) fn owner_of(refs: &[Reference], leaf: &[u8]) -> (Origin, u32) {
    let leaf = names::strip_root_namespace(leaf);
    for (i, r) in refs.iter().enumerate() {
        if let Some(ns) = &r.namespace {
            let ns = ns.strip_prefix(':').unwrap_or(ns).as_bytes();
            if leaf.len() > ns.len() && leaf.starts_with(ns) && leaf[ns.len()] == b':' {
                return (Origin::Unloaded, i as u32);
            }
        }
        if let Some(prefix) = &r.prefix {
            let prefix = prefix.as_bytes();
            if leaf.len() > prefix.len() && leaf.starts_with(prefix) && leaf[prefix.len()] == b'_' {
                return (Origin::Unloaded, i as u32);
            }
        }
    }
    (Origin::Unknown, NONE)
}

fn problem(b: &mut ModelBuilder<'_>, index: usize, severity: Severity, code: Code, msg: String) {
    let stmt = b.references[index].statement;
    b.problem(stmt, severity, code, msg);
}

/// Resolves and (when asked) loads reference `index`, then adds its nodes.
pub(crate) fn load(b: &mut ModelBuilder<'_>, index: usize) {
    let cx = b.cx;
    let r = &mut b.references[index];
    let resolution = resolve::resolve(&r.path, cx.path, &cx.options.search);
    let found = resolution.found;
    r.tried = resolution.tried;
    r.resolved = None;
    r.resolved_by = None;
    r.scene = None;
    if let Some((p, rule)) = &found {
        r.resolved = Some(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()));
        r.resolved_by = Some(rule);
    }
    if found.is_none() && !resolution.refused.is_empty() {
        let why = format!(
            "outside the allowed folders: {}",
            resolution.refused.join(", ")
        );
        r.status = ReferenceStatus::Refused(why.clone());
        let msg = format!("reference refused: {} ({why})", r.path);
        problem(b, index, Severity::Warning, Code::RefusedReference, msg);
        return;
    }
    let wanted = match cx.options.references {
        ReferenceMode::None => false,
        ReferenceMode::Loaded => !r.deferred,
        ReferenceMode::All => true,
    };
    if !wanted {
        r.status = if r.deferred {
            ReferenceStatus::Deferred
        } else {
            ReferenceStatus::NotLoaded
        };
        return;
    }
    if !r.is_ascii() && !r.is_binary() {
        r.status = ReferenceStatus::Unsupported(r.file_type.clone().unwrap_or_default());
        return;
    }
    let Some(resolved) = r.resolved.clone() else {
        r.status = ReferenceStatus::Missing;
        let msg = format!(
            "referenced file not found: {} (tried {})",
            r.path,
            r.tried.join(", ")
        );
        problem(b, index, Severity::Warning, Code::MissingReference, msg);
        return;
    };
    let max_depth = match cx.options.max_depth {
        0 => 32,
        n => n,
    };
    let mut ancestry: Vec<PathBuf> = cx.ancestry.to_vec();
    if let Some(me) = cx.path {
        ancestry.push(me.to_path_buf());
    }
    if ancestry.contains(&resolved) {
        r.status = ReferenceStatus::Cycle;
        let msg = format!(
            "reference cycle: {} is already being loaded",
            resolved.display()
        );
        problem(b, index, Severity::Error, Code::ReferenceCycle, msg);
        return;
    }
    if ancestry.len() >= max_depth {
        r.status = ReferenceStatus::TooDeep;
        let msg = format!("references nest deeper than {max_depth} levels");
        problem(b, index, Severity::Error, Code::ReferenceDepth, msg);
        return;
    }
    let name = resolved.to_string_lossy().into_owned();
    let child =
        crate::scene::mb::source::open(cx.opener, &name, &cx.options.read).and_then(|src| {
            crate::scene::Scene::from_parsed(src, cx.options, Some(resolved), ancestry, cx.opener)
        });
    let child = match child {
        Ok(c) => c,
        Err(e) => {
            r.status = ReferenceStatus::Failed(e.to_string());
            let msg = format!("cannot read referenced file: {e}");
            problem(b, index, Severity::Error, Code::UnreadableReference, msg);
            return;
        }
    };
    r.status = ReferenceStatus::Loaded;
    attach(b, index, &child);
    b.references[index].scene = Some(Box::new(child));
}

/// The attribute parts (after the node) of a connection's two plugs, asked of the layer
/// that holds the connection (this scene's, or a loaded reference's).
pub(crate) fn plug_attrs(
    records: &dyn Records,
    refs: &[Reference],
    c: &ConnData,
) -> Option<(Vec<u8>, Vec<u8>)> {
    if c.reference != NONE {
        let child = refs.get(c.reference as usize)?.scene.as_deref()?;
        let inner = child.model.connections.get(c.source as usize)?;
        return plug_attrs(&child.layer, &child.references, inner);
    }
    let (src, dst) = records.link_plugs(c.stmt)?;
    Some((
        names::split_plug(&src).1.to_vec(),
        names::split_plug(&dst).1.to_vec(),
    ))
}

/// The name a referenced node gets in the referencing scene.
fn outer_name(r: &Reference, leaf: &[u8]) -> Vec<u8> {
    if let Some(ns) = &r.namespace {
        let ns = ns.strip_prefix(':').unwrap_or(ns);
        if !ns.is_empty() {
            return names::with_namespace(leaf, ns.as_bytes());
        }
    }
    if let Some(prefix) = &r.prefix {
        return names::with_prefix(leaf, prefix.as_bytes());
    }
    leaf.to_vec()
}

/// Adds a loaded reference's nodes and connections to the referencing scene: proxies
/// named through the namespace (or prefix), with the child's DAG; shared and default
/// nodes of the child map to this scene's nodes of the same name.
fn attach(b: &mut ModelBuilder<'_>, index: usize, child: &Scene) {
    let r = &b.references[index];
    let cm = &child.model;
    let mut map = vec![NONE; cm.nodes.len()];
    for (cid, n) in cm.nodes.iter().enumerate() {
        if n.has(model::DELETED) {
            continue;
        }
        let mine = matches!(
            n.origin,
            Origin::Created | Origin::Referenced | Origin::Unloaded
        ) && !n.has(model::SHARED);
        let name = if mine {
            outer_name(r, &n.name)
        } else {
            n.name.to_vec()
        };
        if !mine {
            let existing = b.model.named(&name).into_iter().find(|&id| {
                let e = &b.model.nodes[id as usize];
                e.parent == NONE || n.parent == NONE
            });
            if let Some(id) = existing {
                map[cid] = id;
                continue;
            }
        }
        let type_id = match cm.types.get(n.type_id as usize) {
            Some(t) => b.model.intern_type(t),
            None => NONE,
        };
        if mine {
            // This file named the node before the reference was loaded (a reference
            // loaded again after a retarget): the placeholder becomes the proxy.
            let placeholder = b.model.named(&name).into_iter().find(|&id| {
                let e = &b.model.nodes[id as usize];
                e.origin == Origin::Unloaded && e.reference == index as u32
            });
            if let Some(id) = placeholder {
                let flags = n.flags & (model::SHARED | model::LOCKED | model::DAG);
                b.model.adopt_proxy(id, type_id, flags, cid as NodeId);
                map[cid] = id;
                continue;
            }
        }
        let origin = if mine { Origin::Referenced } else { n.origin };
        let mut spec = NodeSpec::new(&name, type_id, origin);
        spec.flags = n.flags & (model::SHARED | model::LOCKED | model::DAG);
        spec.reference = if mine { index as u32 } else { NONE };
        spec.source = cid as NodeId;
        map[cid] = b.model.insert_node(spec);
    }
    for (cid, n) in cm.nodes.iter().enumerate() {
        let me = map[cid];
        if me == NONE || n.has(model::DELETED) || b.model.nodes[me as usize].source != cid as u32 {
            continue;
        }
        for (k, p) in cm.parents(cid as NodeId).into_iter().enumerate() {
            let outer = map.get(p as usize).copied().unwrap_or(NONE);
            if outer == NONE {
                continue;
            }
            if k == 0 && b.model.nodes[me as usize].parent == NONE {
                b.model.set_first_parent(me, outer);
            } else {
                b.model.add_parent(me, outer);
            }
        }
    }
    for (k, c) in cm.connections.iter().enumerate() {
        if c.flags & model::CONN_DELETED != 0 {
            continue;
        }
        let (src, dst) = (map[c.src as usize], map[c.dst as usize]);
        if src == NONE || dst == NONE {
            continue;
        }
        b.model.add_connection(ConnData {
            stmt: c.stmt,
            src,
            dst,
            flags: c.flags,
            reference: index as u32,
            source: k as u32,
        });
    }
}

impl Scene {
    /// Unloads reference `index`: its connections go; its nodes that this file names
    /// (members, this file's connections) become placeholders of an unloaded reference
    /// again, the others go.
    pub(crate) fn unload_reference(&mut self, index: usize) {
        let i = index as u32;
        if self.references.get(index).is_none_or(|r| r.scene.is_none()) {
            return;
        }
        let named: std::collections::HashSet<NodeId> = self
            .model
            .connections
            .iter()
            .filter(|c| c.reference == NONE && c.flags & model::CONN_DELETED == 0)
            .flat_map(|c| [c.src, c.dst])
            .collect();
        self.model.kill_connections_where(|c| c.reference == i);
        let proxies: Vec<NodeId> = (0..self.model.nodes.len() as NodeId)
            .filter(|&n| {
                let d = &self.model.nodes[n as usize];
                self.model.live(n) && d.reference == i && d.origin == Origin::Referenced
            })
            .collect();
        for n in proxies {
            if named.contains(&n) || self.model.members(n).next().is_some() {
                self.model.make_placeholder(n);
            } else {
                self.model.remove(n);
            }
        }
        let r = &mut self.references[index];
        r.scene = None;
        r.status = ReferenceStatus::NotLoaded;
    }

    /// The loaded scene of reference `index`.
    pub fn reference_scene(&self, index: usize) -> Option<&Scene> {
        self.references.get(index)?.scene.as_deref()
    }

    /// The index of the reference with this reference node, namespace or path.
    pub fn find_reference(&self, key: &str) -> Option<usize> {
        let key_ns = key.strip_prefix(':').unwrap_or(key);
        self.references.iter().position(|r| {
            r.reference_node.as_deref() == Some(key)
                || r.namespace
                    .as_deref()
                    .is_some_and(|ns| ns.strip_prefix(':').unwrap_or(ns) == key_ns)
                || r.path == key
        })
    }
}
