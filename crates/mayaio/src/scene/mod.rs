//! The scene model over a lossless [`Document`]: nodes (type, name, UUID, shared and lock
//! state, member statements), the DAG (parents, instancing, full and shortest-unique
//! paths, Maya's name resolution), connections and relationships, references (optionally
//! loaded recursively), script nodes (listed, never run), world matrices, and semantic
//! edits that go through the document so that every untouched byte stays as it was.
//!
//! Loading reads every statement's command from the document's records and parses only
//! the structural statements (createNode, rename, select, parent, connectAttr,
//! relationship, file, requires, currentUnit, fileInfo); a setAttr contributes only its
//! plug, found without reading its value. Values are decoded when asked for.
//!
//! Modules: [`names`] (name syntax), `model` (the tables), `build` (the loader),
//! `light` (cheap statement looks), [`defaults`] (default nodes and DAG types), `node`
//! (the [`Node`] view), `dag` (paths), `connections` (queries and traversal),
//! [`references`] (references, path resolution and recursive loading), `scripts`,
//! [`xform`] (world matrices), `edit` (semantic edits).

mod build;
mod connections;
mod dag;
pub mod defaults;
mod edit;
mod index;
mod light;
pub mod mesh;
mod model;
pub mod names;
mod node;
pub mod references;
#[cfg(test)]
mod scaling_tests;
pub mod schema;
mod scripts;
pub mod value;
mod values;
pub mod xform;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

pub use dag::{MAX_PATHS, OUTPUT_PATH_LEVELS, SHORT_NAME_MAX_LEVELS};
pub use connections::{Connection, Direction, Hop, Relationship, TraverseOptions};
pub use edit::{ConnectOptions, EditReport, NewNode, NewReference, ReparentOptions};
pub use model::{NodeId, Origin, ResolveError};
pub use node::{Attr, AttrFlags, Node};
pub use references::{
    Reference, ReferenceMode, ReferenceStatus, RootMapping, SearchOptions as ReferenceSearch,
};
pub use scripts::{ScriptNode, ScriptTiming};
pub use values::DecodedValues;

use crate::ascii::{Document, ReadOptions, StatementId};
use crate::error::Diagnostic;
use crate::units::Units;

/// How to load a scene.
#[derive(Debug, Clone, Default)]
pub struct LoadOptions {
    /// How the statements are read (lenient tail, threads).
    pub read: ReadOptions,
    /// Which references to load (none by default: they are listed, not read).
    pub references: ReferenceMode,
    /// Where referenced files are looked for, and how their paths are rewritten.
    pub search: ReferenceSearch,
    /// Most levels of nested references to load (0 means the default, 32).
    pub max_depth: usize,
    /// The attribute definitions values are typed with (`None`: the built-in schema).
    pub schema: Option<std::sync::Arc<crate::scene::schema::Schema>>,
}

/// A `requires` statement.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct Requirement {
    pub statement: StatementId,
    /// `maya` or the plug-in's name.
    pub plugin: String,
    pub version: String,
    pub node_types: Vec<String>,
    pub data_types: Vec<String>,
}

/// A `fileInfo` statement.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct FileInfo {
    pub statement: StatementId,
    pub key: String,
    pub value: String,
}

/// Indexes computed on first use and dropped by edits.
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

/// A Maya ASCII scene.
pub struct Scene {
    doc: Document,
    pub(crate) model: model::Model,
    pub(crate) references: Vec<Reference>,
    pub(crate) requires: Vec<Requirement>,
    pub(crate) file_info: Vec<FileInfo>,
    /// `currentUnit` statements in document order with the units they set.
    pub(crate) unit_changes: Vec<(StatementId, Units)>,
    pub(crate) problems: Vec<Diagnostic>,
    /// Statements outside the Maya ASCII grammar (kept, never run).
    pub(crate) foreign: Vec<StatementId>,
    pub(crate) options: LoadOptions,
    /// The file this scene was read from (references resolve relative to it).
    pub(crate) path: Option<PathBuf>,
    /// Files being loaded above this one (for reference cycles).
    pub(crate) ancestry: Vec<PathBuf>,
    pub(crate) derived: OnceLock<Derived>,
    /// Bumped by edits that rebuild the tables (node ids from before are stale).
    pub(crate) generation: u64,
}

impl std::fmt::Debug for Scene {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Scene")
            .field("name", &self.doc.name())
            .field("nodes", &self.node_count())
            .field("connections", &self.model.connections.len())
            .field("references", &self.references.len())
            .finish()
    }
}

/// Reads a scene (references listed, not loaded).
pub fn read(name: &str) -> crate::Result<Scene> {
    Scene::read(name)
}

impl Scene {
    /// Reads a scene from a logical name with default options.
    pub fn read(name: &str) -> crate::Result<Scene> {
        Scene::read_with(&crate::io::Opener::new(), name, &LoadOptions::default())
    }

    /// Reads a scene; references are loaded as `options` ask.
    pub fn read_with(
        opener: &crate::io::Opener,
        name: &str,
        options: &LoadOptions,
    ) -> crate::Result<Scene> {
        let doc = crate::ascii::read_with(opener, name, &options.read)?;
        let path = Path::new(name);
        let path = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
        let scene = Scene::load(doc, options, Some(path), Vec::new(), opener);
        scene.check_unchanged(name)?;
        Ok(scene)
    }

    /// The build reads the bytes again after the scan (names, plugs, references): a file
    /// that shrank under its memory map meanwhile was read, in part, as zeros. An error
    /// naming the file (or the loaded reference), not a scene built on zeros.
    fn check_unchanged(&self, name: &str) -> crate::Result<()> {
        crate::io::check_bytes(self.doc.source(), name)?;
        for r in &self.references {
            if let Some(child) = &r.scene {
                let shown = r.resolved.as_deref().map(Path::display);
                child.check_unchanged(&shown.map_or_else(|| r.path.clone(), |p| p.to_string()))?;
            }
        }
        Ok(())
    }

    /// The scene of a document (references listed, not loaded).
    pub fn from_document(doc: Document) -> Scene {
        Scene::from_document_with(doc, &LoadOptions::default(), None)
    }

    /// The scene of a document; `path` is where it lives (references resolve relative to
    /// it; without one they resolve through the search options only).
    pub fn from_document_with(doc: Document, options: &LoadOptions, path: Option<&Path>) -> Scene {
        Scene::load(
            doc,
            options,
            path.map(Path::to_path_buf),
            Vec::new(),
            &crate::io::Opener::new(),
        )
    }

    /// Parses bytes into a scene.
    pub fn parse(bytes: impl Into<crate::io::Data>) -> crate::Result<Scene> {
        let scene = Scene::from_document(Document::parse(bytes)?);
        scene.check_unchanged("<input>")?;
        Ok(scene)
    }

    fn load(
        doc: Document,
        options: &LoadOptions,
        path: Option<PathBuf>,
        ancestry: Vec<PathBuf>,
        opener: &crate::io::Opener,
    ) -> Scene {
        let mut scene = Scene {
            doc,
            model: model::Model::default(),
            references: Vec::new(),
            requires: Vec::new(),
            file_info: Vec::new(),
            unit_changes: Vec::new(),
            problems: Vec::new(),
            foreign: Vec::new(),
            options: options.clone(),
            path,
            ancestry,
            derived: OnceLock::new(),
            generation: 0,
        };
        build::build(&mut scene, opener);
        scene
    }

    /// Rebuilds every table from the document (after edits that change references).
    pub(crate) fn rebuild(&mut self) {
        self.model = model::Model::default();
        self.references.clear();
        self.requires.clear();
        self.file_info.clear();
        self.unit_changes.clear();
        self.problems.clear();
        self.foreign.clear();
        self.derived = OnceLock::new();
        self.generation += 1;
        build::build(self, &crate::io::Opener::new());
    }

    /// The document underneath (statements, bytes, header).
    pub fn document(&self) -> &Document {
        &self.doc
    }

    /// The document, giving up the scene.
    pub fn into_document(self) -> Document {
        self.doc
    }

    pub(crate) fn doc_mut(&mut self) -> &mut Document {
        &mut self.doc
    }

    /// The file this scene was read from.
    pub fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Bumped whenever an edit rebuilt the tables (reference edits): node ids taken before
    /// may then name other nodes.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// The Maya version of the header (`//Maya ASCII 2024 scene`).
    pub fn version(&self) -> Option<&str> {
        self.doc.header().version.as_deref()
    }

    /// The units in effect at the end of the file (Maya's defaults when there is no
    /// `currentUnit`).
    pub fn units(&self) -> Units {
        self.unit_changes
            .last()
            .map(|(_, u)| u.clone())
            .unwrap_or_default()
    }

    /// The units that apply to statement `id`: those of the last `currentUnit` before it.
    pub fn units_at(&self, id: StatementId) -> Units {
        if self.unit_changes.len() <= 1 || !self.doc.is_modified() {
            return match self.unit_changes.iter().rev().find(|(s, _)| *s < id) {
                Some((_, u)) => u.clone(),
                None if self.unit_changes.len() == 1 && self.doc.is_modified() => {
                    self.unit_changes[0].1.clone()
                }
                None => Units::default(),
            };
        }
        let mut units = Units::default();
        for s in self.doc.statements() {
            if s.id() == id {
                break;
            }
            if let Some((_, u)) = self.unit_changes.iter().find(|(c, _)| *c == s.id()) {
                units = u.clone();
            }
        }
        units
    }

    /// The `requires` statements.
    pub fn requires(&self) -> &[Requirement] {
        &self.requires
    }

    /// The `fileInfo` statements.
    pub fn file_info(&self) -> &[FileInfo] {
        &self.file_info
    }

    /// The value of a `fileInfo` key.
    pub fn file_info_value(&self, key: &str) -> Option<&str> {
        self.file_info
            .iter()
            .rev()
            .find(|f| f.key == key)
            .map(|f| f.value.as_str())
    }

    /// File references (`file -r`), in file order.
    pub fn references(&self) -> &[Reference] {
        &self.references
    }

    /// Problems met while building the model (names that do not resolve, statements that
    /// do not parse, references that could not be loaded). The scene is usable anyway.
    pub fn problems(&self) -> &[Diagnostic] {
        &self.problems
    }

    /// Statements outside the Maya ASCII grammar (Maya would run them as MEL; mayaio keeps
    /// them as bytes).
    pub fn foreign_statements(&self) -> &[StatementId] {
        &self.foreign
    }

    /// Live nodes (created here, default, referenced, or named without being created).
    pub fn node_count(&self) -> usize {
        self.model
            .nodes
            .iter()
            .filter(|n| !n.has(model::DELETED))
            .count()
    }

    /// Every live node in load order.
    pub fn nodes(&self) -> impl Iterator<Item = Node<'_>> + '_ {
        (0..self.model.nodes.len() as NodeId)
            .filter(|&id| self.model.live(id))
            .map(|id| Node { scene: self, id })
    }

    /// Nodes of a type (exact type name, or any type when None) whose leaf name matches a
    /// glob (`*`, `?`; matched against the name with its namespace).
    pub fn ls(&self, type_name: Option<&str>, name_glob: Option<&str>) -> Vec<Node<'_>> {
        let type_id = match type_name {
            Some(t) => match self.model.type_id(t.as_bytes()) {
                Some(id) => Some(id),
                None => return Vec::new(),
            },
            None => None,
        };
        self.nodes()
            .filter(|n| type_id.is_none_or(|t| self.model.nodes[n.id as usize].type_id == t))
            .filter(|n| {
                name_glob.is_none_or(|g| {
                    let name = &self.model.nodes[n.id as usize].name;
                    names::glob_match(g.as_bytes(), name)
                        || (g.contains('|')
                            && n.paths()
                                .iter()
                                .any(|p| names::glob_match(g.as_bytes(), p.as_bytes())))
                })
            })
            .collect()
    }

    /// The node with this id (None for unknown or deleted ids).
    pub fn node(&self, id: NodeId) -> Option<Node<'_>> {
        self.model.live(id).then_some(Node { scene: self, id })
    }

    /// Resolves a name as Maya does: `|a|b`, `a|b`, `b`, `ns:b`, `:b`.
    pub fn resolve(&self, name: &str) -> Result<NodeId, ResolveError> {
        self.model.resolve(name.as_bytes())
    }

    /// The node a name resolves to, or a located-free error that says why not.
    pub fn get(&self, name: &str) -> crate::Result<Node<'_>> {
        match self.resolve(name) {
            Ok(id) => Ok(Node { scene: self, id }),
            Err(ResolveError::NotFound) => Err(crate::Error::Invalid(format!(
                "no node named '{name}' in the scene"
            ))),
            Err(ResolveError::Invalid) => Err(crate::Error::Invalid(format!(
                "'{name}' is not a valid node name"
            ))),
            Err(ResolveError::Ambiguous(ids)) => {
                let paths: Vec<String> = ids
                    .iter()
                    .take(6)
                    .map(|&id| Node { scene: self, id }.path())
                    .collect();
                Err(crate::Error::Invalid(format!(
                    "more than one node matches '{name}': {}{}",
                    paths.join(", "),
                    if ids.len() > 6 { ", ..." } else { "" }
                )))
            }
        }
    }

    /// The node a name resolves to, when exactly one does.
    pub fn find(&self, name: &str) -> Option<Node<'_>> {
        self.resolve(name).ok().map(|id| Node { scene: self, id })
    }

    /// Node counts by type, for nodes this file creates.
    pub fn created_type_counts(&self) -> std::collections::BTreeMap<String, usize> {
        let mut counts = std::collections::BTreeMap::new();
        for n in self.nodes().filter(|n| n.origin() == Origin::Created) {
            *counts
                .entry(n.type_name().unwrap_or("?").to_string())
                .or_default() += 1;
        }
        counts
    }

    /// The number of nodes this file creates (live createNode statements).
    pub fn created_count(&self) -> usize {
        self.nodes()
            .filter(|n| n.origin() == Origin::Created)
            .count()
    }

    /// Decodes file bytes (names, strings) with the file's code page.
    pub(crate) fn decode(&self, bytes: &[u8]) -> String {
        match std::str::from_utf8(bytes) {
            Ok(s) => s.to_string(),
            Err(_) => self.doc.encoding().decode(bytes).0.into_owned(),
        }
    }

    /// Encodes text for the file's code page.
    pub(crate) fn encode(&self, text: &str) -> Vec<u8> {
        self.doc.encoding().encode(text).0.into_owned()
    }

    pub(crate) fn derived(&self) -> &Derived {
        self.derived.get_or_init(|| dag::derive(self))
    }

    pub(crate) fn invalidate(&mut self) {
        self.derived = OnceLock::new();
    }

    /// The bytes of the (possibly edited) document.
    pub fn to_bytes(&self) -> Vec<u8> {
        self.doc.to_bytes()
    }

    /// Writes the document atomically (`.gz` names compressed).
    pub fn write(&self, name: &str) -> crate::Result<()> {
        self.doc.write(name)
    }
}
