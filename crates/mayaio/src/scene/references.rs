//! File references: the `file -r` statements (with their `-rdi` preload records), where
//! the referenced files are (relative to the referencing file, search paths, environment
//! variables, Windows <-> POSIX root mappings), and the optional recursive loading that
//! makes referenced nodes addressable through their namespace.
//!
//! Nothing a referenced file holds is ever executed either: it is read as a scene like
//! any other.

use std::path::{Path, PathBuf};

use super::build::Builder;
use super::model::{self, ConnData, NodeId, Origin, NONE};
use super::names;
use super::{LoadOptions, Scene};
use crate::ascii::parse::Parsed;
use crate::ascii::{Statement, StatementId};
use crate::error::{Diagnostic, Severity};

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

/// A rule that rewrites the start of a reference path: `C:/proj` -> `/mnt/proj`. Matching
/// ignores the case of a Windows drive letter and treats `\` as `/`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RootMapping {
    pub from: String,
    pub to: String,
}

impl RootMapping {
    /// Parses `FROM=TO`.
    pub fn parse(rule: &str) -> Option<RootMapping> {
        let (from, to) = rule.split_once('=')?;
        (!from.is_empty()).then(|| RootMapping {
            from: from.to_string(),
            to: to.to_string(),
        })
    }
}

/// Where referenced files are looked for.
#[derive(Debug, Clone, Default)]
pub struct SearchOptions {
    /// Directories tried after the referencing file's own directory.
    pub dirs: Vec<PathBuf>,
    /// Root mappings, tried in order; the first that matches applies.
    pub mappings: Vec<RootMapping>,
    /// Variables for `$VAR`, `${VAR}` and `%VAR%`, looked up before the process
    /// environment.
    pub vars: Vec<(String, String)>,
    /// Do not consult the process environment.
    pub no_environment: bool,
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
pub(crate) struct LoadContext<'a> {
    pub options: &'a LoadOptions,
    pub path: Option<&'a Path>,
    pub ancestry: &'a [PathBuf],
    pub opener: &'a crate::io::Opener,
}

fn flag_string(p: &Parsed<'_>, name: &str) -> Option<String> {
    p.flag_value(name)
        .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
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

/// Handles one `file` statement during loading.
pub(crate) fn on_file_statement(b: &mut Builder<'_>, s: &Statement<'_>, cx: &LoadContext<'_>) {
    let Some(p) = b.parsed(s) else { return };
    let path = p
        .args
        .last()
        .map(|a| String::from_utf8_lossy(&a.bytes()).into_owned())
        .unwrap_or_default();
    let deferred = p
        .flag_value("deferReference")
        .and_then(|a| a.to_bool())
        .unwrap_or(false);
    if let Some(depth) = p.flag_value("referenceDepthInfo") {
        let depth = depth.to_i64().unwrap_or(1).clamp(0, u32::MAX as i64) as u32;
        let record = PreloadRecord {
            statement: s.id(),
            depth,
            namespace: flag_string(&p, "namespace"),
            reference_node: flag_string(&p, "referenceNode"),
            path,
            deferred,
        };
        // Depth-1 records belong to the `file -r` of the same reference node that
        // follows; deeper ones nest under the last depth-1 reference seen.
        b.pending.push(record);
        return;
    }
    if !p.has_flag("reference") {
        return;
    }
    let rfn = flag_string(&p, "referenceNode");
    let mut reference = Reference {
        statement: s.id(),
        preload: None,
        path,
        namespace: flag_string(&p, "namespace"),
        prefix: flag_string(&p, "renamingPrefix"),
        reference_node: rfn.clone(),
        file_type: flag_string(&p, "type"),
        options: flag_string(&p, "options"),
        deferred,
        nested: Vec::new(),
        resolved: None,
        resolved_by: None,
        tried: Vec::new(),
        status: ReferenceStatus::NotLoaded,
        scene: None,
    };
    {
        let pending = &mut b.pending;
        let mut i = 0;
        let mut mine = false;
        while i < pending.len() {
            let r = &pending[i];
            if r.depth <= 1 {
                mine = r.reference_node == rfn && rfn.is_some();
                if mine {
                    reference.preload = Some(r.statement);
                    pending.remove(i);
                    continue;
                }
            } else if mine {
                reference.nested.push(pending.remove(i));
                continue;
            }
            i += 1;
        }
    }
    let index = b.references.len();
    b.references.push(reference);
    load(b, index, cx);
}

/// Expands `$VAR`, `${VAR}` and `%VAR%`; None names the first variable that is not set.
pub fn expand_vars(path: &str, search: &SearchOptions) -> Result<String, String> {
    let lookup = |name: &str| -> Option<String> {
        search
            .vars
            .iter()
            .rev()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.clone())
            .or_else(|| {
                (!search.no_environment)
                    .then(|| std::env::var(name).ok())
                    .flatten()
            })
    };
    let bytes = path.as_bytes();
    let mut out = String::with_capacity(path.len());
    let mut i = 0;
    let is_var = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    while i < bytes.len() {
        let c = bytes[i];
        if c == b'$' {
            let (name, end) = if bytes.get(i + 1) == Some(&b'{') {
                match path[i + 2..].find('}') {
                    Some(k) => (&path[i + 2..i + 2 + k], i + 3 + k),
                    None => return Err(format!("unclosed ${{ in {path}")),
                }
            } else {
                let mut e = i + 1;
                while e < bytes.len() && is_var(bytes[e]) {
                    e += 1;
                }
                (&path[i + 1..e], e)
            };
            if name.is_empty() {
                out.push('$');
                i += 1;
                continue;
            }
            out.push_str(&lookup(name).ok_or_else(|| name.to_string())?);
            i = end;
        } else if c == b'%' {
            match path[i + 1..].find('%') {
                Some(k) if k > 0 && bytes[i + 1..i + 1 + k].iter().all(|&b| is_var(b)) => {
                    let name = &path[i + 1..i + 1 + k];
                    out.push_str(&lookup(name).ok_or_else(|| name.to_string())?);
                    i += k + 2;
                }
                _ => {
                    out.push('%');
                    i += 1;
                }
            }
        } else {
            let ch = path[i..].chars().next().unwrap_or('\u{fffd}');
            out.push(ch);
            i += ch.len_utf8().max(1);
        }
    }
    Ok(out)
}

fn normalise_slashes(p: &str) -> String {
    p.replace('\\', "/")
}

/// Applies the first root mapping whose `from` starts the path.
pub fn map_root(path: &str, mappings: &[RootMapping]) -> Option<String> {
    let p = normalise_slashes(path);
    for m in mappings {
        let from = normalise_slashes(&m.from);
        let from = from.trim_end_matches('/');
        let matches = p.len() >= from.len()
            && p.is_char_boundary(from.len())
            && p[..from.len()].eq_ignore_ascii_case(from)
            && (p.len() == from.len() || p.as_bytes()[from.len()] == b'/');
        if matches {
            let to = normalise_slashes(&m.to);
            return Some(format!("{}{}", to.trim_end_matches('/'), &p[from.len()..]));
        }
    }
    None
}

/// True for `C:/...`, `C:\...`, `//server/...` and `/...`.
fn is_absolute_anywhere(p: &str) -> bool {
    let b = p.as_bytes();
    p.starts_with('/') || (b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1] == b':')
}

/// The path without a drive letter and leading slashes (`C:/a/b` -> `a/b`).
fn strip_root(p: &str) -> &str {
    let b = p.as_bytes();
    let p = if b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1] == b':' {
        &p[2..]
    } else {
        p
    };
    p.trim_start_matches('/')
}

/// Finds a referenced file: returns the path, the rule that found it, and what was tried.
pub fn resolve_path(
    written: &str,
    referencing: Option<&Path>,
    search: &SearchOptions,
) -> (Option<(PathBuf, &'static str)>, Vec<String>) {
    let mut tried = Vec::new();
    let expanded = match expand_vars(written, search) {
        Ok(p) => p,
        Err(var) => {
            tried.push(format!("{written} (variable {var} is not set)"));
            return (None, tried);
        }
    };
    let mapped = map_root(&expanded, &search.mappings);
    let path = normalise_slashes(mapped.as_deref().unwrap_or(&expanded));
    let base = referencing.and_then(Path::parent);
    let attempt = |candidate: PathBuf, rule: &'static str, tried: &mut Vec<String>| {
        tried.push(candidate.display().to_string());
        candidate.is_file().then_some((candidate, rule))
    };
    if is_absolute_anywhere(&path) {
        let rule = if mapped.is_some() {
            "root mapping"
        } else {
            "as written"
        };
        if let Some(hit) = attempt(PathBuf::from(&path), rule, &mut tried) {
            return (Some(hit), tried);
        }
    } else if let Some(dir) = base {
        if let Some(hit) = attempt(dir.join(&path), "relative to the scene", &mut tried) {
            return (Some(hit), tried);
        }
    } else if let Some(hit) = attempt(
        PathBuf::from(&path),
        "relative to the working directory",
        &mut tried,
    ) {
        return (Some(hit), tried);
    }
    let relative = strip_root(&path);
    for dir in &search.dirs {
        if let Some(hit) = attempt(dir.join(relative), "search path", &mut tried) {
            return (Some(hit), tried);
        }
    }
    // Maya's last resort: the file name alone, beside the referencing scene and in the
    // search directories.
    if let Some(name) = Path::new(relative).file_name() {
        if let Some(dir) = base {
            if let Some(hit) = attempt(
                dir.join(name),
                "file name in the scene's folder",
                &mut tried,
            ) {
                return (Some(hit), tried);
            }
        }
        for dir in &search.dirs {
            if let Some(hit) = attempt(dir.join(name), "file name in a search path", &mut tried) {
                return (Some(hit), tried);
            }
        }
    }
    (None, tried)
}

fn problem(b: &mut Builder<'_>, index: usize, severity: Severity, code: &'static str, msg: String) {
    let stmt = b.references[index].statement;
    if let Some(s) = b.doc.get(stmt) {
        b.problems
            .push(Diagnostic::new(severity, code, s.location(), msg));
    }
}

/// Resolves and (when asked) loads reference `index`, then adds its nodes.
fn load(b: &mut Builder<'_>, index: usize, cx: &LoadContext<'_>) {
    let r = &mut b.references[index];
    let (found, tried) = resolve_path(&r.path, cx.path, &cx.options.search);
    r.tried = tried;
    if let Some((p, rule)) = &found {
        r.resolved = Some(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone()));
        r.resolved_by = Some(rule);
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
    if r.is_binary() {
        r.status = ReferenceStatus::Binary;
        return;
    }
    if !r.is_ascii() {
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
        problem(b, index, Severity::Warning, "missing-reference", msg);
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
        problem(b, index, Severity::Error, "reference-cycle", msg);
        return;
    }
    if ancestry.len() >= max_depth {
        r.status = ReferenceStatus::TooDeep;
        let msg = format!("references nest deeper than {max_depth} levels");
        problem(b, index, Severity::Error, "reference-depth", msg);
        return;
    }
    let name = resolved.to_string_lossy().into_owned();
    let doc = match crate::ascii::read_with(cx.opener, &name, &cx.options.read) {
        Ok(d) => d,
        Err(e) => {
            r.status = ReferenceStatus::Failed(e.to_string());
            let msg = format!("cannot read referenced file: {e}");
            problem(b, index, Severity::Error, "unreadable-reference", msg);
            return;
        }
    };
    let child = Scene::load(doc, cx.options, Some(resolved), ancestry, cx.opener);
    r.status = ReferenceStatus::Loaded;
    attach(b, index, &child);
    b.references[index].scene = Some(Box::new(child));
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
fn attach(b: &mut Builder<'_>, index: usize, child: &Scene) {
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
        let origin = if mine { Origin::Referenced } else { n.origin };
        let id = b.model.add_node(&name, type_id, origin);
        let d = &mut b.model.nodes[id as usize];
        d.flags = n.flags & (model::SHARED | model::LOCKED | model::DAG);
        d.reference = if mine { index as u32 } else { NONE };
        d.source = cid as NodeId;
        map[cid] = id;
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
                // A proxy starts with no parent at all, not an instance under the world
                // (which `add_parent` would keep beside the new one).
                b.model.nodes[me as usize].parent = outer;
            } else {
                super::build::add_parent(b.model, me, outer);
            }
        }
    }
    for (cid, &me) in map.iter().enumerate() {
        if me != NONE && b.model.nodes[me as usize].source == cid as u32 {
            b.model.index_parents(me);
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
        b.model.connections.push(ConnData {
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
